"""The sections of a network file beyond the neurons: `robot:`, `switches:`, `tunable:`.

Contract: each function takes the validated spec, its source tree, the resolver (for values
and the names in scope) and the collector, and returns frozen `ir` records; every problem is
reported at its line:col and none stops the others. Called by `resolve` only.
"""

from __future__ import annotations

from pathlib import Path

from ..diagnostics import Collector, did_you_mean
from ..ir import MotorMap, Objective, RobotMap, SignalMap, SwitchRule, TunableParameter
from .source import Node
from .spec import NetworkSpec


def robot(spec: NetworkSpec, node: Node, file: str, top, r, scope_ir, diag: Collector
          ) -> RobotMap | None:
    """`robot:` -> the binding's records (checked against the model later, at `run`)."""
    if spec.robot is None:
        return None
    rb = spec.robot
    motors = []
    for ref, mb in rb.motors.items():
        path = ("robot", "motors", ref)
        prim = top.sources.get(ref)
        if prim is None:
            diag.error("unknown-neuron", f"robot.motors: no neuron named {ref!r}",
                       node.key_at(path), hint=lambda: did_you_mean(ref, top.sources))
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
                       node.key_at(("robot", "inputs", ref)), hint=lambda: did_you_mean(ref, top.targets))
        elif sig not in names:
            diag.error("unknown-signal", f"robot.inputs.{ref}: no signal named {sig!r}",
                       node.at(("robot", "inputs", ref))[0], hint=lambda: did_you_mean(sig, names))
        else:
            inputs[prim] = sig
    found, why = r.roots.find(Path(file).parent, rb.model)
    model_dir = str(found) if found is not None else str(Path(file).parent / rb.model)
    if why is not None:
        diag.error("model-outside", f"robot.model {rb.model!r} refused: {why}",
                   node.at(("robot", "model"))[0])
    elif found is None or not (found / "scene.xml").is_file():
        diag.error("model-not-found", f"robot.model {rb.model!r}: no scene.xml in {model_dir}",
                   node.at(("robot", "model"))[0])
    return RobotMap(model_dir, tuple(motors), tuple(signals), inputs, node.at(("robot",))[0])


def switches(spec: NetworkSpec, node: Node, r, scope_ir, diag: Collector
             ) -> tuple[SwitchRule, ...]:
    """`switches:` -> switching rules over declared behaviours and signals."""
    out = []
    signals = set(spec.robot.signals) if spec.robot else set()
    for i, sw in enumerate(spec.switches):
        path = ("switches", i)
        ok = True
        for key, name in (("from", sw.from_), ("to", sw.to)):
            if name not in spec.behaviours:
                diag.error("unknown-behaviour", f"switches[{i}].{key}: no behaviour {name!r}",
                           node.at(path + (key,))[0], hint=lambda: did_you_mean(name, spec.behaviours))
                ok = False
        if sw.signal not in signals:
            diag.error("unknown-signal", f"switches[{i}].signal: no signal {sw.signal!r} under "
                       "robot.signals", node.at(path + ("signal",))[0],
                       hint=lambda: did_you_mean(sw.signal, signals))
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


def objectives(spec: NetworkSpec, node: Node) -> tuple[Objective, ...]:
    """`objectives:` -> named scores for `netspec tune`; their metric names are checked when a
    search starts (the metrics a trial has depend on the robot model)."""
    return tuple(Objective(name, e.ir, str(e), node.at(("objectives", name))[0])
                 for name, e in spec.objectives.items())


def tunable(spec: NetworkSpec, node: Node, r, diag: Collector) -> tuple[TunableParameter, ...]:
    """`tunable:` -> the parameters `netspec tune` may change, each inside its range."""
    out = []
    for name, t in spec.tunable.items():
        span = node.key_at(("tunable", name))
        if name not in r.network_params:
            diag.error("undefined-parameter", f"tunable: no parameter named {name!r}", span,
                       hint=lambda: did_you_mean(name, r.network_params))
            continue
        value = r.network_params[name]
        if not t.min <= value <= t.max:
            diag.error("bad-value", f"tunable {name}: its value {value:g} is outside "
                       f"[{t.min:g}, {t.max:g}]", span)
            continue
        out.append(TunableParameter(name, t.min, t.max, span))
    return tuple(out)
