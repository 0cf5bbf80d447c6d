"""Every broken file in tests/data/invalid/ fails `netspec check` with its code at its line:col."""

import re
import subprocess
import sys
from pathlib import Path

import pytest

from netspec.cli import main

CORPUS = sorted((Path(__file__).parent / "data" / "invalid").glob("*.yaml"))


def expectation(path: Path) -> tuple[str, int, int]:
    first = path.read_bytes().split(b"\n", 1)[0].decode()
    m = re.match(r"# expect: ([a-z0-9-]+) (\d+):(\d+)$", first)
    assert m, f"{path.name} lacks an '# expect: CODE LINE:COL' header"
    return m.group(1), int(m.group(2)), int(m.group(3))


def test_corpus_is_large_enough():
    """The issue asks for at least 25 broken files, one mistake each."""
    assert len(CORPUS) >= 25


@pytest.mark.parametrize("path", CORPUS, ids=lambda p: p.name)
def test_broken_file_reports_code_and_position(path, capsys):
    """exit 1, the expected code at the expected line:col first, a caret, no traceback.

    (The alias bomb is refused by a bound on the values expanded, source.MAX_NODES, not by
    a clock, so a slow machine cannot make this test pass or fail.)"""
    code, line, col = expectation(path)
    rc = main(["check", str(path)])
    err = capsys.readouterr().err
    assert rc == 1
    assert "Traceback" not in err
    first = err.splitlines()[0]
    assert first.startswith(f"{path}:{line}:{col}: error[{code}]:"), err
    assert "^" in err


def test_all_problems_in_one_pass(tmp_path, capsys):
    """Several mistakes in one file are all reported, each with its own position."""
    p = tmp_path / "many.yaml"
    p.write_text("netspec: 1\nname: many\nrate_hz: 15\nneurons:\n"
                 "  - {id: A, type: tanh}\n  - {id: A, type: tanh}\n"
                 "synapses:\n  - {from: A, to: B, weight: 1}\n  - {from: Z, to: A, weight: x}\n")
    assert main(["check", str(p)]) == 1
    err = capsys.readouterr().err
    codes = re.findall(r"error\[([a-z-]+)\]", err)
    assert codes.count("duplicate-id") == 1
    assert codes.count("unknown-neuron") == 2
    assert codes.count("undefined-parameter") == 1
    assert f"{p}:6:10:" in err and f"{p}:8:19:" in err and f"{p}:9:12:" in err


def test_no_traceback_from_the_console_script():
    """The installed entry point, as a process, prints diagnostics and exits 1."""
    bad = CORPUS[0]
    proc = subprocess.run([sys.executable, "-m", "netspec.cli", "check", str(bad)],
                          capture_output=True, text=True)
    assert proc.returncode == 1
    assert "Traceback" not in proc.stderr and "error[" in proc.stderr


def test_missing_file_is_an_error_not_a_crash(capsys):
    assert main(["check", "no/such/file.yaml"]) == 1
    assert "file-not-found" in capsys.readouterr().err


def test_usage_errors_exit_2(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["simulate", "x.yaml"])  # --steps and --out missing
    assert exc.value.code == 2
    with pytest.raises(SystemExit) as exc:
        main(["frobnicate"])
    assert exc.value.code == 2


def test_did_you_mean_for_unknown_keys(capsys):
    path = next(p for p in CORPUS if p.name.startswith("03_"))
    main(["check", str(path)])
    assert "did you mean 'weight'?" in capsys.readouterr().err
