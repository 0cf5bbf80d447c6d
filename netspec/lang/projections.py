"""Projections: synapses between populations by a connectivity rule or a weight-matrix file.

Contract: `connect(resolver, projection, node, path, file, instance, params, scope)` appends
the projection's synapses to the resolver, or reports (at the projection's line) why it
cannot: an unknown end, sizes one_to_one cannot pair, a p outside [0, 1], more than
MAX_SYNAPSES synapses, or a matrix file that is missing, outside the network's tree, not a
2-D finite numeric matrix of shape (targets, sources), or too large. Rules:
  one_to_one         source k -> target k (equal sizes)
  all_to_all         every source -> every target
  fixed_probability  each pair with probability p, drawn with numpy's default_rng(seed)
  weights: FILE      .npy (read without pickle) or .csv; rows = targets, columns = sources;
                     an entry of 0 is no synapse; `weight` multiplies every entry
An end is a population (`count:`) or one neuron. Synapses share the projection's weight
value, so a large projection costs little memory per synapse.
"""

from __future__ import annotations

import io
from pathlib import Path

import numpy as np

from ..diagnostics import NetspecError
from ..ir import ResolvedSynapse, Value
from .source import read_bytes

MAX_SYNAPSES = 5_000_000
MAX_MATRIX_BYTES = 64 * 1024 * 1024


def _members(resolver, ref: str, scope, role: str, node, path) -> list[str] | None:
    if ref in scope.populations:
        return scope.populations[ref]
    one = resolver.lookup(ref, scope, role, node, path)
    return None if one is None else [one]


def _matrix(resolver, written: str, file: str, span) -> np.ndarray | None:
    found, why = resolver.roots.find(Path(file).parent, written)
    if found is None:
        resolver.diag.error("file-not-found" if why is None else "file-outside",
                            f"weights {written!r}: " + (why or "no such file"), span)
        return None
    try:
        data = read_bytes(found, MAX_MATRIX_BYTES)
        if len(data) > MAX_MATRIX_BYTES:
            raise ValueError(f"larger than {MAX_MATRIX_BYTES} bytes")
        if found.suffix == ".npy":
            matrix = np.load(io.BytesIO(data), allow_pickle=False)
        elif found.suffix == ".csv":
            matrix = np.loadtxt(io.StringIO(data.decode("utf-8")), delimiter=",", ndmin=2)
        else:
            raise ValueError("expected a .npy or .csv file")
        matrix = np.asarray(matrix, dtype=float)
        if matrix.ndim != 2:
            raise ValueError(f"expected a 2-D matrix, got {matrix.ndim} dimension(s)")
        if not np.isfinite(matrix).all():
            raise ValueError("it holds values that are not finite")
        return matrix
    except NetspecError as exc:
        resolver.diag.error(exc.diagnostics[0].code, f"weights {written!r}: "
                            f"{exc.diagnostics[0].message}", span)
    except (ValueError, UnicodeDecodeError, OSError, EOFError) as exc:
        resolver.diag.error("bad-matrix", f"weights {written!r}: {str(exc)[:200]}", span)
    return None


def connect(resolver, proj, node, path, file: str, instance: str, params, scope) -> None:
    span = node.at(path)[0]
    pre = _members(resolver, proj.from_, scope, "source", node, path + ("from",))
    post = _members(resolver, proj.to, scope, "target", node, path + ("to",))
    weight = resolver.value(proj.weight, params, node, path + ("weight",), "weight")
    if pre is None or post is None or weight is None:
        return
    pairs: list[tuple[int, int, Value]] = []
    if proj.rule == "one_to_one":
        if len(pre) != len(post):
            resolver.diag.error("bad-value", f"one_to_one pairs {len(pre)} sources with "
                                f"{len(post)} targets: the sizes must be equal", span)
            return
        pairs = [(k, k, weight) for k in range(len(pre))]
    else:
        expected = len(pre) * len(post)
        if proj.rule == "fixed_probability":
            p = resolver.value(proj.p, params, node, path + ("p",), "p")
            if p is None:
                return
            if not 0 <= p.value <= 1:
                resolver.diag.error("bad-value", f"p must be in [0, 1], got {p.value:g}",
                                    node.at(path + ("p",))[0])
                return
            expected = expected * p.value
        if proj.rule is not None and expected > MAX_SYNAPSES:
            resolver.diag.error("too-large", f"this projection would make {expected:.3g} "
                                f"synapses (limit {MAX_SYNAPSES})", span)
            return
        if proj.rule == "all_to_all":
            pairs = [(i, j, weight) for j in range(len(post)) for i in range(len(pre))]
        elif proj.rule == "fixed_probability":
            rng = np.random.default_rng(proj.seed)
            for j in range(len(post)):
                k = int(rng.binomial(len(pre), p.value))
                for i in sorted(rng.choice(len(pre), size=k, replace=False).tolist()):
                    pairs.append((i, j, weight))
        else:
            matrix = _matrix(resolver, proj.weights, file, node.at(path + ("weights",))[0])
            if matrix is None:
                return
            if matrix.shape != (len(post), len(pre)):
                resolver.diag.error("bad-matrix", f"weights {proj.weights!r}: shape "
                                    f"{matrix.shape[0]} x {matrix.shape[1]}, expected "
                                    f"{len(post)} targets x {len(pre)} sources",
                                    node.at(path + ("weights",))[0])
                return
            rows, cols = np.nonzero(matrix)
            if len(rows) > MAX_SYNAPSES:
                resolver.diag.error("too-large", f"weights {proj.weights!r}: {len(rows)} "
                                    f"synapses (limit {MAX_SYNAPSES})", span)
                return
            constant = weight.constant and weight.value == 1.0
            for j, i in zip(rows.tolist(), cols.tolist()):
                v = float(matrix[j, i])
                w = Value.of(v) if constant else Value(("bin", "*", weight.ir, ("num", v)),
                                                       weight.value * v)
                pairs.append((i, j, w))
    for i, j, w in pairs:
        resolver.synapses.append(ResolvedSynapse(pre[i], post[j], w, proj.delay, instance,
                                                 span))
