"""`linear`: the identity, or a clip to [lo, hi]; the clipped neurons are their own group."""

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from kernels import compare

from netspec.pipeline import loads


@settings(max_examples=15, deadline=None, derandomize=True)
@given(rows=st.lists(st.lists(st.floats(-5, 5), min_size=3, max_size=3), min_size=1,
                     max_size=10),
       lo=st.floats(-2, 0), width=st.floats(0, 3))
def test_kernel_matches_reference(rows, lo, width):
    fields = [{}, {"clip": [lo, lo + width]}, {"clip": [-1, 1]}]
    compare("linear", fields, [0.0, 0.0, 0.0], np.array(rows))


def test_clip_order_is_checked_after_evaluation():
    text = ("netspec: 1\nname: c\nrate_hz: 1\nparameters: {a: 2}\n"
            "neurons:\n  - {id: M, type: linear, clip: [a, 1]}\n")
    try:
        loads(text)
    except ValueError as exc:
        (d,) = exc.diagnostics
        assert (d.code, d.line, d.col) == ("bad-value", 6, 33)
        assert "lo is above hi" in d.message
    else:
        raise AssertionError("clip [2, 1] was accepted")
