"""YAML task files -> :class:`dsl.model.Task`.

The file is composed with PyYAML's safe composer, so every key and value keeps its line
and column; nothing is constructed as arbitrary Python. Each section is read through one
key table below (``_TASK``, ``_ROBOT``, ...): a YAML key, the model field it fills, and
the function that reads its value. A new section is one more entry in ``_TASK``. The
``states`` section lives in :mod:`dsl.yaml.states`, ``frames`` and ``chains`` in
:mod:`dsl.yaml.chains`, shared value readers in :mod:`dsl.yaml.values`, the reading
machinery in :mod:`dsl.yaml.reader`.

A model node's ``pos`` is where its YAML value starts (see dsl.yaml.states for the two
exceptions).
"""

from __future__ import annotations

import re
from typing import Any

import yaml
from yaml.nodes import MappingNode, Node, ScalarNode, SequenceNode

from dsl import model as m
from dsl.errors import Diagnostic, SourcePos, TaskFileError
from dsl.expression_tree import Name
from dsl.fields import q_of
from dsl.limits import MAX_YAML_DEPTH
from dsl.params import ParamError, ParamTable
from dsl.presets import preset_problem
from dsl.robot_spec import Limits, RobotSpec
from dsl.scene_spec import Distribution, SceneSpec, SensorSpec
from dsl.source_map import SourceMap
from dsl.units import UnitError, dims_words
from dsl.yaml.chains import read_chain, read_frame
from dsl.yaml.elements import read_element, read_tree
from dsl.yaml.estimators import read_estimator
from dsl.yaml.reader import Key, Reader, Skip, join, kind_of
from dsl.yaml.states import read_state
from dsl.yaml.values import (
    expr_value,
    mapping_of,
    names_value,
    one_key,
    quantity_keys,
    section_value,
    text_value,
)


def _home(r: Reader, node: Node, path: str) -> tuple[float, ...]:
    angle = q_of(RobotSpec, "home_q_rad")
    return tuple(r.field_value(item, sub, angle).value_si
                 for _, item, sub in r.elements(node, path, "home"))


_IDENT = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")
_NULL_TAG = "tag:yaml.org,2002:null"
_BOOL_TAG = "tag:yaml.org,2002:bool"


# --- robot and scene ---------------------------------------------------------------------
# The keys of quantity fields come from the model (dsl.fields): quantity_keys(Limits).

_LIMITS = quantity_keys(Limits)


def _preset(model_name: str) -> Any:
    """A reader of a preset's name (dsl.presets), refusing an unknown one at the value."""
    def read(r: Reader, node: Node, path: str) -> str:
        name = r.text(node, path)
        why = preset_problem(model_name, name)
        if why is not None:
            raise r.fail(node, why, path)
        return name
    return read


_ROBOT = {
    "model": Key("model", text_value, required=False),
    "mjcf": Key("mjcf", text_value, required=False),
    "interface": Key("interface", _preset("RobotSpec"), required=False),
    "joints": Key("joints", names_value, required=False),
    "flange": Key("flange", text_value),
    "ft_sensor": Key("ft_sensor", text_value, required=False),
    **quantity_keys(RobotSpec),
    "home": Key("home_q_rad", _home, required=False),
    "limits": Key("limits", section_value(Limits, _LIMITS, "robot.limits")),
}

_SENSOR = {"preset": Key("preset", _preset("SensorSpec"), required=False),
           **quantity_keys(SensorSpec)}


def _params(r: Reader, node: Node, path: str) -> dict[str, Any]:
    return {k: r.plain(v, sub) for k, v, sub in r.items(node, path, "scene.params")}


def _distribution(r: Reader, node: Node, path: str, name: str) -> Distribution:
    params = q_of(Distribution, "params_si")
    if isinstance(node, ScalarNode):
        q = r.field_value(node, path, params)
        return r.build(Distribution, {"kind": "fixed", "params_si": (q.value_si,),
                                      "dims": q.dims}, node, path)
    if (isinstance(node, MappingNode) and len(node.value) == 1
            and isinstance(node.value[0][0], ScalarNode) and node.value[0][0].value == "fixed"):
        # The .task syntax's fixed(8 mm): in YAML a fixed value is the bare quantity.
        given = node.value[0][1]
        if isinstance(given, SequenceNode) and len(given.value) == 1:
            given = given.value[0]  # {fixed: [3 mm]}
        value = given.value if isinstance(given, ScalarNode) and given.value else "VALUE"
        raise r.fail(node.value[0][0], f"uncertainty '{name}': a fixed value is written as "
                     f"the bare quantity in YAML, '{name}: {value}' (the .task syntax writes "
                     f"'fixed({value})'); a range as {{uniform: [low, high]}} or {{normal: "
                     "[mean, std]}", join(path, "fixed"))
    kind, vnode = one_key(r, node, path, ["uniform", "normal"], f"uncertainty '{name}'")
    sub = join(path, kind)
    qs = [r.field_value(item, isub, params) for _, item, isub in r.elements(vnode, sub, kind)]
    if len(qs) != 2:
        shape = "[low, high]" if kind == "uniform" else "[mean, std]"
        raise r.fail(vnode, f"{kind} takes two quantities {shape}, got {len(qs)}", sub)
    if qs[0].dims != qs[1].dims:
        raise r.fail(vnode, f"the two values of {kind} must have one dimension; got "
                     f"{dims_words(qs[0].dims)} and {dims_words(qs[1].dims)}", sub)
    return r.build(Distribution, {"kind": kind, "params_si": tuple(q.value_si for q in qs),
                                  "dims": qs[0].dims}, node, path)


_SCENE = {
    "name": Key("name", text_value),
    "params": Key("params", _params, required=False),
    "uncertainties": Key("uncertainties", mapping_of(_distribution, "scene.uncertainties"),
                         required=False),
    "sensor": Key("sensor", section_value(SensorSpec, _SENSOR, "scene.sensor")),
}


# --- outputs -------------------------------------------------------------------------------

def _outputs(r: Reader, node: Node, path: str) -> dict[str, m.Output]:
    out: dict[str, m.Output] = {}
    failed = False
    for _, item, sub in r.elements(node, path, "outputs"):
        try:
            if isinstance(item, MappingNode):
                pairs = list(r.items(item, sub, "an output"))
                if len(pairs) != 1:
                    raise r.fail(item, "an output definition is one 'name: expression'", sub)
                name, vnode, vsub = pairs[0]
                expr, at = expr_value(r, vnode, vsub, "an output expression"), vnode
            else:
                name = r.text(item, sub, "an output")
                expr, at = Name(id=name, pos=r.pos(item)), item
            if name in out:
                raise r.fail(item, f"output '{name}' is declared twice", sub)
            r.source.values[join("outputs", name)] = r.pos(item)
            out[name] = r.build(m.Output, {"expr": expr}, at, sub)
            r.table.output_signals(name)  # a setpoint may read it (dsl.params.setpoint)
        except Skip:
            failed = True
    if failed:
        raise Skip(path)
    return out


def _final_kind(r: Reader, node: Node, path: str, name: str) -> str:
    kind = r.text(node, path)
    if kind not in ("success", "failure"):
        raise r.fail(node, f"final state '{name}' is 'success' or 'failure', got '{kind}'", path)
    return kind


_DEFAULTS = quantity_keys(m.Defaults)


def _read_params(r: Reader, node: Node, path: str) -> dict[str, m.Param] | None:
    """The ``params`` map, read before every other section (any quantity may use it);
    None when an entry is wrong (its diagnostic recorded)."""
    out: dict[str, m.Param] = {}
    failed = False
    try:
        for name, vnode, sub in r.items(node, path, "params"):
            try:
                if not _IDENT.match(name):
                    raise r.fail(r.source.keys.get(sub), f"a parameter name is a word "
                                 f"(letters, digits, '_'), got '{name}'", sub)
                if not isinstance(vnode, ScalarNode) or vnode.tag in (_NULL_TAG, _BOOL_TAG):
                    raise r.fail(vnode, f"parameter '{name}' must be a quantity such as "
                                 f"'25 N', got {kind_of(vnode)}", sub)
                out[name] = r.table.declare(name, str(vnode.value), r.pos(vnode),
                                            r.source.keys.get(sub))
            except UnitError as e:
                at = r.pos(vnode)
                r.fail(SourcePos(at.file, at.line, at.col + e.offset), e.message, sub, e.hint)
                failed = True
            except ParamError:  # a bad --param override: the run's, not the file's
                raise
            except TaskFileError as e:
                r.absorb(e, sub)
                failed = True
            except Skip:
                failed = True
    except Skip:
        return None
    return None if failed else out


def _params_value(r: Reader, node: Node, path: str) -> dict[str, m.Param]:
    if r.param_section is None:
        raise Skip(path)
    return r.param_section

# The top level: one entry per section of a task file.
_TASK = {
    "task": Key("task", text_value),
    "version": Key("version", lambda r, n, p: r.integer(n, p, "version"), required=False),
    "description": Key("description", text_value, required=False),
    "params": Key("params", _params_value, required=False),
    "robot": Key("robot", section_value(RobotSpec, _ROBOT, "robot")),
    "scene": Key("scene", section_value(SceneSpec, _SCENE, "scene")),
    "frames": Key("frames", mapping_of(read_frame, "frames")),
    "chains": Key("chains", mapping_of(read_chain, "chains")),
    "outputs": Key("outputs", _outputs),
    "defaults": Key("defaults", section_value(m.Defaults, _DEFAULTS, "defaults")),
    "initial": Key("initial", text_value),
    "final": Key("final", mapping_of(_final_kind, "final")),
    "elements": Key("elements", mapping_of(read_element, "elements"), required=False),
    "states": Key("states", mapping_of(read_state, "states")),
    "estimators": Key("estimators", mapping_of(read_estimator, "estimators"), required=False),
    "tree": Key("tree", read_tree, required=False),
}


# --- entry point ------------------------------------------------------------------------------

def _offset_pos(text: str, offset: int, filename: str) -> SourcePos:
    """Line and column of a character offset into ``text``."""
    before = text[:offset]
    line = before.count("\n") + 1
    return SourcePos(filename, line, offset - (before.rfind("\n") + 1) + 1)


def _yaml_error(e: yaml.YAMLError, filename: str, text: str) -> Diagnostic:
    if isinstance(e, yaml.reader.ReaderError):
        # Raised before any token, with a character offset instead of a mark.
        code = e.character if isinstance(e.character, int) else ord(e.character)
        return Diagnostic(f"a character YAML does not allow (code #x{code:04x})",
                          _offset_pos(text, e.position, filename),
                          hint="task files are plain UTF-8 text; remove the character")
    mark = getattr(e, "problem_mark", None)
    problem = str(getattr(e, "problem", None) or e)
    pos = SourcePos(filename, mark.line + 1, mark.column + 1) if mark is not None else None
    if "'\\t'" in problem:
        return Diagnostic("a tab character: YAML indents with spaces only", pos,
                          hint="replace the tab with spaces")
    context = getattr(e, "context", None)
    context_mark = getattr(e, "context_mark", None)
    lines = text.split("\n")
    quoted = _unclosed_quote(lines, mark.line if mark is not None else len(lines) - 1)
    if quoted is not None:
        # A quote left open swallows the lines after it: the error shows up further on.
        open_at, open_line = quoted
        return Diagnostic(f"line {open_at + 1} opens a quote it does not close, so YAML "
                          f"reads on past the end of the line",
                          SourcePos(filename, open_at + 1, open_line.rindex('"') + 1),
                          hint=f"close the quote on line {open_at + 1} (the error YAML "
                               f"gives is at line {pos.line if pos else '?'}: {problem})")
    if mark is not None and "expected <block end>" in problem and context_mark is not None:
        # PyYAML's words for a line that is indented less than its block but more than the
        # block's parent: name the two indentations instead, or the mapping's first key
        # when it alone is out of line with the keys after it.
        odd = _odd_first_key(lines, mark.line)
        if odd is not None:
            return _first_key_out_of_line(filename, lines, odd, mark.line)
        above = [ln for ln in text.split("\n")[context_mark.line:mark.line]
                 if ln.strip() and not ln.lstrip().startswith("#")]
        inner = len(above[-1]) - len(above[-1].lstrip(" ")) if above else context_mark.column
        ways = sorted({inner, context_mark.column})
        return Diagnostic(f"bad indentation: this line is indented by {mark.column} spaces, "
                          f"which matches no mapping above it; indent it by "
                          f"{' or '.join(str(w) for w in ways)}", pos,
                          hint="indent every key of a mapping by the same amount")
    if (problem == "could not find expected ':'" and context_mark is not None
            and context == "while scanning a simple key"):
        # The line with the key, not the next one where PyYAML gave up.
        key_at = SourcePos(filename, context_mark.line + 1, context_mark.column + 1)
        body = lines[context_mark.line].strip()
        if (glued := _GLUED_COLON_TEXT.search(body)) is not None:
            cut = glued.end()
            return Diagnostic("a ':' with no space after it: YAML reads the line as one "
                              f"word, not a key and its value; write '{body[:cut]} "
                              f"{body[cut:]}'", key_at)
        key, _, rest = body.partition(" ")
        return Diagnostic(f"this line is neither a key with a value nor a list item: a ':' "
                          f"is missing after '{key}'; write '{key}: {rest}'", key_at)
    if "mapping values are not allowed here" in problem and mark is not None:
        deeper = _deeper_than_the_key_above(lines, mark.line)
        if deeper is not None:
            key_above, width, above_width = deeper
            odd = _odd_first_key(lines, mark.line)
            if odd is not None:
                return _first_key_out_of_line(filename, lines, odd, mark.line)
            return Diagnostic(
                f"bad indentation: this line is indented by {width} spaces, deeper than "
                f"the key on line {key_above + 1} ({above_width}), so YAML reads it as more of "
                f"that key's value", SourcePos(filename, mark.line + 1, width + 1),
                hint=f"indent it by {above_width}, as the key above")
    hint = ""
    if context and context_mark is not None:
        hint = f"{context} at line {context_mark.line + 1}"
    return Diagnostic(f"invalid YAML: {problem}", pos, hint=hint)


_GLUED_COLON_TEXT = re.compile(r"^[\w-]+:(?=[^\s:])")
"""A key glued to its value (``timeout:4 s``)."""


def _indent(line: str) -> int:
    return len(line) - len(line.lstrip(" "))


def _unclosed_quote(lines: list[str], upto: int) -> tuple[int, str] | None:
    """The nearest line at or above ``upto`` (0-based, 8 lines at most) whose value opens a
    double quote it does not close, and the line; None if none."""
    for i in range(upto, max(upto - 8, -1), -1):
        line = lines[i] if i < len(lines) else ""
        if _OPEN_QUOTE.match(line):
            return i, line
    return None


_OPEN_QUOTE = re.compile(r'^\s*(- |[\w-]+: )"[^"]*$')
"""A value (a list item's or a key's) that opens a double quote and never closes it."""


def _deeper_than_the_key_above(lines: list[str], at: int) -> tuple[int, int, int] | None:
    """(line above, this line's indentation, that line's) when line ``at`` (0-based) is a
    key indented deeper than the ``key: value`` line above it; None otherwise."""
    above = next((i for i in range(at - 1, -1, -1)
                  if lines[i].strip() and not lines[i].lstrip().startswith("#")), None)
    if above is None or not _KEY_WITH_VALUE.match(lines[above]):
        return None
    width, above_width = _indent(lines[at]), _indent(lines[above])
    return (above, width, above_width) if width > above_width else None


def _first_key_out_of_line(filename: str, lines: list[str], key: int, at: int) -> Diagnostic:
    """The error at a mapping's first key (line ``key``, 0-based) indented otherwise than
    the keys after it, from line ``at`` on: it is the one to move."""
    width, first = _indent(lines[at]), _indent(lines[key])
    return Diagnostic(f"bad indentation: this key is indented by {first} spaces, the keys "
                      f"after it (from line {at + 1}) by {width}, so YAML cannot read them "
                      f"as one mapping", SourcePos(filename, key + 1, first + 1),
                      hint=f"indent it by {width}, as the keys after it (every key of a "
                           "mapping by the same amount)")


def _odd_first_key(lines: list[str], at: int) -> int | None:
    """The line (0-based) of the first key of the mapping line ``at`` is in, when that key
    alone is indented otherwise than its siblings (line ``at`` and at least one more, none
    at the first key's indentation), so it is the one to move; else None (line ``at`` is,
    or the two readings are as likely: then the caller's message blames line ``at``).

    The first key is found back from line ``at``: the nearest line indented less than it
    (a first key indented less), or the line after the nearest line indented less than
    both (the parent: a first key indented deeper); lines between belong to that key (its
    value, indented deeper still)."""
    def meant(i: int) -> bool:
        return bool(lines[i].strip()) and not lines[i].lstrip().startswith("#")

    width = _indent(lines[at])
    before = [i for i in range(at - 1, -1, -1) if meant(i)]
    less = next((i for i in before if _indent(lines[i]) < width), None)
    if less is None:
        return None
    parent = next((i for i in before if i < less and meant(i)), None)
    if parent is None or _indent(lines[parent]) < _indent(lines[less]):
        key = less  # the first key, indented less than line `at`
    else:
        key = next((i for i in range(less + 1, at) if meant(i)), at)  # the parent's first
        if key == at or _indent(lines[key]) <= width:
            return None
    first = _indent(lines[key])
    if not _KEY_LINE.match(lines[key]):
        return None
    inner = [i for i in range(key + 1, at) if meant(i)]
    if any(_indent(lines[i]) <= max(first, width) for i in inner):
        return None  # another line of the mapping between: not its first key alone
    end = min(first, width)
    at_width = at_first = 0
    for i in range(at, len(lines)):
        if not meant(i):
            continue
        indent = _indent(lines[i])
        if indent < end:
            break  # the mapping has ended
        at_width += indent == width
        at_first += indent == first
    return key if at_width >= 2 and at_first == 0 else None


_KEY_LINE = re.compile(r"^\s*[\w-]+:(\s|$)")

_KEY_WITH_VALUE = re.compile(r"^\s*[\w-]+:\s+[^\s#]")


class _DepthLimitedLoader(yaml.SafeLoader):
    """PyYAML's safe loader, refusing mappings and lists nested deeper than MAX_YAML_DEPTH.

    PyYAML's composer recurses once per nesting level, so 5,000 nested '[' would exhaust
    the stack. The depth is counted on the way in, before the composer descends further,
    and too deep is a YAML error at the collection that goes one level too far.
    """

    _depth = 0

    def compose_node(self, parent: Node | None, index: Node | int | None) -> Node:
        event = self.peek_event()
        nested = isinstance(event, yaml.CollectionStartEvent)
        if nested:
            if self._depth >= MAX_YAML_DEPTH:
                raise yaml.composer.ComposerError(
                    None, None, f"the mappings and lists nest deeper than {MAX_YAML_DEPTH} "
                    "levels here, the limit (MAX_YAML_DEPTH)", event.start_mark)
            self._depth += 1
        try:
            node: Node = super().compose_node(parent, index)
        finally:
            if nested:
                self._depth -= 1
        return node


def _nests_within_limit(text: str) -> bool:
    """Whether no mapping or list of ``text`` nests deeper than MAX_YAML_DEPTH (libyaml's
    event parser is iterative; its composer is not)."""
    depth = 0
    for event in yaml.parse(text, Loader=yaml.CSafeLoader):
        if isinstance(event, yaml.CollectionStartEvent):
            depth += 1
            if depth > MAX_YAML_DEPTH:
                return False
        elif isinstance(event, yaml.CollectionEndEvent):
            depth -= 1
    return True


def compose(text: str) -> Node | None:
    """The YAML node tree of ``text``, every node with its line and column.

    libyaml (PyYAML's C extension) composes ten times faster than PyYAML's Python code, and
    is used when present. Any text it refuses, or that nests too deep, is composed again by
    the Python loader, whose messages and positions are the ones the error tests pin; so is
    any text with a tab.
    """
    # libyaml accepts some tabs PyYAML's scanner refuses (found by the mutation test): a
    # text with a tab goes to the Python loader, whose tab message the error tests pin.
    if yaml.__with_libyaml__ and "\t" not in text:
        try:
            if _nests_within_limit(text):
                node: Node | None = yaml.compose(text, Loader=yaml.CSafeLoader)
                return node
        except yaml.YAMLError:
            pass
    return yaml.compose(text, Loader=_DepthLimitedLoader)


def parse_yaml(text: str, filename: str, table: ParamTable | None = None
               ) -> tuple[m.Task, Reader]:
    """Build the Task of a YAML text. Raises TaskFileError with every problem found.

    ``table`` may carry parameter overrides for this run (``dsl.params``). Returns the
    reader too: its source map, kept quantities and parameter table feed the checks.
    """
    try:
        root = compose(text)
    except yaml.YAMLError as e:
        raise TaskFileError([_yaml_error(e, filename, text)]) from e
    if root is None:
        raise TaskFileError([Diagnostic("the file is empty; a task file starts with "
                                        "'task: <name>'", SourcePos(filename, 1, 1))])
    r = Reader(filename, table)
    if isinstance(root, MappingNode):
        for knode, vnode in root.value:
            if isinstance(knode, ScalarNode) and knode.value == "params":
                r.param_section = _read_params(r, vnode, "params")
    try:
        task: m.Task = r.section(root, "", "the task file", m.Task, _TASK, table_order=True)
    except Skip:
        raise TaskFileError(r.diags) from None
    if r.diags:
        raise TaskFileError(r.diags)
    return task, r


__all__ = ["SourceMap", "parse_yaml"]
