"""Fuzzing the robot loader (TOML text, bytes, dicts, the numpy constructor) and the command
line's arguments with generated inputs.

Properties: bad input raises only the typed :class:`cablestatics.InputError` family (API) or
exits with 2 and one line ``error: ...`` naming the option (CLI), never another exception; a
valid input is accepted, round-trips through ``to_dict``/``from_dict`` and keeps every value the
user gave (no clamping, reordering or normalising). The rules are re-stated here independently
of the loader (:func:`_problem`), so that accepting an invalid robot fails as surely as
rejecting a valid one.

``CABLESTATICS_FUZZ_SCALE`` (default 1) multiplies the number of generated cases, e.g.
``CABLESTATICS_FUZZ_SCALE=20 pytest tests/test_fuzz_input.py`` for a longer run.
"""

from __future__ import annotations

import math
import numbers
import os
import tempfile
import tomllib
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from click.testing import CliRunner
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

import cablestatics as cs
import cablestatics.cli
import cablestatics.cli.solve
from cablestatics._shared.options import seed as _seed
from cablestatics._shared.options import threads as _threads
from cablestatics.io import GRAVITY_UNIT_TOL
from cablestatics.robot import robot_with_lengths
from cablestatics.solve import _method_for

SCALE = float(os.environ.get("CABLESTATICS_FUZZ_SCALE", "1"))


def fuzz(count: int) -> Callable[[Any], Any]:
    """Hypothesis settings for ``count`` cases (times CABLESTATICS_FUZZ_SCALE)."""
    return settings(
        max_examples=max(1, round(count * SCALE)),
        deadline=None,
        database=None,
        suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much],
    )


# --------------------------------------------------------------------------- the rules


def _is_number(value: Any) -> bool:
    return isinstance(value, numbers.Real) and not isinstance(value, bool)


def _as_float(value: Any) -> float | None:
    try:
        return float(value)
    except OverflowError:
        return None


def _vector_problem(value: Any) -> str | None:
    if not isinstance(value, list) or len(value) != 3:
        return "not 3 numbers"
    if not all(_is_number(v) for v in value):
        return "not numbers"
    floats = [_as_float(v) for v in value]
    if any(f is None for f in floats):
        return "too large"
    if not all(math.isfinite(f) for f in floats):
        return "not finite"
    return None


#: The supported range: coordinates and lengths at most MAX in magnitude; lengths, the weight and
#: the size of a robot (unless it has none at all) at least MIN.
MAX_MAGNITUDE = 1e20
MIN_MAGNITUDE = 1e-20


def _in_range(value: float) -> bool:
    return MIN_MAGNITUDE <= value <= MAX_MAGNITUDE


def _size(data: dict[str, Any]) -> float:
    """The robot's size: the largest of the anchors' distance to their centroid, the attach
    points' distance to the centre of mass and the cable lengths."""
    cables = data["cable"]
    anchors = [[float(v) for v in c["anchor"]] for c in cables]
    centroid = [sum(a[k] for a in anchors) / len(anchors) for k in range(3)]
    com = [float(v) for v in data.get("center_of_mass", [0, 0, 0])]
    base = max(math.hypot(*(a[k] - centroid[k] for k in range(3))) for a in anchors)
    platform = max(math.hypot(*(float(c["attach"][k]) - com[k] for k in range(3))) for c in cables)
    lengths = max((float(c["length"]) for c in cables if "length" in c), default=0.0)
    return max(base, platform, lengths)


def _problem(data: Any) -> str | None:
    """Why ``data`` (a parsed robot file) is not a valid robot, or None: the documented rules
    of a robot file, written out independently of the loader."""
    if not isinstance(data, dict):
        return "not a table"
    if set(data) - {
        "name",
        "description",
        "source",
        "gravity",
        "weight",
        "center_of_mass",
        "cable",
    }:
        return "unknown key"
    for key in ("name", "description", "source"):
        if key in data and not isinstance(data[key], str):
            return f"{key} not a string"
    if "\n" in data.get("description", "") or "\r" in data.get("description", ""):
        return "description of two lines"
    for key in ("gravity", "center_of_mass"):
        if key in data and _vector_problem(data[key]):
            return key
    if any(abs(float(v)) > MAX_MAGNITUDE for v in data.get("center_of_mass", [])):
        return "center_of_mass out of range"
    norm = math.hypot(*(float(v) for v in data.get("gravity", [0, 0, -1])))
    if norm == 0 or not math.isfinite(norm) or abs(norm - 1) > GRAVITY_UNIT_TOL:
        return "gravity not a unit vector"
    cables = data.get("cable")
    if not isinstance(cables, list) or not cables:
        return "no cables"
    seen_names, seen_points, has_length = set(), set(), set()
    for i, cable in enumerate(cables):
        if not isinstance(cable, dict) or set(cable) - {"name", "anchor", "attach", "length"}:
            return "bad cable table"
        if "anchor" not in cable or "attach" not in cable:
            return "cable without anchor or attach"
        if _vector_problem(cable["anchor"]) or _vector_problem(cable["attach"]):
            return "cable point"
        if any(abs(float(v)) > MAX_MAGNITUDE for v in [*cable["anchor"], *cable["attach"]]):
            return "cable point out of range"
        name = cable.get("name", str(i + 1))
        if not isinstance(name, str) or name in seen_names:
            return "cable name"
        seen_names.add(name)
        points = (tuple(map(float, cable["anchor"])), tuple(map(float, cable["attach"])))
        if points in seen_points:
            return "duplicate cable"
        seen_points.add(points)
        has_length.add("length" in cable)
        if "length" in cable:
            length = cable["length"]
            if not _is_number(length) or _as_float(length) is None:
                return "length not a number"
            if not (math.isfinite(float(length)) and float(length) > 0):
                return "length not > 0"
            if not _in_range(float(length)):
                return "length out of range"
    if len(has_length) > 1:
        return "some cables without length"
    weight = data.get("weight")
    if not _is_number(weight) or _as_float(weight) is None:
        return "weight not a number"
    if not (math.isfinite(float(weight)) and float(weight) > 0):
        return "weight not > 0"
    if not _in_range(float(weight)):
        return "weight out of range"
    if 0 < _size(data) < MIN_MAGNITUDE:
        return "robot too small"
    return None


def _assert_same_robot(robot: cs.Robot, data: dict[str, Any], default_name: str) -> None:
    """``robot`` holds exactly what ``data`` says: nothing clamped, reordered or rescaled."""
    cables = data["cable"]
    assert robot.name == data.get("name", default_name)
    assert robot.description == data.get("description")
    assert robot.source == data.get("source")
    assert robot.weight == float(data["weight"])
    assert robot.names == [c.get("name", str(i + 1)) for i, c in enumerate(cables)]
    np.testing.assert_array_equal(robot.anchors, [[float(v) for v in c["anchor"]] for c in cables])
    np.testing.assert_array_equal(robot.attach, [[float(v) for v in c["attach"]] for c in cables])
    np.testing.assert_array_equal(
        robot.center_of_mass, [float(v) for v in data.get("center_of_mass", [0, 0, 0])]
    )
    gravity = np.array(data.get("gravity", [0, 0, -1]), dtype=float)
    np.testing.assert_allclose(robot.gravity, gravity, rtol=0, atol=2 * GRAVITY_UNIT_TOL)
    if "length" in cables[0]:
        assert robot.lengths is not None
        np.testing.assert_array_equal(robot.lengths, [float(c["length"]) for c in cables])
    else:
        assert robot.lengths is None


def _assert_round_trip(robot: cs.Robot) -> None:
    again = cs.Robot.from_dict(robot.to_dict())
    assert again.to_dict() == robot.to_dict()
    np.testing.assert_array_equal(again.gravity, robot.gravity)


def _one_line(message: str) -> None:
    assert len(message.splitlines()) == 1 and "Traceback" not in message, message


# --------------------------------------------------------------------------- generators

finite = st.floats(min_value=-1e6, max_value=1e6, allow_nan=False, width=64)
#: The edges of the supported range and their neighbours on either side.
EDGES = [
    MAX_MAGNITUDE,
    -MAX_MAGNITUDE,
    math.nextafter(MAX_MAGNITUDE, math.inf),
    -math.nextafter(MAX_MAGNITUDE, math.inf),
    MIN_MAGNITUDE,
    math.nextafter(MIN_MAGNITUDE, 0.0),
    math.nextafter(MIN_MAGNITUDE, 1.0),
]
wild_float = st.one_of(
    st.floats(width=64),
    st.sampled_from([0.0, -0.0, 5e-324, 1e-320, 1e-300, 1e300, 1.7976931348623157e308, *EDGES]),
)
wild_int = st.one_of(
    st.integers(-(2**70), 2**70), st.sampled_from([0, -1, 2**63 - 1, 10**400, -(10**400)])
)
names_text = st.text(alphabet=st.characters(exclude_categories=("Cs",)), min_size=0, max_size=12)
unit_gravity = st.sampled_from(
    [[0, 0, -1], [0, 0, 1], [0.0, 0.6, -0.8], [1, 0, 0], [-0.36, 0.48, -0.8]]
)


@st.composite
def valid_robots(draw: st.DrawFn) -> dict[str, Any]:
    """A valid robot, sometimes in a unit that brings it near the edges of the supported range
    (coordinates up to 1e19, lengths down to 1e-19, weights from 1e-19 to 1e19)."""
    n = draw(st.integers(1, 6))
    unit = draw(st.sampled_from([1.0, 1.0, 1e13, 1e-13]))
    force = draw(st.sampled_from([1.0, 1.0, 1e10, 1e-13]))
    point = st.lists(finite.map(lambda v: v * unit), min_size=3, max_size=3)
    anchors = draw(st.lists(point, min_size=n, max_size=n, unique_by=tuple))
    attach = draw(st.lists(point, min_size=n, max_size=n))
    with_lengths = draw(st.booleans())
    named = draw(st.booleans())
    names = draw(st.lists(names_text, min_size=n, max_size=n, unique=True)) if named else None
    cables = []
    for i in range(n):
        cable: dict[str, Any] = {"anchor": anchors[i], "attach": attach[i]}
        if names is not None:
            cable["name"] = names[i]
        if with_lengths:
            cable["length"] = draw(st.floats(min_value=1e-6, max_value=1e6)) * unit
        cables.append(cable)
    data: dict[str, Any] = {
        "weight": draw(st.floats(min_value=1e-6, max_value=1e9)) * force,
        "cable": cables,
    }
    if draw(st.booleans()):
        data["gravity"] = draw(unit_gravity)
    if draw(st.booleans()):
        data["center_of_mass"] = draw(
            st.lists(finite.map(lambda v: v * unit), min_size=3, max_size=3)
        )
    if draw(st.booleans()):
        data["name"] = draw(names_text)
    if draw(st.booleans()):
        data["description"] = draw(names_text.filter(lambda s: "\n" not in s and "\r" not in s))
    if draw(st.booleans()):
        data["source"] = draw(names_text)
    # A robot without lengths whose points nearly coincide can be smaller than the range allows.
    assume(not 0 < _size(data) < MIN_MAGNITUDE)
    return data


WRONG_VALUES = st.one_of(
    wild_float,
    wild_int,
    st.booleans(),
    names_text,
    st.lists(wild_float, max_size=5),
    st.lists(st.one_of(wild_int, st.booleans(), names_text), max_size=4),
    st.dictionaries(st.sampled_from(["anchor", "x", "length"]), wild_float, max_size=2),
)
MISSPELT = [
    "wieght",
    "Weight",
    "gravty",
    "centre_of_mass",
    "cables",
    "lenght",
    "anchors",
    "atach",
    "nmae",
    "length ",
    "",
]


@st.composite
def mutated_robots(draw: st.DrawFn) -> dict[str, Any]:
    """A valid robot with one to three things changed: a key dropped, added or misspelt, a
    value of the wrong type or out of range, a vector of the wrong length, a cable duplicated."""
    data = draw(valid_robots())
    for _ in range(draw(st.integers(1, 3))):
        cables = data.get("cable")
        if (
            not isinstance(cables, list)
            or not cables
            or not all(isinstance(c, dict) for c in cables)
        ):
            break
        i = draw(st.integers(0, len(cables) - 1))
        kind = draw(
            st.sampled_from(
                [
                    "drop top",
                    "drop cable key",
                    "extra top",
                    "extra cable key",
                    "wrong top",
                    "wrong cable",
                    "vector length",
                    "duplicate cable",
                    "scale gravity",
                    "bad number",
                    "edge of the range",
                    "no cables",
                ]
            )
        )
        if kind == "drop top":
            data.pop(draw(st.sampled_from(["weight", "cable", "gravity", "name"])), None)
        elif kind == "drop cable key":
            cables[i].pop(draw(st.sampled_from(["anchor", "attach", "length", "name"])), None)
        elif kind == "extra top":
            data[draw(st.sampled_from(MISSPELT))] = draw(WRONG_VALUES)
        elif kind == "extra cable key":
            cables[i][draw(st.sampled_from(MISSPELT))] = draw(WRONG_VALUES)
        elif kind == "wrong top":
            key = draw(
                st.sampled_from(
                    [
                        "weight",
                        "gravity",
                        "center_of_mass",
                        "name",
                        "description",
                        "source",
                        "cable",
                    ]
                )
            )
            data[key] = draw(WRONG_VALUES)
        elif kind == "wrong cable":
            key = draw(st.sampled_from(["anchor", "attach", "length", "name"]))
            cables[i][key] = draw(WRONG_VALUES)
        elif kind == "vector length":
            key = draw(st.sampled_from(["anchor", "attach"]))
            cables[i][key] = draw(st.lists(finite, min_size=0, max_size=6))
        elif kind == "duplicate cable":
            cables.insert(draw(st.integers(0, len(cables))), dict(cables[i]))
        elif kind == "scale gravity":
            factor = draw(st.sampled_from([9.81, 2.0, 0.5, 1 + 1e-3, 1 + 1e-9, 0.0, -1.0, 1e-9]))
            data["gravity"] = [v * factor for v in draw(unit_gravity)]
        elif kind == "bad number":
            target = draw(st.sampled_from(["weight", "length", "anchor", "gravity"]))
            value = draw(st.one_of(wild_float, wild_int))
            if target == "weight":
                data["weight"] = value
            elif target == "length":
                cables[i]["length"] = value
            elif target == "anchor" and _vector_problem(cables[i].get("anchor")) is None:
                cables[i]["anchor"] = [cables[i]["anchor"][0], value, cables[i]["anchor"][2]]
            else:
                data["gravity"] = [0, 0, value]
        elif kind == "edge of the range":
            target = draw(st.sampled_from(["weight", "length", "anchor", "attach", "com", "unit"]))
            value = draw(st.sampled_from([*EDGES, 5e-324, 1e-300, 1e300]))
            k = draw(st.integers(0, 2))
            if target == "weight":
                data["weight"] = abs(value)
            elif target == "length":
                cables[i]["length"] = abs(value)
            elif target in ("anchor", "attach") and _vector_problem(cables[i].get(target)) is None:
                cables[i][target] = [
                    value if j == k else v for j, v in enumerate(cables[i][target])
                ]
            elif target == "com":
                data["center_of_mass"] = [value if j == k else 0.0 for j in range(3)]
            elif all(
                _vector_problem(c.get(key)) is None for c in cables for key in ("anchor", "attach")
            ):
                # The whole robot in a unit far too large or too small.
                factor = draw(st.sampled_from([1e-30, 1e30]))
                for c in cables:
                    for key in ("anchor", "attach"):
                        c[key] = [float(v) * factor for v in c[key]]
                    if _is_number(c.get("length")) and _as_float(c["length"]) is not None:
                        c["length"] = float(c["length"]) * factor
        elif kind == "no cables":
            data["cable"] = []
    return data


def _toml_string(text: str) -> str:
    out = []
    for ch in text:
        if ch in '"\\':
            out.append("\\" + ch)
        elif ord(ch) < 0x20 or ord(ch) == 0x7F:
            out.append(f"\\u{ord(ch):04x}")
        else:
            out.append(ch)
    return '"' + "".join(out) + '"'


def _toml_value(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if math.isnan(value):
            return "nan"
        if math.isinf(value):
            return "inf" if value > 0 else "-inf"
        return repr(value)
    if isinstance(value, str):
        return _toml_string(value)
    if isinstance(value, list):
        return "[" + ", ".join(_toml_value(v) for v in value) + "]"
    if isinstance(value, dict):
        return (
            "{" + ", ".join(f"{_toml_string(k)} = {_toml_value(v)}" for k, v in value.items()) + "}"
        )
    raise TypeError(type(value))


def to_toml(data: dict[str, Any]) -> str:
    """A TOML document for ``data``: [[cable]] tables when ``cable`` is a list of tables."""
    lines = []
    cables = data.get("cable")
    as_tables = isinstance(cables, list) and cables and all(isinstance(c, dict) for c in cables)
    for key, value in data.items():
        if key == "cable" and as_tables:
            continue
        lines.append(f"{_toml_string(key)} = {_toml_value(value)}")
    if as_tables:
        for cable in cables:
            lines.append("")
            lines.append("[[cable]]")
            lines.extend(f"{_toml_string(k)} = {_toml_value(v)}" for k, v in cable.items())
    return "\n".join(lines) + "\n"


# --------------------------------------------------------------------------- the loader


def check_text(text: str, path: str = "fuzz.toml") -> cs.Robot | None:
    """Load ``text``; it must give the robot it describes or one RobotFileError line."""
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError:
        data = None
    try:
        robot = cs.loads_robot(text, path, default_name="fuzz")
    except cs.RobotFileError as err:
        _one_line(str(err))
        assert str(err).startswith(path + ":")
        assert isinstance(err, cs.InputError)
        if data is None:
            assert "invalid TOML" in str(err)
        else:
            assert _problem(data) is not None, f"rejected a valid robot: {err}"
        return None
    assert data is not None
    assert _problem(data) is None, f"accepted an invalid robot ({_problem(data)})"
    _assert_same_robot(robot, data, "fuzz")
    return robot


@fuzz(1200)
@given(valid_robots())
def test_a_valid_robot_file_is_accepted_as_written_and_round_trips(data):
    robot = check_text(to_toml(data))
    assert robot is not None
    _assert_round_trip(robot)
    assert cs.loads_robot(to_toml(robot.to_dict())).to_dict() == robot.to_dict()


@fuzz(2500)
@given(mutated_robots())
def test_a_mutated_robot_file_is_rejected_in_one_line_or_kept_as_written(data):
    robot = check_text(to_toml(data))
    if robot is not None:
        _assert_round_trip(robot)


@fuzz(1000)
@given(valid_robots(), st.data())
def test_a_truncated_robot_file_is_rejected_or_is_what_is_left(data, cut):
    text = to_toml(data)
    end = cut.draw(st.integers(0, len(text)))
    check_text(text[:end])


TOML_PIECES = st.sampled_from(
    [
        "weight = 1\n",
        "[[cable]]\n",
        "[cable]\n",
        "anchor = [0, 0, 1]\n",
        "attach = [0, 0, 0]\n",
        "length = 2\n",
        'name = "é\\u00e9"\n',
        "gravity = [0, 0, -9.81]\n",
        "weight = -inf\n",
        "length = nan\n",
        "[[cable]]\nanchor = [1, 0, 1]\nattach = [0, 0, 0]\n",
        "= 3\n",
        "[[\n",
        '"weight" = 1e999\n',
        "weight = 1979-05-27T07:32:00Z\n",
        "anchor = [0, 0]\n",
        "x = {}\n",
        "weight = 0x10\n",
        "weight = 1_000\n",
        "\ufeff",
        "\x00",
        "# comment\n",
        "'''\n",
    ]
)


@fuzz(1500)
@given(st.lists(st.one_of(TOML_PIECES, st.text(max_size=8)), max_size=12))
def test_random_toml_like_text_never_escapes_as_another_exception(pieces):
    check_text("".join(pieces))


_FOLDER = Path(tempfile.mkdtemp(prefix="cablestatics-fuzz-"))


@fuzz(800)
@given(
    st.one_of(st.binary(max_size=300), valid_robots().map(lambda d: to_toml(d).encode())), st.data()
)
def test_random_bytes_in_a_file_are_one_line_errors(raw, flips):
    if raw and flips.draw(st.booleans()):
        k = flips.draw(st.integers(0, len(raw) - 1))
        raw = raw[:k] + bytes([flips.draw(st.integers(0, 255))]) + raw[k + 1 :]
    path = _FOLDER / "robot.toml"
    path.write_bytes(raw)
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError:
        with pytest.raises(cs.RobotFileError, match=r"not UTF-8 text") as info:
            cs.load_robot(path)
        _one_line(str(info.value))
        return
    try:
        robot = cs.load_robot(path)
    except cs.RobotFileError as err:
        _one_line(str(err))
        assert str(err).startswith(str(path))
        robot = None
    assert (robot is None) == (check_text(text, str(path)) is None)


# --------------------------------------------------------------------------- dicts and numpy


@fuzz(1500)
@given(st.one_of(valid_robots(), mutated_robots(), WRONG_VALUES))
def test_the_dict_path_gives_the_robot_or_a_robot_error(data):
    for build in (cs.Robot.from_dict, cs.io.robot_from_dict):
        try:
            robot = build(data)
        except cs.RobotError as err:
            assert str(err)
            assert _problem(data) is not None, f"rejected a valid robot: {err}"
            continue
        assert _problem(data) is None, f"accepted an invalid robot ({_problem(data)})"
        _assert_same_robot(robot, data, "robot")
        _assert_round_trip(robot)


ARRAYISH = st.one_of(
    st.lists(
        st.lists(st.one_of(finite, wild_float), min_size=3, max_size=3), min_size=1, max_size=4
    ),
    st.lists(
        st.lists(st.one_of(wild_float, wild_int, st.booleans(), st.none(), names_text), max_size=4),
        max_size=3,
    ),
    wild_float,
    st.none(),
    names_text,
    st.integers(0, 4).map(lambda n: np.zeros((n, 3))),
    st.integers(0, 4).map(lambda n: np.ones((2, n), dtype=bool)),
    st.just(np.array([[1 + 2j, 0, 0]])),
)


@fuzz(1500)
@given(
    anchors=ARRAYISH,
    attach=ARRAYISH,
    weight=st.one_of(wild_float, wild_int, st.booleans(), names_text, st.none(), ARRAYISH),
    gravity=st.one_of(unit_gravity, ARRAYISH),
    lengths=st.one_of(st.none(), ARRAYISH, st.lists(wild_float, max_size=5)),
)
def test_the_numpy_constructor_gives_the_robot_or_a_robot_error(
    anchors, attach, weight, gravity, lengths
):
    try:
        robot = cs.Robot(anchors, attach, weight=weight, gravity=gravity, lengths=lengths)
    except cs.RobotError as err:
        assert str(err)
        return
    for given_value in (anchors, attach, weight, gravity, lengths):
        assert np.asarray(given_value).dtype.kind not in "bcUS", "read booleans, complex or strings"
    a = np.asarray(anchors, dtype=float)
    np.testing.assert_array_equal(robot.anchors, a)
    np.testing.assert_array_equal(robot.attach, np.asarray(attach, dtype=float))
    assert robot.weight == float(np.asarray(weight, dtype=float)) > 0
    assert MIN_MAGNITUDE <= robot.weight <= MAX_MAGNITUDE
    assert np.abs(robot.anchors).max() <= MAX_MAGNITUDE
    assert np.abs(robot.attach).max() <= MAX_MAGNITUDE
    assert robot.lengths is None or np.all(
        (robot.lengths >= MIN_MAGNITUDE) & (robot.lengths <= MAX_MAGNITUDE)
    )
    g = np.asarray(gravity, dtype=float)
    np.testing.assert_allclose(robot.gravity, g / np.linalg.norm(g), rtol=1e-12, atol=1e-300)
    if lengths is None:
        assert robot.lengths is None
    else:
        np.testing.assert_array_equal(robot.lengths, np.asarray(lengths, dtype=float))
        assert np.all(robot.lengths > 0)
    assert np.all(np.isfinite(robot.anchors)) and np.all(np.isfinite(robot.attach))
    _assert_round_trip(robot)


# --------------------------------------------------------------------------- regressions


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("gravity = [0, 0, -9.81]", r"fuzz.toml:1: gravity must be a unit vector .*9\.81"),
        ("gravity = [0, 0, 2]", r"fuzz.toml:1: gravity must be a unit vector .*length 2$"),
        ("weight = 1" + "0" * 400, r"fuzz.toml:1: weight: 10+ is too large for a number"),
        (
            "weight = 1e308",
            r"fuzz.toml:1: weight must be from 1e-20 to 1e20 \(got 1e308\): use a larger unit",
        ),
        (
            "weight = 5e-324",
            r"fuzz.toml:1: weight must be from 1e-20 to 1e20 \(got 5e-324\): use a smaller unit",
        ),
        (
            "center_of_mass = [0, 1e300, 0]",
            r"fuzz.toml:1: center_of_mass coordinates must be at most 1e20 in magnitude",
        ),
    ],
)
def test_values_the_loader_used_to_change_or_crash_on_are_one_line_errors(text, message):
    base = {"weight": 2, "cable": [{"anchor": [0, 0, 3], "attach": [0, 0, 0]}]}
    lines = to_toml(base).splitlines()
    key = text.split(" ")[0]
    lines = [line for line in lines if not line.startswith(f'"{key}"')]
    with pytest.raises(cs.RobotFileError, match=message):
        cs.loads_robot("\n".join([text, *lines]), "fuzz.toml")


def test_the_constructor_refuses_booleans_strings_and_huge_integers():
    one = ([[0, 0, 1]], [[0, 0, 0]])
    for kwargs in ({"weight": True}, {"weight": "2"}, {"weight": 10**400}):
        with pytest.raises(cs.RobotError, match="weight must be a number"):
            cs.Robot(*one, **kwargs)
    with pytest.raises(cs.RobotError, match="anchors must be numbers"):
        cs.Robot([["0", "0", "1"]], [[0, 0, 0]], weight=1)
    with pytest.raises(cs.RobotError, match="anchors must be numbers"):
        cs.Robot([[0, 0, 10**400]], [[0, 0, 0]], weight=1)
    with pytest.raises(cs.RobotError, match="lengths must be numbers"):
        cs.Robot(*one, weight=1, lengths=[True])


# --------------------------------------------------------------------------- the CLI

_SOLVED: dict[str, cs.SolveResult] = {}


def _fast_solve(robot: cs.Robot, lengths: Any = None, **options: Any) -> cs.SolveResult:
    """solve's own argument checks, then a stored result (the solver itself is not fuzzed)."""
    model = robot_with_lengths(robot, lengths)
    _method_for(model, options.get("method", "auto"))
    _seed(options.get("seed", 0))
    _threads(options.get("threads", 0))
    key = "fig4" if model.n_cables == 2 else "table3"
    if key not in _SOLVED:
        _SOLVED[key] = cs.solve(cs.example(key), all=True, progress=False)
    return _SOLVED[key]


@pytest.fixture(scope="module")
def stubbed_solve():
    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(cablestatics.cli.solve, "solve", _fast_solve)
        yield


def _robot_file() -> str:
    path = _FOLDER / "cli-robot.toml"
    if not path.exists():
        path.write_text(to_toml(cs.example("table3").to_dict()))
    return str(path)


NUMBER_TEXT = st.one_of(
    st.lists(
        st.one_of(
            finite.map(repr),
            wild_float.map(repr),
            wild_int.map(str),
            st.sampled_from(
                ["", " ", "nan", "inf", "-0", "1e400", "1_0", "\u0663", "x", "0x1", "1,", "--"]
            ),
            st.text(max_size=4),
        ),
        min_size=1,
        max_size=5,
    ).map(",".join),
    st.text(max_size=10),
)
#: option -> (values, words one of which the error must contain)
OPTIONS: dict[str, tuple[st.SearchStrategy[str], tuple[str, ...]]] = {
    "--lengths": (NUMBER_TEXT, ("--lengths", "length")),
    "--position": (NUMBER_TEXT, ("--position", "position")),
    "--quaternion": (NUMBER_TEXT, ("--quaternion", "quaternion")),
    "--taut": (
        st.one_of(st.text(max_size=6), st.sampled_from(["1,3", "1,,2", "9", ",", "1 , 2"])),
        ("--taut",),
    ),
    "--seed": (st.one_of(wild_int.map(str), st.text(max_size=5)), ("--seed", "seed")),
    "--threads": (st.one_of(wild_int.map(str), st.text(max_size=5)), ("--threads", "threads")),
}
COMMAND_OPTIONS = {
    "solve": ["--lengths", "--seed", "--threads"],
    "check": ["--lengths", "--position", "--quaternion", "--taut"],
}
ROBOTS = st.sampled_from(
    ["table3", "fig4", "nosuch", "robot.toml", "/no/such/dir/r.toml", "FILE", "", "-", "é.toml"]
)


@st.composite
def cli_calls(draw: st.DrawFn) -> tuple[list[str], str]:
    """A command with a valid setting of every option but one, which is fuzzed."""
    command = draw(st.sampled_from(sorted(COMMAND_OPTIONS)))
    robot = draw(ROBOTS)
    args = [command, _robot_file() if robot == "FILE" else robot]
    if command == "check":
        args += ["--position", "2.9,4.1,6.0"]
    fuzzed = draw(st.sampled_from(COMMAND_OPTIONS[command]))
    value = draw(OPTIONS[fuzzed][0])
    args += [f"{fuzzed}={value}"] if value.startswith("-") else [fuzzed, value]
    if draw(st.booleans()):
        args.append("--json")
    if command == "solve" and draw(st.booleans()):
        args.append("--all")
    if draw(st.booleans()):
        args.append(draw(st.sampled_from(["--bogus", "extra", "--all", "--json", "-h"])))
    return args, fuzzed


@fuzz(1000)
@given(cli_calls())
def test_cli_arguments_give_output_or_one_error_line_naming_the_option(stubbed_solve, call):
    args, fuzzed = call
    result = CliRunner().invoke(cablestatics.cli.cli, args, prog_name="cablestatics")
    assert result.exit_code in (0, 2), (args, result.exit_code, result.stderr)
    if result.exit_code == 0:
        assert result.stderr == "" or result.stderr.startswith("warning:")
        return
    lines = result.stderr.splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: "), (args, result.stderr)
    assert result.stderr.endswith("\n")
    message = lines[0]
    robot = args[1]
    about_robot = robot in message or "Got unexpected extra argument" in message
    about_other = any(
        w in message
        for w in ("--bogus", "No such option", "--all", "--json", "--position", "unexpected extra")
    )
    named = any(word in message for word in OPTIONS[fuzzed][1])
    assert named or about_robot or about_other, (args, message)


def test_cli_number_lists_take_plain_decimals_only(stubbed_solve):
    for value in ("1_0,10,9.5", "\u0667,10,9.5"):
        result = CliRunner().invoke(cablestatics.cli.cli, ["solve", "table3", "--lengths", value])
        assert result.exit_code == 2
        assert result.stderr.startswith("error: Invalid value for '--lengths'")


def test_cli_refuses_more_threads_than_the_limit(stubbed_solve):
    result = CliRunner().invoke(cablestatics.cli.cli, ["solve", "table3", "--threads", "100000"])
    assert result.exit_code == 2
    assert result.stderr.startswith("error: threads must be an integer from 0 to 256")
    with pytest.raises(cs.InputError, match="threads"):
        cs.solve(cs.example("table3"), threads=100_000)


def test_the_stub_checks_what_solve_checks(stubbed_solve):
    """The CLI fuzz replaces the solver; its argument checks are solve's own."""
    for options in ({"seed": -1}, {"threads": 10**6}, {"method": "newton"}):
        with pytest.raises(cs.InputError):
            _fast_solve(cs.example("table3"), **options)
        with pytest.raises(cs.InputError):
            cs.solve(cs.example("table3"), progress=False, **options)
