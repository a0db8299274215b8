"""Platform pose: position of the centre of mass and orientation as a unit quaternion."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from . import _core
from ._shared.arrays import readonly
from .errors import InputError, PoseError

__all__ = ["Pose", "as_pose", "canonical_quaternion", "quaternion_product"]

# Below this |w| the Euler parameters are not rescaled to e0 = 1 (half-turns have w = 0).
_HALF_TURN_W = 1e-12


def _components(value: Any, field_name: str, count: int) -> np.ndarray:
    try:
        arr = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise PoseError(f"{field_name} must be {count} numbers") from None
    if arr.shape != (count,):
        got = arr.size if arr.ndim <= 1 else f"shape {arr.shape}"
        raise PoseError(f"{field_name} must have {count} components, got {got}")
    if not np.all(np.isfinite(arr)):
        raise PoseError(f"{field_name} must be finite numbers, got {arr.tolist()}")
    return np.ascontiguousarray(arr)


def _identity() -> np.ndarray:
    return np.array([1.0, 0.0, 0.0, 0.0])


@dataclass(frozen=True, eq=False, init=False)
class Pose:
    """Pose of the platform: position of its centre of mass G and its orientation.

    The orientation is a quaternion ``(w, x, y, z)``, scalar first, Hamilton convention; it is
    normalised on construction (its sign is kept). The paper's Euler parameters
    ``(e0, e1, e2, e3)`` are the same quaternion unnormalised, so they can be passed directly.

    Parameters
    ----------
    position : array_like, shape (3,)
        Position of G in the base frame.
    quaternion : array_like, shape (4,), default (1, 0, 0, 0)
        Orientation; any non-zero scale.

    Raises
    ------
    PoseError
        On a wrong number of components, non-finite numbers or a zero quaternion.

    Examples
    --------
    >>> pose = Pose([0, 0, 1], [2, 0, 0, 2])
    >>> pose.quaternion.round(6)
    array([0.707107, 0.      , 0.      , 0.707107])
    >>> pose.rotation_matrix.round(6) + 0.0
    array([[ 0., -1.,  0.],
           [ 1.,  0.,  0.],
           [ 0.,  0.,  1.]])
    >>> pose.euler_parameters
    array([1., 0., 0., 1.])
    """

    position: np.ndarray
    quaternion: np.ndarray

    def __init__(self, position: npt.ArrayLike, quaternion: npt.ArrayLike | None = None) -> None:
        position = _components(position, "position", 3)
        quaternion = _components(_identity() if quaternion is None else quaternion, "quaternion", 4)
        unit = np.asarray(_core.normalize_quaternion(quaternion), dtype=np.float64)
        object.__setattr__(self, "position", readonly(position))
        object.__setattr__(self, "quaternion", readonly(unit))

    @classmethod
    def from_matrix(cls, position: npt.ArrayLike, matrix: npt.ArrayLike) -> Pose:
        """Pose from a position and a rotation matrix (platform frame to base frame).

        Raises
        ------
        PoseError
            If ``matrix`` is not a 3x3 rotation matrix.

        Examples
        --------
        >>> Pose.from_matrix([1, 2, 3], [[1, 0, 0], [0, -1, 0], [0, 0, -1]]).quaternion + 0.0
        array([0., 1., 0., 0.])
        """
        try:
            rot = np.asarray(matrix, dtype=np.float64)
        except (TypeError, ValueError):
            raise PoseError("rotation matrix must be 3x3 numbers") from None
        if rot.shape != (3, 3):
            raise PoseError(f"rotation matrix must have shape (3, 3), got {rot.shape}")
        if not np.all(np.isfinite(rot)):
            raise PoseError("rotation matrix must be finite numbers")
        quaternion = _core.matrix_to_quaternion(np.ascontiguousarray(rot))
        return cls(position, quaternion)

    @classmethod
    def from_euler_parameters(cls, position: npt.ArrayLike, euler: npt.ArrayLike) -> Pose:
        """Pose from the paper's Euler parameters ``(e0, e1, e2, e3)`` (an unnormalised
        quaternion, as printed in its tables with ``e0 = 1``).

        Examples
        --------
        >>> pose = Pose.from_euler_parameters([0, 0, 5], [1, 1, 0, 0])
        >>> pose.quaternion.round(6)
        array([0.707107, 0.707107, 0.      , 0.      ])
        """
        return cls(position, _components(euler, "euler parameters", 4))

    @property
    def rotation_matrix(self) -> np.ndarray:
        """Rotation matrix ``R`` (platform frame to base frame), shape (3, 3)."""
        return readonly(_core.quaternion_to_matrix(np.array(self.quaternion)))

    @property
    def euler_parameters(self) -> np.ndarray:
        """The quaternion scaled so that ``e0 = 1``, as the paper prints it.

        For a half-turn (``w = 0``, to within 1e-12) no such scaling exists and the unit
        quaternion is returned.

        Examples
        --------
        >>> Pose([0, 0, 0], [0, 0, 1, 0]).euler_parameters
        array([0., 0., 1., 0.])
        """
        q = np.array(self.quaternion)
        if abs(q[0]) > _HALF_TURN_W:
            q = q / q[0]
        q.flags.writeable = False
        return q

    def to_dict(self) -> dict[str, list[float]]:
        """``{"position": [...], "quaternion": [...]}`` as plain lists.

        Examples
        --------
        >>> Pose([1, 2, 3]).to_dict()
        {'position': [1.0, 2.0, 3.0], 'quaternion': [1.0, 0.0, 0.0, 0.0]}
        """
        return {"position": self.position.tolist(), "quaternion": self.quaternion.tolist()}

    def __eq__(self, other: object) -> bool:
        """Equal if the positions are equal and the quaternions are equal up to sign."""
        if not isinstance(other, Pose):
            return NotImplemented
        same_q = np.array_equal(self.quaternion, other.quaternion) or np.array_equal(
            self.quaternion, -other.quaternion
        )
        return bool(np.array_equal(self.position, other.position) and same_q)

    __hash__ = None  # type: ignore[assignment]

    def __repr__(self) -> str:
        position = ", ".join(f"{v:.7g}" for v in self.position)
        quaternion = ", ".join(f"{v:.7g}" for v in self.quaternion)
        return f"Pose(position=({position}), quaternion=({quaternion}))"


def as_pose(pose: Pose | tuple[npt.ArrayLike, npt.ArrayLike]) -> Pose:
    """``pose`` as a :class:`Pose`: a pose as it is, or a ``(position, quaternion)`` pair.

    Raises
    ------
    InputError
        For anything else.

    Examples
    --------
    >>> as_pose(([0, 0, 1], [1, 0, 0, 0])).position
    array([0., 0., 1.])
    """
    if isinstance(pose, Pose):
        return pose
    if isinstance(pose, tuple | list) and len(pose) == 2:
        return Pose(pose[0], pose[1])
    raise InputError("pose must be a cablestatics.Pose or a (position, quaternion) pair")


def quaternion_product(p: np.ndarray, q: np.ndarray) -> np.ndarray:
    """The Hamilton product ``p q`` of two quaternions ``(w, x, y, z)``: the rotation ``q``
    followed by ``p``.

    Examples
    --------
    >>> quaternion_product(np.array([0.0, 1, 0, 0]), np.array([0.0, 0, 1, 0]))
    array([0., 0., 0., 1.])
    """
    w1, v1 = p[0], p[1:]
    w2, v2 = q[0], q[1:]
    return np.concatenate([[w1 * w2 - v1 @ v2], w1 * v2 + w2 * v1 + np.cross(v1, v2)])


#: Components at most this large count as zero when the sign of a quaternion is chosen.
SIGN_TOL = 1e-12


def canonical_quaternion(q: npt.ArrayLike) -> np.ndarray:
    """The one of ``q`` and ``-q`` (the same rotation) that every output shows: ``w >= 0``, and
    for a half-turn (``w = 0``) the first non-zero component positive.

    Components within :data:`SIGN_TOL` of zero count as zero, so that round-off does not flip
    the sign.

    Examples
    --------
    >>> canonical_quaternion([-0.6, 0.0, 0.8, 0.0])
    array([ 0.6,  0. , -0.8,  0. ])
    >>> canonical_quaternion([0.0, 0.0, -1.0, 0.0])
    array([0., 0., 1., 0.])
    """
    arr = np.array(q, dtype=np.float64)
    for value in arr:
        if abs(value) > SIGN_TOL:
            return (-arr if value < 0 else arr) + 0.0  # + 0.0: no negative zeros
    return arr + 0.0
