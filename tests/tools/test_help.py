"""Every new command answers --help (exit 0), and fmt's help says YAML comments are lost."""

from __future__ import annotations

import re

import pytest

from snapfit.cli import build_parser


@pytest.mark.parametrize("command", ["fmt", "schema", "explain", "check"])
def test_help_on_every_new_command(command: str, capsys: pytest.CaptureFixture[str]) -> None:
    """--help exits 0 and prints a usage line."""
    with pytest.raises(SystemExit) as e:
        build_parser().parse_args([command, "--help"])
    assert e.value.code == 0
    assert capsys.readouterr().out.startswith(f"usage: assembly-run {command}")


def test_fmt_help_says_yaml_comments_are_not_kept(capsys: pytest.CaptureFixture[str]) -> None:
    """The one loss of fmt --to yaml is said where the user looks."""
    with pytest.raises(SystemExit):
        build_parser().parse_args(["fmt", "--help"])
    assert "comments are NOT kept" in " ".join(capsys.readouterr().out.split())


def test_check_help_lists_strict(capsys: pytest.CaptureFixture[str]) -> None:
    """check --help documents --strict."""
    with pytest.raises(SystemExit):
        build_parser().parse_args(["check", "--help"])
    assert "--strict" in capsys.readouterr().out



@pytest.mark.parametrize(("command", "seeded_by"), [
    ("sweep", "seeded by each run's own seed, --first-seed onwards"),
    ("run", "seeded by the run's seed: --seed, or the snapshot's with --from"),
])
def test_misclassify_help_names_what_seeds_it_in_that_command(
        command: str, seeded_by: str, capsys: pytest.CaptureFixture[str]) -> None:
    """sweep --help said --misclassify is "seeded by --seed", an option sweep does not
    have: each command names the seed it has, and every option it names is its own."""
    with pytest.raises(SystemExit):
        build_parser().parse_args([command, "--help"])
    text = " ".join(capsys.readouterr().out.split())
    assert seeded_by in text
    usage = text.split(" positional arguments:", 1)[0]
    for flag in re.findall(r"--[a-z-]+", seeded_by):  # '[--seed' is also '[--seeds N]'
        assert re.search(rf"\[{flag}[ \]]", usage), flag
