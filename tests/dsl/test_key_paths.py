"""dsl.key_paths: the one rule a message words a JSON key path by (a plain word after a
dot, any other key quoted in brackets, a list's index in brackets)."""

from __future__ import annotations

import pytest

from dsl.key_paths import key_path


@pytest.mark.parametrize(("path", "key", "words"), [
    ("params", "push_force", "params.push_force"),
    ("vary", "_z2", "vary._z2"),
    ("seeds", 0, "seeds[0]"),
    ("", "seeds", "seeds"),
    # Not a plain word: where the key ends must show, a dot must not read as a level.
    ("params", "a b", "params['a b']"),
    ("params", "a.b", "params['a.b']"),
    ("params", "2x", "params['2x']"),
    ("params", "", "params['']"),
    ("params", "vitesse_é", "params['vitesse_é']"),  # not a name a task file takes
    ("", "a b", "['a b']"),
    # A quote or a backslash is escaped (Python's repr wrote "it's" in double quotes).
    ("vary", "it's", "vary['it\\'s']"),
    ("vary", 'say "x"', "vary['say \"x\"']"),
    ("vary", "a\\b", "vary['a\\\\b']"),
    ("vary", "a\nb", "vary['a\\nb']"),  # a message stays on one line
])
def test_a_key_path_words_a_plain_word_after_a_dot_and_quotes_any_other_key(
        path: str, key: str | int, words: str) -> None:
    assert key_path(path, key) == words
