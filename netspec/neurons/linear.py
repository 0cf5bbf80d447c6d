"""`linear`: o = a, optionally clipped to [lo, hi] (the paper's input, hidden and motor neurons)."""

from __future__ import annotations

import numpy as np

from . import Field, Kernel, NeuronType, register


class _Clip(Kernel):
    def __init__(self, lo: np.ndarray, hi: np.ndarray):
        self.clip = (lo, hi)


@register
class Linear(NeuronType):
    name = "linear"
    description = "o = a; with `clip`, o = min(max(a, lo), hi)"
    fields = (Field("clip", None, "[lo, hi] the output is clipped to", kind="pair",
                    parts=("clip_lo", "clip_hi"), ordered=True),)

    def layout_rank(self, variant: str) -> int:
        return 90 if variant else 60

    def forward(self, a, out):
        if out is not a:
            np.copyto(out, a)

    def variant(self, params):
        return "clipped" if "clip_lo" in params else ""

    def validate(self, params, init, dt):
        if "clip_lo" in params and params["clip_lo"] > params["clip_hi"]:
            return [("clip", f"clip [{params['clip_lo']:g}, {params['clip_hi']:g}]: lo is "
                             "above hi")]
        return []

    def steady(self, a, params):
        if "clip_lo" in params:
            return np.clip(a, params["clip_lo"], params["clip_hi"])
        return np.array(a, dtype=float)

    def reference_step(self, a, state, params, dt):
        if "clip_lo" in params:
            return min(max(a, params["clip_lo"]), params["clip_hi"])
        return a

    def kernel(self, group):
        if group.variant == "clipped":
            return _Clip(group.params["clip_lo"], group.params["clip_hi"])
        return Kernel()  # the identity: the matrix product already wrote the output
