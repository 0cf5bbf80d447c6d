"""The networks, modules and robot models netspec ships, wherever netspec is installed.

Contract: `data_dir()` is the folder holding `networks/` and `models/` side by side: inside the
installed package (`netspec/_data`, put there by the wheel build) or, in a checkout, the
repository's top level. `network_path(name)` is a packaged network by name (`dung_beetle`),
`names()` lists them, and `copy_examples(dest)` copies both folders into a new directory as an
editable starting point (their relative paths keep working). Standard library only.
"""

from __future__ import annotations

import shutil
from pathlib import Path

_HERE = Path(__file__).resolve().parent
DEFAULT_NETWORK = "dung_beetle"


def data_dir() -> Path:
    for root in (_HERE / "_data", _HERE.parent):
        if (root / "networks").is_dir() and (root / "models").is_dir():
            return root
    raise FileNotFoundError("netspec's shipped networks are missing from this installation")


def names() -> list[str]:
    """The packaged networks (not modules), by name."""
    return sorted(p.stem for p in (data_dir() / "networks").glob("*.yaml"))


def network_path(name: str) -> Path | None:
    """The packaged network called `name` (a bare name, no folder, no suffix), or None."""
    if not name or "/" in name or "\\" in name or name.startswith(".") or \
            not name.replace("_", "").replace("-", "").isalnum():
        return None
    path = data_dir() / "networks" / f"{name}.yaml"
    return path if path.is_file() else None


def copy_examples(dest: str | Path) -> list[Path]:
    """Copy networks/ (with modules/ and the schema) and models/ into `dest`, a directory
    that must not exist yet or be empty; returns the top-level folders written."""
    dest = Path(dest)
    if dest.exists() and (not dest.is_dir() or any(dest.iterdir())):
        raise FileExistsError(f"{dest} exists and is not an empty directory")
    dest.mkdir(parents=True, exist_ok=True)
    out = []
    for part in ("networks", "models"):
        target = dest / part
        shutil.copytree(data_dir() / part, target,
                        ignore=shutil.ignore_patterns("__pycache__", "*.pyc"))
        out.append(target)
    return out
