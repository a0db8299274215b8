"""A statically indeterminate pose (docs/dgp.md): the square platform hanging level under a
square base from four equal cables. The vertices of its tension polytope are checked against
linear programs over the admissible distributions, built here from the geometry alone."""

import numpy as np
import pytest

import cablestatics as cs

scipy_optimize = pytest.importorskip("scipy.optimize")

BASE, PLATFORM, RHO, WEIGHT = 4.25, 0.5, 7.0, 10.0
CORNERS = np.array([[1, 1], [-1, 1], [-1, -1], [1, -1]], dtype=float)


@pytest.fixture(scope="module")
def level():
    anchors = np.column_stack([BASE * CORNERS, np.zeros(4)])
    attach = np.column_stack([PLATFORM * CORNERS, np.zeros(4)])
    robot = cs.Robot(anchors, attach, WEIGHT, lengths=[RHO] * 4)
    h = np.sqrt(RHO**2 - 2 * (BASE - PLATFORM) ** 2)
    result = cs.solve(robot, method="homotopy")
    found = [
        eq
        for eq in result
        if np.allclose(eq.position, [0, 0, -h], atol=1e-6) and abs(abs(eq.quaternion[0]) - 1) < 1e-9
    ]
    assert len(found) == 1, "the level pose is listed once"
    eq = found[0]
    # Wrench of a unit tension in each cable: the direction from B_i to A_i, and its moment
    # about G.
    b = np.column_stack([PLATFORM * CORNERS, np.zeros(4)]) + eq.position
    u = anchors - b
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    wrenches = np.vstack([u.T, np.cross(b - eq.position, u).T])
    load = np.array([0, 0, WEIGHT, 0, 0, 0])
    return eq, wrenches, load, h


def lp(objective, wrenches, load):
    """The optimum of `objective . t` over the tensions t >= 0 with `wrenches t = load`."""
    res = scipy_optimize.linprog(
        objective, A_eq=wrenches, b_eq=load, bounds=[(0, None)] * 4, method="highs"
    )
    assert res.status == 0, res.message
    return res.fun


def test_the_level_pose_is_a_stable_equilibrium_at_every_distribution(level):
    eq, wrenches, load, _ = level
    assert eq.taut == [0, 1, 2, 3]
    assert eq.equilibrium and eq.feasible and eq.stable
    assert eq.stable_distributions == "every"
    assert eq.vertex_stability == [">"] * len(eq.tension_vertices)
    # The listed tensions balance the weight to round-off.
    assert np.abs(wrenches @ eq.tensions - load).max() < 1e-12 * WEIGHT


def test_the_range_is_that_of_the_linear_programs(level):
    eq, wrenches, load, h = level
    for i in range(4):
        e = np.eye(4)[i]
        low, high = lp(e, wrenches, load), -lp(-e, wrenches, load)
        assert eq.tension_range[i] == pytest.approx([low, high], abs=1e-9 * WEIGHT)
    # Two opposite cables alone: each carries Q rho / (2 h).
    assert eq.tension_range[:, 1] == pytest.approx([WEIGHT * RHO / (2 * h)] * 4, rel=1e-12)


def test_the_vertices_are_admissible_and_every_linear_optimum_is_at_one(level):
    eq, wrenches, load, _ = level
    vertices = eq.tension_vertices
    assert vertices.shape == (2, 4)
    for v in vertices:
        assert v.min() >= 0
        assert np.abs(wrenches @ v - load).max() < 1e-12 * WEIGHT
    rng = np.random.default_rng(0)
    for _ in range(20):
        c = rng.normal(size=4)
        assert (vertices @ c).min() == pytest.approx(lp(c, wrenches, load), abs=1e-9 * WEIGHT)
