"""An experiment's folder: experiment.json (what it is) and trials.jsonl (what is done).

Contract: `Store.open(dir, identity, force)` creates the folder, or opens an earlier one of the
same identity (the experiment's settings and the network's SHA-256): a different identity is
refused (`resume-mismatch`) unless `force`, which then mixes (every record carries its own
identity). `records()` reads trials.jsonl; a torn last line (a kill while it was written) is
cut off, so its trial runs again, and a trial never appears twice. `append(record)` writes one
JSON line with a single write and fsyncs it: after kill -9 nothing finished is lost.
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass
from pathlib import Path

from ..artifacts import write_json
from ..diagnostics import Diagnostic, NetworkError


@dataclass
class Store:
    dir: Path

    @property
    def trials(self) -> Path:
        return self.dir / "trials.jsonl"

    @classmethod
    def open(cls, dir: str | Path, identity: dict, force: bool) -> Store:
        d = Path(dir)
        meta = d / "experiment.json"
        if d.exists() and not d.is_dir():
            raise NetworkError([Diagnostic("output-exists", f"--out {d}: a file of that name "
                                           "exists", None)])
        if d.is_dir() and any(d.iterdir()):
            if not meta.is_file():
                raise NetworkError([Diagnostic("output-exists", f"--out {d}: the folder holds "
                                               "something other than an experiment", None)])
            try:
                old = json.loads(meta.read_text())["identity"]
            except (ValueError, KeyError, OSError):
                raise NetworkError([Diagnostic("bad-state", f"{meta} is not an experiment "
                                               "this netspec wrote", None)]) from None
            if old != json.loads(json.dumps(identity)) and not force:
                raise NetworkError([Diagnostic(
                    "resume-mismatch", f"--out {d}: its trials were run with another "
                    "experiment or network", None,
                    hint="--force adds the new trials beside the old ones (each records its "
                         "own settings), or choose a new folder")])
        else:
            d.mkdir(parents=True, exist_ok=True)
        write_json(meta, {"identity": identity})
        return cls(d)

    def records(self) -> list[dict]:
        if not self.trials.exists():
            return []
        data = self.trials.read_bytes()
        good = data.rfind(b"\n") + 1  # everything after the last newline is a torn line
        out = []
        for line in data[:good].splitlines():
            try:
                out.append(json.loads(line))
            except ValueError:  # a line cut inside, then continued: treat as torn too
                good = data.find(line)
                break
        if good < len(data):
            with self.trials.open("r+b") as fh:
                fh.truncate(good)
        return out

    def append(self, record: dict) -> None:
        line = (json.dumps(record, sort_keys=True, allow_nan=False) + "\n").encode()
        fd = os.open(self.trials, os.O_WRONLY | os.O_APPEND | os.O_CREAT, 0o644)
        try:
            os.write(fd, line)
            os.fsync(fd)
        finally:
            os.close(fd)
