"""check() and CheckResult: tensions, matrices of eqs. 18-20, taut cables, JSON layout."""

from __future__ import annotations

import dataclasses
import json

import numpy as np
import pytest

import cablestatics as cs

T3_POSITION = [2.931333, 4.076890, 6.045191]
T3_EULER = [1, -3.355398, 0.542536, 1.711023]
T3_ROW6 = ([3.024095, 4.730974, 3.301921], [1, 0.543433, -0.145506, 0.569622])


def skew(v: np.ndarray) -> np.ndarray:
    return np.array([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])


@pytest.fixture(scope="module")
def table3() -> cs.Robot:
    return cs.example("table3")


@pytest.fixture(scope="module")
def stable(table3) -> cs.CheckResult:
    return cs.check(table3, cs.Pose.from_euler_parameters(T3_POSITION, T3_EULER))


def test_published_stable_equilibrium(stable):
    assert stable.taut == [0, 1, 2]
    np.testing.assert_allclose(stable.tensions, [5.26, 5.11, 5.81], atol=0.01)
    np.testing.assert_allclose(stable.cable_lengths, [7.5, 10, 9.5])
    np.testing.assert_allclose(stable.distances, [7.5, 10, 9.5], rtol=1e-6)
    assert stable.residual < 1e-5
    assert stable.equilibrium and stable.feasible and stable.stable
    assert stable.stability == ">"
    assert stable.eigenvalues.shape == (3,)
    assert np.all(stable.eigenvalues > 0)
    assert np.all(np.diff(stable.eigenvalues) >= 0)
    assert stable.stretched == []
    assert stable.robot_name == "Table III 3-3 robot"
    assert stable.cable_names == ("1", "2", "3")


def test_matrices_follow_equations_18_to_20(table3, stable):
    rot = stable.pose.rotation_matrix
    x = stable.position
    hess = np.zeros((6, 6))
    rows = []
    for i in range(3):
        r = rot @ table3.attach[i]
        s = x + r - table3.anchors[i]
        lam = stable.tensions[i] / np.linalg.norm(s)  # cable force tau_i s_i / |s_i|
        rt, xa = skew(r), skew(x - table3.anchors[i])
        hess += lam * np.block([[np.eye(3), -rt], [rt, 0.5 * (rt @ xa + xa @ rt)]])
        rows.append(np.concatenate([s, np.cross(r, s)]))
    h_scale = np.abs(hess).max()
    np.testing.assert_allclose(stable.hessian, hess, atol=1e-9 * h_scale)
    jac = np.array(rows)
    np.testing.assert_allclose(stable.jacobian, jac, atol=1e-9 * np.abs(jac).max())
    basis = stable.null_space
    assert basis.shape == (6, 3)
    np.testing.assert_allclose(stable.jacobian @ basis, 0, atol=1e-9 * np.abs(jac).max())
    assert np.linalg.matrix_rank(basis) == 3
    reduced = basis.T @ stable.hessian @ basis
    np.testing.assert_allclose(stable.reduced_hessian, reduced, atol=1e-9 * h_scale)
    np.testing.assert_allclose(
        stable.eigenvalues, np.linalg.eigvalsh(stable.reduced_hessian), rtol=1e-9, atol=1e-12
    )
    assert stable.length_scale > 0


def test_residual_is_the_unbalanced_wrench(table3, stable):
    weight = table3.weight
    assert np.linalg.norm(stable.force_residual) <= stable.residual * weight * (1 + 1e-12)
    bound = stable.residual * weight * stable.length_scale * (1 + 1e-12)
    assert np.linalg.norm(stable.moment_residual) <= bound


def test_unstable_published_equilibrium(table3):
    res = cs.check(table3, cs.Pose.from_euler_parameters(*T3_ROW6))
    np.testing.assert_allclose(res.tensions, [5.90, 7.83, 9.56], atol=0.01)
    assert res.stability == "<"
    assert res.feasible
    assert not res.stable


def test_planar_class_for_a_two_cable_robot():
    """Table II row 1 (Fig. 5 robot, theta = 0): planar > but spatial >= (free roll)."""
    res = cs.check(cs.example("fig5"), cs.Pose([2.5, 0, 6.32456]))
    assert res.taut == [0, 1]
    np.testing.assert_allclose(res.tensions, [5.14, 5.14], atol=0.01)
    assert res.stability == ">="
    assert res.planar_stability == ">"
    assert res.planar_eigenvalues is not None
    assert np.all(res.planar_eigenvalues > 0)
    assert res.eigenvalues.shape == (4,)
    assert not res.stable


def test_slack_and_stretched_cables(table3):
    pose = cs.Pose.from_euler_parameters(T3_POSITION, T3_EULER)
    longer = cs.check(table3.with_lengths([7.5, 10, 9.8]), pose)
    assert longer.taut == [0, 1]
    assert longer.tensions[2] == 0.0
    assert longer.stretched == []
    shorter = cs.check(table3.with_lengths([7.5, 10, 9.0]), pose, taut=[0, 1])
    assert shorter.stretched == [2]
    assert not shorter.feasible
    assert not shorter.stable


def test_taut_can_be_indices_or_a_mask(table3, stable):
    pose = stable.pose
    by_mask = cs.check(table3, pose, taut=np.array([True, True, True]))
    unordered = cs.check(table3, pose, taut=(2, 0, 1))
    for res in (by_mask, unordered):
        assert res.taut == [0, 1, 2]
        np.testing.assert_allclose(res.tensions, stable.tensions, rtol=1e-12)
    partial = cs.check(table3, pose, taut=[True, False, True])
    assert partial.taut == [0, 2]
    assert partial.tensions[1] == 0.0


@pytest.mark.parametrize(
    ("taut", "message"),
    [
        ([0, 3], "taut cable index 3 is out of range for 3 cables (0-based)"),
        ([-1], "taut cable index -1 is out of range for 3 cables (0-based)"),
        ([1, 1], "taut cable indices repeat: [1, 1]"),
        ([0.5], "taut must be cable indices (0-based integers) or a boolean mask"),
        (3, "taut must be cable indices (0-based integers) or a boolean mask"),
        ([True, False], "taut mask must have shape (3,), got (2,)"),
    ],
)
def test_invalid_taut(table3, stable, taut, message):
    with pytest.raises(cs.InputError) as info:
        cs.check(table3, stable.pose, taut=taut)
    assert str(info.value) == message


def test_taut_by_length_needs_lengths():
    robot = cs.Robot(
        [[0, 0, 0], [5, 0, 0]], [[-1, 0, 0], [1, 0, 0]], weight=10.0, gravity=(0, 0, 1)
    )
    with pytest.raises(cs.RobotError, match="robot has no cable lengths"):
        cs.check(robot, cs.Pose([2.5, 0, 6.32456]))
    res = cs.check(robot, cs.Pose([2.5, 0, 6.32456]), taut=[0, 1])
    np.testing.assert_allclose(res.cable_lengths, res.distances)
    np.testing.assert_allclose(res.tensions, [5.14, 5.14], atol=0.01)


def test_pose_as_a_pair(table3, stable):
    res = cs.check(table3, (T3_POSITION, T3_EULER))
    np.testing.assert_allclose(res.tensions, stable.tensions, rtol=1e-12)
    with pytest.raises(cs.InputError, match="pose must be"):
        cs.check(table3, T3_POSITION)  # type: ignore[arg-type]


def test_robot_must_be_a_robot(stable):
    with pytest.raises(cs.InputError, match=r"robot must be a cablestatics\.Robot"):
        cs.check("table3", stable.pose)  # type: ignore[arg-type]


def test_to_dict_is_the_json_layout(stable):
    d = stable.to_dict()
    assert list(d)[:3] == ["kind", "robot_name", "cable_names"]
    assert (d["kind"], d["robot_name"], d["cable_names"]) == (
        "check",
        "Table III 3-3 robot",
        ["1", "2", "3"],
    )
    assert list(d)[3:22] == [
        "taut",
        "taut_names",
        "position",
        "quaternion",
        "tensions",
        "cable_lengths",
        "stability",
        "eigenvalues",
        "planar_stability",
        "feasible",
        "stable",
        "certified",
        "multiplicity",
        "family",
        "distances",
        "residual",
        "equilibrium",
        "planar_eigenvalues",
        "stretched",
    ]
    assert json.loads(json.dumps(d, allow_nan=False)) == d
    assert d["taut_names"] == ["1", "2", "3"]
    assert d["taut"] == [0, 1, 2]
    assert d["certified"] is None and d["multiplicity"] == 1 and d["family"] is None
    assert d["stability"] == ">" and d["stable"] is True and d["equilibrium"] is True
    assert d["planar_stability"] is None and d["planar_eigenvalues"] is None
    assert set(d["residual"]) == {"force", "moment", "relative"}
    assert len(d["residual"]["force"]) == 3 and len(d["residual"]["moment"]) == 3
    assert d["residual"]["relative"] == stable.residual
    assert [round(t, 2) for t in d["tensions"]] == [5.26, 5.11, 5.81]
    assert d["quaternion"] == pytest.approx(stable.quaternion.tolist())
    assert all(isinstance(v, float) for v in d["eigenvalues"])


def test_result_is_immutable_and_readable(stable):
    with pytest.raises(dataclasses.FrozenInstanceError):
        stable.stability = "<"  # type: ignore[misc]
    with pytest.raises(ValueError, match="read-only"):
        stable.tensions[0] = 1.0
    text = repr(stable)
    assert text.startswith("CheckResult(stability='>', planar_stability=None, stable=True")
    assert "tensions=(5.261, 5.114, 5.813)" in text
