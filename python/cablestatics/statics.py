"""Statics and stability of the robot at a given pose."""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt

from . import _core
from ._shared.arrays import jsonable, readonly
from ._shared.documents import number, reading, require_kind
from ._shared.tables import html_table
from .errors import InputError
from .pose import Pose, as_pose, canonical_quaternion
from .robot import Robot, require_robot
from .tolerances import Tolerances, resolve_tolerances

if TYPE_CHECKING:
    from ._core import CheckDict

__all__ = ["CheckResult", "check"]


def _taut_indices(taut: Iterable[int] | npt.ArrayLike | None, n: int) -> list[int] | None:
    """Taut cables as sorted 0-based indices; accepts indices or a boolean mask of shape (n,)."""
    if taut is None:
        return None
    invalid = "taut must be cable indices (0-based integers) or a boolean mask"
    try:
        arr = np.asarray(taut if isinstance(taut, np.ndarray) else list(taut))  # type: ignore[arg-type]
    except TypeError:
        raise InputError(invalid) from None
    if arr.size == 0:
        return []
    if arr.dtype == np.bool_:
        if arr.shape != (n,):
            raise InputError(f"taut mask must have shape ({n},), got {arr.shape}")
        return [int(i) for i in np.flatnonzero(arr)]
    if arr.ndim != 1 or not np.issubdtype(arr.dtype, np.integer):
        raise InputError(invalid)
    indices = [int(i) for i in arr]
    for i in indices:
        if not 0 <= i < n:
            raise InputError(f"taut cable index {i} is out of range for {n} cables (0-based)")
    if len(set(indices)) != len(indices):
        raise InputError(f"taut cable indices repeat: {indices}")
    return sorted(indices)


def _pushing(raw: CheckDict) -> list[int]:
    return [i for i in raw["taut"] if raw["tensions"][i] < 0]


def check_fields(robot: Robot, raw: CheckDict) -> dict[str, Any]:
    """The :class:`CheckResult` fields of a native ``check`` dictionary (also used by the
    result types of the solvers, whose equilibria carry the same dictionary)."""
    return named_check_fields(robot.name, robot.names, raw)


def named_check_fields(
    robot_name: str, cable_names: Sequence[str], raw: CheckDict
) -> dict[str, Any]:
    """:func:`check_fields` for a robot known by its name and its cables' names only."""
    planar = raw.get("planar_eigenvalues")
    normal = raw.get("plane_normal")
    null_space = readonly(raw["null_space"]).reshape(6, -1)
    k = null_space.shape[1]
    return {
        "robot_name": str(robot_name),
        "cable_names": tuple(str(name) for name in cable_names),
        "taut": [int(i) for i in raw["taut"]],
        "position": readonly(raw["position"]),
        "quaternion": readonly(canonical_quaternion(raw["quaternion"])),
        "distances": readonly(raw["distances"]),
        "cable_lengths": readonly(raw["cable_lengths"]),
        "tensions": readonly(raw["tensions"]),
        "force_residual": readonly(raw["force_residual"]),
        "moment_residual": readonly(raw["moment_residual"]),
        "residual": number(raw["residual"]),
        "equilibrium": bool(raw["equilibrium"]),
        "stability": str(raw["stability"]),
        "eigenvalues": readonly(raw["eigenvalues"]),
        "planar_stability": raw.get("planar_stability"),
        "planar_eigenvalues": None if planar is None else readonly(planar),
        "feasible": bool(raw["feasible"]),
        "stable": bool(raw["stable"]),
        "stretched": [int(i) for i in raw["stretched"]],
        "short": [int(i) for i in raw.get("short", [])],
        "pushing": [int(i) for i in raw.get("pushing", _pushing(raw))],
        "rank": int(raw.get("rank", len(raw["taut"]))),
        "plane_normal": None if normal is None else readonly(normal),
        "hessian": readonly(raw["hessian"]),
        "jacobian": readonly(raw["jacobian"]).reshape(-1, 6),
        "null_space": null_space,
        "reduced_hessian": readonly(raw["reduced_hessian"]).reshape(k, k),
        "length_scale": number(raw["length_scale"]),
    }


def native_check_dict(data: Mapping[str, Any]) -> dict[str, Any]:
    """The native ``check`` dictionary of the JSON layout of :meth:`CheckResult.to_dict`, for
    :func:`named_check_fields`: the inverse of the renaming ``to_dict`` makes."""
    raw = dict(data)
    residual = raw.pop("residual")
    raw["force_residual"] = residual["force"]
    raw["moment_residual"] = residual["moment"]
    raw["residual"] = residual["relative"]
    return raw


@dataclass(frozen=True, eq=False, repr=False)
class CheckResult:
    """Statics and stability of a robot at one pose, as :func:`check` returns it.

    Cable arrays have one entry per cable, in cable order; indices are 0-based.

    Attributes
    ----------
    robot_name : str
        Name of the robot.
    cable_names : tuple of str
        Cable names.
    taut : list of int
        Taut cables, sorted.
    position, quaternion : ndarray
        The pose (unit quaternion, ``w, x, y, z``).
    distances : ndarray, shape (n,)
        ``|B_i - A_i|``.
    cable_lengths : ndarray, shape (n,)
        Cable lengths ``rho_i`` (the distance where the robot has no lengths).
    tensions : ndarray, shape (n,)
        Cable tensions; 0 for slack cables.
    force_residual, moment_residual : ndarray, shape (3,)
        Unbalanced force and moment about G.
    residual : float
        Relative residual ``max(|f| / Q, |m| / (Q L))``.
    equilibrium : bool
        ``residual <= residual_tol``.
    stability : str
        Class of the reduced Hessian: one of :data:`cablestatics.STABILITY_CLASSES`.
    eigenvalues : ndarray, shape (k,)
        Eigenvalues of the reduced Hessian, ascending.
    planar_stability : str or None
        Class of the planar reduced Hessian (eqs. 30-32) when the taut cables and G lie in
        one vertical plane, else None.
    planar_eigenvalues : ndarray or None
        Its eigenvalues.
    feasible : bool
        No taut cable pushes, no cable is stretched and no taut cable is short.
    stable : bool
        In equilibrium, feasible, and ``stability`` is ``">"`` or ``"rigid"``.
    stretched : list of int
        Cables whose distance exceeds their length.
    short : list of int
        Taut cables whose distance is shorter than their length.
    pushing : list of int
        Taut cables with a negative tension (below ``-tension_tol * Q``).
    rank : int
        Rank of the taut cables' constraint Jacobian.
    plane_normal : ndarray or None
        Horizontal normal of the vertical plane of the planar variant, when it applies.
    hessian : ndarray, shape (6, 6)
        Pseudo-Hessian ``H`` (eq. 18).
    jacobian : ndarray, shape (m, 6)
        Constraint pseudo-Jacobian ``J`` (eq. 19).
    null_space : ndarray, shape (6, k)
        Basis ``N`` of the null space of ``J``.
    reduced_hessian : ndarray, shape (k, k)
        ``N^T H N`` (eq. 20).
    length_scale : float
        Length used to make the residual and the eigenvalues relative.
    """

    robot_name: str
    cable_names: tuple[str, ...]
    taut: list[int]
    position: np.ndarray
    quaternion: np.ndarray
    distances: np.ndarray
    cable_lengths: np.ndarray
    tensions: np.ndarray
    force_residual: np.ndarray
    moment_residual: np.ndarray
    residual: float
    equilibrium: bool
    stability: str
    eigenvalues: np.ndarray
    planar_stability: str | None
    planar_eigenvalues: np.ndarray | None
    feasible: bool
    stable: bool
    stretched: list[int]
    short: list[int]
    pushing: list[int]
    rank: int
    plane_normal: np.ndarray | None
    hessian: np.ndarray
    jacobian: np.ndarray
    null_space: np.ndarray
    reduced_hessian: np.ndarray
    length_scale: float

    @classmethod
    def _from_native(cls, robot: Robot, raw: CheckDict) -> CheckResult:
        return cls(**check_fields(robot, raw))

    @property
    def pose(self) -> Pose:
        """The pose that was checked."""
        return Pose(self.position, self.quaternion)

    def to_dict(self) -> dict[str, Any]:
        """The result as plain Python data: what ``cablestatics check --json`` prints.

        ``kind`` (``"check"``), ``robot_name`` and ``cable_names``, then the statics in the
        JSON layout of an equilibrium: ``taut`` (0-based indices) and ``taut_names`` (those
        cables' names), ``position, quaternion, tensions, cable_lengths, stability,
        eigenvalues, planar_stability, feasible, stable, certified, multiplicity, family,
        distances, residual, equilibrium, planar_eigenvalues``, and the rest of the attributes
        (``stretched``, ``short``, ``pushing``, ``rank``, ``plane_normal``, ``hessian``,
        ``jacobian``, ``null_space``, ``reduced_hessian``, ``length_scale``), so that
        :meth:`from_dict` rebuilds the same result. ``certified`` is None (a check does not
        certify), ``multiplicity`` is 1 and ``family`` None. ``residual`` is ``{"force": [...],
        "moment": [...], "relative": x}``. Non-finite numbers become None.

        Examples
        --------
        >>> import json
        >>> from cablestatics import example
        >>> res = check(example("table3"),
        ...             Pose([2.931333, 4.076890, 6.045191], [1, -3.355398, 0.542536, 1.711023]))
        >>> d = res.to_dict()
        >>> d["kind"], d["stability"], [round(t, 2) for t in d["tensions"]]
        ('check', '>', [5.26, 5.11, 5.81])
        >>> back = json.loads(json.dumps(d))
        >>> back["taut"], back["taut_names"]
        ([0, 1, 2], ['1', '2', '3'])
        >>> CheckResult.from_dict(back).to_dict() == d
        True
        """
        return {
            "kind": "check",
            "robot_name": self.robot_name,
            "cable_names": list(self.cable_names),
            **self._statics_dict(),
        }

    def _statics_dict(self) -> dict[str, Any]:
        """The statics at the pose, in the JSON layout every equilibrium shares."""
        return {
            "taut": list(self.taut),
            "taut_names": [self.cable_names[i] for i in self.taut],
            "position": jsonable(self.position),
            "quaternion": jsonable(self.quaternion),
            "tensions": jsonable(self.tensions),
            "cable_lengths": jsonable(self.cable_lengths),
            "stability": self.stability,
            "eigenvalues": jsonable(self.eigenvalues),
            "planar_stability": self.planar_stability,
            "feasible": self.feasible,
            "stable": self.stable,
            "certified": None,
            "multiplicity": 1,
            "family": None,
            "distances": jsonable(self.distances),
            "residual": {
                "force": jsonable(self.force_residual),
                "moment": jsonable(self.moment_residual),
                "relative": jsonable(self.residual),
            },
            "equilibrium": self.equilibrium,
            "planar_eigenvalues": jsonable(self.planar_eigenvalues),
            "stretched": list(self.stretched),
            "short": list(self.short),
            "pushing": list(self.pushing),
            "rank": self.rank,
            "plane_normal": jsonable(self.plane_normal),
            "hessian": jsonable(self.hessian),
            "jacobian": jsonable(self.jacobian),
            "null_space": jsonable(self.null_space),
            "reduced_hessian": jsonable(self.reduced_hessian),
            "length_scale": jsonable(self.length_scale),
        }

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> CheckResult:
        """The result that :meth:`to_dict` wrote (also after a JSON round trip), exactly.

        Raises
        ------
        InputError
            If ``data`` is not the dictionary of a check result, or is malformed.
        """
        with reading("check result"):
            document = require_kind(data, "check", "check result")
            raw: Any = native_check_dict(document)
            return cls(**named_check_fields(document["robot_name"], document["cable_names"], raw))

    def _repr_html_(self) -> str:
        """The repr as a title over one row per cable: distance, length, taut, tension."""
        taut = set(self.taut)
        rows = [
            {
                "cable": name,
                "distance": float(self.distances[i]),
                "length": float(self.cable_lengths[i]),
                "taut": i in taut,
                "tension": float(self.tensions[i]),
            }
            for i, name in enumerate(self.cable_names)
        ]
        return html_table(" ".join(repr(self).split()), rows)

    def __repr__(self) -> str:
        taut = [self.cable_names[i] for i in self.taut]
        tensions = ", ".join(f"{t:.4g}" for t in self.tensions)
        eigenvalues = ", ".join(f"{e:.4g}" for e in self.eigenvalues)
        planar = "None" if self.planar_stability is None else repr(self.planar_stability)
        return (
            f"CheckResult(stability={self.stability!r}, planar_stability={planar}, "
            f"stable={self.stable}, feasible={self.feasible}, equilibrium={self.equilibrium},\n"
            f"            taut cables={taut}, tensions=({tensions}), "
            f"eigenvalues=({eigenvalues}), residual={self.residual:.3g})"
        )


def check(
    robot: Robot,
    pose: Pose | tuple[npt.ArrayLike, npt.ArrayLike],
    taut: Iterable[int] | npt.ArrayLike | None = None,
    *,
    length_tol: float = 1e-4,
    residual_tol: float = 1e-4,
    tension_tol: float = 1e-4,
    eig_tol: float = 1e-8,
    tol: Tolerances | None = None,
) -> CheckResult:
    """Statics, feasibility and stability of ``robot`` at ``pose``.

    Computes the cable tensions that balance the weight with the taut cables, the residual,
    the reduced Hessian (paper eqs. 18-20) and its class, and the planar class when it applies.

    Parameters
    ----------
    robot : Robot
        The robot.
    pose : Pose or (position, quaternion)
        The pose of the platform.
    taut : iterable of int or boolean mask, optional
        Taut cables, 0-based. By default the cables whose distance equals their length to
        within ``length_tol`` (relative); that needs cable lengths.
    length_tol : float, default 1e-4
        Relative tolerance on ``| |s_i| - rho_i |`` for deciding which cables are taut and
        whether a slack cable is stretched.
    residual_tol : float, default 1e-4
        Largest relative residual counted as an equilibrium.
    tension_tol : float, default 1e-4
        A taut cable pushes if its tension is below ``-tension_tol * weight``.
    eig_tol : float, default 1e-8
        An eigenvalue is zero if its magnitude is at most ``eig_tol`` times the norm of the
        (scaled) Hessian.
    tol : Tolerances, optional
        The four tolerances as one value, in place of the separate keywords.

    Returns
    -------
    CheckResult

    Raises
    ------
    RobotError
        If ``taut`` is None and the robot has no cable lengths.
    InputError
        On invalid taut cables or pose.

    Examples
    --------
    >>> from cablestatics import example
    >>> res = check(example("table3"),
    ...             Pose([2.931333, 4.076890, 6.045191], [1, -3.355398, 0.542536, 1.711023]))
    >>> res.stability, res.stable, res.taut
    ('>', True, [0, 1, 2])
    >>> res.tensions.round(2)
    array([5.26, 5.11, 5.81])
    """
    require_robot(robot)
    the_pose = as_pose(pose)
    indices = _taut_indices(taut, robot.n_cables)
    raw = _core.check(
        robot._native,
        np.array(the_pose.position),
        np.array(the_pose.quaternion),
        indices,
        **resolve_tolerances(tol, length_tol, residual_tol, tension_tol, eig_tol, validate=False),
    )
    return CheckResult._from_native(robot, raw)
