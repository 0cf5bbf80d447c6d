"""Stage 5, compile: a resolved, checked network -> frozen arrays the engine steps.

Contract:
  * `compile_network(resolved, graph)` returns a `CompiledNetwork`: read-only numpy arrays and
    name <-> index maps, no behaviour and no reference back to the spec;
  * neurons are ordered by kernel group (tanh, linear, threshold_sawtooth, clipped linear) so
    each group is one contiguous slice, and within a group neurons that feed nothing (motor
    neurons, typically) come last, so an engine can skip their all-zero columns;
    `declared` keeps the file's order for traces;
  * `W` is (N+1, N+1): delay-1 weights, the bias in column N and a 1 at (N, N), so one
    matrix-vector product gives every activation (the state vector carries a constant 1);
    `W0` holds the zero-delay weights, evaluated level by level (`levels`);
  * values that depend on network parameters are listed in `dependent` with their expression
    IR, so an engine can evaluate them for other parameter values (per batch copy) without
    compiling again;
  * compiling the same network twice gives identical arrays.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType

import numpy as np

from . import expr
from .graph import NetworkGraph
from .resolve import Parameter, ResolvedNetwork

GROUPS = ("tanh", "linear", "threshold_sawtooth", "linear_clipped")


@dataclass(frozen=True)
class Dependent:
    """An array entry that depends on network parameters: `array[index] = eval(ir)`."""

    array: str            # "W", "W0", "init", "clip_lo", "clip_hi", "threshold"
    index: tuple[int, ...]
    ir: tuple


@dataclass(frozen=True)
class CompiledNetwork:
    name: str
    rate_hz: float
    names: tuple[str, ...]                 # engine order
    index: Mapping[str, int]
    declared: tuple[int, ...]              # engine indices in the file's declaration order
    groups: Mapping[str, tuple[int, int]]  # group -> [start, stop) in engine order
    W: np.ndarray                          # (N+1, N+1) delay-1 weights, bias in column N
    W0: np.ndarray | None                  # (N, N) zero-delay weights, or None
    levels: tuple[np.ndarray, ...]         # engine indices per zero-delay level
    feeds: np.ndarray                      # bool per neuron: has outgoing synapses
    init: np.ndarray                       # (N,)
    clip_lo: np.ndarray                    # per neuron of the clipped group
    clip_hi: np.ndarray
    threshold: np.ndarray                  # per threshold_sawtooth neuron
    initial_rise: np.ndarray               # 0 = not given
    initial_fall: np.ndarray
    parameters: tuple[Parameter, ...]
    dependent: tuple[Dependent, ...]
    inputs: tuple[str, ...]
    motors: tuple[str, ...]
    behaviours: Mapping[str, Mapping[str, float]]
    default_behaviour: str | None

    @property
    def n(self) -> int:
        return len(self.names)

    def indices(self, names) -> np.ndarray:
        """Engine indices of neuron names; a KeyError names the missing one."""
        return np.array([self.index[n] for n in names], dtype=np.intp)

    def to_npz(self, path) -> None:
        """Dump the arrays with their names, for inspection outside netspec."""
        np.savez(path, names=np.array(self.names), W=self.W,
                 W0=self.W0 if self.W0 is not None else np.zeros((0, 0)), init=self.init,
                 clip_lo=self.clip_lo, clip_hi=self.clip_hi, threshold=self.threshold,
                 initial_rise=self.initial_rise, initial_fall=self.initial_fall,
                 groups=np.array([[*self.groups[g]] for g in GROUPS]),
                 group_names=np.array(GROUPS))


def _group(neuron) -> str:
    if neuron.type == "linear" and "clip_lo" in neuron.params:
        return "linear_clipped"
    return neuron.type


def _readonly(a: np.ndarray) -> np.ndarray:
    a.setflags(write=False)
    return a


def compile_network(net: ResolvedNetwork, ng: NetworkGraph) -> CompiledNetwork:
    """Lay the network out as arrays (see the module docstring)."""
    by_group: dict[str, list[int]] = {g: [] for g in GROUPS}
    feeds = {s.pre for s in net.synapses}
    for i, n in enumerate(net.neurons):
        by_group[_group(n)].append(i)
    for g in GROUPS:  # stable: declaration order, but sinks last
        by_group[g].sort(key=lambda i: net.neurons[i].name not in feeds)
    order = [i for g in GROUPS for i in by_group[g]]
    groups: dict[str, tuple[int, int]] = {}
    start = 0
    for g in GROUPS:
        groups[g] = (start, start + len(by_group[g]))
        start += len(by_group[g])
    neurons = [net.neurons[i] for i in order]
    names = tuple(n.name for n in neurons)
    index = {name: k for k, name in enumerate(names)}
    N = len(names)
    declared = tuple(index[n.name] for n in net.neurons)

    W = np.zeros((N + 1, N + 1))
    W[N, N] = 1.0
    W0 = np.zeros((N, N)) if any(s.delay == 0 for s in net.synapses) else None
    init = np.zeros(N)
    dependent: list[Dependent] = []
    sums: dict[tuple[str, int, int], list[tuple]] = {}
    for k, n in enumerate(neurons):
        W[k, N] = n.bias.value
        init[k] = n.init.value
        if not n.bias.constant:
            dependent.append(Dependent("W", (k, N), n.bias.ir))
        if not n.init.constant:
            dependent.append(Dependent("init", (k,), n.init.ir))
    for s in net.synapses:
        i, j = index[s.post], index[s.pre]
        target = "W" if s.delay == 1 else "W0"
        (W if s.delay == 1 else W0)[i, j] += s.weight.value
        sums.setdefault((target, i, j), []).append(s.weight.ir)
    for (target, i, j), irs in sums.items():
        if any(expr.free_params(ir) for ir in irs):
            total = irs[0]
            for ir in irs[1:]:
                total = ("bin", "+", total, ir)
            dependent.append(Dependent(target, (i, j), total))

    lo_c, hi_c = groups["linear_clipped"]
    clip_lo = np.array([neurons[k].params["clip_lo"].value for k in range(lo_c, hi_c)])
    clip_hi = np.array([neurons[k].params["clip_hi"].value for k in range(lo_c, hi_c)])
    for k in range(lo_c, hi_c):
        for key, arr in (("clip_lo", "clip_lo"), ("clip_hi", "clip_hi")):
            v = neurons[k].params[key]
            if not v.constant:
                dependent.append(Dependent(arr, (k - lo_c,), v.ir))
    lo_s, hi_s = groups["threshold_sawtooth"]
    saw = neurons[lo_s:hi_s]
    threshold = np.array([n.params["threshold"].value for n in saw])
    rise = np.array([n.params["initial_rise_steps"].value if "initial_rise_steps" in n.params
                     else 0.0 for n in saw])
    fall = np.array([n.params["initial_fall_steps"].value if "initial_fall_steps" in n.params
                     else 0.0 for n in saw])
    for k, n in enumerate(saw):
        if not n.params["threshold"].constant:
            dependent.append(Dependent("threshold", (k,), n.params["threshold"].ir))

    levels = tuple(np.array(sorted(index[name] for name in level), dtype=np.intp)
                   for level in ng.zero_delay_levels)
    for a in (W, init, clip_lo, clip_hi, threshold, rise, fall):
        _readonly(a)
    if W0 is not None:
        _readonly(W0)
    return CompiledNetwork(
        name=net.name, rate_hz=net.rate_hz, names=names, index=MappingProxyType(index),
        declared=declared, groups=MappingProxyType(groups), W=W, W0=W0, levels=levels,
        feeds=_readonly(np.array([name in feeds for name in names], dtype=bool)),
        init=init, clip_lo=clip_lo, clip_hi=clip_hi, threshold=threshold, initial_rise=rise,
        initial_fall=fall, parameters=net.parameters, dependent=tuple(dependent),
        inputs=tuple(n.name for n in net.neurons if n.role == "input"),
        motors=tuple(n.name for n in net.neurons if n.role == "motor"),
        behaviours=MappingProxyType({k: MappingProxyType(dict(v))
                                     for k, v in net.behaviours.items()}),
        default_behaviour=net.default_behaviour)
