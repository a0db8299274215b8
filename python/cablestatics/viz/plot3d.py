"""3D figures of equilibria (matplotlib): one configuration, or a grid of all of them.

:func:`plot_equilibrium` draws the robot in one configuration: the anchors and the frame that
holds them, the taut cables solid and coloured by tension, the slack cables dashed, the
platform (the convex hull of G and the attach points, shaded), G and the weight, with equal
scales on the three axes; its title gives the stability class of the reduced Hessian, whether
the configuration is feasible, and the taut set. :func:`plot_equilibria` draws every feasible
(or stable, or every) equilibrium of one solve, one panel each, numbered as in the table of
``cablestatics solve``, all seen from the same angle on the same scale.

Each cable is one line whose ``gid`` is ``"cable i"`` (``i`` the 0-based cable index).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from ..errors import InputError
from ..robot import Robot
from ..statics import CheckResult
from .scene import (
    TENSION_COLORS,
    Scene,
    anchor_labels,
    build_scene,
    class_symbol,
    configuration,
    verdict,
)
from .style import LENGTH_UNIT, PLATFORM_COLOR, WEIGHT_COLOR, plt

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from ..solve import SolveResult

from matplotlib.colors import LinearSegmentedColormap, Normalize
from matplotlib.layout_engine import ConstrainedLayoutEngine
from matplotlib.lines import Line2D
from matplotlib.patches import Patch
from mpl_toolkits.mplot3d.art3d import Poly3DCollection

__all__ = ["WHICH", "draw_equilibrium", "plot_equilibria", "plot_equilibrium"]

#: The equilibria :func:`plot_equilibria` can draw.
WHICH: tuple[str, ...] = ("feasible", "stable", "all")

#: Colour map of the taut cables' tensions.
TENSION_CMAP = LinearSegmentedColormap.from_list("tension", list(TENSION_COLORS))
_SLACK_COLOR = "#8c8c8c"
_FRAME_COLOR = "#a6a6a6"
_EDGE_COLOR = "#8a6d1f"
#: Default view: elevation and azimuth in degrees.
ELEVATION, AZIMUTH = 18.0, -62.0


def _tension_norm(equilibria: Sequence[CheckResult]) -> Normalize:
    """One tension scale for ``equilibria``: from 0 (or the most negative) to the largest."""
    values = [float(eq.tensions[i]) for eq in equilibria for i in eq.taut]
    high = max(values, default=1.0)
    low = min(min(values, default=0.0), 0.0)
    return Normalize(vmin=low, vmax=high if high > low else low + 1.0)


def _taut_names(robot: Robot, eq: CheckResult) -> str:
    return ", ".join(robot.names[i] for i in eq.taut) or "none"


def _title(robot: Robot, eq: CheckResult, number: int | None, tensions: bool = False) -> str:
    """``#k  H_r >: stable`` over ``taut 1, 2, 3`` (and the family, if any), and with
    ``tensions`` a third line with the tensions in cable order (``-`` if slack)."""
    head = f"#{number}  " if number is not None else ""
    line = f"{head}$H_r$ {class_symbol(eq.stability)}: {verdict(eq)}"
    taut = f"taut {_taut_names(robot, eq)}"
    if getattr(eq, "family", None) is not None:
        taut += " (rotation family)"
    if not tensions:
        return f"{line}\n{taut}"
    spec = ".2f" if robot.n_cables <= 4 else ".4g"
    values = ", ".join(
        format(float(t), spec) if i in eq.taut else "-" for i, t in enumerate(eq.tensions)
    )
    return f"{line}\n{taut}\n\u03c4 = ({values}) N"


def draw_equilibrium(
    ax: Axes,
    robot: Robot,
    eq: CheckResult,
    *,
    norm: Normalize | None = None,
    below: np.ndarray | None = None,
    labels: bool = True,
) -> Scene:
    """Draw ``robot`` in configuration ``eq`` on the 3D Axes ``ax``; return what was drawn.

    ``norm`` is the tension scale of the cable colours (default: this configuration's),
    ``below`` more points the frame reaches down past, ``labels`` names G and the weight (and
    the anchors in a larger font). Limits and view are left to the caller (see
    :func:`plot_equilibrium`).
    """
    scene = build_scene(robot, eq, below)
    norm = norm if norm is not None else _tension_norm([eq])
    for start, end in scene.frame_edges:
        seg = np.vstack([start, end])
        ax.plot(*seg.T, color=_FRAME_COLOR, linewidth=0.8, gid="frame", zorder=1)
    taut = set(scene.taut)
    for i in range(robot.n_cables):
        seg = np.vstack([scene.anchors[i], scene.attach[i]])
        if i in taut:
            style = {"color": TENSION_CMAP(norm(scene.tensions[i])), "linewidth": 2.4}
        else:
            style = {"color": _SLACK_COLOR, "linewidth": 1.4, "linestyle": "--"}
        ax.plot(*seg.T, gid=f"cable {i}", zorder=3, **style)
    ax.scatter(*scene.anchors.T, marker="v", color="black", s=36, depthshade=False, zorder=4)
    faces = [face for face in scene.platform if len(face) >= 3]
    if faces:
        ax.add_collection3d(
            Poly3DCollection(
                faces,
                facecolor=PLATFORM_COLOR,
                edgecolor=_EDGE_COLOR,
                alpha=0.5,
                linewidth=0.9,
                gid="platform",
            )
        )
    else:
        ax.plot(*scene.platform[0].T, color=_EDGE_COLOR, linewidth=4, gid="platform")
    ax.scatter(*scene.attach.T, color=_EDGE_COLOR, s=8, depthshade=False, zorder=5)
    ax.scatter(*scene.center, color="black", s=22, depthshade=False, zorder=6, gid="G")
    tail, head = scene.weight
    ax.quiver(
        *tail,
        *(head - tail),
        color=WEIGHT_COLOR,
        linewidth=2.0,
        arrow_length_ratio=0.3,
        gid="weight",
    )
    for text, point in anchor_labels(robot.names, scene.anchors):
        ax.text(*point, f"  {text}", fontsize=8 if labels else 6.5, color="#222222")
    if labels:
        ax.text(*scene.center, "  G", fontsize=9, fontweight="bold")
        ax.text(*head, f"  Q = {robot.weight:g} N", fontsize=8, color=WEIGHT_COLOR)
    return scene


def _frame_axes(
    ax: Axes,
    points: np.ndarray,
    gravity: np.ndarray,
    elev: float | None,
    azim: float | None,
    ticks: bool = True,
) -> None:
    """Equal scales around ``points``, z along the weight downwards, labelled axes."""
    low, high = points.min(axis=0), points.max(axis=0)
    ranges = np.maximum(high - low, 1e-9)
    ranges = np.maximum(ranges * 1.06, 0.3 * ranges.max())  # no axis squashed flat
    middle = 0.5 * (low + high)
    ax.set_xlim(middle[0] - ranges[0] / 2, middle[0] + ranges[0] / 2)
    ax.set_ylim(middle[1] - ranges[1] / 2, middle[1] + ranges[1] / 2)
    ax.set_zlim(middle[2] - ranges[2] / 2, middle[2] + ranges[2] / 2)
    ax.set_box_aspect(tuple(ranges), zoom=0.92 if ticks else 1.12)
    if gravity[2] > 0 and not ax.zaxis_inverted():
        ax.invert_zaxis()
    ax.view_init(elev=ELEVATION if elev is None else elev, azim=AZIMUTH if azim is None else azim)
    size = 8 if ticks else 7
    for axis in "xyz":
        getattr(ax, f"set_{axis}label")(f"{axis} [{LENGTH_UNIT}]", fontsize=size, labelpad=-2)
    ax.tick_params(labelsize=size - 1, pad=0)
    most = 5 if ticks else 4
    for axis, extent in zip("xyz", ranges, strict=True):  # fewer ticks on short axes
        ax.locator_params(axis=axis, nbins=max(2, round(most * extent / ranges.max())))
    for axis in (ax.xaxis, ax.yaxis, ax.zaxis):
        axis.set_pane_color((0.97, 0.97, 0.97, 0.6))
        axis._axinfo["grid"].update(color="#e2e2e2", linewidth=0.5)


def _legend_handles() -> list[Any]:
    return [
        Line2D([], [], color=TENSION_CMAP(0.75), linewidth=2.4, label="taut cable"),
        Line2D([], [], color=_SLACK_COLOR, linewidth=1.4, linestyle="--", label="slack cable"),
        Patch(facecolor=PLATFORM_COLOR, edgecolor=_EDGE_COLOR, alpha=0.6, label="platform"),
        Line2D([], [], color=WEIGHT_COLOR, linewidth=2.0, label="weight at G"),
        Line2D([], [], color=_FRAME_COLOR, linewidth=1.0, label="frame"),
    ]


def _colorbar(fig: Figure, axes: list[Axes], norm: Normalize) -> None:
    mappable = plt.cm.ScalarMappable(norm=norm, cmap=TENSION_CMAP)
    bar = fig.colorbar(mappable, ax=axes, shrink=0.6, pad=0.06, aspect=25)
    bar.set_label("tension of a taut cable [N]", fontsize=9)
    bar.ax.tick_params(labelsize=8)


def _tension_text(robot: Robot, eq: CheckResult) -> str:
    taut = set(eq.taut)
    return "\n".join(
        f"{name}: \u03c4 = {eq.tensions[i]:.2f} N" if i in taut else f"{name}: slack"
        for i, name in enumerate(robot.names)
    )


def _lengths(robot: Robot) -> str:
    return ", ".join(f"{v:g}" for v in robot.lengths) if robot.lengths is not None else "?"


def plot_equilibrium(
    robot: Robot,
    eq: Any,
    ax: Axes | None = None,
    *,
    number: int | None = None,
    elev: float | None = None,
    azim: float | None = None,
) -> Figure:
    """A 3D figure of ``robot`` in one configuration.

    Anchors (labelled ``A`` and the cable's name) and the frame that holds them (thin grey
    box), taut cables solid and coloured by tension (colour bar), slack cables dashed, the
    platform as the shaded convex hull of G and the attach points, G and the weight, equal
    scales; z along the weight points down the page. The title gives the class of the reduced
    Hessian, the verdict (stable, feasible, infeasible) and the taut set; a box lists the
    tensions.

    Parameters
    ----------
    robot : Robot
    eq : Equilibrium, CheckResult, Pose or (position, quaternion)
        The configuration; a pose is checked with the taut cables found from the lengths.
    ax : Axes, optional
        A 3D Axes to draw on (no colour bar, legend or tension box then); a new figure by
        default.
    number : int, optional
        Number of the equilibrium, shown in the title (as the ``#`` of ``cablestatics solve``).
    elev, azim : float, optional
        View angles in degrees.

    Returns
    -------
    matplotlib.figure.Figure

    Raises
    ------
    InputError
        If ``eq`` is not a configuration of ``robot``, or ``ax`` is not a 3D Axes.

    Examples
    --------
    >>> import cablestatics as cs
    >>> robot = cs.example("table3")
    >>> fig = plot_equilibrium(robot, cs.solve(robot)[0], number=1)
    >>> print(fig.axes[0].get_title())
    #1  $H_r$ >: stable
    taut 1, 2, 3
    >>> sorted(line.get_linestyle() for line in fig.axes[0].lines if "cable" in str(line.get_gid()))
    ['-', '-', '-']
    """
    eq = configuration(robot, eq)
    if ax is not None and getattr(ax, "name", None) != "3d":
        raise InputError("ax must be a 3D Axes (projection='3d')")
    own = ax is None
    if ax is None:
        fig = plt.figure(figsize=(8.4, 6.4), layout="constrained")
        ax = fig.add_subplot(projection="3d")
    fig = ax.figure  # type: ignore[assignment]
    norm = _tension_norm([eq])
    scene = draw_equilibrium(ax, robot, eq, norm=norm)
    _frame_axes(ax, scene.points(), robot.gravity, elev, azim)
    ax.set_title(_title(robot, eq, number), fontsize=11)
    if own:
        _colorbar(fig, [ax], norm)
        ax.text2D(
            0.0,
            1.0,
            _tension_text(robot, eq),
            transform=ax.transAxes,
            va="top",
            ha="left",
            fontsize=8,
            family="monospace",
            bbox={"boxstyle": "round,pad=0.3", "fc": "white", "ec": "#cccccc", "alpha": 0.9},
        )
        fig.legend(
            handles=_legend_handles(),
            loc="outside lower center",
            ncol=5,
            fontsize=8,
            frameon=False,
        )
        fig.suptitle(f"{robot.name}, cable lengths ({_lengths(robot)})", fontsize=11)
    return fig  # type: ignore[return-value]


def _selected(result: SolveResult, which: str) -> list[tuple[int, Any]]:
    """``(number, equilibrium)`` pairs, numbered as in ``cablestatics solve``: the feasible
    equilibria count from 1 in the solver's order; with ``"all"``, every equilibrium of an
    ``all=True`` result, as in ``cablestatics solve --all``."""
    if which not in WHICH:
        listed = ", ".join(f'"{w}"' for w in WHICH)
        raise InputError(f"which must be one of {listed}, got {which!r}")
    if which == "all":
        if not result.all:
            raise InputError('which="all" needs a result of solve(..., all=True)')
        return list(enumerate(result.equilibria, start=1))
    feasible = list(enumerate(result.feasible(), start=1))
    if which == "stable":
        return [(k, eq) for k, eq in feasible if eq.stable]
    return feasible


def _columns(count: int, ncols: int | None) -> int:
    if ncols is not None:
        if not isinstance(ncols, int) or ncols < 1:
            raise InputError(f"ncols must be a positive integer, got {ncols!r}")
        return min(ncols, count)
    return count if count <= 3 else min(4, math.ceil(math.sqrt(count)))


def plot_equilibria(
    result: SolveResult,
    which: str = "feasible",
    *,
    ncols: int | None = None,
    elev: float | None = None,
    azim: float | None = None,
    panel_size: float = 4.0,
) -> Figure:
    """A grid of 3D panels, one per equilibrium of ``result``.

    Panels are numbered as in the table of ``cablestatics solve`` (the feasible equilibria in
    the solver's order; with ``which="all"``, as in ``cablestatics solve --all``); each title
    gives the class of the reduced Hessian, the verdict and the taut set. Every panel has the
    same frame, limits, view angle and tension colour scale (one colour bar), so the poses can
    be compared at a glance.

    Parameters
    ----------
    result : SolveResult
        From :func:`cablestatics.solve`.
    which : {"feasible", "stable", "all"}, default "feasible"
        Which equilibria to draw; ``"all"`` needs ``solve(..., all=True)``.
    ncols : int, optional
        Number of columns; by default about the square root of the number of panels, at
        most 4.
    elev, azim : float, optional
        The view angles of every panel, degrees.
    panel_size : float, default 4.0
        Width of one panel, inches.

    Returns
    -------
    matplotlib.figure.Figure

    Raises
    ------
    InputError
        If ``which`` is unknown, or there is no such equilibrium to draw.

    Examples
    --------
    >>> import cablestatics as cs
    >>> fig = plot_equilibria(cs.solve(cs.example("table3")))
    >>> [ax.get_title().splitlines()[0] for ax in fig.axes if ax.name == "3d"][:3]
    ['#1  $H_r$ >: stable', '#2  $H_r$ <>: feasible, unstable', '#3  $H_r$ <>: feasible, unstable']
    """
    from ..solve import SolveResult

    if not isinstance(result, SolveResult):
        raise InputError(f"result must be a SolveResult, got {type(result).__name__}")
    robot = result.robot
    chosen = _selected(result, which)
    if not chosen:
        raise InputError(f"no {'' if which == 'all' else which + ' '}equilibrium to draw")
    columns = _columns(len(chosen), ncols)
    rows = math.ceil(len(chosen) / columns)
    fig = plt.figure(
        figsize=(panel_size * columns + 1.2, panel_size * 0.9 * rows + 1.1),
        layout=ConstrainedLayoutEngine(h_pad=0.12, w_pad=0.08),
    )
    norm = _tension_norm([eq for _, eq in chosen])
    attach = [build_scene(robot, eq) for _, eq in chosen]
    below = np.vstack([np.vstack([s.attach, s.center, s.weight]) for s in attach])
    axes = []
    scenes = []
    for slot, (number, eq) in enumerate(chosen, start=1):
        ax = fig.add_subplot(rows, columns, slot, projection="3d")
        scenes.append(draw_equilibrium(ax, robot, eq, norm=norm, below=below, labels=False))
        ax.set_title(_title(robot, eq, number, tensions=True), fontsize=9)
        axes.append(ax)
    everything = np.vstack([scene.points() for scene in scenes])
    for ax in axes:
        _frame_axes(ax, everything, robot.gravity, elev, azim, ticks=False)
    _colorbar(fig, axes, norm)
    fig.legend(
        handles=_legend_handles(), loc="outside lower center", ncol=5, fontsize=8, frameon=False
    )
    kind = {"feasible": "feasible equilibria", "stable": "stable equilibria", "all": "equilibria"}
    fig.suptitle(
        f"{robot.name}, cable lengths ({_lengths(robot)}): {len(chosen)} {kind[which]}"
        + (" (numbered as in `cablestatics solve`)" if which != "all" else ""),
        fontsize=11,
    )
    return fig  # type: ignore[return-value]
