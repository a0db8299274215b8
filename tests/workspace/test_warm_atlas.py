"""Warm starts along an atlas's grid: every point of a whole small grid, solved from its
neighbour's complete solution set, has the same equilibria as when solved cold, for positions
and for lengths, on generic robots and on robots with shared anchors or attach points."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

import cablestatics as cs
from cablestatics.workspace import length_grid, position_grid
from cablestatics.workspace.points import Spec, snake, solve_region


def _same_point_by_point(cold: dict, warm: dict) -> None:
    for name, values in cold.items():
        if name == "warm_started":
            continue
        if values.dtype.kind == "f":
            np.testing.assert_allclose(warm[name], values, rtol=1e-8, atol=1e-8, err_msg=name)
        else:
            np.testing.assert_array_equal(warm[name], values, err_msg=name)


def _both(robot: cs.Robot, grid, start_file=None) -> tuple[dict, dict]:
    region = tuple(slice(0, s) for s in grid.shape)
    cold = solve_region(Spec(robot=robot, grid=grid, start_file=start_file, warm=False), region)
    warm = solve_region(Spec(robot=robot, grid=grid, start_file=start_file, warm=True), region)
    return cold, warm


@pytest.mark.parametrize(
    ("name", "spec"),
    [("marionet3", "2.5:5:6,1.5:3.5:5,0.3:0.9:2"), ("table3", "1:3:4,3:5:4,5.5")],
)
def test_a_positions_grid_warm_has_the_equilibria_of_cold_solves(name, spec):
    robot = cs.example(name)
    grid = position_grid(spec, robot)
    cold, warm = _both(robot, grid)
    _same_point_by_point(cold, warm)
    assert (cold["warm_started"] == 0).all()
    # Every point but the first starts warm unless its neighbour's set was not complete.
    assert int(warm["warm_started"].sum()) >= grid.size - 1 - int((cold["n_failed"] > 0).sum())
    assert int(warm["n_solutions"].sum()) > 0


@pytest.mark.parametrize(
    ("name", "spec"),
    [
        ("table3", "7:8.5:5,9.5:10.5:4,9.5"),
        ("pulley3", "4.3:4.7:4,4.8:5.2:3,4.836"),
        ("eyelet4", "5.8:6.2:3,6.371,6.7:7.0:3,6.526"),
    ],
)
def test_a_lengths_grid_warm_has_the_equilibria_of_cold_solves(tmp_path, name, spec):
    robot = cs.example(name)
    grid = length_grid(spec, robot)
    start = tmp_path / "start.json"
    cs.prepare(robot, progress=False).save(start)
    cold, warm = _both(robot, grid, str(start))
    _same_point_by_point(cold, warm)
    assert (cold["warm_started"] == 0).all()
    assert int(warm["warm_started"].sum()) >= grid.size // 2, warm["warm_started"]
    assert int(warm["n_stable"].min()) >= 0


def test_the_snake_order_visits_every_point_once_each_next_to_the_one_before():
    for shape in [(1,), (4,), (3, 2), (2, 3, 4), (1, 5, 1)]:
        order = snake(shape)
        assert sorted(order) == sorted(np.ndindex(*shape))
        steps = [np.abs(np.subtract(a, b)).sum() for a, b in itertools.pairwise(order)]
        assert all(step == 1 for step in steps), (shape, order)
