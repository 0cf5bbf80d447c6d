"""`netspec info`: the facts of a loaded network, as plain JSON-able data and as text.

Contract: `summary(network)` returns the dict `info --json` prints (the DESIGN keys
`neurons`, `synapses`, `instances`, `inputs`, `motors`, `behaviours`, and more); `text(network)`
the lines `info` prints. Reads the resolved network and its graph only.
"""

from __future__ import annotations

import os
from collections import Counter

import networkx as nx

from ..pipeline import Network


def summary(network: Network) -> dict:
    """The facts `netspec info` reports, as plain JSON-able data."""
    net, ng = network.resolved, network.graph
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


def text(network: Network) -> str:
    """The lines `netspec info` prints."""
    info = summary(network)
    lines = [f"{info['name']} ({info['file']}), {info['rate_hz']:g} Hz",
             f"  neurons:    {info['neurons']}  "
             + ", ".join(f"{k} {v}" for k, v in info["neuron_types"].items()),
             f"  synapses:   {info['synapses']} ({info['zero_delay_synapses']} zero-delay)"]
    inst = ", ".join(f"{k} x{v}" for k, v in info["instances"].items()) or "none"
    lines.append(f"  instances:  {inst}")
    lines.append(f"  parameters: {len(info['parameters'])}")
    lines.append(f"  inputs:     {', '.join(info['inputs']) or 'none'}")
    lines.append(f"  motors:     {', '.join(info['motors']) or 'none'}")
    default = info["default_behaviour"]
    behs = [b + (" (default)" if b == default else "") for b in info["behaviours"]]
    lines.append(f"  behaviours: {', '.join(behs) or 'none'}")
    robot = network.resolved.robot
    if robot is not None:
        where = os.path.relpath(robot.model_dir)
        lines.append(f"  robot:      {where} ({len(robot.motors)} motors, signals: "
                     f"{', '.join(s.name for s in robot.signals) or 'none'})")
    for sw in network.resolved.switches:
        cond = f"> {sw.above:g}" if sw.above is not None else f"< {sw.below:g}"
        lines.append(f"  switch:     {sw.source} -> {sw.target} when {sw.signal} {cond} for "
                     f"{sw.for_steps} steps")
    return "\n".join(lines)
