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
    from netspec.pipeline import load
    g = load(root / "networks" / "dung_beetle.yaml").parameters["g_walk_BC_hind"]
    assert float(rows[2]["H3"]) == pytest.approx(0.5 - g)


def test_simulate_mistakes_are_diagnostics(root, tmp_path, capsys):
    net = str(root / "networks" / "dung_beetle.yaml")
    # mistakes on the command line are usage errors: exit 2, as argparse's own
    assert main(["simulate", net, "--steps", "5", "--out", str(tmp_path / "a"),
                 "--behaviour", "forward_walkin"]) == 2
    err = capsys.readouterr().err
    assert "unknown-behaviour" in err and "did you mean 'forward_walking'" in err
    assert main(["simulate", net, "--steps", "5", "--out", str(tmp_path / "b"),
                 "--param", "MJ=1"]) == 2
    assert "did you mean 'MI'" in capsys.readouterr().err
    assert main(["simulate", net, "--steps", "5", "--out", str(tmp_path / "c"),
                 "--set", "CPG.C3=1"]) == 2
    assert "unknown-neuron" in capsys.readouterr().err
    assert not (tmp_path / "a").exists() and not (tmp_path / "c").exists()


def test_check_many_files_reports_each(root, capsys):
    good = str(root / "networks" / "so2_oscillator.yaml")
    bad = str(root / "tests" / "data" / "invalid" / "05_unknown_neuron.yaml")
    assert main(["check", good, bad]) == 1
    captured = capsys.readouterr()
    assert "ok" in captured.out and "unknown-neuron" in captured.err


@pytest.mark.parametrize("command", ["check", "info", "simulate", "render", "lint", "schema",
                                     "diff", "run", "tune", "examples", "completion"])
def test_every_command_help_has_an_example(command, capsys):
    with pytest.raises(SystemExit) as exc:
        main([command, "--help"])
    assert exc.value.code == 0
    out = capsys.readouterr().out
    assert "examples:\n  netspec " + command in out


def test_help_shows_the_defaults(capsys):
    with pytest.raises(SystemExit):
        main(["run", "--help"])
    out = " ".join(capsys.readouterr().out.split())  # help text wraps lines
    assert "(default: dung_beetle)" in out and "(default: 120.0)" in out
    assert "(default: None)" not in out


def test_check_formats_json_and_github(root, capsys):
    bad = str(root / "tests" / "data" / "invalid" / "05_unknown_neuron.yaml")
    assert main(["check", bad, "--format", "json"]) == 1
    report = json.loads(capsys.readouterr().out)
    (d,) = report["diagnostics"]
    assert (d["file"], d["line"], d["col"], d["code"]) == (bad, 9, 20, "unknown-neuron")
    assert report["failed"] == [bad] and report["ok"] is False
    assert main(["check", bad, "--format", "github"]) == 1
    line = capsys.readouterr().out.strip()
    assert line.startswith(f"::error file={bad},line=9,col=20,title=netspec unknown-neuron::")


def test_completion_and_a_closed_pipe(tmp_path):
    import subprocess
    import sys
    comp = subprocess.run([sys.executable, "-m", "netspec", "completion", "bash"],
                          capture_output=True, text=True)
    assert comp.returncode == 0 and "netspec" in comp.stdout and "simulate" in comp.stdout
    pipe = subprocess.run(f"{sys.executable} -m netspec schema | head -1", shell=True,
                          capture_output=True, text=True)
    assert pipe.stdout == "{\n" and pipe.stderr == ""
