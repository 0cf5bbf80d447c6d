"""Stage 6, engine: the only mutable state. Steps a `CompiledNetwork`, singly or batched.

Update rule (the paper's, DESIGN.md): every neuron updates synchronously from the previous
outputs, a_i(t+1) = sum_j W_ij o_j(t) + b_i + x_i (x = external input), o_i = f(a_i); neurons fed
by zero-delay synapses then add sum_j W0_ij o_j(t+1), level by level in topological order,
before their f is applied. Row k of a trace holds the outputs after k steps; row 0 is `init`.

Kernels, one per group (`KERNELS`): tanh; linear (identity); clipped linear; and the stateful
threshold_sawtooth (threshold s = +1 if a >= threshold else -1; counters of the current
phase; the lengths of the last complete +1 and -1 phases remembered; output ramps
2n/D_up - 1 while s = +1 and 1 - 2n/D_down while s = -1, clipped to [-1, 1]). A phase that
began at reset is not complete, so its length is never remembered; until a length is known
(`initial_*_steps` or a measured phase) the output is the square wave s.

Batched: `Engine(net, batch=B, params={"MI": array_of_B}, dtype=np.float32)` steps B copies
as one matrix product (float64 by default, float32 on request: about 2x the throughput); parameter-dependent entries are evaluated per copy from the compiled expressions
(no recompiling) and applied as per-copy corrections. Same inputs give the same trace, bit for
bit. This module imports numpy only.
"""

from __future__ import annotations

from collections.abc import Mapping
from operator import ge, ne

import numpy as np

from . import expr
from .compile import CompiledNetwork
from .resolve import parameter_env

try:  # the raw ufunc is ~3x cheaper per call than the np.clip wrapper (performance.md 4.4)
    from numpy._core.umath import clip as _clip
except ImportError:  # pragma: no cover - older numpy
    def _clip(x, lo, hi, out):
        np.minimum(x, hi, out=out)
        return np.maximum(out, lo, out=out)


class SawtoothState:
    """Scalar threshold_sawtooth state by the textbook formula (zero-delay networks only).

    The fast path lowers the same unit to a ramp (see `Engine`); both follow this contract:
    the phase holding step 1 is incomplete, its length is never remembered.
    """

    def __init__(self, threshold, rise, fall):
        self.threshold = [float(t) for t in threshold]
        self.rise0 = [float(r) for r in rise]
        self.fall0 = [float(f) for f in fall]
        self.reset()

    def reset(self) -> None:
        c = len(self.threshold)
        self.up: list[bool | None] = [None] * c
        self.count = [0] * c
        self.complete = [False] * c
        self.d_up = list(self.rise0)
        self.d_down = list(self.fall0)

    def update_channel(self, k: int, p: float) -> float:
        up = p >= self.threshold[k]
        if up == self.up[k]:
            n = self.count[k] + 1
        else:
            if self.complete[k]:
                if self.up[k]:
                    self.d_up[k] = self.count[k]
                else:
                    self.d_down[k] = self.count[k]
            self.complete[k] = self.up[k] is not None
            self.up[k] = up
            n = 1
        self.count[k] = n
        d = self.d_up[k] if up else self.d_down[k]
        if d > 0:
            y = 2.0 * n / d - 1.0 if up else 1.0 - 2.0 * n / d
        else:
            y = 1.0 if up else -1.0
        return 1.0 if y > 1.0 else (-1.0 if y < -1.0 else y)


KERNELS = {
    "tanh": "o = tanh(a)",
    "linear": "o = a",
    "linear_clipped": "o = min(max(a, lo), hi)",
    "threshold_sawtooth": "ramp of slope +-2/D, restarted at each threshold crossing",
}
"""The engine's kernel per compile group; `tests/test_registry.py` checks it covers the spec."""


class Engine:
    """Steps one network (or `batch` copies of it). The only mutable object in netspec.

    Fast path (no zero-delay synapses): one matrix product per step computes every activation.
    A threshold_sawtooth unit is lowered to two rows: a hidden row holding its activation p
    and its output row y, a ramp y(t+1) = clip(y(t) + slope) whose slope (+-2/D) lives in the
    bias column. Only when p crosses the threshold does Python touch it (restart the ramp,
    remember the phase length), so a step costs the product, one tanh and one clip call, and
    a 4-element comparison. Zero-delay networks take a general, level-by-level path.
    """

    def __init__(self, net: CompiledNetwork, *, batch: int | None = None,
                 params: Mapping[str, object] | None = None,
                 inputs: Mapping[str, object] | None = None, dtype=np.float64):
        self.net = net
        self.batch = batch
        self.dtype = np.dtype(dtype)
        if self.dtype not in (np.float64, np.float32):
            raise ValueError("dtype must be float64 or float32")
        if self.dtype == np.float32 and (batch is None or net.levels):
            raise ValueError("float32 is for batched stepping of networks without zero-delay "
                             "synapses")
        n = net.n
        self._n = n
        params = dict(params or {})
        known = {p.name for p in net.parameters}
        unknown = set(params) - known
        if unknown:
            raise KeyError(f"unknown parameter(s) {sorted(unknown)}; known: {sorted(known)}")
        scalar = all(np.ndim(v) == 0 for v in params.values())
        if batch is None and not scalar:
            raise ValueError("per-copy parameter arrays need batch=B")
        W = net.W.copy()
        self._W0 = None if net.W0 is None else net.W0.copy()
        init = net.init.copy()
        lo, hi, thr = net.clip_lo.copy(), net.clip_hi.copy(), net.threshold.copy()
        corrections: list[tuple[int, int, np.ndarray]] = []
        if params and net.dependent:
            if scalar:
                env = parameter_env(net.parameters, {k: float(v) for k, v in params.items()})
                envs = [env]
            else:
                arrays = {k: np.broadcast_to(np.asarray(v, float), (batch,))
                          for k, v in params.items()}
                envs = [parameter_env(net.parameters, {k: float(a[b]) for k, a in arrays.items()})
                        for b in range(batch)]
                init = np.repeat(init[:, None], batch, axis=1)
                lo, hi = np.repeat(lo[:, None], batch, 1), np.repeat(hi[:, None], batch, 1)
                thr = np.repeat(thr[:, None], batch, axis=1)
            for d in net.dependent:
                values = np.array([expr.evaluate(d.ir, e) for e in envs])
                v = values[0] if scalar else values
                if d.array == "W":
                    if scalar:
                        W[d.index] = v
                    elif np.any(values != net.W[d.index]):
                        corrections.append((*d.index, values - net.W[d.index]))
                elif d.array == "W0":
                    if not scalar and np.ptp(values) > 0:
                        raise ValueError("per-copy parameters cannot change zero-delay weights")
                    self._W0[d.index] = values[0]
                elif d.array == "init":
                    init[d.index[0]] = v
                elif d.array == "clip_lo":
                    lo[d.index[0]] = v
                elif d.array == "clip_hi":
                    hi[d.index[0]] = v
                elif d.array == "threshold":
                    thr[d.index[0]] = v
        self._general = bool(net.levels)
        self._build(W, init, lo, hi, thr, corrections)
        self.set_inputs(inputs or {})
        self.reset()

    # layout --------------------------------------------------------------------------------
    def _build(self, W, init, lo, hi, thr, corrections) -> None:
        n, net = self._n, self.net
        t0, t1 = net.groups["tanh"]
        c0, c1 = net.groups["linear_clipped"]
        s0, s1 = net.groups["threshold_sawtooth"]
        self._c = c = s1 - s0
        batched = self.batch is not None
        if self._general:
            size, one, off = n + 1, n, 0
            rows = np.arange(n)
            We = W
            used = size
        else:
            # layout: [1 | neurons in compiled order | sawtooth activation rows]
            size, one, off = n + c + 1, 0, 1
            rows = 1 + np.arange(n)
            rows[s0:s1] = 1 + n + np.arange(c)  # a sawtooth's inputs feed its activation row
            We = np.zeros((size, size))
            We[np.ix_(rows, 1 + np.arange(n))] = W[:n, :n]
            We[rows, one] = W[:n, n]
            ramp = 1 + np.arange(s0, s1)
            We[ramp, ramp] = 1.0  # the ramp keeps its value; its slope rides in column 0
            # columns of neurons that feed nothing are zero: leave them out of the product
            trailing = 0
            for i in range(n - 1, -1, -1):
                if net.feeds[i] or s0 <= i < s1:
                    break
                trailing += 1
            used = 1 + n - trailing
        We[one, one] = 1.0
        # a strided view would make np.dot copy; float32 halves the bytes a batched step moves
        We = np.ascontiguousarray(We[:, :used], dtype=self.dtype)
        self._W, self._one, self._rows, self._off = We, one, rows, off
        self._used = used
        self._out = slice(off, off + n)
        self._bias = We[:, one].copy()
        self._corr = [(rows[i], one if j == n else off + j, delta.astype(self.dtype))
                      for i, j, delta in corrections]
        shape = (size,) if not batched else (size, self.batch)
        self._buf = [np.zeros(shape, self.dtype), np.zeros(shape, self.dtype)]
        self._init = init
        self._thr = thr
        if self._general:
            self._lo, self._hi = lo, hi
            views = [(b[t0:t1], b[c0:c1], b[s0:s1]) for b in self._buf]
            self._saw = SawtoothState(thr, net.initial_rise, net.initial_fall) \
                if not batched else None
            if batched and c:
                raise NotImplementedError("batched stepping of threshold_sawtooth neurons in a "
                                          "network with zero-delay synapses")
            self._has = (t1 > t0, c1 > c0, c > 0)
            self._saw_rows = (s0, s1)
            deferred = {int(i) for level in net.levels for i in level}
            self._saw_now = [k for k in range(c) if s0 + k not in deferred]
            self._group_at = [g for g, (a, b) in net.groups.items() for _ in range(a, b)]
        else:
            # one clip call covers the ramps and the clipped linear group that follows them
            ones = np.ones((c,) + lo.shape[1:])
            self._lo = np.concatenate([-ones, lo])
            self._hi = np.concatenate([ones, hi])
            if batched and self._lo.ndim == 1:
                self._lo, self._hi = self._lo[:, None], self._hi[:, None]
            self._lo = self._lo.astype(self.dtype)
            self._hi = self._hi.astype(self.dtype)
            views = [(b[1 + t0:1 + t1], b[1 + s0:1 + c1], b[1 + n:1 + n + c]) for b in self._buf]
            self._has = (t1 > t0, c1 > s0, c > 0)
            if batched and np.ndim(thr) == 1:
                self._thr = np.repeat(thr[:, None], self.batch, axis=1)
            self._thr_list = [float(x) for x in thr] if not batched else None
            self._saw_rows = (1 + s0, 1 + s1)
        self._views = views
        self._fast = self._make_fast_step() if not (batched or self._general) else None

    # inputs --------------------------------------------------------------------------------
    def set_inputs(self, inputs: Mapping[str, object]) -> None:
        """Replace all external inputs: neuron name -> value (or a (B,) array when batched)."""
        idx, vals = [], []
        for name, value in inputs.items():
            if name not in self.net.index:
                raise KeyError(f"no neuron named {name!r}")
            idx.append(self._rows[self.net.index[name]])
            vals.append(value)
        one = self._one
        s0, s1 = self._saw_rows
        keep = self._W[s0:s1, one].copy() if not self._general else None
        self._W[:, one] = self._bias
        if keep is not None:
            self._W[s0:s1, one] = keep  # the ramp slopes are state, not bias
        self._ext_index = np.zeros(0, np.intp)
        if self.batch is None:
            for i, v in zip(idx, vals):  # constant inputs ride in the bias column: free per step
                self._W[i, one] += float(v)
        else:
            self._ext_index = np.array(idx, dtype=np.intp)
            self._ext_values = np.array([np.broadcast_to(np.asarray(v, float), (self.batch,))
                                         for v in vals]).reshape(len(idx), self.batch)

    # state ---------------------------------------------------------------------------------
    def reset(self) -> None:
        """Back to t = 0: outputs = init, sawtooth phases forgotten."""
        c = self._c
        for b in self._buf:
            b[...] = 0.0
            b[self._one] = 1.0
        cur = self._buf[0]
        cur[self._out] = self._init if (self.batch is None or np.ndim(self._init) == 2) \
            else self._init[:, None]
        self._cur = 0
        self.t = 0
        rise, fall = self.net.initial_rise, self.net.initial_fall
        if self._general:
            if self._saw is not None:
                self._saw.reset()
            return
        s0, s1 = self._saw_rows
        self._W[s0:s1, self._one] = 0.0
        if self.batch is None:
            self._up: list = [None] * c
            self._complete = [False] * c
            self._start = [0] * c
            self._d_up = [float(x) for x in rise]
            self._d_down = [float(x) for x in fall]
        else:
            shape = (c, self.batch)
            self._bup = np.zeros(shape, bool)
            self._bstarted = np.zeros(shape, bool)
            self._bcomplete = np.zeros(shape, bool)
            self._bstart = np.zeros(shape)
            self._bd_up = np.repeat(np.asarray(rise, float)[:, None], self.batch, axis=1)
            self._bd_down = np.repeat(np.asarray(fall, float)[:, None], self.batch, axis=1)
            self._bslope = np.zeros(shape, self.dtype)

    @property
    def outputs(self) -> np.ndarray:
        """A copy of the current outputs in engine order (shape (N,) or (N, B))."""
        return self._buf[self._cur][self._out].copy()

    def output(self, name: str):
        """The current output of one neuron (a float, or a (B,) array)."""
        v = self._buf[self._cur][self._off + self.net.index[name]]
        return float(v) if self.batch is None else v.copy()

    # stepping ------------------------------------------------------------------------------
    def step(self) -> np.ndarray:
        """Advance one network step; returns a view of the new outputs (valid until next step)."""
        if self._fast is not None:
            return self._fast()
        nxt = 1 - self._cur
        src, dst = self._buf[self._cur], self._buf[nxt]
        vt, vc, vp = self._views[nxt]
        has_t, has_c, has_s = self._has
        if self._general:
            self._step_general(src, dst, vt, vc, vp)
        else:
            np.matmul(self._W, src[: self._used], out=dst)
            for i, j, delta in self._corr:
                dst[i] += delta * src[j]
            if len(self._ext_index):
                dst[self._ext_index] += self._ext_values
            s0, s1 = self._saw_rows
            if has_s:
                dst[s0:s1] += self._bslope
            if has_t:
                np.tanh(vt, out=vt)
            if has_c:
                _clip(vc, self._lo, self._hi, out=vc)
            if has_s:
                self._restart_ramps_batched(vp, dst[s0:s1])
        self._cur = nxt
        self.t += 1
        return dst[self._out]

    def _make_fast_step(self):
        """The single-instance step as a closure over prebound arrays: the hot path.

        Per step: one matrix-vector product, one tanh, one clip, a 4-element threshold check.
        """
        W, lo, hi, thr = self._W, self._lo, self._hi, self._thr_list
        used, out_slice = self._used, self._out
        has_t, has_c, has_s = self._has
        frames = []
        for cur in (0, 1):
            src, dst = self._buf[cur], self._buf[1 - cur]
            vt, vc, vp = self._views[1 - cur]
            frames.append((src[:used], dst, vt, vc, vp, dst[out_slice]))
        dot, tanh, clip = np.dot, np.tanh, _clip
        restart = self._restart_ramps
        engine = self

        def step() -> np.ndarray:
            cur = engine._cur
            src, dst, vt, vc, vp, out = frames[cur]
            dot(W, src, dst)
            if has_t:
                tanh(vt, vt)
            if has_c:
                clip(vc, lo, hi, vc)
            if has_s:
                p = vp.tolist()
                if any(map(ne, map(ge, p, thr), engine._up)):
                    restart(p, dst)
            engine._cur = 1 - cur
            engine.t += 1
            return out

        return step

    def _ramp_start(self, up: bool, d: float) -> tuple[float, float]:
        """First output of a phase and the per-step slope, for remembered length d."""
        if d > 0:
            slope = 2.0 / d
            y = slope - 1.0 if up else 1.0 - slope
            return (1.0 if y > 1.0 else (-1.0 if y < -1.0 else y)), (slope if up else -slope)
        return (1.0 if up else -1.0), 0.0

    def _restart_ramps(self, p: list[float], dst: np.ndarray) -> None:
        t = self.t + 1
        s0 = self._saw_rows[0]
        one = self._one
        for k, pk in enumerate(p):
            up = pk >= self._thr_list[k]
            if up == self._up[k]:
                continue
            if self._complete[k]:
                if self._up[k]:
                    self._d_up[k] = t - self._start[k]
                else:
                    self._d_down[k] = t - self._start[k]
            self._complete[k] = self._up[k] is not None
            self._up[k] = up
            self._start[k] = t
            y, slope = self._ramp_start(up, self._d_up[k] if up else self._d_down[k])
            dst[s0 + k] = y
            self._W[s0 + k, one] = slope

    def _restart_ramps_batched(self, p: np.ndarray, y: np.ndarray) -> None:
        up = p >= self._thr
        changed = (up != self._bup) | ~self._bstarted
        if not changed.any():
            return
        t = float(self.t + 1)
        ended = changed & self._bcomplete
        length = t - self._bstart
        np.copyto(self._bd_up, length, where=ended & self._bup)
        np.copyto(self._bd_down, length, where=ended & ~self._bup)
        np.copyto(self._bcomplete, self._bstarted, where=changed)
        self._bstarted |= changed
        np.copyto(self._bup, up, where=changed)
        np.copyto(self._bstart, t, where=changed)
        d = np.where(up, self._bd_up, self._bd_down)
        known = d > 0
        with np.errstate(divide="ignore"):
            slope = np.where(known, 2.0 / np.where(known, d, 1.0), 0.0)
        first = np.where(known, np.where(up, slope - 1.0, 1.0 - slope), np.where(up, 1.0, -1.0))
        np.copyto(y, np.clip(first, -1.0, 1.0), where=changed)
        np.copyto(self._bslope, np.where(up, slope, -slope), where=changed)

    def _step_general(self, src, dst, vt, vc, vs) -> None:
        """Zero-delay synapses present: deferred neurons are finished level by level."""
        n, net = self._n, self.net
        if self.batch is None:
            np.dot(self._W, src, out=dst)
        else:
            np.matmul(self._W, src, out=dst)
            for i, j, delta in self._corr:
                dst[i] += delta * src[j]
            if len(self._ext_index):
                dst[self._ext_index] += self._ext_values
        base = dst[:n].copy()
        np.tanh(vt, out=vt)
        lo, hi = self._lo, self._hi
        if self.batch is not None and np.ndim(lo) == 1:
            lo, hi = lo[:, None], hi[:, None]
        _clip(vc, lo, hi, out=vc)
        s0, s1 = self._saw_rows
        for k in self._saw_now:
            vs[k] = self._saw.update_channel(k, float(base[s0 + k]))
        c0 = net.groups["linear_clipped"][0]
        for level in net.levels:
            a = base[level] + self._W0[level] @ dst[:n]
            for pos, i in enumerate(level):
                group = self._group_at[i]
                ai = a[pos]
                if group == "tanh":
                    dst[i] = np.tanh(ai)
                elif group == "linear":
                    dst[i] = ai
                elif group == "linear_clipped":
                    dst[i] = np.minimum(np.maximum(ai, lo[i - c0]), hi[i - c0])
                else:
                    dst[i] = self._saw.update_channel(int(i - s0), float(ai))

    def run(self, steps: int) -> np.ndarray:
        """Run `steps` steps from the current state; returns the trace in declared order.

        Shape (steps + 1, N), or (steps + 1, B, N) when batched; row 0 is the current state.
        """
        n = self._n
        shape = (steps + 1, n) if self.batch is None else (steps + 1, n, self.batch)
        trace = np.empty(shape)
        trace[0] = self._buf[self._cur][self._out]
        for k in range(1, steps + 1):
            trace[k] = self.step()
        order = np.asarray(self.net.declared, dtype=np.intp)
        if self.batch is None:
            return trace[:, order]
        return np.transpose(trace[:, order, :], (0, 2, 1))
