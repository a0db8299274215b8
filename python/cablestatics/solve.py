"""The direct geometrico-static problem: every equilibrium of a robot for given cable lengths."""

from __future__ import annotations

import copy
import enum
import os
import time
import warnings
from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt

from . import _core
from ._shared import options as _options
from ._shared.arrays import jsonable, readonly
from ._shared.documents import reading, require_kind, with_taut_names
from ._shared.tables import html_table
from .equilibrium import Equilibrium, equilibrium_from_dict, equilibrium_from_native
from .errors import InputError
from .robot import Robot, robot_with_lengths
from .start_system import StartSystem, resolve
from .tables import equilibrium_rows, to_dataframe
from .tolerances import Tolerances, resolve_tolerances

if TYPE_CHECKING:
    import pandas as pd

    from ._core import HomotopyDict, TwoCableDict

__all__ = ["METHODS", "InterruptedWarning", "PathStatus", "SolveResult", "solve"]


class PathStatus(enum.StrEnum):
    """How one homotopy path ended; every tracked path has exactly one status.

    The values are the names used in the report (``report["subsets"][k]["path_status"]`` with
    ``solve(..., paths=True)``), and the count keys of each subset.

    Examples
    --------
    >>> import cablestatics as cs
    >>> res = cs.solve(cs.example("table3"), paths=True)
    >>> sub = res.report["subsets"][0]
    >>> statuses = res.path_statuses(sub["taut"])
    >>> len(statuses) == sub["paths"] == 156, statuses.count(cs.PathStatus.SUCCESS) == sub["finite"]
    (True, True)
    """

    #: A nonsingular solution of the robot's system.
    SUCCESS = "success"
    #: A singular solution (a multiple root, or a point of a curve of solutions).
    SINGULAR = "singular"
    #: The path diverges: no finite solution at its end.
    AT_INFINITY = "at_infinity"
    #: The tracker gave up, also after the conservative retries; the subset may be incomplete.
    FAILED = "failed"
    #: Not tracked to its end: the solve stopped first (``timeout``); the subset is not done.
    UNTRACKED = "untracked"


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

#: Equilibria listed by ``repr(SolveResult)``; the rest are counted.
_REPR_ROWS = 20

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


@dataclass(frozen=True, eq=False, repr=False)
class SolveResult:
    """Equilibria of a robot for given cable lengths, as :func:`solve` returns them.

    Iterating over the result, ``len(result)`` and ``result[k]`` refer to :attr:`equilibria`.

    Attributes
    ----------
    robot : Robot
        The robot, with the lengths that were solved for.
    lengths : ndarray, shape (n,)
        The cable lengths.
    equilibria : list of Equilibrium
        The equilibria that were kept: the feasible ones, or every real one with
        ``all=True``. The stable ones come first, then the other feasible ones, then the
        infeasible ones, so ``result[k]`` is the same equilibrium with or without ``all=True``.
    all : bool
        Whether infeasible equilibria were kept.
    report : dict
        What the solver did: ``method``, ``seed``, ``seconds`` and the method's own counts
        (for ``"closed-form"``: ``collinear``, ``modes`` with ``degree``, ``real_roots``,
        ``solutions`` and ``failed`` per operation mode, and ``single_cable`` with
        ``candidates`` and ``kept``; for ``"homotopy"``: ``threads`` and ``subsets``, one entry
        per taut subset with ``taut``, ``paths``, ``finite``, ``real``, ``singular``,
        ``at_infinity``, ``failed``, ``untracked`` (which add up to ``paths``), ``done``
        (whether the subset was solved to its end), ``analytic`` (configurations found in closed
        form: one cable, or every taut cable attached at G) and ``seconds``), plus
        ``complete`` (every subset solved to its end), ``stopped`` (None, or ``"timeout"`` when
        the ``timeout`` of :func:`solve` cut the solve short), and ``equilibria``, ``feasible``
        and ``stable``: the numbers of distinct real equilibria found, kept or not.

    Examples
    --------
    >>> import cablestatics as cs
    >>> res = cs.solve(cs.example("fig4"), all=True)
    >>> len(res), res.report["equilibria"], res.report["feasible"], res.report["stable"]
    (13, 13, 6, 1)
    >>> [eq.mode for eq in res.stable()]
    ['I']
    """

    robot: Robot
    lengths: np.ndarray
    equilibria: list[Equilibrium]
    all: bool
    report: dict[str, Any]

    @property
    def complete(self) -> bool:
        """Whether every taut subset was solved to its end (False after a ``timeout`` fired or
        Ctrl-C: equilibria of the subsets whose ``done`` is False may be missing).

        Examples
        --------
        >>> import cablestatics as cs
        >>> res = cs.solve(cs.example("table3"), timeout=600)
        >>> res.complete, res.stopped, all(sub["done"] for sub in res.report["subsets"])
        (True, None, True)
        """
        return bool(self.report.get("complete", True))

    @property
    def stopped(self) -> str | None:
        """Why the solve stopped early: None for a full solve, else ``"timeout"`` or
        ``"interrupted"`` (Ctrl-C)."""
        value = self.report.get("stopped")
        return None if value is None else str(value)

    def unfinished(self) -> list[dict[str, Any]]:
        """The report of every taut subset that was not solved to its end (``done`` False).

        Examples
        --------
        >>> import cablestatics as cs
        >>> cs.solve(cs.example("table3")).unfinished()
        []
        """
        return [sub for sub in self.report.get("subsets") or [] if not sub.get("done", True)]

    def feasible(self) -> list[Equilibrium]:
        """The feasible equilibria: no taut cable pushes and no slack cable is stretched.

        Examples
        --------
        >>> import cablestatics as cs
        >>> res = cs.solve(cs.example("fig4"), all=True)
        >>> all(eq.feasible for eq in res.feasible()), len(res.feasible())
        (True, 6)
        """
        return [eq for eq in self.equilibria if eq.feasible]

    def stable(self) -> list[Equilibrium]:
        """The stable equilibria: feasible and with a positive definite reduced Hessian.

        Examples
        --------
        >>> import cablestatics as cs
        >>> [eq.tensions.round(2).tolist() for eq in cs.solve(cs.example("fig4")).stable()]
        [[4.4, 5.87]]
        """
        return [eq for eq in self.equilibria if eq.stable]

    def path_statuses(self, taut: list[int] | tuple[int, ...]) -> list[PathStatus]:
        """The status of every path of the taut subset ``taut`` (cable indices), in the order
        of the stored start solutions; needs ``solve(..., paths=True)``.

        Raises
        ------
        InputError
            If the subset was not solved, or the solve did not keep the path statuses.
        """
        wanted = sorted(int(i) for i in taut)
        for sub in self.report.get("subsets") or []:
            if list(sub["taut"]) == wanted:
                if "path_status" not in sub:
                    raise InputError("path statuses were not kept: solve with paths=True")
                return [PathStatus(name) for name in sub["path_status"]]
        raise InputError(f"no taut subset {wanted} in this solve")

    def __len__(self) -> int:
        return len(self.equilibria)

    def __iter__(self) -> Iterator[Equilibrium]:
        return iter(self.equilibria)

    def __getitem__(self, index: int) -> Equilibrium:
        return self.equilibria[index]

    def to_dict(self) -> dict[str, Any]:
        """The result as plain Python data: what ``cablestatics solve --json`` prints.

        ``{"kind": "solve", "robot", "lengths", "all", "equilibria", "report"}``: ``robot`` is
        the whole robot (:meth:`Robot.to_dict`, the layout of a robot file, with the lengths
        solved for), so that :meth:`from_dict` (or :func:`cablestatics.load_result`) rebuilds
        the result without the robot's file. Each equilibrium is
        :meth:`Equilibrium.to_dict` preceded by its ``number``: 1 for ``result[0]``, as the
        command line's table numbers it (the same with and without ``all``). Every ``taut``
        list of cable indices (0-based) has a ``taut_names`` beside it: the cables' names.

        Examples
        --------
        >>> import json
        >>> import cablestatics as cs
        >>> d = json.loads(json.dumps(cs.solve(cs.example("fig4")).to_dict()))
        >>> d["kind"], d["robot"]["name"], d["lengths"], len(d["equilibria"])
        ('solve', 'Fig. 4 2-2 robot with distinct operation modes', [6.5, 6.5], 6)
        >>> first = d["equilibria"][0]
        >>> first["number"], first["taut"], first["taut_names"], d["report"]["method"]
        (1, [0, 1], ['1', '2'], 'closed-form')
        """
        return {
            "kind": "solve",
            "robot": self.robot.to_dict(),
            "lengths": jsonable(self.lengths),
            "all": self.all,
            "equilibria": [
                {"number": k, **eq.to_dict()} for k, eq in enumerate(self.equilibria, start=1)
            ],
            "report": jsonable(self.report),
        }

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> SolveResult:
        """The result that :meth:`to_dict` wrote (also after a JSON round trip), exactly:
        ``SolveResult.from_dict(d).to_dict() == d``.

        Raises
        ------
        InputError
            If ``data`` is not the dictionary of a solve result, or is malformed.

        Examples
        --------
        >>> import json
        >>> import cablestatics as cs
        >>> res = cs.solve(cs.example("table3"))
        >>> back = SolveResult.from_dict(json.loads(json.dumps(res.to_dict())))
        >>> len(back), back.robot.name, back.stable()[0].tensions.round(2).tolist()
        (6, 'Table III 3-3 robot', [5.26, 5.11, 5.81])
        """
        with reading("solve result"):
            document = require_kind(data, "solve", "solve result")
            robot = Robot.from_dict(document["robot"])
            lengths = readonly(document["lengths"])
            if lengths.shape != (robot.n_cables,):
                raise ValueError(
                    f"lengths of shape {lengths.shape} for a robot of {robot.n_cables} cables"
                )
            return cls(
                robot=robot.with_lengths(lengths),
                lengths=lengths,
                equilibria=[equilibrium_from_dict(robot, eq) for eq in document["equilibria"]],
                all=bool(document["all"]),
                report=copy.deepcopy(dict(document["report"])),
            )

    def to_dataframe(self) -> pd.DataFrame:
        """The equilibria as a pandas DataFrame, one row per equilibrium, indexed like the
        result (``df.loc[k]`` is ``result[k]``).

        The columns are those of :func:`cablestatics.tables.equilibrium_rows`: ``taut``,
        ``x, y, z``, ``qw, qx, qy, qz``, ``tau_<cable>``, ``stability``, ``planar_stability``,
        ``min_eigenvalue``, ``feasible``, ``stable``, ``certified``, ``multiplicity``,
        ``family``, ``residual``, and for 2-cable robots ``mode``, ``theta``, ``plane_x``,
        ``plane_z``.

        Raises
        ------
        ImportError
            If pandas is not installed (``pip install pandas``).
        """
        return to_dataframe(self.equilibria, self.robot.names)

    def _summary(self) -> str:
        report = self.report
        kept = "all" if self.all else "feasible"
        lengths = ", ".join(f"{v:g}" for v in self.lengths)
        partial = "" if self.complete else f", incomplete (stopped: {self.stopped})"
        return (
            f"SolveResult({self.robot.name!r}, lengths=({lengths}),"
            f" method={report.get('method')!r}: {report['equilibria']} equilibria, "
            f"{report['feasible']} feasible, {report['stable']} stable; {len(self)} kept ({kept})"
            f"{partial}"
        )

    def __repr__(self) -> str:
        lines = [self._summary()]
        shown = self.equilibria[:_REPR_ROWS]
        lines += [f"  [{k}] {eq!r}" for k, eq in enumerate(shown)]
        if len(self) > len(shown):
            lines.append(f"  ... {len(self) - len(shown)} more (result[k], or to_dataframe())")
        return "\n".join(lines) + ")"

    def _repr_html_(self) -> str:
        rows = equilibrium_rows(self.equilibria, self.robot.names)
        return html_table(self._summary(), rows)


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
) -> SolveResult:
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
    lengths : array_like, shape (n,), optional
        Cable lengths; by default the robot's own.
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

    Returns
    -------
    SolveResult

    Raises
    ------
    MethodError
        If the method cannot solve this robot (the closed form needs 2 cables whose attach
        points are closer to each other than the anchors are horizontally).
    RobotError
        If no lengths are given and the robot has none, or the lengths are invalid.
    InputError
        On an unknown method or invalid options.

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
    """
    model = robot_with_lengths(robot, lengths)
    concrete = _method_for(model, method)
    options: dict[str, Any] = {
        "seed": _options.seed(seed),
        **resolve_tolerances(tol, length_tol, residual_tol, tension_tol, eig_tol),
    }
    bar = None
    start = None
    if concrete == "homotopy":
        options["threads"] = _options.threads(threads)
        options["paths"] = bool(paths)
        budget = _options.timeout(timeout)
        began = time.monotonic()
        # A preparation gets half of a time budget; if it cannot finish in it, the solve runs
        # from the generic start solutions in what is left.
        start = resolve(
            model,
            start_system,
            bool(prepare),
            timeout=None if budget is None else budget / 2,
            seed=options["seed"],
            threads=options["threads"],
            progress=progress,
        )
        left = None if budget is None else max(budget - (time.monotonic() - began), 1e-3)
        options["timeout"] = left
        if start is not None:
            options["start_system"] = start._native
        options["progress"], bar = _options.progress(progress)
    else:
        _options.timeout(timeout)
    try:
        raw = _SOLVERS[concrete](model, **options)
    finally:
        if bar is not None:
            bar.close()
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
    if report["stopped"] == "interrupted":
        left = sum(not sub.get("done", True) for sub in report.get("subsets") or [])
        warnings.warn(
            f"solve interrupted: {left} taut subset(s) not solved to their end; the result "
            f"holds the {report['equilibria']} equilibria found (result.complete is False)",
            InterruptedWarning,
            stacklevel=2,
        )
    kept = found if all else [eq for eq in found if eq.feasible]
    lengths_arr = model.lengths
    assert lengths_arr is not None
    return SolveResult(
        robot=model,
        lengths=readonly(lengths_arr),
        equilibria=kept,
        all=bool(all),
        report=report,
    )
