"""Why lengths give no feasible equilibrium: cables that cannot reach each other, and what
makes each equilibrium found infeasible.

Two cables ``i`` and ``j`` cannot be taut together when their anchors are farther apart than
the cables and the platform between their attach points can span:
``|a_i - a_j| > rho_i + rho_j + |b_i - b_j|`` (the triangle inequality along
``a_i, B_i, B_j, a_j``). An equilibrium is infeasible when a slack cable is stretched (the
distance from its anchor to its attach point exceeds its length) or a taut cable pushes.

Examples
--------
>>> import cablestatics as cs
>>> short = cs.example("table3").with_lengths([1, 1, 1])
>>> [(p.cables, round(p.apart, 3), round(p.reach, 3)) for p in unreachable_pairs(short)]
[((0, 1), 10.0, 3.414), ((0, 2), 12.0, 3.414), ((1, 2), 15.62, 3.414)]
>>> print(why_none_is_feasible(short, cs.solve(short, all=True).equilibria))
... # doctest: +NORMALIZE_WHITESPACE
no two cables can be taut together: 1,2 (anchors 10 apart, reach 3.414), 1,3 (12, 3.414),
2,3 (15.62, 3.414); each of the 6 equilibria found stretches a slack cable (1 in 4, 2 in 4,
3 in 4)
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from .equilibrium import Equilibrium
from .errors import InputError
from .robot import Robot, require_robot
from .tolerances import DEFAULTS

__all__ = ["UnreachablePair", "unreachable_pairs", "why_none_is_feasible"]

#: Pairs a message lists by name; past that it gives the count.
LISTED_PAIRS = 6


@dataclass(frozen=True)
class UnreachablePair:
    """Two cables (0-based indices) that cannot be taut together: their anchors are ``apart``,
    farther than the ``reach`` of their lengths and the platform between their attach points."""

    cables: tuple[int, int]
    apart: float
    reach: float


def unreachable_pairs(robot: Robot) -> list[UnreachablePair]:
    """The pairs of cables that cannot be taut together at the robot's lengths.

    Raises
    ------
    InputError
        If the robot has no lengths.
    """
    require_robot(robot)
    lengths = robot.lengths
    if lengths is None:
        raise InputError("the robot has no cable lengths")
    anchors, attach = robot.anchors, robot.attach
    pairs = []
    for i, j in itertools.combinations(range(robot.n_cables), 2):
        apart = float(np.linalg.norm(anchors[i] - anchors[j]))
        reach = float(lengths[i] + lengths[j] + np.linalg.norm(attach[i] - attach[j]))
        if apart > reach * (1.0 + DEFAULTS["length_tol"]):
            pairs.append(UnreachablePair((i, j), apart, reach))
    return pairs


def _counted(names: Sequence[str], counts: dict[int, int]) -> str:
    return ", ".join(f"{names[i]} in {counts[i]}" for i in sorted(counts))


def why_none_is_feasible(robot: Robot, equilibria: Sequence[Equilibrium]) -> str:
    """One line on why no equilibrium is feasible: the cables that cannot be taut together,
    and what makes each of ``equilibria`` (every real one found) infeasible."""
    names = robot.names
    parts = []
    pairs = unreachable_pairs(robot)
    if pairs:
        listed = [
            f"{names[p.cables[0]]},{names[p.cables[1]]} "
            + (
                f"(anchors {p.apart:.4g} apart, reach {p.reach:.4g})"
                if k == 0
                else f"({p.apart:.4g}, {p.reach:.4g})"
            )
            for k, p in enumerate(pairs[:LISTED_PAIRS])
        ]
        if len(pairs) > LISTED_PAIRS:
            listed.append(f"and {len(pairs) - LISTED_PAIRS} more pairs")
        every = len(pairs) == robot.n_cables * (robot.n_cables - 1) // 2
        lead = (
            "no two cables can be taut together" if every else "cables that cannot be taut together"
        )
        parts.append(f"{lead}: {', '.join(listed)}")
    stretched: dict[int, int] = {}
    pushing: dict[int, int] = {}
    for eq in equilibria:  # as the solve judged them, with its tolerances
        for i in eq.stretched:
            stretched[i] = stretched.get(i, 0) + 1
        for i in eq.pushing:
            pushing[i] = pushing.get(i, 0) + 1
    if equilibria:
        found = f"each of the {len(equilibria)} equilibria found"
        if len(equilibria) == 1:
            found = "the one equilibrium found"
        reasons = []
        if stretched:
            reasons.append(f"stretches a slack cable ({_counted(names, stretched)})")
        if pushing:
            reasons.append(f"has a taut cable pushing ({_counted(names, pushing)})")
        if reasons:
            parts.append(f"{found} " + " or ".join(reasons))
    elif not parts:
        parts.append("the solve found no real equilibrium")
    return "; ".join(parts)
