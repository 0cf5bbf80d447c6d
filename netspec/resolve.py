"""Stage 3, resolve: a validated spec -> a flat network of primitive neurons and synapses.

Contract:
  * takes a `NetworkSpec` (or a `ModuleSpec`, checked as if instantiated with its defaults),
    its `Node` tree (for positions) and its path; returns a frozen `ResolvedNetwork`;
  * loads module files by path relative to the file that names them, expands every instance
    (recursively) to primitive neurons named `instance.neuron`, and every `vrn` neuron to its
    2-4-1 tanh sub-network (`V.x`, `V.y`, `V.h1`..`V.h4`, output `V`);
  * resolves every reference (synapse ends, ports, behaviour inputs) and every parameter; each
    numeric value becomes expression IR over the *network's* parameters only (module
    parameters are substituted away), plus its value at the default parameters;
  * reports every problem it finds (unknown names with a did-you-mean, duplicate ids, unknown
    ports, undefined parameters, module cycles, non-finite values) in one `NetspecError`;
  * primitive neuron types after this stage: linear, tanh, threshold_sawtooth.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from . import expr
from .diagnostics import Collector, NetspecError, SourceSpan, did_you_mean
from .source import Node, load_file
from .spec import (
    Instance,
    LinearNeuron,
    ModuleDecl,
    ModuleSpec,
    NetworkSpec,
    ThresholdSawtoothNeuron,
    VrnNeuron,
    parse_document,
)

PRIMITIVE_TYPES = ("tanh", "linear", "threshold_sawtooth")


@dataclass(frozen=True)
class Value:
    """A resolved number: its IR over network parameters and its value at the defaults."""

    ir: tuple
    value: float

    @property
    def constant(self) -> bool:
        return not expr.free_params(self.ir)


@dataclass(frozen=True)
class PrimitiveNeuron:
    name: str
    type: str
    bias: Value
    init: Value
    params: Mapping[str, Value]
    role: str | None
    doc: str | None
    instance: str          # dotted path of the enclosing module instance, "" at top level
    module: str | None     # that instance's module name
    group: str | None      # id of the compound neuron (vrn) this was expanded from, if any
    span: SourceSpan | None


@dataclass(frozen=True)
class ResolvedSynapse:
    pre: str
    post: str
    weight: Value
    delay: int
    instance: str
    span: SourceSpan | None


@dataclass(frozen=True)
class InstanceInfo:
    path: str
    module: str
    parent: str
    parameters: Mapping[str, float]
    inputs: Mapping[str, str]   # port -> primitive neuron
    outputs: Mapping[str, str]
    span: SourceSpan | None
    doc: str | None = None


@dataclass(frozen=True)
class Parameter:
    name: str
    definition: tuple  # IR over earlier network parameters
    value: float
    span: SourceSpan | None


@dataclass(frozen=True)
class MotorMap:
    neuron: str
    actuator: str
    lo_deg: float
    hi_deg: float
    sign: int
    span: SourceSpan | None


@dataclass(frozen=True)
class SignalMap:
    name: str
    sensor: str
    transform: str
    lowpass: float
    span: SourceSpan | None


@dataclass(frozen=True)
class RobotMap:
    model_dir: str
    motors: tuple[MotorMap, ...]
    signals: tuple[SignalMap, ...]
    inputs: Mapping[str, str]          # input neuron -> signal name
    span: SourceSpan | None


@dataclass(frozen=True)
class SwitchRule:
    source: str
    target: str
    signal: str
    above: float | None
    below: float | None
    for_steps: int
    span: SourceSpan | None


@dataclass(frozen=True)
class TunableParameter:
    name: str
    lo: float
    hi: float
    span: SourceSpan | None


@dataclass(frozen=True)
class ResolvedNetwork:
    name: str
    file: str
    rate_hz: float
    parameters: tuple[Parameter, ...]
    neurons: tuple[PrimitiveNeuron, ...]
    synapses: tuple[ResolvedSynapse, ...]
    instances: tuple[InstanceInfo, ...]
    behaviours: Mapping[str, Mapping[str, float]]
    behaviour_docs: Mapping[str, str | None]
    default_behaviour: str | None
    behaviour_direction: Mapping[str, int] = field(default_factory=dict)
    is_module: bool = False
    robot: RobotMap | None = None
    switches: tuple[SwitchRule, ...] = ()
    tunable: tuple[TunableParameter, ...] = ()

    def neuron(self, name: str) -> PrimitiveNeuron:
        for n in self.neurons:
            if n.name == name:
                return n
        raise KeyError(name)


def parameter_env(params: tuple[Parameter, ...], overrides: Mapping[str, float] | None = None
                  ) -> dict[str, float]:
    """Network parameter values: each definition in order, unless overridden."""
    env: dict[str, float] = {}
    overrides = overrides or {}
    for p in params:
        env[p.name] = float(overrides[p.name]) if p.name in overrides else \
            expr.evaluate(p.definition, env)
    return env


# --- the expander ---------------------------------------------------------------------------

@dataclass
class _ModuleDef:
    name: str
    body: ModuleSpec | ModuleDecl
    node: Node
    file: str
    key: str  # identity for cycle detection


@dataclass
class _Scope:
    """Names visible in one body: what can be a synapse source and what can be a target."""

    sources: dict[str, str] = field(default_factory=dict)
    targets: dict[str, str] = field(default_factory=dict)
    ids: dict[str, SourceSpan | None] = field(default_factory=dict)
    notes: dict[str, str] = field(default_factory=dict)  # ref -> why it cannot be used


class _Resolver:
    def __init__(self, diag: Collector):
        self.diag = diag
        self.neurons: list[PrimitiveNeuron] = []
        self.synapses: list[ResolvedSynapse] = []
        self.instances: list[InstanceInfo] = []
        self.loaded: dict[str, tuple[ModuleSpec, Node] | None] = {}
        self.network_params: dict[str, float] = {}

    # values ------------------------------------------------------------------------------
    def value(self, raw: Any, scope: Mapping[str, tuple], node: Node, path: tuple,
              what: str) -> Value | None:
        span = node.at(path)[0]
        try:
            ir = expr.parse(raw) if isinstance(raw, str) else expr.constant(raw)
        except expr.ExprError as exc:  # already reported by the spec stage; kept for safety
            self.diag.error(exc.code, exc.message, span)
            return None
        missing = expr.free_params(ir) - set(scope)
        if missing:
            name = sorted(missing)[0]
            self.diag.error("undefined-parameter", f"{what}: undefined parameter {name!r}", span,
                            hint=did_you_mean(name, scope) or "declare it under 'parameters:'")
            return None
        ir = expr.substitute(ir, scope)
        try:
            value = expr.evaluate(ir, self.network_params)
        except expr.ExprError as exc:
            self.diag.error(exc.code, f"{what}: {exc.message}", span)
            return None
        return Value(ir, value)

    def const(self, v: float) -> Value:
        return Value(expr.constant(v), float(v))

    # modules -----------------------------------------------------------------------------
    def module_defs(self, body: Any, node: Node, file: str) -> dict[str, _ModuleDef]:
        defs: dict[str, _ModuleDef] = {}
        for name, decl in body.modules.items():
            decl_node = node.value["modules"].value[name]
            if decl.file is None:
                defs[name] = _ModuleDef(name, decl, decl_node, file, f"{file}#{name}")
                continue
            path = (Path(file).parent / decl.file)
            key = str(path.resolve())
            span = decl_node.at(("file",))[0]
            if key not in self.loaded:
                try:
                    mnode = load_file(path)
                    mspec = parse_document(mnode)
                except NetspecError as exc:
                    self.loaded[key] = None
                    if any(d.code == "file-not-found" for d in exc.diagnostics):
                        self.diag.error("module-not-found", f"module file {decl.file!r} not "
                                        f"found (looked for {path})", span)
                    else:
                        self.diag.extend(exc.diagnostics)
                    continue
                if not isinstance(mspec, ModuleSpec):
                    self.loaded[key] = None
                    self.diag.error("not-a-module", f"{decl.file!r} is a network file, not a "
                                    "module file (a module file has 'module: NAME')", span)
                    continue
                self.loaded[key] = (mspec, mnode)
            entry = self.loaded[key]
            if entry is not None:
                defs[name] = _ModuleDef(name, entry[0], entry[1], str(path), key)
        return defs

    # bodies ------------------------------------------------------------------------------
    def expand(self, body: Any, node: Node, file: str, prefix: str, instance: str,
               module: str | None, params: Mapping[str, tuple], stack: tuple[str, ...]
               ) -> _Scope:
        scope = _Scope()
        defs = self.module_defs(body, node, file)
        order = [k for k in node.value if k in ("neurons", "instances")] if isinstance(
            node.value, dict) else []
        for key in order:
            if key == "neurons":
                for i, neuron in enumerate(body.neurons):
                    self.add_neuron(neuron, node, ("neurons", i), prefix, instance, module,
                                    params, scope)
            else:
                for i, inst in enumerate(body.instances):
                    self.add_instance(inst, node, ("instances", i), prefix, instance, params,
                                      defs, scope, stack)
        for i, syn in enumerate(body.synapses):
            path = ("synapses", i)
            pre = self.lookup(syn.from_, scope, "source", node, path + ("from",))
            post = self.lookup(syn.to, scope, "target", node, path + ("to",))
            weight = self.value(syn.weight, params, node, path + ("weight",), "weight")
            if pre and post and weight:
                self.synapses.append(ResolvedSynapse(pre, post, weight, syn.delay, instance,
                                                     node.at(path)[0]))
        return scope

    def claim(self, scope: _Scope, ident: str, span: SourceSpan | None) -> bool:
        if ident in scope.ids:
            first = scope.ids[ident]
            where = f" (first declared at line {first.line})" if first else ""
            self.diag.error("duplicate-id", f"id {ident!r} is declared twice{where}", span)
            return False
        scope.ids[ident] = span
        return True

    def add_neuron(self, neuron: Any, node: Node, path: tuple, prefix: str, instance: str,
                   module: str | None, params: Mapping[str, tuple], scope: _Scope) -> None:
        span = node.at(path + ("id",))[0]
        if not self.claim(scope, neuron.id, span):
            return
        name = prefix + neuron.id
        bias = self.value(neuron.bias, params, node, path + ("bias",), "bias")
        init = self.value(neuron.init, params, node, path + ("init",), "init")
        if bias is None or init is None:
            return
        common = dict(role=neuron.role, doc=neuron.doc, instance=instance, module=module,
                      span=span)
        if isinstance(neuron, VrnNeuron):
            self.add_vrn(neuron, node, path, name, bias, init, params, scope, common)
            return
        extra: dict[str, Value] = {}
        if isinstance(neuron, LinearNeuron) and neuron.clip is not None:
            lo = self.value(neuron.clip[0], params, node, path + ("clip", 0), "clip")
            hi = self.value(neuron.clip[1], params, node, path + ("clip", 1), "clip")
            if lo is None or hi is None:
                return
            if lo.value > hi.value:
                self.diag.error("bad-value", f"clip [{lo.value:g}, {hi.value:g}]: lo is above hi",
                                node.at(path + ("clip",))[0])
                return
            extra = {"clip_lo": lo, "clip_hi": hi}
        if isinstance(neuron, ThresholdSawtoothNeuron):
            th = self.value(neuron.threshold, params, node, path + ("threshold",), "threshold")
            if th is None:
                return
            extra = {"threshold": th}
            for key in ("initial_rise_steps", "initial_fall_steps"):
                raw = getattr(neuron, key)
                if raw is None:
                    continue
                v = self.value(raw, params, node, path + (key,), key)
                if v is None:
                    return
                if v.value < 1:
                    self.diag.error("bad-value", f"{key} must be at least 1, got {v.value:g}",
                                    node.at(path + (key,))[0])
                    return
                extra[key] = v
        self.neurons.append(PrimitiveNeuron(name, neuron.type, bias, init, extra, group=None,
                                            **common))
        scope.sources[neuron.id] = name
        scope.targets[neuron.id] = name

    def add_vrn(self, neuron: VrnNeuron, node: Node, path: tuple, name: str, bias: Value,
                init: Value, params: Mapping[str, tuple], scope: _Scope, common: dict) -> None:
        w = self.value(neuron.hidden_weight, params, node, path + ("hidden_weight",),
                       "hidden_weight")
        b = self.value(neuron.hidden_bias, params, node, path + ("hidden_bias",), "hidden_bias")
        ow = self.value(neuron.output_weight, params, node, path + ("output_weight",),
                        "output_weight")
        if w is None or b is None or ow is None:
            return
        zero = self.const(0.0)
        doc = common["doc"]
        sub = dict(common, doc=None, role=None)

        def neg(v: Value) -> Value:
            return Value(("neg", v.ir), -v.value)

        for port in ("x", "y"):
            self.neurons.append(PrimitiveNeuron(f"{name}.{port}", "tanh", zero, zero, {},
                                                group=neuron.id, **sub))
        signs = {"h1": (1, 1), "h2": (-1, -1), "h3": (1, -1), "h4": (-1, 1)}
        for h in signs:
            self.neurons.append(PrimitiveNeuron(f"{name}.{h}", "tanh", b, zero, {},
                                                group=neuron.id, **sub))
        self.neurons.append(PrimitiveNeuron(name, "tanh", bias, init, {}, group=neuron.id,
                                            **dict(common, doc=doc)))
        span = common["span"]
        inst = common["instance"]
        for h, (sx, sy) in signs.items():
            self.synapses.append(ResolvedSynapse(f"{name}.x", f"{name}.{h}",
                                                 w if sx > 0 else neg(w), 1, inst, span))
            self.synapses.append(ResolvedSynapse(f"{name}.y", f"{name}.{h}",
                                                 w if sy > 0 else neg(w), 1, inst, span))
        for h, sign in (("h1", 1), ("h2", 1), ("h3", -1), ("h4", -1)):
            self.synapses.append(ResolvedSynapse(f"{name}.{h}", name,
                                                 ow if sign > 0 else neg(ow), 1, inst, span))
        local = neuron.id
        scope.sources[local] = name
        for part in ("x", "y", "h1", "h2", "h3", "h4"):
            scope.sources[f"{local}.{part}"] = f"{name}.{part}"
        scope.targets[f"{local}.x"] = f"{name}.x"
        scope.targets[f"{local}.y"] = f"{name}.y"
        scope.notes[local] = f"{local!r} is a vrn neuron; synapses go to '{local}.x' or " \
                             f"'{local}.y'"

    def add_instance(self, inst: Instance, node: Node, path: tuple, prefix: str, parent: str,
                     params: Mapping[str, tuple], defs: dict[str, _ModuleDef], scope: _Scope,
                     stack: tuple[str, ...]) -> None:
        span = node.at(path + ("id",))[0]
        if not self.claim(scope, inst.id, span):
            return
        mdef = defs.get(inst.module)
        if mdef is None:
            self.diag.error("unknown-module", f"no module named {inst.module!r}",
                            node.at(path + ("module",))[0],
                            hint=did_you_mean(inst.module, defs) or "declare it under 'modules:'")
            return
        if mdef.key in stack:
            self.diag.error("module-cycle", f"module {inst.module!r} instantiates itself "
                            "(directly or through other modules)", node.at(path + ("module",))[0])
            return
        # parameters: overrides are evaluated in the parent's scope, defaults in the module's
        mparams: dict[str, tuple] = {}
        overrides = dict(inst.parameters)
        for key in overrides:
            if key not in mdef.body.parameters:
                self.diag.error("unknown-parameter", f"module {inst.module!r} has no parameter "
                                f"{key!r}", node.key_at(path + ("parameters", key)),
                                hint=did_you_mean(key, mdef.body.parameters) or
                                "this module takes no parameters")
        values: dict[str, float] = {}
        ok = True
        for key, raw in mdef.body.parameters.items():
            if key in overrides:
                v = self.value(overrides[key], params, node, path + ("parameters", key),
                               f"parameter {key}")
            else:
                v = self.value(raw, mparams, mdef.node, ("parameters", key), f"parameter {key}")
            if v is None:
                ok = False
                continue
            mparams[key] = v.ir
            values[key] = v.value
        if not ok:
            return
        full = prefix + inst.id
        inner = self.expand(mdef.body, mdef.node, mdef.file, full + ".", full, inst.module,
                            mparams, stack + (mdef.key,))
        ports_in = self.ports(mdef, inner, "inputs")
        ports_out = self.ports(mdef, inner, "outputs")
        self.instances.append(InstanceInfo(full, inst.module, parent, values, ports_in, ports_out,
                                           span, inst.doc))
        for port, prim in ports_in.items():
            scope.targets[f"{inst.id}.{port}"] = prim
        for port, prim in ports_out.items():
            scope.sources[f"{inst.id}.{port}"] = prim
        scope.notes[inst.id] = f"{inst.id!r} is an instance of module {inst.module!r}; refer to " \
                               f"one of its ports as '{inst.id}.PORT'"

    def ports(self, mdef: _ModuleDef, inner: _Scope, kind: str) -> dict[str, str]:
        out: dict[str, str] = {}
        table = inner.targets if kind == "inputs" else inner.sources
        for port, ref in getattr(mdef.body, kind).items():
            prim = table.get(ref)
            if prim is None:
                self.diag.error("unknown-neuron", f"{kind} port {port!r} refers to {ref!r}, "
                                f"which module {mdef.name!r} does not declare",
                                mdef.node.at((kind, port))[0], hint=did_you_mean(ref, table))
                continue
            out[port] = prim
        return out

    def lookup(self, ref: str, scope: _Scope, role: str, node: Node, path: tuple) -> str | None:
        table = scope.sources if role == "source" else scope.targets
        if ref in table:
            return table[ref]
        span = node.at(path)[0]
        head, _, rest = ref.partition(".")
        if ref in scope.notes or (rest and head in scope.notes and
                                  any(k.startswith(head + ".") for k in table)):
            ports = sorted(k.split(".", 1)[1] for k in table if k.startswith(head + "."))
            what = "output" if role == "source" else "input"
            if ref in scope.notes:
                msg = scope.notes[ref]
            else:
                msg = f"{head!r} has no {what} port {rest!r}"
            self.diag.error("unknown-port", msg, span,
                            hint=(f"{what} ports: " + ", ".join(ports)) if ports else None)
            return None
        other = scope.targets if role == "source" else scope.sources
        if ref in other:
            self.diag.error("unknown-port", f"{ref!r} cannot be a synapse "
                            f"{'source' if role == 'source' else 'target'} "
                            f"(it is an {'input' if role == 'source' else 'output'} port)", span)
            return None
        self.diag.error("unknown-neuron", f"no neuron or port named {ref!r}", span,
                        hint=did_you_mean(ref, table))
        return None


def resolve(spec: NetworkSpec | ModuleSpec, node: Node, file: str) -> ResolvedNetwork:
    """Expand and resolve a parsed file; raises `NetspecError` with every problem found."""
    diag = Collector()
    r = _Resolver(diag)
    net_params: list[Parameter] = []
    scope_ir: dict[str, tuple] = {}
    is_module = isinstance(spec, ModuleSpec)
    for key, raw in spec.parameters.items():
        span = node.at(("parameters", key))[0]
        try:
            ir = expr.parse(raw) if isinstance(raw, str) else expr.constant(raw)
            value = expr.evaluate(ir, r.network_params)
        except expr.ExprError as exc:
            hint = None
            if exc.code == "undefined-parameter":
                name = sorted(expr.free_params(ir) - set(r.network_params))[0]
                hint = did_you_mean(name, r.network_params) or \
                    "parameters may only use parameters declared before them"
            diag.error(exc.code, f"parameter {key}: {exc.message}", span, hint=hint)
            continue
        r.network_params[key] = value
        scope_ir[key] = ("param", key)
        net_params.append(Parameter(key, ir, value, span))
    rate = 1.0
    if isinstance(spec, NetworkSpec):
        v = r.value(spec.rate_hz, scope_ir, node, ("rate_hz",), "rate_hz")
        if v is not None:
            if v.value <= 0:
                diag.error("bad-value", f"rate_hz must be positive, got {v.value:g}",
                           node.at(("rate_hz",))[0])
            rate = v.value
    top = r.expand(spec, node, file, "", "", spec.module if is_module else None, scope_ir,
                   (str(Path(file).resolve()),))
    behaviours: dict[str, dict[str, float]] = {}
    docs: dict[str, str | None] = {}
    directions: dict[str, int] = {}
    if isinstance(spec, ModuleSpec):
        mdef = _ModuleDef(spec.module, spec, node, file, file)
        r.ports(mdef, top, "inputs")
        r.ports(mdef, top, "outputs")
    else:
        for bname, beh in spec.behaviours.items():
            values: dict[str, float] = {}
            for ref, raw in beh.inputs.items():
                path = ("behaviours", bname, "inputs", ref)
                prim = top.targets.get(ref)
                if prim is None:
                    diag.error("unknown-neuron", f"behaviour {bname!r}: no neuron named {ref!r}",
                               node.key_at(path), hint=did_you_mean(ref, top.targets))
                    continue
                v = r.value(raw, scope_ir, node, path, f"behaviour {bname}")
                if v is not None:
                    values[prim] = v.value
            behaviours[bname] = values
            docs[bname] = beh.description
            directions[bname] = 1 if beh.direction == "forward" else -1
        if spec.default_behaviour is not None and spec.default_behaviour not in spec.behaviours:
            diag.error("unknown-behaviour", f"default_behaviour {spec.default_behaviour!r} is not "
                       "declared", node.at(("default_behaviour",))[0],
                       hint=did_you_mean(spec.default_behaviour, spec.behaviours))
    robot, switches, tunable = None, (), ()
    if isinstance(spec, NetworkSpec):
        robot = _robot(spec, node, file, top, r, scope_ir, diag)
        switches = _switches(spec, node, r, scope_ir, diag)
        tunable = _tunable(spec, node, r, diag)
    for n in r.neurons:
        for what, v in (("bias", n.bias), ("init", n.init)):
            if not math.isfinite(v.value):
                diag.error("not-finite", f"{n.name}: {what} is not finite", n.span)
    diag.raise_if_errors()
    name = spec.module if isinstance(spec, ModuleSpec) else spec.name
    return ResolvedNetwork(
        name=name, file=file, rate_hz=rate, parameters=tuple(net_params),
        neurons=tuple(r.neurons), synapses=tuple(r.synapses), instances=tuple(r.instances),
        behaviours=behaviours, behaviour_docs=docs, behaviour_direction=directions,
        default_behaviour=getattr(spec, "default_behaviour", None), is_module=is_module,
        robot=robot, switches=switches, tunable=tunable)


def _robot(spec, node, file, top, r, scope_ir, diag) -> RobotMap | None:
    if spec.robot is None:
        return None
    rb = spec.robot
    motors = []
    for ref, mb in rb.motors.items():
        path = ("robot", "motors", ref)
        prim = top.sources.get(ref)
        if prim is None:
            diag.error("unknown-neuron", f"robot.motors: no neuron named {ref!r}",
                       node.key_at(path), hint=did_you_mean(ref, top.sources))
            continue
        lo = r.value(mb.range_deg[0], scope_ir, node, path + ("range_deg", 0), "range_deg")
        hi = r.value(mb.range_deg[1], scope_ir, node, path + ("range_deg", 1), "range_deg")
        if lo is None or hi is None:
            continue
        if not lo.value < hi.value:
            diag.error("bad-value", f"robot.motors.{ref}: range_deg [{lo.value:g}, {hi.value:g}] "
                       "needs min < max", node.at(path + ("range_deg",))[0])
            continue
        motors.append(MotorMap(prim, mb.actuator, lo.value, hi.value, mb.sign,
                               node.at(path + ("actuator",))[0]))
    bound = {m.neuron for m in motors}
    for n in r.neurons:
        if n.role == "motor" and n.name not in bound:
            diag.error("unbound-motor", f"motor neuron {n.name!r} has no actuator under "
                       "robot.motors", n.span,
                       hint="bind it, or drop 'role: motor' if it drives nothing")
    signals = []
    for name, sb in rb.signals.items():
        v = r.value(sb.lowpass, scope_ir, node, ("robot", "signals", name, "lowpass"), "lowpass")
        if v is None:
            continue
        if not 0 < v.value <= 1:
            diag.error("bad-value", f"robot.signals.{name}.lowpass must be in (0, 1], got "
                       f"{v.value:g}", node.at(("robot", "signals", name, "lowpass"))[0])
        signals.append(SignalMap(name, sb.sensor, sb.transform, v.value,
                                 node.at(("robot", "signals", name, "sensor"))[0]))
    inputs = {}
    names = {s_.name for s_ in signals}
    for ref, sig in rb.inputs.items():
        prim = top.targets.get(ref)
        if prim is None:
            diag.error("unknown-neuron", f"robot.inputs: no neuron named {ref!r}",
                       node.key_at(("robot", "inputs", ref)), hint=did_you_mean(ref, top.targets))
        elif sig not in names:
            diag.error("unknown-signal", f"robot.inputs.{ref}: no signal named {sig!r}",
                       node.at(("robot", "inputs", ref))[0], hint=did_you_mean(sig, names))
        else:
            inputs[prim] = sig
    model_dir = str((Path(file).parent / rb.model).resolve())
    if not Path(model_dir, "scene.xml").is_file():
        diag.error("model-not-found", f"robot.model {rb.model!r}: no scene.xml in {model_dir}",
                   node.at(("robot", "model"))[0])
    return RobotMap(model_dir, tuple(motors), tuple(signals), inputs, node.at(("robot",))[0])


def _switches(spec, node, r, scope_ir, diag) -> tuple[SwitchRule, ...]:
    out = []
    signals = set(spec.robot.signals) if spec.robot else set()
    for i, sw in enumerate(spec.switches):
        path = ("switches", i)
        ok = True
        for key, name in (("from", sw.from_), ("to", sw.to)):
            if name not in spec.behaviours:
                diag.error("unknown-behaviour", f"switches[{i}].{key}: no behaviour {name!r}",
                           node.at(path + (key,))[0], hint=did_you_mean(name, spec.behaviours))
                ok = False
        if sw.signal not in signals:
            diag.error("unknown-signal", f"switches[{i}].signal: no signal {sw.signal!r} under "
                       "robot.signals", node.at(path + ("signal",))[0],
                       hint=did_you_mean(sw.signal, signals))
            ok = False
        limits = {}
        for key in ("above", "below"):
            raw = getattr(sw, key)
            if raw is not None:
                v = r.value(raw, scope_ir, node, path + (key,), key)
                ok = ok and v is not None
                limits[key] = v.value if v is not None else None
        if ok:
            out.append(SwitchRule(sw.from_, sw.to, sw.signal, limits.get("above"),
                                  limits.get("below"), sw.for_steps, node.at(path)[0]))
    return tuple(out)


def _tunable(spec, node, r, diag) -> tuple[TunableParameter, ...]:
    out = []
    for name, t in spec.tunable.items():
        span = node.key_at(("tunable", name))
        if name not in r.network_params:
            diag.error("undefined-parameter", f"tunable: no parameter named {name!r}", span,
                       hint=did_you_mean(name, r.network_params))
            continue
        value = r.network_params[name]
        if not t.min <= value <= t.max:
            diag.error("bad-value", f"tunable {name}: its value {value:g} is outside "
                       f"[{t.min:g}, {t.max:g}]", span)
            continue
        out.append(TunableParameter(name, t.min, t.max, span))
    return tuple(out)
