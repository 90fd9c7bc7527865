"""The parts of a task that are plain values: robot, scene, uncertainties, gains, transforms.

Each function returns the frozen ``dsl.model`` node itself, with the caller's line as its
``pos``; quantities are checked for their dimension and range and turned into SI on the way
in. The keyword names are the keys of the task files (``limits(force=...)`` is
``limits force ...``), and their dimensions and ranges come from the model fields
(``dsl.fields``): :func:`quantities` maps one to the other.
"""

from __future__ import annotations

from typing import Any, Literal, TypeVar

from pydantic import ValidationError

from dsl import model as m
from dsl.builder.caller import caller_pos, diagnostic
from dsl.builder.quantities import DimensionError, Quantity, as_quantity, si_of
from dsl.chains import AxisCoord, Fixed, RotateZYX, Translate
from dsl.errors import TaskFileError, validation_words
from dsl.fields import keyed, q_of, renamed_key, required
from dsl.name_suggestions import closest
from dsl.node import Node
from dsl.robot_spec import Limits, RobotSpec
from dsl.robots import UR5E_FLANGE_SITE, UR5E_FT_SITE, UR5E_JOINT_NAMES
from dsl.scene_spec import Distribution, SceneSpec, SensorSpec
from dsl.units import dims_words

NodeT = TypeVar("NodeT", bound=Node)


def make(cls: type[NodeT], what: str, **fields: Any) -> NodeT:
    """``cls(**fields)`` at the caller's line; a validation error becomes a TaskFileError."""
    pos = caller_pos()
    try:
        return cls(pos=pos, **fields)
    except ValidationError as e:
        # A model validator's error has no location and pydantic's "Value error, " lead.
        problems = "; ".join(dict.fromkeys(_problem(err) for err in e.errors()))
        raise TaskFileError([diagnostic(f"{what}: {problems}", pos)]) from None


def _problem(err: Any) -> str:
    """One pydantic error as ``loc: message`` (the message alone when it has no loc)."""
    msg = validation_words(err)
    loc = ".".join(str(p) for p in err["loc"])
    return f"{loc}: {msg}" if loc else msg


def quantities(model: type[Node], **given: object) -> dict[str, float]:
    """Keyword arguments named by the keys of ``model``'s quantity fields -> its SI fields;
    None (an optional argument not given) is left out, so the model's default holds.

    The keywords are not listed in the signatures of :func:`limits`, :func:`ft_sensor` and
    :func:`gains`: a field added to the model is a keyword of its builder at once. A wrong
    or missing keyword is a TypeError naming the valid ones, as Python gives for a
    signature."""
    table = keyed(model)
    fn = _BUILDERS[model]
    for key in given:
        if key not in table:
            new = renamed_key(model, key)
            close = new or closest(key, list(table))
            guess = f" (did you mean '{close}'?)" if close else ""
            raise TypeError(f"{fn}() got an unexpected keyword argument '{key}'{guess}; its "
                            f"keywords are {', '.join(table)}")
    missing = [k for k, (f, _) in table.items() if required(model, f) and given.get(k) is None]
    if missing:
        raise TypeError(f"{fn}() is missing the keyword argument{'s' * (len(missing) > 1)} "
                        f"{', '.join(missing)}")
    return {table[key][0]: si_of(value, table[key][1])
            for key, value in given.items() if value is not None}


_BUILDERS: dict[type[Node], str] = {Limits: "limits", RobotSpec: "ur5e",
                                    SensorSpec: "ft_sensor", m.Defaults: "gains"}


# --- robot -----------------------------------------------------------------------------------


def limits(**keys: Quantity) -> Limits:
    """The safety limits: the run stops the robot when a measured value passes one.

    The keys of the ``limits`` line: ``force``, ``torque``, ``joint_speed`` (all required),
    ``raw_force``, ``raw_torque`` (the unfiltered wrench's; not given: ``force``, ``torque``).
    """
    return make(Limits, "robot limits", **quantities(Limits, **keys))


def ur5e(*, limits: Limits | None = None, **keys: Quantity) -> RobotSpec:
    """The built-in UR5e-class arm, its flange and wrist F/T sensor sites, with ``limits``
    (required) and the robot's quantities: ``period`` (the control period, required)."""
    if limits is None:  # not Python's own error: that one names no near keyword
        near = closest("limits", list(keys))
        guess = f" (got '{near}': did you mean 'limits'?)" if near else ""
        raise TypeError(f"ur5e() is missing the keyword argument limits{guess}")
    return make(RobotSpec, "robot", model="ur5e", joints=UR5E_JOINT_NAMES,
                flange=UR5E_FLANGE_SITE, ft_sensor=UR5E_FT_SITE, limits=limits,
                **quantities(RobotSpec, **keys))


# --- scene -----------------------------------------------------------------------------------


def ft_sensor(**keys: Quantity | None) -> SensorSpec:
    """The wrist force/torque sensor, by the keys of the ``sensor`` line: ``filter`` (the
    moving-average window, required), ``force_noise`` / ``torque_noise`` (std, 0 unless
    given), ``force_range`` / ``torque_range`` (where each axis saturates; not declared
    unless given), ``force_drift`` / ``torque_drift`` (bias random walk, 0 unless given),
    ``sample_period`` (1 ms unless given), ``latency`` (0 unless given). A datasheet
    ``preset`` is a key of the task files only."""
    return make(SensorSpec, "sensor", **quantities(SensorSpec, **keys))


def _distribution(kind: Literal["uniform", "normal", "fixed"], *values: Quantity
                  ) -> Distribution:
    qs = [as_quantity(v, f"a parameter of {kind}()") for v in values]
    for q in qs:
        si_of(q, q_of(Distribution, "params_si"))
    for q in qs[1:]:
        if q.dims != qs[0].dims:
            raise DimensionError(f"the parameters of {kind}() mix {dims_words(qs[0].dims)} and "
                                 f"{dims_words(q.dims)}: {', '.join(map(str, qs))}")
    return make(Distribution, f"{kind}()", kind=kind,
                params_si=tuple(q.value_si for q in qs), dims=qs[0].dims)


def uniform(lo: Quantity, hi: Quantity) -> Distribution:
    """An uncertainty drawn uniformly from ``[lo, hi]`` per episode."""
    return _distribution("uniform", lo, hi)


def normal(mean: Quantity, std: Quantity) -> Distribution:
    """An uncertainty drawn from a normal distribution per episode."""
    return _distribution("normal", mean, std)


def constant(value: Quantity) -> Distribution:
    """An uncertainty pinned to one value (the task language's ``fixed``)."""
    return _distribution("fixed", value)


def scene(name: str, *, sensor: SensorSpec,
          **entries: int | float | str | Quantity | Distribution) -> SceneSpec:
    """A built-in scene: keyword distributions are its uncertainties, other keywords its
    parameters (``slot=3``); quantities are given in SI."""
    params: dict[str, int | float | str] = {}
    uncertainties: dict[str, Distribution] = {}
    for key, value in entries.items():
        if isinstance(value, Distribution):
            uncertainties[key] = value
        elif isinstance(value, Quantity):
            params[key] = value.value_si
        elif isinstance(value, bool) or not isinstance(value, int | float | str):
            raise TypeError(f"{name}() takes {key}= as a number, a quantity, a name or a "
                            f"distribution, got {value!r}")
        else:
            params[key] = value
    return make(SceneSpec, f"scene '{name}'", name=name, params=params,
                uncertainties=uncertainties, sensor=sensor)


def estop_box(*, sensor: SensorSpec,
              **entries: int | float | str | Quantity | Distribution) -> SceneSpec:
    """The built-in e-stop button box scene (``slot=``, uncertainties ``box_x`` ... ``z_u``)."""
    return scene("estop_box", sensor=sensor, **entries)


# --- gains -----------------------------------------------------------------------------------


def gains(**keys: Quantity | float | None) -> m.Defaults:
    """The one table of gains used where a constraint names none (the files' ``defaults``).

    ``position_gain`` [1/s] (``8 / s``), ``force_gain`` [m/s/N] (``0.5 * mm_s / N``),
    ``torque_gain`` [rad/s/(N m)] (``20 * deg_s / Nm``), all required; ``damping`` of the
    least squares, a plain number (model default).
    """
    return make(m.Defaults, "gains", **quantities(m.Defaults, **keys))


# --- transforms ------------------------------------------------------------------------------


def _axis(axis: str, coord: str) -> AxisCoord:
    if not isinstance(coord, str):
        raise TypeError(f"translate({axis}=...) takes a coordinate name such as '{axis}', "
                        f"got {coord!r}")
    sign: Literal[1, -1] = -1 if coord.startswith("-") else 1
    return make(AxisCoord, f"translate({axis}=...)", axis=axis, coord=coord.lstrip("-"),
                sign=sign)


def translate(uncertain: bool = False, **axes: str) -> Translate:
    """Translation along axes of the current frame, one coordinate each: ``translate(z="z")``.

    A leading ``-`` moves against the axis (``z="-z_u"``). ``uncertain=True`` makes the
    coordinates uncertainty coordinates (not controlled; estimated or sampled).
    """
    return make(Translate, "translate()",
                axes=tuple(_axis(axis, coord) for axis, coord in axes.items()),
                uncertain=uncertain)


def rotate_zyx(phi: str, theta: str, psi: str, *, uncertain: bool = False) -> RotateZYX:
    """ZYX Euler rotation ``Rz(phi) Ry(theta) Rx(psi)`` with the three coordinate names."""
    return make(RotateZYX, "rotate_zyx()", coords=(phi, theta, psi), uncertain=uncertain)


def fixed(*, xyz: tuple[Quantity, Quantity, Quantity] | None = None,
          rpy: tuple[Quantity, Quantity, Quantity] | None = None) -> Fixed:
    """A constant transform: translation ``xyz`` (lengths), then rotation ``rpy`` (angles)."""
    fields: dict[str, tuple[float, ...]] = {}
    for field, values in (("xyz_m", xyz), ("rpy_rad", rpy)):
        if values is not None:
            fields[field] = tuple(si_of(v, q_of(Fixed, field)) for v in values)
    return make(Fixed, "fixed()", **fields)
