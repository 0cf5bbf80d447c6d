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
         "graphviz": "render", "cma": "tune", "distributed": "cluster"}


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


# module -> the distribution pip installs it from
DISTRIBUTION = {"imageio_ffmpeg": "imageio-ffmpeg", "distributed": "dask[distributed]"}


def _specs(distributions: list[str]) -> list[str]:
    """The version ranges netspec's own metadata gives these distributions (pip syntax)."""
    from importlib import metadata
    try:
        requires = metadata.requires("netspec") or []
    except metadata.PackageNotFoundError:  # a checkout on sys.path, not installed
        requires = []
    out = []
    for dist in distributions:
        spec = next((r.split(";")[0].strip() for r in requires
                     if r.split(";")[0].strip().lower().startswith(dist.lower())
                     and r.split(";")[0].strip()[len(dist):][:1] in "<>=!~ "), dist)
        out.append(spec)
    return out


def require(what: str, *modules: str) -> None:
    """Raise an error (not located in a file) if any of `modules` is not installed."""
    absent = missing(*modules)
    if not absent:
        return
    extras = sorted({EXTRA.get(m, m) for m in absent})
    dists = [DISTRIBUTION.get(m, m) for m in absent]
    # name the packages themselves: a bare 'netspec[...]' would fetch whatever PyPI calls netspec
    specs = " ".join(f"'{s}'" for s in _specs(dists))
    raise NetworkError([Diagnostic(
        "missing-dependency", f"{what} needs the Python package(s) {', '.join(absent)}, which "
        "are not installed", None,
        hint=f"pip install {specs} (netspec's {', '.join(extras)} "
             f"extra{'s' if len(extras) > 1 else ''}; or install netspec with '[all]' from its "
             "folder or wheel)")])
