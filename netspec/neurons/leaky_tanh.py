"""`leaky_tanh`: a continuous-time recurrent (CTRNN) neuron, integrated with Euler steps.

    a(t+1) = a(t) + (dt / tau) * (-a(t) + sum_j w_ij o_j(t) + b_i + x_i),   o = tanh(a)

with `tau` the neuron's time constant in seconds and dt = 1 / rate_hz. `init` is the initial
output, so the initial state is a(0) = atanh(init) (|init| < 1). With tau = dt the neuron is
an ordinary tanh neuron; tau < dt makes the Euler step overshoot (lint warns).
"""

from __future__ import annotations

import math

import numpy as np

from . import Field, Kernel, NeuronType, register


class _Leaky(Kernel):
    def __init__(self, group):
        batched = group.batch is not None
        tau = np.asarray(group.params["tau"], dtype=float)
        rate = group.dt / tau
        if batched and rate.ndim == 1:
            rate = rate[:, None]
        self.rate = rate.astype(group.dtype)
        self.a0 = np.arctanh(np.asarray(group.init, dtype=float))
        if batched and self.a0.ndim == 1:
            self.a0 = np.repeat(self.a0[:, None], group.batch, axis=1)
        self.state = self.a0.astype(group.dtype)
        self.tmp = np.empty_like(self.state)

    def reset(self, out, bias):
        np.copyto(self.state, self.a0)

    def before_clip(self, act, out, bias, clock):
        state, tmp, rate = self.state, self.tmp, self.rate

        def step() -> None:
            np.subtract(act, state, out=tmp)
            np.multiply(tmp, rate, out=tmp)
            np.add(state, tmp, out=state)
            np.tanh(state, out=out)
        return step


@register
class LeakyTanh(NeuronType):
    name = "leaky_tanh"
    description = ("a continuous-time (CTRNN) neuron, Euler-integrated with dt = 1/rate_hz: "
                   "a(t+1) = a(t) + (dt/tau)(-a(t) + sum w o(t) + b + x), o = tanh(a); `init` "
                   "is the output, so a(0) = atanh(init) and |init| < 1")
    fields = (Field("tau", description="time constant in seconds (> 0); tau = dt makes it a "
                    "plain tanh; lint warns when tau < dt"),)

    def layout_rank(self, variant: str) -> int:
        return 30

    def validate(self, params, init, dt):
        problems = []
        if not params["tau"] > 0:
            problems.append(("tau", f"tau must be positive, got {params['tau']:g}"))
        if not -1 < init < 1:
            problems.append(("init", f"init is the output tanh(a(0)), so it must lie in "
                                     f"(-1, 1); got {init:g}"))
        return problems

    def steady(self, a, params):
        return np.tanh(a)

    stateless = False

    def lint(self, params, activation, dt):
        if params["tau"] < dt:
            return ("tau-below-step", f"tau {params['tau']:g} s is shorter than the network "
                    f"step dt = {dt:g} s: the Euler step overshoots",
                    "use tau >= dt, or a higher rate_hz")
        return None

    def reference_state(self, params, init, dt):
        return {"a": math.atanh(init)}

    def reference_step(self, a, state, params, dt):
        state["a"] = state["a"] + dt / params["tau"] * (-state["a"] + a)
        return math.tanh(state["a"])

    def kernel(self, group):
        return _Leaky(group)
