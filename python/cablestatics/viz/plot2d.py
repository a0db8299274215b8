"""Figures of a robot and its equilibria (matplotlib): coupler curves and configurations.

:func:`plot_coupler_curves` draws, for each operation mode of a 2-cable robot, the locus of G
with both cables at their lengths and the equilibria on it, as the paper's Figs. 4(a)-(b)
and 5. :func:`plot_configuration` draws one configuration: anchors, cables (taut solid, slack
dashed), the platform, G and the weight. Figures of 2-cable robots are drawn in the paper's
vertical plane with z, the direction of the weight, pointing down the page.

Without a display (and with no backend chosen) matplotlib's ``Agg`` backend is used, so the
figures can be saved from scripts and servers.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np
from matplotlib.lines import Line2D
from matplotlib.patches import FancyArrowPatch, Polygon
from matplotlib.text import Annotation

from ..errors import InputError
from ..robot import Robot, require_robot
from ..statics import CheckResult
from ..twocable.coupler import MODES, CouplerBranch, TwoCableFrame, coupler_curves, two_cable_frame
from .labels import AROUND, axes_obstacles, marker_boxes, place_labels
from .scene import cable_states
from .style import CABLE_STYLES, PLATFORM_COLOR, WEIGHT_COLOR, length_label, plt

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from ..solve import SolveResult


__all__ = ["plot_configuration", "plot_coupler_curves"]

_MODE_COLORS = {"I": "#1f5fa8", "II": "#c0392b"}
_STABLE_COLOR = "#1e9e4a"
_CABLE_COLOR = "#404040"


def _mode_color(mode: str | None) -> str:
    return _MODE_COLORS.get(mode or "I", "#1f5fa8")


def _axes_list(ax: Any, count: int, aspect: float = 1.0) -> list[Axes]:
    """The Axes to draw on: ``ax`` as a list, or new panels for data ``aspect`` = height/width."""
    if ax is None:
        width = 5.4
        height = min(max(width * aspect, 4.0), 7.5) + 1.6
        figsize = (max(width * count, 6.4), height)
        fig, axes = plt.subplots(1, count, figsize=figsize, squeeze=False)
        fig.set_layout_engine("constrained")
        return list(axes[0])
    axes = list(ax) if isinstance(ax, Sequence | np.ndarray) else [ax]
    if len(axes) not in (1, count):
        raise InputError(f"ax must be one Axes or {count} (one per operation mode)")
    return axes


def _set_limits(ax: Axes, points: np.ndarray, pad: float = 0.1) -> None:
    """Limits around ``points`` (x, z), with z increasing down the page."""
    low, high = points.min(axis=0), points.max(axis=0)
    margin = pad * max(float((high - low).max()), 1e-9)
    ax.set_xlim(low[0] - margin, high[0] + margin)
    ax.set_ylim(high[1] + margin, low[1] - margin)


def _plane_axes(ax: Axes, robot: Robot, adjustable: str = "datalim") -> None:
    """Equal scales, z (along the weight) down the page, labelled axes with units."""
    ax.set_aspect("equal", adjustable=adjustable)
    if not ax.yaxis_inverted():
        ax.invert_yaxis()
    ax.set_xlabel(length_label("x", robot))
    ax.set_ylabel(length_label("z", robot) + "  (along the weight)")
    ax.grid(True, color="#e4e4e4", linewidth=0.6)
    ax.set_axisbelow(True)


def _anchors(ax: Axes, frame: TwoCableFrame, size: float) -> None:
    anchors = np.array([[0.0, 0.0], frame.a2])
    ax.plot(anchors[:, 0], anchors[:, 1], "v", color="black", markersize=9, zorder=6)
    for k, (x, z) in enumerate(anchors, start=1):
        ax.plot([x - 0.6 * size, x + 0.6 * size], [z, z], color="black", linewidth=2, zorder=6)
        ax.annotate(
            f"A{k}",
            (x, z),
            textcoords="offset points",
            xytext=(0, 10),
            ha="center",
            va="bottom",
            fontsize=11,
            fontweight="bold",
        )


def _plane_points(frame: TwoCableFrame, robot: Robot, eq: CheckResult) -> dict[str, np.ndarray]:
    """G, the attach points and the anchors of a configuration, in the paper's plane."""
    rotation = eq.pose.rotation_matrix
    attach = eq.position + (robot.attach - robot.center_of_mass) @ rotation.T
    return {
        "G": frame.to_plane(eq.position),
        "B": frame.to_plane(attach),
        "A": frame.to_plane(robot.anchors),
    }


def _draw_robot_plane(
    ax: Axes, frame: TwoCableFrame, robot: Robot, eq: CheckResult, *, faint: bool = False
) -> None:
    points = _plane_points(frame, robot, eq)
    alpha = 0.45 if faint else 1.0
    width = 1.1 if faint else 1.8
    for i, state in enumerate(cable_states(eq, robot.weight)):
        a, b = points["A"][i], points["B"][i]
        style = {"color": _CABLE_COLOR, "linestyle": "-"} | dict(CABLE_STYLES.get(state, {}))
        style["linewidth"] = width
        ax.plot([a[0], b[0]], [a[1], b[1]], alpha=alpha, zorder=3, gid=f"cable {i}", **style)
    corners = np.vstack([points["G"], points["B"]])
    ax.add_patch(
        Polygon(
            corners,
            closed=True,
            facecolor=PLATFORM_COLOR,
            edgecolor="#8a6d1f",
            alpha=0.55 if faint else 0.9,
            linewidth=1.0 if faint else 1.8,
            zorder=3,
        )
    )


def _marker_style(feasible: bool, single: bool, color: str) -> dict[str, Any]:
    """Equilibrium marker: a square for one taut cable, filled if feasible."""
    return {
        "marker": "s" if single else "o",
        "markersize": 8,
        "markeredgecolor": color,
        "markerfacecolor": color if feasible else "white",
        "markeredgewidth": 1.6,
        "linestyle": "none",
        "zorder": 8,
    }


_STABLE_RING: dict[str, Any] = {
    "marker": "o",
    "markersize": 15,
    "markerfacecolor": "none",
    "markeredgecolor": _STABLE_COLOR,
    "markeredgewidth": 2.2,
    "linestyle": "none",
}


def _legend(fig: Figure, show_single: bool, modes: tuple[str, ...], coincident: bool) -> None:
    """One legend for the whole figure, under the panels."""
    grey = "#555555"
    handles = [
        Line2D(
            [],
            [],
            color=_mode_color(mode),
            linewidth=1.6,
            label="coupler curve" if coincident else f"coupler curve, mode {mode}",
        )
        for mode in modes
    ]
    handles += [
        Line2D([], [], **_marker_style(True, False, grey), label="feasible equilibrium"),
        Line2D([], [], **_marker_style(False, False, grey), label="infeasible (a cable pushes)"),
        Line2D([], [], **_STABLE_RING, label="stable"),
    ]
    if show_single:
        handles.append(Line2D([], [], **_marker_style(True, True, grey), label="one cable taut"))
    handles.append(
        Line2D([], [], color=_CABLE_COLOR, linewidth=1.1, alpha=0.6, label="robot where planar >")
    )
    fig.legend(
        handles=handles,
        loc="outside lower center",
        ncol=2 if len(modes) == 1 else min(len(handles), 4),
        fontsize=9,
        frameon=False,
    )


def plot_coupler_curves(
    robot: Robot,
    result: SolveResult | None = None,
    ax: Axes | Sequence[Axes] | None = None,
    *,
    show_configurations: bool = True,
    samples: int = 4000,
) -> Figure:
    """Coupler curves of a 2-cable robot with its equilibria, one panel per operation mode.

    Each panel shows the locus of G with both cables at their lengths (eqs. 27-28, see
    :func:`cablestatics.twocable.coupler.coupler_curves`), the anchors, and the equilibria of
    ``result`` in that mode, numbered by their position in ``result`` (1-based, as in the
    ``#`` column of ``cablestatics solve``): filled if feasible, hollow if not, ringed if
    stable; configurations with one taut cable are squares. As in the paper's Figs. 4 and 5,
    the robot is drawn at the feasible equilibria that are stable in the plane. When the two
    modes coincide (B1, B2 and G collinear, Fig. 5) there is one panel.

    Parameters
    ----------
    robot : Robot
        A 2-cable robot with cable lengths.
    result : SolveResult, optional
        Equilibria to mark, from :func:`cablestatics.solve` with the same lengths (use
        ``all=True`` to see the infeasible ones).
    ax : Axes or sequence of Axes, optional
        Where to draw: one Axes per panel, or a single Axes for all; a new figure by default.
    show_configurations : bool, default True
        Draw the robot at the feasible, planar-stable equilibria.
    samples : int, default 4000
        Angles per turn of theta for tracing the curves.

    Returns
    -------
    matplotlib.figure.Figure

    Raises
    ------
    MethodError
        If the robot does not have 2 cables or violates the paper's assumption A.
    RobotError
        If the robot has no cable lengths.
    InputError
        If ``result`` is for other cable lengths.

    Examples
    --------
    >>> import cablestatics as cs
    >>> robot = cs.example("fig4")
    >>> fig = plot_coupler_curves(robot, cs.solve(robot, all=True))
    >>> [a.get_title() for a in fig.axes]
    ['Operation mode I', 'Operation mode II']
    >>> import io
    >>> fig.savefig(io.BytesIO(), format="png", dpi=80)
    """
    frame = two_cable_frame(robot)
    branches = coupler_curves(robot, samples=samples)
    equilibria = [] if result is None else list(result.equilibria)
    if result is not None and frame.rho is not None:
        if not np.allclose(result.lengths, frame.rho, rtol=1e-12, atol=0.0):
            raise InputError("result was solved for other cable lengths than the robot's")
    modes = ("I",) if frame.collinear else MODES
    extent = np.vstack(
        [
            [0.0, 0.0],
            frame.a2,
            *(branch.position for branch in branches),
            *(_eq_plane_position(frame, eq) for eq in equilibria),
        ]
    )
    size = np.maximum(np.ptp(extent, axis=0), 1e-9)
    axes = _axes_list(ax, len(modes), float(size[1] / size[0]))
    shared = len(axes) != len(modes)
    for k, mode in enumerate(modes):
        target = axes[0] if shared else axes[k]
        numbered = [
            (number, eq)
            for number, eq in enumerate(equilibria, start=1)
            if frame.collinear or eq.mode == mode
        ]
        _set_limits(target, extent)
        _mode_panel(target, frame, robot, branches, mode, numbered, show_configurations)
        if not shared:
            title = (
                "Operation modes I and II (coincident)"
                if frame.collinear
                else f"Operation mode {mode}"
            )
            multiplicities = {eq.multiplicity for _, eq in numbered}
            if len(multiplicities) == 1 and min(multiplicities) > 1:
                title += f"\n(every equilibrium has multiplicity {min(multiplicities)})"
            target.set_title(title)
    if shared:
        axes[0].set_title("Operation modes I (blue) and II (red)")
    fig = axes[0].figure
    single = any(len(eq.taut) == 1 for eq in equilibria)
    _legend(fig, single, modes, frame.collinear)  # type: ignore[arg-type]
    rho = ", ".join(f"{v:g}" for v in frame.rho) if frame.rho is not None else "?"
    fig.suptitle(f"{robot.name}\ncoupler curves for cable lengths ({rho})", fontsize=12)
    return fig  # type: ignore[return-value]


def _mode_panel(
    ax: Axes,
    frame: TwoCableFrame,
    robot: Robot,
    branches: list[CouplerBranch],
    mode: str,
    numbered: list[tuple[int, Any]],
    show_configurations: bool,
) -> None:
    """Curves, configurations, numbered equilibria and anchors of one operation mode."""
    color = _mode_color(mode)
    curves = [branch.position for branch in branches if branch.mode == mode]
    for curve in curves:
        ax.plot(curve[:, 0], curve[:, 1], color=color, linewidth=1.6, zorder=2)
    if show_configurations:
        for _, eq in numbered:
            if eq.feasible and eq.planar_stability == ">":
                _draw_robot_plane(ax, frame, robot, eq, faint=True)
    points = np.array([_eq_plane_position(frame, eq) for _, eq in numbered]).reshape(-1, 2)
    for (_, eq), (x, z) in zip(numbered, points, strict=True):
        ax.plot([x], [z], **_marker_style(eq.feasible, len(eq.taut) == 1, color))
        if eq.stable:
            ax.plot([x], [z], **_STABLE_RING, zorder=9)
    scale = max(float(np.linalg.norm(frame.a2)), 1e-9)
    _anchors(ax, frame, 0.04 * scale)
    _plane_axes(ax, robot, "box")
    multiplicities = {eq.multiplicity for _, eq in numbered}
    labels = [
        str(number)
        if len(multiplicities) == 1 or eq.multiplicity == 1
        else f"{number} (x{eq.multiplicity})"
        for number, eq in numbered
    ]
    anchors = np.array([[0.0, 0.0], frame.a2])
    offsets = _label_offsets(ax, points, labels, curves, anchors)
    for label, (x, z), offset in zip(labels, points, offsets, strict=True):
        ax.annotate(
            label,
            (x, z),
            textcoords="offset points",
            xytext=offset,
            ha="center",
            va="center",
            fontsize=10,
            fontweight="bold",
            zorder=10,
            bbox={"boxstyle": "round,pad=0.12", "fc": "white", "ec": "none", "alpha": 0.8},
        )


def _outward(point: np.ndarray, curves: list[np.ndarray], per_unit: float) -> np.ndarray:
    """Display direction (y up) away from the middle of the circuit ``point`` lies on."""
    if curves:
        gaps = [float(np.min(np.linalg.norm(curve - point, axis=1))) for curve in curves]
        away = point - curves[int(np.argmin(gaps))].mean(axis=0)
        norm = float(np.linalg.norm(away))
        if min(gaps) * per_unit < 2.0 and norm > 0.0:
            return np.array([away[0], -away[1]]) / norm
    return np.array([0.7071, -0.7071])


def _label_offsets(
    ax: Axes,
    points: np.ndarray,
    labels: list[str],
    curves: list[np.ndarray],
    anchors: np.ndarray,
) -> list[tuple[float, float]]:
    """Offsets (in points) of the number labels of ``points``: preferably away from the middle
    of the circuit, turned round the point where they would cover another label or marker."""
    if len(points) == 0:
        return []
    box = ax.get_window_extent()
    dpi = ax.figure.dpi
    everything = np.vstack([*curves, points, anchors])
    span = np.maximum(np.ptp(everything, axis=0) * 1.15, 1e-9)
    per_unit = min(box.width * 72.0 / dpi / span[0], box.height * 72.0 / dpi / span[1])
    # Display coordinates in points: y up the page, the plane's z down.
    display = np.column_stack([points[:, 0], -points[:, 1]]) * per_unit
    turns = np.radians([0, 180, 40, -40, 90, -90, 140, -140])
    placed: list[tuple[np.ndarray, float]] = []
    offsets = []
    for i, label in enumerate(labels):
        half = 3.6 * len(label) + 3.0
        out = _outward(points[i], curves, per_unit)
        candidates = [
            radius
            * np.array(
                [np.cos(t) * out[0] - np.sin(t) * out[1], np.sin(t) * out[0] + np.cos(t) * out[1]]
            )
            for radius in (15.0, 24.0, 34.0)
            for t in turns
        ]
        choice = candidates[0]
        for offset in candidates:
            centre = display[i] + offset
            free_of_labels = all(
                abs(centre[0] - other[0]) > half + other_half or abs(centre[1] - other[1]) > 13.0
                for other, other_half in placed
            )
            free_of_points = all(
                abs(centre[0] - q[0]) > half + 4.0 or abs(centre[1] - q[1]) > 10.0
                for j, q in enumerate(display)
                if j != i
            )
            if free_of_labels and free_of_points:
                choice = offset
                break
        placed.append((display[i] + choice, half))
        offsets.append((float(choice[0]), float(choice[1])))
    return offsets


def _eq_plane_position(frame: TwoCableFrame, eq: Any) -> tuple[float, float]:
    position = getattr(eq, "plane_position", None)
    if position is None:
        position = frame.to_plane(eq.position)
    return float(position[0]), float(position[1])


def _classes(eq: CheckResult) -> str:
    planar = "n/a" if eq.planar_stability is None else eq.planar_stability
    verdict = "stable" if eq.stable else ("feasible, unstable" if eq.feasible else "infeasible")
    return f"spatial $H_r$ {_symbol(eq.stability)}, planar $H_r$ {_symbol(planar)}: {verdict}"


def _symbol(symbol: str) -> str:
    return {">=": "\u2265", "<=": "\u2264"}.get(symbol, symbol)


def _tension_labels(ax: Axes, robot: Robot, eq: CheckResult, a: np.ndarray, b: np.ndarray) -> None:
    for i in range(robot.n_cables):
        middle = 0.5 * (a[i] + b[i])
        text = (
            f"{robot.names[i]}: $\\tau$ = {eq.tensions[i]:.2f} N"
            if i in eq.taut
            else f"{robot.names[i]}: slack"
        )
        ax.annotate(
            text,
            (middle[0], middle[1]),
            textcoords="offset points",
            xytext=(6, 0),
            fontsize=9,
            bbox={"boxstyle": "round,pad=0.2", "fc": "white", "ec": "#bbbbbb", "alpha": 0.9},
        )


def plot_configuration(
    robot: Robot,
    equilibrium: CheckResult,
    ax: Axes | None = None,
    *,
    number: int | None = None,
) -> Figure:
    """Draw the robot in one configuration.

    Anchors, cables (taut solid, slack dashed, labelled with their tensions), the platform
    (the triangle G B1 B2, or the polygon of the attach points), G and the weight; the title
    gives both stability classes. A 2-cable robot is drawn in the paper's vertical plane (z
    down the page), other robots in 3D.

    Parameters
    ----------
    robot : Robot
        The robot.
    equilibrium : Equilibrium or CheckResult
        The configuration, from :func:`cablestatics.solve` or :func:`cablestatics.check`.
    ax : Axes, optional
        Where to draw (a 3D Axes for robots without 2 cables); a new figure by default.
    number : int, optional
        Number of the equilibrium, shown in the title.

    Returns
    -------
    matplotlib.figure.Figure

    Examples
    --------
    >>> import cablestatics as cs
    >>> robot = cs.example("fig4")
    >>> fig = plot_configuration(robot, cs.solve(robot).stable()[0], number=1)
    >>> fig.axes[0].get_xlabel()
    'x [m]'
    >>> import io
    >>> fig.savefig(io.BytesIO(), format="png", dpi=80)
    """
    require_robot(robot)
    if not isinstance(equilibrium, CheckResult):
        raise InputError("equilibrium must be an Equilibrium or a CheckResult")
    if len(equilibrium.tensions) != robot.n_cables:
        raise InputError(
            f"equilibrium has {len(equilibrium.tensions)} cables, the robot {robot.n_cables}"
        )
    head = f"#{number} " if number is not None else ""
    mode = getattr(equilibrium, "mode", None)
    theta = getattr(equilibrium, "theta", None)
    if mode is not None and theta is not None:
        head += f"mode {mode}, $\\theta$ = {theta:.4f}"
    if robot.n_cables == 2:
        fig = _configuration_plane(robot, equilibrium, ax)
    else:
        fig = _configuration_3d(robot, equilibrium, ax)
    target = fig.axes[0] if ax is None else ax
    target.set_title(f"{head}\n{_classes(equilibrium)}" if head else _classes(equilibrium))
    fig.suptitle(robot.name, fontsize=11)
    return fig


def _configuration_plane(robot: Robot, eq: CheckResult, ax: Axes | None) -> Figure:
    frame = two_cable_frame(robot)
    if ax is None:
        fig, ax = plt.subplots(figsize=(6.4, 6.8), layout="constrained")
    else:
        fig = ax.figure  # type: ignore[assignment]
    points = _plane_points(frame, robot, eq)
    scale = max(float(np.linalg.norm(frame.a2)), 1e-9)
    _draw_robot_plane(ax, frame, robot, eq)
    g = points["G"]
    ax.plot([g[0]], [g[1]], "o", color="black", markersize=6, zorder=7)
    ax.annotate("G", (g[0], g[1]), textcoords="offset points", xytext=(-14, -4), fontsize=11)
    for k, b in enumerate(points["B"], start=1):
        ax.plot([b[0]], [b[1]], "o", color="#8a6d1f", markersize=4, zorder=7)
        ax.annotate(f"B{k}", (b[0], b[1]), textcoords="offset points", xytext=(5, 5), fontsize=10)
    arrow = 0.18 * scale
    ax.add_patch(
        FancyArrowPatch(
            (g[0], g[1]),
            (g[0], g[1] + arrow),
            arrowstyle="-|>",
            mutation_scale=18,
            color=WEIGHT_COLOR,
            linewidth=2.0,
            zorder=8,
        )
    )
    ax.annotate(
        f"Q = {robot.weight:g} N",
        (g[0], g[1] + arrow),
        textcoords="offset points",
        xytext=(-8, -2),
        ha="right",
        fontsize=10,
        color=WEIGHT_COLOR,
    )
    _tension_labels(ax, robot, eq, points["A"], points["B"])
    _anchors(ax, frame, 0.04 * scale)
    _set_limits(ax, np.vstack([points["A"], points["B"], g, [g[0], g[1] + arrow]]), 0.12)
    _plane_axes(ax, robot, "box")
    ax.legend(
        handles=[
            Line2D([], [], color=_CABLE_COLOR, linewidth=1.8, label="taut cable"),
            *(
                Line2D([], [], **{**CABLE_STYLES[k], "linewidth": 1.8}, label=text)  # type: ignore[arg-type]
                for k, text in (("zero", "zero tension"), ("pushing", "pushing cable"))
                if k in cable_states(eq, robot.weight)
            ),
            Line2D([], [], **{**CABLE_STYLES["slack"], "linewidth": 1.8}, label="slack cable"),  # type: ignore[arg-type]
            Line2D([], [], color=WEIGHT_COLOR, linewidth=2.0, label="weight"),
        ],
        loc="best",
        fontsize=9,
    )
    _separate_labels(ax, np.vstack([points["A"], points["B"], g]))
    return fig


def _separate_labels(ax: Axes, points: np.ndarray) -> None:
    """Move the labels of ``ax`` (G, the attach points, the weight, the tensions) off the
    tick labels, the legend, the points and each other, each as near its place as it can."""
    fig = ax.figure
    fig.draw_without_rendering()
    renderer = fig.canvas.get_renderer()  # type: ignore[attr-defined]
    obstacles = axes_obstacles([ax], renderer) + marker_boxes(ax, points, 4.0)
    legend = ax.get_legend()
    if legend is not None:
        obstacles.append(legend.get_window_extent(renderer))
    labels = [t for t in ax.texts if isinstance(t, Annotation) and not t.get_text().startswith("A")]
    obstacles += [t.get_window_extent(renderer) for t in ax.texts if t not in labels]
    candidates = [
        [(*t.xyann, t.get_horizontalalignment(), t.get_verticalalignment()), *AROUND]
        for t in labels
    ]
    place_labels(fig, labels, obstacles, candidates, inside=ax.get_window_extent(renderer))


def _configuration_3d(robot: Robot, eq: CheckResult, ax: Axes | None) -> Figure:
    from .plot3d import plot_equilibrium

    return plot_equilibrium(robot, eq, ax)
