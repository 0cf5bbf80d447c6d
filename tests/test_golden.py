"""Golden dynamics of the generic modules, against controller.md's computed numbers."""

import numpy as np
import pytest

from netspec.engine import Engine
from netspec.pipeline import load


def upward_crossings(x, level=0.0):
    return np.where((x[:-1] < level) & (x[1:] >= level))[0]


@pytest.fixture(scope="module")
def beetle(request):
    loaded = load(request.config.rootpath / "networks" / "dung_beetle.yaml")
    return Engine(loaded.compile()).run(1200, behaviour="forward_walking")


def test_cpg_period_and_amplitude(beetle):
    """MI = 0.03: period ~87.5 steps, amplitude ~0.877 (controller.md section 1)."""
    c1 = beetle["CPG.C1"][300:]
    ups = upward_crossings(c1)
    period = np.mean(np.diff(ups))
    assert period == pytest.approx(87.5, abs=0.6)
    assert c1.max() == pytest.approx(0.877, abs=0.003)
    assert -c1.min() == pytest.approx(0.877, abs=0.003)


def test_c2_leads_c1_by_a_quarter_period(beetle):
    c1, c2 = beetle["CPG.C1"][300:], beetle["CPG.C2"][300:]
    lag = (upward_crossings(c1)[0] - upward_crossings(c2)[0]) % 87.5
    assert lag == pytest.approx(22, abs=2)


def ramps(y):
    """Lengths of the rising and falling runs of a sawtooth."""
    d = np.sign(np.diff(y))
    runs, cur, n = [], d[0], 0
    for s in d:
        if s == cur or s == 0:
            n += 1
        else:
            runs.append((cur, n))
            cur, n = s, 1
    return runs


def test_pcpg_rise_fall_and_antiphase(beetle):
    """Threshold 0.85: rise ~15 steps, fall ~73; PCPG1 and PCPG2 half a period apart."""
    p1, p2 = beetle["PCPG1.out"][300:], beetle["PCPG2.out"][300:]
    runs = ramps(p1)[1:-1]
    rises = [n for s, n in runs if s > 0]
    falls = [n for s, n in runs if s < 0]
    assert np.median(rises) == pytest.approx(15, abs=1)
    assert np.median(falls) == pytest.approx(73, abs=1)
    assert p1.min() >= -1 and p1.max() <= 1
    peaks1 = np.where((p1[1:-1] > p1[:-2]) & (p1[1:-1] >= p1[2:]))[0]
    peaks2 = np.where((p2[1:-1] > p2[:-2]) & (p2[1:-1] >= p2[2:]))[0]
    shift = (peaks2[0] - peaks1[0]) % 87.5
    assert shift == pytest.approx(87.5 / 2, abs=1.5)


def test_pcpg_first_cycle_is_a_sawtooth(beetle):
    """Remembered durations start at 15/73, so there is no square wave at start-up."""
    p1 = beetle["PCPG1.out"][:90]
    jumps = np.abs(np.diff(p1[1:]))
    assert (jumps <= 2 / 15 + 1e-9).sum() >= len(jumps) - 3


VRN_TABLE = [(1, 0.602), (0.8, 0.550), (0.5, 0.407), (0.3, 0.260), (0.2, 0.176),
             (0.1, 0.089), (0, 0.0), (-0.5, -0.407), (-1, -0.602)]


@pytest.mark.parametrize("h,expected", VRN_TABLE)
@pytest.mark.parametrize("p", [1.0, -1.0])
def test_vrn_gain_table(tmp_path, root, h, expected, p):
    """VRN output at P = +-1 for each H (controller.md section 3 table), via the module."""
    text = f"""netspec: 1
name: vrn_probe
rate_hz: 15
modules:
  vrn: {{file: {root / 'networks' / 'modules' / 'vrn.yaml'}}}
neurons:
  - {{id: P, type: linear, bias: {p}, init: {p}}}
  - {{id: H, type: linear, bias: {h}, init: {h}}}
instances:
  - {{id: V, module: vrn}}
synapses:
  - {{from: P, to: V.x, weight: 1.75}}
  - {{from: H, to: V.y, weight: 1.0}}
"""
    path = tmp_path / "vrn.yaml"
    path.write_text(text)
    net = load(path).compiled
    engine = Engine(net)
    engine.run(10)
    assert engine.output("V.out") == pytest.approx(p * expected, abs=0.0015)


def test_vrn_type_equals_vrn_module(tmp_path, root):
    """The built-in `vrn` neuron type expands to exactly the shipped vrn module."""
    common = """netspec: 1
name: eq
rate_hz: 15
modules:
  vrn: {{file: {mod}}}
neurons:
  - {{id: S, type: tanh, init: 0.3}}
  - {{id: G, type: linear, bias: 0.7}}
  {extra}
synapses:
  - {{from: S, to: S, weight: 1.2}}
  - {{from: S, to: {x}, weight: 1.75}}
  - {{from: G, to: {y}, weight: 1.0}}
"""
    mod = root / "networks" / "modules" / "vrn.yaml"
    a = tmp_path / "a.yaml"
    a.write_text(common.format(mod=mod, extra="- {id: V, type: vrn}", x="V.x", y="V.y"))
    b = tmp_path / "b.yaml"
    b.write_text(common.format(mod=mod, extra="", x="V.x", y="V.y")
                 .replace("synapses:", "instances:\n  - {id: V, module: vrn}\nsynapses:"))
    out_a = Engine(load(a).compiled).run(60)["V"]
    out_b = Engine(load(b).compiled).run(60)["V.out"]
    np.testing.assert_array_equal(out_a, out_b)
