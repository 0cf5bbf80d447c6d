"""What an experiment found: per grid cell statistics, and the expectations checked on them.

Contract: `summarize(experiment, records)` returns plain JSON data: for every grid cell
(behaviour, scene, slope) its n, success fraction, errors and, for every metric (nested ones
dotted: `leg_on_ball_fraction.HL`), the mean, min and max (booleans: the fraction true); and
every expectation with the cells it applies to, the value found and pass/fail. An expectation
that applies to no cell, or to a metric no trial has, fails. `failed(summary)` lists the
labels of the failed expectations; `markdown(summary)` is the report: the table paper | ours | n, and
per cell the metrics the experiment's `report` names (mean, min .. max).
"""

from __future__ import annotations

import math
from collections import defaultdict

from ..robot.metrics import flat
from .spec import Expectation, Experiment, Trial


def flatten(metrics: dict) -> dict[str, float | bool]:
    """The defined numbers of a record's metrics, dotted names (`robot.metrics.flat`)."""
    return {k: v for k, v in flat(metrics).items()
            if isinstance(v, bool) or (v is not None and math.isfinite(v))}


def _cell_label(cell: tuple) -> str:
    behaviour, scene, slope, params = cell
    label = behaviour if scene == "none" else f"{behaviour} / {scene}"
    label += f" {slope:g} deg" if scene.endswith("slope") else ""
    return label + "".join(f", {k} = {v:g}" for k, v in params)


def summarize(experiment: Experiment, records: list[dict]) -> dict:
    by_cell: dict[tuple, list[dict]] = defaultdict(list)
    for r in records:
        by_cell[Trial.of(r["trial"]).cell].append(r)
    cells = []
    for cell in sorted(by_cell):
        rs = sorted(by_cell[cell], key=lambda r: r["trial"]["seed"])
        values: dict[str, list] = defaultdict(list)
        for r in rs:
            for k, v in flatten(r["metrics"]).items():
                values[k].append(v)
        stats = {}
        for k, vs in sorted(values.items()):
            nums = [float(v) for v in vs]
            stats[k] = {"n": len(nums), "mean": sum(nums) / len(nums), "min": min(nums),
                        "max": max(nums)}
        cells.append({"behaviour": cell[0], "scene": cell[1], "slope_deg": cell[2],
                      **dict(cell[3]), "label": _cell_label(cell), "n": len(rs),
                      "seeds": [r["trial"]["seed"] for r in rs],
                      "success": stats.get("success", {}).get("mean", 0.0),
                      "errors": [r["error"] for r in rs if r.get("error")], "metrics": stats})
    checks = [_check(e, cells) for e in experiment.spec.expect]
    spec = experiment.spec
    each = (f"{spec.duration_s:g} s closed loop" if spec.duration_s is not None
            else f"{spec.simulate.steps} network steps")
    return {"experiment": experiment.name, "description": spec.description,
            "trial_length": each, "report": list(spec.report), "trials": len(records),
            "expected_trials": len(experiment.trials), "cells": cells, "expectations": checks,
            "passed": all(c["pass"] for c in checks)}


def _applies(e: Expectation, cell: dict) -> bool:
    for key, want in e.where.items():
        have = cell.get(key)
        if isinstance(have, float):
            try:
                if abs(have - float(want)) > 1e-9:
                    return False
            except (TypeError, ValueError):
                return False
        elif str(have) != str(want):
            return False
    return True


def _check(e: Expectation, cells: list[dict]) -> dict:
    bound, limit = e.bound
    stat = {"fraction": "mean", "min": "min", "max": "max", "mean": "mean"}[bound.split("_")[0]]
    results = []
    for cell in cells:
        if not _applies(e, cell):
            continue
        s = cell["metrics"].get(e.metric)
        value = None if s is None else s[stat]
        ok = value is not None and (value >= limit - 1e-12 if bound.endswith("at_least")
                                    else value <= limit + 1e-12)
        results.append({"cell": cell["label"], "value": value, "n": cell["n"], "pass": ok})
    return {"expectation": e.label(), "metric": e.metric, "bound": bound, "limit": limit,
            "paper": e.paper, "cells": results,
            "pass": bool(results) and all(r["pass"] for r in results)}


def failed(summary: dict) -> list[str]:
    return [c["expectation"] for c in summary["expectations"] if not c["pass"]]


def md_escape(text: str) -> str:
    """Text from an experiment or network file inside a Markdown table cell: no line breaks or
    control characters, and |, <, >, & escaped so it can neither end the cell nor add HTML."""
    text = "".join(c if c.isprintable() else " " for c in str(text))
    return (text.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")
            .replace("|", "\\|"))


def _spread(stat: dict | None) -> str:
    if stat is None:
        return "-"
    if stat["min"] == stat["max"]:
        return f"{stat['mean']:.3g}"
    return f"{stat['mean']:.3g} ({stat['min']:.3g} .. {stat['max']:.3g})"


def markdown(summary: dict, figure: str | None = None) -> str:
    """The report: one row per expectation and cell (what the paper says, what we found, over
    how many), then the figure if there is one."""
    rows = [f"{summary['trials']} trials of {md_escape(summary.get('trial_length', '?'))} each, "
            f"{len(summary['cells'])} cells; "
            + ("every expectation met" if summary["passed"] else
               f"{len(failed(summary))} expectation(s) FAILED") + ".", "",
            "| expectation | cell | paper | ours | n | |", "|---|---|---|---|---|---|"]
    for c in summary["expectations"]:
        for r in c["cells"] or [{"cell": "(no cell)", "value": None, "n": 0, "pass": False}]:
            ours = "-" if r["value"] is None else f"{r['value']:.3g}"
            rows.append(f"| {md_escape(c['expectation'])} | {md_escape(r['cell'])} | "
                        f"{md_escape(c['paper'] or '-')} | {ours} | {r['n']} | "
                        f"{'ok' if r['pass'] else 'FAILED'} |")
    if summary.get("report"):
        rows += ["", "| cell | n | success | " + " | ".join(map(md_escape, summary["report"])) + " |",
                 "|---|---|---|" + "---|" * len(summary["report"])]
        for cell in summary["cells"]:
            rows.append(f"| {md_escape(cell['label'])} | {cell['n']} | {cell['success'] * 100:.0f} % | "
                        + " | ".join(_spread(cell["metrics"].get(m)) for m in summary["report"])
                        + " |")
    if figure:
        rows += ["", f"![The metrics checked, per cell]({figure})"]
    return "\n".join(rows) + "\n"
