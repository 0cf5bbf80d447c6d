"""`netspec run`: one closed-loop trial, its files, video and viewer.

Contract: `run(RunRequest) -> RunOutcome` loads the network (with the overlay and parameter
overrides), checks every setting before anything is built, runs the trial and writes into a
fresh directory (built as DIR.partial, renamed to DIR when complete): metrics.json,
timeseries.csv (one row per network step; angles in degrees), trajectory.png, joints.png,
inclination.png (ball scenes), manifest.json, and the video if asked for. `RunRequest`'s
defaults are the command's defaults (the CLI reads them from here). It prints nothing; the
CLI prints `summary(outcome)`.
"""

from __future__ import annotations

import os
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from datetime import datetime
from pathlib import Path

import numpy as np

from . import extras, shipped
from .artifacts import FreshDir, atomic_write, manifest, write_json
from .diagnostics import Diagnostic, NetspecError
from .robot.trial import RunConfig

DEFAULT_NETWORK = shipped.DEFAULT_NETWORK  # the packaged dung beetle, from any directory


_TRIAL = RunConfig(behaviour="")  # the trial's defaults, the one place they are set


@dataclass(frozen=True)
class RunRequest:
    file: str = DEFAULT_NETWORK
    behaviour: str | None = None         # None: the network's default_behaviour
    scene: str = _TRIAL.scene
    slope_deg: float = _TRIAL.slope_deg
    duration_s: float = _TRIAL.duration_s
    seed: int = _TRIAL.seed
    nominal: bool = _TRIAL.nominal       # no perturbation draws
    switches: bool = _TRIAL.switches     # False: the network's switches are ignored
    out: str | None = None               # None: runs/<time>-<behaviour>-<scene>-seed<K>
    video: str | None = None
    viewer: bool = False
    params: dict[str, float] = field(default_factory=dict)
    overlay: str | None = None


@dataclass(frozen=True)
class RunOutcome:
    request: RunRequest
    behaviour: str
    out: Path
    metrics: dict
    wall_s: float
    files: tuple[str, ...]


def _checked(request: RunRequest):
    """Load the network and check every setting; nothing is written yet."""
    from .pipeline import load, load_overlay
    from .robot.trial import Controller, check_config
    extras.require("netspec run", "mujoco", "matplotlib",
                   *(["imageio_ffmpeg"] if request.video else []))
    params = {}
    if request.overlay:
        base = load(request.file)
        params = load_overlay(request.overlay, base.name)
        unknown = sorted(set(params) - set(base.parameters))
        if unknown:
            raise NetspecError([Diagnostic("bad-overlay", f"--overlay {request.overlay}: the "
                                           f"network has no parameter {unknown[0]!r}", None)])
    params.update(request.params)
    network = load(request.file, params or None)
    ctl = Controller.of(network)
    behaviour = request.behaviour or network.default_behaviour or ""
    cfg = RunConfig(behaviour=behaviour, scene=request.scene, slope_deg=request.slope_deg,
                    duration_s=request.duration_s, seed=request.seed, nominal=request.nominal,
                    switches=request.switches)
    check_config(ctl, cfg)
    if cfg.duration_s * network.rate_hz < 1:
        raise NetspecError([Diagnostic("bad-value", f"--duration {cfg.duration_s:g}: shorter "
                                       f"than one network step (1/{network.rate_hz:g} s)", None)])
    stamp = datetime.now().strftime("%Y%m%d-%H%M%S")
    out = Path(request.out or f"runs/{stamp}-{behaviour}-{request.scene}-seed{request.seed}")
    if request.video:
        _check_video(Path(request.video))
    if request.viewer and not os.environ.get("DISPLAY") and sys.platform.startswith("linux"):
        raise NetspecError([Diagnostic("no-display", "--viewer needs a display (DISPLAY is not "
                                       "set)", None, hint="use --video OUT.mp4 instead")])
    return network, ctl, cfg, out


def _check_video(video: Path) -> None:
    """Before the run: a .mp4 name, not over an existing file, in a folder that exists or can
    be made (its nearest existing ancestor is a writable folder)."""
    problem = None
    ancestor = video.parent
    while not ancestor.exists() and ancestor != ancestor.parent:
        ancestor = ancestor.parent
    if video.suffix != ".mp4":
        problem = ("bad-format", f"--video {video}: expected a .mp4 file name")
    elif video.exists() or video.is_symlink():
        problem = ("output-exists", f"--video {video}: the file exists; videos are never "
                   "overwritten")
    elif not ancestor.is_dir():
        problem = ("output-unwritable", f"--video {video}: {ancestor} is a file, not a folder")
    elif not os.access(ancestor, os.W_OK):
        problem = ("output-unwritable", f"--video {video}: {ancestor} is not writable")
    if problem:
        raise NetspecError([Diagnostic(*problem, None)])


def run(request: RunRequest, progress: Callable[[float], None] | None = None) -> RunOutcome:
    network, ctl, cfg, out = _checked(request)
    if request.video and "MUJOCO_GL" not in os.environ and not os.environ.get("DISPLAY"):
        os.environ["MUJOCO_GL"] = "egl"  # must be set before mujoco is imported
    fresh = FreshDir(out)
    try:
        return _run(request, network, ctl, cfg, fresh, progress)
    except BaseException:
        fresh.discard()  # ours, never the user's: nothing half-written is left behind
        raise


def _run(request, network, ctl, cfg, fresh: FreshDir, progress) -> RunOutcome:
    """The trial and its files, into `fresh.partial`; published when everything is written."""
    from .robot.trial import SimulationError, simulate_robot
    from .robot.video import Video, Viewer
    out, partial = fresh.out, fresh.partial
    video = Video(request.video, partial) if request.video else None
    viewer = Viewer() if request.viewer else None
    callbacks = [c for c in (video, viewer) if c is not None]
    if callbacks:
        cfg.frame_callback = lambda m, d: [c.frame(m, d) for c in callbacks]
    cfg.progress = progress
    started = time.perf_counter()
    try:
        result = simulate_robot(ctl, cfg)
    except SimulationError as exc:
        raise NetspecError([Diagnostic("simulation-unstable", str(exc), None,
                                       hint="nothing was written; check the model and the "
                                            "binding ranges")]) from None
    finally:
        for c in callbacks:
            c.close()
    wall = time.perf_counter() - started
    title = f"{network.name}: {cfg.behaviour}, scene {cfg.scene}" + (
        f" {result.metrics['slope_deg']:g} deg" if result.scene.ramp_foot_x is not None else "") \
        + (", nominal" if cfg.nominal else f", seed {cfg.seed}") \
        + ("" if cfg.switches else ", no switches")
    write_json(partial / "metrics.json", result.metrics)
    write_series(partial / "timeseries.csv", result)
    from .views.plots import plot_run
    files = ["metrics.json", "timeseries.csv"] + plot_run(partial, result, title)
    if video:
        files.append(video.finish(out))
    import mujoco
    write_json(partial / "manifest.json", manifest(
        network.path, command="run", behaviour=cfg.behaviour, scene=cfg.scene,
        slope_deg=result.metrics["slope_deg"], duration_s=cfg.duration_s, seed=cfg.seed,
        nominal=cfg.nominal, switches=cfg.switches, parameters=network.parameters, overlay=request.overlay, mujoco=mujoco.__version__,
        model_dir=ctl.robot.model_dir, wall_time_s=round(wall, 3),
        real_time_factor=round(cfg.duration_s / wall, 1), files=files + ["manifest.json"]))
    fresh.publish()
    return RunOutcome(request, cfg.behaviour, out, result.metrics, wall, tuple(files))


def summary(outcome: RunOutcome) -> str:
    """The lines `netspec run` prints."""
    m, r = outcome.metrics, outcome.request
    lines = [f"{outcome.behaviour} on {r.scene}, seed {r.seed}: travelled "
             f"{m['distance_x_m']:+.3f} m in {m['duration_s']:g} s "
             f"({m['speed_m_s'] * 1000:+.1f} mm/s), max lateral "
             f"{m['lateral_deviation_max_m'] * 100:.1f} cm, fell: {m['fell']}"]
    if m["ball_displacement_m"] is not None:
        lines.append(f"  ball pushed {m['ball_displacement_m']:.3f} m, up the ramp "
                     f"{m['ball_uphill_m']:.3f} m; switches: "
                     + (", ".join(f"{s['from']} -> {s['to']} at {s['time_s']:.1f} s"
                                  for s in m["behaviour_switches"]) or "none"))
    outside = m.get("motor_outputs_outside_range") or {}
    if outside.get("ticks"):
        lines.append(f"  warning: motor outputs left [-1, 1] on {outside['ticks']} network steps "
                     f"(max |output| {outside['max_abs']:.3g}): the joints were commanded past "
                     "their binding ranges (clip the motor neurons?)")
    lines.append(f"  success: {m['success']}   ({outcome.wall_s:.1f} s wall, "
                 f"{r.duration_s / outcome.wall_s:.0f}x real time) -> {outcome.out}/")
    return "\n".join(lines)


def write_series(path: Path, result) -> None:
    """timeseries.csv: the trial's columns, joint angles and commands in degrees."""
    cols = result.columns
    data = result.series.copy()
    names = []
    for i, c in enumerate(cols):
        if c.startswith("angle_") or c.startswith("cmd_"):
            data[:, i] = np.degrees(data[:, i])
            head, _, joint = c.partition("_")
            names.append(f"{head}_deg_{joint}")
        else:
            names.append(c)

    def write(fh):
        fh.write(",".join(names) + "\n")
        np.savetxt(fh, data, delimiter=",", fmt="%.9g")
    atomic_write(path, write)
