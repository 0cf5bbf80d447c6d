"""Lint: warnings for networks that are valid but likely wrong.

Contract: `lint(network)` takes a loaded (valid) `Network` and returns `Diagnostic`s of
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
  tau-below-step       a leaky_tanh whose tau is shorter than the network step
  mirror-asymmetry     left/right mirrored neurons (FL_x / FR_x, *_L / *_R, left / right)
                       whose incoming weights or biases differ
The last-but-one two come from the neuron types themselves (`NeuronType.lint`): a plugin type
adds its own checks the same way.
"""

from __future__ import annotations

import re

import networkx as nx
import numpy as np

from .. import neurons
from ..diagnostics import Diagnostic
from ..engine import Engine
from ..pipeline import Network

SIM_STEPS = 600


def lint(network: Network) -> list[Diagnostic]:
    net, g, comp = network.resolved, network.graph.graph, network.compile()
    out: list[Diagnostic] = []
    top_inst = {i.path: i for i in net.instances}
    spec = network.spec

    def where(neuron):
        """Point at the neuron, or at the top-level instance that holds it."""
        if neuron.instance:
            inst = top_inst.get(neuron.instance.split(".")[0])
            return inst.span if inst else neuron.span
        return neuron.span

    def warn(code, msg, span, hint=None, severity="warning"):
        out.append(Diagnostic(code, msg, span, hint=hint, severity=severity))

    # reachability (a module file's ports are connected by whoever instantiates it) ----------
    ports_in = set(getattr(spec, "inputs", {}).values()) if net.is_module else set()
    ports_out = set(getattr(spec, "outputs", {}).values()) if net.is_module else set()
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
    components = list(nx.strongly_connected_components(g))
    for comp_nodes in components:
        if len(comp_nodes) > 1 or any(g.has_edge(v, v) for v in comp_nodes):
            oscillators |= comp_nodes
    sources = {n.name for n in net.neurons if n.role == "input"} | oscillators
    for n in net.neurons:
        if n.role == "motor" and not (nx.ancestors(g, n.name) & sources):
            warn("motor-unreachable", f"motor neuron {n.name!r} has no path from an input or an "
                 "oscillator", where(n))

    # parameters and modules ----------------------------------------------------------------
    for p in net.parameters:
        if p.name not in net.used_parameters:
            warn("unused-parameter", f"parameter {p.name!r} is not used", p.span)
    instantiated = {i.module for i in spec.instances}
    for name in spec.modules:
        if name not in instantiated:
            warn("unused-module", f"module {name!r} is declared but never instantiated",
                 network.node.key_at(("modules", name)))

    _oscillators(network, components, warn, where)
    _type_checks(network, comp, warn, where, bool(ports_in))
    _mirrors(net, warn, where)
    return out


def _oscillators(network: Network, components, warn, where) -> None:
    """2-neuron loops of stateless neurons, run alone: a period note or a no-oscillation."""
    net, comp = network.resolved, network.compile()
    for comp_nodes in components:
        if len(comp_nodes) != 2:
            continue
        names = sorted(comp_nodes, key=lambda m: comp.row[m])
        members = [net.neuron(m) for m in names]
        types = [neurons.get(n.type) for n in members]
        if any(not t.stateless or "clip_lo" in n.params for t, n in zip(types, members)):
            continue
        k = [comp.row[m] for m in names]
        W = np.array([[float(comp.W[i, j]) for j in k] for i in k])  # dense or sparse W
        b = np.array([float(comp.W[i, comp.n]) for i in k])
        o = comp.init[k].copy()
        if not o.any():
            o[0] = 0.1  # a kick: a loop started at rest stays at rest
        params = [{key: v.value for key, v in n.params.items()} for n in members]
        xs = np.empty(3000)
        for t in range(3000):
            a = W @ o + b
            o = np.array([float(types[i].steady(a[i:i + 1], params[i])[0]) for i in range(2)])
            if not np.isfinite(o).all() or np.abs(o).max() > 1e6:
                break
            xs[t] = o[0]
        else:
            tail = xs[2000:]
            span = where(members[0])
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


def _type_checks(network: Network, comp, warn, where, open_ports: bool) -> None:
    """Each neuron type's own lint hook, given the neuron's activation over a default run
    (e.g. a PCPG threshold its input never crosses: controller.md's pitfall)."""
    net = network.resolved
    checked = [n for n in net.neurons
               if type(neurons.get(n.type)).lint is not neurons.NeuronType.lint]
    if not checked:
        return
    activation = None
    if not comp.levels and not open_ports:
        # each checked neuron's activation a(t+1) = W o(t) + b + x, from its rows of W only:
        # memory is steps x checked neurons, whatever the network's size
        behaviour = comp.behaviours.get(comp.default_behaviour or "", {})
        rows = [comp.row[n.name] for n in checked]
        sub = comp.W.take_rows(rows) if hasattr(comp.W, "take_rows") else comp.W[rows]
        ext = np.array([behaviour.get(n.name, 0.0) for n in checked])
        to_layout = np.array([comp.index[name] for name in comp.layout], dtype=np.intp)
        engine = Engine(comp, inputs=behaviour)
        state = np.ones(comp.n + 1)
        activation = np.empty((SIM_STEPS, len(checked)))
        out = engine.outputs
        for t in range(SIM_STEPS):
            state[:comp.n] = out[to_layout]
            activation[t] = sub @ state + ext
            out = engine.step()
    index = {n.name: k for k, n in enumerate(checked)}
    dt = 1.0 / net.rate_hz
    for n in checked:
        act = None if activation is None else activation[SIM_STEPS // 3:, index[n.name]]
        params = {k: (v.value if hasattr(v, "value") else v) for k, v in n.params.items()}
        found = neurons.get(n.type).lint(params, act, dt)
        if found is not None:
            code, message, hint = found
            warn(code, f"{n.name!r} {message}", where(n), hint=hint)


def _mirrors(net, warn, where) -> None:
    """Left/right mirrored neurons whose incoming weights or biases differ."""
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
