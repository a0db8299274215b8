"""Where a tracked motion starts: the places the platform can rest at the first lengths, and
the default choice among them (see :func:`cablestatics.track`'s ``start``)."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from .equilibrium import Equilibrium, pose_distance
from .errors import InputError
from .robot import Robot

if TYPE_CHECKING:
    from .solve import SolveResult

__all__ = ["HOME_MARGIN", "resting_places", "start_equilibrium"]


def resting_places(result: SolveResult) -> list[Equilibrium]:
    """Where the platform can rest at a solve's lengths: the feasible stable equilibria, then
    the feasible families with a free rotation and a positive semidefinite reduced Hessian
    (class ``>=``: a platform hanging from one vertical cable, at any angle about it). These
    are the starts :func:`track` accepts by index.

    Examples
    --------
    >>> import cablestatics as cs
    >>> res = cs.solve(cs.example("fig4").with_lengths([6.5, 14.0]), progress=False)
    >>> [(e.taut, e.mode, e.stability) for e in resting_places(res)]
    [([0], 'I', '>='), ([0], 'II', '>=')]
    """
    marginal = [
        e
        for e in result.equilibria
        if e.feasible and e.family is not None and e.stability == ">=" and not e.stable
    ]
    return result.stable() + marginal


#: A resting place is the nearest to the home pose when the next one is farther by this much
#: (in ``position / l + angle``, ``l`` the robot's characteristic length).
HOME_MARGIN = 1e-6


def _nearest_to_home(
    robot: Robot, stable: list[Equilibrium], lengths0: np.ndarray, **solve_options: Any
) -> Equilibrium | None:
    """Of several resting places at the first lengths, the one nearest to the pose where the
    robot rests at its own lengths (its file's), when that pose is unique and one place is
    clearly nearest; else None."""
    own = robot.lengths
    if own is None or np.array_equal(own, lengths0):
        return None
    from .solve import solve

    home = resting_places(solve(robot, progress=False, **solve_options))
    if len(home) != 1:
        return None
    scale = robot.characteristic_length
    scores = sorted(
        (position / scale + angle, k)
        for k, e in enumerate(stable)
        for position, angle in [pose_distance(e, home[0].pose)]
    )
    if scores[1][0] - scores[0][0] <= HOME_MARGIN:
        return None
    return stable[scores[0][1]]


def start_equilibrium(
    robot: Robot, start: Any, lengths0: np.ndarray, **solve_options: Any
) -> Equilibrium:
    """The start equilibrium of :func:`~cablestatics.track`: an Equilibrium, an index into
    :func:`resting_places` at ``lengths0``, or None (see ``track``'s ``start``)."""
    if isinstance(start, Equilibrium):
        return start
    from .solve import solve

    stable = resting_places(solve(robot.with_lengths(lengths0), progress=False, **solve_options))

    def describe(k: int, e: Equilibrium) -> str:
        taut = ",".join(robot.names[i] for i in e.taut)
        pos = ", ".join(f"{v:.4g}" for v in e.position)
        mode = f", mode {e.mode}" if e.mode else ""
        free = ", free rotation" if e.family is not None else ""
        return f"{k}: taut {taut} at ({pos}){mode}{free}"

    if start is None:
        if len(stable) == 1:
            return stable[0]
        if not stable:
            raise InputError(
                "no feasible stable equilibrium at the first lengths: give start= "
                "(--start on the command line)"
            )
        nearest = _nearest_to_home(robot, stable, lengths0, **solve_options)
        if nearest is not None:
            return nearest
        listed = "; ".join(describe(k, e) for k, e in enumerate(stable))
        raise InputError(
            f"{len(stable)} stable equilibria at the first lengths, none nearest to where the "
            f"robot rests at its own lengths; choose one with start= (--start on the command "
            f"line): {listed}"
        )
    if isinstance(start, bool) or not isinstance(start, int | np.integer):
        raise InputError(
            f"start must be an Equilibrium, an index or None, got {type(start).__name__}"
        )
    if not 0 <= int(start) < len(stable):
        raise InputError(
            f"start {int(start)} is out of range: {len(stable)} stable equilibria at the "
            "first lengths"
        )
    return stable[int(start)]
