"""Plots (matplotlib, imported late, with the Agg backend).

  plot_traces      the traces figure of `simulate --plot` (one panel per module)
  plot_run         a robot run, in the manner of the paper's figures:
    trajectory.png   body (and ball) path seen from above (Fig. 6)
    joints.png       joint angles of every leg and the gait diagram, stance shaded (Figs. 8-9)
    inclination.png  body inclination BS with the behaviour switches marked, and the ball's
                     progress up the ramp (Fig. 10; ball scenes)
  plot_experiment  the figure of an experiment's report: the checked metrics per grid cell
                   against their bounds
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np

from ..artifacts import atomic_write
from ..robot.metrics import euler


def _plt():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def plot_traces(path: str | Path, trace: np.ndarray, names: Sequence[str],
                panels: dict[str, list[str]], rate_hz: float, title: str) -> Path:
    """One panel per group of neurons (e.g. per module), outputs against step and time."""
    plt = _plt()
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


# labels for the beetle's legs; other robots' legs show their names alone
LEG_NAMES = {"FL": "front left", "ML": "middle left", "HL": "hind left", "FR": "front right",
             "MR": "middle right", "HR": "hind right"}




def _save(fig, path: Path) -> Path:
    plt = _plt()
    out = atomic_write(path, lambda fh: fig.savefig(fh, format="png", dpi=110), mode="wb")
    plt.close(fig)
    return out


def plot_run(out_dir: Path, result, title: str) -> list[str]:
    """Write the run's plots into `out_dir`; returns the file names."""
    col = {c: i for i, c in enumerate(result.columns)}
    s = result.series
    written = [_trajectory(out_dir / "trajectory.png", s, col, result, title),
               _joints(out_dir / "joints.png", s, col, result, title)]
    if result.scene.has_ball:
        written.append(_inclination(out_dir / "inclination.png", s, col, result, title))
    if result.switches:
        written.append(_switch(out_dir / "switch.png", s, col, result, title))
    return [p.name for p in written]


def _trajectory(path, s, col, result, title):
    plt = _plt()
    fig, ax = plt.subplots(figsize=(8, 5))
    ax.plot(s[:, col["x"]], s[:, col["y"]], lw=1.5, label="body centre")
    ax.plot(s[0, col["x"]], s[0, col["y"]], "ko", ms=5, label="start")
    if "ball_x" in col:
        ax.plot(s[:, col["ball_x"]], s[:, col["ball_y"]], lw=1.5, color="#8c510a", label="ball")
    scene = result.scene
    if scene.ramp_foot_x is not None:
        ax.axvline(scene.ramp_foot_x, color="#777777", ls="--", lw=1,
                   label=f"ramp foot ({scene.slope_deg:g} deg)")
        xs = s[:, col["x"]] if "ball_x" not in col else np.concatenate(
            [s[:, col["x"]], s[:, col["ball_x"]]])
        edge = scene.ramp_foot_x
        far = xs.max() + 0.05 if scene.ramp_dir > 0 else xs.min() - 0.05
        if (far - edge) * scene.ramp_dir > 0:  # shade the part of the path that is on the ramp
            ax.axvspan(min(edge, far), max(edge, far), color="#dddddd", alpha=0.5)
    m = result.metrics
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title(f"{title}\ndistance {m['distance_x_m']:+.3f} m, max lateral deviation "
                 f"{m['lateral_deviation_max_m'] * 100:.1f} cm", fontsize=10)
    fig.tight_layout()
    return _save(fig, path)


def _legs(col) -> list[str]:
    return [c[len("ground_"):] for c in col if c.startswith("ground_")]


def _joint_kinds(col) -> dict[str, list[tuple[str, str]]]:
    """Joints named <leg>_<kind> (FL_BC ...): kind -> [(leg, column)], one panel per kind."""
    legs = _legs(col)
    kinds: dict[str, list[tuple[str, str]]] = {}
    for c in col:
        if c.startswith("angle_"):
            joint = c[len("angle_"):]
            leg = next((lg for lg in legs if joint.startswith(lg + "_")), "")
            kinds.setdefault(joint[len(leg) + 1:] if leg else joint, []).append((leg or joint, c))
    return kinds


def _joint_panel(ax, t, s, col, window, members, kind) -> None:
    for leg, name in members:
        ax.plot(t[window], np.degrees(s[window, col[name]]), lw=1.2, label=leg)
    ax.set_ylabel(f"{kind} (deg)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, ncol=6, loc="upper right")


def _gait_panel(ax, t, s, col, window) -> None:
    legs = _legs(col)
    for row, leg in enumerate(legs):
        ground = s[window, col[f"ground_{leg}"]] > 0
        _bars(ax, t[window], ground, row, "#555555")
        if f"ball_{leg}" in col:
            on_ball = s[window, col[f"ball_{leg}"]] > 0
            _bars(ax, t[window], on_ball, row, "#bf812d", height=0.35)
    ax.set_yticks(range(len(legs)))
    ax.set_yticklabels([f"{leg} ({LEG_NAMES[leg]})" if leg in LEG_NAMES else leg
                        for leg in legs], fontsize=8)
    ax.set_ylim(len(legs) - 0.5, -0.5)
    ax.set_xlabel("time (s)")
    ax.set_title("gait: grey = foot on the ground (stance)" +
                 (", brown = leg on the ball" if "ball_FL" in col else ""), fontsize=9)


def _joints(path, s, col, result, title):
    plt = _plt()
    kinds = _joint_kinds(col)
    t = s[:, col["t"]]
    start = t[-1] * 0.3
    window = (t >= start) & (t <= start + 20.0)
    fig, axes = plt.subplots(len(kinds) + 1, 1, figsize=(11, 2.3 * len(kinds) + 3), sharex=True,
                             gridspec_kw={"height_ratios": [1] * len(kinds) + [1.1]})
    for ax, (kind, members) in zip(axes[:-1], kinds.items()):
        _joint_panel(ax, t, s, col, window, members, kind)
    _gait_panel(axes[-1], t, s, col, window)
    fig.suptitle(f"{title}: joint angles and gait", fontsize=11)
    fig.tight_layout()
    return _save(fig, path)


SWITCH_WINDOW_S = 12.0  # the switch figure shows this long before and after the first switch


def _switch(path, s, col, result, title):
    """The paper's Fig. 10 in one figure: joint angles, the switching signal(s) and the gait,
    in a window around the first behaviour switch."""
    plt = _plt()
    kinds = _joint_kinds(col)
    t = s[:, col["t"]]
    at = result.switches[0]["time_s"]
    lo = max(0.0, min(at - SWITCH_WINDOW_S, t[-1] - 2 * SWITCH_WINDOW_S))
    window = (t >= lo) & (t <= lo + 2 * SWITCH_WINDOW_S)
    signals = [c for c in col if c.startswith("signal_")]
    n = len(kinds) + 2
    fig, axes = plt.subplots(n, 1, figsize=(11, 2.1 * n + 1.5), sharex=True,
                             gridspec_kw={"height_ratios": [1] * (n - 1) + [1.1]})
    for ax, (kind, members) in zip(axes, kinds.items()):
        _joint_panel(ax, t, s, col, window, members, kind)
    sig = axes[len(kinds)]
    for name in signals:
        sig.plot(t[window], s[window, col[name]], lw=1.6, label=f"{name[7:]} (low-passed)")
    for value in sorted({sw["threshold"] for sw in result.switches if "threshold" in sw}):
        sig.axhline(value, color="#d73027", ls=":", lw=1, label=f"threshold {value:g}")
    sig.set_ylabel("signal (deg)")
    sig.grid(alpha=0.3)
    sig.legend(fontsize=7, loc="upper left")
    _gait_panel(axes[-1], t, s, col, window)
    for ax in axes:
        for sw in result.switches:
            if lo <= sw["time_s"] <= lo + 2 * SWITCH_WINDOW_S:
                ax.axvline(sw["time_s"], color="#d73027", ls="--", lw=1.2)
    first = result.switches[0]
    axes[0].set_title(f"{_plain(first['from'])} -> {_plain(first['to'])} at "
                      f"{first['time_s']:.1f} s (red dashes)", fontsize=9, color="#d73027")
    fig.suptitle(f"{_plain(title)}: joint angles, inclination and gait across the switch",
                 fontsize=11)
    fig.tight_layout()
    return _save(fig, path)


def _bars(ax, t, mask, row, colour, height=0.8):
    if not mask.any():
        return
    edges = np.flatnonzero(np.diff(np.concatenate([[0], mask.astype(int), [0]])))
    dt = t[1] - t[0] if len(t) > 1 else 0.0
    spans = [(t[a], (t[min(b, len(t) - 1)] - t[a]) + dt) for a, b in zip(edges[::2], edges[1::2])]
    ax.broken_barh(spans, (row - height / 2, height), facecolors=colour)


def _inclination(path, s, col, result, title):
    plt = _plt()
    t = s[:, col["t"]]
    fig, ax = plt.subplots(figsize=(10, 4.5))
    pitch = np.array([euler(q)[1] for q in s[:, col["qw"]:col["qz"] + 1]])
    ax.plot(t, pitch, color="#bbbbbb", lw=0.8, label="body pitch (deg)")
    bs = [c for c in col if c.startswith("signal_")]
    for name in bs:
        ax.plot(t, s[:, col[name]], lw=1.6, label=f"{name[7:]} (low-passed, deg)")
    for sw in result.switches:
        ax.axvline(sw["time_s"], color="#d73027", ls="--", lw=1.2)
        ax.text(sw["time_s"], ax.get_ylim()[1], f" {sw['from']} -> {sw['to']}", fontsize=8,
                color="#d73027", va="top")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("inclination (deg, nose down +)")
    ax.grid(alpha=0.3)
    if result.scene.ramp_foot_x is not None:
        from ..robot.scenes import uphill_distance
        up = [uphill_distance(result.scene, b) for b in
              s[:, [col["ball_x"], col["ball_y"], col["ball_z"]]]]
        ax2 = ax.twinx()
        ax2.plot(t, up, color="#8c510a", lw=1.4, label="ball up the ramp (m)")
        ax2.set_ylabel("ball up the ramp (m)")
        ax2.legend(loc="lower right", fontsize=8)
    ax.legend(loc="upper left", fontsize=8)
    ax.set_title(f"{title}: body inclination and behaviour switches", fontsize=10)
    fig.tight_layout()
    return _save(fig, path)


def _plain(text: str) -> str:
    """Text from a user's file as matplotlib shows it literally ($ would start mathtext, and a
    malformed formula fails the whole figure)."""
    return str(text).replace("$", r"\$")


# beyond these an experiment's figure would be unreadable (and, large enough, more pixels than
# matplotlib can allocate): the report keeps its tables and says why there is no figure
MAX_DRAWN_CELLS = 60
MAX_DRAWN_METRICS = 12


def plot_experiment(path: str | Path, summary: dict) -> Path:
    """The figure of an experiment's report (`summary` as experiments.summary makes it): one
    panel per metric the expectations check; per grid cell the mean over its trials, a whisker
    from the smallest to the largest, and each bound as a tick (green met, red failed)."""
    plt = _plt()
    metrics = list(dict.fromkeys(c["metric"] for c in summary["expectations"]))
    if not metrics:
        raise ValueError("an experiment without expectations has no figure")
    labels = [_plain(c["label"]) for c in summary["cells"]]
    at = {c["label"]: i for i, c in enumerate(summary["cells"])}
    fig, axes = plt.subplots(len(metrics), 1, squeeze=False, sharex=True,
                             figsize=(max(6.0, 1.1 * len(labels) + 2), 2.6 * len(metrics) + 1.2))
    for ax, metric in zip(axes[:, 0], metrics):
        stats = [c["metrics"].get(metric) for c in summary["cells"]]
        xs = [i for i, s in enumerate(stats) if s is not None]
        mean = np.array([stats[i]["mean"] for i in xs])
        low = mean - np.array([stats[i]["min"] for i in xs])
        high = np.array([stats[i]["max"] for i in xs]) - mean
        fraction = any(c["metric"] == metric and c["bound"].startswith("fraction")
                       for c in summary["expectations"])
        # a boolean metric: the bar is the fraction of trials where it is true, no whisker
        ax.bar(xs, mean, width=0.6, color="#9ecae1", capsize=3, ecolor="#555555",
               yerr=None if fraction else [low, high])
        for check in summary["expectations"]:
            if check["metric"] != metric:
                continue
            for r in check["cells"]:
                ax.plot([at[r["cell"]] - 0.4, at[r["cell"]] + 0.4], [check["limit"]] * 2,
                        color="#1a9850" if r["pass"] else "#d73027", lw=2.2)
        ax.set_ylabel(_plain(("fraction " if fraction else "") + metric), fontsize=8)
        if fraction:
            ax.set_ylim(-0.04, 1.08)
        ax.grid(alpha=0.3, axis="y")
    axes[-1, 0].set_xticks(range(len(labels)))
    axes[-1, 0].set_xticklabels(labels, rotation=25, ha="right", fontsize=8)
    n = sorted({c["n"] for c in summary["cells"]})
    fig.suptitle(f"{_plain(summary['experiment'])}: {summary['trials']} trials of "
                 f"{_plain(summary.get('trial_length', '?'))}, n = "
                 f"{'/'.join(map(str, n))} per cell", fontsize=10)
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch
    fig.legend([Patch(color="#9ecae1"), Line2D([], [], color="#1a9850", lw=2.2),
                Line2D([], [], color="#d73027", lw=2.2)],
               ["mean over trials (whisker: min .. max; booleans: fraction true)", "bound met",
                "bound failed"],
               loc="upper center", ncol=3, fontsize=7, frameon=False,
               bbox_to_anchor=(0.5, 1 - 0.5 / fig.get_figheight()))
    fig.tight_layout(rect=(0, 0, 1, 1 - 0.75 / fig.get_figheight()))
    return _save(fig, Path(path))
