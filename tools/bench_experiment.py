"""Benchmark the experiment runner against its floors, measured side by side in one run (not a
test). On the shipped dung beetle, walking trials of DURATION s (seeds 0..TRIALS-1):

  * runner overhead: a serial experiment (one worker, in this process: store, records,
    summary) per trial, against the bare trials (simulate_robot with the same settings),
    interleaved; aim <= 1.05;
  * parallel efficiency on 2 workers: serial time / (2 x the 2-worker pool's time);
    aim >= 0.9 (the pool's start-up counts against it);
  * a 2-worker Dask LocalCluster on loopback against the 2-worker pool: pool time / cluster
    time; aim >= 0.9.
The last line is `parallel_efficiency=X`.
Usage: python tools/bench_experiment.py [--trials 8] [--duration 20] [--repeats 3]
"""

from __future__ import annotations

import argparse
import statistics
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from netspec.experiments.runner import run_experiment  # noqa: E402
from netspec.experiments.spec import load_experiment  # noqa: E402
from netspec.pipeline import load  # noqa: E402
from netspec.robot.trial import RunConfig, simulate_robot  # noqa: E402

EXPERIMENT = """netspec-experiment: 1
name: bench
network: {network}
duration_s: {duration}
grid:
  behaviour: [forward_walking]
  scene: [flat]
  seed: {seeds}
"""


def timed(fn) -> float:
    t = time.perf_counter()
    fn()
    return time.perf_counter() - t


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--trials", type=int, default=8)
    ap.add_argument("--duration", type=float, default=20.0)
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        path = tmp / "bench.yaml"
        path.write_text(EXPERIMENT.format(network=ROOT / "networks" / "dung_beetle.yaml",
                                          duration=args.duration,
                                          seeds=list(range(args.trials))))
        experiment = load_experiment(path)
        network = load(ROOT / "networks" / "dung_beetle.yaml")
        out = iter(range(10**6))

        def bare():
            for t in experiment.trials:
                simulate_robot(network, RunConfig(behaviour=t.behaviour, scene=t.scene,
                                                  slope_deg=t.slope_deg,
                                                  duration_s=args.duration, seed=t.seed))

        def runner(workers=1, scheduler=None):
            run_experiment(experiment, tmp / f"o{next(out)}", workers=workers,
                           scheduler=scheduler)

        runner()  # warm up: imports, the network cache
        overhead, efficiency, dask_ratio = [], [], []
        for _ in range(args.repeats):  # interleaved, so drift affects each side alike
            b = timed(bare)
            s = timed(runner)
            p = timed(lambda: runner(2))
            d = timed(lambda: runner(2, "local:2"))
            overhead.append(s / b)
            efficiency.append(s / (2 * p))
            dask_ratio.append(p / d)
            print(f"  bare {b:.2f} s, serial runner {s:.2f} s, pool(2) {p:.2f} s, "
                  f"dask local:2 {d:.2f} s")

    def show(name, xs):
        return f"{name} {statistics.median(xs):.3f} (spread {min(xs):.3f}-{max(xs):.3f})"
    print(f"{args.trials} trials of {args.duration:g} s, medians of {args.repeats}:")
    print("  " + show("runner overhead per trial (serial runner / bare trials)", overhead))
    print("  " + show("parallel efficiency, 2 workers", efficiency))
    print("  " + show("dask LocalCluster(2) vs process pool(2): pool time / dask time",
                      dask_ratio))
    print(f"parallel_efficiency={statistics.median(efficiency):.3f}")


if __name__ == "__main__":
    main()
