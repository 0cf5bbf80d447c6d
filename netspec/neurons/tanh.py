"""`tanh`: o = tanh(a) (the paper's CPG and VRN neurons)."""

from __future__ import annotations

import math

import numpy as np

from . import NeuronType, UfuncKernel, register


@register
class Tanh(NeuronType):
    name = "tanh"
    description = "o = tanh(a)"

    def layout_rank(self, variant: str) -> int:
        return 10

    def forward(self, a, out):
        np.tanh(a, out=out)

    def reference_step(self, a, state, params, dt):
        return math.tanh(a)

    def kernel(self, group):
        return UfuncKernel(np.tanh)
