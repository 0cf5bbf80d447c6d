"""Diagrams: a resolved network as a Fig. 2(a)-style graphviz drawing.

Contract:
  * `network_dot(resolved, options)` returns DOT text, the same text for the same input;
  * signal flow runs left to right in layers (inputs and oscillators first, motors last), one
    cluster per module instance; by default an instance (and a compound `vrn` neuron) is one
    box with its ports, `expand=True` draws its neurons;
  * excitatory synapses are red with arrowheads, inhibitory ones blue with bars; line width
    follows |weight|, and `weights=True` adds the values as labels; motor neurons show their
    `doc` (the joint they drive); a legend explains the marks;
  * `active` (names of neurons whose output moves in a behaviour) greys out the rest;
    `highlight` colours nodes and edges (used by `netspec diff`);
  * `render(dot_text, path)` writes .dot itself, and .svg/.png/.pdf through the `dot` program;
    without it those formats fail with `NetspecError` saying how to install graphviz.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from .. import neurons
from ..artifacts import atomic_write
from ..diagnostics import Diagnostic, NetspecError
from ..extras import require
from ..ir import ResolvedNetwork

EXC, INH, MUTED = "#b2182b", "#2166ac", "#c8c8c8"
FILL = {"input": "#fde0c5", "hidden": "#e6f0d8", "motor": "#dbe7f5", None: "#f2f2f2"}
MODULE_FILL = ["#fff4cc", "#e8e0f5", "#d9f0ee", "#f9dede", "#e3ecd2"]
FORMATS = ("dot", "svg", "png", "pdf")
MAX_DRAWN_EDGES = 5000


@dataclass
class RenderOptions:
    expand: bool = False
    weights: bool = False
    active: set[str] | None = None
    title: str | None = None
    highlight_nodes: dict[str, str] = field(default_factory=dict)   # neuron -> colour
    highlight_edges: dict[tuple[str, str], str] = field(default_factory=dict)  # (pre, post)
    extra_edges: list[tuple[str, str, float, str]] = field(default_factory=list)  # removed ones


def _esc(text: str) -> str:
    """Text from the network inside a DOT string: quotes and backslashes escaped, line breaks
    and control characters dropped, so it can neither end the string nor inject attributes."""
    text = "".join(c if c.isprintable() else " " for c in text)
    return text.replace("\\", "\\\\").replace('"', '\\"')


def _q(name: str) -> str:
    return '"' + _esc(name) + '"'


def _fmt(w: float) -> str:
    return f"{w:.3g}"


class _Units:
    """What each primitive neuron is drawn as: itself, or a port of a collapsed box."""

    def __init__(self, net: ResolvedNetwork, expand: bool):
        self.net = net
        self.expand = expand
        top = {i.path: i for i in net.instances if i.parent == ""}
        self.top = top
        self.compound: dict[str, dict[str, str]] = {}  # vrn id at top level -> port -> neuron
        for n in net.neurons:
            if n.group and n.instance == "":
                ports = self.compound.setdefault(n.group, {})
                part = n.name.rsplit(".", 1)[-1] if "." in n.name else "out"
                if part in ("x", "y", "out"):
                    ports[part] = n.name
        self.unit_of: dict[str, str] = {}
        for n in net.neurons:
            if n.instance:
                self.unit_of[n.name] = n.instance.split(".")[0]
            elif n.group:
                self.unit_of[n.name] = n.group
            else:
                self.unit_of[n.name] = n.name

    def endpoint(self, neuron: str, side: str) -> str | None:
        """DOT endpoint of a synapse end; None if the edge is inside a collapsed box."""
        if self.expand:
            return _q(neuron)
        unit = self.unit_of[neuron]
        if unit == neuron:
            return _q(neuron)
        if unit in self.top:
            ports = self.top[unit].inputs if side == "post" else self.top[unit].outputs
        else:
            ports = self.compound[unit]
        for port, prim in ports.items():
            if prim == neuron:
                return f"{_q(unit)}:{_q(port)}"
        return None


def network_dot(net: ResolvedNetwork, options: RenderOptions | None = None) -> str:
    """DOT text of the network (see the module docstring)."""
    opt = options or RenderOptions()
    units = _Units(net, opt.expand)
    out = ["digraph netspec {",
           '  graph [rankdir=LR, newrank=true, splines=true, nodesep=0.12, ranksep=0.9, '
           'fontname="Helvetica", fontsize=12, compound=true, '
           f'label={_q(opt.title or net.name)}, labelloc=t];',
           '  node [fontname="Helvetica", fontsize=10, style=filled, penwidth=0.8];',
           '  edge [fontname="Helvetica", fontsize=8, arrowsize=0.6];']
    modules = sorted({i.module for i in net.instances})
    colour = {m: MODULE_FILL[k % len(MODULE_FILL)] for k, m in enumerate(modules)}
    by_instance: dict[str, list] = {}
    for n in net.neurons:
        by_instance.setdefault(n.instance, []).append(n)

    def muted(name: str) -> bool:
        return opt.active is not None and name not in opt.active

    def neuron_node(n, indent: str) -> str:
        label = _esc(n.name.rsplit(".", 1)[-1] if n.instance else n.name)
        if n.role == "motor" and n.doc:
            label = f"{_esc(n.name)}\\n{_esc(n.doc)}"
        shape = {"input": "box", "motor": "box"}.get(n.role, "ellipse")
        type_shape = neurons.get(n.type).shape
        if type_shape != "ellipse":
            shape = type_shape
        fill = FILL.get(n.role, FILL[None]) if not n.instance else "white"
        colour_ = opt.highlight_nodes.get(n.name)
        attrs = f'label="{label}", shape={shape}, fillcolor="{fill}"'
        if muted(n.name):
            attrs += f', fontcolor="#999999", color="{MUTED}"'
        if colour_:
            attrs += f', color="{colour_}", penwidth=2.5'
        return f"{indent}{_q(n.name)} [{attrs}];"

    def box_node(name: str, kind: str, ins: list[str], outs: list[str], members: set[str],
                 indent: str) -> str:
        left = "|".join(f"<{p}> {p}" for p in ins) or " "
        right = "|".join(f"<{p}> {p}" for p in outs) or " "
        label = f"{{{{{left}}}|{name}\\n({kind})|{{{right}}}}}"
        attrs = f'shape=record, label="{label}", fillcolor="{colour.get(kind, "#fff4cc")}"'
        if opt.active is not None and not (members & opt.active):
            attrs += f', fontcolor="#999999", color="{MUTED}"'
        marked = [opt.highlight_nodes[m] for m in sorted(members) if m in opt.highlight_nodes]
        if marked:
            attrs += f', color="{marked[0]}", penwidth=2.5'
        return f"{indent}{_q(name)} [{attrs}];"

    # top-level neurons and compound neurons
    compound_done: set[str] = set()
    for n in by_instance.get("", []):
        if n.group and not opt.expand:
            if n.group in compound_done:
                continue
            compound_done.add(n.group)
            members = {m.name for m in by_instance[""] if m.group == n.group}
            out.append(f"  subgraph {_q('cluster_' + n.group)} {{ label=\"\"; style=invis;")
            out.append(box_node(n.group, "vrn", ["x", "y"], ["out"], members, "    "))
            out.append("  }")
        else:
            out.append(neuron_node(n, "  "))

    # one cluster per instance
    children: dict[str, list] = {}
    for inst in net.instances:
        children.setdefault(inst.parent, []).append(inst)

    def cluster(inst, depth: int) -> None:
        pad = "  " * (depth + 1)
        out.append(f"{pad}subgraph {_q('cluster_' + inst.path)} {{")
        out.append(f'{pad}  label="{inst.path.rsplit(".", 1)[-1]} : {inst.module}"; '
                   f'style="rounded,filled"; fillcolor="{colour[inst.module]}"; '
                   'color="#888888"; fontsize=9;')
        if opt.expand:
            for n in by_instance.get(inst.path, []):
                out.append(neuron_node(n, pad + "  "))
            for child in children.get(inst.path, []):
                cluster(child, depth + 1)
        else:
            members = {n.name for n in net.neurons if n.instance == inst.path or
                       n.instance.startswith(inst.path + ".")}
            out.append(box_node(inst.path, inst.module, list(inst.inputs), list(inst.outputs),
                                members, pad + "  "))
        out.append(f"{pad}}}")

    for inst in children.get("", []):
        cluster(inst, 0)

    # inputs on the left, motors on the right
    for role, rank in (("input", "min"), ("motor", "max")):
        names = [_q(n.name) for n in by_instance.get("", []) if n.role == role]
        if names:
            out.append(f"  {{ rank={rank}; {' '.join(names)} }}")

    # edges
    wmax = max((abs(s.weight.value) for s in net.synapses), default=1.0) or 1.0
    seen: dict[tuple[str, str], float] = {}
    order: list[tuple[str, str, str, str]] = []
    for s in net.synapses:
        a, b = units.endpoint(s.pre, "pre"), units.endpoint(s.post, "post")
        if a is None or b is None or (not opt.expand and units.unit_of[s.pre] ==
                                      units.unit_of[s.post] and units.unit_of[s.pre] != s.pre):
            continue
        key = (a, b)
        if key not in seen:
            order.append((a, b, s.pre, s.post))
            seen[key] = 0.0
        seen[key] += s.weight.value
    roles = {n.name: n.role for n in net.neurons}
    bias_edges = [(a, b, pre, post) for a, b, pre, post in order
                  if roles.get(pre) == "input" and roles.get(post) == "motor"]
    if not opt.expand and len(bias_edges) > 4:
        # joint biases straight from the inputs to the motors: one bus, as Fig. 2(a) draws them
        order = [e for e in order if e not in bias_edges]
        out.append(f'  "joint biases" [shape=box, style="rounded,filled", fillcolor="#eeeeee", '
                   f'label="joint biases\\n({len(bias_edges)} synapses)", fontsize=9];')
        for src, pre in dict.fromkeys((a, pre) for a, _, pre, _ in bias_edges):
            style = f'color="{MUTED}", style=dashed' if muted(pre) else 'color="#888888"'
            out.append(f'  {src} -> "joint biases" [{style}, penwidth=0.8];')
        for dst in dict.fromkeys(b for _, b, _, _ in bias_edges):
            out.append(f'  "joint biases" -> {dst} [color="#888888", penwidth=0.5, '
                       'arrowsize=0.4];')
    for a, b, pre, post in order:
        w = seen[(a, b)]
        attrs = _edge_style(w, wmax, opt.weights)
        if muted(pre):
            attrs += f', color="{MUTED}", style=dashed'
        col = opt.highlight_edges.get((pre, post))
        if col:
            attrs += f', color="{col}", penwidth=2.5'
        out.append(f"  {a} -> {b} [{attrs}];")
    for pre, post, w, col in opt.extra_edges:
        a, b = units.endpoint(pre, "pre"), units.endpoint(post, "post")
        if a and b:
            out.append(f"  {a} -> {b} [{_edge_style(w, wmax, opt.weights)}, color=\"{col}\", "
                       "style=dashed, penwidth=2];")
    out.extend(_legend(opt.active is not None))
    out.append("}")
    return "\n".join(out) + "\n"


def _edge_style(w: float, wmax: float, labels: bool) -> str:
    width = 0.5 + 2.5 * min(1.0, abs(w) / wmax)
    if w == 0:
        attrs = 'color="#999999", style=dotted, arrowhead=empty, penwidth=0.8'
    elif w > 0:
        attrs = f'color="{EXC}", arrowhead=normal, penwidth={width:.2f}'
    else:
        attrs = f'color="{INH}", arrowhead=tee, penwidth={width:.2f}'
    if labels:
        attrs += f', label="{_fmt(w)}", fontcolor="#444444"'
    return attrs


def _legend(behaviour: bool) -> list[str]:
    rows = [
        '  subgraph cluster_legend {',
        '    label="legend"; fontsize=9; style="rounded"; color="#aaaaaa";',
        '    node [shape=plaintext, style="", fontsize=9, width=0.1, height=0.1];',
        '    legend_a [label="excitatory (w > 0)"]; legend_b [label=""];',
        '    legend_c [label="inhibitory (w < 0)"]; legend_d [label=""];',
        f'    legend_a -> legend_b [color="{EXC}", arrowhead=normal];',
        f'    legend_c -> legend_d [color="{INH}", arrowhead=tee];',
        '    legend_h [label="weight 0 (a tunable connection)"]; legend_i [label=""];',
        '    legend_h -> legend_i [color="#999999", style=dotted, arrowhead=empty];',
        '    legend_e [label="line width ~ |weight|; hexagon = threshold_sawtooth; boxes = '
        'inputs, motors, module instances (ports left: in, right: out); grey = joint biases"];',
    ]
    if behaviour:
        rows += ['    legend_f [label="inactive in this behaviour"]; legend_g [label=""];',
                 f'    legend_f -> legend_g [color="{MUTED}", style=dashed];']
    rows.append("  }")
    return rows


def active_neurons(compiled, inputs: dict[str, float], steps: int = 200) -> set[str]:
    """Neurons whose output is not identically zero when the network runs with `inputs`."""
    from ..engine import Engine
    trace = Engine(compiled).run(steps, inputs=inputs)
    return {n for n in trace.names if abs(trace[n]).max() > 1e-9}


def render(dot_text: str, path: str | Path) -> Path:
    """Write DOT text as .dot, or through graphviz's `dot` as .svg/.png/.pdf."""
    path = Path(path)
    fmt = path.suffix.lstrip(".").lower()
    if fmt not in FORMATS:
        raise NetspecError([Diagnostic("bad-format", f"cannot render to {path.name!r}: use one "
                                       f"of .{', .'.join(FORMATS)}", None)])
    if fmt == "dot":
        return atomic_write(path, lambda fh: fh.write(dot_text))
    edges = dot_text.count(" -> ")
    if edges > MAX_DRAWN_EDGES:  # graphviz's layout would run for hours: say so instead
        raise NetspecError([Diagnostic(
            "too-large", f"{edges} edges are too many to lay out as .{fmt} (limit "
            f"{MAX_DRAWN_EDGES})", None, hint="write .dot and lay it out yourself (sfdp), "
            "or draw a smaller network or one module")])
    require(f"rendering .{fmt}", "graphviz")
    import graphviz
    try:
        data = graphviz.Source(dot_text).pipe(format=fmt)
    except graphviz.ExecutableNotFound:
        raise NetspecError([Diagnostic(
            "graphviz-missing", f"rendering .{fmt} needs the graphviz 'dot' program", None,
            hint="install it (Debian/Ubuntu: apt-get install graphviz; macOS: brew install "
                 "graphviz), or write .dot")]) from None
    return atomic_write(path, lambda fh: fh.write(data), mode="wb")

