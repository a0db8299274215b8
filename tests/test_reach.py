"""Why no equilibrium is feasible (``cablestatics.reach``), checked against the solver: a pair
called unreachable is never taut together in any real equilibrium, and the counted reasons
are those of each equilibrium."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

import cablestatics as cs
from cablestatics.reach import unreachable_pairs, why_none_is_feasible

RNG = np.random.default_rng(7)


@pytest.mark.parametrize("scale", [0.15, 0.4, 0.55, 0.7, 1.0])
def test_an_unreachable_pair_is_never_taut_together(scale):
    robot = cs.example("table3")
    short = robot.with_lengths(robot.lengths * scale * RNG.uniform(0.9, 1.1, size=3))
    pairs = {p.cables for p in unreachable_pairs(short)}
    found = cs.solve(short, all=True)
    taut_together = {pair for eq in found for pair in itertools.combinations(sorted(eq.taut), 2)}
    assert not pairs & taut_together
    if scale == 1.0:
        assert not pairs and found.feasible()


def test_the_reasons_are_each_equilibriums_own():
    robot = cs.example("table3").with_lengths([4.0, 5.0, 5.0])
    found = cs.solve(robot, all=True)
    assert len(found) > 0 and not found.feasible()
    line = why_none_is_feasible(robot, found.equilibria)
    assert line.startswith("cables that cannot be taut together: 1,3 (anchors 12 apart")
    assert f"each of the {len(found)} equilibria found" in line
    for eq in found:
        check = cs.check(robot, eq.pose, taut=eq.taut)
        stretched = [
            i for i in range(3) if i not in eq.taut and check.distances[i] > robot.lengths[i]
        ]
        pushing = [i for i in eq.taut if check.tensions[i] < 0]
        assert stretched or pushing


def test_the_command_line_says_which_cables_cannot_reach(runner):
    code, out, err = runner(["solve", "table3", "--lengths", "1,1,1"])
    assert code == 0, err
    assert out.splitlines()[1].startswith(
        "no equilibrium is feasible: no two cables can be taut together: 1,2 (anchors 10 apart,"
    )
    assert "stretches a slack cable" in out
