"""Stage 4, graph: the resolved network as a networkx DiGraph, and its structural check.

Contract:
  * `build_graph(resolved)` returns a `NetworkGraph`: a DiGraph whose nodes are primitive
    neurons (attributes: type, role, instance, module, group) and whose edges are synapses
    (attribute: delays, the set of delays of the synapses between that pair), plus the
    module-instance hierarchy as a tree (`hierarchy`, rooted at "");
  * a zero-delay cycle (no evaluation order) is an error at the first synapse of the cycle;
  * it reads `ResolvedNetwork` only and never touches numpy; the engine orders zero-delay
    synapses itself (it must not need networkx), the views analyse this graph.
"""

from __future__ import annotations

from dataclasses import dataclass

import networkx as nx

from ..diagnostics import Collector
from ..ir import ResolvedNetwork


@dataclass(frozen=True)
class NetworkGraph:
    graph: nx.DiGraph
    hierarchy: nx.DiGraph


def build_graph(net: ResolvedNetwork) -> NetworkGraph:
    """Build the graph and check it; raises `NetspecError` on a zero-delay cycle."""
    g = nx.DiGraph(name=net.name)
    for n in net.neurons:
        g.add_node(n.name, type=n.type, role=n.role, instance=n.instance, module=n.module,
                   group=n.group)
    zero = nx.DiGraph()
    for s in net.synapses:
        if g.has_edge(s.pre, s.post):
            g.edges[s.pre, s.post]["delays"].add(s.delay)
        else:
            g.add_edge(s.pre, s.post, delays={s.delay})
        if s.delay == 0:
            zero.add_edge(s.pre, s.post, span=s.span)
    diag = Collector()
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
    diag.raise_if_errors()
    hierarchy = nx.DiGraph()
    hierarchy.add_node("", module=None)
    for inst in net.instances:
        hierarchy.add_node(inst.path, module=inst.module)
    for inst in net.instances:
        hierarchy.add_edge(inst.parent, inst.path)
    return NetworkGraph(g, hierarchy)
