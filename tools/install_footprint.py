"""Measure what installing netspec costs (not a test): the wheel's size, and the size of a fresh
virtual environment with the core install and with each extra, side by side.

Usage: python tools/install_footprint.py     (builds the wheel, makes ~7 venvs: a few minutes)
"""

from __future__ import annotations

import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
EXTRAS = ["", "robot", "plots", "video", "render", "tune", "all"]


def size_mb(path: Path) -> float:
    return sum(p.stat().st_size for p in path.rglob("*") if p.is_file()) / 2**20


def main() -> None:
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        subprocess.run([sys.executable, "-m", "pip", "wheel", "-q", "--no-deps", str(ROOT), "-w",
                        str(tmp)], check=True)
        (wheel,) = tmp.glob("netspec-*.whl")
        print(f"wheel: {wheel.name}, {wheel.stat().st_size / 1024:.0f} KB")
        subprocess.run([sys.executable, "-m", "venv", str(tmp / "bare")], check=True)
        bare = size_mb(tmp / "bare")
        print(f"an empty virtual environment: {bare:.0f} MB")
        print("install              packages  venv size (MB, beyond an empty one)")
        for extra in EXTRAS:
            env = tmp / f"v{extra or 'core'}"
            subprocess.run([sys.executable, "-m", "venv", str(env)], check=True)
            target = f"{wheel}[{extra}]" if extra else str(wheel)
            subprocess.run([str(env / "bin" / "pip"), "install", "-q", "-c",
                            str(ROOT / "constraints.txt"), target], check=True)
            listed = subprocess.run([str(env / "bin" / "pip"), "list", "--format=freeze"],
                                    capture_output=True, text=True, check=True).stdout
            n = len([ln for ln in listed.splitlines() if ln and not ln.startswith("pip==")])
            print(f"  netspec{'[' + extra + ']' if extra else '':14s}  {n:8d}  "
                  f"{size_mb(env) - bare:9.0f}")


if __name__ == "__main__":
    main()
