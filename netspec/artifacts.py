"""Files a command leaves behind: written atomically, into fresh folders, never over the user's.

Contract:
  * `atomic_write(path, write)` writes a temp file beside `path` and renames it into place, so
    an interrupted command never leaves a half-written file under its final name;
  * `write_json` writes strict JSON: NaN and infinities become null;
  * `FreshDir(out)` is an output folder built as OUT.partial and renamed to OUT when complete;
    it refuses (one `output-exists` error, nothing touched) an OUT that is a file or a folder
    that is not empty, and an OUT.partial that already exists (someone else's, or an earlier
    run's that was interrupted: the user decides what to do with it);
  * `manifest(...)` records what produced the outputs.
"""

from __future__ import annotations

import hashlib
import json
import math
import os
import platform
import tempfile
from collections.abc import Callable
from pathlib import Path
from typing import Any

from . import __version__


def atomic_write(path: str | Path, write: Callable[[Any], None], mode: str = "w") -> Path:
    """Call `write(fh)` on a temp file beside `path`, then rename it into place."""
    from .diagnostics import Diagnostic, NetworkError
    path = Path(path)
    try:
        if path.is_dir():
            raise IsADirectoryError(21, "it is a folder")
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    except OSError as exc:
        raise NetworkError([Diagnostic("output-unwritable", f"cannot write {path}: "
                                       f"{exc.strerror or exc}", None)]) from None
    try:
        with os.fdopen(fd, mode, **({"newline": ""} if "b" not in mode else {})) as fh:
            write(fh)
            fh.flush()
            os.fsync(fh.fileno())
        mask = os.umask(0)
        os.umask(mask)
        os.chmod(tmp, 0o666 & ~mask)  # mkstemp makes 0600 files; give the usual permissions
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
    return path


def strict(data: Any) -> Any:
    """The same data with every non-finite float replaced by None (JSON has no NaN)."""
    if isinstance(data, float):
        return data if math.isfinite(data) else None
    if isinstance(data, dict):
        return {k: strict(v) for k, v in data.items()}
    if isinstance(data, (list, tuple)):
        return [strict(v) for v in data]
    return data


def write_json(path: str | Path, data: Any) -> Path:
    return atomic_write(path, lambda fh: json.dump(strict(data), fh, indent=2, sort_keys=False,
                                                   allow_nan=False))


class FreshDir:
    """An output folder built as OUT.partial, published as OUT (see the module docstring)."""

    def __init__(self, out: str | Path, option: str = "--out"):
        from .diagnostics import Diagnostic, NetworkError
        self.out = Path(out)
        self.partial = self.out.with_name(self.out.name + ".partial")
        problem = None
        if self.out.exists() and not self.out.is_dir():
            problem = f"{option} {self.out}: a file of that name exists; outputs go to a folder"
        elif self.out.is_dir() and any(self.out.iterdir()):
            problem = (f"{option} {self.out}: the folder exists and is not empty; outputs go to "
                       "a fresh folder")
        elif self.partial.exists() or self.partial.is_symlink():
            problem = (f"{option} {self.out}: {self.partial} exists (an interrupted run's, or "
                       "someone else's); move or delete it first")
        if problem:
            raise NetworkError([Diagnostic("output-exists", problem, None)])
        try:
            self.partial.mkdir(parents=True)
        except OSError as exc:
            raise NetworkError([Diagnostic("output-unwritable", f"{option} {self.out}: cannot "
                                           f"create {self.partial} ({exc.strerror})", None)]) \
                from None

    def publish(self) -> Path:
        if self.out.is_dir():
            self.out.rmdir()  # it was checked empty
        self.partial.rename(self.out)
        return self.out

    def discard(self) -> None:
        import shutil
        shutil.rmtree(self.partial, ignore_errors=True)


def file_sha256(path: str | Path) -> str:
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def manifest(network_file: str, **extra: Any) -> dict:
    """What produced a run: versions, the network file's hash, and the caller's settings."""
    import numpy
    data = {
        "netspec_version": __version__,
        "network_file": network_file,
        "network_sha256": file_sha256(network_file),
        "python": platform.python_version(),
        "numpy": numpy.__version__,
    }
    data.update(extra)
    return data
