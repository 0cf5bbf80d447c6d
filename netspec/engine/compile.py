"""Stage 5, compile: a resolved network -> the frozen arrays an engine steps.

Contract:
  * `compile_network(resolved)` returns a `CompiledNetwork`: read-only numpy arrays and name
    <-> index maps, with no behaviour and no reference back to the language stage;
  * its public order is the file's declaration order: `names`, `index`, and every output an
    `Engine` returns use it;
  * internally (the layout, `layout` and `row`) neurons are grouped: one contiguous group per
    (neuron type, variant, zero-delay level), ordered by the type's layout rank, and within a
    group neurons that feed nothing (motor neurons, typically) come last, so an engine can skip
    their all-zero columns;
  * `W` is (N+1, N+1) in layout order: delay-1 weights, the bias in column N and a 1 at (N, N),
    so one matrix-vector product gives every activation (the state carries a constant 1); `W0`
    holds the zero-delay weights, evaluated level by level (`levels`, computed here without
    networkx: level = the longest chain of zero-delay synapses into a neuron). Both are dense
    arrays for small networks and `sparse.CSR` above DENSE_NEURONS neurons unless dense is
    both dense enough and small enough, so memory grows with the synapses, not N squared;
  * each group carries its type's field values as per-neuron arrays (`Group.params`);
  * values that depend on network parameters are listed in `dependent` with their expression
    IR, so an engine can evaluate them for other parameter values (per batch copy) without
    compiling again;
  * compiling the same network twice gives identical arrays. numpy only.
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType

import numpy as np

from .. import neurons
from ..ir import Parameter, PrimitiveNeuron, ResolvedNetwork
from .sparse import CSR

DENSE_NEURONS = 512           # up to this many neurons W is always a dense array
DENSE_MAX_BYTES = 256 * 2**20  # above it, dense only if it fits in this ...
DENSE_MIN_DENSITY = 0.1        # ... and at least this fraction of entries is non-zero


@dataclass(frozen=True)
class Group:
    """One contiguous block of neurons of one type, variant and zero-delay level."""

    type: str
    variant: str
    level: int                          # 0: finished by the matrix product alone
    start: int                          # [start, stop) in layout order
    stop: int
    params: Mapping[str, np.ndarray]    # the type's fields, one value per neuron


@dataclass(frozen=True)
class Dependent:
    """A compiled entry that depends on network parameters: its value is `eval(ir)`.

    target "W" / "W0": index (row, column); "init": (row,); "param": (group, k) with `name`
    the field, k the neuron's position in the group.
    """

    target: str
    index: tuple[int, ...]
    ir: tuple
    name: str = ""


@dataclass(frozen=True)
class CompiledNetwork:
    name: str
    rate_hz: float
    names: tuple[str, ...]                 # declaration order: the public order
    index: Mapping[str, int]               # name -> position in `names`
    types: tuple[str, ...]                 # neuron type per name
    layout: tuple[str, ...]                # names in layout (row) order
    row: Mapping[str, int]                 # name -> row in the layout
    groups: tuple[Group, ...]
    W: np.ndarray | CSR                    # (N+1, N+1) delay-1 weights, bias in column N
    W0: np.ndarray | CSR | None            # (N, N) zero-delay weights, or None
    levels: tuple[np.ndarray, ...]         # layout rows per zero-delay level 1, 2, ...
    feeds: np.ndarray                      # bool per row: has outgoing synapses
    init: np.ndarray                       # (N,) per row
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
        """Positions (in `names`) of neuron names; a KeyError names the missing one."""
        return np.array([self.index[n] for n in names], dtype=np.intp)

    def to_npz(self, path) -> None:
        """Save every array and the metadata (as JSON text) to one .npz file; `from_npz`
        reads it back with numpy alone (no pickle), e.g. on a robot's own computer."""
        meta = {
            "format": 1, "name": self.name, "rate_hz": self.rate_hz, "names": self.names,
            "types": self.types, "layout": self.layout,
            "groups": [[g.type, g.variant, g.level, g.start, g.stop] for g in self.groups],
            "parameters": [[p.name, p.definition, p.value] for p in self.parameters],
            "dependent": [[d.target, d.index, d.ir, d.name] for d in self.dependent],
            "inputs": self.inputs, "motors": self.motors,
            "behaviours": {k: dict(v) for k, v in self.behaviours.items()},
            "default_behaviour": self.default_behaviour,
        }
        arrays = {f"group{g}.{key}": values for g, group in enumerate(self.groups)
                  for key, values in group.params.items()}
        for k, level in enumerate(self.levels):
            arrays[f"level{k}"] = level
        for name, m in (("W", self.W), ("W0", self.W0)):
            if isinstance(m, CSR):
                arrays.update({f"{name}.indptr": m.indptr, f"{name}.indices": m.indices,
                               f"{name}.data": m.data, f"{name}.shape": np.array(m.shape)})
            elif m is not None:
                arrays[name] = m
        np.savez(path, meta=np.array(json.dumps(meta)), feeds=self.feeds, init=self.init,
                 **arrays)

    @classmethod
    def from_npz(cls, path) -> CompiledNetwork:
        """Read a network saved by `to_npz` (numpy only, never unpickles)."""
        with np.load(path, allow_pickle=False) as data:
            meta = json.loads(str(data["meta"]))
            if meta.get("format") != 1:
                raise ValueError(f"{path}: not a netspec compiled network (format 1)")
            arrays = {k: data[k] for k in data.files}
        groups = []
        for g, (kind, variant, level, start, stop) in enumerate(meta["groups"]):
            prefix = f"group{g}."
            params = {k[len(prefix):]: _readonly(v) for k, v in arrays.items()
                      if k.startswith(prefix)}
            groups.append(Group(kind, variant, level, start, stop, MappingProxyType(params)))
        levels = tuple(_readonly(arrays[f"level{k}"]) for k in range(len(
            [k for k in arrays if k.startswith("level")])))

        def matrix(name):
            if f"{name}.data" in arrays:
                return CSR(tuple(int(x) for x in arrays[f"{name}.shape"]),
                           *(_readonly(arrays[f"{name}.{part}"])
                             for part in ("indptr", "indices", "data")))
            return _readonly(arrays[name]) if name in arrays else None
        names = tuple(meta["names"])
        return cls(
            name=meta["name"], rate_hz=meta["rate_hz"], names=names,
            index=MappingProxyType({n: k for k, n in enumerate(names)}),
            types=tuple(meta["types"]), layout=tuple(meta["layout"]),
            row=MappingProxyType({n: k for k, n in enumerate(meta["layout"])}),
            groups=tuple(groups), W=matrix("W"), W0=matrix("W0"), levels=levels,
            feeds=_readonly(arrays["feeds"]), init=_readonly(arrays["init"]),
            parameters=tuple(Parameter(n, _tuples(d), v, None) for n, d, v in meta["parameters"]),
            dependent=tuple(Dependent(t, tuple(i), _tuples(ir), nm)
                            for t, i, ir, nm in meta["dependent"]),
            inputs=tuple(meta["inputs"]), motors=tuple(meta["motors"]),
            behaviours=MappingProxyType({k: MappingProxyType(v)
                                         for k, v in meta["behaviours"].items()}),
            default_behaviour=meta["default_behaviour"])


def _tuples(x):
    """JSON lists back into the IR's nested tuples."""
    return tuple(_tuples(v) for v in x) if isinstance(x, list) else x


def zero_delay_levels(net: ResolvedNetwork) -> dict[str, int]:
    """Level per neuron: 0 without zero-delay inputs, else 1 + the highest level feeding it
    (Kahn's algorithm; a cycle is a ValueError, though the language stage reports it first)."""
    succ: dict[str, list[str]] = {}
    indegree = {n.name: 0 for n in net.neurons}
    for s in net.synapses:
        if s.delay == 0:
            succ.setdefault(s.pre, []).append(s.post)
            indegree[s.post] += 1
    level = dict.fromkeys(indegree, 0)
    ready = [name for name, d in indegree.items() if d == 0]
    done = 0
    while ready:
        name = ready.pop()
        done += 1
        for post in succ.get(name, ()):
            level[post] = max(level[post], level[name] + 1)
            indegree[post] -= 1
            if indegree[post] == 0:
                ready.append(post)
    if done < len(indegree):
        raise ValueError("zero-delay synapses form a cycle")
    return level


def _readonly(a: np.ndarray) -> np.ndarray:
    a.setflags(write=False)
    return a


def _param_arrays(members: list[PrimitiveNeuron]) -> dict[str, np.ndarray]:
    """Per-neuron arrays of a group's fields: every declared number (0.0 where an optional
    one is absent: "unknown"), every choice, and the pair parts the group's neurons have."""
    ntype = neurons.get(members[0].type)
    keys = dict.fromkeys([f.name for f in ntype.fields if f.kind != "pair"] +
                         [k for n in members for k in n.params])
    out = {}
    for key in keys:
        values = [n.params.get(key) for n in members]
        if any(isinstance(v, str) for v in values):
            out[key] = _readonly(np.array([str(v) for v in values]))
        else:
            out[key] = _readonly(np.array([v.value if v is not None else 0.0 for v in values]))
    return out


def _dense(n: int, nnz: int) -> bool:
    if n <= DENSE_NEURONS:
        return True
    size = (n + 1) ** 2
    return size * 8 <= DENSE_MAX_BYTES and nnz >= DENSE_MIN_DENSITY * size


def _matrix(rows, cols, vals, shape, dense: bool):
    if not dense:
        return CSR.from_coo(rows, cols, vals, shape, keep_zeros=True)
    m = np.zeros(shape)
    np.add.at(m, (np.asarray(rows, dtype=np.intp), np.asarray(cols, dtype=np.intp)),
              np.asarray(vals, dtype=float))
    return _readonly(m)


def compile_network(net: ResolvedNetwork) -> CompiledNetwork:
    """Lay the network out as arrays (see the module docstring)."""
    level = zero_delay_levels(net)
    feeds = {s.pre for s in net.synapses}
    keyed: dict[tuple, list[int]] = {}
    for i, n in enumerate(net.neurons):
        ntype = neurons.get(n.type)
        variant = ntype.variant({k: v for k, v in n.params.items()})
        keyed.setdefault((ntype.layout_rank(variant), n.type, variant, level[n.name]),
                         []).append(i)
    order: list[int] = []
    groups: list[Group] = []
    for key in sorted(keyed):
        _, kind, variant, lvl = key
        members = sorted(keyed[key], key=lambda i: net.neurons[i].name not in feeds)
        groups.append(Group(kind, variant, lvl, len(order), len(order) + len(members),
                            MappingProxyType(_param_arrays([net.neurons[i] for i in members]))))
        order += members
    layout_neurons = [net.neurons[i] for i in order]
    layout = tuple(n.name for n in layout_neurons)
    row = {name: k for k, name in enumerate(layout)}
    N = len(layout)

    init = np.zeros(N)
    dependent: list[Dependent] = []
    rows, cols, vals = [N], [N], [1.0]  # delay 1 (and the bias column); then zero delay
    rows0, cols0, vals0 = [], [], []
    for k, n in enumerate(layout_neurons):
        if n.bias.value != 0:
            rows.append(k)
            cols.append(N)
            vals.append(n.bias.value)
        init[k] = n.init.value
        if not n.bias.constant:
            dependent.append(Dependent("W", (k, N), n.bias.ir))
        if not n.init.constant:
            dependent.append(Dependent("init", (k,), n.init.ir))
    sums: dict[tuple[str, int, int], list] = {}
    for s in net.synapses:
        i, j = row[s.post], row[s.pre]
        if s.delay == 1:
            rows.append(i)
            cols.append(j)
            vals.append(s.weight.value)
        else:
            rows0.append(i)
            cols0.append(j)
            vals0.append(s.weight.value)
        sums.setdefault(("W" if s.delay == 1 else "W0", i, j), []).append(s.weight)
    for (target, i, j), weights in sums.items():
        if all(w.constant for w in weights):
            continue
        total = weights[0].ir  # every synapse of the pair: the entry is their sum
        for w in weights[1:]:
            total = ("bin", "+", total, w.ir)
        dependent.append(Dependent(target, (i, j), total))
    dense = _dense(N, len(vals))
    W = _matrix(rows, cols, vals, (N + 1, N + 1), dense)
    W0 = _matrix(rows0, cols0, vals0, (N, N), dense) if rows0 or any(
        s.delay == 0 for s in net.synapses) else None
    for g, group in enumerate(groups):
        for k, n in enumerate(layout_neurons[group.start:group.stop]):
            for key, v in n.params.items():
                if not isinstance(v, str) and not v.constant:
                    dependent.append(Dependent("param", (g, k), v.ir, key))

    top = max((g.level for g in groups), default=0)
    levels = tuple(np.array([r for g in groups if g.level == lvl for r in range(g.start, g.stop)],
                            dtype=np.intp) for lvl in range(1, top + 1))
    _readonly(init)
    declared = tuple(n.name for n in net.neurons)
    return CompiledNetwork(
        name=net.name, rate_hz=net.rate_hz, names=declared,
        index=MappingProxyType({name: k for k, name in enumerate(declared)}),
        types=tuple(n.type for n in net.neurons), layout=layout, row=MappingProxyType(row),
        groups=tuple(groups), W=W, W0=W0, levels=levels,
        feeds=_readonly(np.array([name in feeds for name in layout], dtype=bool)),
        init=init, parameters=net.parameters, dependent=tuple(dependent),
        inputs=tuple(n.name for n in net.neurons if n.role == "input"),
        motors=tuple(n.name for n in net.neurons if n.role == "motor"),
        behaviours=MappingProxyType({k: MappingProxyType(dict(v))
                                     for k, v in net.behaviours.items()}),
        default_behaviour=net.default_behaviour)
