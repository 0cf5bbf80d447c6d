"""Every shipped YAML file is checked, compiled and stepped; outputs stay finite and in range."""

from pathlib import Path

import numpy as np
import pytest

from netspec.cli import main
from netspec.engine import Engine
from netspec.pipeline import load
from netspec.views.info import summary

ROOT = Path(__file__).resolve().parent.parent
SHIPPED = sorted(p for p in (ROOT / "networks").rglob("*.yaml") if "overlays" not in p.parts)


def test_there_are_generic_networks_besides_the_beetle():
    names = {p.stem for p in SHIPPED if "modules" not in p.parts}
    assert "dung_beetle" in names and len(names - {"dung_beetle"}) >= 2


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: str(p.relative_to(ROOT)))
def test_shipped_file_checks_and_steps(path, capsys):
    assert main(["check", str(path)]) == 0, capsys.readouterr().err
    loaded = load(path)
    net = loaded.compiled
    behaviours = list(net.behaviours) or [None]
    for b in behaviours:
        trace = Engine(net).run(400, behaviour=b)
        assert np.isfinite(trace.to_numpy()).all()
        for m in net.motors:
            col = trace[m]
            lo, hi = -1e9, 1e9
            neuron = loaded.resolved.neuron(m)
            if "clip_lo" in neuron.params:
                lo, hi = neuron.params["clip_lo"].value, neuron.params["clip_hi"].value
            assert col.min() >= lo and col.max() <= hi


OVERLAYS = sorted((ROOT / "networks" / "overlays").glob("*.yaml"))


@pytest.mark.parametrize("path", OVERLAYS, ids=lambda p: p.name)
def test_shipped_overlays_load_name_real_parameters_and_run(path, tmp_path):
    from netspec.pipeline import load_overlay
    base = load(ROOT / "networks" / "dung_beetle.yaml")
    values = load_overlay(str(path), base.name)
    assert values and set(values) <= set(base.parameters)
    assert main(["run", str(ROOT / "networks" / "dung_beetle.yaml"), "--overlay", str(path),
                 "--behaviour", "ball_rolling_flat", "--scene", "ball_flat", "--duration",
                 "1", "--out", str(tmp_path / "r")]) == 0


def test_dung_beetle_has_the_fig2_structure():
    loaded = load(ROOT / "networks" / "dung_beetle.yaml")
    info = summary(loaded)
    assert info["instances"] == {"so2_cpg": 1, "pcpg": 4, "vrn": 12}
    assert info["inputs"] == ["I1", "I2", "I3", "I4"]
    assert len(info["motors"]) == 18
    assert info["behaviours"] == ["forward_walking", "backward_walking", "ball_rolling_flat",
                                  "ball_rolling_slope"]
    hidden = [n.name for n in loaded.resolved.neurons if n.role == "hidden"]
    assert hidden == [f"H{i}" for i in range(1, 7)]
    for leg in ("FL", "ML", "HL", "FR", "MR", "HR"):
        for joint in ("BC", "CF", "FT"):
            assert f"{leg}_{joint}" in info["motors"]


def test_table1_behaviours_are_one_hot():
    net = load(ROOT / "networks" / "dung_beetle.yaml").compiled
    for k, b in enumerate(["forward_walking", "backward_walking", "ball_rolling_flat",
                           "ball_rolling_slope"], start=1):
        assert net.behaviours[b] == {f"I{i}": float(i == k) for i in range(1, 5)}


def test_backward_walking_reverses_only_the_bc_phase():
    """BC motor signals invert between forward and backward walking; CF ones do not."""
    loaded = load(ROOT / "networks" / "dung_beetle.yaml")
    net = loaded.compiled
    fw = Engine(net).run(400, behaviour="forward_walking")
    bw = Engine(net).run(400, behaviour="backward_walking")
    assert np.corrcoef(fw["FL_BC"][200:], bw["FL_BC"][200:])[0, 1] < -0.99
    np.testing.assert_allclose(fw["FL_CF"][200:], bw["FL_CF"][200:], atol=1e-12)
