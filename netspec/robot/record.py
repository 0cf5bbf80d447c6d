"""The time series of a trial: one row per network step, columns laid out once, by name.

Contract: a `Recorder` is told, before the run, which columns it holds and where each comes
from (`qpos` addresses, `sensordata` addresses, or values the loop passes in); `allocate(rows)`
fixes the layout, and `record(k, ...)` fills row k with two gathers and a few stores. Columns
are read back by name (`column`, `columns`). It imports numpy only.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np


class Recorder:
    def __init__(self):
        self.columns: list[str] = []
        self._qpos: tuple[list[int], list[int]] = ([], [])
        self._sensor: tuple[list[int], list[int]] = ([], [])
        self.series = np.zeros((0, 0))

    def _add(self, names: Sequence[str]) -> list[int]:
        start = len(self.columns)
        self.columns.extend(names)
        return list(range(start, len(self.columns)))

    def values(self, names: Sequence[str]) -> slice:
        """Columns the loop fills itself (time, commands, signals, behaviour)."""
        cols = self._add(names)
        return slice(cols[0], cols[-1] + 1) if cols else slice(0, 0)

    def qpos(self, names: Sequence[str], addresses: Sequence[int]) -> None:
        self._qpos[0].extend(int(a) for a in addresses)
        self._qpos[1].extend(self._add(names))

    def sensors(self, names: Sequence[str], addresses: Sequence[int]) -> None:
        self._sensor[0].extend(int(a) for a in addresses)
        self._sensor[1].extend(self._add(names))

    def allocate(self, rows: int) -> None:
        self.series = np.zeros((rows, len(self.columns)))
        self.index = {c: i for i, c in enumerate(self.columns)}
        self.q_src, self.q_dst, self.s_src, self.s_dst = (
            np.array(v, dtype=np.intp) for v in (*self._qpos, *self._sensor))

    def gather(self, k: int, qpos: np.ndarray, sensordata: np.ndarray) -> np.ndarray:
        """Fill row k from the physics state; returns the row for the loop's own values."""
        row = self.series[k]
        row[self.q_dst] = qpos[self.q_src]
        row[self.s_dst] = sensordata[self.s_src]
        return row

    def column(self, name: str) -> np.ndarray:
        return self.series[:, self.index[name]]

    def columns_of(self, names: Sequence[str]) -> np.ndarray:
        return self.series[:, [self.index[n] for n in names]]
