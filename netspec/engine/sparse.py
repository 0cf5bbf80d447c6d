"""A small compressed-sparse-row matrix for large networks (numpy only).

Contract: `CSR.from_coo(rows, cols, values, shape)` sums duplicate entries and drops zeros (unless
`keep_zeros`: a parameter-dependent weight that is 0 at the defaults must keep its place);
`csr @ x` works for a vector (n,) or a matrix (n, B) and costs O(nnz) (+ O(B) per entry);
`matvec_into(x, out)` writes into a preallocated result; `csr[i, j]` reads one entry;
`take_rows(rows)` is the sub-matrix of some rows. Arrays are read-only. This is what a
`CompiledNetwork` stores as W (and W0) when a dense matrix would not fit (compile.py decides):
memory and time then grow with the synapses, not with the square of the neurons.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np


def _readonly(a: np.ndarray) -> np.ndarray:
    a.setflags(write=False)
    return a


@dataclass(frozen=True)
class CSR:
    shape: tuple[int, int]
    indptr: np.ndarray   # (rows + 1,)
    indices: np.ndarray  # (nnz,) column of each entry
    data: np.ndarray     # (nnz,)

    @classmethod
    def from_coo(cls, rows, cols, values, shape: tuple[int, int], keep_zeros: bool = False
                 ) -> CSR:
        rows = np.asarray(rows, dtype=np.int64)
        cols = np.asarray(cols, dtype=np.int64)
        values = np.asarray(values, dtype=float)
        if len(rows):
            key = rows * shape[1] + cols
            order = np.argsort(key, kind="stable")
            key, values = key[order], values[order]
            unique, start = np.unique(key, return_index=True)
            summed = np.add.reduceat(values, start) if len(values) else values
            if not keep_zeros:
                keep = summed != 0
                unique, summed = unique[keep], summed[keep]
            rows, cols = unique // shape[1], unique % shape[1]
        else:
            summed = values
        indptr = np.zeros(shape[0] + 1, dtype=np.int64)
        np.add.at(indptr, rows + 1, 1)
        np.cumsum(indptr, out=indptr)
        return cls(shape, _readonly(indptr), _readonly(cols.astype(np.intp)),
                   _readonly(np.ascontiguousarray(summed)))

    @property
    def nnz(self) -> int:
        return len(self.data)

    def coo(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        rows = np.repeat(np.arange(self.shape[0]), np.diff(self.indptr))
        return rows, self.indices.copy(), self.data.copy()

    def __getitem__(self, index: tuple[int, int]) -> float:
        i, j = index
        lo, hi = self.indptr[i], self.indptr[i + 1]
        hits = np.flatnonzero(self.indices[lo:hi] == j)
        return float(self.data[lo + hits[0]]) if len(hits) else 0.0

    def take_rows(self, rows) -> CSR:
        rows = np.asarray(rows, dtype=np.intp)
        starts, stops = self.indptr[rows], self.indptr[rows + 1]
        pick = np.concatenate([np.arange(a, b) for a, b in zip(starts, stops)]) \
            if len(rows) else np.zeros(0, np.intp)
        sub = np.repeat(np.arange(len(rows)), stops - starts)
        return CSR.from_coo(sub, self.indices[pick], self.data[pick],
                            (len(rows), self.shape[1]))

    @cached_property
    def _rows(self) -> tuple[np.ndarray, np.ndarray]:
        """The rows with entries and where each starts (np.add.reduceat needs both)."""
        nonempty = np.flatnonzero(np.diff(self.indptr))
        return nonempty, self.indptr[nonempty]

    def matvec_into(self, x: np.ndarray, out: np.ndarray) -> np.ndarray:
        """out = self @ x, for x (n,) or (n, B); O(nnz)."""
        prod = self.data[:, None] * x[self.indices] if x.ndim == 2 else self.data * x[
            self.indices]
        out[...] = 0.0
        nonempty, starts = self._rows
        if len(nonempty):
            out[nonempty] = np.add.reduceat(prod, starts, axis=0)
        return out

    def __matmul__(self, x: np.ndarray) -> np.ndarray:
        x = np.asarray(x)
        out = np.empty((self.shape[0],) + x.shape[1:], dtype=np.result_type(x, self.data))
        return self.matvec_into(x, out)

    def toarray(self) -> np.ndarray:
        dense = np.zeros(self.shape)
        rows, cols, vals = self.coo()
        dense[rows, cols] = vals
        return dense
