"""Mutants of the shipped files through check, info, lint, simulate and render: located
errors or success, never a traceback or a hang, within a memory limit (tests/fuzz_cli.py)."""

import resource
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
MEMORY = 3 * 1024**3  # address space for the child: a MemoryError would be a finding


def _limit():
    resource.setrlimit(resource.RLIMIT_AS, (MEMORY, MEMORY))


def test_mutated_shipped_files_never_crash(tmp_path):
    proc = subprocess.run([sys.executable, str(ROOT / "tests" / "fuzz_cli.py"), "--examples",
                           "120", "--work", str(tmp_path)], capture_output=True, text=True,
                          preexec_fn=_limit, timeout=900, cwd=ROOT)
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-5000:]
    assert "120 mutants" in proc.stdout


BAD_COMMAND_LINES = [
    ["simulate", "dung_beetle", "--steps", "-1", "--out", "o"],
    ["simulate", "dung_beetle", "--steps", "abc", "--out", "o"],
    ["simulate", "dung_beetle", "--steps", "99999999999", "--out", "o"],
    ["simulate", "dung_beetle", "--steps", "5", "--out", "o", "--set", "=1"],
    ["simulate", "dung_beetle", "--steps", "5", "--out", "o", "--set", "I1=inf"],
    ["simulate", "dung_beetle", "--steps", "5", "--out", "o", "--param", "MI=nan"],
    ["render", "dung_beetle", "-o"], ["render", "dung_beetle", "-o", "x"],
    ["render", "dung_beetle", "-o", "x.svg", "--behaviour", ""],
    ["run", "--slope-deg", "abc"], ["run", "--slope-deg", "-5"], ["run", "--seed", "1.5"],
    ["run", "--duration", "inf"], ["run", "--duration", "-3"], ["run", "--scene", ""],
    ["run", "--behaviour", "ball_rolling_flat", "--scene", "ball_slope", "--slope-deg", "31"],
    ["run", "--param", "nope=1", "--duration", "1", "--out", "o"],
    ["run", "--overlay", "/nonexistent.yaml", "--duration", "1", "--out", "o"],
    ["tune", "dung_beetle", "--behaviour", "forward_walking", "--out", "t", "--workers", "0"],
    ["tune", "dung_beetle", "--behaviour", "forward_walking", "--out", "t", "--popsize", "1"],
    ["tune", "dung_beetle", "--behaviour", "forward_walking", "--out", "t", "--sigma", "nan"],
    ["tune", "dung_beetle", "--behaviour", "forward_walking", "--out", "t", "--sigma", "-1"],
    ["tune", "dung_beetle", "--behaviour", "forward_walking", "--out", "t", "--generations",
     "0"],
    ["tune", "dung_beetle", "--behaviour", "forward_walking", "--out", "t", "--seeds", "-1"],
    ["tune", "dung_beetle", "--behaviour", "forward_walking", "--out", "t", "--seeds", ""],
    ["tune", "dung_beetle", "--behaviour", "nope", "--out", "t"],
    ["tune", "dung_beetle", "--behaviour", "forward_walking", "--out", "t", "--params", "MI"],
    ["tune", "dung_beetle", "--behaviour", "forward_walking", "--out", "t", "--resume"],
    ["info", "nonexistent"], ["info", ""], ["check"], ["diff", "dung_beetle"],
    ["diff", "dung_beetle", "nope"], ["examples"], ["completion", "fish"], ["frobnicate"],
    ["lint", "/"], ["check", "/dev/null"], ["schema", "extra"],
]


def test_bad_command_lines_are_usage_errors_never_tracebacks(tmp_path, monkeypatch, capsys):
    """Each is refused (exit 1 or 2) with a message, before anything is written."""
    from netspec.cli import main
    monkeypatch.chdir(tmp_path)
    for args in BAD_COMMAND_LINES:
        try:
            rc = main(args)
        except SystemExit as exc:
            rc = exc.code
        err = capsys.readouterr().err
        line = " ".join(args)
        assert rc in (1, 2), (line, rc, err)
        assert "Traceback" not in err, (line, err)
        assert "error" in err, (line, err)
    assert list(tmp_path.iterdir()) == [], list(tmp_path.iterdir())
