"""Stage 4, graph: the structural check, and the network as a networkx DiGraph for the views.

Contract:
  * `check(resolved)` raises `NetworkError` for a zero-delay cycle (no evaluation order), at
    the first synapse of the cycle met from the first neuron in the file's order. Plain
    Python, linear in neurons + synapses (every `netspec check` runs it);
  * `build_graph(resolved)` returns a `NetworkGraph`: a DiGraph whose nodes are primitive
    neurons (attributes: type, role, instance, module, group) and whose edges are synapses
    (attribute: delays, the set of delays between that pair), plus the module-instance
    hierarchy as a tree (`hierarchy`, rooted at ""). Only the views (lint, info) build it;
  * it reads `ResolvedNetwork` only and never touches numpy.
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


def check(net: ResolvedNetwork) -> None:
    """Refuse a zero-delay cycle (see the module docstring)."""
    succ: dict[str, list] = {}
    indegree = {n.name: 0 for n in net.neurons}
    for s in net.synapses:
        if s.delay == 0:
            succ.setdefault(s.pre, []).append(s)
            indegree[s.post] += 1
    if not succ:
        return
    ready = [name for name, d in indegree.items() if d == 0]
    while ready:  # Kahn: what remains with a positive indegree lies on or after a cycle
        for s in succ.get(ready.pop(), ()):
            indegree[s.post] -= 1
            if indegree[s.post] == 0:
                ready.append(s.post)
    left = {name for name, d in indegree.items() if d > 0}
    if not left:
        return
    start = next(n.name for n in net.neurons if n.name in left)
    path, seen, at = [], {}, start
    while at not in seen:  # walk inside the remainder until a neuron repeats
        seen[at] = len(path)
        edge = next(s for s in succ.get(at, ()) if s.post in left)
        path.append(edge)
        at = edge.post
    cycle = path[seen[at]:]
    names = " -> ".join([e.pre for e in cycle] + [cycle[0].pre])
    diag = Collector()
    diag.error("zero-delay-cycle", f"zero-delay synapses form a cycle: {names}", cycle[0].span,
               hint="a cycle needs at least one synapse with delay 1")
    diag.raise_if_errors()


def build_graph(net: ResolvedNetwork) -> NetworkGraph:
    """The networkx graph and the instance hierarchy (for lint and info)."""
    g = nx.DiGraph(name=net.name)
    for n in net.neurons:
        g.add_node(n.name, type=n.type, role=n.role, instance=n.instance, module=n.module,
                   group=n.group)
    for s in net.synapses:
        if g.has_edge(s.pre, s.post):
            g.edges[s.pre, s.post]["delays"].add(s.delay)
        else:
            g.add_edge(s.pre, s.post, delays={s.delay})
    hierarchy = nx.DiGraph()
    hierarchy.add_node("", module=None)
    for inst in net.instances:
        hierarchy.add_node(inst.path, module=inst.module)
    for inst in net.instances:
        hierarchy.add_edge(inst.parent, inst.path)
    return NetworkGraph(g, hierarchy)
