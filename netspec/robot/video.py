"""Frames of a trial: an offscreen video (H.264 mp4) and MuJoCo's passive viewer.

Contract: each is a frame callback `frame(model, data)` for `RunConfig.frame_callback`, plus
`close()`. `Video` renders the model's `side` camera at 640x480, 30 fps, into a temp file in
the run's working folder, and `finish()` moves it to its target; it needs offscreen OpenGL
(MUJOCO_GL=egl) and imageio-ffmpeg. `Viewer` needs a display and paces frames to real time.
Rendering never changes the physics (the trial splits its substeps at frame times only).
"""

from __future__ import annotations

import os
import time
from pathlib import Path

import numpy as np

from ..diagnostics import Diagnostic, NetspecError


class Video:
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
        try:  # a hard link fails, rather than replaces, if the name was taken meanwhile
            os.link(self.tmp, self.target)
        except FileExistsError:
            raise NetspecError([Diagnostic("output-exists", f"--video {self.target}: a file of "
                                           "that name appeared during the run; the video was "
                                           "not written", None)]) from None
        os.unlink(self.tmp)
        return str(self.target)


class Viewer:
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
