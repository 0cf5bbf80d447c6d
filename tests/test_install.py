"""The product is the installed package: a wheel built from this tree, installed into fresh
virtual environments, works from an empty directory with its packaged networks and robot;
without the extras it says what to install; the sdist carries and passes its own tests."""

import json
import re
import subprocess
import sys
import tarfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent


def sh(*cmd, cwd=None, env=None, check=True, timeout=900):
    proc = subprocess.run([str(c) for c in cmd], capture_output=True, text=True, cwd=cwd,
                          env=env, timeout=timeout)
    if check:
        assert proc.returncode == 0, f"{cmd}\n{proc.stdout}\n{proc.stderr}"
    return proc


@pytest.fixture(scope="module")
def wheel(tmp_path_factory):
    out = tmp_path_factory.mktemp("wheel")
    sh(sys.executable, "-m", "pip", "wheel", "-q", "--no-deps", ROOT, "-w", out)
    (whl,) = out.glob("netspec-*.whl")
    return whl


def venv(path: Path, wheel: Path, extras: str) -> Path:
    sh(sys.executable, "-m", "venv", path)
    target = f"{wheel}[{extras}]" if extras else str(wheel)
    sh(path / "bin" / "pip", "install", "-q", "-c", ROOT / "constraints.txt", target)
    return path / "bin" / "netspec"


def test_wheel_carries_networks_modules_models_and_schema(wheel):
    import zipfile
    names = set(zipfile.ZipFile(wheel).namelist())
    for inside in ("networks/dung_beetle.yaml", "networks/modules/pcpg.yaml",
                   "networks/netspec.schema.json", "models/dung_beetle/dung_beetle.xml",
                   "models/dung_beetle/scene.xml"):
        assert f"netspec/_data/{inside}" in names, inside
    assert not any(n.startswith("tests/") for n in names)


def test_installed_wheel_runs_the_beetle_from_an_empty_directory(wheel, tmp_path):
    netspec = venv(tmp_path / "venv", wheel, "robot,plots")
    empty = tmp_path / "empty"
    empty.mkdir()
    env = {"PATH": f"{netspec.parent}:/usr/bin:/bin", "MUJOCO_GL": "egl", "HOME": str(tmp_path)}
    run = sh(netspec, "run", "--duration", "5", "--out", "run", cwd=empty, env=env)
    assert "forward_walking on flat" in run.stdout
    metrics = json.loads((empty / "run" / "metrics.json").read_text())
    assert metrics["distance_x_m"] > 0.02 and not metrics["fell"]
    assert "dung_beetle: ok" in sh(netspec, "check", "dung_beetle", cwd=empty, env=env).stdout
    info = json.loads(sh(netspec, "info", "so2_oscillator", "--json", cwd=empty, env=env).stdout)
    assert info["neurons"] == 2
    assert info["file"].startswith(str(netspec.parent.parent))  # the packaged file
    sh(netspec, "examples", "mine", cwd=empty, env=env)
    copied = empty / "mine" / "networks" / "dung_beetle.yaml"
    assert sh(netspec, "check", copied, cwd=empty, env=env).returncode == 0
    assert (empty / "mine" / "models" / "dung_beetle" / "scene.xml").is_file()
    again = sh(netspec, "examples", "mine", cwd=empty, env=env, check=False)
    assert again.returncode == 1 and "output-exists" in again.stderr


def test_core_install_names_the_extra_each_command_needs(wheel, tmp_path):
    netspec = venv(tmp_path / "venv", wheel, "")
    env = {"PATH": f"{netspec.parent}:/usr/bin:/bin", "HOME": str(tmp_path)}
    assert sh(netspec, "check", "dung_beetle", cwd=tmp_path, env=env).returncode == 0
    sim = sh(netspec, "simulate", "dung_beetle", "--steps", "20", "--out", "sim",
             cwd=tmp_path, env=env)
    assert (tmp_path / "sim" / "traces.csv").is_file(), sim.stdout
    for args, extra in ((["run", "--duration", "1", "--out", "r"], "robot"),
                        (["render", "dung_beetle", "-o", "d.svg"], "render"),
                        (["simulate", "dung_beetle", "--steps", "5", "--out", "p", "--plot"],
                         "plots")):
        proc = sh(netspec, *args, cwd=tmp_path, env=env, check=False)
        assert proc.returncode == 1, proc.stderr
        assert "missing-dependency" in proc.stderr
        hint = next(line for line in proc.stderr.splitlines() if "hint:" in line)
        assert re.search(rf"netspec's [a-z, ]*\b{extra}\b[a-z, ]* extra", hint), hint
        assert re.search(r"pip install '[a-z-]+[<>=]", hint), hint  # packages with ranges
        assert "Traceback" not in proc.stderr
    assert not any((tmp_path / d).exists() for d in ("r", "r.partial", "p", "d.svg"))
    dot = sh(netspec, "render", "dung_beetle", "-o", "d.dot", cwd=tmp_path, env=env)
    assert dot.returncode == 0 and (tmp_path / "d.dot").read_text().startswith("digraph")


def test_sdist_carries_and_passes_its_own_tests(tmp_path):
    sh(sys.executable, "-m", "build", "--sdist", "--outdir", tmp_path, ROOT)
    (sdist,) = tmp_path.glob("netspec-*.tar.gz")
    with tarfile.open(sdist) as tar:
        tar.extractall(tmp_path, filter="data")
    (top,) = [p for p in tmp_path.iterdir() if p.is_dir()]
    for inside in ("tests/conftest.py", "tests/data/invalid", "networks", "models", "LICENSE"):
        assert (top / inside).exists(), inside
    env = {"PATH": "/usr/bin:/bin", "PYTHONPATH": str(top), "MUJOCO_GL": "egl"}
    proc = sh(sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider",
              "tests/test_shipped.py", "tests/test_invalid.py", "tests/test_golden.py",
              cwd=top, env=env, check=False)
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    assert "passed" in proc.stdout
