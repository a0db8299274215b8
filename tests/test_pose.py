"""Pose: quaternion normalisation, rotation matrices, Euler parameters and half-turns."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

import cablestatics as cs

RNG_SEED = 20130201


def hamilton(p: np.ndarray, q: np.ndarray) -> np.ndarray:
    """Hamilton product p * q, scalar first."""
    w1, x1, y1, z1 = p
    w2, x2, y2, z2 = q
    return np.array(
        [
            w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2,
            w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
            w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
            w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2,
        ]
    )


def axis_angle(axis, angle: float) -> np.ndarray:
    axis = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
    return np.concatenate([[math.cos(angle / 2)], math.sin(angle / 2) * axis])


def random_quaternions(count: int) -> np.ndarray:
    return np.random.default_rng(RNG_SEED).normal(size=(count, 4))


def same_rotation(p: np.ndarray, q: np.ndarray, atol: float = 1e-12) -> bool:
    return bool(np.allclose(p, q, atol=atol) or np.allclose(p, -q, atol=atol))


def test_quaternion_is_normalised_and_its_sign_kept():
    pose = cs.Pose([1, 2, 3], [2, 0, 0, 0])
    np.testing.assert_array_equal(pose.quaternion, [1, 0, 0, 0])
    pose = cs.Pose([0, 0, 0], [-3, 0, 4, 0])
    np.testing.assert_allclose(pose.quaternion, [-0.6, 0, 0.8, 0], rtol=1e-15)
    for q in random_quaternions(50):
        assert np.linalg.norm(cs.Pose([0, 0, 0], q * 7.5).quaternion) == pytest.approx(1, abs=1e-15)


def test_default_orientation_is_the_identity():
    pose = cs.Pose((1, 2, 3))
    np.testing.assert_array_equal(pose.quaternion, [1, 0, 0, 0])
    np.testing.assert_array_equal(pose.rotation_matrix, np.eye(3))
    np.testing.assert_array_equal(pose.position, [1.0, 2.0, 3.0])
    assert pose.position.dtype == np.float64


def test_rotation_about_z_follows_the_hamilton_convention():
    angle = 0.7
    rot = cs.Pose([0, 0, 0], axis_angle([0, 0, 1], angle)).rotation_matrix
    np.testing.assert_allclose(rot @ [1, 0, 0], [math.cos(angle), math.sin(angle), 0], atol=1e-15)
    np.testing.assert_allclose(rot @ [0, 0, 1], [0, 0, 1], atol=1e-15)
    rot = cs.Pose([0, 0, 0], axis_angle([1, 0, 0], math.pi / 2)).rotation_matrix
    np.testing.assert_allclose(rot @ [0, 1, 0], [0, 0, 1], atol=1e-15)


def test_matrices_are_rotations_and_compose_like_quaternions():
    quats = random_quaternions(40)
    for p, q in zip(quats[::2], quats[1::2], strict=True):
        rot_p = cs.Pose([0, 0, 0], p).rotation_matrix
        rot_q = cs.Pose([0, 0, 0], q).rotation_matrix
        np.testing.assert_allclose(rot_p @ rot_p.T, np.eye(3), atol=1e-14)
        assert np.linalg.det(rot_p) == pytest.approx(1.0, abs=1e-14)
        rot_pq = cs.Pose([0, 0, 0], hamilton(p, q)).rotation_matrix
        np.testing.assert_allclose(rot_pq, rot_p @ rot_q, atol=1e-14)


def test_quaternion_matrix_quaternion_round_trip():
    for q in random_quaternions(200):
        pose = cs.Pose([0.5, -1, 2], q)
        back = cs.Pose.from_matrix(pose.position, pose.rotation_matrix)
        assert back.quaternion[0] >= 0
        assert same_rotation(back.quaternion, pose.quaternion)
        np.testing.assert_array_equal(back.position, pose.position)


def test_matrix_quaternion_matrix_round_trip():
    for q in random_quaternions(200):
        rot = cs.Pose([0, 0, 0], q).rotation_matrix
        back = cs.Pose.from_matrix([0, 0, 0], rot).rotation_matrix
        np.testing.assert_allclose(back, rot, atol=1e-14)


@pytest.mark.parametrize(
    "axis",
    [[1, 0, 0], [0, 1, 0], [0, 0, 1], [1, 1, 0], [1, -2, 3], [0, 1, 1e-9]],
)
def test_half_turns_round_trip(axis):
    q = axis_angle(axis, math.pi)
    q[0] = 0.0  # exactly a half-turn: w = 0
    rot = cs.Pose([0, 0, 0], q).rotation_matrix
    u = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
    np.testing.assert_allclose(rot, 2 * np.outer(u, u) - np.eye(3), atol=1e-14)
    back = cs.Pose.from_matrix([0, 0, 0], rot)
    assert abs(back.quaternion[0]) < 1e-12
    assert same_rotation(back.quaternion, q)
    # no scaling to e0 = 1 exists: the Euler parameters are the unit quaternion
    np.testing.assert_allclose(np.abs(back.euler_parameters), np.abs(q), atol=1e-12)


def test_half_turn_about_x_is_diag():
    pose = cs.Pose.from_matrix([0, 0, 0], np.diag([1.0, -1.0, -1.0]))
    np.testing.assert_allclose(np.abs(pose.quaternion), [0, 1, 0, 0], atol=1e-15)
    np.testing.assert_array_equal(pose.euler_parameters, pose.quaternion)


def test_euler_parameters_are_scaled_to_e0_one():
    euler = [1, -3.355398, 0.542536, 1.711023]
    pose = cs.Pose.from_euler_parameters([2.931333, 4.076890, 6.045191], euler)
    np.testing.assert_allclose(pose.euler_parameters, euler, rtol=1e-14)
    assert pose.euler_parameters[0] == 1.0
    np.testing.assert_allclose(pose.quaternion, np.array(euler) / np.linalg.norm(euler))
    assert cs.Pose([2.931333, 4.076890, 6.045191], euler) == pose
    negative = cs.Pose([0, 0, 0], [-2, 1, 0, 0])
    np.testing.assert_allclose(negative.euler_parameters, [1, -0.5, 0, 0])


def test_table_euler_parameters_give_the_published_rotation():
    """Table III row 1: the pose whose attach points meet the cable lengths 7.5, 10, 9.5."""
    pose = cs.Pose.from_euler_parameters(
        [2.931333, 4.076890, 6.045191], [1, -3.355398, 0.542536, 1.711023]
    )
    anchors = np.array([[0, 0, 0], [10, 0, 0], [0, 12, 0]], dtype=float)
    attach = np.eye(3)
    points = pose.position + attach @ pose.rotation_matrix.T
    np.testing.assert_allclose(np.linalg.norm(points - anchors, axis=1), [7.5, 10, 9.5], atol=1e-5)


@pytest.mark.parametrize(
    ("position", "quaternion", "message"),
    [
        ([1, 2], [1, 0, 0, 0], "position must have 3 components, got 2"),
        ([1, 2, 3, 4], [1, 0, 0, 0], "position must have 3 components, got 4"),
        ([[1, 2, 3]], [1, 0, 0, 0], "position must have 3 components, got shape (1, 3)"),
        ([1, 2, 3], [1, 0, 0], "quaternion must have 4 components, got 3"),
        ([math.nan, 0, 0], [1, 0, 0, 0], "position must be finite numbers, got [nan, 0.0, 0.0]"),
        (
            [0, 0, 0],
            [1, math.inf, 0, 0],
            "quaternion must be finite numbers, got [1.0, inf, 0.0, 0.0]",
        ),
        (["a", 0, 0], [1, 0, 0, 0], "position must be 3 numbers"),
    ],
)
def test_invalid_poses(position, quaternion, message):
    with pytest.raises(cs.PoseError) as info:
        cs.Pose(position, quaternion)
    assert str(info.value) == message


def test_zero_quaternion_is_rejected():
    with pytest.raises(cs.PoseError, match="quaternion"):
        cs.Pose([0, 0, 0], [0, 0, 0, 0])
    with pytest.raises(cs.PoseError):
        cs.Pose.from_euler_parameters([0, 0, 0], [0, 0, 0, 0])


@pytest.mark.parametrize(
    "matrix",
    [
        2 * np.eye(3),
        np.diag([1.0, 1.0, -1.0]),
        [[1, 2, 0], [0, 1, 0], [0, 0, 1]],
        [[math.nan, 0, 0], [0, 1, 0], [0, 0, 1]],
        np.eye(4),
        np.eye(3)[:2],
    ],
)
def test_from_matrix_rejects_non_rotations(matrix):
    with pytest.raises(cs.PoseError):
        cs.Pose.from_matrix([0, 0, 0], matrix)


def test_pose_is_immutable():
    pose = cs.Pose([1, 2, 3], [1, 0, 0, 0])
    with pytest.raises(dataclasses.FrozenInstanceError):
        pose.position = np.zeros(3)  # type: ignore[misc]
    with pytest.raises(ValueError, match="read-only"):
        pose.quaternion[0] = 0.5
    with pytest.raises(ValueError, match="read-only"):
        pose.rotation_matrix[0, 0] = 0.5


def test_equality_is_up_to_the_sign_of_the_quaternion():
    a = cs.Pose([1, 2, 3], [1, 2, 3, 4])
    assert a == cs.Pose([1, 2, 3], [-1, -2, -3, -4])
    assert a == cs.Pose([1, 2, 3], [2, 4, 6, 8])
    assert a != cs.Pose([1, 2, 3.5], [1, 2, 3, 4])
    assert a != cs.Pose([1, 2, 3], [1, 2, 3, -4])
    assert a != "pose"


def test_to_dict_and_repr():
    pose = cs.Pose([1, 2, 3], [0, 0, 0, 2])
    assert pose.to_dict() == {"position": [1.0, 2.0, 3.0], "quaternion": [0.0, 0.0, 0.0, 1.0]}
    assert repr(pose) == "Pose(position=(1, 2, 3), quaternion=(0, 0, 0, 1))"


def test_canonical_quaternion_picks_one_sign_of_a_rotation():
    from cablestatics.pose import canonical_quaternion

    for q in (
        [-0.6, 0.0, 0.8, 0.0],
        [0.0, 0.0, -1.0, 0.0],
        [1e-14, -0.6, -0.8, 0.0],
        *random_quaternions(20),
    ):
        c = canonical_quaternion(q)
        first = next(v for v in c if abs(v) > 1e-12)
        assert first > 0
        assert np.array_equal(c, canonical_quaternion(-np.asarray(q)))
        same = cs.Pose([0, 0, 0], c).rotation_matrix
        assert np.allclose(same, cs.Pose([0, 0, 0], q).rotation_matrix, atol=1e-14)


def test_every_result_shows_one_sign_of_a_rotation():
    # solve and check agree on the sign, whichever sign the pose was given with.
    robot = cs.example("table3")
    for eq in cs.solve(robot, all=True, progress=False):
        assert next(v for v in eq.quaternion if abs(v) > 1e-12) > 0
        flipped = cs.check(robot, cs.Pose(eq.position, -eq.quaternion), eq.taut)
        np.testing.assert_allclose(flipped.quaternion, eq.quaternion, atol=1e-12)
        shown = flipped.to_dict()["quaternion"]
        assert next(v for v in shown if abs(v) > 1e-12) > 0
