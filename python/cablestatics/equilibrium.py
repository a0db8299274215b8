"""One equilibrium found by a solver: the statics at its pose plus what the solver knows."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from ._shared.arrays import jsonable, readonly
from .pose import Pose, quaternion_product
from .robot import Robot
from .statics import CheckResult, check_fields, native_check_dict

if TYPE_CHECKING:
    from ._core import EquilibriumDict

__all__ = ["Equilibrium"]


def _theta(value: Any) -> float | None:
    return None if value is None else float(value)


def _plane_position(value: Any) -> np.ndarray | None:
    return None if value is None else readonly(value).reshape(2)


def _optional_array(value: Any, shape: tuple[int, ...]) -> np.ndarray | None:
    return None if value is None else readonly(value).reshape(shape)


def _arcs(value: Any) -> list[tuple[float, float]] | None:
    return None if value is None else [(float(lo), float(hi)) for lo, hi in value]


def _optional_strings(value: Any) -> list[str] | None:
    return None if value is None else [str(v) for v in value]


def _optional_string(value: Any) -> str | None:
    return None if value is None else str(value)


@dataclass(frozen=True, eq=False, repr=False)
class Equilibrium(CheckResult):
    """An equilibrium pose found by :func:`cablestatics.solve` or
    :func:`cablestatics.inverse_two_cable`, with its statics and stability.

    It has every attribute of :class:`cablestatics.CheckResult` (the statics, the matrices of
    eqs. 18-20 and both stability classes at the pose), plus the following.

    Attributes
    ----------
    mode : str or None
        Operation mode ``"I"`` or ``"II"`` of a 2-cable robot (paper, eqs. 21-22), else None.
    theta : float or None
        The angle theta of eqs. 21-22 in ``[0, 2 pi)``, in the paper's frame, else None.
    plane_position : ndarray, shape (2,), or None
        ``(x, z)`` of G in the paper's frame of a 2-cable robot (origin at the first anchor,
        z along the weight, x horizontal towards the second anchor), else None.
    multiplicity : int
        Number of solutions of the solver that coincide at this pose (2 for the poses of a
        robot whose operation modes coincide, such as the paper's Fig. 5 robot).
    family : str or None
        Description of the one-parameter family the pose belongs to, if it is not isolated
        (e.g. ``"rotation about the line B1B2"``), else None.
    family_axis : ndarray, shape (3,), or None
        Unit direction (base frame) of the free rotation of the family, through G or through
        the vertical cable's attach point; None if not a family or if the whole orientation is
        free.
    family_arcs : list of (float, float) or None
        Intervals of the family's rotation angle (radians, relative to this pose, within
        ``[-pi, pi]``) on which no slack cable is stretched: ``[(-pi, pi)]`` if every member
        is feasible, ``[]`` if none is. None if not a family.
    tension_range : ndarray, shape (n, 2), or None
        For a statically indeterminate pose (the taut cables' wrenches are dependent, so the
        tensions are not unique), the smallest and largest tension of each cable over every
        admissible distribution (all tensions nonnegative); :attr:`tensions` is then the mean
        of :attr:`tension_vertices`, which balances the weight to round-off. None when the
        tensions are unique.
    tension_vertices : ndarray, shape (k, n), or None
        For a statically indeterminate pose, the tension of every cable at each vertex of the
        polytope of admissible distributions (0 for slack cables). None when the tensions are
        unique.
    vertex_stability : list of str, or None
        For a statically indeterminate pose, the spatial stability class at each vertex of
        :attr:`tension_vertices`. The pseudo-Hessian is linear in the tensions, so ``">"`` at
        every vertex means positive definite at every admissible distribution.
    stable_distributions : str or None
        For a statically indeterminate pose, ``"every"`` when the reduced Hessian is positive
        definite at every vertex (hence at every distribution), ``"some"`` when it is at some
        vertex or at the listed distribution (enough for :attr:`stable`), ``"none"``
        otherwise. None when the tensions are unique.
    certified : bool or None
        True if an interval Krawczyk test proved that a small box around the pose holds exactly
        one equilibrium of its taut cables (the homotopy solver tests every isolated real
        equilibrium of two or more taut cables); False if the test failed (a singular or
        ill-conditioned solution, or a member of a family); None if no test was made (the
        closed-form 2-cable solver, one taut cable, taut cables all attached at G).

    Examples
    --------
    >>> import cablestatics as cs
    >>> eq = cs.solve(cs.example("fig4")).stable()[0]
    >>> eq.mode, round(eq.theta, 4), eq.plane_position.round(4).tolist()
    ('I', 0.4401, [2.8195, 6.2996])
    >>> eq.tensions.round(2).tolist(), eq.stability, eq.planar_stability
    ([4.4, 5.87], '>', '>')
    """

    mode: str | None
    theta: float | None
    plane_position: np.ndarray | None
    multiplicity: int
    family: str | None
    family_axis: np.ndarray | None
    family_arcs: list[tuple[float, float]] | None
    tension_range: np.ndarray | None
    tension_vertices: np.ndarray | None
    vertex_stability: list[str] | None
    stable_distributions: str | None
    certified: bool | None

    def to_dict(self) -> dict[str, Any]:
        """The equilibrium as plain Python data, in the JSON layout of ``cablestatics solve``.

        The statics keys of :meth:`cablestatics.CheckResult.to_dict` (all but ``kind``,
        ``robot_name`` and ``cable_names``, which the result holding the equilibrium carries;
        with this equilibrium's ``certified``, ``multiplicity`` and ``family``), then
        ``family_axis``, ``family_arcs``, ``tension_range``, ``tension_vertices``,
        ``vertex_stability``, ``stable_distributions``, ``mode``, ``theta`` and
        ``plane_position``. Non-finite numbers become None. :func:`equilibrium_from_dict` reads
        it back.

        Examples
        --------
        >>> import cablestatics as cs
        >>> d = cs.solve(cs.example("fig4")).stable()[0].to_dict()
        >>> d["mode"], round(d["theta"], 4), d["multiplicity"], d["family"], d["taut"]
        ('I', 0.4401, 1, None, [0, 1])
        """
        data = self._statics_dict()
        data["certified"] = self.certified
        data["multiplicity"] = self.multiplicity
        data["family"] = self.family
        data["family_axis"] = jsonable(self.family_axis)
        data["family_arcs"] = (
            None if self.family_arcs is None else [list(a) for a in self.family_arcs]
        )
        data["tension_range"] = jsonable(self.tension_range)
        data["tension_vertices"] = jsonable(self.tension_vertices)
        data["vertex_stability"] = (
            None if self.vertex_stability is None else list(self.vertex_stability)
        )
        data["stable_distributions"] = self.stable_distributions
        data["mode"] = self.mode
        data["theta"] = jsonable(self.theta)
        data["plane_position"] = jsonable(self.plane_position)
        return data

    def __repr__(self) -> str:
        parts = []
        if self.mode is not None:
            parts.append(f"mode={self.mode!r}")
        if self.theta is not None and math.isfinite(self.theta):
            parts.append(f"theta={self.theta:.6g}")
        if self.plane_position is not None:
            parts.append("G=(" + ", ".join(f"{v:.6g}" for v in self.plane_position) + ")")
        else:
            parts.append("position=(" + ", ".join(f"{v:.6g}" for v in self.position) + ")")
        planar = "None" if self.planar_stability is None else repr(self.planar_stability)
        taut = [self.cable_names[i] for i in self.taut]
        tensions = ", ".join(f"{t:.4g}" for t in self.tensions)
        extra = ""
        if self.multiplicity != 1:
            extra += f", multiplicity={self.multiplicity}"
        if self.family is not None:
            extra += f", family={self.family!r}"
        return (
            f"Equilibrium({', '.join(parts)}, stability={self.stability!r}, "
            f"planar_stability={planar}, feasible={self.feasible}, stable={self.stable},\n"
            f"            taut cables={taut}, tensions=({tensions}){extra})"
        )


def equilibrium_from_native(robot: Robot, raw: EquilibriumDict) -> Equilibrium:
    """The :class:`Equilibrium` of a solver's native dictionary, for the robot it solved."""
    mode = raw.get("mode")
    certified = raw.get("certified")
    family = raw.get("family")
    return Equilibrium(
        **check_fields(robot, raw),
        mode=None if mode is None else str(mode),
        theta=_theta(raw.get("theta")),
        plane_position=_plane_position(raw.get("plane_position")),
        multiplicity=int(raw.get("multiplicity", 1)),
        family=None if family is None else str(family),
        family_axis=_optional_array(raw.get("family_axis"), (3,)),
        family_arcs=_arcs(raw.get("family_arcs")),
        tension_range=_optional_array(raw.get("tension_range"), (-1, 2)),
        tension_vertices=_optional_array(raw.get("tension_vertices"), (-1, robot.n_cables)),
        vertex_stability=_optional_strings(raw.get("vertex_stability")),
        stable_distributions=_optional_string(raw.get("stable_distributions")),
        certified=None if certified is None else bool(certified),
    )


def equilibrium_from_dict(robot: Robot, data: Mapping[str, Any]) -> Equilibrium:
    """The :class:`Equilibrium` that :meth:`Equilibrium.to_dict` wrote, of ``robot`` (the
    robot of the result holding it, which names the robot and its cables), exactly.

    Examples
    --------
    >>> import json
    >>> import cablestatics as cs
    >>> res = cs.solve(cs.example("fig4"))
    >>> d = json.loads(json.dumps(res[0].to_dict()))
    >>> equilibrium_from_dict(res.robot, d).to_dict() == res[0].to_dict()
    True
    """
    return equilibrium_from_native(robot, native_check_dict(data))  # type: ignore[arg-type]


def rotation_angle(q1: np.ndarray, q2: np.ndarray) -> float:
    """Angle (radians, in [0, pi]) of the rotation between two unit quaternions."""
    dot = abs(float(np.dot(q1, q2)))
    cross = float(np.linalg.norm(q1[0] * q2[1:] - q2[0] * q1[1:] + np.cross(q1[1:], q2[1:])))
    return 2.0 * math.atan2(cross, dot)


def _family_axis(eq: Equilibrium) -> np.ndarray | None:
    """Unit axis (base frame) of the free rotation of a family; None for an isolated
    equilibrium, or when the whole orientation is free (every taut cable attached at G)."""
    return None if eq.family_axis is None else np.asarray(eq.family_axis)


def _family_angle(eq: Equilibrium, quaternion: np.ndarray) -> float:
    """Rotation angle from the nearest member of ``eq``'s family of rotations."""
    axis = _family_axis(eq)
    if axis is None:
        return 0.0  # the whole orientation is free
    conj = np.array(eq.quaternion) * np.array([1.0, -1.0, -1.0, -1.0])
    delta = quaternion_product(quaternion, conj)  # base-frame rotation from eq to the pose
    along = float(np.dot(delta[1:], axis))
    # Turning about the axis can cancel the axial part of delta: what is left is the rest.
    off_axis = float(np.linalg.norm(delta[1:] - along * axis))
    return 2.0 * math.atan2(off_axis, math.hypot(float(delta[0]), along))


def pose_distance(eq: Equilibrium, pose: Pose) -> tuple[float, float]:
    """Distance of G from the equilibrium's G, and rotation angle (radians) between them.

    For a family of equilibria (a free rotation about an axis through G), the angle is
    measured from the family's nearest member, about the equilibrium's ``family_axis``; a
    family whose whole orientation is free (every taut cable attached at G) has angle 0.

    Examples
    --------
    >>> import cablestatics as cs
    >>> eq = cs.solve(cs.example("table3"), progress=False).stable()[0]
    >>> moved = cs.Pose(eq.position + [0, 0, 0.003], eq.quaternion)
    >>> [round(v, 9) for v in pose_distance(eq, moved)]
    [0.003, 0.0]
    """
    position = float(np.linalg.norm(pose.position - eq.position))
    if eq.family is not None:
        return position, _family_angle(eq, np.array(pose.quaternion))
    return position, rotation_angle(np.array(eq.quaternion), np.array(pose.quaternion))


@dataclass(frozen=True, eq=False)
class NearestEquilibrium:
    """The predicted equilibrium nearest to the pose where a motion came to rest: of a fall
    (:func:`~cablestatics.settle`) or of a MuJoCo simulation.

    Attributes
    ----------
    equilibrium : Equilibrium
        The equilibrium.
    index : int
        Its index in the list of equilibria compared with.
    position_error : float
        Distance of G at rest from the equilibrium's G.
    angle_error : float
        Rotation angle (radians) between the two orientations, as :func:`pose_distance`
        measures it (from the nearest member of a family).
    """

    equilibrium: Equilibrium
    index: int
    position_error: float
    angle_error: float

    def to_dict(self) -> dict[str, Any]:
        """``index``, ``stability``, ``feasible``, ``stable``, ``taut`` (0-based indices),
        ``taut_names`` (those cables' names), ``position``,
        ``quaternion`` and ``tensions`` of the equilibrium. Non-finite numbers become None."""
        eq = self.equilibrium
        return {
            "index": self.index,
            "stability": eq.stability,
            "feasible": eq.feasible,
            "stable": eq.stable,
            "taut": list(eq.taut),
            "taut_names": [eq.cable_names[i] for i in eq.taut],
            "position": jsonable(eq.position),
            "quaternion": jsonable(eq.quaternion),
            "tensions": jsonable(eq.tensions),
        }


class ComparedRest:
    """What a motion that came to rest says of the equilibria it was compared with; mixed into
    the result types that hold ``match``, a :class:`NearestEquilibrium` or None."""

    match: NearestEquilibrium | None

    @property
    def nearest(self) -> Equilibrium | None:
        """The compared equilibrium nearest to the rest pose (smallest ``position_error / l +
        angle_error``, ``l`` the robot's characteristic length); None if there was none."""
        return None if self.match is None else self.match.equilibrium

    @property
    def nearest_index(self) -> int | None:
        """Index of :attr:`nearest` in the list compared with."""
        return None if self.match is None else self.match.index

    @property
    def position_error(self) -> float:
        """Distance of G at rest from the nearest equilibrium's G (nan if none)."""
        return math.nan if self.match is None else self.match.position_error

    @property
    def angle_error(self) -> float:
        """Rotation angle (radians) between the rest pose and the nearest equilibrium (nan if
        none)."""
        return math.nan if self.match is None else self.match.angle_error


def nearest_equilibrium(
    robot: Robot, equilibria: Sequence[Equilibrium], pose: Pose
) -> NearestEquilibrium | None:
    """The equilibrium nearest to ``pose``, None if there is none, with the distance of G and
    the rotation angle (radians) from it, as :func:`pose_distance` measures them.

    Distances are compared as ``position / robot.characteristic_length + angle``.
    """
    best: NearestEquilibrium | None = None
    score = math.inf
    scale = robot.characteristic_length
    for k, eq in enumerate(equilibria):
        position, angle = pose_distance(eq, pose)
        if (here := position / scale + angle) < score:
            score = here
            best = NearestEquilibrium(eq, k, position, angle)
    return best
