"""The direct geometrico-static problem: every equilibrium of a robot for given cable lengths."""

from __future__ import annotations

import os
import time
import warnings
from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING, Any, overload

import numpy as np
import numpy.typing as npt

from . import _core
from ._shared import options as _options
from ._shared.arrays import readonly
from ._shared.documents import with_taut_names
from .equilibrium import Equilibrium, equilibrium_from_native
from .errors import InputError
from .robot import Robot, robot_with_lengths
from .solve_result import PathStatus, SolveResult, SolveResults
from .start_system import StartSystem, resolve
from .tolerances import Tolerances, resolve_tolerances

if TYPE_CHECKING:
    from ._core import HomotopyDict, TwoCableDict

__all__ = [
    "METHODS",
    "InterruptedWarning",
    "PathStatus",
    "SolveResult",
    "SolveResults",
    "solve",
]


class InterruptedWarning(RuntimeWarning):
    """Ctrl-C stopped a :func:`solve`, which returned what it had found (the result's
    ``stopped`` is ``"interrupted"``).

    To make Ctrl-C end a loop of solves too, test the result::

        for lengths in many:
            result = cs.solve(robot, lengths)
            if result.stopped == "interrupted":
                break

    or turn the warning into an exception: ``warnings.simplefilter("error",
    cs.InterruptedWarning)`` (the partial result is then lost).
    """


#: The solution methods :func:`solve` accepts. ``"auto"`` picks the best one for the robot.
METHODS: tuple[str, ...] = ("auto", "closed-form", "homotopy")

_Solver = Callable[..., "TwoCableDict | HomotopyDict"]


def _closed_form(robot: Robot, **options: Any) -> TwoCableDict:
    """The paper's section IV for 2-cable robots (eqs. 26-29 and section IV-C)."""
    return _core.solve_two_cable(robot._native, **options)


def _homotopy(robot: Robot, **options: Any) -> HomotopyDict:
    """Parameter homotopy over every taut subset of 1 to min(n, 6) cables (any n)."""
    return _core.solve_homotopy(robot._native, **options)


#: Method name -> native solver taking ``(robot, seed=, length_tol=, residual_tol=,
#: tension_tol=, eig_tol=)`` and returning ``{"equilibria": [...], "report": {...}}``.
_SOLVERS: dict[str, _Solver] = {"closed-form": _closed_form, "homotopy": _homotopy}


def _method_for(robot: Robot, method: str) -> str:
    """The concrete method that solves ``robot`` for the requested ``method``."""
    if not isinstance(method, str) or method not in METHODS:
        listed = ", ".join(f'"{m}"' for m in METHODS)
        raise InputError(f"method must be one of {listed}, got {method!r}")
    if method != "auto":
        return method
    return "closed-form" if robot.n_cables == 2 else "homotopy"


def _numbered_order(found: list[Equilibrium]) -> list[Equilibrium]:
    """The equilibria stable first, then feasible, then the rest, each group in the solver's
    order. The feasible ones are thus a prefix of every real one, so an equilibrium has the same
    number with ``all=True`` as without."""
    return sorted(found, key=lambda eq: (not eq.feasible, not eq.stable))


def _counts(equilibria: list[Equilibrium]) -> dict[str, int]:
    return {
        "equilibria": len(equilibria),
        "feasible": sum(eq.feasible for eq in equilibria),
        "stable": sum(eq.stable for eq in equilibria),
    }


@overload
def solve(
    robot: Robot,
    lengths: Sequence[float] | None = None,
    *,
    method: str = "auto",
    all: bool = False,
    seed: int = 0,
    length_tol: float = 1e-4,
    residual_tol: float = 1e-4,
    tension_tol: float = 1e-4,
    eig_tol: float = 1e-8,
    tol: Tolerances | None = None,
    threads: int = 0,
    progress: bool | Callable[[int, int], None] | None = None,
    paths: bool = False,
    timeout: float | None = None,
    prepare: bool = True,
    start_system: StartSystem | str | os.PathLike[str] | None = None,
) -> SolveResult: ...


@overload
def solve(
    robot: Robot,
    lengths: npt.ArrayLike,
    *,
    method: str = "auto",
    all: bool = False,
    seed: int = 0,
    length_tol: float = 1e-4,
    residual_tol: float = 1e-4,
    tension_tol: float = 1e-4,
    eig_tol: float = 1e-8,
    tol: Tolerances | None = None,
    threads: int = 0,
    progress: bool | Callable[[int, int], None] | None = None,
    paths: bool = False,
    timeout: float | None = None,
    prepare: bool = True,
    start_system: StartSystem | str | os.PathLike[str] | None = None,
) -> SolveResult | SolveResults: ...


def solve(
    robot: Robot,
    lengths: npt.ArrayLike | None = None,
    *,
    method: str = "auto",
    all: bool = False,
    seed: int = 0,
    length_tol: float = 1e-4,
    residual_tol: float = 1e-4,
    tension_tol: float = 1e-4,
    eig_tol: float = 1e-8,
    tol: Tolerances | None = None,
    threads: int = 0,
    progress: bool | Callable[[int, int], None] | None = None,
    paths: bool = False,
    timeout: float | None = None,
    prepare: bool = True,
    start_system: StartSystem | str | os.PathLike[str] | None = None,
    warm_start: bool = False,
) -> SolveResult | SolveResults:
    """Every equilibrium of ``robot`` for the given cable lengths (the direct problem).

    With the ``"closed-form"`` method (2-cable robots, the paper's section IV) the
    equilibria are every real solution of eq. (29) in both operation modes, whatever the sign
    of the tensions, and the configurations with one taut cable whose other cable is not
    stretched (section IV-C). Solutions that coincide are listed once, with their
    ``multiplicity``. Each one carries its statics and both stability classes.

    Parameters
    ----------
    robot : Robot
        The robot.
    lengths : array_like, shape (n,) or (k, n), optional
        Cable lengths; by default the robot's own. With ``k`` length vectors (one per row) the
        robot is solved for each in one call, which returns a :class:`SolveResults` (a list of
        ``k`` :class:`SolveResult`, with a :meth:`~SolveResults.to_dataframe` of them all):
        the robot's start system is resolved (or prepared) once, each solve uses every worker
        thread, one progress bar counts the paths of all, and ``timeout`` bounds the whole
        batch.
    method : {"auto", "closed-form", "homotopy"}, default "auto"
        ``"homotopy"`` solves any robot: for every subset of 2 to min(n, 6) taut cables it
        tracks the stored start solutions of that subset's polynomial system to the robot,
        and adds the configurations with one vertical taut cable (reported as a family:
        rotation about that cable). ``"auto"`` picks the closed form for 2-cable robots and
        the homotopy otherwise.
    all : bool, default False
        Keep every real equilibrium, not only the feasible ones. The report counts all of
        them either way.
    seed : int, default 0
        Seed of the method's random choices (the closed form turns the angle origin by a
        random offset, the homotopy draws its complex charts); results do not depend on it
        beyond round-off.
    length_tol, residual_tol, tension_tol, eig_tol : float
        Tolerances of the statics at each equilibrium, as in :func:`cablestatics.check`.
    tol : Tolerances, optional
        The four tolerances as one value, in place of the separate keywords.
    threads : int, default 0
        Worker threads of the homotopy (0: every core). The result does not depend on it.
    progress : bool or callable, optional
        The homotopy's progress display. By default (None) a progress bar appears on stderr
        when the solve has run for more than a second; False shows nothing; True shows it at
        once; a callable is called about ten times a second with ``(paths_done,
        paths_total)`` instead. Ctrl-C (``KeyboardInterrupt``, also one the callable raises)
        stops the homotopy within a fraction of a second, as ``timeout`` does: no new path
        starts, and the equilibria found so far are returned, with ``report["stopped"]``
        ``"interrupted"``, :attr:`SolveResult.complete` False and the subsets not solved to
        their end marked (``done`` False), and an :class:`InterruptedWarning` is issued. It
        does not raise, so that the work done is kept; a loop of solves that Ctrl-C should end
        tests ``result.stopped`` (see :class:`InterruptedWarning`). Ctrl-C while a start system
        is being prepared (before any path) raises ``KeyboardInterrupt``. Another exception the
        callable raises stops the solve and is raised.
    paths : bool, default False
        Keep the :class:`PathStatus` of every homotopy path in the report (see
        :meth:`SolveResult.path_statuses`).
    timeout : float, optional
        Wall-clock budget of the homotopy, in seconds (finite and > 0). Once it has passed no
        new path starts, and the equilibria found so far are returned: the result's
        :attr:`SolveResult.complete` is then False, ``report["stopped"]`` is ``"timeout"``,
        and each subset not solved to its end has ``done`` False and counts the paths it
        never tracked as ``untracked``. Without it, or if it does not fire, the result is that
        of a full solve. The closed form takes milliseconds and ignores it. A preparation of
        the robot's start system (see ``prepare``) counts in the budget and gets at most half
        of it; one that cannot finish in time is given up, and the homotopy runs from the
        generic start solutions (``report["start_system"]`` is then None).
    prepare : bool, default True
        Solve the homotopy from the robot's own start system
        (:mod:`cablestatics.start_system`): the cached one for this geometry, or one prepared
        now (once; it is cached). False tracks the generic start solutions of every subset
        instead, as the paper's robots need no more (and a one-off solve of a generic robot is
        cheaper that way).
    start_system : StartSystem or path, optional
        An explicit start system (from :func:`cablestatics.prepare` or a file written by
        ``cablestatics prepare -o``), used instead of the cache. It must have been prepared
        for this robot's geometry.
    warm_start : bool, default False
        For a batch of length vectors (shape ``(k, n)``) solved from the robot's own start
        system: track each vector after the first from the complete solution set of the one
        before, along a short complex path, instead of from the start system. A subset whose
        paths there did not all end at distinct regular solutions, or whose warm paths fail
        that check, is solved from the start system as without it, so the equilibria are the
        same; the subsets started warm say ``"start": "warm"`` in the report. It pays when
        consecutive vectors are close (a walk or a grid line): on Table III's robot, steps of
        a hundredth of the lengths cost about a quarter of a solve from the start system.

    Returns
    -------
    SolveResult or SolveResults
        One result for lengths of shape ``(n,)`` (or none given), a list of ``k`` for shape
        ``(k, n)``.

    Raises
    ------
    MethodError
        If the method cannot solve this robot (the closed form needs 2 cables whose attach
        points are closer to each other than the anchors are horizontally).
    RobotError
        If no lengths are given and the robot has none, or the lengths are invalid.
    InputError
        On an unknown method or invalid options, or lengths of a shape other than ``(n,)`` and
        ``(k, n)`` (the message gives the shape).

    Examples
    --------
    >>> import cablestatics as cs
    >>> res = cs.solve(cs.example("fig4"))
    >>> len(res), res.report["equilibria"]
    (6, 13)
    >>> eq = res.stable()[0]
    >>> eq.mode, eq.plane_position.round(4).tolist(), eq.tensions.round(2).tolist()
    ('I', [2.8195, 6.2996], [4.4, 5.87])
    >>> len(cs.solve(cs.example("fig4"), lengths=[6.5, 7.0], all=True)) > 0
    True
    >>> many = cs.solve(cs.example("table3"), lengths=[[7.5, 10, 9.5], [7.6, 10, 9.4]])
    >>> type(many).__name__, [len(res.stable()) for res in many]
    ('SolveResults', [1, 1])
    """
    batch = _batch(robot, lengths)
    model = robot_with_lengths(robot, lengths if batch is None else batch[0])
    concrete = _method_for(model, method)
    options: dict[str, Any] = {
        "seed": _options.seed(seed),
        **resolve_tolerances(tol, length_tol, residual_tol, tension_tol, eig_tol),
    }
    budget = _options.timeout(timeout)
    began = time.monotonic()
    start = None
    if concrete == "homotopy":
        options["threads"] = _options.threads(threads)
        options["paths"] = bool(paths)
        # A preparation gets half of a time budget; if it cannot finish in it, the solve runs
        # from the generic start solutions in what is left. A batch prepares once: the start
        # system depends on the geometry only.
        start = resolve(
            model,
            start_system,
            bool(prepare),
            timeout=None if budget is None else budget / 2,
            seed=options["seed"],
            threads=options["threads"],
            progress=progress,
        )
        if start is not None:
            options["start_system"] = start._native
    callback, bar = _options.progress(progress) if concrete == "homotopy" else (None, None)
    models = [model] if batch is None else [robot.with_lengths(row) for row in batch]
    results = SolveResults()
    warm = None
    try:
        for k, one in enumerate(models):
            if concrete == "homotopy":
                left = None if budget is None else budget - (time.monotonic() - began)
                options["timeout"] = None if left is None else max(left, 1e-3)
                options["progress"] = _share(callback, k, len(models))
            if concrete == "homotopy" and warm_start and start is not None:
                options["keep_warm"] = True
                options["warm"] = warm
            raw = _SOLVERS[concrete](one, **options)
            warm = raw.get("warm")
            results.append(_result(one, raw, concrete, bool(all), start))
            if results[-1].stopped == "interrupted":
                break
    finally:
        if bar is not None:
            bar.close()
    last = results[-1]
    if last.stopped == "interrupted":
        left_subsets = len(last.unfinished())
        solved = len(results) - 1
        done = "" if batch is None else f"{solved} of {len(models)} length vectors solved; "
        warnings.warn(
            f"solve interrupted: {done}{left_subsets} taut subset(s) not solved to their end; "
            f"the result holds the {last.report['equilibria']} equilibria found "
            "(result.complete is False)",
            InterruptedWarning,
            stacklevel=2,
        )
    return last if batch is None else results


def _batch(robot: Robot, lengths: npt.ArrayLike | None) -> np.ndarray | None:
    """The length vectors of a batch, shape (k, n), or None for one length vector (or none)."""
    if lengths is None or callable(lengths):
        return None
    try:
        arr = np.asarray(lengths, dtype=np.float64)
    except (TypeError, ValueError):
        return None  # robot_with_lengths says what is wrong
    if arr.ndim != 2:
        if arr.ndim > 2:
            raise InputError(
                f"lengths must have shape ({robot.n_cables},) or (k, {robot.n_cables}), "
                f"got {arr.shape}"
            )
        return None
    if arr.shape[0] == 0 or arr.shape[1] != robot.n_cables:
        raise InputError(
            f"lengths of a batch must have shape (k, {robot.n_cables}) with k >= 1, got {arr.shape}"
        )
    return arr


def _share(
    callback: Callable[[int, int], None] | None, k: int, count: int
) -> Callable[[int, int], None] | None:
    """The progress callback of solve ``k`` of ``count``: one bar for the whole batch."""
    if callback is None or count == 1:
        return callback
    return lambda done, total: callback(k * total + done, count * total)


def _result(
    model: Robot, raw: Any, concrete: str, all: bool, start: StartSystem | None
) -> SolveResult:
    """The :class:`SolveResult` of a native solver's dictionary, for the robot it solved."""
    found = _numbered_order([equilibrium_from_native(model, eq) for eq in raw["equilibria"]])
    report: dict[str, Any] = dict(raw["report"])
    if "subsets" in report:
        report["subsets"] = [with_taut_names(sub, model.names) for sub in report["subsets"]]
    if concrete == "homotopy":
        report["start_system"] = None if start is None else start._summary()
    report.setdefault("method", concrete)
    report.setdefault("complete", True)
    report.setdefault("stopped", None)
    report.update(_counts(found))
    kept = found if all else [eq for eq in found if eq.feasible]
    lengths_arr = model.lengths
    assert lengths_arr is not None
    return SolveResult(
        robot=model,
        lengths=readonly(lengths_arr),
        equilibria=kept,
        all=all,
        report=report,
    )
