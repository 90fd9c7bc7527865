"""Offscreen rendering of a MuJoCo scene: an OpenGL context without a display, the cameras.

MuJoCo renders through OpenGL. Without a display there are two headless backends on
Linux: EGL (a GPU driver, or Mesa's software rasteriser llvmpipe) and OSMesa (Mesa in
software). :func:`open_context` takes the one ``MUJOCO_GL`` names (``egl`` or ``osmesa``)
or else tries EGL, then OSMesa, and says what each attempt gave when none works. It
imports the backend's context class itself, so it works whatever ``MUJOCO_GL`` was when
``mujoco`` was first imported (the bindings read the variable once, at import).

Rendering is set up for speed on a software rasteriser: no multisampling, no shadows or
reflections (on llvmpipe a 640 x 480 frame costs ~4x more with them).
"""

from __future__ import annotations

import importlib
import os
from dataclasses import dataclass
from typing import Any

import mujoco
import numpy as np
from numpy.typing import NDArray

from snapfit.errors import UsageError

BACKENDS = ("egl", "osmesa")


class NoOffscreenGL(UsageError):
    """No headless OpenGL backend can be opened here (exit 2: the machine's to fix)."""


@dataclass(frozen=True)
class Camera:
    """A free camera [m, deg]: the point looked at, the distance, azimuth and elevation."""

    lookat: tuple[float, float, float]
    distance_m: float
    azimuth_deg: float
    elevation_deg: float
    about: str


def cameras(box_top_m: tuple[float, float, float]) -> dict[str, Camera]:
    """The built-in cameras of a scene whose work object's top is at ``box_top_m`` [m]."""
    x, y, z = box_top_m
    return {
        "overview": Camera((x - 0.1, y, z + 0.1), 1.0, 150.0, -25.0,
                           "the arm and the box, from the front left"),
        "slot": Camera((x, y, z), 0.28, 120.0, -30.0,
                       "close to the box: the switch going into its slot"),
        "side": Camera((x, y, z), 0.22, 180.0, -8.0,
                       "along the row of slots, nearly level: the switch's depth"),
    }


def open_context(width: int, height: int) -> tuple[str, Any]:
    """An OpenGL context of ``width`` x ``height`` made current; returns (backend, context).

    Raises :class:`NoOffscreenGL` naming each backend tried and why it failed.
    """
    asked = os.environ.get("MUJOCO_GL", "").strip().lower()
    order = (asked,) if asked in BACKENDS else BACKENDS
    why: list[str] = []
    for name in order:
        try:
            module = importlib.import_module(f"mujoco.{name}")
            ctx = module.GLContext(width, height)
            ctx.make_current()
        except Exception as e:  # each backend fails in its own way (ImportError, GLError...)
            why.append(f"{name}: {type(e).__name__}: {str(e).strip().splitlines()[0:1]}")
            continue
        return name, ctx
    raise NoOffscreenGL(
        "no offscreen OpenGL to render with (" + "; ".join(why) + "); install Mesa's EGL "
        "(libegl1) or OSMesa (libosmesa6), or set MUJOCO_GL=egl or MUJOCO_GL=osmesa")


class OffscreenRenderer:
    """Renders one model's scene into RGB arrays (height x width x 3, uint8, top row first)."""

    def __init__(self, model: mujoco.MjModel, width: int, height: int) -> None:
        model.vis.global_.offwidth = max(int(model.vis.global_.offwidth), width)
        model.vis.global_.offheight = max(int(model.vis.global_.offheight), height)
        model.vis.quality.offsamples = 0  # multisampling is the software rasteriser's worst
        self.backend, self._ctx = open_context(width, height)
        self._model = model
        self._con = mujoco.MjrContext(model, mujoco.mjtFontScale.mjFONTSCALE_100)
        mujoco.mjr_setBuffer(mujoco.mjtFramebuffer.mjFB_OFFSCREEN, self._con)
        self._scene = mujoco.MjvScene(model, maxgeom=10000)
        self._option = mujoco.MjvOption()
        self._cam = mujoco.MjvCamera()
        self._rect = mujoco.MjrRect(0, 0, width, height)
        self._pixels: NDArray[np.uint8] = np.empty((height, width, 3), dtype=np.uint8)

    def aim(self, camera: Camera | str) -> None:
        """Look through a free :class:`Camera`, or through the model's camera of that name."""
        if isinstance(camera, str):
            self._cam.type = mujoco.mjtCamera.mjCAMERA_FIXED
            self._cam.fixedcamid = mujoco.mj_name2id(self._model, mujoco.mjtObj.mjOBJ_CAMERA,
                                                     camera)
            return
        self._cam.type = mujoco.mjtCamera.mjCAMERA_FREE
        self._cam.lookat[:] = camera.lookat
        self._cam.distance = camera.distance_m
        self._cam.azimuth = camera.azimuth_deg
        self._cam.elevation = camera.elevation_deg

    def render(self, data: mujoco.MjData) -> NDArray[np.uint8]:
        """The scene as ``data`` has it now; the array is reused by the next call."""
        mujoco.mjv_updateScene(self._model, data, self._option, None, self._cam,
                               mujoco.mjtCatBit.mjCAT_ALL, self._scene)
        self._scene.flags[mujoco.mjtRndFlag.mjRND_SHADOW] = 0
        self._scene.flags[mujoco.mjtRndFlag.mjRND_REFLECTION] = 0
        mujoco.mjr_render(self._rect, self._scene, self._con)
        mujoco.mjr_readPixels(self._pixels, None, self._rect, self._con)
        return self._pixels[::-1]  # OpenGL's first row is the bottom one

    def close(self) -> None:
        self._con.free()
        self._ctx.free()


def model_cameras(model: mujoco.MjModel) -> list[str]:
    """The names of the cameras the model itself declares."""
    return [mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_CAMERA, i) or f"camera{i}"
            for i in range(model.ncam)]
