"""Tilt, axis-angle and roll-pitch-yaw against scipy's rotations, on random and half-turn
orientations."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from cablestatics.orientation import axis_angle, roll_pitch_yaw, tilt

RNG = np.random.default_rng(20)
QUATERNIONS = [q / np.linalg.norm(q) for q in RNG.normal(size=(40, 4))]


def scipy_rotation(q: np.ndarray) -> Rotation:
    return Rotation.from_quat([q[1], q[2], q[3], q[0]])  # scipy puts the scalar last


@pytest.mark.parametrize("q", QUATERNIONS)
def test_axis_angle_is_scipys_rotation_vector(q):
    angle, axis = axis_angle(q)
    vector = scipy_rotation(q).as_rotvec()
    assert 0.0 <= angle <= 180.0
    assert np.radians(angle) == pytest.approx(np.linalg.norm(vector), abs=1e-12)
    assert axis * np.radians(angle) == pytest.approx(vector, abs=1e-12)
    assert axis_angle(-q)[0] == pytest.approx(angle, abs=1e-12)


@pytest.mark.parametrize("q", QUATERNIONS)
def test_roll_pitch_yaw_is_scipys_extrinsic_xyz(q):
    expected = scipy_rotation(q).as_euler("xyz", degrees=True)
    assert roll_pitch_yaw(q) == pytest.approx(expected, abs=1e-9)
    rebuilt = Rotation.from_euler("xyz", roll_pitch_yaw(q), degrees=True)
    assert rebuilt.as_matrix() == pytest.approx(scipy_rotation(q).as_matrix(), abs=1e-12)


@pytest.mark.parametrize("q", QUATERNIONS)
@pytest.mark.parametrize("gravity", [(0, 0, -1), (0, 0, 1), (1, 2, -3)])
def test_tilt_is_the_angle_the_vertical_turns_through(q, gravity):
    down = np.asarray(gravity, float) / np.linalg.norm(gravity)
    turned = scipy_rotation(q).apply(down)
    expected = np.degrees(np.arccos(np.clip(turned @ down, -1.0, 1.0)))
    assert tilt(q, gravity) == pytest.approx(expected, abs=1e-9)
    about_vertical = Rotation.from_rotvec(0.7 * down)
    spun = about_vertical * scipy_rotation(q)
    w_last = spun.as_quat()
    assert tilt([w_last[3], *w_last[:3]], gravity) == pytest.approx(expected, abs=1e-9)


def test_a_half_turn_reads_as_180_degrees_about_a_unit_axis():
    """The paper's Euler parameters explode at a half-turn (e0 -> 0); these do not, and the
    two signs of a half-turn print one axis."""
    for w in (0.0, 1e-13, -1e-13, 1e-10):
        q = np.array([w, -0.6, 0.8, 0.0])
        angle, axis = axis_angle(q)
        assert angle == pytest.approx(180.0, abs=1e-7)
        assert axis == pytest.approx([0.6, -0.8, 0.0], abs=1e-9)
        assert axis_angle(-q)[1] == pytest.approx(axis, abs=1e-9)
    assert axis_angle([1.0, 0.0, 0.0, 0.0]) == (0.0, None)


def test_gimbal_lock_still_rebuilds_the_rotation():
    for pitch in (90.0, -90.0):
        rotation = Rotation.from_euler("xyz", [30.0, pitch, 50.0], degrees=True)
        x, y, z, w = rotation.as_quat()
        rpy = roll_pitch_yaw([w, x, y, z])
        assert rpy[1] == pytest.approx(pitch, abs=1e-6)
        rebuilt = Rotation.from_euler("xyz", rpy, degrees=True)
        assert rebuilt.as_matrix() == pytest.approx(rotation.as_matrix(), abs=1e-6)
