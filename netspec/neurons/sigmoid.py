"""`sigmoid`: the logistic o = 1 / (1 + e^-a), in (0, 1).

Computed as 0.5 + 0.5 tanh(a / 2), which is the same function and never overflows.
"""

from __future__ import annotations

import math

import numpy as np

from . import NeuronType, register


@register
class Sigmoid(NeuronType):
    name = "sigmoid"
    description = "o = 1 / (1 + e^-a), the logistic function, in (0, 1)"

    def layout_rank(self, variant: str) -> int:
        return 20

    def forward(self, a, out):
        np.multiply(a, 0.5, out=out)
        np.tanh(out, out=out)
        out *= 0.5
        out += 0.5

    def reference_step(self, a, state, params, dt):
        if a >= 0:
            return 1.0 / (1.0 + math.exp(-a))
        e = math.exp(a)
        return e / (1.0 + e)
