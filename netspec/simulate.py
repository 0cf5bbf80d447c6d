"""`netspec simulate`: the network alone (no physics), its trace written as it is computed.

Contract: `simulate(network, inputs, steps, out, ...)` writes into a fresh folder (OUT.partial,
renamed to OUT when complete): traces.csv (a `step` column, then every neuron in the file's
order; row k = the outputs after k steps, row 0 = the initial outputs; floats written exactly,
as `repr`), manifest.json, and with `plot` traces.png. The trace is streamed to disk in blocks,
so memory does not grow with the number of steps; the plot shows the first PLOT_STEPS steps.
"""

from __future__ import annotations

import csv
from collections.abc import Mapping
from pathlib import Path

import numpy as np

from .artifacts import FreshDir, manifest, write_json

BLOCK = 2048        # steps stepped and written at a time
PLOT_STEPS = 20_000


def simulate(network, inputs: Mapping[str, float], steps: int, out: str | Path, *,
             behaviour: str | None = None, panels: dict[str, list[str]] | None = None
             ) -> list[str]:
    """Run and write; returns the files written (see the module docstring)."""
    from .engine import Engine
    net = network.compile()
    fresh = FreshDir(out)
    try:
        engine = Engine(net, inputs=dict(inputs))
        plotted = sorted({m for members in (panels or {}).values() for m in members},
                         key=net.index.__getitem__)
        kept = []
        with (fresh.partial / "traces.csv").open("w", newline="") as fh:
            w = csv.writer(fh, lineterminator="\n")
            w.writerow(["step", *net.names])
            row0 = engine.outputs
            w.writerow([0, *map(repr, row0.tolist())])
            kept.append(row0[[net.index[m] for m in plotted]])
            done = 0
            while done < steps:
                n = min(BLOCK, steps - done)
                block = engine.run(n).to_numpy()[1:]
                for k, row in enumerate(block.tolist(), start=done + 1):
                    w.writerow([k, *map(repr, row)])
                if plotted and done < PLOT_STEPS:
                    kept.append(block[:PLOT_STEPS - done][:, [net.index[m] for m in plotted]])
                done += n
        written = ["traces.csv"]
        if panels is not None:
            from .views.plots import plot_traces
            shown = np.vstack([np.atleast_2d(k) for k in kept])
            title = net.name + (f", behaviour {behaviour}" if behaviour else "") + (
                f" (first {PLOT_STEPS} of {steps} steps)" if steps > PLOT_STEPS else "")
            plot_traces(fresh.partial / "traces.png", shown, plotted, panels, net.rate_hz,
                        title)
            written.append("traces.png")
        write_json(fresh.partial / "manifest.json", manifest(
            network.path, command="simulate", behaviour=behaviour, inputs=dict(inputs),
            parameters=network.parameters, steps=steps, files=written + ["manifest.json"]))
        fresh.publish()
    except BaseException:
        fresh.discard()
        raise
    return written
