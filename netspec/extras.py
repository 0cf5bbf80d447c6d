"""Optional dependencies: checked before a command starts, named by the extra to install.

Contract: `require(what, *modules)` raises `NetworkError` (code `missing-dependency`) naming
the missing Python packages and the `pip install 'netspec[EXTRA]'` that brings them, before
anything is computed or written. It only looks modules up (importlib.util.find_spec), it
imports nothing. Standard library only, so every layer may use it.
"""

from __future__ import annotations

import importlib.util

from .diagnostics import Diagnostic, NetworkError

# module -> the extra of pyproject.toml that installs it
EXTRA = {"mujoco": "robot", "matplotlib": "plots", "imageio_ffmpeg": "video",
         "graphviz": "render", "cma": "tune"}


def missing(*modules: str) -> list[str]:
    out = []
    for module in modules:
        try:
            found = importlib.util.find_spec(module) is not None
        except (ImportError, ValueError):
            found = False
        if not found:
            out.append(module)
    return out


def require(what: str, *modules: str) -> None:
    """Raise a located-nowhere error if any of `modules` is not installed."""
    absent = missing(*modules)
    if not absent:
        return
    extras = sorted({EXTRA.get(m, m) for m in absent})
    raise NetworkError([Diagnostic(
        "missing-dependency", f"{what} needs the Python package(s) {', '.join(absent)}, which "
        "are not installed", None,
        hint=f"pip install 'netspec[{','.join(extras)}]' (or 'netspec[all]')")])
