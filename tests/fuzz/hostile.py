"""Grammar-aware hostile task files (hypothesis), and the property they are held to.

Where ``tests.fuzz.mutate`` breaks the text character by character, this generator keeps
the file well formed and makes its *values* hostile. It starts from the shipped e-stop task
in either syntax and applies one to three edits:

- ``number``: a quantity's number becomes an extreme or odd one (``1e999``, ``1e-320``,
  ``0``, 300 digits, ``1.0e+999``, which YAML reads as infinity when unquoted);
- ``nest``: a condition gets 1 to 5,000 ``not``s, parentheses or unary minus signs;
- ``rename``: a state gets a long, non-ASCII, keyword-like or YAML-special name;
- ``repeat_until``: a transition repeated up to 1,000 times (a valid, huge state);
- ``repeat_state``: a state copied up to 200 times under new names;
- ``describe``: a description of up to 100,000 characters, non-ASCII.

The property (issue 11): ``assembly-run check`` exits 0 or 2 and never raises anything but
a SnapfitError; every error it reports has a position. For an accepted file ``run`` (here:
the same compile and episode as ``assembly-run run``, bounded to a short simulated time by
``RunOptions.max_episode_s``) ends as success, failure or a named safety stop, or with a
SnapfitError; never another exception. Exit codes are 0, 1, 2 (3, internal failure, is a
broken property here, as it means an exception that is not a SnapfitError).
"""

from __future__ import annotations

import contextlib
import io
import re
import tempfile
import time
import traceback
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

from hypothesis import strategies as st

import dsl
from dsl.errors import SnapfitError, TaskFileError
from runtime.run_options import RunOptions
from runtime.run_result import Status
from tests.paths import beside_task_models

ROOT = Path(__file__).resolve().parents[2]
BASES = {syntax: (ROOT / "tasks" / f"estop_button.{syntax}").read_text(encoding="utf-8")
         for syntax in ("task", "yaml")}
STATES = ("approach", "fast_z_search", "slow_z_search", "y_search", "y_contact", "x_search",
          "rotate_theta", "rotate_psi", "push", "seat", "lift", "reseat")

# A number followed by a unit (or the scene's slot): the quantities of both syntaxes.
_NUMBER = re.compile(r"(?<![\w.])(\d+(?:\.\d+)?)(?= ?(?:mm|m|N|deg|s|ms|/s|\))|(?<=slot=)\d)")
# A condition: `until COND -> T`, `fail_if COND` (.task) or a quoted YAML list item.
_COND = {"task": re.compile(r"(?m)^(\s+(?:until|fail_if) )(.+?)((?: -> \w+)?)(\s*(?:#.*)?)$"),
         "yaml": re.compile(r'(?m)^(\s+- ")([^"]+?)((?: -> \w+)?)(")')}
_HOSTILE_NUMBERS = ["1e999", "1e400", "1e308", "1.7976931348623157e308", "1e-320", "1e-9", "0",
                    "0.0", "9" * 300, "0." + "0" * 300 + "1", "1.0e+999", "1e5000", "3"]
_NAMES = st.one_of(
    st.integers(1, 300).map(lambda n: "s" * n),
    st.sampled_from(["é", "état", "状態", "ñame", "x\u0301", "🙂", "a-b", "1st", "_", "and",
                     "not", "until", "state", "null", "yes", "true", "~", "NaN", "inf",
                     "done", "failed", "Fz", "time_in_state"]),
)


@dataclass(frozen=True)
class Edit:
    """One hostile edit, applied to either syntax: a kind, an index and a value."""

    kind: str
    index: int
    value: str | int

    def apply(self, text: str, syntax: str) -> str:
        return _APPLY[self.kind](text, syntax, self.index, self.value)


def _number(text: str, syntax: str, index: int, value: str | int) -> str:
    spots = list(_NUMBER.finditer(text))
    m = spots[index % len(spots)]
    return text[:m.start(1)] + str(value) + text[m.end(1):]


def _nest(text: str, syntax: str, index: int, value: str | int) -> str:
    kind, depth = str(value).split(":")
    n = int(depth)
    spots = list(_COND[syntax].finditer(text))
    m = spots[index % len(spots)]
    cond = m.group(2)
    if kind == "not":
        cond = "not " * n + cond
    elif kind == "paren":
        cond = "(" * n + cond + ")" * n
    else:  # unary minus on the condition's first number
        cond = re.sub(r"(?<![\w.])(\d)", lambda d: "-" * n + d.group(1), cond, count=1)
    return text[:m.start(2)] + cond + text[m.end(2):]


def _rename(text: str, syntax: str, index: int, value: str | int) -> str:
    old = STATES[index % len(STATES)]
    return re.sub(rf"(?<![\w-]){old}(?![\w-])", lambda _: str(value), text)


def _repeat_until(text: str, syntax: str, index: int, value: str | int) -> str:
    spots = [m for m in _COND[syntax].finditer(text) if m.group(3)]
    m = spots[index % len(spots)]
    line_start = text.rfind("\n", 0, m.start()) + 1
    line_end = text.find("\n", m.end())
    line = text[line_start:line_end] + "\n"
    return text[:line_end + 1] + line * int(value) + text[line_end + 1:]


def _repeat_state(text: str, syntax: str, index: int, value: str | int) -> str:
    name = STATES[index % len(STATES)]
    if syntax == "task":
        m = re.search(rf"(?ms)^state {name} .*?(?=^\S|\Z)", text)
        block, new = (m.group(0) if m else ""), "state {}_r{} "
        head = f"state {name} "
    else:
        m = re.search(rf"(?ms)^  {name}:\n.*?(?=^  \S|\Z)", text)
        block, new, head = (m.group(0) if m else ""), "  {}_r{}:", f"  {name}:"
    copies = "".join(block.replace(head, new.format(name, i), 1) for i in range(int(value)))
    return text + ("\n" if syntax == "task" else "") + copies


def _describe(text: str, syntax: str, index: int, value: str | int) -> str:
    words = ["é", "状態", "🙂", "x", " ", "\\u00e9"][index % 6] * int(value)
    if syntax == "task":
        return text.replace('"Insert the switch into slot 3 and snap it home."',
                            '"' + words.replace("\\", "\\\\") + '"', 1)
    return text.replace("description: Insert the switch into slot 3 and snap it home.",
                        "description: '" + words + "'", 1)


_APPLY: dict[str, Callable[[str, str, int, str | int], str]] = {
    "number": _number, "nest": _nest, "rename": _rename, "repeat_until": _repeat_until,
    "repeat_state": _repeat_state, "describe": _describe}

_INDEX = st.integers(0, 200)
EDITS = st.one_of(
    st.builds(Edit, st.just("number"), _INDEX, st.sampled_from(_HOSTILE_NUMBERS)),
    st.builds(Edit, st.just("nest"), _INDEX,
              st.tuples(st.sampled_from(["not", "paren", "minus"]),
                        st.sampled_from([1, 2, 30, 31, 32, 33, 100, 5000]))
              .map(lambda t: f"{t[0]}:{t[1]}")),
    st.builds(Edit, st.just("rename"), _INDEX, _NAMES),
    st.builds(Edit, st.just("repeat_until"), _INDEX, st.sampled_from([1, 10, 200, 1000])),
    st.builds(Edit, st.just("repeat_state"), _INDEX, st.sampled_from([1, 5, 50, 200])),
    st.builds(Edit, st.just("describe"), _INDEX, st.sampled_from([1, 80, 5000, 100_000])),
)
HOSTILE_FILES = st.tuples(st.sampled_from(["task", "yaml"]),
                          st.lists(EDITS, min_size=1, max_size=3))


def hostile_text(syntax: str, edits: list[Edit]) -> str:
    """The shipped task in ``syntax`` with ``edits`` applied in order."""
    text = BASES[syntax]
    for e in edits:
        text = e.apply(text, syntax)
    return text


# --- the property ------------------------------------------------------------------------


@dataclass
class Outcome:
    """What check (and run, if it was run) did with one file."""

    check_code: int
    run_code: int | None = None
    run_status: str = ""
    failure: str = ""
    check_s: float = 0.0
    run_s: float = 0.0


def _cli_check(path: Path) -> tuple[int, str]:
    from snapfit.cli import main

    err = io.StringIO()
    with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(err):
        code = main(["check", str(path)])
    return code, err.getvalue()


def _run(path: Path, max_episode_s: float) -> tuple[int, str]:
    """``assembly-run run``'s path up to its verdict (no files written), bounded in
    simulated time; the exit code the CLI gives for it."""
    from snapfit.runner import compile_for_scene, run_episode

    task = dsl.load(path)
    try:
        report = run_episode(compile_for_scene(task), 0, RunOptions(max_episode_s=max_episode_s))
    except TaskFileError as e:
        if any(d.pos is None for d in e.diagnostics):
            raise AssertionError(f"run: an error without a position: {e}") from e
        return 2, "error"
    except SnapfitError:
        return 2, "error"
    r = report.result
    if r.status is Status.ABORTED and r.abort is None:
        raise AssertionError("run: aborted without a named safety stop")
    return (0 if r.success else 1), r.status.value


def check_and_run(syntax: str, edits: list[Edit], run: bool, max_episode_s: float = 0.3,
                  folder: Path | None = None) -> Outcome:
    """Hold one hostile file to the property; ``failure`` says how it broke it, if it did."""
    with tempfile.TemporaryDirectory(dir=folder) as tmp:
        path = beside_task_models(Path(tmp)) / f"hostile.{syntax}"
        path.write_text(hostile_text(syntax, edits), encoding="utf-8")
        out = Outcome(check_code=-1)
        start = time.perf_counter()
        try:
            out.check_code, err = _cli_check(path)
            if out.check_code not in (0, 2):
                out.failure = f"check exit code {out.check_code}"
            elif out.check_code == 2 and not err.startswith(str(path) + ":"):
                out.failure = f"check: an error without a position: {err[:300]}"
        except Exception:  # any escape is the finding itself
            out.failure = "check raised:\n" + traceback.format_exc(limit=-6)
        out.check_s = time.perf_counter() - start
        if out.failure or out.check_code != 0 or not run:
            return out
        start = time.perf_counter()
        try:
            out.run_code, out.run_status = _run(path, max_episode_s)
        except Exception:
            out.failure = "run raised:\n" + traceback.format_exc(limit=-6)
        out.run_s = time.perf_counter() - start
        return out


@dataclass
class Tally:
    """Counts of a campaign."""

    files: dict[str, int] = field(default_factory=lambda: {"task": 0, "yaml": 0})
    accepted: dict[str, int] = field(default_factory=lambda: {"task": 0, "yaml": 0})
    runs: dict[str, int] = field(default_factory=dict)
    failures: list[tuple[str, list[Edit], str]] = field(default_factory=list)
    slowest_s: float = 0.0
    slowest: str = ""
    check_s: float = 0.0
    run_s: float = 0.0

    def add(self, syntax: str, edits: list[Edit], out: Outcome) -> None:
        self.files[syntax] += 1
        self.accepted[syntax] += out.check_code == 0
        if out.run_code is not None:
            key = f"exit {out.run_code} ({out.run_status})"
            self.runs[key] = self.runs.get(key, 0) + 1
        if out.failure:
            self.failures.append((syntax, edits, out.failure))
        self.check_s += out.check_s
        self.run_s += out.run_s
        took = out.check_s + out.run_s
        if took > self.slowest_s:
            self.slowest_s = took
            self.slowest = (f"{syntax} {edits} (check {out.check_s:.2f} s, "
                            f"run {out.run_s:.2f} s)")

    def summary(self) -> str:
        rows = [f"{s}: {self.files[s]} files, {self.accepted[s]} accepted by check"
                for s in sorted(self.files)]
        rows.append("runs: " + (", ".join(f"{v} {k}" for k, v in sorted(self.runs.items()))
                                or "none"))
        rows.append(f"property failures: {len(self.failures)}")
        rows.append(f"time in check {self.check_s:.0f} s, in run {self.run_s:.0f} s")
        rows.append(f"slowest file: {self.slowest_s:.2f} s: {self.slowest}")
        return "\n".join(rows)
