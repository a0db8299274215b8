"""The general inverse problem: the position of G assigned, 3 to 5 taut cables.

With ``m`` taut cables the pose has 6 coordinates and the equilibrium leaves ``m`` of them to
be assigned: the position of G (3) and, for 4 and 5 cables, ``m - 3`` conditions on the
orientation. A condition fixes the ratio of two components of the quaternion
``(e0, e1, e2, e3)`` (scalar first, the paper's Euler parameters): ``e1/e0 = 0.2`` is the linear
condition ``e1 - 0.2 e0 = 0``. The linear form also admits the orientations with
``e0 = e1 = 0`` (half-turns about an axis in the y-z plane), which the ratio does not describe;
they are solutions too. ``e1=0.2`` is short for ``e1/e0=0.2``.

Every orientation, the cable lengths that put the platform there and the tensions are found by
a parameter homotopy from stored start systems with the generic numbers of complex solutions,
24, 16 and 6 for 3, 4 and 5 taut cables (see ``docs/inverse.md``).
"""

from __future__ import annotations

import math
import re
from collections.abc import Iterable, Mapping
from typing import Any

import numpy as np
import numpy.typing as npt

from . import _core
from ._shared import options as _options
from ._shared.documents import with_taut_names
from .equilibrium import equilibrium_from_native
from .errors import InputError, MethodError
from .robot import Robot, require_robot
from .tolerances import Tolerances, resolve_tolerances
from .twocable.coupler import two_cable_frame
from .twocable.inverse import InverseResult, inverse_two_cable

__all__ = ["inverse", "inverse_along", "parse_conditions"]

#: Number of taut cables the homotopy method solves.
TAUT_SIZES: tuple[int, ...] = (3, 4, 5)

_NAME = re.compile(r"^\s*e([0-3])\s*(?:/\s*e([0-3])\s*)?$")
_NUMBER = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?"
_TEXT = re.compile(r"^\s*(e[0-3]\s*(?:/\s*e[0-3]\s*)?)=\s*(" + _NUMBER + r")\s*$")


def _ratio_name(name: str) -> tuple[int, int]:
    match = _NAME.match(name)
    if match is None:
        raise InputError(
            f"fix: {name!r} is not a quaternion ratio (write e1/e0, or e1 for e1/e0; "
            "components e0 to e3)"
        )
    numerator = int(match.group(1))
    denominator = 0 if match.group(2) is None else int(match.group(2))
    if numerator == denominator:
        what = "e0 alone" if match.group(2) is None else f"e{numerator}/e{denominator}"
        raise InputError(f"fix: {what} is not a ratio of two different components")
    return numerator, denominator


def _ratio_value(value: Any, name: str) -> float:
    if isinstance(value, bool):
        raise InputError(f"fix: the value of {name} must be a number, got {value!r}")
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise InputError(f"fix: the value of {name} must be a number, got {value!r}") from None
    if not math.isfinite(number):
        raise InputError(f"fix: the value of {name} must be finite, got {value!r}")
    return number


def parse_conditions(
    fix: Mapping[str, float] | Iterable[str] | str | None,
) -> list[tuple[int, int, float]]:
    """The quaternion conditions of ``fix`` as ``(numerator, denominator, ratio)`` triples.

    Parameters
    ----------
    fix : dict, list of str, str or None
        ``{"e1/e0": 0.2}``, ``["e1/e0=0.2", "e3=-1"]`` or one such string; ``ei`` alone means
        ``ei/e0``.

    Returns
    -------
    list of (int, int, float)

    Raises
    ------
    InputError
        If a name or a value is malformed, or one ratio is given twice.

    Examples
    --------
    >>> parse_conditions({"e1/e0": 0.2})
    [(1, 0, 0.2)]
    >>> parse_conditions(["e2=0.5", "e3 / e1 = -1e-1"])
    [(2, 0, 0.5), (3, 1, -0.1)]
    >>> parse_conditions(None)
    []
    """
    if fix is None:
        return []
    pairs: list[tuple[str, Any]] = []
    if isinstance(fix, str):
        fix = [fix]
    if isinstance(fix, Mapping):
        pairs = [(str(k), v) for k, v in fix.items()]
    else:
        try:
            items = list(fix)
        except TypeError:
            raise InputError(
                f"fix must be a dict or a list of strings like 'e1/e0=0.2', got {fix!r}"
            ) from None
        for item in items:
            if not isinstance(item, str):
                raise InputError(f"fix: expected a string like 'e1/e0=0.2', got {item!r}")
            match = _TEXT.match(item)
            if match is None:
                raise InputError(
                    f"fix: {item!r} is not of the form ei/ej=NUMBER or ei=NUMBER "
                    "(components e0 to e3)"
                )
            pairs.append((match.group(1), match.group(2)))
    out: list[tuple[int, int, float]] = []
    for name, value in pairs:
        numerator, denominator = _ratio_name(name)
        ratio = _ratio_value(value, name.strip())
        if any({n, d} == {numerator, denominator} for n, d, _ in out):
            raise InputError(f"fix: the ratio of e{numerator} and e{denominator} is given twice")
        out.append((numerator, denominator, ratio))
    return out


def _taut(robot: Robot, taut: Iterable[int] | None) -> list[int]:
    n = robot.n_cables
    if taut is None:
        if n in TAUT_SIZES:
            return list(range(n))
        raise InputError(
            f"the robot has {n} cables: name the taut ones, 3 to 5 of them (taut, or --taut)"
        )
    try:
        indices = [int(i) for i in taut]
    except (TypeError, ValueError):
        raise InputError(f"taut must be cable indices (from 0), got {taut!r}") from None
    for i in indices:
        if not 0 <= i < n:
            raise InputError(f"taut: cable index {i} out of range (the robot has {n} cables)")
    if len(set(indices)) != len(indices):
        raise InputError(f"taut: a cable is given twice in {indices}")
    if len(indices) not in TAUT_SIZES:
        raise InputError(
            f"taut: the inverse problem takes 3, 4 or 5 taut cables, got {len(indices)}"
        )
    return sorted(indices)


def _conditions_for(taut: list[int], fix: Any) -> list[tuple[int, int, float]]:
    """The quaternion conditions of ``fix``: ``m - 3`` of them for ``m`` taut cables."""
    conditions = parse_conditions(fix)
    need = len(taut) - 3
    if len(conditions) != need:
        raise InputError(
            f"with {len(taut)} taut cables give exactly {need} quaternion condition"
            f"{'' if need == 1 else 's'} (fix), got {len(conditions)}"
        )
    return conditions


def _two_cable(robot: Robot, position: np.ndarray, fix: Any, **tolerances: float) -> InverseResult:
    """A 2-cable robot with G in the vertical plane of its anchors: the closed form."""
    if parse_conditions(fix):
        raise InputError("a 2-cable robot takes no quaternion condition: the position decides")
    frame = two_cable_frame(robot)
    local = (position - frame.origin) @ frame.base_rotation
    size = max(1.0, float(np.linalg.norm(robot.anchors[1] - robot.anchors[0])))
    if abs(local[1]) > 1e-9 * size:
        raise MethodError(
            "a 2-cable robot hangs with G in the vertical plane of its anchors; this position is "
            f"{abs(local[1]):.3g} away from it"
        )
    result = inverse_two_cable(
        robot,
        x=float(local[0]),
        z=float(local[2]),
        length_tol=tolerances["length_tol"],
        residual_tol=tolerances["residual_tol"],
        tension_tol=tolerances["tension_tol"],
        eig_tol=tolerances["eig_tol"],
    )
    query = {"position": position.tolist(), "fix": [], "taut": [0, 1]}
    return InverseResult(
        robot=robot,
        query=query,
        solutions=result.solutions,
        families=result.families,
    )


def inverse(
    robot: Robot,
    position: npt.ArrayLike,
    *,
    fix: Mapping[str, float] | Iterable[str] | str | None = None,
    taut: Iterable[int] | None = None,
    seed: int = 0,
    length_tol: float = 1e-4,
    residual_tol: float = 1e-4,
    tension_tol: float = 1e-4,
    eig_tol: float = 1e-8,
    tol: Tolerances | None = None,
) -> InverseResult:
    """Every orientation, cable lengths and tensions that hold G at ``position``.

    The taut set has 3, 4 or 5 cables; with ``m`` of them give ``m - 3`` quaternion conditions
    in ``fix``. Each solution is the pose with G at ``position``, checked as
    :func:`cablestatics.check` does on the robot with the computed lengths (tensions, stability
    class and eigenvalues of the reduced Hessian, feasibility), and ``certified`` by an interval
    Krawczyk test on the direct problem with those lengths. A cable outside the taut set gets
    its distance at the pose as its length (the shortest length that leaves it slack).

    For a 2-cable robot the closed form of the paper's section IV-B (position case) is used,
    when G lies in the vertical plane of the anchors.

    Parameters
    ----------
    robot : Robot
        The robot; its own cable lengths, if any, play no role.
    position : (float, float, float)
        Position of G, base frame.
    fix : dict, list of str or str, optional
        The quaternion conditions, e.g. ``{"e1/e0": 0.2}`` or ``["e1=0.2"]`` (see
        :func:`parse_conditions`).
    taut : list of int, optional
        Taut cables (indices from 0); by default all of them, for a robot of 3 to 5 cables.
    seed : int
        Seed of the random complex chart of the homotopy.
    length_tol, residual_tol, tension_tol, eig_tol : float
        Tolerances of the check at each solution, as in :func:`cablestatics.check`.
    tol : Tolerances, optional
        The four tolerances as one value, in place of the separate keywords.

    Returns
    -------
    InverseResult
        The real solutions (whatever the sign of their tensions), with ``report`` giving the
        path counts.

    Raises
    ------
    InputError
        For a malformed position, taut set or condition, or the wrong number of conditions.
    MethodError
        If the taut cables all attach at G (a point mass) or their attach points are collinear
        with G (the orientation is not isolated then).

    Examples
    --------
    >>> import cablestatics as cs
    >>> robot = cs.example("table3")
    >>> res = cs.inverse(robot, [3.0, 4.0, 6.0])
    >>> res.report["paths"], res.report["failed"], len(res) <= 24
    (24, 0, True)
    >>> eq = res.stable()[0]
    >>> bool(abs(eq.position - [3, 4, 6]).max() < 1e-9), eq.certified
    (True, True)
    >>> back = cs.check(robot.with_lengths(eq.cable_lengths), eq.pose)
    >>> back.stability == eq.stability, bool(abs(back.tensions - eq.tensions).max() < 1e-6)
    (True, True)
    """
    require_robot(robot)
    the_position = _options.finite_numbers(position, "position", ("x", "y", "z"))
    tolerances = resolve_tolerances(tol, length_tol, residual_tol, tension_tol, eig_tol)
    if robot.n_cables == 2 and taut is None:
        return _two_cable(robot, the_position, fix, **tolerances)
    the_taut = _taut(robot, taut)
    conditions = _conditions_for(the_taut, fix)
    result, _ = _general(robot, the_position, the_taut, conditions, _options.seed(seed), tolerances)
    return result


def _general(
    robot: Robot,
    position: np.ndarray,
    taut: list[int],
    conditions: list[tuple[int, int, float]],
    seed: int,
    tolerances: dict[str, float],
    warm: Any = None,
    keep_warm: bool = False,
) -> tuple[InverseResult, Any]:
    """The homotopy inverse problem at one position, and its complete solution set (with
    ``keep_warm``) for the next position of a sequence."""
    raw = _core.inverse_general(
        robot._native,
        (float(position[0]), float(position[1]), float(position[2])),
        taut=taut,
        conditions=conditions,
        seed=seed,
        warm=warm,
        keep_warm=keep_warm,
        **tolerances,
    )
    query = {
        "position": position.tolist(),
        "fix": [f"e{n}/e{d}={r!r}" for n, d, r in conditions],
        "taut": taut,
    }
    report: dict[str, Any] = with_taut_names(raw["report"], robot.names)
    result = InverseResult(
        robot=robot,
        query=query,
        solutions=[equilibrium_from_native(robot, eq) for eq in raw["solutions"]],
        families=[],
        report=report,
    )
    return result, raw["warm"]


def inverse_along(
    robot: Robot,
    positions: npt.ArrayLike,
    *,
    fix: Mapping[str, float] | Iterable[str] | str | None = None,
    taut: Iterable[int] | None = None,
    seed: int = 0,
    warm_start: bool = True,
    tol: Tolerances | None = None,
) -> list[InverseResult]:
    """:func:`inverse` at each of a sequence of positions of G, each tracked from the one
    before.

    With ``warm_start``, the paths at each position after the first start from the complete
    solution set of the one before (every path there regular, no two at one point), along a
    short complex path, instead of from the stored start solutions; where that set is not
    complete, or the warm paths fail the same checks, the position is solved from the stored
    start solutions. The solutions are those of :func:`inverse` at each position; the report's
    ``start`` says ``"warm"`` or ``"generic"``. It pays when consecutive positions are close
    (a walk, a grid line): on ``marionet3`` a few centimetres apart it takes about a fifth of
    the paths' time.

    Parameters
    ----------
    robot : Robot
        The robot (3 to 5 taut cables; the 2-cable closed form is not sequenced).
    positions : array_like, shape (k, 3)
        The positions of G, base frame.
    fix, taut, seed, tol
        As for :func:`inverse`, the same at every position.
    warm_start : bool
        Track from the position before (True) or solve each from the start solutions.

    Returns
    -------
    list of InverseResult
        One per position, in order.

    Examples
    --------
    >>> import cablestatics as cs
    >>> robot = cs.example("marionet3")
    >>> walk = [[3.8, 2.3, 0.5], [3.82, 2.3, 0.5], [3.84, 2.31, 0.5]]
    >>> results = cs.inverse_along(robot, walk)
    >>> [r.report["start"] for r in results]
    ['generic', 'warm', 'warm']
    >>> alone = cs.inverse(robot, walk[2])
    >>> len(alone) == len(results[2]), [len(r.stable()) for r in results] == [1, 1, 1]
    (True, True)
    """
    require_robot(robot)
    rows = np.asarray(positions, dtype=float) if not isinstance(positions, str) else None
    if rows is None or rows.ndim != 2 or rows.shape[1] != 3:
        shape = "a string" if rows is None else f"shape {rows.shape}"
        raise InputError(f"positions must have shape (k, 3), got {shape}")
    tolerances = resolve_tolerances(tol, 1e-4, 1e-4, 1e-4, 1e-8)
    the_taut = _taut(robot, taut)
    conditions = _conditions_for(the_taut, fix)
    the_seed = _options.seed(seed)
    out: list[InverseResult] = []
    warm = None
    for k, row in enumerate(rows):
        position = _options.finite_numbers(row, f"positions[{k}]", ("x", "y", "z"))
        result, warm = _general(
            robot,
            position,
            the_taut,
            conditions,
            the_seed,
            tolerances,
            warm=warm if warm_start else None,
            keep_warm=bool(warm_start),
        )
        out.append(result)
    return out
