"""Stage 6, engine: the only mutable state. Steps a `CompiledNetwork`, singly or batched.

Update rule (the paper's): every neuron updates synchronously from the previous outputs,
a_i(t+1) = sum_j W_ij o_j(t) + b_i + x_i (x = external input), o_i = f(a_i); neurons fed by
zero-delay synapses then add sum_j W0_ij o_j(t+1), level by level in topological order, before
their f is applied. Each f is its neuron type's kernel (`netspec.neurons`). Row k of a trace
holds the outputs after k steps; row 0 is `init`.

One order everywhere: `step()`, `outputs` and `run()` give neurons in `net.names` order (the
file's); batches put the copy axis before the neuron axis: `outputs` is (B, N), a trace
(steps + 1, B, N).

Two strategies, one rule:
  * fast (no zero-delay synapses): the state vector is [1 | outputs | input rows], and one
    matrix product computes every activation; then each group's kernel runs on its slice
    (one tanh, one fused clip, the sawtooth's 4-element threshold check for the beetle);
    columns of neurons that feed nothing are left out of the product;
  * level by level (zero-delay synapses): the product gives the delay-1 part, then each
    level's zero-delay part is added and that level's kernels run.
Batched: `Engine(net, batch=B, params={"MI": array_of_B}, dtype=np.float32)` steps B copies as
one matrix product; parameter-dependent entries are evaluated per copy from the compiled
expressions (no recompiling). The same inputs give the same trace, bit for bit.

This module imports numpy, `netspec.neurons` and the compiled form only: a compiled network
can be stepped where yaml, pydantic and networkx are not installed.
"""

from __future__ import annotations

from collections.abc import Mapping
from functools import partial

import numpy as np

from .. import expr, neurons
from ..ir import parameter_env
from ..neurons import StepFn
from .compile import CompiledNetwork
from .sparse import CSR
from .trace import Trace

try:  # the raw ufunc is ~3x cheaper per call than the np.clip wrapper (performance.md 4.4)
    from numpy._core.umath import clip as _clip
except ImportError:  # pragma: no cover - older numpy
    def _clip(x, lo, hi, out):
        np.minimum(x, hi, out=out)
        return np.maximum(out, lo, out=out)


def _evaluate_parameters(net: CompiledNetwork, params: Mapping[str, object], batch: int | None):
    """Per-copy (or single) values of every parameter-dependent entry.

    Returns {dependent index: value or (B,) array}; raises KeyError/ValueError for bad params.
    """
    known = {p.name for p in net.parameters}
    unknown = set(params) - known
    if unknown:
        raise KeyError(f"unknown parameter(s) {sorted(unknown)}; known: {sorted(known)}")
    scalar = all(np.ndim(v) == 0 for v in params.values())
    if batch is None and not scalar:
        raise ValueError("per-copy parameter arrays need batch=B")
    if scalar:
        envs = [parameter_env(net.parameters, {k: float(v) for k, v in params.items()})]
    else:
        arrays = {k: np.broadcast_to(np.asarray(v, float), (batch,)) for k, v in params.items()}
        envs = [parameter_env(net.parameters, {k: float(a[b]) for k, a in arrays.items()})
                for b in range(batch)]
    out = {}
    for i, d in enumerate(net.dependent):
        values = np.array([expr.evaluate(d.ir, e) for e in envs])
        out[i] = values[0] if scalar else values
    return out, scalar


class Engine:
    """Steps one network (or `batch` copies of it). The only mutable object in netspec."""

    def __init__(self, net: CompiledNetwork, *, batch: int | None = None,
                 params: Mapping[str, object] | None = None,
                 inputs: Mapping[str, object] | None = None, dtype=np.float64):
        self.net = net
        self.batch = batch
        self.dtype = np.dtype(dtype)
        if batch is not None and (not isinstance(batch, (int, np.integer)) or batch < 1):
            raise ValueError(f"batch must be a positive whole number, got {batch!r}")
        if self.dtype not in (np.float64, np.float32):
            raise ValueError("dtype must be float64 or float32")
        if self.dtype == np.float32 and (batch is None or net.levels):
            raise ValueError("float32 is for batched stepping of networks without zero-delay "
                             "synapses")
        self._general = bool(net.levels)
        self._sparse = isinstance(net.W, CSR)
        W = _Entries(net.W) if self._sparse else net.W.copy()
        W0 = net.W0 if (net.W0 is None or isinstance(net.W0, CSR)) else net.W0.copy()
        init = net.init.copy()
        group_params = [dict(g.params) for g in net.groups]
        corrections: list[tuple[int, int, np.ndarray]] = []
        if params and net.dependent:
            values, scalar = _evaluate_parameters(net, params, batch)
            if not scalar:
                init = np.repeat(init[:, None], batch, axis=1)
            for i, d in enumerate(net.dependent):
                v = values[i]
                if d.target == "W":
                    if scalar:
                        W[d.index] = v
                    elif np.any(v != net.W[d.index]):
                        corrections.append((*d.index, v - net.W[d.index]))
                elif d.target == "W0":
                    if not scalar and np.ptp(v) > 0:
                        raise ValueError("per-copy parameters cannot change zero-delay weights")
                    if isinstance(W0, CSR):
                        W0 = _Entries(W0)
                    W0[d.index] = v if scalar else v[0]
                elif d.target == "init":
                    init[d.index[0]] = v
                else:
                    g, k = d.index
                    arr = group_params[g][d.name]
                    if not scalar and arr.ndim == 1:
                        arr = np.repeat(arr[:, None], batch, axis=1)
                    else:
                        arr = arr.copy()
                    arr[k] = v
                    group_params[g][d.name] = arr
        elif params:
            _evaluate_parameters(net, params, batch)  # still reject unknown names
        if isinstance(W0, _Entries):
            W0 = W0.csr()
        self._W0_levels = [W0.take_rows(level) if isinstance(W0, CSR) else W0[level]
                           for level in net.levels] if W0 is not None else []
        self._init = init
        self._build(W, group_params, corrections)
        self.set_inputs(inputs or {})
        self.reset()

    # layout --------------------------------------------------------------------------------
    def _build(self, W, group_params, corrections) -> None:
        net, n = self.net, self.net.n
        batched = self.batch is not None
        lowered = not self._general
        dt = 1.0 / net.rate_hz
        self._kernels = []
        for g, group in enumerate(net.groups):
            init = self._init[group.start:group.stop]
            spec = neurons.GroupSpec(group.variant, group_params[g], init, dt, self.batch,
                                     self.dtype, lowered)
            kernel = neurons.get(group.type).kernel(spec)
            if kernel.input_rows and not lowered:
                raise ValueError(f"neuron type {group.type!r}: its kernel needs input rows, "
                                 "which zero-delay networks do not have")
            self._kernels.append(kernel)
        own = []
        if self._general:
            size, one, off = n + 1, n, 0
            rows = np.arange(n)
        else:
            rows = 1 + np.arange(n)
            extra = 1 + n
            for group, kernel in zip(net.groups, self._kernels):
                if kernel.input_rows:
                    m = group.stop - group.start
                    rows[group.start:group.stop] = extra + np.arange(m)
                    extra += m
                    own.append((group, kernel))
            size, one, off = extra, 0, 1
        if self._sparse:
            self._W, self._bvec, used = self._sparse_matrix(W, rows, size, one, off, own)
            self._bias = self._bvec.copy()
        else:
            if self._general:
                We, used = W, size
            else:
                We = np.zeros((size, size))
                We[np.ix_(rows, 1 + np.arange(n))] = W[:n, :n]
                We[rows, one] = W[:n, n]
                needed = net.feeds.copy()
                for group, kernel in own:
                    r = 1 + np.arange(group.start, group.stop)
                    We[r, r] = kernel.self_weight
                    needed[group.start:group.stop] = True
                # columns of neurons that feed nothing are zero: leave them out of the product
                last = np.flatnonzero(needed)
                used = 1 + (int(last[-1]) + 1 if len(last) else 0)
            We[one, one] = 1.0
            # a strided view would make np.dot copy; float32 halves the bytes a batched step
            # moves
            We = np.ascontiguousarray(We[:, :used], dtype=self.dtype)
            self._W = We
            self._bias = We[:, one].copy()
        self._one, self._rows, self._off, self._used = one, rows, off, used
        self._own_bias = [slice(off + g.start, off + g.stop) for g, k in
                          zip(net.groups, self._kernels) if k.input_rows]
        self._corr = [(rows[i], one if j == n else off + j, delta.astype(self.dtype))
                      for i, j, delta in corrections]
        shape = (size,) if not batched else (size, self.batch)
        self._buf = [np.zeros(shape, self.dtype), np.zeros(shape, self.dtype)]
        self._out = slice(off, off + n)
        self._perm = np.array([off + net.row[name] for name in net.names], dtype=np.intp)
        self._gathered = [np.empty((n,) if not batched else (n, self.batch), self.dtype)
                          for _ in range(2)]
        self._frames = [self._frame(b) for b in self._buf]
        fast = not (batched or self._general or self._sparse)
        self._fast = self._make_fast_step() if fast else None
        self._fast_advance = self._make_fast_step(gather=False) if fast else None

    def _sparse_matrix(self, W: _Entries, rows, size: int, one: int, off: int, own):
        """The engine's matrix as CSR (state row r from state column c) and its bias column
        as a dense vector, added after the product: inputs and kernels write into it."""
        n = self.net.n
        r, c, v = W.rows, W.cols, W.vals
        is_bias = c == n
        body = ~is_bias & (r < n)
        bias = np.zeros(size)
        np.add.at(bias, rows[r[is_bias & (r < n)]], v[is_bias & (r < n)])
        bias[one] = 1.0
        rr, cc, vv = [rows[r[body]]], [off + c[body]], [v[body]]
        for group, kernel in own:
            k = np.arange(group.start, group.stop)
            rr.append(off + k)
            cc.append(off + k)
            vv.append(np.full(len(k), kernel.self_weight))
        matrix = CSR.from_coo(np.concatenate(rr), np.concatenate(cc), np.concatenate(vv),
                              (size, size), keep_zeros=True)
        return matrix, bias.astype(self.dtype), size

    def _views(self, buf, group, kernel):
        out = buf[self._off + group.start:self._off + group.stop]
        rows = self._rows[group.start:group.stop]
        act = buf[rows[0]:rows[-1] + 1] if kernel.input_rows and len(rows) else out
        bias = None
        if kernel.input_rows and self.batch is None:
            s = slice(self._off + group.start, self._off + group.stop)
            bias = self._bvec[s] if self._sparse else self._W[s, self._one]
        return act, out, bias

    def _frame(self, buf) -> list[list]:
        """The kernel closures bound to one buffer, per zero-delay level."""
        clock = self._clock
        levels = max((g.level for g in self.net.groups), default=0) + 1
        frame = []
        for level in range(levels):
            before, clips, after = [], [], []
            run: list = []  # adjacent clip groups, fused into one call
            for group, kernel in zip(self.net.groups, self._kernels):
                if group.level != level:
                    continue
                act, out, bias = self._views(buf, group, kernel)
                f = kernel.before_clip(act, out, bias, clock)
                if f is not None:
                    before.append(f)
                if kernel.clip is not None:
                    if run and run[-1][0] == group.start:
                        run[-1][0] = group.stop
                        run[-1][2].append(kernel.clip)
                    else:
                        run.append([group.stop, group.start, [kernel.clip]])
                f = kernel.after_clip(act, out, bias, clock)
                if f is not None:
                    after.append(f)
            for stop, start, bounds in run:
                view = buf[self._off + start:self._off + stop]
                lo = self._stack([b[0] for b in bounds])
                hi = self._stack([b[1] for b in bounds])
                clips.append(partial(_clip, view, lo, hi, view))
            frame.append(before + clips + after)
        return frame

    def _stack(self, parts) -> np.ndarray:
        """Clip bounds of adjacent groups as one array: (n,), or (n, 1) / (n, B) batched."""
        arrays = [np.asarray(p, dtype=self.dtype) for p in parts]
        if self.batch is None:
            return np.concatenate(arrays)
        arrays = [a[:, None] if a.ndim == 1 else a for a in arrays]
        width = max(a.shape[1] for a in arrays)
        return np.concatenate([np.broadcast_to(a, (a.shape[0], width)) for a in arrays])

    @property
    def _cur(self) -> int:
        """Which of the two buffers holds the current state (they alternate every step)."""
        return self.t & 1

    def _clock(self) -> int:
        return self.t + 1

    # inputs --------------------------------------------------------------------------------
    def set_inputs(self, inputs: Mapping[str, object]) -> None:
        """Replace all external inputs: neuron name -> value (or a (B,) array when batched)."""
        idx, vals = [], []
        for name, value in inputs.items():
            if name not in self.net.row:
                raise KeyError(f"no neuron named {name!r}")
            idx.append(self._rows[self.net.row[name]])
            vals.append(value)
        one = self._one
        column = self._bvec if self._sparse else self._W[:, one]  # a view: written in place
        keep = [column[s].copy() for s in self._own_bias] if not self._general else []
        column[:] = self._bias
        for s, values in zip(self._own_bias, keep):
            column[s] = values  # a kernel's own bias entries are state, not bias
        self._ext_index = np.zeros(0, np.intp)
        if self.batch is None:
            for i, v in zip(idx, vals):  # constant inputs ride in the bias column: free per step
                column[i] += float(v)
        else:
            self._ext_index = np.array(idx, dtype=np.intp)
            self._ext_values = np.array([np.broadcast_to(np.asarray(v, float), (self.batch,))
                                         for v in vals]).reshape(len(idx), self.batch)

    # state ---------------------------------------------------------------------------------
    def reset(self) -> None:
        """Back to t = 0: outputs = init, every kernel's state forgotten."""
        for b in self._buf:
            b[...] = 0.0
            b[self._one] = 1.0
        cur = self._buf[0]
        cur[self._out] = self._init if (self.batch is None or np.ndim(self._init) == 2) \
            else self._init[:, None]
        self.t = 0  # the buffer holding the current state is t & 1
        for group, kernel in zip(self.net.groups, self._kernels):
            _, out, bias = self._views(cur, group, kernel)
            kernel.reset(out, bias)

    def _gather(self, buf) -> np.ndarray:
        dst = self._gathered[self._cur]
        buf.take(self._perm, 0, dst, "clip")  # mode "clip": "raise" would buffer the output
        return dst if self.batch is None else dst.T

    @property
    def outputs(self) -> np.ndarray:
        """A copy of the current outputs in `net.names` order: (N,), or (B, N) batched."""
        return self._gather(self._buf[self._cur]).copy()

    def output(self, name: str):
        """The current output of one neuron (a float, or a (B,) array)."""
        v = self._buf[self._cur][self._off + self.net.row[name]]
        return float(v) if self.batch is None else v.copy()

    # stepping ------------------------------------------------------------------------------
    def _advance(self) -> np.ndarray:
        """One step, general or batched; returns the new state buffer (layout order)."""
        nxt = 1 - self._cur
        src, dst = self._buf[self._cur], self._buf[nxt]
        frame = self._frames[nxt]
        if self._sparse:
            self._W.matvec_into(src, dst)
            dst += self._bvec if self.batch is None else self._bvec[:, None]
        elif self.batch is None:
            np.dot(self._W, src[: self._used], out=dst)
        else:
            np.matmul(self._W, src[: self._used], out=dst)
        if self.batch is not None:
            for i, j, delta in self._corr:
                dst[i] += delta * src[j]
            if len(self._ext_index):
                dst[self._ext_index] += self._ext_values
        for call in frame[0]:
            call()
        for level, w0, calls in zip(self.net.levels, self._W0_levels, frame[1:]):
            dst[level] += w0 @ dst[: self.net.n]
            for call in calls:
                call()
        self.t += 1
        return dst

    def step(self) -> np.ndarray:
        """Advance one step; returns the new outputs in `net.names` order, (N,) or (B, N), as a
        view that is valid until the next step."""
        if self._fast is not None:
            return self._fast()
        return self._gather(self._advance())

    def advance(self, steps: int = 1) -> None:
        """Advance `steps` steps without reading the outputs (a warm-up, say): the cheapest
        way to step."""
        advance = self._fast_advance if self._fast is not None else self._advance
        for _ in range(steps):
            advance()

    def _make_fast_step(self, gather: bool = True):
        """The single-instance step as a closure over prebound arrays: the hot path.

        Per step: one matrix-vector product, the kernels' closures (one tanh, one clip and a
        4-element threshold check for the beetle) and, for `step()`, one gather into `names`
        order. Up to four closures are called without a loop (padded with a C-level no-op).
        """
        W, used = self._W, self._used
        frames = []
        for cur in (0, 1):
            src, dst = self._buf[cur], self._buf[1 - cur]
            calls = tuple(self._frames[1 - cur][0])
            if len(calls) > 4:
                calls = (_chain(calls),)
            calls += (tuple,) * (4 - len(calls))  # tuple() does nothing, in C
            frames.append((src[:used], dst, *calls, dst.take, self._gathered[1 - cur]))
        dot, perm = np.dot, self._perm
        engine = self

        # two near-copies on purpose: step() calling advance() would cost a Python frame
        if not gather:
            def advance() -> None:
                src, dst, c0, c1, c2, c3, _, _ = frames[engine.t & 1]
                dot(W, src, dst)
                c0()
                c1()
                c2()
                c3()
                engine.t += 1
            return advance

        def step() -> np.ndarray:
            src, dst, c0, c1, c2, c3, take, gathered = frames[engine.t & 1]
            dot(W, src, dst)
            c0()
            c1()
            c2()
            c3()
            engine.t += 1
            return take(perm, None, gathered, "clip")  # "raise" would buffer the output

        return step

    def run(self, steps: int, inputs: Mapping[str, object] | None = None,
            behaviour: str | None = None) -> Trace:
        """Run `steps` steps from the current state; row 0 of the trace is the current state.

        `behaviour` (a name in `net.behaviours`) or `inputs` (neuron -> value) replace the
        external inputs first; both at once merge, `inputs` winning.
        """
        if behaviour is not None or inputs is not None:
            merged: dict[str, object] = {}
            if behaviour is not None:
                if behaviour not in self.net.behaviours:
                    raise KeyError(f"no behaviour named {behaviour!r}; behaviours: "
                                   f"{', '.join(self.net.behaviours) or 'none'}")
                merged.update(self.net.behaviours[behaviour])
            merged.update(inputs or {})
            self.set_inputs(merged)
        n = self.net.n
        # rows gathered straight into the trace: (steps + 1, N) or (steps + 1, N, B), the
        # batched one handed out as a (steps + 1, B, N) view
        shape = (steps + 1, n) if self.batch is None else (steps + 1, n, self.batch)
        data = np.empty(shape)
        perm = self._perm
        data[0] = self._buf[self._cur].take(perm, 0)
        advance = self._fast_advance if self._fast is not None else self._advance
        same = self.dtype == data.dtype
        for k in range(1, steps + 1):
            advance()
            if same:
                self._buf[self._cur].take(perm, 0, data[k], "clip")
            else:  # float32 stepping, float64 traces
                data[k] = self._buf[self._cur].take(perm, 0)
        if self.batch is not None:
            data = data.transpose(0, 2, 1)
        return Trace(data, self.net.names, self.net.rate_hz, self.t - steps)


class _Entries:
    """A sparse matrix being prepared: its entries (COO), single entries assignable."""

    def __init__(self, csr: CSR):
        self.shape = csr.shape
        self.rows, self.cols, self.vals = csr.coo()
        self._where = {}

    def __setitem__(self, index: tuple[int, int], value: float) -> None:
        if not self._where:
            self._where = {(int(i), int(j)): k for k, (i, j) in
                           enumerate(zip(self.rows.tolist(), self.cols.tolist()))}
        k = self._where.get((int(index[0]), int(index[1])))
        if k is None:
            self._where[tuple(map(int, index))] = len(self.vals)
            self.rows = np.append(self.rows, index[0])
            self.cols = np.append(self.cols, index[1])
            self.vals = np.append(self.vals, value)
        else:
            self.vals[k] = value

    def csr(self) -> CSR:
        return CSR.from_coo(self.rows, self.cols, self.vals, self.shape, keep_zeros=True)


def _chain(calls: tuple) -> StepFn:
    """One callable running `calls` in order."""
    def chained() -> None:
        for call in calls:
            call()
    return chained
