"""A run's outputs with their neuron names: what `Engine.run` returns.

Contract: a `Trace` wraps one float64 array, (steps + 1, N) or (steps + 1, B, N) for a batch,
row k = the outputs after k steps; columns follow `names` (the network file's order).
`trace["CPG.C1"]` is that neuron's column: steps + 1 values, (steps + 1, B) batched.
It holds no reference to the engine; numpy only.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence

import numpy as np


class Trace:
    def __init__(self, data: np.ndarray, names: Sequence[str], rate_hz: float,
                 start_step: int = 0):
        self._data = data
        self.names: tuple[str, ...] = tuple(names)
        self.rate_hz = float(rate_hz)
        self.start_step = start_step
        self._index = {n: k for k, n in enumerate(self.names)}

    def __getitem__(self, name: str) -> np.ndarray:
        try:
            return self._data[..., self._index[name]]
        except KeyError:
            raise KeyError(f"no neuron named {name!r} in this trace") from None

    def __contains__(self, name: object) -> bool:
        return name in self._index

    def __iter__(self) -> Iterator[str]:
        return iter(self.names)

    def __len__(self) -> int:
        return self._data.shape[0]

    def __array__(self, dtype=None, copy=None):
        return self._data if dtype is None else self._data.astype(dtype)

    @property
    def shape(self) -> tuple[int, ...]:
        return self._data.shape

    @property
    def steps(self) -> np.ndarray:
        """The step number of each row (0 = where the run started, unless `start_step`)."""
        return self.start_step + np.arange(self._data.shape[0])

    @property
    def time_s(self) -> np.ndarray:
        """The time of each row in seconds (step / rate_hz)."""
        return self.steps / self.rate_hz

    def to_numpy(self) -> np.ndarray:
        """The whole array (a view, not a copy): (steps + 1, N) or (steps + 1, B, N)."""
        return self._data

    def columns(self, names: Sequence[str]) -> np.ndarray:
        """Several neurons at once, in the order given: (steps + 1, len(names)) or batched."""
        return self._data[..., [self._index[n] for n in names]]

    def __repr__(self) -> str:
        return f"Trace({' x '.join(map(str, self.shape))}, {len(self.names)} neurons)"
