"""classify_batch: agreement with check, shapes, broadcasting and input errors."""

from __future__ import annotations

import numpy as np
import pytest

import cablestatics as cs

TABLE3_ROWS = [
    ([2.931333, 4.076890, 6.045191], [1, -3.355398, 0.542536, 1.711023], ">"),
    ([1.680460, 3.574305, 5.560548], [1, -4.222022, -5.904163, -0.471928], "<>"),
    ([1.399261, 3.279485, 5.531283], [1, -1.165850, -1.273125, -1.006600], "<>"),
    ([1.815931, 4.302219, 5.551637], [1, -0.548350, -0.487719, -1.210596], "<>"),
    ([3.523134, 5.532024, 5.262678], [1, -0.504474, 2.590310, -1.247955], "<>"),
    ([3.024095, 4.730974, 3.301921], [1, 0.543433, -0.145506, 0.569622], "<"),
]


def random_configurations(robot: cs.Robot, count: int, seed: int):
    rng = np.random.default_rng(seed)
    scale = robot.characteristic_length
    positions = robot.anchors.mean(axis=0) + rng.uniform(-scale, scale, size=(count, 3))
    positions[:, 2] = np.abs(positions[:, 2])
    quaternions = rng.normal(size=(count, 4))
    taut = rng.random((count, robot.n_cables)) < 0.6
    taut[np.arange(count), rng.integers(robot.n_cables, size=count)] = True
    return positions, quaternions, taut


def six_cable_robot() -> cs.Robot:
    """Six cables, irregular (points on conics would make the design architecturally singular)."""
    anchors = [[0, 0, 0], [6, 0, 0.5], [8, 5, 0], [3, 9, -0.5], [-2, 6, 0.3], [-1, 2, 1]]
    attach = [[1, 0, 0], [0, 1, 0], [0, 0, 1], [-1, 0.5, 0], [0.3, -1, 0.2], [0.5, 0.5, -0.7]]
    return cs.Robot(anchors, attach, weight=3.0, gravity=(0, 0, 1), lengths=[6.0] * 6, name="six")


def test_stability_classes():
    assert cs.STABILITY_CLASSES == (">", ">=", "<", "<=", "<>", "rigid")


def test_published_table3_rows():
    robot = cs.example("table3")
    positions = [row[0] for row in TABLE3_ROWS]
    quaternions = [row[1] for row in TABLE3_ROWS]
    b = cs.classify_batch(robot, positions, quaternions, [True, True, True])
    assert b.stability.tolist() == [row[2] for row in TABLE3_ROWS]
    assert b.stable.tolist() == [True, False, False, False, False, False]
    assert b.feasible.tolist() == [True] * 6
    assert np.all(b.residual < 1e-4)
    assert b.min_eigenvalue[0] > 0
    assert np.all(b.min_eigenvalue[1:] < 0)


@pytest.mark.parametrize(
    "robot",
    [cs.example("fig4"), cs.example("table3"), cs.example("table4"), six_cable_robot()],
    ids=["fig4", "table3", "table4", "six"],
)
def test_agrees_with_check_on_many_configurations(robot):
    positions, quaternions, taut = random_configurations(robot, 300, seed=robot.n_cables)
    b = cs.classify_batch(robot, positions, quaternions, taut)
    assert len(b) == 300
    for k in range(300):
        res = cs.check(robot, cs.Pose(positions[k], quaternions[k]), taut=taut[k])
        assert b.stability[k] == res.stability, k
        assert cs.STABILITY_CLASSES[b.code[k]] == res.stability
        assert b.feasible[k] == res.feasible, k
        assert b.stable[k] == res.stable, k
        assert b.residual[k] == pytest.approx(res.residual, rel=1e-6, abs=1e-12)
        if res.eigenvalues.size:
            scale = max(1.0, float(np.abs(res.eigenvalues).max()))
            assert b.min_eigenvalue[k] == pytest.approx(res.eigenvalues[0], abs=1e-9 * scale)


def test_six_taut_cables_are_rigid():
    robot = six_cable_robot()
    positions, quaternions, _ = random_configurations(robot, 20, seed=1)
    b = cs.classify_batch(robot, positions, quaternions, np.ones(6, dtype=bool))
    assert set(b.stability.tolist()) == {"rigid"}
    assert np.all(b.code == cs.STABILITY_CLASSES.index("rigid"))


def test_output_shapes_and_dtypes():
    robot = cs.example("table3")
    positions, quaternions, taut = random_configurations(robot, 17, seed=3)
    b = cs.classify_batch(robot, positions, quaternions, taut)
    assert b.code.shape == b.min_eigenvalue.shape == b.feasible.shape == (17,)
    assert b.stable.shape == b.residual.shape == b.stability.shape == (17,)
    assert b.code.dtype == np.uint8
    assert b.min_eigenvalue.dtype == b.residual.dtype == np.float64
    assert b.feasible.dtype == b.stable.dtype == np.bool_
    assert set(b.stability.tolist()) <= set(cs.STABILITY_CLASSES)
    assert np.all(b.stable <= b.feasible)
    assert sum(b.counts().values()) == 17


def test_taut_once_equals_taut_per_row():
    robot = cs.example("table4")
    positions, quaternions, _ = random_configurations(robot, 50, seed=4)
    mask = np.array([True, False, True, True])
    once = cs.classify_batch(robot, positions, quaternions, mask)
    rows = cs.classify_batch(robot, positions, quaternions, np.tile(mask, (50, 1)))
    for field in ("code", "min_eigenvalue", "feasible", "stable", "residual"):
        np.testing.assert_array_equal(getattr(once, field), getattr(rows, field))


def test_one_orientation_or_one_position_for_all_rows():
    robot = cs.example("table3")
    positions = [row[0] for row in TABLE3_ROWS]
    q = TABLE3_ROWS[0][1]
    shared_q = cs.classify_batch(robot, positions, q, [True] * 3)
    tiled = cs.classify_batch(robot, positions, [q] * 6, [True] * 3)
    np.testing.assert_array_equal(shared_q.code, tiled.code)
    np.testing.assert_array_equal(shared_q.residual, tiled.residual)
    shared_x = cs.classify_batch(robot, TABLE3_ROWS[0][0], [r[1] for r in TABLE3_ROWS], [True] * 3)
    assert len(shared_x) == 6
    assert shared_x.stability[0] == ">"


def test_matches_check_for_unnormalised_quaternions():
    robot = cs.example("table3")
    position, euler, _ = TABLE3_ROWS[0]
    scaled = cs.classify_batch(robot, [position] * 2, [euler, np.array(euler) * -3], [True] * 3)
    assert scaled.stability.tolist() == [">", ">"]
    assert scaled.residual[0] == pytest.approx(scaled.residual[1], rel=1e-9, abs=1e-15)


@pytest.mark.parametrize(
    ("positions", "quaternions", "taut", "message"),
    [
        (np.zeros((4, 2)), np.ones((4, 4)), [True] * 3, r"positions must have shape \(N, 3\)"),
        (np.zeros((4, 3)), np.ones((4, 3)), [True] * 3, r"quaternions must have shape \(N, 4\)"),
        (np.zeros((4, 3)), np.ones((5, 4)), [True] * 3, r"same number of rows, got 4 and 5"),
        (np.zeros((4, 3)), np.ones((4, 4)), [True] * 2, r"taut must have shape \(4, 3\) or \(3,\)"),
        (np.zeros((4, 3)), np.ones((4, 4)), np.ones((3, 3), bool), r"taut must have shape"),
        (np.zeros((4, 3)), np.ones((4, 4)), [1, 1, 1], r"taut must be a boolean mask"),
        ([["a", 0, 0]], np.ones((1, 4)), [True] * 3, r"positions must be numbers"),
    ],
)
def test_input_errors(positions, quaternions, taut, message):
    with pytest.raises(cs.InputError, match=message):
        cs.classify_batch(cs.example("table3"), positions, quaternions, taut)


def test_repr_and_counts():
    robot = cs.example("table3")
    b = cs.classify_batch(
        robot, [r[0] for r in TABLE3_ROWS], [r[1] for r in TABLE3_ROWS], [True] * 3
    )
    assert b.counts() == {">": 1, "<": 1, "<>": 4}
    assert repr(b) == "BatchStability(N=6, stable=1, feasible=6, classes={'>': 1, '<': 1, '<>': 4})"
