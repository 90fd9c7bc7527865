"""The model files of ``snap(model="...")``: found relative to the task file, refused with a
position at the quoted path when they cannot run, and compiled into the per-tick learned
test that gives the same test value as the detector built from the model by hand."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import dsl
from dsl.errors import TaskFileError
from dsl.expression_parser import parse_expression
from learn.snap_model import SnapModel
from runtime.conditions import compile_condition
from runtime.signal_buffer import SignalBuffer
from runtime.snap_model_detector import ModelSnapDetector
from runtime.snap_models import load_snap_models, model_refs

ROOT = Path(__file__).resolve().parents[2]
SHIPPED = ROOT / "tasks" / "estop_button.task"
MODEL = ROOT / "tasks" / "models" / "snap.json"
WRITTEN = 'snap(model="models/snap.json")'


def _task_with(tmp_path: Path, model: dict[str, Any] | None, written: str = "m/snap.json"
               ) -> dsl.Task:
    """The shipped task in ``tmp_path``, its push naming ``written``; ``model`` (JSON data)
    written there unless None."""
    text = SHIPPED.read_text(encoding="utf-8")
    assert WRITTEN in text
    path = tmp_path / "t.task"
    path.write_text(text.replace(WRITTEN, f'snap(model="{written}")'), encoding="utf-8")
    if model is not None:
        (tmp_path / written).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / written).write_text(json.dumps(model), encoding="utf-8")
    return dsl.load(path)


def _shipped_model() -> dict[str, Any]:
    data: dict[str, Any] = json.loads(MODEL.read_text(encoding="utf-8"))
    return data


def test_the_shipped_task_names_the_shipped_model() -> None:
    task = dsl.load(SHIPPED)
    [ref] = model_refs(task)
    assert ref.key_path == "states.push.until[0]"
    models = load_snap_models(task, 0.001)
    assert list(models) == ["models/snap.json"]
    assert models["models/snap.json"].layout.channels == ("f_Fz", "f_Mpsi")


def test_a_relative_path_is_taken_from_the_task_files_folder(tmp_path: Path) -> None:
    task = _task_with(tmp_path, _shipped_model(), "sub/model.json")
    assert list(load_snap_models(task, 0.001)) == ["sub/model.json"]


def _bad(mutate: str) -> dict[str, Any] | None:
    data = _shipped_model()
    if mutate == "missing":
        return None
    if mutate == "version":
        data["version"] = 99
    elif mutate == "channel":
        data["window"]["channels"] = ["f_Fz", "f_Mchi"]
    elif mutate == "spacing":
        data["window"]["spacing_s"] = 0.0015
    elif mutate == "sigma":
        data["sigma"] = [[-abs(v) for v in row] for row in data["sigma"]]
    elif mutate == "mu_nan":
        data["mu"][4] = float("nan")
    elif mutate == "weight_inf":
        data["window"]["offset_weights"][0] = float("inf")
    elif mutate == "asymmetric":
        data["sigma"][0][1] = 1e-3
    elif mutate == "version_true":
        data["version"] = True
    elif mutate.startswith("spacing_"):  # finite but huge: an overflow, a 238 GiB buffer
        data["window"]["spacing_s"] = float(mutate.removeprefix("spacing_"))
    return data


@pytest.mark.parametrize(("mutate", "words"), [
    ("missing", "cannot read the snap model"),
    ("version", "snap model version 99"),
    ("channel", "the model watches 'f_Mchi', which is no force or moment of this task"),
    ("spacing", "1.5 ms apart, not a whole number, from 1 to 10,000, of the robot's control "
                "periods (1 ms)"),
    # check exited 3 on these: the rounding overflowed, the detector's buffer was 238 GiB
    ("spacing_1e308", "1e+308 s apart, not a whole number, from 1 to 10,000"),
    ("spacing_1e6", "1e+06 s apart, not a whole number, from 1 to 10,000"),
    ("sigma", "not positive definite"),
    # check passed each of these and the run watched for a snap it could never detect
    ("mu_nan", "mu.4: NaN is not a finite number"),
    ("weight_inf", "window.offset_weights.0: Infinity is not a finite number"),
    ("asymmetric", "sigma: not symmetric (sigma.0.1 is 0.001 but sigma.1.0 is 0)"),
    ("version_true", "snap model version true is not supported"),
])
def test_a_model_that_cannot_run_is_an_error_at_the_quoted_path(
        tmp_path: Path, mutate: str, words: str) -> None:
    task = _task_with(tmp_path, _bad(mutate))
    with pytest.raises(TaskFileError) as info:
        load_snap_models(task, 0.001)
    [d] = info.value.diagnostics
    assert words in d.message, d.message
    assert d.message.startswith("snap model 'm/snap.json': ")
    assert d.pos is not None and d.pos.file == str(tmp_path / "t.task")
    assert d.source_line.strip() == 'until snap(model="m/snap.json") -> seat'
    assert d.source_line[d.pos.col - 1] == '"'  # the caret sits at the path
    assert d.key_path == "states.push.until[0]"


def test_the_compiled_condition_is_the_learned_test_of_the_model() -> None:
    """Fed one series of Fz and Mpsi, the condition's detector and one built by hand from
    the model give the same test value every tick, and fire on the same ticks."""
    model = SnapModel.load(MODEL)
    signals = SignalBuffer(("z", "psi"), (False, True))
    cond = compile_condition(parse_expression(WRITTEN), signals, 0.001,
                             {"models/snap.json": model})
    [det] = cond.detectors
    assert isinstance(det, ModelSnapDetector)
    series = np.zeros((2, 400))
    rng = np.random.default_rng(3)
    series[0] = 20.0 + rng.normal(0, 0.05, 400)
    series[1] = 0.1 + rng.normal(0, 0.002, 400)
    # A snap shaped like the model's mean at tick 300: mu is the offset-free window.
    lay = model.layout
    step = round(lay.spacing_s / 0.001)
    for k in range(2):
        for j in range(lay.samples):
            series[k, 300 - (lay.snap_index - j) * step] += model.mu[k * lay.samples + j]
    tick = {"i": 0}
    by_hand = ModelSnapDetector([lambda k=k: float(series[k, tick["i"]]) for k in range(2)],
                                model.mu, model.sigma_inverse(), lay.weights(), lay.samples,
                                step, model.c ** 2)
    fired_cond, fired_hand = [], []
    for i in range(400):
        tick["i"] = i
        signals.f_y[:] = series[:, i]
        det.update()
        by_hand.update()
        assert det.d2 == by_hand.d2 or (np.isinf(det.d2) and np.isinf(by_hand.d2))
        fired_cond.append(cond.fn())
        fired_hand.append(by_hand.fired())
    assert fired_cond == fired_hand
    assert any(fired_cond), "the injected mean snap is detected"
    first = fired_cond.index(True)
    assert 300 <= first <= 300 + (lay.samples - 1 - lay.snap_index) * step + 2
