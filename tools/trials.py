"""Run the experiments of docs/experiments.md: every behaviour over seeds 0-9 (not a test).

  forward and backward walking, flat ground, 120 s (the paper's walking trials)
  ball rolling from level ground onto ramps of 0, 5, 10, 15, 20, 25 deg, 180 s, starting in
  ball_rolling_flat and switching itself to ball_rolling_slope (the paper's Fig. 7 trials;
  0 deg is the ball_flat scene)

Writes docs/experiments/results.json, the figures in docs/images/experiments/, and prints the
tables that docs/experiments.md quotes. Two worker processes; about 5 minutes on 2 cores.
Usage: python tools/trials.py [--seeds N] [--quick]
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from multiprocessing import get_context
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
os.environ.setdefault("MUJOCO_GL", "egl")

NET = ROOT / "networks" / "dung_beetle.yaml"
OUT = ROOT / "docs" / "experiments"
IMAGES = ROOT / "docs" / "images" / "experiments"
SLOPES = (0, 5, 10, 15, 20, 25)


def trial(job):
    from netspec.pipeline import load
    from netspec.robot.trial import RunConfig, simulate_robot
    behaviour, scene, slope, duration, seed = job
    result = simulate_robot(load(NET), RunConfig(behaviour=behaviour, scene=scene,
                                                 slope_deg=slope, duration_s=duration,
                                                 seed=seed))
    m = result.metrics
    col = {c: i for i, c in enumerate(result.columns)}
    path = result.series[:, [col["x"], col["y"]]][::15].tolist()
    return {"job": job, "metrics": m, "path": path}


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--seeds", type=int, default=10)
    ap.add_argument("--quick", action="store_true", help="short trials, for a smoke test")
    args = ap.parse_args()
    walk_t, roll_t = (20, 30) if args.quick else (120, 180)
    jobs = [(b, "flat", 0, walk_t, s) for b in ("forward_walking", "backward_walking")
            for s in range(args.seeds)]
    jobs += [("ball_rolling_flat", "ball_flat" if a == 0 else "ball_slope", a, roll_t, s)
             for a in SLOPES for s in range(args.seeds)]
    started = time.time()
    with get_context("spawn").Pool(2) as pool:
        results = pool.map(trial, jobs, chunksize=1)
    wall = time.time() - started
    OUT.mkdir(parents=True, exist_ok=True)
    IMAGES.mkdir(parents=True, exist_ok=True)
    (OUT / "results.json").write_text(json.dumps(
        {"wall_s": round(wall, 1), "trials": [{"behaviour": r["job"][0], "scene": r["job"][1],
                                                 "slope_deg": r["job"][2], "seed": r["job"][4],
                                                 "metrics": r["metrics"]} for r in results]},
        indent=1))
    report(results, wall)
    figures(results)


def report(results, wall) -> None:
    print(f"{len(results)} trials in {wall:.0f} s wall\n")
    print("| behaviour | seeds | success | distance (m) | speed (mm/s) | m per minute | "
          "max lateral (cm) | lateral / distance | max final yaw (deg) |")
    print("|---|---|---|---|---|---|---|---|---|")
    for b in ("forward_walking", "backward_walking"):
        ms = [r["metrics"] for r in results if r["job"][0] == b]
        d = np.array([m["distance_x_m"] for m in ms])
        lat = np.array([m["lateral_deviation_max_m"] for m in ms])
        sp = np.array([m["speed_m_s"] for m in ms]) * 1000
        yaw = np.abs([m["final_yaw_change_deg"] for m in ms])
        print(f"| {b} | {len(ms)} | {sum(m['success'] for m in ms)}/{len(ms)} | "
              f"{d.min():+.3f} .. {d.max():+.3f} | {sp.mean():+.1f} | "
              f"{np.abs(d).mean() / ms[0]['duration_s'] * 60:.2f} | {lat.mean() * 100:.1f} "
              f"(worst {lat.max() * 100:.1f}) | {(lat / np.abs(d)).max() * 100:.1f} % | "
              f"{yaw.max():.1f} |")
    print("\n| slope (deg) | success | ball pushed (m) | ball up the ramp (m) | time to 0.5 m up "
          "(s) | switch to slope mode (s) | false switches |")
    print("|---|---|---|---|---|---|---|")
    for a in SLOPES:
        ms = [r["metrics"] for r in results if r["job"][0] == "ball_rolling_flat" and
              r["job"][2] == a]
        push = np.array([m["ball_displacement_m"] for m in ms])
        up = np.array([m["ball_uphill_m"] for m in ms])
        sw = [m["behaviour_switches"][0]["time_s"] for m in ms if m["behaviour_switches"]]
        reach = [m.get("time_to_uphill_0_5_m_s") for m in ms]
        reach = [x for x in reach if x is not None]
        false = sum(1 for m in ms if a == 0 and m["behaviour_switches"])
        print(f"| {a} | {sum(m['success'] for m in ms)}/{len(ms)} | {push.min():.2f} .. "
              f"{push.max():.2f} | " + (f"{up.min():.2f} .. {up.max():.2f}" if a else "-") +
              " | " + (f"{min(reach):.0f} .. {max(reach):.0f}" if reach else "-") + " | " +
              (f"{min(sw):.1f} .. {max(sw):.1f} ({len(sw)}/{len(ms)})" if sw else "none") +
              f" | {false if a == 0 else '-'} |")


def figures(results) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, 2, figsize=(12, 4))
    for ax, b in zip(axes, ("forward_walking", "backward_walking")):
        for r in results:
            if r["job"][0] == b:
                p = np.array(r["path"])
                ax.plot(p[:, 0], p[:, 1] * 100, lw=1, label=f"seed {r['job'][4]}")
        ax.set_xlabel("x (m)")
        ax.set_ylabel("y (cm)")
        ax.set_title(f"{b.replace('_', ' ')}: {r['job'][3]} s, seeds 0-9")
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=6, ncol=2)
    fig.tight_layout()
    fig.savefig(IMAGES / "walking_paths.png", dpi=110)
    plt.close(fig)
    fig, ax = plt.subplots(figsize=(7, 4))
    rates = []
    for a in SLOPES:
        ms = [r["metrics"] for r in results if r["job"][0] == "ball_rolling_flat" and
              r["job"][2] == a]
        rates.append(100 * sum(m["success"] for m in ms) / len(ms))
    paper = [100, 100, 100, 100, np.nan, 10]
    ax.bar(np.array(SLOPES) - 1, rates, width=2, label="netspec (seeds 0-9)")
    ax.bar(np.array(SLOPES) + 1, paper, width=2, label="paper, Fig. 7 (20 deg: not stated)",
           color="#bbbbbb")
    ax.set_xlabel("slope (deg)")
    ax.set_ylabel("success (%)")
    ax.set_xticks(SLOPES)
    ax.set_ylim(0, 110)
    ax.legend(fontsize=8, loc="lower left")
    ax.set_title("ball rolling success by slope (180 s trials)")
    fig.tight_layout()
    fig.savefig(IMAGES / "rolling_success.png", dpi=110)
    plt.close(fig)


if __name__ == "__main__":
    main()
