"""Figure of a tracked equilibrium: tensions, stability margin and position over time, with the
events marked and labelled (matplotlib).

The curves join every row of the result: with ``track(..., substeps=True)`` (what
``cablestatics track --plot`` uses) every substep of the continuation, so that the dips
between samples show. The events' labels sit in a strip above the panels, in as many lanes
as keep them apart.
"""

from __future__ import annotations

import itertools
from os import PathLike
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from ..track import TrackEvent, TrackResult

__all__ = ["MARGIN_NOTE", "plot_track"]

#: What the margin panel shows, written in it.
MARGIN_NOTE = (
    "stability margin: the smallest eigenvalue of the reduced Hessian $H_r$ (< 0: unstable)"
)

_COLORS = {
    "slack": "tab:orange",
    "taut": "tab:green",
    "stability_lost": "tab:red",
    "stability_gained": "tab:blue",
    "fold": "tab:purple",
}


def _segments(result: TrackResult) -> list[slice]:
    """Row ranges between falls (the platform jumps there: no line across)."""
    cuts = [0]
    for e in result.events:
        if e.fall is not None and e.fall.decided:
            cuts.append(e.row + 1)
    cuts.append(len(result))
    return [slice(a, b) for a, b in itertools.pairwise(cuts) if b > a]


def _groups(result: TrackResult) -> list[list[TrackEvent]]:
    """Events at one instant (a cable tightening into an unstable equilibrium, say) together."""
    t = result.times
    span = float(t[-1] - t[0]) if len(t) else 0.0
    groups: list[list[Any]] = []
    for e in result.events:
        if groups and abs(e.time - groups[-1][0].time) <= 1e-9 * max(span, 1.0):
            groups[-1].append(e)
        else:
            groups.append([e])
    return groups


def _group_text(group: list[TrackEvent], names: list[str]) -> str:
    parts = []
    for e in group:
        part = e.kind.replace("_", " ")
        if e.cables:
            part += f" {names[e.cables[0]]}"
        if e.fall is not None:
            part += " -> fall" if e.fall.decided else " (undecided)"
        parts.append(part)
    return " + ".join(parts)


def _lanes(fig: Figure, strip: Axes, labels: list[Any]) -> int:
    """Put each event label (at its event's time) in the first lane of ``strip`` where it
    meets no label before it: left of its line if it would run past the right edge. Returns
    the number of lanes."""
    fig.draw_without_rendering()
    renderer = fig.canvas.get_renderer()  # type: ignore[attr-defined]
    box = strip.get_window_extent(renderer)
    pad = 6.0 * fig.dpi / 72.0
    ends: list[float] = []
    chosen = []
    for label in labels:
        width = label.get_window_extent(renderer).width
        x = float(strip.transData.transform((label.xy[0], 0.0))[0])
        if x + pad + width > box.x1:
            span, align = (x - pad - width, x), "right"
        else:
            span, align = (x, x + pad + width), "left"
        lane = next((k for k, end in enumerate(ends) if span[0] > end), len(ends))
        if lane == len(ends):
            ends.append(span[1])
        else:
            ends[lane] = span[1]
        chosen.append((lane, align))
    lanes = max(len(ends), 1)
    for label, (lane, align) in zip(labels, chosen, strict=True):
        label.set_horizontalalignment(align)
        label.xy = (label.xy[0], 1.0 - (lane + 0.5) / lanes)
        label.xyann = (3.0 if align == "left" else -3.0, 0.0)
    return lanes


def plot_track(
    result: TrackResult,
    path: str | PathLike[str] | None = None,
    *,
    dpi: int = 150,
    title: str | None = None,
) -> Figure:
    """Tensions, stability margin and position of the centre of mass over time.

    The curves join the rows of ``result`` (every substep with ``track(..., substeps=True)``).
    Events are vertical lines, labelled with their kind (and cable) in a strip above the
    panels, in lanes so that no two labels overlap; events at one instant share a label; a
    fall is drawn as a gap in the curves. The margin panel says what the margin is (the
    smallest eigenvalue of the reduced Hessian, in newtons per length unit). For a 2-cable
    robot the operation mode of each stretch between falls is written in the position panel.
    Lengths are in the robot's unit, tensions in newtons, times in seconds.

    Parameters
    ----------
    result : TrackResult
        From :func:`cablestatics.track`.
    path : path, optional
        Where to save the figure (the format follows the extension).
    dpi : int
        Resolution of a saved raster image.
    title : str, optional
        Figure title; default the robot's name.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> import cablestatics as cs
    >>> robot = cs.example("marionet3")
    >>> res = cs.track(robot, [robot.lengths, robot.lengths + [0, 0, 3]], [0, 1])
    >>> fig = res.plot()
    >>> [ax.get_ylabel() for ax in fig.axes[1:]]
    ['tension [N]', 'stability margin [N/m]', 'position of G [m]']
    """
    import matplotlib

    if path is not None and matplotlib.get_backend().lower() not in ("agg", "pdf", "svg"):
        matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig = plt.figure(figsize=(8, 8.0), layout="constrained")
    grid = fig.add_gridspec(4, 1, height_ratios=(0.35, 3, 3, 3))
    strip = fig.add_subplot(grid[0])
    axes = [fig.add_subplot(grid[k], sharex=strip) for k in (1, 2, 3)]
    t = result.times
    robot = result.robot
    names = robot.names
    unit = robot.units
    for seg in _segments(result):
        for i, name in enumerate(names):
            axes[0].plot(t[seg], result.tensions[seg, i], color=f"C{i}", label=name)
        axes[1].plot(t[seg], result.margin[seg], color="k")
        for a, axis in enumerate("xyz"):
            axes[2].plot(t[seg], result.positions[seg, a], color=f"C{a}", ls="-", label=axis)
    # One legend entry per name.
    for ax, label in zip((axes[0], axes[2]), ("cable", "axis"), strict=True):
        handles, labels = ax.get_legend_handles_labels()
        seen: dict[str, Any] = {}
        for h, lab in zip(handles, labels, strict=True):
            seen.setdefault(lab, h)
        ax.legend(seen.values(), seen.keys(), title=label, fontsize="small", loc="best")
    axes[1].axhline(0.0, color="0.6", lw=0.8)
    axes[0].set_ylabel("tension [N]")
    axes[1].set_ylabel(f"stability margin [N/{unit}]")
    axes[1].set_title(MARGIN_NOTE, fontsize="small", loc="left")
    axes[2].set_ylabel(f"position of G [{unit}]")
    axes[2].set_xlabel("t [s]")
    for ax in axes[:2]:
        ax.tick_params(labelbottom=False)
    strip.set_axis_off()
    strip.set_ylim(0.0, 1.0)
    labels = []
    for group in _groups(result):
        color = _COLORS.get(group[-1].kind, "k")
        for ax in (strip, *axes):
            ax.axvline(group[0].time, color=color, ls="--", lw=1.0)
        label = strip.annotate(
            _group_text(group, names),
            (group[0].time, 0.5),
            xytext=(3.0, 0.0),
            textcoords="offset points",
            va="center",
            ha="left",
            fontsize="small",
            color=color,
            annotation_clip=False,
            bbox={"boxstyle": "square,pad=0.1", "fc": "white", "ec": "none"},
        )
        label.set_gid("event label")
        labels.append(label)
    if labels:
        lanes = _lanes(fig, strip, labels)
        grid.set_height_ratios((0.3 * lanes, 3, 3, 3))
    # A 2-cable robot: the operation mode of each stretch between falls.
    for seg in _segments(result):
        modes = [m for m in result.modes[seg] if m is not None]
        if modes:
            axes[2].annotate(
                f"mode {modes[0]}",
                (t[seg][0], 0.55),
                xycoords=("data", "axes fraction"),
                va="top",
                ha="left",
                fontsize="small",
            )
    finite = result.margin[np.isfinite(result.margin)]
    if finite.size:
        axes[1].set_ylim(min(0.0, finite.min()) * 1.1 - 1e-9, max(0.0, finite.max()) * 1.1 + 1e-9)
    fig.suptitle(title if title is not None else robot.name)
    if path is not None:
        fig.savefig(path, dpi=dpi)
    return fig
