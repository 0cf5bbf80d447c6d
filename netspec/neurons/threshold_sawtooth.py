"""`threshold_sawtooth`: the PCPG unit, a threshold neuron followed by a sawtooth generator.

The rule (controller.md section 2; the lab's PCPG class), per neuron:
  * s = +1 if a >= threshold else -1; n counts the steps of the current phase (1 on its
    first step);
  * when a phase ends, its length is remembered (D_up for a +1 phase, D_down for -1);
  * while s = +1: y = 2 n / D_up - 1 (a ramp from -1 to +1); while s = -1: y = 1 - 2 n / D_down;
    y is clipped to [-1, 1]; while the remembered length of the current phase is still 0
    (unknown), y = s (the square wave);
  * `initial_rise_steps` / `initial_fall_steps` are the remembered lengths before one is
    measured (0 = unknown);
  * `first_phase` says what happens to the phase that holds step 1, which started with the
    network rather than at a crossing: `skip` (default) never remembers its length;
    `remember` does, as the lab class does (it starts with s = 0 and stores every phase
    that ends from step 1 on).

Three implementations of the one rule live here: `reference_step` (the textbook formula, in
Python floats; the tests' oracle), `_Direct` (the same formula vectorised, for any batch) and
`_Ramp` (the engine's fast path). The ramp lowers the unit into the matrix product: an
activation row carries a, and the output row is a recurrence y(t+1) = y(t) + slope whose slope
(+-2/D) rides in the bias column; only when a crosses the threshold does Python touch it
(restart the ramp, remember the phase length), so a step costs one 4-element comparison.
"""

from __future__ import annotations

from functools import partial
from operator import ge

import numpy as np

from . import Field, Kernel, NeuronType, register

FIRST_PHASE = ("skip", "remember")


def _ramp_start(up: bool, d: float) -> tuple[float, float]:
    """First output of a phase and the per-step slope, for remembered length d."""
    if d > 0:
        slope = 2.0 / d
        y = slope - 1.0 if up else 1.0 - slope
        return (1.0 if y > 1.0 else (-1.0 if y < -1.0 else y)), (slope if up else -slope)
    return (1.0 if up else -1.0), 0.0


def _lengths(group) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    p = group.params
    rise = np.asarray(p["initial_rise_steps"], dtype=float)
    fall = np.asarray(p["initial_fall_steps"], dtype=float)
    remember = np.asarray(p["first_phase"]) == "remember"
    return rise, fall, remember


class _Ramp(Kernel):
    """The fast path, single instance or batched (see the module docstring)."""

    input_rows = True
    self_weight = 1.0

    def __init__(self, group):
        n = len(group.init)
        self.n = n
        self.batch = group.batch
        ones = np.ones(n, dtype=group.dtype)
        self.clip = (-ones, ones)
        thr = np.asarray(group.params["threshold"], dtype=float)
        self.rise, self.fall, remember = _lengths(group)
        if self.batch is None:
            self.thr = [float(x) for x in thr]
            self.remember = [bool(x) for x in remember]
        else:
            self.thr = thr if thr.ndim == 2 else np.repeat(thr[:, None], self.batch, axis=1)
            self.remember = np.repeat(remember[:, None], self.batch, axis=1)
            self.slope = np.zeros((n, self.batch), dtype=group.dtype)

    def reset(self, out, bias):
        n = self.n
        if bias is not None:
            bias[:] = 0.0
        if self.batch is None:
            self.up: list = [None] * n
            self.complete = [False] * n
            self.start = [0] * n
            self.d_up = [float(x) for x in self.rise]
            self.d_down = [float(x) for x in self.fall]
        else:
            shape = (n, self.batch)
            self.bup = np.zeros(shape, bool)
            self.started = np.zeros(shape, bool)
            self.bcomplete = np.zeros(shape, bool)
            self.bstart = np.zeros(shape)
            self.bd_up = np.repeat(self.rise[:, None], self.batch, axis=1)
            self.bd_down = np.repeat(self.fall[:, None], self.batch, axis=1)
            self.slope[...] = 0.0

    # single instance -----------------------------------------------------------------------
    def _restart(self, p: list[float], out, bias, t: int) -> None:
        for k, pk in enumerate(p):
            up = pk >= self.thr[k]
            if up == self.up[k]:
                continue
            if self.complete[k]:
                if self.up[k]:
                    self.d_up[k] = t - self.start[k]
                else:
                    self.d_down[k] = t - self.start[k]
            self.complete[k] = self.up[k] is not None or self.remember[k]
            self.up[k] = up
            self.start[k] = t
            y, slope = _ramp_start(up, self.d_up[k] if up else self.d_down[k])
            out[k] = y
            bias[k] = slope

    # batched --------------------------------------------------------------------------------
    def _restart_batched(self, p: np.ndarray, y: np.ndarray, t: float) -> None:
        up = p >= self.thr
        changed = (up != self.bup) | ~self.started
        if not changed.any():
            return
        ended = changed & self.bcomplete
        length = t - self.bstart
        np.copyto(self.bd_up, length, where=ended & self.bup)
        np.copyto(self.bd_down, length, where=ended & ~self.bup)
        np.copyto(self.bcomplete, self.started | self.remember, where=changed)
        self.started |= changed
        np.copyto(self.bup, up, where=changed)
        np.copyto(self.bstart, t, where=changed)
        d = np.where(up, self.bd_up, self.bd_down)
        known = d > 0
        with np.errstate(divide="ignore"):
            slope = np.where(known, 2.0 / np.where(known, d, 1.0), 0.0)
        first = np.where(known, np.where(up, slope - 1.0, 1.0 - slope), np.where(up, 1.0, -1.0))
        np.copyto(y, np.clip(first, -1.0, 1.0), where=changed)
        np.copyto(self.slope, np.where(up, slope, -slope), where=changed)

    def before_clip(self, act, out, bias, clock):
        if self.batch is None:
            return None  # the slope rides in the bias column
        return partial(np.add, out, self.slope, out)

    def after_clip(self, act, out, bias, clock):
        kernel = self
        if self.batch is not None:
            return lambda: kernel._restart_batched(act, out, float(clock()))
        thr = self.thr

        def check() -> None:
            p = act.tolist()
            if list(map(ge, p, thr)) != kernel.up:  # a crossing (list compare runs in C)
                kernel._restart(p, out, bias, clock())
        return check


class _Direct(Kernel):
    """The textbook formula, vectorised (networks with zero-delay synapses, any batch)."""

    def __init__(self, group):
        n = len(group.init)
        shape = (n,) if group.batch is None else (n, group.batch)
        thr = np.asarray(group.params["threshold"], dtype=float)
        self.thr = thr if thr.shape == shape else np.broadcast_to(
            thr.reshape(n, *([1] * (len(shape) - 1))), shape)
        rise, fall, remember = _lengths(group)
        self.rise = np.broadcast_to(rise.reshape(n, *([1] * (len(shape) - 1))), shape)
        self.fall = np.broadcast_to(fall.reshape(n, *([1] * (len(shape) - 1))), shape)
        self.remember = np.broadcast_to(remember.reshape(n, *([1] * (len(shape) - 1))), shape)
        self.shape = shape

    def reset(self, out, bias):
        self.up = np.zeros(self.shape, bool)
        self.started = np.zeros(self.shape, bool)
        self.complete = np.zeros(self.shape, bool)
        self.count = np.zeros(self.shape)
        self.d_up = np.array(self.rise, dtype=float)
        self.d_down = np.array(self.fall, dtype=float)

    def _step(self, act, out) -> None:
        up = act >= self.thr
        changed = (up != self.up) | ~self.started
        ended = changed & self.complete
        np.copyto(self.d_up, self.count, where=ended & self.up)
        np.copyto(self.d_down, self.count, where=ended & ~self.up)
        np.copyto(self.complete, self.started | self.remember, where=changed)
        self.started |= changed
        self.count = np.where(changed, 1.0, self.count + 1.0)
        self.up = up
        n = self.count
        d = np.where(up, self.d_up, self.d_down)
        known = d > 0
        safe = np.where(known, d, 1.0)
        y = np.where(known, np.where(up, 2.0 * n / safe - 1.0, 1.0 - 2.0 * n / safe),
                     np.where(up, 1.0, -1.0))
        np.clip(y, -1.0, 1.0, out=out)

    def before_clip(self, act, out, bias, clock):
        return lambda: self._step(act, out)


@register
class ThresholdSawtooth(NeuronType):
    name = "threshold_sawtooth"
    description = ("the PCPG unit: a threshold neuron (s = +1 if a >= threshold, else -1) and "
                   "a sawtooth ramping over the remembered lengths of the last phases (below)")
    fields = (
        Field("threshold", description="s = +1 while the activation is at or above it"),
        Field("initial_rise_steps", None, "remembered +1 phase length before one is "
              "measured; without it the first rising phase outputs +1"),
        Field("initial_fall_steps", None, "remembered -1 phase length before one is "
              "measured; without it the first falling phase outputs -1"),
        Field("first_phase", "skip", "skip: the phase holding step 1 is never remembered; "
              "remember: it is, as in the lab's PCPG class", kind="choice",
              choices=FIRST_PHASE),
    )
    shape = "hexagon"

    def layout_rank(self, variant: str) -> int:
        return 80

    def validate(self, params, init, dt):
        return [(key, f"{key} must be at least 1, got {params[key]:g}")
                for key in ("initial_rise_steps", "initial_fall_steps")
                if params.get(key) is not None and params[key] < 1]

    def steady(self, a, params):
        return np.where(np.asarray(a) >= params["threshold"], 1.0, -1.0)

    stateless = False

    def lint(self, params, activation, dt):
        if activation is None:
            return None
        th = params["threshold"]
        if activation.max() < th:
            return ("threshold-unreached", f"never fires: its input peaks at "
                    f"{activation.max():.3f}, below its threshold {th:g}",
                    "lower the threshold or raise the input's amplitude (controller.md "
                    "section 2: keep amplitude > threshold)")
        if activation.min() >= th:
            return ("threshold-unreached", f"never falls below its threshold {th:g} (input "
                    f"stays >= {activation.min():.3f})", None)
        return None

    def reference_state(self, params, init, dt):
        return {"up": None, "n": 0, "complete": False,
                "D_up": params.get("initial_rise_steps") or 0.0,
                "D_down": params.get("initial_fall_steps") or 0.0,
                "remember": params.get("first_phase", "skip") == "remember"}

    def reference_step(self, a, state, params, dt):
        up = a >= params["threshold"]
        if state["up"] is not None and up == state["up"]:
            state["n"] += 1
        else:
            if state["complete"]:
                state["D_up" if state["up"] else "D_down"] = state["n"]
            state["complete"] = state["up"] is not None or state["remember"]
            state["up"], state["n"] = up, 1
        d = state["D_up"] if up else state["D_down"]
        if d > 0:
            y = 2.0 * state["n"] / d - 1.0 if up else 1.0 - 2.0 * state["n"] / d
        else:
            y = 1.0 if up else -1.0
        return min(max(y, -1.0), 1.0)

    def kernel(self, group):
        return _Ramp(group) if group.lowered else _Direct(group)
