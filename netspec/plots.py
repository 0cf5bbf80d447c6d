"""Plots of network traces (matplotlib, imported here only, with the Agg backend)."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np

from .outputs import atomic_write


def plot_traces(path: str | Path, trace: np.ndarray, names: Sequence[str],
                panels: dict[str, list[str]], rate_hz: float, title: str) -> Path:
    """One panel per group of neurons (e.g. per module), outputs against step and time."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    col = {n: i for i, n in enumerate(names)}
    steps = np.arange(trace.shape[0])
    fig, axes = plt.subplots(len(panels), 1, figsize=(10, 2.4 * len(panels) + 0.6),
                             sharex=True, squeeze=False)
    for ax, (label, members) in zip(axes[:, 0], panels.items()):
        for m in members:
            ax.plot(steps, trace[:, col[m]], lw=1.4, label=m)
        ax.set_ylabel(label)
        ax.set_ylim(-1.1, 1.1) if np.nanmax(np.abs(trace[:, [col[m] for m in members]])) <= 1.05 \
            else None
        ax.grid(alpha=0.3)
        ax.legend(loc="upper right", fontsize=8, ncol=min(4, len(members)))
    bottom = axes[-1, 0]
    bottom.set_xlabel(f"network step (rate {rate_hz:g} Hz)")
    secax = axes[0, 0].secondary_xaxis("top", functions=(lambda s: s / rate_hz,
                                                     lambda t: t * rate_hz))
    secax.set_xlabel("time (s)")
    fig.suptitle(title)
    fig.tight_layout()

    def write(fh):
        fig.savefig(fh, format="png", dpi=110)

    out = atomic_write(path, write, mode="wb")
    plt.close(fig)
    return out
