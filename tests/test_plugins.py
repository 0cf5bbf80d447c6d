"""Neuron types from other packages: the example plugin (examples/softsign_plugin), installed
into the test environment, works in every command; a broken plugin never breaks netspec."""

import csv
import json
import subprocess
import sys
from importlib import metadata
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
PLUGIN = ROOT / "examples" / "softsign_plugin"
QUADRUPED = ROOT / "tests" / "data" / "quadruped"


@pytest.fixture(scope="session")
def softsign():
    """Install the example plugin (as a user would: pip install of its folder) once."""
    try:
        metadata.distribution("netspec-softsign")
    except metadata.PackageNotFoundError:
        proc = subprocess.run([sys.executable, "-m", "pip", "install", "-q", "--no-deps",
                               str(PLUGIN)], capture_output=True, text=True)
        assert proc.returncode == 0, proc.stdout + proc.stderr
    return PLUGIN


def netspec(*args, cwd=None):
    """The CLI in a fresh interpreter, so entry points are read as a user's shell would."""
    return subprocess.run([sys.executable, "-m", "netspec", *map(str, args)],
                          capture_output=True, text=True, cwd=cwd)


def test_the_example_class_is_exactly_the_contract():
    text = (PLUGIN / "netspec_softsign" / "softsign.py").read_text()
    assert "class Softsign(NeuronType):" in text and 'name = "softsign"' in text
    assert "np.divide(a, 1.0 + np.abs(a), out=out)" in text
    assert "register" not in text  # the entry point is all it takes


def test_check_info_simulate_lint_render_accept_the_plugin_type(softsign, tmp_path):
    demo = softsign / "softsign_demo.yaml"
    assert netspec("check", demo).returncode == 0
    info = netspec("info", demo, "--json")
    assert json.loads(info.stdout)["neuron_types"] == {"softsign": 1, "tanh": 2}
    out = tmp_path / "sim"
    sim = netspec("simulate", demo, "--steps", "30", "--out", out, "--param", "gain=2")
    assert sim.returncode == 0, sim.stderr
    rows = list(csv.DictReader((out / "traces.csv").open()))
    for k in range(1, 31):
        a = 2 * float(rows[k - 1]["C1"])
        assert float(rows[k]["squashed"]) == pytest.approx(a / (1 + abs(a)), rel=1e-15)
    lint = netspec("lint", demo)
    assert lint.returncode == 0 and "0 warning(s)" in lint.stdout
    svg = tmp_path / "demo.svg"
    assert netspec("render", demo, "-o", svg).returncode == 0
    assert b"squashed" in svg.read_bytes()
    wrong = tmp_path / "wrong.yaml"
    wrong.write_text(demo.read_text().replace("type: softsign", "type: softsine"))
    bad = netspec("check", wrong)
    assert bad.returncode == 1 and "did you mean 'softsign'?" in bad.stderr


def test_run_drives_a_robot_through_plugin_neurons(softsign, tmp_path):
    """The quadruped's trot with softsign neurons between the CPG and the motors."""
    text = (QUADRUPED / "trot.yaml").read_text().replace(
        "../../../networks/modules/so2_cpg.yaml", str(ROOT / "networks/modules/so2_cpg.yaml"))
    text = text.replace("model: .", f"model: {QUADRUPED}")
    text = text.replace("  - {id: go, type: linear, role: input}",
                        "  - {id: go, type: linear, role: input}\n"
                        "  - {id: S1, type: softsign}\n  - {id: S2, type: softsign}")
    text = text.replace("{from: CPG.C1, to: LF_swing, weight: 1 * amp}",
                        "{from: CPG.C1, to: S1, weight: 3}\n"
                        "  - {from: S1, to: LF_swing, weight: 1 * amp}")
    text = text.replace("{from: CPG.C2, to: LF_lift, weight: 1 * amp}",
                        "{from: CPG.C2, to: S2, weight: 3}\n"
                        "  - {from: S2, to: LF_lift, weight: 1 * amp}")
    net = tmp_path / "soft_trot.yaml"
    net.write_text(text)
    run = netspec("run", net, "--duration", "2", "--out", tmp_path / "run")
    assert run.returncode == 0, run.stderr
    metrics = json.loads((tmp_path / "run" / "metrics.json").read_text())
    assert not metrics["fell"]


def test_a_broken_plugin_is_a_warning_not_a_crash(tmp_path):
    """An entry point whose module does not import: netspec says so and carries on."""
    dist = tmp_path / "broken_plugin-1.0.dist-info"
    dist.mkdir()
    (dist / "METADATA").write_text("Metadata-Version: 2.1\nName: broken-plugin\nVersion: 1.0\n")
    (dist / "entry_points.txt").write_text(
        "[netspec.neuron_types]\nbroken = no_such_module_anywhere:Broken\n")
    env = {"PYTHONPATH": str(tmp_path), "PATH": "/usr/bin:/bin"}
    proc = subprocess.run([sys.executable, "-m", "netspec", "check",
                           str(ROOT / "networks" / "so2_oscillator.yaml")],
                          capture_output=True, text=True, env=env)
    assert proc.returncode == 0, proc.stderr
    assert "warning: neuron type plugin 'broken'" in proc.stderr
    assert "Traceback" not in proc.stderr
