"""The geometry of a picture of the robot, shared by the 3D figures and the HTML view.

:func:`configuration` turns what the user passes (an equilibrium, a check result, a pose) into
a :class:`~cablestatics.CheckResult`; :func:`build_scene` places everything that is drawn in
the base frame: anchors, attach points, the platform's convex hull, the frame of the robot and
the weight. Nothing here draws; numpy only.

Examples
--------
>>> import cablestatics as cs
>>> robot = cs.example("table3")
>>> scene = build_scene(robot, cs.solve(robot)[0])
>>> scene.taut, len(scene.platform), [len(face) for face in scene.platform]
([0, 1, 2], 4, [3, 3, 3, 3])
>>> len(scene.frame_edges)
12
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..errors import InputError
from ..pose import Pose
from ..robot import Robot, require_robot
from ..statics import CheckResult, check

__all__ = [
    "CABLE_STATES",
    "STATE_COLORS",
    "TENSION_COLORS",
    "ZERO_TENSION",
    "Scene",
    "anchor_labels",
    "build_scene",
    "cable_states",
    "class_symbol",
    "configuration",
    "convex_hull_faces",
    "tension_color",
    "verdict",
]

#: Colour stops (low to high tension) of the taut cables, in both the figures and the HTML view.
TENSION_COLORS: tuple[str, ...] = ("#0d0887", "#6a00a8", "#b12a90", "#e16462", "#fca636")


#: How a cable is drawn: ``"taut"`` (pulling, coloured by tension), ``"zero"`` (taut at a
#: tension within the tolerance of zero), ``"pushing"`` (taut with a negative tension: the
#: configuration is infeasible) and ``"slack"``.
CABLE_STATES: tuple[str, ...] = ("taut", "zero", "pushing", "slack")
#: Colours of the cables that are not pulling (in the figures and the HTML view); none is on
#: the tension scale :data:`TENSION_COLORS`.
STATE_COLORS: dict[str, str] = {"zero": "#303030", "pushing": "#2ca02c", "slack": "#8c8c8c"}
#: A taut cable's tension is zero within ``ZERO_TENSION`` times the weight: the default
#: ``tension_tol`` of :func:`cablestatics.check`, below which a cable pushes.
ZERO_TENSION = 1e-4


def cable_states(eq: CheckResult, weight: float) -> list[str]:
    """The state of each cable of ``eq`` as drawn, one of :data:`CABLE_STATES`.

    Examples
    --------
    >>> import cablestatics as cs
    >>> robot = cs.example("table4")
    >>> [cable_states(eq, robot.weight) for eq in cs.solve(robot)][0]
    ['taut', 'slack', 'taut', 'slack']
    """
    tol = ZERO_TENSION * abs(float(weight))
    pushing = set(getattr(eq, "pushing", ()))
    states = []
    for i, tau in enumerate(np.asarray(eq.tensions, dtype=float)):
        if i not in eq.taut:
            states.append("slack")
        elif i in pushing or tau < -tol:
            states.append("pushing")
        elif tau <= tol:
            states.append("zero")
        else:
            states.append("taut")
    return states


def tension_color(value: float, low: float, high: float) -> str:
    """The colour of a cable with tension ``value`` on the scale ``[low, high]``, as ``#rrggbb``.

    Examples
    --------
    >>> tension_color(0.0, 0.0, 10.0), tension_color(10.0, 0.0, 10.0)
    ('#0d0887', '#fca636')
    """
    span = high - low
    t = 0.0 if span <= 0 else min(max((value - low) / span, 0.0), 1.0)
    stops = np.array([[int(c[k : k + 2], 16) for k in (1, 3, 5)] for c in TENSION_COLORS], float)
    where = t * (len(stops) - 1)
    k = min(int(where), len(stops) - 2)
    rgb = stops[k] + (where - k) * (stops[k + 1] - stops[k])
    return "#" + "".join(f"{round(v):02x}" for v in rgb)


def class_symbol(symbol: str) -> str:
    """A stability class with the signs people read: ``>=`` as ``\u2265``, ``<=`` as ``\u2264``."""
    return {">=": "\u2265", "<=": "\u2264"}.get(symbol, symbol)


def verdict(eq: CheckResult) -> str:
    """``"stable"``, ``"feasible, unstable"`` or ``"infeasible"``."""
    if eq.stable:
        return "stable"
    return "feasible, unstable" if eq.feasible else "infeasible"


def anchor_labels(names: Sequence[str], anchors: np.ndarray) -> list[tuple[str, np.ndarray]]:
    """One label per group of anchors closer than 3 % of their spread (the pairs of exit
    points at a corner of a frame): ``A1``, or ``A1,2`` at the middle of a pair.

    Examples
    --------
    >>> [label for label, _ in anchor_labels("123", np.array([[0, 0, 0], [0.1, 0, 0], [9, 0, 0]]))]
    ['A1,2', 'A3']
    """
    near = 0.03 * max(float(np.max(np.ptp(anchors, axis=0))), 1e-12)
    groups: list[list[int]] = []
    for i, point in enumerate(anchors):
        for group in groups:
            if np.linalg.norm(anchors[group[0]] - point) <= near:
                group.append(i)
                break
        else:
            groups.append([i])
    return [
        ("A" + ",".join(names[i] for i in group), anchors[group].mean(axis=0)) for group in groups
    ]


def configuration(robot: Robot, eq: Any) -> CheckResult:
    """The statics of ``robot`` in ``eq``: an Equilibrium or CheckResult (returned as is), a
    :class:`~cablestatics.Pose` or a ``(position, quaternion)`` pair (checked with the taut
    cables found from the lengths).

    Raises
    ------
    InputError
        If ``robot`` is not a Robot, ``eq`` is none of the above, or has another number of
        cables than the robot.
    """
    require_robot(robot)
    if isinstance(eq, Pose) or (isinstance(eq, tuple | list) and len(eq) == 2):
        eq = check(robot, eq)
    if not isinstance(eq, CheckResult):
        raise InputError(
            "equilibrium must be an Equilibrium, a CheckResult, a Pose or a (position, "
            f"quaternion) pair, got {type(eq).__name__}"
        )
    if len(eq.tensions) != robot.n_cables:
        raise InputError(f"equilibrium has {len(eq.tensions)} cables, the robot {robot.n_cables}")
    return eq


@dataclass(frozen=True)
class Scene:
    """Everything drawn for one configuration, in the base frame.

    Attributes
    ----------
    anchors, attach : ndarray, shape (n, 3)
        Exit points ``A_i`` and attach points ``B_i``.
    center : ndarray, shape (3,)
        The centre of mass G.
    taut : list of int
        Taut cables; the others are slack.
    tensions : ndarray, shape (n,)
        Cable tensions (0 if slack).
    states : list of str
        How each cable is drawn, one of :data:`CABLE_STATES`.
    rotation : ndarray, shape (3, 3)
        The platform's orientation: its columns are the platform frame's axes x', y', z' in
        the base frame.
    platform : list of ndarray
        The platform drawn as the convex hull of G and the attach points: its faces, each an
        ordered polygon of shape (k, 3); a single polygon if the points are coplanar, a segment
        (k = 2) if collinear, a point (k = 1) for a point mass.
    frame_edges : list of (ndarray, ndarray)
        The 12 edges of the robot's frame: the box that holds the anchors, with vertical sides
        along the weight down to below the platform.
    weight : ndarray, shape (2, 3)
        Tail (G) and head of the weight arrow.
    """

    anchors: np.ndarray
    attach: np.ndarray
    center: np.ndarray
    taut: list[int]
    tensions: np.ndarray
    states: list[str]
    rotation: np.ndarray
    platform: list[np.ndarray]
    frame_edges: list[tuple[np.ndarray, np.ndarray]]
    weight: np.ndarray

    def points(self) -> np.ndarray:
        """Every drawn point, shape (k, 3), for the limits of a figure."""
        frame = np.array([p for edge in self.frame_edges for p in edge]).reshape(-1, 3)
        return np.vstack([self.anchors, self.attach, self.center, self.weight, frame])

    def platform_size(self) -> float:
        """The platform's largest extent (G and the attach points), 0 for a point mass."""
        points = np.vstack([self.center, self.attach])
        return float(np.max(np.ptp(points, axis=0)))

    def scene_size(self) -> float:
        """The largest extent of everything drawn."""
        return float(np.max(np.ptp(self.points(), axis=0)))

    def axes_length(self) -> float:
        """Length at which the platform frame's axes are drawn in the scene: half the
        platform's size, and at least 7 % of the scene's, so that they can be seen."""
        return 0.5 * max(self.platform_size(), 0.14 * self.scene_size())

    def platform_axes(self, length: float) -> np.ndarray:
        """Tips of the platform frame's axes x', y', z' drawn from G with ``length``, shape
        (3, 3), one row per axis."""
        return self.center + length * self.rotation.T


def _vertical_basis(gravity: np.ndarray) -> np.ndarray:
    """Rows u, v (horizontal) and k (along the weight) of an orthonormal basis."""
    k = gravity / np.linalg.norm(gravity)
    helper = np.eye(3)[int(np.argmin(np.abs(k)))]
    u = np.cross(helper, k)
    u /= np.linalg.norm(u)
    return np.array([u, np.cross(k, u), k])


def _frame_edges(
    anchors: np.ndarray, below: np.ndarray, gravity: np.ndarray
) -> list[tuple[np.ndarray, np.ndarray]]:
    """The box around the anchors (horizontal faces perpendicular to the weight) reaching down
    to a little past the lowest of ``below``."""
    basis = _vertical_basis(gravity)
    local = anchors @ basis.T
    low, high = local.min(axis=0), local.max(axis=0)
    depth = float(np.max(np.vstack([anchors, below]) @ basis[2]))
    span = float(np.max(high - low))
    low[2], high[2] = low[2], depth + 0.05 * span
    corners = {
        (i, j, k): np.array([(low, high)[i][0], (low, high)[j][1], (low, high)[k][2]]) @ basis
        for i in (0, 1)
        for j in (0, 1)
        for k in (0, 1)
    }
    edges = []
    for key, point in corners.items():
        for axis in range(3):
            if key[axis] == 0:
                other = list(key)
                other[axis] = 1
                edges.append((point, corners[tuple(other)]))  # type: ignore[index]
    return edges


def _hull_2d(points: np.ndarray) -> list[int]:
    """Indices of the convex hull of 2-D ``points``, counter-clockwise (monotone chain)."""
    order = sorted(range(len(points)), key=lambda i: (points[i][0], points[i][1]))

    def cross(o: int, a: int, b: int) -> float:
        p, q, r = points[o], points[a], points[b]
        return float((q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0]))

    lower: list[int] = []
    upper: list[int] = []
    for seq, chain in ((order, lower), (order[::-1], upper)):
        for i in seq:
            while len(chain) >= 2 and cross(chain[-2], chain[-1], i) <= 0.0:
                chain.pop()
            chain.append(i)
    return lower[:-1] + upper[:-1]


def _polygon(points: np.ndarray, normal: np.ndarray) -> np.ndarray:
    """The convex polygon of coplanar ``points``, ordered counter-clockwise about ``normal``."""
    e1 = np.cross(normal, np.eye(3)[int(np.argmin(np.abs(normal)))])
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(normal, e1)
    flat = (points - points.mean(axis=0)) @ np.column_stack([e1, e2])
    return points[_hull_2d(flat)]


def convex_hull_faces(points: Sequence[Sequence[float]] | np.ndarray) -> list[np.ndarray]:
    """Faces of the convex hull of a few 3-D points, each an ordered polygon.

    Coplanar points give one polygon, collinear points their extreme segment (2 points), a
    single point itself. Faces with more than 3 vertices (the square faces of a box) are kept
    whole. Meant for platforms (tens of points: every plane through three points is tried).

    Examples
    --------
    >>> cube = [[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)]
    >>> sorted(len(face) for face in convex_hull_faces(cube))
    [4, 4, 4, 4, 4, 4]
    >>> [len(face) for face in convex_hull_faces([[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0]])]
    [4]
    >>> convex_hull_faces([[0, 0, 0], [2, 0, 0], [1, 0, 0]])[0].tolist()
    [[0.0, 0.0, 0.0], [2.0, 0.0, 0.0]]
    """
    pts = np.asarray(points, dtype=float).reshape(-1, 3)
    if len(pts) == 0:
        raise InputError("no points to take the convex hull of")
    scale = max(float(np.max(np.linalg.norm(pts - pts.mean(axis=0), axis=1))), 1e-300)
    tol = 1e-9 * scale
    unique: list[np.ndarray] = []
    for p in pts:
        if all(np.linalg.norm(p - q) > tol for q in unique):
            unique.append(p)
    pts = np.array(unique)
    centred = pts - pts.mean(axis=0)
    _, sigma, vt = np.linalg.svd(centred)
    rank = int(np.sum(sigma > 1e-9 * max(scale, float(sigma[0]) if len(sigma) else 0.0)))
    if rank == 0:
        return [pts[:1]]
    if rank == 1:
        along = centred @ vt[0]
        return [pts[[int(np.argmin(along)), int(np.argmax(along))]]]
    if rank == 2:
        return [_polygon(pts, vt[2])]
    faces: list[np.ndarray] = []
    seen: set[frozenset[int]] = set()
    middle = pts.mean(axis=0)
    n = len(pts)
    for i in range(n):
        for j in range(i + 1, n):
            for k in range(j + 1, n):
                normal = np.cross(pts[j] - pts[i], pts[k] - pts[i])
                size = float(np.linalg.norm(normal))
                if size <= 1e-12 * scale * scale:
                    continue
                normal /= size
                side = (pts - pts[i]) @ normal
                if np.all(side <= tol) or np.all(side >= -tol):
                    members = frozenset(int(m) for m in np.flatnonzero(np.abs(side) <= tol))
                    if members in seen:
                        continue
                    seen.add(members)
                    if float((middle - pts[i]) @ normal) > 0:
                        normal = -normal
                    faces.append(_polygon(pts[sorted(members)], normal))
    return faces


def build_scene(robot: Robot, eq: CheckResult, below: np.ndarray | None = None) -> Scene:
    """The base-frame geometry of ``robot`` in configuration ``eq``.

    Parameters
    ----------
    robot : Robot
    eq : CheckResult or Equilibrium
    below : ndarray, shape (k, 3), optional
        More points the frame must reach down past (the platforms of other equilibria drawn
        with the same frame).
    """
    rotation = eq.pose.rotation_matrix
    attach = eq.position + (robot.attach - robot.center_of_mass) @ rotation.T
    center = np.array(eq.position, dtype=float)
    anchors = np.array(robot.anchors, dtype=float)
    span = float(np.max(np.ptp(np.vstack([anchors, attach, center]), axis=0)))
    head = center + 0.15 * max(span, 1e-9) * robot.gravity
    lowest = np.vstack([attach, center, head] + ([] if below is None else [below]))
    return Scene(
        anchors=anchors,
        attach=attach,
        center=center,
        taut=list(eq.taut),
        tensions=np.array(eq.tensions, dtype=float),
        states=cable_states(eq, robot.weight),
        rotation=np.array(rotation, dtype=float),
        platform=convex_hull_faces(np.vstack([center, attach])),
        frame_edges=_frame_edges(anchors, lowest, robot.gravity),
        weight=np.vstack([center, head]),
    )
