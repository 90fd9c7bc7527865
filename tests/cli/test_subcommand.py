"""The options several commands share (snapfit.subcommand): the argparse types refuse what
they must with one message, and --param / --misclassify / --no-replan read as run and sweep
expect them."""

from __future__ import annotations

import argparse

import pytest

from snapfit.subcommand import misclassify_option, param_option, parse_count, parse_seed


@pytest.mark.parametrize(("parse", "text", "message"), [
    (parse_seed, "-1", "a seed is a whole number >= 0, not '-1'"),
    (parse_seed, "1.5", "a seed is a whole number >= 0, not '1.5'"),
    (parse_count, "0", "a count is a whole number >= 1, not '0'"),
    (parse_count, "many", "a count is a whole number >= 1, not 'many'"),
])
def test_whole_numbers_out_of_range_or_not_whole_are_refused(parse, text, message) -> None:  # type: ignore[no-untyped-def]
    with pytest.raises(argparse.ArgumentTypeError, match=message):
        parse(text)


def test_whole_numbers_in_range_are_read() -> None:
    assert (parse_seed("0"), parse_seed("42"), parse_count("1")) == (0, 42, 1)


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(exit_on_error=False)
    param_option(p)
    misclassify_option(p, "the run's seed")
    return p


def test_param_repeats_and_misclassify_and_replan_have_their_defaults() -> None:
    args = _parser().parse_args(["--param", "a=1 N", "--param", "b=2 mm"])
    assert args.param == ["a=1 N", "b=2 mm"]
    assert (args.misclassify, args.replan) == (0.0, True)
    args = _parser().parse_args(["--misclassify", "0.25", "--no-replan"])
    assert (args.misclassify, args.replan, args.param) == (0.25, False, [])


@pytest.mark.parametrize("text", ["1.5", "-0.1", "nan", "often"])
def test_a_misclassify_probability_outside_0_to_1_is_refused(text: str) -> None:
    with pytest.raises(argparse.ArgumentError, match="a probability from 0 to 1"):
        _parser().parse_args(["--misclassify", text])
