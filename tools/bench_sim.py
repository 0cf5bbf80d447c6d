"""Benchmark the closed loop against bare physics, side by side in one run (not a test).

The closed loop (network step, binding, signals, switching rules, logging) runs a trial;
then the same model replays, from the same start state, the very same control sequence with a
bare `mj_step(nstep=k)` loop, so both do the same physics (same contacts). Prints the
real-time factors and, last, `overhead_vs_bare_physics=X` (closed-loop wall / bare wall;
target <= 1.10).

Usage: python tools/bench_sim.py [--behaviour B] [--scene S] [--duration SECONDS] [--repeats N]
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

import mujoco  # noqa: E402

from netspec.pipeline import load  # noqa: E402
from netspec.robot.scenes import build_scene  # noqa: E402
from netspec.robot.trial import RunConfig, simulate_robot  # noqa: E402


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--behaviour", default="forward_walking")
    ap.add_argument("--scene", default="flat")
    ap.add_argument("--slope-deg", type=float, default=15.0)
    ap.add_argument("--duration", type=float, default=60.0)
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args()
    loaded = load(ROOT / "networks" / "dung_beetle.yaml")
    cfg = RunConfig(behaviour=args.behaviour, scene=args.scene, slope_deg=args.slope_deg,
                    duration_s=args.duration)
    direction = loaded.resolved.behaviour_direction[args.behaviour]
    model, _ = build_scene(loaded.resolved.robot.model_dir, args.scene, args.slope_deg,
                           direction)
    data = mujoco.MjData(model)
    col = None
    closed, bare = [], []
    for _ in range(args.repeats):
        result = simulate_robot(loaded, cfg)
        closed.append(result.loop_wall_s)
        col = [i for i, c in enumerate(result.columns) if c.startswith("cmd_")]
        ctrl = result.series[1:, col]
        mujoco.mj_setState(model, data, result.start_state, mujoco.mjtState.mjSTATE_FULLPHYSICS)
        started = time.perf_counter()
        for k, n in enumerate(result.substeps):
            data.ctrl[:] = ctrl[k]
            mujoco.mj_step(model, data, nstep=n)
        bare.append(time.perf_counter() - started)
    c, b = statistics.median(closed), statistics.median(bare)
    steps = sum(result.substeps)
    print(f"{args.behaviour} on {args.scene}: {args.duration:g} s simulated, {steps} physics "
          f"steps of {model.opt.timestep * 1e3:g} ms, {len(result.substeps)} network steps")
    print(f"mujoco {mujoco.__version__}, numpy {np.__version__}; medians of {args.repeats}")
    print(f"  closed loop:   {c:.3f} s wall  ({args.duration / c:6.1f}x real time, "
          f"{c / steps * 1e6:.2f} us per physics step)")
    print(f"  bare mj_step:  {b:.3f} s wall  ({args.duration / b:6.1f}x real time, "
          f"{b / steps * 1e6:.2f} us per physics step)")
    print(f"  per network step: controller + binding + logging = "
          f"{(c - b) / len(result.substeps) * 1e6:.1f} us")
    print(f"overhead_vs_bare_physics={c / b:.3f}")


if __name__ == "__main__":
    main()
