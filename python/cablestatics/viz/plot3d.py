"""3D figures of equilibria (matplotlib): one configuration, or grids of all of them.

:func:`plot_equilibrium` draws the robot in one configuration: the anchors and the frame that
holds them, the pulling cables solid and coloured by tension, cables at zero tension dotted,
pushing cables dash-dotted in a colour of their own, slack cables dashed, the platform (the
convex hull of G and the attach points, shaded) with its frame's axes x', y', z', G and the
weight, with equal scales on the three axes, and, when the platform is small in its scene, a
zoom panel of it; its title gives the stability class of the reduced Hessian, whether the
configuration is feasible, and the taut set. :func:`plot_equilibria` draws every feasible (or
stable, or every) equilibrium of one solve, one panel each, numbered as in the table of
``cablestatics solve``, all seen from the same angle on the same scale; with ``page`` it draws
one page of at most :data:`PAGE_PANELS` of them (:func:`page_count` pages in all).

Each cable is one line whose ``gid`` is ``"cable i"`` (``i`` the 0-based cable index).
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from ..errors import InputError
from ..robot import Robot
from ..statics import CheckResult
from .draw3d import (
    add_legend,
    colorbar,
    draw_equilibrium,
    draw_zoom,
    frame_axes,
    needs_zoom,
    place_anchor_labels,
    tension_norm,
)
from .scene import build_scene, cable_states, class_symbol, configuration, verdict
from .style import plt

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from ..solve import SolveResult

__all__ = [
    "PAGE_PANELS",
    "WHICH",
    "draw_equilibrium",
    "equilibria_pages",
    "page_count",
    "plot_equilibria",
    "plot_equilibrium",
]

#: The equilibria :func:`plot_equilibria` can draw.
WHICH: tuple[str, ...] = ("feasible", "stable", "all")
#: Most panels on one page of :func:`plot_equilibria`: 4 columns of 3 rows.
PAGE_PANELS = 12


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


def _tension_text(robot: Robot, eq: CheckResult) -> str:
    states = cable_states(eq, robot.weight)
    notes = {"taut": "", "zero": " (zero)", "pushing": " (pushes)"}
    return "\n".join(
        f"{name}: \u03c4 = {eq.tensions[i]:.2f} N{notes[state]}"
        if state != "slack"
        else f"{name}: slack"
        for i, (name, state) in enumerate(zip(robot.names, states, strict=True))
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
    zoom: bool | None = None,
) -> Figure:
    """A 3D figure of ``robot`` in one configuration.

    Anchors (labelled ``A`` and the cable's name, clear of the tick labels) and the frame
    that holds them (thin grey box), pulling cables solid and coloured by tension (colour bar),
    cables at zero tension dotted, pushing cables dash-dotted green (off the tension scale),
    slack cables dashed grey, the platform as the shaded convex hull of G and the attach points
    with its frame's axes x', y', z', G and the weight, equal scales; z along the weight points
    down the page. The title gives the class of the reduced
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
    zoom : bool, optional
        Add a panel (an inset when ``ax`` is given) that shows the platform magnified, with
        its frame's axes x', y', z', so that poses of a small platform can be told apart. By
        default, when the platform spans less than a fifth of the scene.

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
    norm = tension_norm([eq])
    scene = build_scene(robot, eq)
    zoomed = needs_zoom(scene) if zoom is None else bool(zoom)
    zoom_ax = None
    if ax is None:
        fig = plt.figure(figsize=(10.6 if zoomed else 8.4, 6.4), layout="constrained")
        if zoomed:
            grid = fig.add_gridspec(1, 2, width_ratios=(3.0, 1.25))
            ax = fig.add_subplot(grid[0, 0], projection="3d")
            zoom_ax = fig.add_subplot(grid[0, 1], projection="3d")
        else:
            ax = fig.add_subplot(projection="3d")
    elif zoomed:
        zoom_ax = ax.inset_axes((0.64, 0.0, 0.36, 0.36), projection="3d")
    fig = ax.figure  # type: ignore[assignment]
    scene = draw_equilibrium(ax, robot, eq, norm=norm)
    frame_axes(ax, scene.points(), robot, elev, azim)
    if zoom_ax is not None:
        draw_zoom(zoom_ax, robot, scene, norm, robot.gravity, elev, azim, 9 if own else 7, not own)
    ax.set_title(_title(robot, eq, number), fontsize=11)
    if own:
        axes = [ax] if zoom_ax is None else [ax, zoom_ax]
        colorbar(fig, axes, norm)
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
        add_legend(fig, set(scene.states))
        fig.suptitle(f"{robot.name}, cable lengths ({_lengths(robot)})", fontsize=11)
    place_anchor_labels(fig, [(ax, scene)])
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


def _per_page(per_page: int) -> int:
    if isinstance(per_page, bool) or not isinstance(per_page, int) or per_page < 1:
        raise InputError(f"per_page must be a positive integer, got {per_page!r}")
    return per_page


def page_count(result: SolveResult, which: str = "feasible", per_page: int = PAGE_PANELS) -> int:
    """How many pages of at most ``per_page`` panels :func:`plot_equilibria` draws.

    Examples
    --------
    >>> import cablestatics as cs
    >>> page_count(cs.solve(cs.example("table4"), all=True), "all")
    8
    """
    return max(1, math.ceil(len(_selected(result, which)) / _per_page(per_page)))


def plot_equilibria(
    result: SolveResult,
    which: str = "feasible",
    *,
    ncols: int | None = None,
    elev: float | None = None,
    azim: float | None = None,
    panel_size: float = 4.0,
    page: int | None = None,
    per_page: int = PAGE_PANELS,
    zoom: bool | None = None,
) -> Figure:
    """A grid of 3D panels, one per equilibrium of ``result`` (or of one page of them).

    Panels are numbered as in the table of ``cablestatics solve`` (the feasible equilibria in
    the solver's order; with ``which="all"``, as in ``cablestatics solve --all``); each title
    gives the class of the reduced Hessian, the verdict and the taut set. Every panel, on
    every page, has the same frame, limits, view angle and tension colour scale (one colour
    bar), so the poses can be compared at a glance. A small platform gets a zoom inset in
    each panel, with its frame's axes x', y', z'.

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
    page : int, optional
        Draw only page ``page`` (from 1 to :func:`page_count`): the ``per_page`` equilibria
        from number ``(page - 1) * per_page + 1`` on. By default every equilibrium, on one
        figure however large.
    per_page : int, default :data:`PAGE_PANELS`
        Panels on a page.
    zoom : bool, optional
        Zoom insets of the platform; by default when it spans under a fifth of the scene.

    Returns
    -------
    matplotlib.figure.Figure

    Raises
    ------
    InputError
        If ``which`` is unknown, ``page`` out of range, or there is no such equilibrium.

    Examples
    --------
    >>> import cablestatics as cs
    >>> fig = plot_equilibria(cs.solve(cs.example("table3")))
    >>> [ax.get_title().splitlines()[0] for ax in fig.axes if ax.name == "3d"][:3]
    ['#1  $H_r$ >: stable', '#2  $H_r$ <>: feasible, unstable', '#3  $H_r$ <>: feasible, unstable']
    >>> result = cs.solve(cs.example("table4"), all=True)
    >>> fig = plot_equilibria(result, "all", page=8)
    >>> [ax.get_title().splitlines()[0][:3] for ax in fig.axes if ax.name == "3d"]
    ['#85', '#86', '#87', '#88', '#89', '#90', '#91', '#92', '#93', '#94']
    """
    grid = _Grid.of(result, which, ncols, None if page is None else per_page)
    if page is None:
        return _draw_page(grid, 1, elev, azim, panel_size, zoom)
    if isinstance(page, bool) or not isinstance(page, int) or not 1 <= page <= grid.pages:
        raise InputError(f"page must be an integer from 1 to {grid.pages}, got {page!r}")
    return _draw_page(grid, page, elev, azim, panel_size, zoom)


def equilibria_pages(
    result: SolveResult,
    which: str = "feasible",
    *,
    per_page: int = PAGE_PANELS,
    ncols: int | None = None,
    elev: float | None = None,
    azim: float | None = None,
    panel_size: float = 4.0,
    zoom: bool | None = None,
) -> Iterator[Figure]:
    """The pages of :func:`plot_equilibria`, one figure each, in order (the shared scales
    computed once). Close each figure when it is saved.

    Examples
    --------
    >>> import cablestatics as cs
    >>> pages = equilibria_pages(cs.solve(cs.example("table3")), per_page=4)
    >>> [fig.get_suptitle().split(", page ")[1][:17] for fig in pages]
    ['1 of 2 (#1 to #4)', '2 of 2 (#5 to #6)']
    """
    grid = _Grid.of(result, which, ncols, per_page)
    for page in range(1, grid.pages + 1):
        yield _draw_page(grid, page, elev, azim, panel_size, zoom)


@dataclass(frozen=True)
class _Grid:
    """What every page of a grid shares: the equilibria, the scales and the frame."""

    robot: Robot
    which: str
    everyone: list[tuple[int, Any]]
    per_page: int
    columns: int
    norm: Any
    below: np.ndarray
    everything: np.ndarray

    @property
    def pages(self) -> int:
        return math.ceil(len(self.everyone) / self.per_page)

    @classmethod
    def of(cls, result: SolveResult, which: str, ncols: int | None, per_page: int | None) -> _Grid:
        from ..solve import SolveResult

        if not isinstance(result, SolveResult):
            raise InputError(f"result must be a SolveResult, got {type(result).__name__}")
        everyone = _selected(result, which)
        if not everyone:
            raise InputError(f"no {'' if which == 'all' else which + ' '}equilibrium to draw")
        size = len(everyone) if per_page is None else _per_page(per_page)
        robot = result.robot
        first = [build_scene(robot, eq) for _, eq in everyone]
        below = np.vstack([np.vstack([s.attach, s.center, s.weight]) for s in first])
        frame = build_scene(robot, everyone[0][1], below).frame_edges
        corners = np.array([p for edge in frame for p in edge]).reshape(-1, 3)
        return cls(
            robot=robot,
            which=which,
            everyone=everyone,
            per_page=size,
            columns=_columns(min(len(everyone), size), ncols),
            norm=tension_norm([eq for _, eq in everyone]),
            below=below,
            everything=np.vstack([corners, *(s.points() for s in first)]),
        )


def _draw_page(
    grid: _Grid,
    page: int,
    elev: float | None,
    azim: float | None,
    panel_size: float,
    zoom: bool | None,
) -> Figure:
    """Page ``page`` of ``grid``: a fixed layout (panels, colour bar, legend, title), panels
    with the frame box; the first panel also has the axes and their ticks (every panel has the
    same scales), the others none, which also makes a page quick to draw."""
    robot = grid.robot
    chosen = grid.everyone[(page - 1) * grid.per_page : page * grid.per_page]
    columns = grid.columns
    rows = math.ceil(len(chosen) / columns)
    top, bottom, right = 1.05, 0.55, 1.1  # inches: title, legend, colour bar
    width, height = panel_size * columns + right, panel_size * 0.9 * rows + top + bottom
    fig = plt.figure(figsize=(width, height))
    fig.subplots_adjust(
        left=0.01,
        right=1.0 - right / width,
        top=1.0 - top / height,
        bottom=bottom / height,
        wspace=0.02,
        hspace=0.32,
    )
    panels: list[tuple[Axes, Any]] = []
    states: set[str] = set()
    for slot, (number, eq) in enumerate(chosen, start=1):
        ax = fig.add_subplot(rows, columns, slot, projection="3d")
        scene = draw_equilibrium(ax, robot, eq, norm=grid.norm, below=grid.below, labels=False)
        # A title placed by hand: matplotlib then skips measuring the 3D axes to place it.
        ax.set_title(_title(robot, eq, number, tensions=True), fontsize=9, y=0.98, pad=0)
        frame_axes(ax, grid.everything, robot, elev, azim, ticks=False)
        if slot > 1:
            ax.set_axis_off()  # one set of axes a page: the scales are shared
        else:
            for axis in (ax.xaxis, ax.yaxis, ax.zaxis):
                axis.set_pane_color((1.0, 1.0, 1.0, 0.0))
            ax.grid(False)
        states |= set(scene.states)
        if needs_zoom(scene) if zoom is None else zoom:
            inset = ax.inset_axes((0.64, 0.0, 0.36, 0.36), projection="3d")
            draw_zoom(inset, robot, scene, grid.norm, robot.gravity, elev, azim, 6.5, True)
        panels.append((ax, scene))
    bar = fig.add_axes((1.0 - 0.8 / width, 0.25, 0.16 / width, 0.5))
    colorbar(fig, bar, grid.norm)
    add_legend(fig, states, loc="lower center")
    kind = {"feasible": "feasible equilibria", "stable": "stable equilibria", "all": "equilibria"}
    head = f"{robot.name}, cable lengths ({_lengths(robot)}): {len(grid.everyone)} "
    head += kind[grid.which]
    if grid.pages > 1:
        head += f", page {page} of {grid.pages} (#{chosen[0][0]} to #{chosen[-1][0]})"
    if grid.which != "all":
        head += " (numbered as in `cablestatics solve`)"
    fig.suptitle(head, fontsize=11, y=1.0 - 0.12 / height, va="top")
    place_anchor_labels(fig, panels, layout=False)
    return fig  # type: ignore[return-value]
