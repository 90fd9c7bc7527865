"""``run --video FILE.mp4``: the run recorded offscreen, the state and the contact force on
every frame; ``run --view``: MuJoCo's interactive viewer, where a display exists.

A watcher is attached to an episode before the run (:meth:`VideoRecorder.attach`): it
hands the run a callback for after each control period (:class:`~snapfit.watcher.Watcher`)
and follows the state machine through ``RunOptions.on_transition``. The recorder renders a
frame each ``1 / fps`` of SIMULATED time, from the first tick to the last, so the video
plays at the simulation's speed. Frames are encoded to H.264 by the ffmpeg that ``imageio-ffmpeg``
ships (the optional extra ``snapfit[video]``); the text is drawn with Pillow.

The force drawn is the filtered wrench the runtime reads (the sensor's, not the
simulator's truth): ``|F|`` and its world-axes components Fx, Fy, Fz [N].
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from dsl.model import Task
from runtime.robot import Robot
from runtime.run_options import RunOptions
from runtime.trace import StateVisit
from snapfit.episode import Episode, scene_frames
from snapfit.errors import UsageError
from snapfit.offscreen import Camera, OffscreenRenderer, cameras, model_cameras
from snapfit.outdir import refuse_existing

DEFAULT_FPS = 30.0
MIN_FPS = 30.0
"""At least 30 frames per second of simulated time (issue 9)."""
MAX_FPS = 240.0
WIDTH, HEIGHT = 640, 480
"""Frame size [px]; both multiples of 16, as H.264's macroblocks want."""
DEFAULT_CAMERA = "slot"
VIEW_RATE_HZ = 60.0
"""How often ``--view`` redraws, per second of simulated time (paced to real time)."""


def _ffmpeg() -> Any:
    try:
        import imageio_ffmpeg
    except ImportError as e:
        raise UsageError("--video needs imageio-ffmpeg: pip install -e '.[video]' (or "
                         "pip install imageio-ffmpeg)") from e
    return imageio_ffmpeg


def check_video_path(path: Path, fps: float, camera: str = DEFAULT_CAMERA) -> None:
    """Refuse, before the run, a video file that exists, a missing folder, a bad fps; then
    a missing ``video`` extra, once ``camera`` is known good: a camera that is not a
    built-in one may be the model's own, which only :meth:`VideoRecorder.attach` can tell,
    and it checks the camera before the extra (installing the extra to then hear that
    the camera is unknown was two tries for one command)."""
    if path.suffix.lower() != ".mp4":
        raise UsageError(f"--video {path}: the file must end in .mp4")
    refuse_existing(path)  # a file there, or no folder for it
    if not (math.isfinite(fps) and MIN_FPS <= fps <= MAX_FPS):
        raise UsageError(f"--fps {fps:g}: give {MIN_FPS:g} to {MAX_FPS:g} frames per second")
    if camera in camera_names():
        _ffmpeg()


def camera_names() -> list[str]:
    """The built-in cameras ``--camera`` takes (a model's own cameras are taken too)."""
    return list(cameras((0.0, 0.0, 0.0)))


def _work_object(task: Task) -> tuple[float, float, float]:
    """Where the task's first chain starts (its o1 frame, nominal) [m]: the camera's aim."""
    frames = scene_frames(task)
    chain = next(iter(task.chains.values()))
    ref = task.frames[chain.o1].ref if chain.o1 in task.frames else ""
    p = frames.get(ref, frames.get("slot", next(iter(frames.values()))))[0]
    return float(p[0]), float(p[1]), float(p[2])


def _chain_transitions(options: RunOptions, on_state: Callable[[str], None]) -> None:
    """Follow the state machine: ``on_state(next)`` after any ``--step`` prompt said go on."""
    before = options.on_transition

    def follow(visit: StateVisit, nxt: str) -> bool | None:
        go_on = before(visit, nxt) if before is not None else None
        if go_on is not False:
            on_state(nxt)
        return go_on

    options.on_transition = follow


class VideoRecorder:
    """Records one run into an MP4 file; :meth:`attach` before the run, :meth:`close` after."""

    def __init__(self, path: Path, camera: str = DEFAULT_CAMERA, fps: float = DEFAULT_FPS
                 ) -> None:
        self.path = path
        self.camera = camera
        self.fps = fps
        self.frames = 0
        self.backend = ""
        self._renderer: OffscreenRenderer | None = None
        self._writer: Any = None
        self._state = ""
        self._next_t = 0.0
        self._robot: Robot | None = None
        self._ep: Episode | None = None
        self._font: Any = None

    def attach(self, task: Task, ep: Episode,
               options: RunOptions) -> Callable[[float], None]:
        """Open the renderer and the encoder; return what to call after each control period."""
        from PIL import ImageFont

        model = ep.sim.model
        builtin = cameras(_work_object(task))
        own = model_cameras(model)
        if self.camera not in builtin and self.camera not in own:
            raise UsageError(f"--camera {self.camera}: cameras are "
                             f"{', '.join([*builtin, *own])}")
        ffmpeg = _ffmpeg()  # after the camera (check_video_path)
        self._renderer = OffscreenRenderer(model, WIDTH, HEIGHT)
        self.backend = self._renderer.backend
        aim: Camera | str = builtin.get(self.camera, self.camera)
        self._renderer.aim(aim)
        self._font = ImageFont.load_default(size=16)
        self._writer = ffmpeg.write_frames(
            str(self.path), (WIDTH, HEIGHT), fps=self.fps, codec="libx264",
            pix_fmt_out="yuv420p", macro_block_size=16, quality=None,
            output_params=["-preset", "veryfast", "-crf", "23"],
            ffmpeg_log_level="error")
        self._writer.send(None)  # starts ffmpeg
        self._ep = ep
        self._robot = ep.robot
        self._state = options.resume.state if options.resume is not None else task.initial
        _chain_transitions(options, self._entered)
        self._next_t = ep.robot.time_s
        self._frame(ep.robot.time_s)
        return self._after_step

    def _entered(self, state: str) -> None:
        self._state = state

    def _after_step(self, t_s: float) -> None:
        if t_s + 1e-9 >= self._next_t:
            self._frame(t_s)

    def _frame(self, t_s: float) -> None:
        from PIL import Image, ImageDraw

        assert self._renderer is not None and self._ep is not None and self._robot is not None
        rgb = self._renderer.render(self._ep.sim.data)
        image = Image.fromarray(np.ascontiguousarray(rgb))
        w = self._robot.wrench()
        f = math.sqrt(float(w[0] ** 2 + w[1] ** 2 + w[2] ** 2))
        lines = [f"{self._state}",
                 f"t = {t_s:6.3f} s",
                 f"|F| = {f:5.1f} N   Fx {w[0]:+5.1f}  Fy {w[1]:+5.1f}  Fz {w[2]:+5.1f} N"]
        draw = ImageDraw.Draw(image, "RGBA")
        draw.rectangle((0, 0, WIDTH, 66), fill=(0, 0, 0, 160))
        for i, text in enumerate(lines):
            draw.text((10, 4 + 20 * i), text, font=self._font, fill=(255, 255, 255, 255))
        # The force as a bar: full width at the task's force limit would need the task; 60 N
        # spans the frame, so the snap's impact and a 3 N contact both show.
        bar = int(min(f / 60.0, 1.0) * (WIDTH - 20))
        draw.rectangle((10, HEIGHT - 18, 10 + bar, HEIGHT - 8), fill=(230, 60, 40, 230))
        self._writer.send(image.tobytes())
        self.frames += 1
        self._next_t += 1.0 / self.fps

    def close(self) -> None:
        """Finish the file (ffmpeg writes the index) and free the GL context."""
        if self._writer is not None:
            self._writer.close()
            self._writer = None
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None


def has_display() -> bool:
    """Whether a graphical display is there for a window (X11 or Wayland)."""
    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


class Viewer:
    """``run --view``: MuJoCo's interactive viewer on the episode, paced to real time."""

    def __init__(self) -> None:
        if not has_display():
            raise UsageError("--view needs a display (neither DISPLAY nor WAYLAND_DISPLAY is "
                             "set); record the run instead with --video FILE.mp4")
        self._handle: Any = None
        self._next_t = 0.0
        self._wall0 = 0.0

    def attach(self, task: Task, ep: Episode,
               options: RunOptions) -> Callable[[float], None]:
        import time

        import mujoco.viewer

        self._handle = mujoco.viewer.launch_passive(ep.sim.model, ep.sim.data)
        self._wall0 = time.perf_counter() - ep.robot.time_s
        self._next_t = ep.robot.time_s
        return self._after_step

    def _after_step(self, t_s: float) -> None:
        import time

        if t_s + 1e-9 < self._next_t or self._handle is None:
            return
        self._next_t += 1.0 / VIEW_RATE_HZ
        if not self._handle.is_running():  # the window was closed: the run goes on unseen
            self._handle = None
            return
        self._handle.sync()
        ahead = t_s - (time.perf_counter() - self._wall0)
        if ahead > 0:
            time.sleep(ahead)

    def close(self) -> None:
        if self._handle is not None:
            self._handle.close()
            self._handle = None
