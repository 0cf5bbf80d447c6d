"""Outputs a user can trust: fresh folders written as one unit, nothing of the user's
overwritten or deleted, strict JSON, and problems found before the work starts."""

import json
from pathlib import Path

import pytest

from netspec.cli import main

ROOT = Path(__file__).resolve().parent.parent
NET = str(ROOT / "networks" / "dung_beetle.yaml")


def test_run_leaves_someone_elses_partial_folder_alone(tmp_path, capsys):
    partial = tmp_path / "run.partial"
    partial.mkdir()
    (partial / "precious.txt").write_text("keep me")
    assert main(["run", NET, "--duration", "1", "--out", str(tmp_path / "run")]) == 1
    assert "output-exists" in capsys.readouterr().err
    assert (partial / "precious.txt").read_text() == "keep me"
    assert not (tmp_path / "run").exists()


def test_outputs_where_a_file_is_are_refused(tmp_path, capsys):
    target = tmp_path / "README.md"
    target.write_text("mine")
    assert main(["simulate", NET, "--steps", "5", "--out", str(target)]) == 1
    assert main(["run", NET, "--duration", "1", "--out", str(target)]) == 1
    err = capsys.readouterr().err
    assert err.count("output-exists") == 2 and target.read_text() == "mine"
    assert main(["render", NET, "-o", str(target / "x.svg")]) == 1
    assert "Traceback" not in capsys.readouterr().err


def test_video_is_checked_before_the_run(tmp_path, capsys):
    existing = tmp_path / "old.mp4"
    existing.write_bytes(b"mine")
    blocker = tmp_path / "a_file"
    blocker.write_text("not a folder")
    for video, code in ((existing, "output-exists"), (blocker / "sub" / "v.mp4",
                                                      "output-unwritable"),
                        (tmp_path / "v.avi", "bad-format")):
        rc = main(["run", NET, "--duration", "30", "--out", str(tmp_path / "r"), "--video",
                   str(video)])
        assert rc in (1, 2) and code in capsys.readouterr().err
    assert existing.read_bytes() == b"mine" and not (tmp_path / "r").exists()
    assert not (tmp_path / "r.partial").exists()


def test_a_run_shorter_than_a_step_is_refused_and_metrics_are_strict_json(tmp_path, capsys):
    assert main(["run", NET, "--duration", "0.01", "--out", str(tmp_path / "a")]) == 2
    assert "shorter than one network step" in capsys.readouterr().err
    assert main(["run", NET, "--duration", str(1 / 15), "--out", str(tmp_path / "b")]) == 0
    text = (tmp_path / "b" / "metrics.json").read_text()
    json.loads(text, parse_constant=lambda c: pytest.fail(f"{c} in metrics.json"))
    m = json.loads(text)
    assert m["motor_outputs_outside_range"] == {"ticks": 0, "max_abs": 0.0}


def test_simulate_streams_and_publishes_one_folder(tmp_path):
    out = tmp_path / "sim"
    assert main(["simulate", NET, "--steps", "5000", "--out", str(out), "--behaviour",
                 "forward_walking"]) == 0
    rows = (out / "traces.csv").read_text().splitlines()
    assert len(rows) == 5002 and rows[-1].startswith("5000,")
    assert sorted(p.name for p in out.iterdir()) == ["manifest.json", "traces.csv"]
    assert not (tmp_path / "sim.partial").exists()
    assert main(["simulate", NET, "--steps", "5", "--out", str(out)]) == 1  # not over it


def test_a_video_in_a_new_folder_is_fine(tmp_path):
    """`make run` writes out/run.mp4 on a fresh clone, where out/ does not exist yet."""
    video = tmp_path / "new" / "deeper" / "v.mp4"
    assert main(["run", NET, "--duration", "1", "--out", str(tmp_path / "r"), "--video",
                 str(video)]) == 0
    assert video.read_bytes()[4:8] == b"ftyp"
