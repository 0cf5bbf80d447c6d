"""`threshold_sawtooth` (the PCPG unit): kernels against the scalar rule, the first_phase
start-up rules, and the lab's own PCPG class from its description (issue: start-up rule)."""

from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from kernels import compare

from netspec.engine import Engine
from netspec.pipeline import loads

CPG_MODULE = Path(__file__).resolve().parents[2] / "networks" / "modules" / "so2_cpg.yaml"

FIELDS = st.fixed_dictionaries(
    {"threshold": st.floats(-0.5, 0.9), "first_phase": st.sampled_from(["skip", "remember"])},
    optional={"initial_rise_steps": st.integers(1, 20), "initial_fall_steps": st.integers(1, 20)})


@settings(max_examples=25, deadline=None, derandomize=True)
@given(fields=st.lists(FIELDS, min_size=1, max_size=4), data=st.data())
def test_kernel_matches_reference(fields, data):
    """Random activations (square waves of random phase lengths, so phases end and are
    remembered) through the ramp (fast path), batched and direct (zero-delay) kernels."""
    n = len(fields)
    lengths = data.draw(st.lists(st.integers(1, 9), min_size=2, max_size=12))
    rows, level = [], data.draw(st.floats(-1, 1))
    for length in lengths:
        for _ in range(length):
            rows.append([level + 0.01 * i for i in range(n)])
        level = -level if abs(level) > 0.01 else 0.95
    compare("threshold_sawtooth", fields, [0.0] * n, np.array(rows))


class LabPCPG:
    """The lab's PCPG class as issue 7 and controller.md section 2 describe it: s starts at 0
    and both stored lengths at 0; counters count the steps of the current phase; at a +1 -> -1
    transition D_up = the n_up just before it, at -1 -> +1 D_down = the n_down; while the stored
    length of the current phase is 0 the output is s."""

    def __init__(self, theta):
        self.theta = theta
        self.s, self.n_up, self.n_down, self.d_up, self.d_down = 0, 0, 0, 0, 0

    def step(self, p):
        s = 1 if p >= self.theta else -1
        if self.s == 1 and s == -1:
            self.d_up = self.n_up
        if self.s == -1 and s == 1:
            self.d_down = self.n_down
        self.s = s
        if s == 1:
            self.n_up, self.n_down = self.n_up + 1, 0
            y = 2 * self.n_up / self.d_up - 1 if self.d_up else 1.0
        else:
            self.n_down, self.n_up = self.n_down + 1, 0
            y = 1 - 2 * self.n_down / self.d_down if self.d_down else -1.0
        return min(max(y, -1.0), 1.0)


def pcpg_network(first_phase: str, initial: str = "") -> str:
    return f"""netspec: 1
name: p
rate_hz: 15
modules:
  cpg: {{file: {CPG_MODULE}}}
instances:
  - {{id: CPG, module: cpg}}
neurons:
  - {{id: P, type: threshold_sawtooth, threshold: 0.85, first_phase: {first_phase}{initial}}}
synapses:
  - {{from: CPG.C1, to: P, weight: 1}}
"""


def test_remember_follows_the_lab_class_from_step_1():
    net = loads(pcpg_network("remember")).compile()
    trace = Engine(net).run(400)
    lab = LabPCPG(0.85)
    expected = [0.0] + [lab.step(p) for p in trace["CPG.C1"][:-1]]
    np.testing.assert_allclose(trace["P"], expected, rtol=0, atol=1e-12)


def test_skip_differs_only_in_the_phase_that_holds_step_1():
    """With skip the first phase's length is never stored: its successor phase of the same
    sign is a square wave in 'skip' but a ramp in 'remember'; from the next crossing on, both
    have measured every length and agree."""
    skip = Engine(loads(pcpg_network("skip")).compile()).run(400)["P"]
    remember = Engine(loads(pcpg_network("remember")).compile()).run(400)["P"]
    differ = np.flatnonzero(np.abs(skip - remember) > 1e-12)
    assert len(differ) > 0
    assert differ.max() < 200  # the CPG's first two periods, then identical
    np.testing.assert_allclose(skip[200:], remember[200:], atol=1e-12)


def test_initial_lengths_give_a_sawtooth_from_the_first_cycle():
    trace = Engine(loads(pcpg_network("skip", ", initial_rise_steps: 15, "
                                               "initial_fall_steps: 73")).compile()).run(90)
    jumps = np.abs(np.diff(trace["P"][1:]))
    assert (jumps <= 2 / 15 + 1e-9).sum() >= len(jumps) - 3


def test_initial_lengths_below_one_are_located_errors():
    with pytest.raises(ValueError) as exc:
        loads("netspec: 1\nname: p\nrate_hz: 15\nneurons:\n"
              "  - {id: P, type: threshold_sawtooth, threshold: 0.5, initial_rise_steps: 0}\n")
    (d,) = exc.value.diagnostics
    assert (d.code, d.line, d.col) == ("bad-value", 5, 75)
