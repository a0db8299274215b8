"""What an atlas records at each grid point: the counts of equilibria (all real ones, feasible,
stable, and failed paths) and the stable ones' poses, lengths and tensions, for a chunk of the
grid at a time.

Examples
--------
>>> import cablestatics as cs
>>> from cablestatics.workspace.grid import position_grid
>>> robot = cs.example("marionet3")
>>> grid = position_grid("3.8,2.3,0.5", robot)
>>> spec = Spec(robot=robot, grid=grid, max_stable=2)
>>> out = solve_region(spec, (slice(0, 1), slice(0, 1), slice(0, 1)))
>>> int(out["n_solutions"][0, 0, 0]) >= int(out["n_stable"][0, 0, 0]) >= 1
True
>>> out["stable_lengths"].shape
(1, 1, 1, 2, 3)
"""

from __future__ import annotations

import functools
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..equilibrium import Equilibrium, pose_distance
from ..inverse import inverse_along
from ..robot import Robot
from ..solve import solve
from ..start_system import StartSystem, load_start_system
from .grid import Grid

__all__ = ["COUNTS", "Spec", "snake", "solve_region", "variables"]

#: The per-point counts, int16, -1 where a point was not computed.
COUNTS: tuple[str, ...] = ("n_solutions", "n_feasible", "n_stable", "n_failed")


@dataclass(frozen=True)
class Spec:
    """What every chunk of one atlas is solved with (sent to the workers)."""

    robot: Robot
    grid: Grid
    max_stable: int = 4
    taut: tuple[int, ...] | None = None
    fix: tuple[str, ...] = ()
    seed: int = 0
    start_file: str | None = None
    unique: bool = False
    warm: bool = True
    options: dict[str, Any] = field(default_factory=dict)


def variables(spec: Spec) -> dict[str, tuple[tuple[str, ...], str, Any]]:
    """Each variable's extra dimensions (after the grid's), dtype and fill value."""
    out: dict[str, tuple[tuple[str, ...], str, Any]] = {name: ((), "int16", -1) for name in COUNTS}
    out["warm_started"] = ((), "int8", -1)
    out["stable_quaternion"] = (("stable", "quaternion"), "float64", np.nan)
    out["stable_tensions"] = (("stable", "cable"), "float64", np.nan)
    out["stable_min_tension"] = (("stable",), "float64", np.nan)
    out["stable_min_eigenvalue"] = (("stable",), "float64", np.nan)
    if spec.grid.kind == "positions":
        out["stable_lengths"] = (("stable", "cable"), "float64", np.nan)
        if spec.unique:
            out["stable_unique"] = (("stable",), "int8", -1)
    else:
        out["stable_position"] = (("stable", "xyz"), "float64", np.nan)
    return out


@functools.lru_cache(maxsize=4)
def _start(path: str) -> StartSystem:
    return load_start_system(path)


def _direct(spec: Spec, lengths: np.ndarray, warm: bool = False) -> Any:
    """Every real equilibrium of the robot at ``lengths`` (the direct problem): one
    ``SolveResult`` for shape ``(n,)``, a ``SolveResults`` for ``(k, n)``, each row then
    warm-started from the one before with ``warm``."""
    start = None if spec.start_file is None else _start(spec.start_file)
    return solve(
        spec.robot,
        lengths=lengths,
        all=True,
        seed=spec.seed,
        threads=1,
        progress=False,
        prepare=start is not None,
        start_system=start,
        warm_start=warm,
    )


#: Two stable poses are one when G is this close, relative to the robot's length scale, and
#: the rotation between them is this small (radians).
SAME_POSE = 1e-6


def _unique(spec: Spec, eq: Equilibrium) -> int:
    """1 if ``eq`` is the only stable equilibrium at its own lengths, else 0 (the paper's
    question: could the platform hang anywhere else for these lengths?)."""
    scale = spec.robot.characteristic_length
    for other in _direct(spec, eq.cable_lengths).stable():
        position, angle = pose_distance(other, eq.pose)
        if position > SAME_POSE * scale or angle > SAME_POSE:
            return 0
    return 1


def snake(shape: Sequence[int]) -> list[tuple[int, ...]]:
    """Every index of an array of ``shape``, each a neighbour of the one before: the last axis
    runs back and forth, and so does every other axis when the ones after it have run through.

    Examples
    --------
    >>> snake((2, 3))
    [(0, 0), (0, 1), (0, 2), (1, 2), (1, 1), (1, 0)]
    """
    if not shape:
        return [()]
    rest = snake(shape[1:])
    return [(i, *tail) for i in range(shape[0]) for tail in (rest if i % 2 == 0 else rest[::-1])]


def _inverse_along(
    spec: Spec, indices: Sequence[tuple[int, ...]]
) -> list[tuple[list[Equilibrium], int, int]]:
    """The real equilibria at points of a positions grid, solved in the order given (each
    warm-started from the one before, with ``spec.warm``), the paths that failed at each, and
    whether the point started warm (1) or not (0)."""
    found = inverse_along(
        spec.robot,
        np.array([spec.grid.position_at(index) for index in indices]),
        taut=None if spec.taut is None else list(spec.taut),
        fix=list(spec.fix),
        seed=spec.seed,
        warm_start=spec.warm,
    )
    out = []
    for res in found:
        report = res.report or {}
        warm = int(report.get("start") == "warm")
        out.append((list(res.solutions), int(report.get("failed", 0) or 0), warm))
    return out


def _direct_along(
    spec: Spec, indices: Sequence[tuple[int, ...]]
) -> list[tuple[list[Equilibrium], int, int]]:
    """The real equilibria at points of a lengths grid, solved in the order given (each
    warm-started from the one before, with ``spec.warm``), the paths that failed at each, and
    whether every homotopy subset there started warm (1) or not (0)."""
    rows = np.array([spec.grid.lengths_at(index) for index in indices])
    found = _direct(spec, rows, warm=spec.warm)
    out = []
    for res in found:
        subsets = [s for s in res.report.get("subsets") or [] if s.get("paths")]
        failed = sum(int(s.get("failed", 0)) for s in subsets)
        warm = int(bool(subsets) and all(s.get("start") == "warm" for s in subsets))
        out.append((list(res.equilibria), failed, warm))
    return out


def solve_region(spec: Spec, region: tuple[slice, ...]) -> dict[str, np.ndarray]:
    """Every variable of :func:`variables` over one region of the grid.

    The points are solved in :func:`snake` order, so that each point starts warm from its
    neighbour's complete solution set (``spec.warm``).
    """
    shape = tuple(s.stop - s.start for s in region)
    n, k = spec.robot.n_cables, spec.max_stable
    sizes = {"stable": k, "quaternion": 4, "cable": n, "xyz": 3}
    out = {
        name: np.full(shape + tuple(sizes[d] for d in extra), fill, dtype=dtype)
        for name, (extra, dtype, fill) in variables(spec).items()
    }
    order = snake(shape)
    indices = [tuple(s.start + i for s, i in zip(region, local, strict=True)) for local in order]
    if spec.grid.kind == "positions":
        solved = _inverse_along(spec, indices)
    else:
        solved = _direct_along(spec, indices)
    for local, (equilibria, failed, warm) in zip(order, solved, strict=True):
        stable = [eq for eq in equilibria if eq.stable]
        out["n_solutions"][local] = len(equilibria)
        out["n_feasible"][local] = sum(eq.feasible for eq in equilibria)
        out["n_stable"][local] = len(stable)
        out["n_failed"][local] = failed
        out["warm_started"][local] = warm
        for j, eq in enumerate(stable[:k]):
            at = (*local, j)
            out["stable_quaternion"][at] = eq.quaternion
            out["stable_tensions"][at] = eq.tensions
            taut = eq.tensions[list(eq.taut)]
            out["stable_min_tension"][at] = taut.min() if taut.size else np.nan
            values = eq.eigenvalues
            out["stable_min_eigenvalue"][at] = values.min() if values.size else np.nan
            if "stable_lengths" in out:
                out["stable_lengths"][at] = eq.cable_lengths
                if spec.unique:
                    out["stable_unique"][at] = _unique(spec, eq)
            else:
                out["stable_position"][at] = eq.position
    return out
