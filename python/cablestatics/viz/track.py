"""Figure of a tracked equilibrium: tensions, stability margin and position over time, with the
events marked and labelled (matplotlib)."""

from __future__ import annotations

import itertools
from os import PathLike
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from ..track import TrackResult

__all__ = ["plot_track"]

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


def plot_track(
    result: TrackResult,
    path: str | PathLike[str] | None = None,
    *,
    dpi: int = 150,
    title: str | None = None,
) -> Figure:
    """Tensions, stability margin and position of the centre of mass over time.

    Events are vertical lines labelled with their kind (and cable), events at one instant
    sharing a label; a fall is drawn as a gap in the curves. For a 2-cable robot the
    operation mode of each stretch between falls is written in the position panel.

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
    >>> [ax.get_ylabel() for ax in fig.axes]
    ['tension (N)', 'margin (N/m)', 'position of G']
    """
    import matplotlib

    if path is not None and matplotlib.get_backend().lower() not in ("agg", "pdf", "svg"):
        matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(3, 1, sharex=True, figsize=(8, 7.5), constrained_layout=True)
    t = result.times
    names = result.robot.names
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
    axes[0].set_ylabel("tension (N)")
    axes[1].set_ylabel("margin (N/m)")
    axes[2].set_ylabel("position of G")
    axes[2].set_xlabel("t")
    # Events at one instant (a cable tightening into an unstable equilibrium, say) share a line
    # and one label, so that their labels do not overprint.
    span = float(t[-1] - t[0]) if len(t) else 0.0
    groups: list[list[Any]] = []
    for e in result.events:
        if groups and abs(e.time - groups[-1][0].time) <= 1e-9 * max(span, 1.0):
            groups[-1].append(e)
        else:
            groups.append([e])
    for group in groups:
        parts = []
        for e in group:
            part = e.kind.replace("_", " ")
            if e.cables:
                part += f" {names[e.cables[0]]}"
            if e.fall is not None:
                part += " -> fall" if e.fall.decided else " (undecided)"
            parts.append(part)
        color = _COLORS.get(group[-1].kind, "k")
        for ax in axes:
            ax.axvline(group[0].time, color=color, ls="--", lw=1.0)
        axes[0].annotate(
            " + ".join(parts),
            (group[0].time, 0.985),
            xycoords=("data", "axes fraction"),
            rotation=90,
            va="top",
            ha="right",
            fontsize="small",
            color=color,
        )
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
    fig.suptitle(title if title is not None else result.robot.name)
    if path is not None:
        fig.savefig(path, dpi=dpi)
    return fig
