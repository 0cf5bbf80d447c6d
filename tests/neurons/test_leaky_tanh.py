"""`leaky_tanh`: a CTRNN neuron, Euler-integrated: a += (dt/tau)(-a + input), o = tanh(a)."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from kernels import compare

from netspec.engine import Engine
from netspec.pipeline import loads


@settings(max_examples=15, deadline=None, derandomize=True)
@given(rows=st.lists(st.lists(st.floats(-3, 3), min_size=3, max_size=3), min_size=1,
                     max_size=12),
       taus=st.lists(st.floats(0.1, 5.0), min_size=3, max_size=3),
       inits=st.lists(st.floats(-0.9, 0.9), min_size=3, max_size=3))
def test_kernel_matches_reference(rows, taus, inits):
    compare("leaky_tanh", [{"tau": t} for t in taus], inits, np.array(rows), tol=1e-11)


def test_step_response_is_the_euler_exponential():
    """A constant input u: a(k) = u (1 - (1 - dt/tau)^k), o = tanh(a); tau = dt is tanh."""
    text = ("netspec: 1\nname: l\nrate_hz: 20\nneurons:\n"
            "  - {id: slow, type: leaky_tanh, tau: 0.5}\n"
            "  - {id: fast, type: leaky_tanh, tau: 0.05}\n")
    net = loads(text).compile()
    trace = Engine(net).run(40, inputs={"slow": 0.8, "fast": 0.8})
    k = np.arange(41)
    np.testing.assert_allclose(trace["slow"], np.tanh(0.8 * (1 - (1 - 0.1) ** k)), atol=1e-12)
    np.testing.assert_allclose(trace["fast"][1:], math.tanh(0.8), atol=1e-15)


@pytest.mark.parametrize("fields,code,message", [
    ("tau: 0", "bad-value", "tau must be positive"),
    ("tau: 1, init: 1.0", "bad-value", "must lie in (-1, 1)"),
])
def test_bad_fields_are_located_errors(fields, code, message):
    text = f"netspec: 1\nname: l\nrate_hz: 20\nneurons:\n  - {{id: x, type: leaky_tanh, {fields}}}\n"
    with pytest.raises(ValueError) as exc:
        loads(text)
    (d,) = exc.value.diagnostics
    assert d.code == code and message in d.message and d.line == 5
