"""``cs.inverse_two_cable``: the four cases of the paper's section IV-B on the paper's robots, the
lines of solutions of Fig. 3(a)-(b), and round trips through the direct problem."""

from __future__ import annotations

import doctest
import importlib
import math

import numpy as np
import pytest

import cablestatics as cs

TWO_PI = 2.0 * math.pi


def angle_gap(a: float, b: float) -> float:
    return abs((a - b + math.pi) % TWO_PI - math.pi)


def same_pose(a: cs.CheckResult, b: cs.CheckResult, tol: float = 1e-8) -> bool:
    return bool(
        np.allclose(a.position, b.position, atol=tol)
        and np.allclose(a.pose.rotation_matrix, b.pose.rotation_matrix, atol=tol)
    )


@pytest.fixture(scope="module")
def fig4() -> cs.Robot:
    return cs.example("fig4")


@pytest.fixture(scope="module")
def table1(fig4) -> list[cs.Equilibrium]:
    """Table I rows 1-12, as the direct problem computes them from the lengths."""
    return [eq for eq in cs.solve(fig4, all=True) if eq.taut == [0, 1]]


def assert_solution(eq: cs.Equilibrium, mode: str, theta: float) -> None:
    """A solution of the inverse problem: an equilibrium at the assigned orientation with both
    cables at the computed lengths."""
    assert eq.mode == mode
    assert angle_gap(eq.theta, theta) < 1e-9
    assert eq.taut == [0, 1]
    assert eq.equilibrium and eq.residual < 1e-9
    np.testing.assert_allclose(eq.cable_lengths, eq.distances, rtol=1e-12)


# --- Case 1: orientation and x ---------------------------------------------------------------


def test_orientation_and_x_give_z(fig4, table1):
    assert len(table1) == 12
    for row in table1:
        res = cs.inverse_two_cable(fig4, mode=row.mode, theta=row.theta, x=row.plane_position[0])
        assert res.families == []
        (eq,) = res.solutions
        assert_solution(eq, row.mode, row.theta)
        np.testing.assert_allclose(eq.plane_position, row.plane_position, atol=1e-9)
        np.testing.assert_allclose(eq.cable_lengths, [6.5, 6.5], rtol=1e-9)
        np.testing.assert_allclose(eq.tensions, row.tensions, atol=1e-7)
        assert (eq.stability, eq.planar_stability) == (row.stability, row.planar_stability)
        assert (eq.feasible, eq.stable) == (row.feasible, row.stable)


# --- Case 2: orientation and z ---------------------------------------------------------------


def test_orientation_and_z_give_up_to_two_x(fig4, table1):
    for row in table1:
        z = row.plane_position[1]
        res = cs.inverse_two_cable(fig4, mode=row.mode, theta=row.theta, z=z)
        assert 1 <= len(res) <= 2
        for eq in res:
            assert_solution(eq, row.mode, row.theta)
            assert eq.plane_position[1] == pytest.approx(z, abs=1e-9)
        hits = [eq for eq in res if same_pose(eq, row)]
        assert len(hits) == 1
        np.testing.assert_allclose(hits[0].cable_lengths, [6.5, 6.5], rtol=1e-9)


# --- Case 3: orientation and an approximate position -----------------------------------------


def eq26_curve(frame: cs.TwoCableFrame, mode: str, theta: float, xs: np.ndarray) -> np.ndarray:
    """Points of the conic p1 = 0 (eq. 26) at a fixed orientation: p1 is linear in z."""
    c, s = math.cos(theta), math.sin(theta)
    rot = np.array([[c, s], [-s, c]]) if mode == "I" else np.array([[c, s], [s, -c]])
    (r1x, r1z), (r2x, r2z) = rot @ frame.b[0], rot @ frame.b[1]
    r21x, r21z = r2x - r1x, r2z - r1z
    a2x, a2z = frame.a2
    slope = r21x * xs + a2x * r1x
    rest = (
        -r21z * xs**2
        + (r1z * r2x - r1x * r2z + a2x * r21z - a2z * r2x) * xs
        + r1x * (a2x * r2z - a2z * r2x)
    )
    return np.column_stack([xs, -rest / slope])


@pytest.mark.parametrize("k", [0, 4, 7])
@pytest.mark.parametrize("shift", [(0.3, -0.2), (-1.0, 0.5), (0.0, 0.0)])
def test_orientation_and_target_give_the_nearest_equilibrium(fig4, table1, k, shift):
    row = table1[k]
    target = row.plane_position + np.array(shift)
    res = cs.inverse_two_cable(fig4, mode=row.mode, theta=row.theta, target=tuple(target))
    assert 1 <= len(res) <= 4
    for eq in res:
        assert_solution(eq, row.mode, row.theta)
    gaps = [float(np.linalg.norm(eq.plane_position - target)) for eq in res]
    frame = cs.two_cable_frame(fig4)
    curve = eq26_curve(frame, row.mode, row.theta, np.linspace(-30, 30, 600_001))
    nearest = float(np.min(np.linalg.norm(curve - target, axis=1)))
    assert min(gaps) <= nearest + 1e-6
    for eq in res:  # on the conic p1 = 0
        on_curve = eq26_curve(frame, row.mode, row.theta, eq.plane_position[:1])[0]
        np.testing.assert_allclose(on_curve, eq.plane_position, atol=1e-7)
    if shift == (0.0, 0.0):
        assert any(same_pose(eq, row) for eq in res)


# --- Case 4: position ------------------------------------------------------------------------


def test_position_gives_up_to_eight_orientations(fig4, table1):
    for row in table1[:6]:
        x, z = row.plane_position
        both = cs.inverse_two_cable(fig4, x=x, z=z)
        assert 1 <= len(both) <= 8
        assert both.families == []
        for eq in both:
            assert_solution(eq, eq.mode, eq.theta)
            np.testing.assert_allclose(eq.plane_position, [x, z], atol=1e-9)
        hits = [eq for eq in both if same_pose(eq, row)]
        assert len(hits) == 1
        np.testing.assert_allclose(hits[0].cable_lengths, [6.5, 6.5], rtol=1e-9)
        for mode in ("I", "II"):
            one = cs.inverse_two_cable(fig4, mode=mode, x=x, z=z)
            assert len(one) <= 4
            assert all(eq.mode == mode for eq in one)
            assert len(one) == sum(eq.mode == mode for eq in both)


def test_position_with_x_at_an_anchor_includes_the_one_cable_configuration(fig4):
    # Table I row 13: G = (5, 5) below A2 (x = a2x), cable 2 vertical with the whole load.
    res = cs.inverse_two_cable(fig4, x=5.0, z=5.0)
    hanging = [
        eq
        for eq in res
        if eq.mode == "II"
        and angle_gap(eq.theta, math.pi / 2) < 1e-9
        and abs(eq.tensions[0]) < 1e-9
    ]
    assert len(hanging) == 1
    assert hanging[0].tensions[1] == pytest.approx(10.0, abs=1e-9)
    assert hanging[0].cable_lengths[1] == pytest.approx(6.5, abs=1e-9)


# --- Fig. 3: lines of solutions --------------------------------------------------------------


def fig3_robot(b1: list[float], b2: list[float]) -> cs.Robot:
    """The robots of Fig. 3: a2x = 4, a2z = 1; at theta = 0 (mode I) r_i = b'_i."""
    return cs.Robot([[0, 0, 0], [4, 0, 1]], [b1, b2], weight=10, gravity=(0, 0, 1), name="fig3")


def test_fig3a_vertical_line():
    # r2x = -r1x = 1, r1z = -0.5, r2z = 0, x = 2: A1A2 parallel to B1B2.
    robot = fig3_robot([-1, 0, -0.5], [1, 0, 0])
    res = cs.inverse_two_cable(robot, mode="I", theta=0.0, x=2.0)
    assert res.solutions == []
    (family,) = res.families
    assert family.kind == "vertical line"
    assert (family.mode, family.theta, family.x, family.z) == ("I", 0.0, 2.0, None)
    assert family.description
    # Every pose on the line is an equilibrium with both cables pulling (feasible all along).
    for z in np.linspace(1.5, 10.0, 18):
        state = cs.check(robot, cs.Pose([2.0, 0.0, z]), taut=[0, 1])
        assert state.residual < 1e-12
        assert np.all(state.tensions > 0)
    # Off the line, the only root of eq. (26) puts both cables on the line A1A2, which cannot
    # carry a vertical load: no equilibrium.
    frame = cs.two_cable_frame(robot)
    for x in (1.0, 2.5, 3.0):
        ((_, z),) = eq26_curve(frame, "I", 0.0, np.array([x]))
        state = cs.check(robot, cs.Pose([x, 0.0, z]), taut=[0, 1])
        assert not state.equilibrium and state.residual > 0.1
        res = cs.inverse_two_cable(robot, mode="I", theta=0.0, x=x)
        assert res.solutions == [] and res.families == []


def test_fig3b_horizontal_line():
    # r1x = 0, r2x = 1.5, r2z = r1z = -0.5, z = 1.5: B1, B2 and A2 on a horizontal line, G below B1.
    robot = fig3_robot([0, 0, -0.5], [1.5, 0, -0.5])
    res = cs.inverse_two_cable(robot, mode="I", theta=0.0, z=1.5)
    assert res.solutions == []
    (family,) = res.families
    assert family.kind == "horizontal line"
    assert (family.mode, family.theta, family.x, family.z) == ("I", 0.0, None, 1.5)
    for x in np.linspace(0.2, 2.3, 15):
        state = cs.check(robot, cs.Pose([x, 0.0, 1.5]), taut=[0, 1])
        assert state.residual < 1e-12
        assert np.all(state.tensions > 0)
    assert 1 <= len(cs.inverse_two_cable(robot, mode="I", theta=0.0, z=2.0).solutions) <= 2


# --- Round trips through the direct problem --------------------------------------------------


def tilted_robot() -> cs.Robot:
    return cs.Robot(
        [[1.0, -2.0, 8.0], [4.0, 3.0, 7.5]],
        [[-0.6, 0.3, 0.2], [0.5, -0.4, 0.1]],
        weight=7.0,
        gravity=(0.1, -0.2, -1.0),
        center_of_mass=(0.05, 0.1, -0.2),
        name="tilted",
    )


@pytest.mark.parametrize("robot_name", ["fig4", "tilted"])
def test_inverse_lengths_fed_to_the_direct_problem_recover_the_pose(robot_name):
    robot = cs.example("fig4") if robot_name == "fig4" else tilted_robot()
    queries = [
        {"mode": "I", "theta": 0.3, "x": 2.5},
        {"mode": "II", "theta": 2.0, "z": 5.0},
        {"mode": "I", "theta": 5.5, "target": (2.0, 6.0)},
        {"x": 2.0, "z": 5.5},
    ]
    checked = 0
    for query in queries:
        for eq in cs.inverse_two_cable(robot, **query):
            if np.any(eq.cable_lengths > 50):
                continue
            direct = cs.solve(robot, eq.cable_lengths, all=True)
            hits = [d for d in direct if same_pose(d, eq, 1e-7)]
            assert len(hits) == 1, query
            np.testing.assert_allclose(hits[0].tensions, eq.tensions, atol=1e-6)
            assert hits[0].stability == eq.stability
            checked += 1
    assert checked >= 6


# --- Input -----------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"theta": 1.0, "x": 2.0}, "an assigned theta needs the operation mode"),
        ({"mode": "I", "theta": 1.0}, "give exactly one of x, z or target"),
        ({"mode": "I", "theta": 1.0, "x": 1, "z": 2}, "exactly one of x, z or target, not x and z"),
        ({"target": (1, 2)}, "target needs the orientation"),
        ({"x": 1.0}, "or the position \\(x and z\\)"),
        ({}, "give the orientation"),
        ({"mode": "III", "x": 1, "z": 2}, 'mode must be "I" or "II"'),
        ({"mode": "I", "theta": math.inf, "x": 1}, "theta must be a finite number"),
        ({"mode": "I", "theta": 1, "target": (1, 2, 3)}, "target must be two numbers"),
        ({"x": "a", "z": 1}, "x must be a number"),
    ],
)
def test_bad_queries(fig4, kwargs, message):
    with pytest.raises(cs.InputError, match=message):
        cs.inverse_two_cable(fig4, **kwargs)


def test_scope_and_case_insensitive_mode(fig4, table1):
    with pytest.raises(cs.MethodError):
        cs.inverse_two_cable(cs.example("table3"), x=1.0, z=2.0)
    row = table1[0]
    res = cs.inverse_two_cable(fig4, mode="i", theta=row.theta, x=row.plane_position[0])
    assert res.query == {
        "mode": "I",
        "theta": row.theta,
        "x": row.plane_position[0],
        "z": None,
        "target": None,
    }
    data = res.to_dict()
    assert list(data) == ["kind", "robot", "query", "solutions", "families"]
    assert data["kind"] == "inverse" and data["robot"] == fig4.to_dict()
    assert data["solutions"][0]["number"] == 1
    assert data["solutions"][0]["mode"] == "I"
    assert "InverseResult('Fig. 4" in repr(res) and "1 solutions" in repr(res)


def test_docstring_examples():
    module = importlib.import_module("cablestatics.twocable.inverse")
    failures, tried = doctest.testmod(module, optionflags=doctest.NORMALIZE_WHITESPACE)
    assert tried > 0 and failures == 0
