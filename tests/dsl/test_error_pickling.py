"""A task-file error crosses a process boundary whole (sweep workers raise them)."""

from __future__ import annotations

import pickle

import pytest

from dsl.errors import Diagnostic, SourcePos, TaskFileError
from dsl.params import OverrideFormError, ParamError


def test_task_file_error_pickles_with_its_diagnostics() -> None:
    d = Diagnostic("unknown state 'x'", SourcePos("t.task", 3, 7), key_path="initial",
                   hint="did you mean 'y'?")
    back = pickle.loads(pickle.dumps(TaskFileError([d])))
    assert isinstance(back, TaskFileError)
    assert back.diagnostics == [d]
    assert str(back) == str(TaskFileError([d]))


@pytest.mark.parametrize("error", [
    ParamError("contact", "2 mm", "'contact' is a force [N], got a length [mm]"),
    ParamError("contact", "2 q", "unknown unit 'q'", example="4 N"),
    ParamError("contakt", None, "unknown parameter 'contakt'"),
    OverrideFormError("3 N"),
])
def test_a_param_error_survives_pickling(error: ParamError) -> None:
    """A worker's error crosses the pool pickled, and ParamError's __init__ takes its
    fields, not the diagnostics TaskFileError is rebuilt from (a TypeError on unpickling
    without its own __reduce__)."""
    back = pickle.loads(pickle.dumps(error))
    assert type(back) is type(error)
    assert (back.name, back.given, back.reason, back.example) == (
        error.name, error.given, error.reason, error.example)
    assert back.diagnostics == error.diagnostics and str(back) == str(error)
