"""The coupler curve of a 2-cable robot: where G can be with both cables at their lengths.

With both cables taut the robot is a four-bar linkage whose grounded links are the cables and
whose coupler is the platform; G traces the locus ``g_xz`` of the paper's section IV-C in the
vertical plane of the anchors. For each angle theta (eqs. 21-22), G lies on the circle ``p2 = 0``
(eq. 27, cable 1) and on the line ``p3 = 0`` (eq. 28, the difference of the two cable
equations), that is, on both cable circles: up to two points. Sweeping theta over a full turn
and joining the points where they merge gives the closed circuits of the curve. The equilibria
with both cables taut are the points of the curve where its tangent is horizontal.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from .. import _core
from .._shared.arrays import jsonable, readonly
from ..errors import InputError, RobotError
from ..robot import Robot, require_robot

__all__ = ["CouplerBranch", "TwoCableFrame", "coupler_curves", "two_cable_frame"]

MODES: tuple[str, ...] = ("I", "II")


def _fmt(values: np.ndarray) -> str:
    return "(" + ", ".join(f"{float(v):.6g}" for v in values) + ")"


@dataclass(frozen=True, eq=False, repr=False)
class TwoCableFrame:
    """The paper's frames of a 2-cable robot (section IV-A), as the native code computes them.

    Base frame: origin at the first anchor A1, ``z_c`` along the weight, ``x_c`` horizontal
    towards A2, ``y_c = z_c x x_c``. Platform frame: origin G, ``y'`` normal to the plane of
    B1, B2 and G, ``x'`` in that plane.

    Attributes
    ----------
    origin : ndarray, shape (3,)
        A1 in base coordinates.
    base_rotation : ndarray, shape (3, 3)
        Columns ``x_c, y_c, z_c`` in base coordinates.
    platform_rotation : ndarray, shape (3, 3)
        Columns ``x', y', z'`` in platform coordinates.
    a2 : ndarray, shape (2,)
        ``(a2x, a2z)``: A2 in the paper's frame.
    b : ndarray, shape (2, 2)
        Rows ``(b'_ix, b'_iz)``: the attach points in the paper's platform frame.
    collinear : bool
        Whether B1, B2 and G are on one line (the two operation modes coincide).
    rho : ndarray, shape (2,), or None
        The cable lengths, if the robot has them.
    """

    origin: np.ndarray
    base_rotation: np.ndarray
    platform_rotation: np.ndarray
    a2: np.ndarray
    b: np.ndarray
    collinear: bool
    rho: np.ndarray | None

    def to_plane(self, points: npt.ArrayLike) -> np.ndarray:
        """Base-frame points, shape (..., 3), as ``(x, z)`` in the paper's frame, (..., 2).

        Examples
        --------
        >>> import cablestatics as cs
        >>> frame = two_cable_frame(cs.example("fig4"))
        >>> frame.to_plane([[5, 0, -0.5], [1, 2, 3]]).tolist()
        [[5.0, -0.5], [1.0, 3.0]]
        """
        shifted = np.asarray(points, dtype=np.float64) - self.origin
        local: np.ndarray = shifted @ self.base_rotation
        return local[..., [0, 2]]

    def to_dict(self) -> dict[str, Any]:
        """The frame as plain Python data (the keys are the attribute names).

        Examples
        --------
        >>> import cablestatics as cs
        >>> d = two_cable_frame(cs.example("fig4")).to_dict()
        >>> d["a2"], d["collinear"], d["rho"]
        ([5.0, -0.5], False, [6.5, 6.5])
        """
        return {
            "origin": jsonable(self.origin),
            "base_rotation": jsonable(self.base_rotation),
            "platform_rotation": jsonable(self.platform_rotation),
            "a2": jsonable(self.a2),
            "b": jsonable(self.b),
            "collinear": self.collinear,
            "rho": jsonable(self.rho),
        }

    def __repr__(self) -> str:
        b = ", ".join(_fmt(row) for row in self.b)
        rho = "None" if self.rho is None else _fmt(self.rho)
        return (
            f"TwoCableFrame(origin={_fmt(self.origin)}, a2={_fmt(self.a2)}, b=({b}), "
            f"collinear={self.collinear}, rho={rho})"
        )


def two_cable_frame(robot: Robot) -> TwoCableFrame:
    """The paper's frames of a 2-cable robot.

    Raises
    ------
    MethodError
        If the robot does not have 2 cables or violates the paper's assumption A.

    Examples
    --------
    >>> import cablestatics as cs
    >>> frame = two_cable_frame(cs.example("fig4"))
    >>> frame.a2.tolist(), frame.b.tolist(), frame.collinear
    ([5.0, -0.5], [[-1.0, -0.5], [1.0, 0.0]], False)
    """
    require_robot(robot)
    raw = _core.two_cable_frame(robot._native)
    rho = raw.get("rho")
    return TwoCableFrame(
        origin=readonly(raw["origin"]).reshape(3),
        base_rotation=readonly(raw["base_rotation"]).reshape(3, 3),
        platform_rotation=readonly(raw["platform_rotation"]).reshape(3, 3),
        a2=readonly(raw["a2"]).reshape(2),
        b=readonly(raw["b"]).reshape(2, 2),
        collinear=bool(raw["collinear"]),
        rho=None if rho is None else readonly(rho).reshape(2),
    )


@dataclass(frozen=True, eq=False, repr=False)
class CouplerBranch:
    """One circuit (closed curve) of the coupler curve in one operation mode.

    Attributes
    ----------
    mode : str
        ``"I"`` or ``"II"``.
    theta : ndarray, shape (k,)
        The angle theta at each point (unwrapped: consecutive values differ little); read-only.
    position : ndarray, shape (k, 2)
        ``(x, z)`` of G in the paper's frame; the last point equals the first; read-only.

    Examples
    --------
    >>> import cablestatics as cs
    >>> coupler_curves(cs.example("fig4"), samples=64)[0]
    CouplerBranch(mode='I', 65 points, x in [0.816, 5.38], z in [4.93, 6.3])
    """

    mode: str
    theta: np.ndarray
    position: np.ndarray

    def __post_init__(self) -> None:
        object.__setattr__(self, "theta", readonly(self.theta).reshape(-1))
        object.__setattr__(self, "position", readonly(self.position).reshape(-1, 2))

    def to_dict(self) -> dict[str, Any]:
        """``{"mode", "theta", "position"}`` as plain Python data."""
        return {
            "mode": self.mode,
            "theta": jsonable(self.theta),
            "position": jsonable(self.position),
        }

    def __repr__(self) -> str:
        x, z = self.position[:, 0], self.position[:, 1]
        return (
            f"CouplerBranch(mode={self.mode!r}, {len(self.theta)} points, "
            f"x in [{x.min():.3g}, {x.max():.3g}], z in [{z.min():.3g}, {z.max():.3g}])"
        )


def _attach_vectors(b: np.ndarray, mode: str, theta: np.ndarray) -> np.ndarray:
    """``r_i = R(theta) b'_i`` in the plane, shape (len(theta), 2 cables, 2), eqs. 21-22."""
    c, s = np.cos(theta)[:, None], np.sin(theta)[:, None]
    bx, bz = b[:, 0][None, :], b[:, 1][None, :]
    rx = c * bx + s * bz
    rz = -s * bx + c * bz if mode == "I" else s * bx - c * bz
    return np.stack([rx, rz], axis=-1)


def _intersections(
    frame: TwoCableFrame, rho: np.ndarray, mode: str, theta: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Both positions of G for each theta, and ``h^2`` (negative where there is none).

    G lies on the circle of radius ``rho_1`` about ``-r_1`` (eq. 27) and on the circle of
    radius ``rho_2`` about ``a_2 - r_2``; the common chord is the line of eq. 28.
    """
    r = _attach_vectors(frame.b, mode, theta)
    c1 = -r[:, 0, :]
    c2 = frame.a2[None, :] - r[:, 1, :]
    delta = c2 - c1
    d = np.linalg.norm(delta, axis=1)
    along = (rho[0] ** 2 - rho[1] ** 2 + d**2) / (2.0 * d)
    h2 = rho[0] ** 2 - along**2
    h = np.sqrt(np.clip(h2, 0.0, None))
    unit = delta / d[:, None]
    normal = np.stack([-unit[:, 1], unit[:, 0]], axis=1)
    foot = c1 + along[:, None] * unit
    return foot + h[:, None] * normal, foot - h[:, None] * normal, h2


def _edge(frame: TwoCableFrame, rho: np.ndarray, mode: str, inside: float, outside: float) -> float:
    """Bisect for the angle between ``inside`` (two points) and ``outside`` (none) where the
    two points merge."""
    for _ in range(60):
        mid = 0.5 * (inside + outside)
        if _intersections(frame, rho, mode, np.array([mid]))[2][0] >= 0.0:
            inside = mid
        else:
            outside = mid
    return inside


def _mode_branches(
    frame: TwoCableFrame, rho: np.ndarray, mode: str, samples: int
) -> list[CouplerBranch]:
    theta = np.linspace(0.0, 2.0 * math.pi, samples, endpoint=False)
    plus, minus, h2 = _intersections(frame, rho, mode, theta)
    valid = h2 >= 0.0
    if valid.all():
        closed = np.append(theta, theta[:1] + 2.0 * math.pi)
        return [
            CouplerBranch(mode, closed, np.vstack([points, points[:1]])) for points in (plus, minus)
        ]
    if not valid.any():
        return []
    # Runs of valid samples, cyclically: start each run just after an invalid sample.
    start = int(np.flatnonzero(~valid)[0]) + 1
    order = (np.arange(samples) + start) % samples
    unwrapped = theta[order] + 2.0 * math.pi * (order < start)
    step = 2.0 * math.pi / samples
    branches = []
    k = 0
    while k < samples:
        if not valid[order[k]]:
            k += 1
            continue
        first = k
        while k < samples and valid[order[k]]:
            k += 1
        run = order[first:k]
        angles = unwrapped[first:k]
        lo = _edge(frame, rho, mode, angles[0], angles[0] - step)
        hi = _edge(frame, rho, mode, angles[-1], angles[-1] + step)
        p_lo = _intersections(frame, rho, mode, np.array([lo]))[0]
        p_hi = _intersections(frame, rho, mode, np.array([hi]))[0]
        points = np.vstack([p_lo, plus[run], p_hi, minus[run][::-1], p_lo])
        thetas = np.concatenate([[lo], angles, [hi], angles[::-1], [lo]])
        branches.append(CouplerBranch(mode, thetas, points))
    return branches


def coupler_curves(
    robot: Robot,
    *,
    modes: tuple[str, ...] | None = None,
    samples: int = 4000,
) -> list[CouplerBranch]:
    """The coupler curve ``g_xz`` of a 2-cable robot for its cable lengths, as closed circuits.

    Parameters
    ----------
    robot : Robot
        A 2-cable robot with cable lengths.
    modes : tuple of str, optional
        Operation modes to trace; both by default (only ``"I"`` when they coincide).
    samples : int, default 4000
        Number of angles over a full turn of theta.

    Returns
    -------
    list of CouplerBranch
        Each a closed curve, in the paper's frame.

    Raises
    ------
    RobotError
        If the robot has no cable lengths.
    MethodError
        If the robot does not have 2 cables or violates the paper's assumption A.

    Examples
    --------
    >>> import cablestatics as cs
    >>> branches = coupler_curves(cs.example("fig4"))
    >>> [branch.mode for branch in branches]          # two circuits in each mode
    ['I', 'I', 'II', 'II']
    >>> z = branches[0].position[:, 1]                # the hanging circuit of mode I
    >>> round(float(z.min()), 3), round(float(z.max()), 3)
    (4.926, 6.3)
    """
    frame = two_cable_frame(robot)
    if frame.rho is None:
        raise RobotError("robot has no cable lengths: give lengths")
    if isinstance(samples, bool) or not isinstance(samples, int) or samples < 16:
        raise InputError(f"samples must be an integer >= 16, got {samples!r}")
    if modes is None:
        modes = ("I",) if frame.collinear else MODES
    for mode in modes:
        if mode not in MODES:
            raise InputError(f'mode must be "I" or "II", got {mode!r}')
    branches = []
    for mode in modes:
        branches += _mode_branches(frame, frame.rho, mode, samples)
    return branches
