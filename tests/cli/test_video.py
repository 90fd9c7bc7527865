"""``run --video`` records the run offscreen on this machine; ``run --view`` needs a display.

The recording test needs an offscreen OpenGL backend (EGL or OSMesa; ``.ci/run`` sets
``MUJOCO_GL=egl``) and the ``video`` extra; it is skipped, saying which is missing, only
when one of them cannot be had.
"""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path

import numpy as np
import pytest

from snapfit.cli import main

ROOT = Path(__file__).resolve().parents[2]
ESTOP = str(ROOT / "tasks" / "estop_button.task")


@pytest.fixture(scope="module")
def ffmpeg():  # type: ignore[no-untyped-def]
    """imageio_ffmpeg, after checking that a GL context opens here (else skip, saying why)."""
    imageio_ffmpeg = pytest.importorskip(
        "imageio_ffmpeg", reason="the video extra is not installed (pip install -e '.[video]')")
    from snapfit.offscreen import NoOffscreenGL, open_context

    try:
        _, ctx = open_context(16, 16)
    except NoOffscreenGL as e:
        pytest.skip(f"no offscreen OpenGL backend importable here: {e}")
    ctx.free()
    return imageio_ffmpeg


def test_video_of_a_short_run_has_a_frame_per_30th_second(
        tmp_path: Path, capsys: pytest.CaptureFixture[str], ffmpeg) -> None:  # type: ignore[no-untyped-def]
    """Seed 0 up to 'slow_z_search' (~0.9 s simulated) at 30 fps: 640 x 480 H.264 frames, one
    at t = 0 and one each 1/30 s up to the pause, the overlay's dark band on top, and the
    arm moving (the first and last frames differ)."""
    video = tmp_path / "run.mp4"
    code = main(["run", ESTOP, "--until", "slow_z_search", "--json", "--out",
                 str(tmp_path / "runs"), "--video", str(video)])
    assert code == 0
    summary = json.loads(capsys.readouterr().out)
    t_end = summary["cycle_time_s"]
    frames = list(_read(ffmpeg, video))
    assert len(frames) == math.floor(t_end * 30 + 1e-6) + 1
    assert all(f.shape == (480, 640, 3) for f in frames)
    first, last = frames[0].astype(float), frames[-1].astype(float)
    assert np.abs(first - last).mean() > 1.0  # the arm moved between the two
    band, scene = first[:60].mean(), first[100:].mean()
    assert band < scene  # the text's dark band is drawn
    # Watching changes nothing of the run: the same seed without --video, the same run.
    assert main(["run", ESTOP, "--until", "slow_z_search", "--json", "--out",
                 str(tmp_path / "plain")]) == 0
    plain = json.loads(capsys.readouterr().out)
    assert plain["states"] == summary["states"]
    assert plain["peak_force_n"] == summary["peak_force_n"]


def _read(ffmpeg, path: Path):  # type: ignore[no-untyped-def]
    reader = ffmpeg.read_frames(str(path))
    meta = reader.__next__()
    w, h = meta["size"]
    for raw in reader:
        yield np.frombuffer(raw, dtype=np.uint8).reshape(h, w, 3)


def test_view_without_a_display_says_so(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                        capsys: pytest.CaptureFixture[str]) -> None:
    """No DISPLAY or WAYLAND_DISPLAY: exit 2, names what is missing and --video instead."""
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    assert main(["run", ESTOP, "--view", "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert "--view needs a display" in err and "--video" in err
    assert not any(tmp_path.iterdir())


@pytest.mark.parametrize("args, words", [
    (["--fps", "10"], "--fps 10: give 30 to 240"),
    (["--camera", "nowhere"], "--camera nowhere: cameras are overview, slot, side"),
])
def test_bad_video_options_exit_2_before_any_run(
        args: list[str], words: str, tmp_path: Path, capsys: pytest.CaptureFixture[str],
        ffmpeg) -> None:  # type: ignore[no-untyped-def]
    """A too-low frame rate or an unknown camera: exit 2, no run folder, no video file."""
    video = tmp_path / "v.mp4"
    out = tmp_path / "runs"
    assert main(["run", ESTOP, "--video", str(video), *args, "--out", str(out)]) == 2
    assert words in capsys.readouterr().err
    assert not video.exists()
    assert not out.exists() or not any(out.iterdir())


def test_an_existing_video_file_is_never_overwritten(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """--video naming a file that exists: exit 2, the file is left as it was."""
    video = tmp_path / "v.mp4"
    video.write_bytes(b"keep")
    assert main(["run", ESTOP, "--video", str(video), "--out", str(tmp_path / "r")]) == 2
    assert "exists" in capsys.readouterr().err
    assert video.read_bytes() == b"keep"


@pytest.mark.parametrize("args, words", [
    (["--fps", "0"], "--fps needs --video FILE.mp4: it sets up the recording"),
    (["--camera", "top"], "--camera needs --video FILE.mp4: it sets up the recording"),
    (["--camera", "side", "--fps", "60"], "--camera and --fps need --video FILE.mp4"),
    (["--view", "--fps", "60"], "--fps needs --video FILE.mp4"),
])
def test_a_video_option_without_video_is_refused_before_the_run(
        args: list[str], words: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """'run FILE --fps 0' and 'run FILE --camera top' ran the task, recorded nothing and
    exited 0: exit 2 now, saying they need --video, and nothing ran (no run folder)."""
    out = tmp_path / "runs"
    assert main(["run", ESTOP, *args, "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert words in err and "nothing is recorded" in err
    assert not out.exists()


def test_the_camera_is_checked_before_the_missing_video_extra(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
        capsys: pytest.CaptureFixture[str]) -> None:
    """Without imageio-ffmpeg, '--camera top' said only that the extra is missing; once it
    was installed, that the camera is unknown. The camera (the model's own are taken too,
    so it is checked once the scene is built) is reported first, nothing having run; a
    known camera with the extra missing hears of the extra at once."""
    monkeypatch.setitem(sys.modules, "imageio_ffmpeg", None)  # the import fails
    video, out = tmp_path / "v.mp4", tmp_path / "runs"
    assert main(["run", ESTOP, "--video", str(video), "--camera", "top",
                 "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert "--camera top: cameras are overview, slot, side" in err
    assert "imageio-ffmpeg" not in err
    assert main(["run", ESTOP, "--video", str(video), "--camera", "side",
                 "--out", str(out)]) == 2
    assert "--video needs imageio-ffmpeg" in capsys.readouterr().err
    assert not video.exists() and (not out.exists() or not any(out.iterdir()))
