"""Write the results of docs/experiments.md from the shipped experiments' folders (`make trials`).

For every experiments/NAME.yaml, out/experiments/NAME/ (as `netspec experiment` left it) must
hold every trial of the experiment as shipped now: the same settings and the same network
SHA-256 on every record. A smoke run, an unfinished battery or a stale folder is refused and
nothing is written. From those records (summarised again here, not read from summary.json):
  docs/experiments/NAME.md                     the report (expectations: paper | ours | n, and the
                                               per-cell table of the experiment's `report`)
  docs/images/experiments/NAME.png             its figure
  docs/experiments.md                          the block between `<!-- experiment NAME -->` and
                                               `<!-- /experiment NAME -->`, replaced by the report,
                                               and the block `<!-- fig7 comparison -->`: the
                                               paper's Fig. 7 beside the paper pattern, the fork
                                               and the level-mode ablation, per slope
Usage: python tools/experiments_page.py [--results out/experiments]
"""

from __future__ import annotations

import argparse
import os
import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
os.environ.setdefault("MUJOCO_GL", "egl")

from netspec.artifacts import atomic_write  # noqa: E402
from netspec.experiments.runner import identity  # noqa: E402
from netspec.experiments.spec import load_experiment  # noqa: E402
from netspec.experiments.store import Store  # noqa: E402
from netspec.experiments.summary import markdown, md_escape, summarize  # noqa: E402
from netspec.views.plots import plot_experiment  # noqa: E402

PAGE = ROOT / "docs" / "experiments.md"
PAGES = ROOT / "docs" / "experiments"
IMAGES = ROOT / "docs" / "images" / "experiments"


def complete(path: Path, results: Path):
    """The experiment and its summary, or the reason its folder cannot be reported."""
    experiment = load_experiment(path)
    folder = results / path.stem
    records = Store(folder).records() if (folder / "trials.jsonl").is_file() else []
    want = identity(experiment)
    stale = [r for r in records if r.get("identity") != want]
    if stale:
        return experiment, None, f"{len(stale)} trial(s) in {folder} were run with other " \
                                 "settings or another network"
    keys = {r["key"] for r in records}
    missing = [t for t in experiment.trials if t.key not in keys]
    if missing:
        return experiment, None, f"{folder}: {len(missing)} of {len(experiment.trials)} " \
                                 "trials not run"
    return experiment, summarize(experiment, records), None


# the paper's Fig. 7 (controller.md 3): 10 trials of 180 s per slope
PAPER_FIG7 = {0: "100 %", 5: "100 %", 10: "100 %", 15: "100 %", 20: "falling", 25: "10 %",
              30: "-"}
SLOPE_MODE_MARGIN = 1.2  # the slope mode must beat the level mode by this in mean uphill


def _by_slope(summary: dict) -> dict[float, dict]:
    return {c["slope_deg"]: c for c in summary["cells"]}


def _cell_text(cell: dict | None) -> str:
    if cell is None:
        return "-"
    up = cell["metrics"].get("ball_uphill_m")
    travel = cell["metrics"].get("ball_displacement_m")
    if cell["slope_deg"] == 0:
        return f"{cell['success']:.0%}, {travel['mean']:.2f} m" if travel else \
            f"{cell['success']:.0%}"
    return f"{cell['success']:.0%}, {up['mean']:.2f} m up" if up else f"{cell['success']:.0%}"


def fig7_comparison(summaries: dict[str, dict]) -> str:
    """Markdown: per slope, the paper, the paper pattern, the fork, the level mode only, and
    whether the slope mode beats the level mode (success rate, or mean uphill x 1.2)."""
    paper, fork, level = (_by_slope(summaries[n]) for n in
                          ("fig7_rolling", "fig7_fork", "fig7_level_mode"))
    rows = ["| slope | paper (Fig. 7) | paper pattern: success, mean ball travel / climb | "
            "fork overlay | level mode only (no switch) | slope mode beats level mode |",
            "|---|---|---|---|---|---|"]
    for slope in sorted(paper):
        p, lv = paper[slope], level.get(slope)
        verdict = "-"
        if lv is not None:
            up_p = p["metrics"].get("ball_uphill_m", {}).get("mean", 0.0)
            up_l = lv["metrics"].get("ball_uphill_m", {}).get("mean", 0.0)
            # the two mean climbs, not their ratio: a level mode that stays at the ramp foot
            # climbs ~0 m, and a ratio to ~0 says nothing
            better = p["success"] > lv["success"] or (up_p > 0 and up_p >= SLOPE_MODE_MARGIN * up_l)
            verdict = (f"{'yes' if better else 'NO'}: success {p['success']:.0%} vs "
                       f"{lv['success']:.0%}, mean climb {up_p:.2f} vs {up_l:.3f} m")
        rows.append(f"| {slope:g} deg | {PAPER_FIG7.get(int(slope), '-')} | {_cell_text(p)} | "
                    f"{_cell_text(fork.get(slope))} | {_cell_text(lv)} | {verdict} |")
    return "\n".join(rows) + "\n"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--results", default=str(ROOT / "out" / "experiments"))
    args = ap.parse_args()
    found = [complete(p, Path(args.results)) for p in sorted((ROOT / "experiments").glob("*.yaml"))]
    problems = [why for _, _, why in found if why]
    if problems:
        print("not writing the experiments page (run `make trials`):\n  " + "\n  ".join(problems),
              file=sys.stderr)
        return 1
    page = PAGE.read_text()
    for experiment, summary, _ in found:
        name = experiment.name
        if summary["expectations"]:
            plot_experiment(IMAGES / f"{name}.png", summary)
        report = markdown(summary, f"../images/experiments/{name}.png"
                          if summary["expectations"] else None)
        description = md_escape(summary["description"] or "")
        atomic_write(PAGES / f"{name}.md", lambda fh: fh.write(
            f"# {name}\n\n{description}\n\nFile: `experiments/{name}.yaml`; "
            f"`netspec experiment experiments/{name}.yaml --out out/experiments/{name}`.\n\n"
            + report))
        block = re.compile(rf"(<!-- experiment {re.escape(name)} -->\n).*?"
                           rf"(<!-- /experiment {re.escape(name)} -->)", re.S)
        embedded = report.replace("../images/", "images/")
        page, n = block.subn(lambda m: m.group(1) + embedded + m.group(2), page)
        print(f"{name}: {summary['trials']} trials, "
              f"{'all expectations met' if summary['passed'] else 'EXPECTATIONS FAILED'}"
              + ("" if n else " (no block in docs/experiments.md)"))
    summaries = {experiment.name: summary for experiment, summary, _ in found}
    if {"fig7_rolling", "fig7_fork", "fig7_level_mode"} <= set(summaries):
        block = re.compile(r"(<!-- fig7 comparison -->\n).*?(<!-- /fig7 comparison -->)", re.S)
        table = fig7_comparison(summaries)
        page = block.sub(lambda m: m.group(1) + table + m.group(2), page)
    atomic_write(PAGE, lambda fh: fh.write(page))
    return 0


if __name__ == "__main__":
    sys.exit(main())
