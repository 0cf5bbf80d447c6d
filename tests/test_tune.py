"""`netspec tune`: an overlay for review, JSON state replayed on resume (a kill loses nothing
but the generation under way), failed candidates recorded, used folders protected."""

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from netspec.cli import main

ROOT = Path(__file__).resolve().parent.parent
NET = ROOT / "networks" / "dung_beetle.yaml"
QUAD = ROOT / "tests" / "data" / "quadruped" / "trot.yaml"


def quadruped(tmp_path, extra="") -> Path:
    """The test quadruped's trot, with `amp` tunable (and `extra` lines of neurons)."""
    text = QUAD.read_text().replace("model: .", f"model: {QUAD.parent}")
    text = text.replace("  - {id: go, type: linear, role: input}",
                        "  - {id: go, type: linear, role: input}" + extra)
    text += "tunable:\n  amp: {min: -2.0, max: 0.6}\n"
    p = tmp_path / "trot.yaml"
    p.write_text(text.replace("../../../networks/modules/", "modules/"))
    return p


def tune_args(net, out, *more):
    return ["tune", str(net), "--behaviour", "trot", "--duration", "0.5", "--seeds", "0",
            "--popsize", "2", "--workers", "1", "--out", str(out), *more]


def test_tune_writes_an_overlay_and_resumes(tmp_path, capsys):
    out = tmp_path / "tune"
    before = NET.read_text()
    common = ["tune", str(NET), "--behaviour", "forward_walking", "--duration", "2",
              "--seeds", "0", "--params", "g_walk_BC_front", "--popsize", "2", "--workers", "1",
              "--out", str(out)]
    assert main(common + ["--generations", "1"]) == 0
    overlay = (out / "overlay.yaml").read_text()
    assert "overlay_of: dung_beetle" in overlay and "g_walk_BC_front:" in overlay
    assert NET.read_text() == before  # the network is not edited
    assert main(common + ["--generations", "2", "--resume"]) == 0  # up to 2 in all
    rows = (out / "history.csv").read_text().splitlines()
    assert len(rows) == 1 + 2 * 2
    state = json.loads((out / "search.json").read_text())
    assert [g["generation"] for g in state["generations"]] == [1, 2]
    run_dir = tmp_path / "tuned"
    assert main(["run", str(NET), "--overlay", str(out / "overlay.yaml"), "--duration", "1",
                 "--out", str(run_dir)]) == 0
    used = json.loads((run_dir / "manifest.json").read_text())["parameters"]["g_walk_BC_front"]
    overlay = (out / "overlay.yaml").read_text()  # the resumed search's best
    value = float(overlay.split("g_walk_BC_front:")[1].split()[0])
    assert used == pytest.approx(value)
    other = ROOT / "networks" / "so2_oscillator.yaml"
    assert main(["run", str(other), "--overlay", str(out / "overlay.yaml"), "--out",
                 str(tmp_path / "x")]) == 1
    err = capsys.readouterr().err
    assert err.count("error[") == 1 and "overlay-mismatch" in err


def test_a_used_folder_is_refused_unless_resume_or_force(tmp_path, capsys):
    net, out = quadruped(tmp_path), tmp_path / "t"
    assert main(tune_args(net, out, "--generations", "1")) == 0
    before = (out / "search.json").read_text()
    assert main(tune_args(net, out, "--generations", "1")) == 1
    assert "output-exists" in capsys.readouterr().err
    assert (out / "search.json").read_text() == before
    assert main(tune_args(net, out, "--generations", "1", "--popsize", "3", "--resume")) == 1
    assert "resume-mismatch" in capsys.readouterr().err
    assert main(tune_args(net, out, "--generations", "1", "--force")) == 0


def test_failing_candidates_are_recorded_not_fatal(tmp_path):
    """amp is also a leaky_tanh's tau here: a negative candidate is an invalid network."""
    net = quadruped(tmp_path, "\n  - {id: L, type: leaky_tanh, tau: amp}")
    out = tmp_path / "t"
    assert main(tune_args(net, out, "--generations", "4", "--sigma", "0.3")) == 0
    gens = json.loads((out / "search.json").read_text())["generations"]
    errors = [e for g in gens for e in g["errors"] if e]
    assert errors and all("tau must be positive" in e for e in errors)
    assert all(s == -10.0 for g in gens for s, e in zip(g["scores"], g["errors"]) if e)


def test_kill_then_resume_equals_an_uninterrupted_search(tmp_path):
    net = quadruped(tmp_path)
    whole, killed = tmp_path / "whole", tmp_path / "killed"
    assert main(tune_args(net, whole, "--generations", "3")) == 0
    proc = subprocess.Popen([sys.executable, "-m", "netspec",
                             *tune_args(net, killed, "--generations", "3")],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                            start_new_session=True)
    deadline = time.time() + 120
    while time.time() < deadline:  # kill -9 once the first generation is on disk
        state = killed / "search.json"
        if state.is_file() and json.loads(state.read_text())["generations"]:
            break
        time.sleep(0.05)
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    saved = json.loads((killed / "search.json").read_text())["generations"]
    assert 1 <= len(saved) <= 3
    assert main(tune_args(net, killed, "--generations", "3", "--resume")) == 0
    a = json.loads((whole / "search.json").read_text())
    b = json.loads((killed / "search.json").read_text())
    assert a == b
    assert (whole / "overlay.yaml").read_text().replace(str(whole), "") == \
        (killed / "overlay.yaml").read_text().replace(str(killed), "")


def test_the_search_scores_the_network_as_it_was_when_it_started(tmp_path, capsys):
    """Candidates are built from the file's text at the start: an edit during a search cannot
    reach it, and resuming after an edit is refused."""
    net = quadruped(tmp_path)
    out = tmp_path / "t"
    assert main(tune_args(net, out, "--generations", "1")) == 0
    saved = json.loads((out / "search.json").read_text())["settings"]["job"]
    assert saved["network_text"] == net.read_text()
    net.write_text(net.read_text().replace("tunable:", "# edited\ntunable:"))
    capsys.readouterr()
    assert main(tune_args(net, out, "--generations", "2", "--resume")) != 0
    assert "resume-mismatch" in capsys.readouterr().err


def test_objectives_as_metric_expressions_score_the_trials(tmp_path):
    """--objective EXPR: the score is the expression of the run's metrics (here exactly the
    built-in `distance` objective written out), so both searches record the same scores."""
    net = quadruped(tmp_path)
    a, b = tmp_path / "a", tmp_path / "b"
    assert main(tune_args(net, a, "--generations", "1", "--objective", "distance")) == 0
    assert main(tune_args(net, b, "--generations", "1", "--objective",
                          "distance_x_m - 2 * lateral_deviation_max_m - fell")) == 0
    sa = json.loads((a / "search.json").read_text())["generations"][0]["scores"]
    sb = json.loads((b / "search.json").read_text())["generations"][0]["scores"]
    assert sa == pytest.approx(sb) and len(set(sa)) == 2
