"""`tanh`: the kernel equals math.tanh, in every engine mode."""

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from kernels import compare

ACTS = st.lists(st.floats(-6, 6), min_size=4, max_size=4)


@settings(max_examples=15, deadline=None, derandomize=True)
@given(rows=st.lists(ACTS, min_size=1, max_size=12))
def test_kernel_matches_reference(rows):
    compare("tanh", [{}] * 4, [0.0] * 4, np.array(rows))
