"""The Robot model: conversion, shape checks, value validation, copies and serialisation."""

from __future__ import annotations

import json
import pickle
import re

import numpy as np
import pytest

import cablestatics as cs

ANCHORS = [[0, 0, 0], [10, 0, 0], [0, 12, 0]]
ATTACH = [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
LENGTHS = [7.5, 10, 9.5]
POSITION = [2.931333, 4.076890, 6.045191]
EULER = [1, -3.355398, 0.542536, 1.711023]


def table3(**kwargs) -> cs.Robot:
    args = {
        "anchors": ANCHORS,
        "attach": ATTACH,
        "weight": 10.0,
        "gravity": (0, 0, 1),
        "lengths": LENGTHS,
        "name": "t3",
    }
    args.update(kwargs)
    return cs.Robot(**args)


def test_properties_convert_to_float_arrays():
    robot = table3(names=["a", "b", "c"])
    assert robot.n_cables == 3
    assert robot.name == "t3"
    assert robot.names == ["a", "b", "c"]
    assert robot.anchors.dtype == np.float64
    np.testing.assert_array_equal(robot.anchors, np.array(ANCHORS, dtype=float))
    np.testing.assert_array_equal(robot.attach, np.array(ATTACH, dtype=float))
    np.testing.assert_array_equal(robot.lengths, [7.5, 10.0, 9.5])
    np.testing.assert_array_equal(robot.center_of_mass, [0.0, 0.0, 0.0])
    np.testing.assert_array_equal(robot.gravity, [0.0, 0.0, 1.0])
    assert robot.weight == 10.0
    assert isinstance(robot.weight, float)
    assert robot.characteristic_length > 0


def test_defaults():
    robot = cs.Robot([[0, 0, 1], [1, 0, 1]], [[0, 0, 0], [1, 0, 0]], weight=10.0)
    assert robot.names == ["1", "2"]
    assert robot.name == "robot"
    assert robot.weight == 10.0
    np.testing.assert_array_equal(robot.gravity, [0.0, 0.0, -1.0])
    assert robot.lengths is None


def test_numpy_and_tuple_inputs_give_the_same_robot():
    a = table3()
    b = cs.Robot(
        np.array(ANCHORS, dtype=np.int32),
        tuple(tuple(row) for row in ATTACH),
        weight=np.float32(10),
        gravity=np.array([0, 0, 1]),
        lengths=np.array(LENGTHS),
        name="t3",
    )
    assert a.to_dict() == b.to_dict()


def test_gravity_is_normalised():
    robot = table3(gravity=[0, 0, -4])
    np.testing.assert_allclose(robot.gravity, [0, 0, -1])
    robot = table3(gravity=[3, 0, 4])
    np.testing.assert_allclose(robot.gravity, [0.6, 0, 0.8])


def test_arrays_are_read_only_copies():
    robot = table3()
    anchors = robot.anchors
    with pytest.raises(ValueError, match="read-only"):
        anchors[0, 0] = 5.0
    np.testing.assert_array_equal(robot.anchors[0], [0.0, 0.0, 0.0])


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"anchors": [[0, 0], [1, 1]]}, "anchors must have shape (n, 3), got (2, 2)"),
        ({"anchors": [0, 0, 0]}, "anchors must have shape (n, 3), got (3,)"),
        ({"anchors": np.zeros((0, 3))}, "anchors must have at least one row (one per cable)"),
        ({"anchors": [["a", 0, 0]] * 3}, "anchors must be numbers with shape (n, 3)"),
        ({"anchors": [[0, 0, 0], [1, 2]]}, "anchors must be numbers with shape (n, 3)"),
        ({"attach": [[0, 0, 0]] * 2}, "attach must have shape (3, 3) like anchors, got (2, 3)"),
        ({"attach": np.zeros((3, 4))}, "attach must have shape (3, 3) like anchors, got (3, 4)"),
        ({"gravity": [0, 1]}, "gravity must have shape (3,), got (2,)"),
        ({"center_of_mass": [0, 0, 0, 0]}, "center_of_mass must have shape (3,), got (4,)"),
        ({"lengths": [1, 2]}, "lengths must have shape (3,), one per cable, got (2,)"),
        ({"lengths": [[1, 2, 3]]}, "lengths must have shape (3,), one per cable, got (1, 3)"),
        ({"weight": [1, 2]}, "weight must be a single number, got shape (2,)"),
        ({"weight": "heavy"}, "weight must be a number"),
        ({"names": ["a", "b"]}, "names must be a list of 3 strings (one per cable), got 2"),
        ({"names": "abc"}, "names must be a list of 3 strings, got one string"),
        ({"names": ["a", 2, "c"]}, "names must be strings, got int 2"),
        ({"name": 7}, "name must be a string, got int"),
    ],
)
def test_shape_and_type_errors_name_the_field(kwargs, message):
    args = {"anchors": ANCHORS, "attach": ATTACH, "weight": 10.0, "lengths": LENGTHS}
    args.update(kwargs)
    with pytest.raises(cs.RobotError) as info:
        cs.Robot(**args)
    assert str(info.value) == message


@pytest.mark.parametrize(
    ("kwargs", "pattern"),
    [
        ({"lengths": [7.5, -1, 9.5]}, r'^cable "2": length must be (finite and )?> 0 \(got -1'),
        ({"lengths": [7.5, 0, 9.5]}, r'^cable "2": length must be (finite and )?> 0 \(got 0'),
        ({"lengths": [7.5, 10, np.nan]}, r'^cable "3": length'),
        ({"weight": 0.0}, r"^weight must be finite and > 0 \(got 0"),
        ({"weight": -2.0}, r"^weight must be finite and > 0 \(got -2"),
        ({"weight": np.nan}, r"^weight must be finite and > 0 \(got (nan|NaN)\)"),
        ({"weight": np.inf}, r"^weight must be finite and > 0 \(got inf\)"),
        ({"gravity": [0, 0, 0]}, r"^gravity must be a non-zero vector"),
        ({"gravity": [0, np.nan, 1]}, r"gravity"),
        ({"center_of_mass": [0, np.inf, 0]}, r"center_of_mass"),
        ({"anchors": [[0, 0, 0], [10, np.nan, 0], [0, 12, 0]]}, r"anchor"),
        ({"attach": [[1, 0, 0], [0, 1, 0], [0, 0, np.inf]]}, r"attach"),
        ({"names": ["a", "b", "a"]}, r"name"),
    ],
)
def test_invalid_values_are_rejected_with_one_line(kwargs, pattern):
    args = {"anchors": ANCHORS, "attach": ATTACH, "weight": 10.0, "lengths": LENGTHS}
    args.update(kwargs)
    with pytest.raises(cs.RobotError, match=pattern) as info:
        cs.Robot(**args)
    assert "\n" not in str(info.value)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        (
            {"weight": 1e308},
            "weight must be from 1e-20 to 1e20 (got 1e308): use a larger unit of force",
        ),
        (
            {"weight": 1e-300},
            "weight must be from 1e-20 to 1e20 (got 1e-300): use a smaller unit of force",
        ),
        (
            {"lengths": [7.5, 10, 9.5e300]},
            'cable "3": length must be from 1e-20 to 1e20 (got 9.5e300): '
            "use a larger unit of length",
        ),
        (
            {"lengths": [7.5, 5e-324, 9.5]},
            'cable "2": length must be from 1e-20 to 1e20 (got 5e-324): '
            "use a smaller unit of length",
        ),
        (
            {"anchors": np.array(ANCHORS) * 1e300},
            'cable "2": anchor coordinates must be at most 1e20 in magnitude (got [1e301, 0, 0]): '
            "use a larger unit of length",
        ),
        (
            {"center_of_mass": [0, 0, -2e20]},
            "center_of_mass coordinates must be at most 1e20 in magnitude (got [0, 0, -2e20]): "
            "use a larger unit of length",
        ),
        (
            {"anchors": [[0, 0, 1e-21]] * 3, "attach": np.eye(3) * 1e-21, "lengths": None},
            "the robot is only 1e-21 across (anchors and attach points), less than 1e-20: "
            "use a smaller unit of length",
        ),
    ],
)
def test_values_outside_the_supported_range_are_one_line_errors(kwargs, message):
    with pytest.raises(cs.RobotError) as info:
        table3(**kwargs)
    assert str(info.value) == message


def test_the_edges_of_the_supported_range_are_accepted():
    largest = 1e20 / 12  # the largest coordinate is 12
    robot = table3(
        anchors=np.array(ANCHORS) * largest,
        attach=np.array(ATTACH) * largest,
        lengths=np.array(LENGTHS) * largest,
        weight=1e20,
    )
    assert np.abs(robot.anchors).max() <= 1e20
    shortest = 1e-20 / 7.5 * (1 + 1e-15)
    robot = table3(
        anchors=np.array(ANCHORS) * shortest,
        attach=np.array(ATTACH) * shortest,
        lengths=np.array(LENGTHS) * shortest,
        weight=1e-20,
    )
    assert robot.lengths.min() >= 1e-20
    # Tiny coordinates next to ordinary ones are only small numbers.
    assert table3(attach=[[1, 0, 5e-324], [0, 1, 1e-300], [0, 0, 1]]).n_cables == 3


@pytest.mark.parametrize("scale", [1e300, 1e-300, 1e-310])
def test_gravity_of_any_scale_is_a_direction(scale):
    # Subnormal components (1e-310) carry about 13 digits.
    gravity = table3(gravity=[0, 0.6 * scale, 0.8 * scale]).gravity
    np.testing.assert_allclose(gravity, [0, 0.6, 0.8], rtol=1e-12)
    np.testing.assert_array_equal(table3(gravity=[0, 0, 5e-324]).gravity, [0, 0, 1])


def test_duplicate_cable_is_rejected():
    with pytest.raises(cs.RobotError) as info:
        cs.Robot([[0, 0, 0], [5, 0, 0], [0, 0, 0]], [[1, 0, 0], [0, 1, 0], [1, 0, 0]], weight=10.0)
    assert re.fullmatch(
        r'cables "1" and "3" have the same anchor and (the same )?attach point', str(info.value)
    )


def test_same_anchor_with_different_attach_is_allowed():
    robot = cs.Robot([[0, 0, 0], [0, 0, 0]], [[1, 0, 0], [-1, 0, 0]], weight=10.0)
    assert robot.n_cables == 2


def test_error_hierarchy():
    assert issubclass(cs.RobotError, cs.InputError)
    assert issubclass(cs.PoseError, cs.InputError)
    assert issubclass(cs.InputError, cs.CablestaticsError)
    assert issubclass(cs.InputError, ValueError)
    assert issubclass(cs.RobotFileError, cs.RobotError)
    with pytest.raises(ValueError):
        table3(weight=-1.0)


def test_with_lengths_returns_a_validated_copy():
    robot = table3()
    longer = robot.with_lengths([8, 11, 10])
    np.testing.assert_array_equal(longer.lengths, [8.0, 11.0, 10.0])
    np.testing.assert_array_equal(robot.lengths, [7.5, 10.0, 9.5])
    assert longer.names == robot.names
    assert longer.name == robot.name
    np.testing.assert_array_equal(longer.anchors, robot.anchors)
    without = table3(lengths=None)
    assert without.with_lengths(LENGTHS).to_dict() == robot.to_dict()
    with pytest.raises(cs.RobotError, match=r"lengths must have shape \(3,\)"):
        robot.with_lengths([1, 2])
    with pytest.raises(cs.RobotError, match=r'cable "1": length must be (finite and )?> 0'):
        robot.with_lengths([-1, 2, 3])
    with pytest.raises(cs.RobotError, match=r'^cable "2": length must be from 1e-20 to 1e20'):
        robot.with_lengths([1, 1e300, 3])


def test_cable_index():
    robot = table3(names=["left", "right", "back"])
    assert robot.cable_index("back") == 2
    with pytest.raises(
        cs.InputError, match=r'no cable named "front" \(cables: left, right, back\)'
    ):
        robot.cable_index("front")


def test_to_dict_layout_and_round_trip():
    robot = table3(center_of_mass=[0.1, 0, -0.2], names=["a", "b", "c"])
    data = robot.to_dict()
    assert data == {
        "name": "t3",
        "gravity": [0.0, 0.0, 1.0],
        "weight": 10.0,
        "center_of_mass": [0.1, 0.0, -0.2],
        "cable": [
            {"name": "a", "anchor": [0.0, 0.0, 0.0], "attach": [1.0, 0.0, 0.0], "length": 7.5},
            {"name": "b", "anchor": [10.0, 0.0, 0.0], "attach": [0.0, 1.0, 0.0], "length": 10.0},
            {"name": "c", "anchor": [0.0, 12.0, 0.0], "attach": [0.0, 0.0, 1.0], "length": 9.5},
        ],
    }
    assert json.loads(json.dumps(data)) == data
    assert cs.Robot.from_dict(data).to_dict() == data
    assert "length" not in table3(lengths=None).to_dict()["cable"][0]


def test_pickle_round_trip():
    robot = table3(names=["a", "b", "c"])
    copy = pickle.loads(pickle.dumps(robot))
    assert copy.to_dict() == robot.to_dict()


def test_repr_is_readable():
    assert repr(table3()) == (
        "Robot('t3', 3 cables, weight=10, gravity=(0, 0, 1), lengths=(7.5, 10, 9.5))"
    )
    one = cs.Robot([[0, 0, 1]], [[0, 0, 0]], weight=2.5, center_of_mass=[0, 0, 0.5])
    assert repr(one) == (
        "Robot('robot', 1 cable, weight=2.5, gravity=(0, 0, -1), center_of_mass=(0, 0, 0.5))"
    )


def test_center_of_mass_shifts_the_attach_points():
    """A centre of mass c with attach points b is the same robot as attach points b - c."""
    com = np.array([0.3, -0.2, 0.4])
    shifted = table3(attach=np.array(ATTACH) - com)
    with_com = table3(center_of_mass=com)
    np.testing.assert_array_equal(with_com.attach, np.array(ATTACH, dtype=float))
    pose = cs.Pose.from_euler_parameters(POSITION, EULER)
    a = cs.check(shifted, pose, taut=[0, 1, 2])
    b = cs.check(with_com, pose, taut=[0, 1, 2])
    np.testing.assert_allclose(a.distances, b.distances, rtol=1e-12)
    np.testing.assert_allclose(a.tensions, b.tensions, rtol=1e-9)
    assert a.stability == b.stability


def test_check_at_the_published_table3_pose():
    res = cs.check(table3(), cs.Pose.from_euler_parameters(POSITION, EULER))
    assert res.taut == [0, 1, 2]
    np.testing.assert_allclose(res.tensions, [5.26, 5.11, 5.81], atol=0.01)
    np.testing.assert_allclose(res.distances, LENGTHS, rtol=1e-6)
    assert res.stability == ">"
    assert res.stable and res.feasible and res.equilibrium
