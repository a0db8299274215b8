"""The inverse geometrico-static problem of a 2-cable robot (the paper's section IV-B)."""

from __future__ import annotations

import copy
import math
from collections.abc import Iterator, Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy.typing as npt

from .. import _core
from .._shared import options as _options
from .._shared.arrays import jsonable
from .._shared.documents import reading, require_kind, with_taut_names
from .._shared.tables import html_table
from ..equilibrium import Equilibrium, equilibrium_from_dict, equilibrium_from_native
from ..errors import InputError
from ..robot import Robot, require_robot
from ..tables import equilibrium_rows, to_dataframe
from ..tolerances import Tolerances, resolve_tolerances

if TYPE_CHECKING:
    import pandas as pd

    from .._core import InverseFamilyDict

__all__ = ["InverseResult", "SolutionFamily", "inverse_two_cable"]

MODES: tuple[str, ...] = ("I", "II")


@dataclass(frozen=True)
class SolutionFamily:
    """A one-parameter family of solutions of the inverse problem (the paper's Fig. 3).

    With the orientation assigned, eq. (26) may vanish identically on a line: a vertical line
    when ``x`` is assigned (the segments A1A2 and B1B2 are parallel, or one cable is vertical
    and carries the whole load), a horizontal line when ``z`` is assigned (B1, B2 and one
    anchor on a horizontal line, with G below the other attach point).

    Attributes
    ----------
    kind : str
        ``"vertical line"`` or ``"horizontal line"``.
    mode : str
        Operation mode, ``"I"`` or ``"II"``.
    theta : float
        The assigned angle.
    x, z : float or None
        The coordinate of G (paper's frame) that is constant on the line; the other is None.
    description : str
        A sentence saying why the solutions form a line.
    """

    kind: str
    mode: str
    theta: float
    x: float | None
    z: float | None
    description: str

    @classmethod
    def _from_native(cls, raw: InverseFamilyDict) -> SolutionFamily:
        x, z = raw.get("x"), raw.get("z")
        return cls(
            kind=str(raw["kind"]),
            mode=str(raw["mode"]),
            theta=float(raw["theta"]),
            x=None if x is None else float(x),
            z=None if z is None else float(z),
            description=str(raw.get("description", "")),
        )

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> SolutionFamily:
        """The family that :meth:`to_dict` wrote."""
        return cls._from_native(data)  # type: ignore[arg-type]

    def to_dict(self) -> dict[str, Any]:
        """The family as plain Python data (the keys are the attribute names)."""
        return {
            "kind": self.kind,
            "mode": self.mode,
            "theta": self.theta,
            "x": self.x,
            "z": self.z,
            "description": self.description,
        }


@dataclass(frozen=True, eq=False, repr=False)
class InverseResult:
    """Solutions of the inverse problem, as :func:`inverse_two_cable` returns them.

    Iterating over the result, ``len(result)`` and ``result[k]`` refer to :attr:`solutions`.

    Attributes
    ----------
    robot : Robot
        The robot (its own cable lengths, if any, play no role).
    query : dict
        The assigned coordinates: ``mode``, ``theta``, ``x``, ``z``, ``target`` (None where
        not assigned).
    solutions : list of Equilibrium
        The isolated solutions, whatever the sign of their tensions; each one's
        ``cable_lengths`` are the lengths that put the robot there.
    families : list of SolutionFamily
        The lines of solutions, when the assigned coordinates do not isolate them.
    report : dict or None
        For the homotopy method of :func:`cablestatics.inverse` (3 to 5 taut cables): the path
        counts ``paths``, ``finite``, ``real``, ``singular``, ``at_infinity``, ``failed``, with
        ``taut``, ``seed`` and ``seconds``. None for the closed-form 2-cable method.
    """

    robot: Robot
    query: dict[str, Any]
    solutions: list[Equilibrium]
    families: list[SolutionFamily]
    report: dict[str, Any] | None = None

    def feasible(self) -> list[Equilibrium]:
        """The solutions whose taut cables all pull."""
        return [eq for eq in self.solutions if eq.feasible]

    def stable(self) -> list[Equilibrium]:
        """The feasible solutions with a positive definite reduced Hessian."""
        return [eq for eq in self.solutions if eq.stable]

    def __len__(self) -> int:
        return len(self.solutions)

    def __iter__(self) -> Iterator[Equilibrium]:
        return iter(self.solutions)

    def __getitem__(self, index: int) -> Equilibrium:
        return self.solutions[index]

    def to_dict(self) -> dict[str, Any]:
        """The result as plain Python data: what ``cablestatics inverse --json`` prints.

        ``{"kind": "inverse", "robot", "query", "solutions", "families"}``, and ``"report"``
        when the result has one. ``robot`` is the whole robot (:meth:`Robot.to_dict`); a
        ``taut`` of the query (0-based cable indices) has ``taut_names`` beside it; each
        solution is :meth:`Equilibrium.to_dict` preceded by its ``number`` (1 for
        ``result[0]``, as the command line's table numbers it). :meth:`from_dict` reads it
        back.

        Examples
        --------
        >>> import json
        >>> import cablestatics as cs
        >>> res = cs.inverse(cs.example("table3"), [3.0, 4.0, 6.0])
        >>> d = json.loads(json.dumps(res.to_dict()))
        >>> d["kind"], d["query"]["taut"], d["query"]["taut_names"], d["solutions"][0]["number"]
        ('inverse', [0, 1, 2], ['1', '2', '3'], 1)
        >>> InverseResult.from_dict(d).to_dict() == res.to_dict()
        True
        """
        query = jsonable(self.query)
        if query.get("taut") is not None:
            query = with_taut_names(query, self.robot.names)
        data: dict[str, Any] = {
            "kind": "inverse",
            "robot": self.robot.to_dict(),
            "query": query,
            "solutions": [
                {"number": k, **eq.to_dict()} for k, eq in enumerate(self.solutions, start=1)
            ],
            "families": [family.to_dict() for family in self.families],
        }
        if self.report is not None:
            data["report"] = jsonable(self.report)
        return data

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> InverseResult:
        """The result that :meth:`to_dict` wrote (also after a JSON round trip), exactly.

        Raises
        ------
        InputError
            If ``data`` is not the dictionary of an inverse result, or is malformed.
        """
        with reading("inverse result"):
            document = require_kind(data, "inverse", "inverse result")
            robot = Robot.from_dict(document["robot"])
            query = copy.deepcopy(dict(document["query"]))
            query.pop("taut_names", None)
            report = document.get("report")
            return cls(
                robot=robot,
                query=query,
                solutions=[equilibrium_from_dict(robot, eq) for eq in document["solutions"]],
                families=[SolutionFamily.from_dict(f) for f in document["families"]],
                report=None if report is None else copy.deepcopy(dict(report)),
            )

    def to_dataframe(self) -> pd.DataFrame:
        """The solutions as a pandas DataFrame, one row per solution, with the columns of
        :meth:`cablestatics.SolveResult.to_dataframe` plus the cable lengths ``rho_<cable>``
        that put the robot there. The families are not rows (see :attr:`families`).

        Raises
        ------
        ImportError
            If pandas is not installed (``pip install pandas``).
        """
        return to_dataframe(self.solutions, self.robot.names, lengths=True)

    def _summary(self) -> str:
        given = ", ".join(f"{k}={v!r}" for k, v in self.query.items() if v is not None)
        return (
            f"InverseResult({self.robot.name!r}, {given}: {len(self.solutions)} solutions, "
            f"{len(self.families)} families"
        )

    def _repr_html_(self) -> str:
        rows = equilibrium_rows(self.solutions, self.robot.names, lengths=True)
        return html_table(self._summary() + ")", rows)

    def __repr__(self) -> str:
        lines = [self._summary()]
        lines += [f"  [{k}] {eq!r}" for k, eq in enumerate(self.solutions)]
        lines += [f"  family: {family.kind} ({family.description})" for family in self.families]
        return "\n".join(lines) + ")"


def _coordinate(value: Any, name: str) -> float | None:
    if value is None:
        return None
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise InputError(f"{name} must be a number, got {value!r}") from None
    if not math.isfinite(number):
        raise InputError(f"{name} must be a finite number, got {value!r}")
    return number


def _mode(value: Any) -> str | None:
    if value is None:
        return None
    mode = str(value).strip().upper()
    if mode not in MODES:
        raise InputError(f'mode must be "I" or "II", got {value!r}')
    return mode


def _target(value: npt.ArrayLike | None) -> tuple[float, float] | None:
    if value is None:
        return None
    arr = _options.finite_numbers(value, "target", ("xd", "zd"))
    return float(arr[0]), float(arr[1])


def _check_case(
    mode: str | None,
    theta: float | None,
    x: float | None,
    z: float | None,
    target: tuple[float, float] | None,
) -> None:
    """Raise InputError unless the assigned coordinates are one of the four cases of IV-B."""
    if theta is not None:
        if mode is None:
            raise InputError("an assigned theta needs the operation mode: give mode I or II")
        given = [name for name, v in (("x", x), ("z", z), ("target", target)) if v is not None]
        if len(given) != 1:
            raise InputError(
                "with the orientation (mode and theta) give exactly one of x, z or target"
                + (f", not {' and '.join(given)}" if given else "")
            )
        return
    if target is not None:
        raise InputError("target needs the orientation: give mode and theta too")
    if x is None or z is None:
        raise InputError(
            "give the orientation (mode and theta) and one of x, z or target, or the position "
            "(x and z)"
        )


def inverse_two_cable(
    robot: Robot,
    *,
    mode: str | None = None,
    theta: float | None = None,
    x: float | None = None,
    z: float | None = None,
    target: npt.ArrayLike | None = None,
    length_tol: float = 1e-4,
    residual_tol: float = 1e-4,
    tension_tol: float = 1e-4,
    eig_tol: float = 1e-8,
    tol: Tolerances | None = None,
) -> InverseResult:
    """Poses, cable lengths and tensions of a 2-cable robot from assigned pose coordinates.

    The four cases of the paper's section IV-B, in the paper's frame (origin at the first
    anchor, z along the weight, x horizontal towards the second anchor):

    1. ``mode``, ``theta`` and ``x``: one solution in z, or a vertical line of solutions;
    2. ``mode``, ``theta`` and ``z``: up to two solutions in x, or a horizontal line;
    3. ``mode``, ``theta`` and ``target=(xd, zd)``: the equilibria nearest to the desired
       position of G (stationary points of the distance on the curve of eq. 26, via a quartic);
    4. ``x`` and ``z``: the orientations, in one mode or (``mode=None``) both, up to 8.

    Parameters
    ----------
    robot : Robot
        A 2-cable robot; its cable lengths, if any, are not used.
    mode : {"I", "II"}, optional
        Operation mode (eqs. 21-22).
    theta : float, optional
        The angle of eqs. 21-22, radians.
    x, z : float, optional
        Coordinates of G in the paper's frame.
    target : (float, float), optional
        Desired position ``(xd, zd)`` of G.
    length_tol, residual_tol, tension_tol, eig_tol : float
        Tolerances of the statics at each solution, as in :func:`cablestatics.check`.
    tol : Tolerances, optional
        The four tolerances as one value, in place of the separate keywords.

    Returns
    -------
    InverseResult

    Raises
    ------
    InputError
        If the assigned coordinates are not one of the four cases.
    MethodError
        If the robot does not have 2 cables or violates the paper's assumption A.

    Examples
    --------
    >>> import cablestatics as cs
    >>> robot = cs.example("fig4")
    >>> eq = cs.solve(robot).stable()[0]                    # Table I, row 1
    >>> x, z = eq.plane_position
    >>> res = cs.inverse_two_cable(robot, mode="I", theta=eq.theta, x=x)
    >>> len(res), round(float(res[0].plane_position[1]), 4)
    (1, 6.2996)
    >>> res[0].cable_lengths.round(6).tolist(), res[0].tensions.round(2).tolist()
    ([6.5, 6.5], [4.4, 5.87])
    >>> orientations = cs.inverse_two_cable(robot, x=x, z=z)
    >>> len(orientations) <= 8, any(abs(s.theta - eq.theta) < 1e-9 for s in orientations)
    (True, True)
    """
    require_robot(robot)
    the_mode = _mode(mode)
    the_theta = _coordinate(theta, "theta")
    the_x = _coordinate(x, "x")
    the_z = _coordinate(z, "z")
    the_target = _target(target)
    _check_case(the_mode, the_theta, the_x, the_z, the_target)
    raw = _core.inverse_two_cable(
        robot._native,
        mode=the_mode,
        theta=the_theta,
        x=the_x,
        z=the_z,
        target=the_target,
        **resolve_tolerances(tol, length_tol, residual_tol, tension_tol, eig_tol),
    )
    query = {
        "mode": the_mode,
        "theta": the_theta,
        "x": the_x,
        "z": the_z,
        "target": None if the_target is None else list(the_target),
    }
    return InverseResult(
        robot=robot,
        query=query,
        solutions=[equilibrium_from_native(robot, eq) for eq in raw["solutions"]],
        families=[SolutionFamily._from_native(f) for f in raw.get("families", [])],
    )
