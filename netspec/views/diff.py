"""Semantic diff of two networks: what changed in neurons, synapses, parameters, instances
and behaviours, compared by name after both are resolved (so a renamed file, reordered
YAML or an expression that evaluates to the same number is no change).

`diff_networks(a, b)` returns `Change` records; `format_changes` prints them one per line
(`+` added, `-` removed, `~` changed); `highlights` gives the colours `render` uses to draw B
with the changes marked.
"""

from __future__ import annotations

from dataclasses import dataclass

from ..ir import ResolvedNetwork

ADDED, REMOVED, CHANGED = "#1a9850", "#d73027", "#f46d43"
TOL = 1e-12


@dataclass(frozen=True)
class Change:
    op: str      # "+", "-", "~"
    kind: str    # neuron, synapse, parameter, instance, behaviour, network
    name: str
    detail: str = ""

    def line(self) -> str:
        return f"{self.op} {self.kind} {self.name}" + (f": {self.detail}" if self.detail else "")


def _differs(x: float, y: float) -> bool:
    return abs(x - y) > TOL * max(1.0, abs(x), abs(y))


def diff_networks(a: ResolvedNetwork, b: ResolvedNetwork) -> list[Change]:
    changes: list[Change] = []
    if _differs(a.rate_hz, b.rate_hz):
        changes.append(Change("~", "network", "rate_hz", f"{a.rate_hz:g} -> {b.rate_hz:g}"))
    pa = {p.name: p.value for p in a.parameters}
    pb = {p.name: p.value for p in b.parameters}
    for name in pa.keys() - pb.keys():
        changes.append(Change("-", "parameter", name, f"{pa[name]:g}"))
    for name in pb.keys() - pa.keys():
        changes.append(Change("+", "parameter", name, f"{pb[name]:g}"))
    for name in pa.keys() & pb.keys():
        if _differs(pa[name], pb[name]):
            changes.append(Change("~", "parameter", name, f"{pa[name]:g} -> {pb[name]:g}"))

    ia = {i.path: i for i in a.instances}
    ib = {i.path: i for i in b.instances}
    for path in ia.keys() - ib.keys():
        changes.append(Change("-", "instance", path, f"of {ia[path].module}"))
    for path in ib.keys() - ia.keys():
        changes.append(Change("+", "instance", path, f"of {ib[path].module}"))
    for path in ia.keys() & ib.keys():
        x, y = ia[path], ib[path]
        if x.module != y.module:
            changes.append(Change("~", "instance", path, f"module {x.module} -> {y.module}"))
        for key in sorted(x.parameters.keys() | y.parameters.keys()):
            vx, vy = x.parameters.get(key), y.parameters.get(key)
            if vx is None or vy is None or _differs(vx, vy):
                changes.append(Change("~", "instance", path, f"parameter {key} {_g(vx)} -> "
                                      f"{_g(vy)}"))

    na = {n.name: n for n in a.neurons}
    nb = {n.name: n for n in b.neurons}
    for name in na.keys() - nb.keys():
        changes.append(Change("-", "neuron", name, na[name].type))
    for name in nb.keys() - na.keys():
        changes.append(Change("+", "neuron", name, nb[name].type))
    for name in na.keys() & nb.keys():
        x, y = na[name], nb[name]
        parts = []
        if x.type != y.type:
            parts.append(f"type {x.type} -> {y.type}")
        for what in ("bias", "init"):
            vx, vy = getattr(x, what).value, getattr(y, what).value
            if _differs(vx, vy):
                parts.append(f"{what} {vx:g} -> {vy:g}")
        for key in sorted(x.params.keys() | y.params.keys()):
            vx, vy = _param(x, key), _param(y, key)
            if isinstance(vx, str) or isinstance(vy, str):
                if vx != vy:
                    parts.append(f"{key} {vx or '(none)'} -> {vy or '(none)'}")
            elif vx is None or vy is None or _differs(vx, vy):
                parts.append(f"{key} {_g(vx)} -> {_g(vy)}")
        if x.role != y.role:
            parts.append(f"role {x.role} -> {y.role}")
        if parts:
            changes.append(Change("~", "neuron", name, ", ".join(parts)))

    sa, sb = _synapses(a), _synapses(b)
    for key in sa.keys() - sb.keys():
        changes.append(Change("-", "synapse", _syn(key), f"weight {sa[key]:g}"))
    for key in sb.keys() - sa.keys():
        changes.append(Change("+", "synapse", _syn(key), f"weight {sb[key]:g}"))
    for key in sa.keys() & sb.keys():
        if _differs(sa[key], sb[key]):
            changes.append(Change("~", "synapse", _syn(key), f"weight {sa[key]:g} -> "
                                  f"{sb[key]:g}"))

    for name in a.behaviours.keys() - b.behaviours.keys():
        changes.append(Change("-", "behaviour", name))
    for name in b.behaviours.keys() - a.behaviours.keys():
        changes.append(Change("+", "behaviour", name))
    for name in a.behaviours.keys() & b.behaviours.keys():
        x, y = a.behaviours[name], b.behaviours[name]
        parts = [f"{k} {_g(x.get(k))} -> {_g(y.get(k))}" for k in sorted(x.keys() | y.keys())
                 if x.get(k) is None or y.get(k) is None or _differs(x[k], y[k])]
        if parts:
            changes.append(Change("~", "behaviour", name, ", ".join(parts)))
    order = {"network": 0, "parameter": 1, "instance": 2, "neuron": 3, "synapse": 4,
             "behaviour": 5}
    return sorted(changes, key=lambda c: (order[c.kind], c.name, c.op))


def _param(neuron, key):
    """A neuron field's value: a float, a choice's string, or None when absent."""
    v = neuron.params.get(key)
    return v if v is None or isinstance(v, str) else v.value


def _g(v) -> str:
    return "(none)" if v is None else f"{v:g}"


def _synapses(net: ResolvedNetwork) -> dict[tuple[str, str, int], float]:
    out: dict[tuple[str, str, int], float] = {}
    for s in net.synapses:
        key = (s.pre, s.post, s.delay)
        out[key] = out.get(key, 0.0) + s.weight.value
    return out


def _syn(key: tuple[str, str, int]) -> str:
    pre, post, delay = key
    return f"{pre} -> {post}" + (" (delay 0)" if delay == 0 else "")


def format_changes(changes: list[Change], a: str, b: str) -> str:
    if not changes:
        return f"{a} and {b}: no semantic differences\n"
    counts = {op: sum(1 for c in changes if c.op == op) for op in "+-~"}
    head = f"--- {a}\n+++ {b}\n{counts['+']} added, {counts['-']} removed, {counts['~']} changed"
    return head + "\n" + "\n".join(c.line() for c in changes) + "\n"


def highlights(a: ResolvedNetwork, b: ResolvedNetwork, changes: list[Change]):
    """(node colours, edge colours, removed edges) for drawing B with the changes marked."""
    nodes: dict[str, str] = {}
    edges: dict[tuple[str, str], str] = {}
    removed: list[tuple[str, str, float, str]] = []
    names_b = {n.name for n in b.neurons}
    sa = _synapses(a)
    for c in changes:
        if c.kind == "neuron" and c.name in names_b:
            nodes[c.name] = ADDED if c.op == "+" else CHANGED
        elif c.kind == "instance" and c.op != "-":
            for n in b.neurons:
                if n.instance == c.name or n.instance.startswith(c.name + "."):
                    nodes.setdefault(n.name, ADDED if c.op == "+" else CHANGED)
        elif c.kind == "synapse":
            pre, post = c.name.split(" -> ")
            post = post.replace(" (delay 0)", "")
            if c.op == "-":
                if pre in names_b and post in names_b:
                    delay = 0 if "(delay 0)" in c.name else 1
                    removed.append((pre, post, sa[(pre, post, delay)], REMOVED))
            else:
                edges[(pre, post)] = ADDED if c.op == "+" else CHANGED
    return nodes, edges, removed
