"""`sigmoid`: the logistic function 1 / (1 + e^-a), without overflow at large |a|."""

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from kernels import compare

from netspec import neurons

ACTS = st.lists(st.floats(-800, 800), min_size=3, max_size=3)


@settings(max_examples=15, deadline=None, derandomize=True)
@given(rows=st.lists(ACTS, min_size=1, max_size=12))
def test_kernel_matches_reference(rows):
    compare("sigmoid", [{}] * 3, [0.0] * 3, np.array(rows))


def test_values_and_range():
    t = neurons.get("sigmoid")
    a = np.array([-1000.0, -2.0, 0.0, 2.0, 1000.0])
    out = np.empty_like(a)
    with np.errstate(all="raise"):
        t.forward(a, out)
    np.testing.assert_allclose(out, [0.0, 1 / (1 + math.e ** 2), 0.5, 1 / (1 + math.e ** -2),
                                     1.0], rtol=1e-15, atol=1e-300)
