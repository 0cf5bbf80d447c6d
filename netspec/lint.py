"""Lint: warnings for networks that are valid but likely wrong.

Contract: `lint(loaded)` takes a fully loaded (valid) network and returns `Diagnostic`s of
severity "warning" (and "note" for facts worth knowing, such as an oscillator's period). It
never raises for a valid network and never changes what `check` reports. Checks:

  unreachable-neuron   no synapse reaches it, it is not an input, and its bias is 0
  dead-end-neuron      it feeds nothing and is not a motor (or an `output`)
  motor-unreachable    a motor neuron with no path from an input or an oscillator
  unused-parameter     a parameter nothing uses
  unused-module        a module declared but never instantiated
  no-oscillation       a 2-neuron loop (an oscillator by its shape) that settles when run alone
  oscillator-period    (note) the period such a loop has when run alone
  threshold-unreached  a threshold_sawtooth whose input never crosses its threshold (the PCPG
                       pitfall: a threshold above the amplitude of the signal feeding it)
  mirror-asymmetry     left/right mirrored neurons (FL_x / FR_x, *_L / *_R, left / right)
                       whose incoming weights or biases differ
"""

from __future__ import annotations

import re

import networkx as nx
import numpy as np

from . import expr
from .diagnostics import Diagnostic
from .engine import Engine
from .load import Loaded

SIM_STEPS = 600


def lint(loaded: Loaded) -> list[Diagnostic]:
    net, g, comp = loaded.resolved, loaded.graph.graph, loaded.compiled
    out: list[Diagnostic] = []
    top_inst = {i.path: i for i in net.instances}

    def where(neuron):
        """Point at the neuron, or at the top-level instance that holds it."""
        if neuron.instance:
            inst = top_inst.get(neuron.instance.split(".")[0])
            return inst.span if inst else neuron.span
        return neuron.span

    def warn(code, msg, span, hint=None, severity="warning"):
        out.append(Diagnostic(code, msg, span, hint=hint, severity=severity))

    # reachability (a module file's ports are connected by whoever instantiates it) ----------
    ports_in = set(getattr(loaded.spec, "inputs", {}).values()) if net.is_module else set()
    ports_out = set(getattr(loaded.spec, "outputs", {}).values()) if net.is_module else set()
    for n in net.neurons:
        if (g.in_degree(n.name) == 0 and n.role != "input" and n.bias.value == 0
                and n.name not in ports_in):
            warn("unreachable-neuron", f"nothing reaches {n.name!r} (no incoming synapse, no "
                 "bias, not an input): its output stays at its init", where(n))
        if g.out_degree(n.name) == 0 and n.role not in ("motor", "output") \
                and n.name not in ports_out:
            what = f" (an output of instance {n.instance!r})" if n.instance else ""
            warn("dead-end-neuron", f"{n.name!r}{what} feeds nothing", where(n),
                 hint="connect it, or mark it 'role: motor' if it drives the robot")
    oscillators = set()
    for comp_nodes in nx.strongly_connected_components(g):
        if len(comp_nodes) > 1 or any(g.has_edge(v, v) for v in comp_nodes):
            oscillators |= comp_nodes
    sources = {n.name for n in net.neurons if n.role == "input"} | oscillators
    for n in net.neurons:
        if n.role == "motor" and not (nx.ancestors(g, n.name) & sources):
            warn("motor-unreachable", f"motor neuron {n.name!r} has no path from an input or an "
                 "oscillator", where(n))

    # parameters and modules ----------------------------------------------------------------
    used: set[str] = set()
    for n in net.neurons:
        for v in (n.bias, n.init, *n.params.values()):
            used |= expr.free_params(v.ir)
    for s in net.synapses:
        used |= expr.free_params(s.weight.ir)
    for p in net.parameters:
        used |= expr.free_params(p.definition)
    raw_values = []  # numbers used outside the neurons: switch thresholds, binding ranges
    spec = loaded.spec
    for sw in getattr(spec, "switches", []):
        raw_values += [sw.above, sw.below]
    robot = getattr(spec, "robot", None)
    if robot is not None:
        raw_values += [v for m in robot.motors.values() for v in m.range_deg]
        raw_values += [s.lowpass for s in robot.signals.values()]
    for inst in spec.instances:
        raw_values += list(inst.parameters.values())
    for raw in raw_values:
        if isinstance(raw, str):
            used |= expr.free_params(expr.parse(raw))
    for p in net.parameters:
        if p.name not in used:
            warn("unused-parameter", f"parameter {p.name!r} is not used", p.span)
    instantiated = {i.module for i in loaded.spec.instances}
    for name in loaded.spec.modules:
        if name not in instantiated:
            warn("unused-module", f"module {name!r} is declared but never instantiated",
                 loaded.node.key_at(("modules", name)))

    # oscillators run alone -----------------------------------------------------------------
    index = comp.index
    for comp_nodes in nx.strongly_connected_components(g):
        if len(comp_nodes) != 2:
            continue
        names = sorted(comp_nodes, key=lambda m: index[m])
        neurons = [net.neuron(m) for m in names]
        if any(n.type not in ("tanh", "linear") or "clip_lo" in n.params for n in neurons):
            continue
        k = [index[m] for m in names]
        W = comp.W[np.ix_(k, k)]
        b = comp.W[k, comp.n]
        o = comp.init[k].copy()
        if not o.any():
            o[0] = 0.1  # a kick: a loop started at rest stays at rest
        tanh = [n.type == "tanh" for n in neurons]
        xs = np.empty(3000)
        for t in range(3000):
            a = W @ o + b
            o = np.where(tanh, np.tanh(a), a)
            if not np.isfinite(o).all() or np.abs(o).max() > 1e6:
                break
            xs[t] = o[0]
        else:
            tail = xs[2000:]
            span = where(neurons[0])
            label = " and ".join(names)
            if tail.max() - tail.min() < 1e-3:
                warn("no-oscillation", f"{label} form a loop but do not oscillate: run alone "
                     f"they settle at {tail[-1]:.3g}", span,
                     hint="for an SO(2) oscillator the weight matrix needs a gain above 1 and "
                          "a rotation (e.g. 1.4 self, +-(0.18 + MI) cross)")
            else:
                mid = (tail.max() + tail.min()) / 2
                ups = np.where((tail[:-1] < mid) & (tail[1:] >= mid))[0]
                if len(ups) >= 2:
                    period = float(np.mean(np.diff(ups)))
                    secs = "" if net.is_module else \
                        f" = {period / net.rate_hz:.2f} s at {net.rate_hz:g} Hz"
                    warn("oscillator-period", f"{label} oscillate (run alone) with period "
                         f"{period:.1f} steps{secs}, amplitude "
                         f"{(tail.max() - tail.min()) / 2:.3f}", span, severity="note")

    # thresholds against the signals that feed them -----------------------------------------------
    s0, s1 = comp.groups["threshold_sawtooth"]
    if s1 > s0 and not comp.levels and not ports_in:
        behaviour = comp.behaviours.get(comp.default_behaviour or "", {})
        trace = Engine(comp, inputs=behaviour).run(SIM_STEPS)
        engine_order = np.empty_like(trace)
        engine_order[:, list(comp.declared)] = trace
        ext = np.zeros(comp.n)
        for name, v in behaviour.items():
            ext[index[name]] += v
        state = np.hstack([engine_order[:-1], np.ones((SIM_STEPS, 1))])
        act = state @ comp.W[s0:s1].T + ext[s0:s1]
        for k in range(s1 - s0):
            n = net.neuron(comp.names[s0 + k])
            th = comp.threshold[k]
            p = act[SIM_STEPS // 3:, k]
            if p.max() < th:
                warn("threshold-unreached", f"{n.name!r} never fires: its input peaks at "
                     f"{p.max():.3f}, below its threshold {th:g}", where(n),
                     hint="lower the threshold or raise the input's amplitude "
                          "(controller.md section 2: keep amplitude > threshold)")
            elif p.min() >= th:
                warn("threshold-unreached", f"{n.name!r} never falls below its threshold {th:g} "
                     f"(input stays >= {p.min():.3f})", where(n))

    # left/right mirrors ----------------------------------------------------------------------
    names = {n.name for n in net.neurons}
    incoming: dict[str, list[float]] = {n: [] for n in names}
    for s in net.synapses:
        incoming[s.post].append(round(s.weight.value, 9))
    for n in net.neurons:
        twin = mirror(n.name)
        if twin is None or twin not in names or twin < n.name:
            continue
        other = net.neuron(twin)
        a, b = sorted(incoming[n.name]), sorted(incoming[twin])
        if a != b or round(n.bias.value, 9) != round(other.bias.value, 9):
            warn("mirror-asymmetry", f"{twin!r} and its mirror {n.name!r} differ: incoming "
                 f"weights {b} vs {a}, bias {other.bias.value:g} vs {n.bias.value:g}",
                 where(other), hint="intended? left and right legs usually mirror each other")
    return out


def mirror(name: str) -> str | None:
    """The left/right twin of a name (FL_BC <-> FR_BC, hip_L <-> hip_R), or None."""
    parts = re.split(r"([._])", name)
    for i, part in enumerate(parts):
        if part.lower() in ("left", "right"):
            swapped = {"left": "right", "right": "left"}[part.lower()]
            swapped = swapped.capitalize() if part[0].isupper() else swapped
        elif re.fullmatch(r"[A-Z]{0,2}[LR]", part):
            swapped = part[:-1] + {"L": "R", "R": "L"}[part[-1]]
        else:
            continue
        return "".join(parts[:i] + [swapped] + parts[i + 1:])
    return None
