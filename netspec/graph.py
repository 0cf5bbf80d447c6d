"""Stage 4, graph: the resolved network as a networkx DiGraph, and the analyses built on it.

Contract:
  * `build_graph(resolved)` returns a `NetworkGraph`: a DiGraph whose nodes are primitive
    neurons (attributes: type, role, instance, module, group) and whose edges are synapses
    (attributes: weight = summed value, delay, count), plus the module-instance hierarchy as a
    tree (`hierarchy`, rooted at "");
  * it finds zero-delay cycles (an error: they have no evaluation order) and gives the
    evaluation levels of the zero-delay synapses (topological generations);
  * `summary` gives the counts `netspec info` prints;
  * it reads `ResolvedNetwork` only and never touches numpy.
"""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass

import networkx as nx

from .diagnostics import Collector
from .resolve import ResolvedNetwork


@dataclass(frozen=True)
class NetworkGraph:
    graph: nx.DiGraph
    hierarchy: nx.DiGraph
    zero_delay_levels: tuple[tuple[str, ...], ...]  # neurons fed by zero-delay synapses, in order


def build_graph(net: ResolvedNetwork) -> NetworkGraph:
    """Build the graph and check it; raises `NetspecError` on a zero-delay cycle."""
    g = nx.DiGraph(name=net.name)
    for n in net.neurons:
        g.add_node(n.name, type=n.type, role=n.role, instance=n.instance, module=n.module,
                   group=n.group)
    zero = nx.DiGraph()
    for s in net.synapses:
        if g.has_edge(s.pre, s.post) and g.edges[s.pre, s.post]["delay"] == s.delay:
            e = g.edges[s.pre, s.post]
            e["weight"] += s.weight.value
            e["count"] += 1
        else:
            g.add_edge(s.pre, s.post, weight=s.weight.value, delay=s.delay, count=1)
        if s.delay == 0:
            zero.add_edge(s.pre, s.post, span=s.span)
    diag = Collector()
    levels: tuple[tuple[str, ...], ...] = ()
    if zero.number_of_edges():
        try:
            cycle = nx.find_cycle(zero)
        except nx.NetworkXNoCycle:
            cycle = None
        if cycle:
            names = " -> ".join([u for u, _ in cycle] + [cycle[0][0]])
            span = zero.edges[cycle[0][0], cycle[0][1]]["span"]
            diag.error("zero-delay-cycle", f"zero-delay synapses form a cycle: {names}", span,
                       hint="a cycle needs at least one synapse with delay 1")
        else:
            gens = list(nx.topological_generations(zero))
            # level 0 has no zero-delay inputs and is computed with everything else
            levels = tuple(tuple(sorted(gen)) for gen in gens[1:])
    diag.raise_if_errors()
    hierarchy = nx.DiGraph()
    hierarchy.add_node("", module=None)
    for inst in net.instances:
        hierarchy.add_node(inst.path, module=inst.module)
    for inst in net.instances:
        hierarchy.add_edge(inst.parent, inst.path)
    return NetworkGraph(g, hierarchy, levels)


def summary(net: ResolvedNetwork, ng: NetworkGraph) -> dict:
    """The facts `netspec info` reports, as plain JSON-able data."""
    top_instances = Counter(i.module for i in net.instances)
    types = Counter(n.type for n in net.neurons)
    return {
        "name": net.name,
        "file": net.file,
        "rate_hz": net.rate_hz,
        "neurons": len(net.neurons),
        "neuron_types": dict(sorted(types.items())),
        "compound_neurons": len({(n.instance, n.group) for n in net.neurons if n.group}),
        "synapses": len(net.synapses),
        "zero_delay_synapses": sum(1 for s in net.synapses if s.delay == 0),
        "instances": dict(sorted(top_instances.items())),
        "parameters": {p.name: p.value for p in net.parameters},
        "inputs": [n.name for n in net.neurons if n.role == "input"],
        "motors": [n.name for n in net.neurons if n.role == "motor"],
        "behaviours": list(net.behaviours),
        "default_behaviour": net.default_behaviour,
        "robot": None if net.robot is None else {
            "model": net.robot.model_dir, "motors": {m.neuron: m.actuator
                                                     for m in net.robot.motors},
            "signals": [s.name for s in net.robot.signals]},
        "switches": [{"from": s.source, "to": s.target, "signal": s.signal, "above": s.above,
                      "below": s.below, "for_steps": s.for_steps} for s in net.switches],
        "tunable": {t.name: [t.lo, t.hi] for t in net.tunable},
        "max_instance_depth": max((nx.shortest_path_length(ng.hierarchy, "", i.path)
                                   for i in net.instances), default=0),
    }
