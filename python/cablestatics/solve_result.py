"""The result of the direct problem: :class:`SolveResult` (one length vector),
:class:`SolveResults` (several), and the :class:`PathStatus` of each homotopy path."""

from __future__ import annotations

import copy
import enum
from collections.abc import Iterator, Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from ._shared.arrays import jsonable, readonly
from ._shared.documents import reading, require_kind
from ._shared.tables import html_table
from .equilibrium import Equilibrium, equilibrium_from_dict
from .errors import InputError
from .robot import Robot
from .tables import equilibrium_rows, to_dataframe

if TYPE_CHECKING:
    import pandas as pd

__all__ = ["PathStatus", "SolveResult", "SolveResults"]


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


#: Equilibria listed by ``repr(SolveResult)``; the rest are counted.
_REPR_ROWS = 20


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


class SolveResults(list[SolveResult]):
    """The results of one :func:`cablestatics.solve` of several length vectors
    (``lengths`` of shape ``(k, n)``): a list of :class:`SolveResult`, ``results[i]`` for
    ``lengths[i]``.

    After Ctrl-C the list ends with the interrupted solve (its ``stopped`` is
    ``"interrupted"``): it holds fewer than ``k`` results.

    Examples
    --------
    >>> import cablestatics as cs
    >>> results = cs.solve(cs.example("fig4"), lengths=[[6.5, 6.5], [6.5, 7.0]])
    >>> len(results), [len(r) for r in results]
    (2, [6, 6])
    """

    @property
    def complete(self) -> bool:
        """Whether every solve ran to its end (see :attr:`SolveResult.complete`)."""
        return all(result.complete for result in self)

    def to_dict(self) -> dict[str, Any]:
        """``{"kind": "solves", "results": [...]}``: each result's :meth:`SolveResult.to_dict`."""
        return {"kind": "solves", "results": [result.to_dict() for result in self]}

    def to_dataframe(self) -> pd.DataFrame:
        """Every equilibrium of every solve as one pandas DataFrame: the rows of each result's
        :meth:`SolveResult.to_dataframe`, in order, with first a column ``lengths_index`` (the
        row of ``lengths`` solved) and the index ``k`` within that result.

        Raises
        ------
        ImportError
            If pandas is not installed (``pip install pandas``).

        Examples
        --------
        >>> import cablestatics as cs
        >>> results = cs.solve(cs.example("fig4"), lengths=[[6.5, 6.5], [6.5, 7.0]])
        >>> df = results.to_dataframe()
        >>> len(df), df["lengths_index"].tolist().count(1), list(df.columns[:2])
        (12, 6, ['lengths_index', 'taut'])
        """
        import pandas as pd

        frames = []
        for index, result in enumerate(self):
            frame = result.to_dataframe()
            frame.insert(0, "lengths_index", index)
            frames.append(frame)
        if not frames:
            return pd.DataFrame({"lengths_index": []})
        return pd.concat(frames)
