"""Every shipped YAML file is checked, compiled and stepped; outputs stay finite and in range."""

from pathlib import Path

import numpy as np
import pytest

from netspec.cli import main
from netspec.engine import Engine
from netspec.graph import summary
from netspec.load import load

ROOT = Path(__file__).resolve().parent.parent
SHIPPED = sorted((ROOT / "networks").rglob("*.yaml"))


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
        trace = Engine(net, inputs=net.behaviours[b] if b else {}).run(400)
        assert np.isfinite(trace).all()
        names = [net.names[i] for i in net.declared]
        for m in net.motors:
            col = trace[:, names.index(m)]
            lo, hi = -1e9, 1e9
            neuron = loaded.resolved.neuron(m)
            if "clip_lo" in neuron.params:
                lo, hi = neuron.params["clip_lo"].value, neuron.params["clip_hi"].value
            assert col.min() >= lo and col.max() <= hi


def test_dung_beetle_has_the_fig2_structure():
    loaded = load(ROOT / "networks" / "dung_beetle.yaml")
    info = summary(loaded.resolved, loaded.graph)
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
    names = [net.names[i] for i in net.declared]
    fw = Engine(net, inputs=net.behaviours["forward_walking"]).run(400)[200:]
    bw = Engine(net, inputs=net.behaviours["backward_walking"]).run(400)[200:]
    bc, cf = names.index("FL_BC"), names.index("FL_CF")
    assert np.corrcoef(fw[:, bc], bw[:, bc])[0, 1] < -0.99
    np.testing.assert_allclose(fw[:, cf], bw[:, cf], atol=1e-12)
