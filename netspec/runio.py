"""`netspec run`: one closed-loop trial, its files, video and viewer.

Writes into a fresh directory (built as DIR.partial, renamed to DIR when complete):
metrics.json, timeseries.csv (one row per network step; angles in degrees), trajectory.png,
joints.png, inclination.png (ball scenes), manifest.json, and the video if asked for.
"""

from __future__ import annotations

import os
import shutil
import sys
import time
from datetime import datetime
from pathlib import Path

import numpy as np

from .diagnostics import Diagnostic, NetspecError
from .outputs import atomic_write, manifest, write_json


def load_overlay(path: str) -> dict[str, float]:
    """Parameter values from an overlay file written by `netspec tune`."""
    from .source import load_file
    node = load_file(path)
    data = node.plain()
    if not isinstance(data, dict) or not isinstance(data.get("parameters"), dict):
        raise NetspecError([Diagnostic("bad-overlay", "an overlay is a mapping with "
                                       "'parameters: {NAME: value}'", node.span)])
    out = {}
    for key, value in data["parameters"].items():
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise NetspecError([Diagnostic("bad-overlay", f"overlay parameter {key!r}: expected "
                                           "a number", node.at(("parameters", key))[0])])
        out[key] = float(value)
    return out


def run_command(args, load) -> int:
    params = load_overlay(args.overlay) if args.overlay else {}
    params.update(dict(args.params))
    if not Path(args.file).exists() and args.file == "networks/dung_beetle.yaml":
        raise NetspecError([Diagnostic("file-not-found", f"no {args.file} here", None,
                                       hint="run from the netspec checkout, or name a network "
                                            "file")])
    loaded = load(args.file, params or None)
    from .sim import RunConfig, SimulationError, check_config, simulate_robot
    behaviour = args.behaviour or loaded.compiled.default_behaviour or ""
    cfg = RunConfig(behaviour=behaviour, scene=args.scene, slope_deg=args.slope_deg,
                    duration_s=args.duration, seed=args.seed)
    check_config(loaded, cfg)
    stamp = datetime.now().strftime("%Y%m%d-%H%M%S")
    out = Path(args.out or f"runs/{stamp}-{behaviour}-{args.scene}-seed{args.seed}")
    if out.exists() and any(out.iterdir()):
        raise NetspecError([Diagnostic("output-exists", f"--out {out}: the directory exists and "
                                       "is not empty; runs write into a fresh directory", None)])
    if args.video and not args.video.endswith(".mp4"):
        raise NetspecError([Diagnostic("bad-format", f"--video {args.video}: expected a .mp4 "
                                       "file name", None)])
    if args.viewer and not os.environ.get("DISPLAY") and sys.platform.startswith("linux"):
        raise NetspecError([Diagnostic("no-display", "--viewer needs a display (DISPLAY is not "
                                       "set)", None, hint="use --video OUT.mp4 instead")])
    if args.video and "MUJOCO_GL" not in os.environ and not os.environ.get("DISPLAY"):
        os.environ["MUJOCO_GL"] = "egl"  # must be set before mujoco is imported
    partial = out.with_name(out.name + ".partial")
    shutil.rmtree(partial, ignore_errors=True)
    partial.mkdir(parents=True)
    video = _Video(args.video, partial) if args.video else None
    viewer = _Viewer() if args.viewer else None
    callbacks = [c for c in (video, viewer) if c is not None]
    if callbacks:
        cfg.frame_callback = lambda m, d: [c.frame(m, d) for c in callbacks]
    if sys.stderr.isatty():
        cfg.progress = _progress(cfg.duration_s)
    started = time.perf_counter()
    try:
        result = simulate_robot(loaded, cfg)
    except SimulationError as exc:
        shutil.rmtree(partial, ignore_errors=True)
        raise NetspecError([Diagnostic("simulation-unstable", str(exc), None,
                                       hint="nothing was written; check the model and the "
                                            "binding ranges")]) from None
    finally:
        for c in callbacks:
            c.close()
        if cfg.progress is not None:
            print(file=sys.stderr)
    wall = time.perf_counter() - started
    title = f"{loaded.compiled.name}: {behaviour}, scene {args.scene}" + (
        f" {result.metrics['slope_deg']:g} deg" if result.scene.ramp_foot_x is not None else "") \
        + f", seed {args.seed}"
    write_json(partial / "metrics.json", result.metrics)
    _write_series(partial / "timeseries.csv", result)
    from .runplots import plot_run
    files = ["metrics.json", "timeseries.csv"] + plot_run(partial, result, title)
    if video:
        files.append(video.finish(out))
    import mujoco
    robot = loaded.resolved.robot
    write_json(partial / "manifest.json", manifest(
        args.file, command="run", behaviour=behaviour, scene=args.scene,
        slope_deg=args.slope_deg, duration_s=args.duration, seed=args.seed,
        parameters={p.name: p.value for p in loaded.resolved.parameters},
        overlay=args.overlay, mujoco=mujoco.__version__, model_dir=robot.model_dir,
        wall_time_s=round(wall, 3), real_time_factor=round(args.duration / wall, 1),
        files=files + ["manifest.json"]))
    if out.exists():
        out.rmdir()
    partial.rename(out)
    m = result.metrics
    print(f"{behaviour} on {args.scene}, seed {args.seed}: travelled {m['distance_x_m']:+.3f} m "
          f"in {m['duration_s']:g} s ({m['speed_m_s'] * 1000:+.1f} mm/s), max lateral "
          f"{m['lateral_deviation_max_m'] * 100:.1f} cm, fell: {m['fell']}")
    if m["ball_displacement_m"] is not None:
        print(f"  ball pushed {m['ball_displacement_m']:.3f} m, up the ramp "
              f"{m['ball_uphill_m']:.3f} m; switches: "
              + (", ".join(f"{s['from']} -> {s['to']} at {s['time_s']:.1f} s"
                           for s in m["behaviour_switches"]) or "none"))
    print(f"  success: {m['success']}   ({wall:.1f} s wall, {args.duration / wall:.0f}x real "
          f"time) -> {out}/")
    return 0


def _write_series(path: Path, result) -> None:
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


def _progress(total: float):
    def show(frac: float) -> None:
        filled = int(frac * 30)
        sys.stderr.write(f"\r  [{'#' * filled}{'.' * (30 - filled)}] {frac * 100:5.1f}%  "
                         f"{frac * total:6.1f}/{total:g} s simulated")
        sys.stderr.flush()
    return show


class _Video:
    """Offscreen frames from the tracking camera, encoded to H.264 (imageio-ffmpeg)."""

    def __init__(self, target: str, workdir: Path):
        self.target = Path(target)
        self.tmp = workdir / (".video.mp4")
        self.renderer = None
        self.writer = None

    def frame(self, model, data) -> None:
        import mujoco
        if self.renderer is None:
            try:
                self.renderer = mujoco.Renderer(model, height=480, width=640)
            except Exception as exc:  # no OpenGL: say so instead of a traceback
                raise NetspecError([Diagnostic(
                    "no-rendering", f"--video: offscreen rendering is unavailable ({exc})", None,
                    hint="set MUJOCO_GL=egl (or osmesa) and install Mesa's EGL/OSMesa")]) from None
            self.renderer.scene.flags[mujoco.mjtRndFlag.mjRND_SHADOW] = False
            import imageio_ffmpeg
            self.writer = imageio_ffmpeg.write_frames(str(self.tmp), (640, 480), fps=30,
                                                      codec="libx264", pix_fmt_out="yuv420p",
                                                      quality=6, macro_block_size=16)
            self.writer.send(None)
        self.renderer.update_scene(data, camera="side")
        self.writer.send(np.ascontiguousarray(self.renderer.render()))

    def close(self) -> None:
        if self.writer is not None:
            self.writer.close()
            self.writer = None
        if self.renderer is not None:
            self.renderer.close()
            self.renderer = None

    def finish(self, out_dir: Path) -> str:
        self.close()
        self.target.parent.mkdir(parents=True, exist_ok=True)
        os.replace(self.tmp, self.target)
        return str(self.target)


class _Viewer:
    """MuJoCo's passive viewer, paced to real time (only created when a display exists)."""

    def __init__(self):
        self.handle = None
        self.t0 = None

    def frame(self, model, data) -> None:
        import mujoco.viewer
        if self.handle is None:
            self.handle = mujoco.viewer.launch_passive(model, data)
            self.t0 = time.perf_counter() - data.time
        if self.handle.is_running():
            self.handle.sync()
            lag = data.time - (time.perf_counter() - self.t0)
            if lag > 0:
                time.sleep(lag)

    def close(self) -> None:
        if self.handle is not None:
            self.handle.close()
