"""docs/api.md: its examples run as written, and `netspec` exports exactly what it documents."""

import re
from pathlib import Path

import netspec

ROOT = Path(__file__).resolve().parent.parent
API = (ROOT / "docs" / "api.md").read_text()


def test_the_examples_run(monkeypatch, capsys):
    """Every ```python block, in order, in one namespace, from the repository root."""
    monkeypatch.chdir(ROOT)
    blocks = re.findall(r"```python\n(.*?)```", API, re.S)
    assert len(blocks) >= 4
    namespace: dict = {}
    for block in blocks:
        exec(compile(block, "docs/api.md", "exec"), namespace)  # the docs' own code
    out = capsys.readouterr().out.split("\n")
    assert out[0] == "dung_beetle 15.0 118"
    assert "87.5" in out
    assert "broken.yaml 5 19 unknown-type" in out and "did you mean 'tanh'?" in out


def test_the_public_names_are_the_documented_ones():
    documented = set(re.findall(r"^\| `netspec\.(\w+)", API, re.M))
    assert set(netspec.__all__) == documented
    for name in netspec.__all__:
        assert getattr(netspec, name) is not None


def test_python_dash_m_netspec(tmp_path):
    import subprocess
    import sys
    proc = subprocess.run([sys.executable, "-m", "netspec", "check",
                           str(ROOT / "networks" / "so2_oscillator.yaml")],
                          capture_output=True, text=True)
    assert proc.returncode == 0 and ": ok (network so2_oscillator" in proc.stdout


def test_the_readme_example_runs(monkeypatch):
    monkeypatch.chdir(ROOT)
    readme = (ROOT / "README.md").read_text()
    (block,) = [b for b in re.findall(r"```python\n(.*?)```", readme, re.S)]
    namespace: dict = {}
    exec(compile(block, "README.md", "exec"), namespace)  # the README's own code
    assert namespace["sweep"]["CPG.C1"].shape == (301, 4)
