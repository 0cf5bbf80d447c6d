"""Stage 3, resolve: a validated spec -> a flat network of primitive neurons and synapses.

Contract:
  * takes a `NetworkSpec` (or a `ModuleSpec`, checked as if instantiated with its defaults),
    its `Node` tree (for positions) and its path; returns a frozen `ir.ResolvedNetwork`;
  * expands every module instance (recursively, modules found by `modules.ModuleLoader`) to
    primitive neurons named `instance.neuron`, and every compound neuron (a type with
    `expand`, e.g. `vrn`) to the primitives its type file describes;
  * resolves every reference (synapse ends, ports, behaviour inputs) and every parameter; each
    numeric value becomes expression IR over the *network's* parameters only (module
    parameters are substituted away), plus its value at the default parameters; each
    neuron's fields are checked by its type (`NeuronType.validate`);
  * reports every problem it finds (unknown names with a did-you-mean, duplicate ids, unknown
    ports, undefined parameters, module cycles, non-finite values) in one `NetworkError`;
  * the `robot:`, `switches:` and `tunable:` sections are resolved by `sections`.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from .. import expr, neurons
from ..diagnostics import Collector, SourceSpan, did_you_mean
from ..ir import InstanceInfo, Parameter, PrimitiveNeuron, ResolvedNetwork, ResolvedSynapse, Value
from . import projections, sections
from .modules import ModuleDef, ModuleLoader, Roots
from .source import Node
from .spec import Instance, ModuleSpec, NetworkSpec

MAX_NEURONS = 1_000_000     # a network may expand to at most this many primitive neurons ...
MAX_SYNAPSES = 10_000_000   # ... and synapses: nested instances grow geometrically


@dataclass
class Scope:
    """Names visible in one body: what can be a synapse source and what can be a target."""

    sources: dict[str, str] = field(default_factory=dict)
    targets: dict[str, str] = field(default_factory=dict)
    ids: dict[str, SourceSpan | None] = field(default_factory=dict)
    notes: dict[str, str] = field(default_factory=dict)  # ref -> why it cannot be used
    broken: set[str] = field(default_factory=set)  # instances of modules that failed to load
    populations: dict[str, list[str]] = field(default_factory=dict)  # id -> its neurons


class Resolver:
    def __init__(self, diag: Collector, roots: Roots):
        self.diag = diag
        self.roots = roots
        self.neurons: list[PrimitiveNeuron] = []
        self.synapses: list[ResolvedSynapse] = []
        self.instances: list[InstanceInfo] = []
        self.modules = ModuleLoader(roots)
        self.network_params: dict[str, float] = {}
        self.used: set[str] = set()  # network parameters some value refers to
        self.dt = 1.0
        self.sizes: dict[str, int] = {}  # module file -> estimated neurons per instance
        self.stopped = False             # past the size limits: expand nothing more

    # values ------------------------------------------------------------------------------
    def value(self, raw: expr.Expr, scope: Mapping[str, tuple], node: Node, path: tuple,
              what: str) -> Value | None:
        """A spec's expression in `scope` (parameter name -> IR over network parameters)."""
        span = node.at(path)[0]
        missing = raw.free - set(scope)
        if missing:
            name = sorted(missing)[0]
            self.diag.error("undefined-parameter", f"{what}: undefined parameter {name!r}", span,
                            hint=lambda: did_you_mean(name, scope) or "declare it under 'parameters:'")
            return None
        ir = expr.substitute(raw.ir, scope)
        terms, nesting = expr.measure(ir)
        if terms > expr.MAX_TERMS or nesting > expr.MAX_NESTING:
            self.diag.error("too-complex", f"{what}: with the module parameters it uses "
                            f"substituted, this value is an expression of {terms} terms nested "
                            f"{nesting} deep (limits {expr.MAX_TERMS} and {expr.MAX_NESTING})",
                            span, hint="define the chain as network parameters, or simplify it")
            return None
        self.used |= expr.free_params(ir)
        try:
            value = expr.evaluate(ir, self.network_params)
        except expr.ExprError as exc:
            self.diag.error(exc.code, f"{what}: {exc.message}", span)
            return None
        return Value(ir, value)

    # bodies ------------------------------------------------------------------------------
    def expand(self, body: Any, node: Node, file: str, prefix: str, instance: str,
               module: str | None, params: Mapping[str, tuple], stack: tuple[str, ...]
               ) -> Scope:
        scope = Scope()
        defs = self.modules.definitions(body, node, file, self.diag)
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
        for i, proj in enumerate(getattr(body, "projections", ())):
            projections.connect(self, proj, node, ("projections", i), file, instance, params,
                                scope)
        return scope

    def size_of(self, mdef: ModuleDef, depth: int = 0) -> int:
        """About how many neurons one instance of a module expands to (memoized per module
        file), so a geometric blow-up is refused before it is built."""
        if mdef.key in self.sizes:
            return self.sizes[mdef.key]
        self.sizes[mdef.key] = 0  # a cycle counts nothing here; it is reported where met
        body = mdef.body
        total = sum((n.count or 1) * (8 if neurons.get(n.type).compound else 1)
                    for n in body.neurons)
        if body.instances and depth < 64:
            defs = self.modules.definitions(body, mdef.node, mdef.file, self.diag)
            for inst in body.instances:
                sub = defs.get(inst.module)
                if sub is not None:
                    total += self.size_of(sub, depth + 1)
                if total > MAX_NEURONS:
                    break
        self.sizes[mdef.key] = min(total, MAX_NEURONS + 1)
        return self.sizes[mdef.key]

    def over_limit(self, mdef: ModuleDef, span) -> bool:
        """Refuse (once) an instance that would take the network past MAX_NEURONS neurons or
        MAX_SYNAPSES synapses; after that every instance is skipped silently."""
        if self.stopped:
            return True
        size = self.size_of(mdef)
        if len(self.neurons) + size > MAX_NEURONS or len(self.synapses) > MAX_SYNAPSES:
            self.diag.error("too-large", f"this instance expands to about {size} neurons; the "
                            f"network would pass {MAX_NEURONS} neurons or {MAX_SYNAPSES} "
                            "synapses", span,
                            hint="module instances nested many levels multiply the neurons")
            self.stopped = True
        return self.stopped

    def claim(self, scope: Scope, ident: str, span: SourceSpan | None) -> bool:
        if ident in scope.ids:
            first = scope.ids[ident]
            where = f" (first declared at line {first.line})" if first else ""
            self.diag.error("duplicate-id", f"id {ident!r} is declared twice{where}", span)
            return False
        scope.ids[ident] = span
        return True

    def fields(self, neuron: Any, ntype: neurons.NeuronType, node: Node, path: tuple,
               params: Mapping[str, tuple]) -> dict[str, Value | str] | None:
        """The type's own fields of one neuron, evaluated (None if one is wrong)."""
        values: dict[str, Value | str] = {}
        ok = True
        for f in ntype.fields:
            raw = getattr(neuron, f.name)
            if raw is None:
                continue
            if f.kind == "choice":
                values[f.name] = raw
            elif f.kind == "pair":
                for k, part in enumerate(f.parts):
                    v = self.value(raw[k], params, node, path + (f.name, k), f.name)
                    ok = ok and v is not None
                    values[part] = v
            else:
                v = self.value(raw, params, node, path + (f.name,), f.name)
                ok = ok and v is not None
                values[f.name] = v
        return values if ok else None

    def add_neuron(self, neuron: Any, node: Node, path: tuple, prefix: str, instance: str,
                   module: str | None, params: Mapping[str, tuple], scope: Scope) -> None:
        """One neuron, or a population of `count` alike (their fields evaluated once)."""
        span = node.at(path + ("id",))[0]
        if not self.claim(scope, neuron.id, span):
            return
        ntype = neurons.get(neuron.type)
        if neuron.count is not None and ntype.compound:
            self.diag.error("bad-value", f"count: a {neuron.type} population is not supported "
                            "(compound types are one neuron each)", node.at(path + ("count",))[0])
            return
        bias = self.value(neuron.bias, params, node, path + ("bias",), "bias")
        init = self.value(neuron.init, params, node, path + ("init",), "init")
        values = self.fields(neuron, ntype, node, path, params)
        if bias is None or init is None or values is None:
            return
        common = dict(instance=instance, module=module, span=span)
        if ntype.compound:
            self.add_compound(ntype, neuron, prefix + neuron.id, bias, init, values, scope,
                              common)
            return
        plain = {k: (v.value if isinstance(v, Value) else v) for k, v in values.items()}
        problems = ntype.validate(plain, init.value, self.dt)
        for key, message in problems:
            self.diag.error("bad-value", message, node.at(path + (key,))[0])
        if problems:
            return
        if neuron.count is not None and len(self.neurons) + neuron.count > MAX_NEURONS:
            self.diag.error("too-large", f"count: the network would pass {MAX_NEURONS} "
                            "neurons", node.at(path + ("count",))[0])
            return
        locals_ = [neuron.id] if neuron.count is None else \
            [f"{neuron.id}[{k}]" for k in range(neuron.count)]
        for local in locals_:
            name = prefix + local
            self.neurons.append(PrimitiveNeuron(name, neuron.type, bias, init, values,
                                                neuron.role, neuron.doc, group=None, **common))
            scope.sources[local] = name
            scope.targets[local] = name
        if neuron.count is not None:
            scope.populations[neuron.id] = [prefix + m for m in locals_]
            scope.notes[neuron.id] = (f"{neuron.id!r} is a population of {neuron.count}; refer "
                                      f"to one neuron as '{neuron.id}[k]', or connect it whole "
                                      "under 'projections:'")

    def add_compound(self, ntype: neurons.NeuronType, neuron: Any, name: str, bias: Value,
                     init: Value, values: Mapping[str, Value], scope: Scope,
                     common: dict) -> None:
        expansion = ntype.expand(values, bias)
        zero = Value.of(0.0)

        def full(local: str) -> str:
            return f"{name}.{local}" if local else name

        for local, kind, b, p in expansion.neurons:
            own = local == ""
            self.neurons.append(PrimitiveNeuron(
                full(local), kind, b, init if own else zero, dict(p),
                neuron.role if own else None, neuron.doc if own else None,
                group=neuron.id, **common))
        for pre, post, w in expansion.synapses:
            self.synapses.append(ResolvedSynapse(full(pre), full(post), w, 1,
                                                 common["instance"], common["span"]))
        local_id = neuron.id
        scope.sources[local_id] = name
        for local, *_ in expansion.neurons:
            if local:
                scope.sources[f"{local_id}.{local}"] = full(local)
        for target in expansion.targets:
            scope.targets[f"{local_id}.{target}"] = full(target)
        ports = " or ".join(f"'{local_id}.{t}'" for t in expansion.targets)
        scope.notes[local_id] = f"{local_id!r} is a {neuron.type} neuron; synapses go to {ports}"

    def add_instance(self, inst: Instance, node: Node, path: tuple, prefix: str, parent: str,
                     params: Mapping[str, tuple], defs: dict[str, ModuleDef], scope: Scope,
                     stack: tuple[str, ...]) -> None:
        span = node.at(path + ("id",))[0]
        if not self.claim(scope, inst.id, span):
            return
        if inst.module in defs and defs[inst.module] is None:
            scope.broken.add(inst.id)  # its module's file failed: reported once, at `file:`
            return
        mdef = defs.get(inst.module)
        if mdef is None:
            self.diag.error("unknown-module", f"no module named {inst.module!r}",
                            node.at(path + ("module",))[0],
                            hint=lambda: did_you_mean(inst.module, defs) or "declare it under 'modules:'")
            return
        if mdef.key in stack:
            self.diag.error("module-cycle", f"module {inst.module!r} instantiates itself "
                            "(directly or through other modules)", node.at(path + ("module",))[0])
            return
        if self.over_limit(mdef, span):
            return
        # parameters: overrides are evaluated in the parent's scope, defaults in the module's
        mparams: dict[str, tuple] = {}
        overrides = dict(inst.parameters)
        for key in overrides:
            if key not in mdef.body.parameters:
                self.diag.error("unknown-parameter", f"module {inst.module!r} has no parameter "
                                f"{key!r}", node.key_at(path + ("parameters", key)),
                                hint=lambda: did_you_mean(key, mdef.body.parameters) or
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

    def ports(self, mdef: ModuleDef, inner: Scope, kind: str) -> dict[str, str]:
        out: dict[str, str] = {}
        table = inner.targets if kind == "inputs" else inner.sources
        for port, ref in getattr(mdef.body, kind).items():
            prim = table.get(ref)
            if prim is None:
                self.diag.error("unknown-neuron", f"{kind} port {port!r} refers to {ref!r}, "
                                f"which module {mdef.name!r} does not declare",
                                mdef.node.at((kind, port))[0], hint=lambda: did_you_mean(ref, table))
                continue
            out[port] = prim
        return out

    def lookup(self, ref: str, scope: Scope, role: str, node: Node, path: tuple) -> str | None:
        table = scope.sources if role == "source" else scope.targets
        if ref in table:
            return table[ref]
        span = node.at(path)[0]
        head, _, rest = ref.partition(".")
        if head in scope.broken:
            return None  # a port of an instance whose module failed to load: no second error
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
                        hint=lambda: did_you_mean(ref, table))
        return None


def _network_parameters(spec, node: Node, r: Resolver, diag: Collector
                        ) -> tuple[list[Parameter], dict[str, tuple]]:
    params: list[Parameter] = []
    scope: dict[str, tuple] = {}
    for key, raw in spec.parameters.items():
        span = node.at(("parameters", key))[0]
        try:
            value = expr.evaluate(raw.ir, r.network_params)
        except expr.ExprError as exc:
            hint = None
            if exc.code == "undefined-parameter":
                name = sorted(raw.free - set(r.network_params))[0]
                hint = did_you_mean(name, r.network_params) or \
                    "parameters may only use parameters declared before them"
            diag.error(exc.code, f"parameter {key}: {exc.message}", span, hint=hint)
            continue
        r.network_params[key] = value
        r.used |= raw.free
        scope[key] = ("param", key)
        params.append(Parameter(key, raw.ir, value, span))
    return params, scope


def _behaviours(spec: NetworkSpec, node: Node, top: Scope, r: Resolver,
                scope: Mapping[str, tuple], diag: Collector):
    behaviours: dict[str, dict[str, float]] = {}
    docs: dict[str, str | None] = {}
    directions: dict[str, int] = {}
    for bname, beh in spec.behaviours.items():
        values: dict[str, float] = {}
        for ref, raw in beh.inputs.items():
            path = ("behaviours", bname, "inputs", ref)
            prim = top.targets.get(ref)
            if prim is None:
                diag.error("unknown-neuron", f"behaviour {bname!r}: no neuron named {ref!r}",
                           node.key_at(path), hint=lambda: did_you_mean(ref, top.targets))
                continue
            v = r.value(raw, scope, node, path, f"behaviour {bname}")
            if v is not None:
                values[prim] = v.value
        behaviours[bname] = values
        docs[bname] = beh.description
        directions[bname] = 1 if beh.direction == "forward" else -1
    if spec.default_behaviour is not None and spec.default_behaviour not in spec.behaviours:
        diag.error("unknown-behaviour", f"default_behaviour {spec.default_behaviour!r} is not "
                   "declared", node.at(("default_behaviour",))[0],
                   hint=lambda: did_you_mean(spec.default_behaviour, spec.behaviours))
    return behaviours, docs, directions


def resolve(spec: NetworkSpec | ModuleSpec, node: Node, file: str) -> ResolvedNetwork:
    """Expand and resolve a parsed file; raises `NetworkError` with every problem found."""
    diag = Collector()
    r = Resolver(diag, Roots.of(file))
    is_module = isinstance(spec, ModuleSpec)
    net_params, scope = _network_parameters(spec, node, r, diag)
    rate = 1.0
    if isinstance(spec, NetworkSpec):
        v = r.value(spec.rate_hz, scope, node, ("rate_hz",), "rate_hz")
        if v is not None:
            if v.value <= 0:
                diag.error("bad-value", f"rate_hz must be positive, got {v.value:g}",
                           node.at(("rate_hz",))[0], path="rate_hz")
            else:
                rate = v.value
    r.dt = 1.0 / rate
    top = r.expand(spec, node, file, "", "", spec.module if is_module else None, scope,
                   (str(Path(file).resolve()),))
    behaviours, docs, directions = {}, {}, {}
    robot, switches, tunable, objectives = None, (), (), ()
    if isinstance(spec, ModuleSpec):
        mdef = ModuleDef(spec.module, spec, node, file, file)
        r.ports(mdef, top, "inputs")
        r.ports(mdef, top, "outputs")
    else:
        behaviours, docs, directions = _behaviours(spec, node, top, r, scope, diag)
        robot = sections.robot(spec, node, file, top, r, scope, diag)
        switches = sections.switches(spec, node, r, scope, diag)
        tunable = sections.tunable(spec, node, r, diag)
        objectives = sections.objectives(spec, node)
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
        robot=robot, switches=switches, tunable=tunable, objectives=objectives,
        used_parameters=frozenset(r.used))
