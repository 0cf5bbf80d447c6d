"""The CLI contract of DESIGN.md for check, info and simulate."""

import csv
import json

import numpy as np
import pytest

from netspec.cli import main


def test_info_json_has_the_contract_keys(root, capsys):
    assert main(["info", str(root / "networks" / "dung_beetle.yaml"), "--json"]) == 0
    info = json.loads(capsys.readouterr().out)
    for key in ("neurons", "synapses", "instances", "inputs", "motors", "behaviours"):
        assert key in info
    assert info["neurons"] == 118
    assert info["synapses"] == 290
    assert info["instances"] == {"pcpg": 4, "so2_cpg": 1, "vrn": 12}


def test_info_text(root, capsys):
    assert main(["info", str(root / "networks" / "so2_oscillator.yaml")]) == 0
    out = capsys.readouterr().out
    assert "neurons:    2" in out and "synapses:   4" in out


def test_simulate_writes_traces(root, tmp_path, capsys):
    out = tmp_path / "sim"
    rc = main(["simulate", str(root / "networks" / "so2_oscillator.yaml"), "--steps", "50",
               "--out", str(out), "--param", "MI=0.05", "--plot"])
    assert rc == 0, capsys.readouterr().err
    rows = list(csv.reader((out / "traces.csv").open()))
    assert rows[0] == ["step", "C1", "C2"]
    assert len(rows) == 52
    assert rows[1] == ["0", "0.1", "0.1"]  # row 0 = initial outputs
    c1 = float(rows[2][1])
    assert c1 == pytest.approx(np.tanh(1.4 * 0.1 + (0.18 + 0.05) * 0.1), rel=1e-15)
    manifest = json.loads((out / "manifest.json").read_text())
    assert manifest["parameters"] == {"MI": 0.05}
    assert len(manifest["network_sha256"]) == 64
    png = (out / "traces.png").read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 10_000
    assert not list(out.glob(".*.tmp"))


def test_simulate_behaviour_and_set(root, tmp_path, capsys):
    out = tmp_path / "sim"
    rc = main(["simulate", str(root / "networks" / "dung_beetle.yaml"), "--steps", "5",
               "--out", str(out), "--behaviour", "backward_walking", "--set", "H3=0.5"])
    assert rc == 0, capsys.readouterr().err
    rows = list(csv.DictReader((out / "traces.csv").open()))
    assert float(rows[1]["I2"]) == 1.0 and float(rows[1]["I1"]) == 0.0
    assert float(rows[1]["H3"]) == 0.5  # the set input alone: I2 was still 0 at step 0
    # plus I2's weight (-g_walk_BC_hind) one step on
    assert float(rows[2]["H3"]) == pytest.approx(0.5 - 0.105)


def test_simulate_mistakes_are_diagnostics(root, tmp_path, capsys):
    net = str(root / "networks" / "dung_beetle.yaml")
    assert main(["simulate", net, "--steps", "5", "--out", str(tmp_path / "a"),
                 "--behaviour", "forward_walkin"]) == 1
    err = capsys.readouterr().err
    assert "unknown-behaviour" in err and "did you mean 'forward_walking'" in err
    assert main(["simulate", net, "--steps", "5", "--out", str(tmp_path / "b"),
                 "--param", "MJ=1"]) == 1
    assert "did you mean 'MI'" in capsys.readouterr().err
    assert main(["simulate", net, "--steps", "5", "--out", str(tmp_path / "c"),
                 "--set", "CPG.C3=1"]) == 1
    assert "unknown-neuron" in capsys.readouterr().err
    assert not (tmp_path / "a").exists() and not (tmp_path / "c").exists()


def test_check_many_files_reports_each(root, capsys):
    good = str(root / "networks" / "so2_oscillator.yaml")
    bad = str(root / "tests" / "data" / "invalid" / "05_unknown_neuron.yaml")
    assert main(["check", good, bad]) == 1
    captured = capsys.readouterr()
    assert "ok" in captured.out and "unknown-neuron" in captured.err
