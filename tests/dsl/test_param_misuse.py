"""dsl.param_misuse groups a parameter's wrong-dimension uses by the structured
:class:`~dsl.errors.WrongDims` a reader records where it raises the problem, not by the
message's wording: a rephrased message collapses the same, and a message that merely reads
like one (with no WrongDims) is left alone."""

from __future__ import annotations

import dsl
from dsl.errors import Diagnostic, SourcePos, TaskFileError, WrongDims
from dsl.param_misuse import collapsed
from tests.paths import TASKS

SHIPPED = (TASKS / "estop_button.task").read_text(encoding="utf-8")


def _errors(text: str) -> list[Diagnostic]:
    try:
        dsl.load_text(text, "t.task", "task")
    except TaskFileError as e:
        return e.diagnostics
    raise AssertionError("the task loaded")


def test_a_bare_parameter_of_the_wrong_dimension_is_recorded_as_structured_fields() -> None:
    """Each use of ``contact_gain`` (declared 1 mm/s, used as force gains) carries the
    parameter's name and its dimension; the uses after the first are dropped."""
    wrong = SHIPPED.replace("param contact_gain = 1 mm/s/N", "param contact_gain = 1 mm/s")
    uses = SHIPPED.count("gain contact_gain")
    assert uses > 1
    diags = _errors(wrong)
    assert [d.wrong_dims for d in diags] == [WrongDims("contact_gain", "a velocity [mm/s]")]
    assert f"its {uses - 1} other use(s)" in diags[0].hint


def _diag(line: int, message: str, wrong: WrongDims | None) -> Diagnostic:
    return Diagnostic(message, SourcePos("t.task", line, 1), wrong_dims=wrong)


def test_collapsing_reads_the_fields_not_the_message() -> None:
    params = dsl.load_text(SHIPPED, "t.task", "task").params
    wrong = WrongDims("contact_gain", "a velocity [mm/s]")
    diags = [_diag(30, "first use, any wording", wrong), _diag(40, "second use", wrong),
             _diag(50, "x must be a force gain, got a velocity [mm/s] ('contact_gain')", None)]
    out = collapsed(diags, params)
    assert [d.message for d in out] == ["first use, any wording", diags[2].message]
    assert "declared at line" in out[0].hint and out[1].hint == ""
