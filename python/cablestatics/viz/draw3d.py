"""Drawing one configuration on a 3D Axes (matplotlib): the pieces that
:mod:`~cablestatics.viz.plot3d` puts together into figures.

:func:`draw_equilibrium` draws the frame, the cables in their states' styles, the anchors, the
platform with its frame's axes x', y', z', G and the weight; :func:`draw_zoom` the platform
magnified; :func:`frame_axes` gives a panel equal scales and the view;
:func:`place_anchor_labels` moves the labels clear of ticks and of each other.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np
from matplotlib.colors import LinearSegmentedColormap, Normalize
from matplotlib.legend_handler import HandlerTuple
from matplotlib.lines import Line2D
from matplotlib.patches import Patch
from mpl_toolkits.mplot3d.art3d import Line3DCollection, Poly3DCollection

from ..robot import Robot
from ..statics import CheckResult
from .labels import PointLabel3D, axes_obstacles, marker_boxes, place_labels
from .scene import TENSION_COLORS, Scene, anchor_labels, build_scene
from .style import AXIS_COLORS, CABLE_STYLES, PLATFORM_COLOR, WEIGHT_COLOR, length_label, plt

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

__all__ = [
    "AZIMUTH",
    "ELEVATION",
    "TENSION_CMAP",
    "add_legend",
    "colorbar",
    "draw_equilibrium",
    "draw_zoom",
    "frame_axes",
    "legend_handles",
    "needs_zoom",
    "place_anchor_labels",
    "tension_norm",
]

#: Colour map of the taut cables' tensions.
TENSION_CMAP = LinearSegmentedColormap.from_list("tension", list(TENSION_COLORS))
_FRAME_COLOR = "#a6a6a6"
_EDGE_COLOR = "#8a6d1f"
#: Default view: elevation and azimuth in degrees.
ELEVATION, AZIMUTH = 18.0, -62.0


def tension_norm(equilibria: Sequence[CheckResult]) -> Normalize:
    """One tension scale for the pulling cables of ``equilibria``: from 0 to the largest
    (pushing cables are drawn in a colour of their own, off the scale)."""
    values = [float(eq.tensions[i]) for eq in equilibria for i in eq.taut]
    high = max(values, default=1.0)
    return Normalize(vmin=0.0, vmax=high if high > 0.0 else 1.0)


def _cable_style(state: str, tension: float, norm: Normalize) -> dict[str, Any]:
    """Line style of a cable: taut (pulling) solid in its tension colour, zero tension dotted,
    pushing dash-dotted in a colour off the tension scale, slack dashed grey."""
    if state == "taut":
        return {"color": TENSION_CMAP(norm(tension)), "linewidth": 2.4, "linestyle": "-"}
    return dict(CABLE_STYLES[state])


def _platform_triad(ax: Axes, scene: Scene, length: float, fontsize: float) -> None:
    """The platform frame's axes x', y', z' from G, each labelled."""
    for tip, name, color in zip(scene.platform_axes(length), "xyz", AXIS_COLORS, strict=True):
        seg = np.vstack([scene.center, tip])
        ax.plot(*seg.T, color=color, linewidth=1.8, gid=f"platform {name}'", zorder=7)
        label = PointLabel3D(
            f"{name}'",
            tip,
            xytext=(0.0, 0.0),
            ha="center",
            va="center",
            color=color,
            fontsize=fontsize,
            fontweight="bold",
            zorder=8,
        )
        label.set_gid("axis label")
        ax.add_artist(label)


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
    the anchors in a larger font). The platform frame's axes x', y', z' are drawn from G at a
    visible length (:meth:`~cablestatics.viz.scene.Scene.axes_length`). Limits and view are
    left to the caller (see :func:`plot_equilibrium`); the anchor labels (gid
    ``"anchor label"``) are :class:`~cablestatics.viz.labels.PointLabel3D`, placed clear of
    the ticks by :func:`place_anchor_labels`.
    """
    scene = build_scene(robot, eq, below)
    norm = norm if norm is not None else tension_norm([eq])
    ax.set_autoscale_on(False)  # the caller sets the limits
    frame = Line3DCollection(
        [np.vstack(edge) for edge in scene.frame_edges],
        colors=_FRAME_COLOR,
        linewidths=0.8,
        zorder=1,
    )
    frame.set_gid("frame")
    ax.add_collection3d(frame, autolim=False)
    for i, state in enumerate(scene.states):
        seg = np.vstack([scene.anchors[i], scene.attach[i]])
        style = _cable_style(state, float(scene.tensions[i]), norm)
        ax.plot(*seg.T, gid=f"cable {i}", zorder=3, **style)
    ax.scatter(*scene.anchors.T, marker="v", color="black", s=36, depthshade=False, zorder=4)
    _draw_platform(ax, scene)
    ax.scatter(*scene.center, color="black", s=22, depthshade=False, zorder=6, gid="G")
    _platform_triad(ax, scene, scene.axes_length(), 8 if labels else 6.5)
    tail, head = scene.weight
    ax.quiver(
        *tail,
        *(head - tail),
        color=WEIGHT_COLOR,
        linewidth=2.0,
        arrow_length_ratio=0.3,
        gid="weight",
    )
    texts = [
        (text, point, "anchor label", {})
        for text, point in anchor_labels(robot.names, scene.anchors)
    ]
    if labels:
        texts.insert(0, ("G", scene.center, "G label", {"fontsize": 9, "fontweight": "bold"}))
        texts.insert(1, (f"Q = {robot.weight:g} N", head, "weight label", {"color": WEIGHT_COLOR}))
    for text, point, gid, style in texts:
        options = {"fontsize": 8 if labels else 6.5, "color": "#222222", "zorder": 9} | style
        label = PointLabel3D(text, point, **options)
        label.set_gid(gid)
        label.set_in_layout(False)
        ax.add_artist(label)
    return scene


def _draw_platform(ax: Axes, scene: Scene) -> None:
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


def needs_zoom(scene: Scene) -> bool:
    """Whether the platform is small in its scene (under a fifth of it): then a zoom panel
    shows it."""
    return scene.platform_size() < 0.2 * scene.scene_size()


def draw_zoom(
    ax: Axes,
    robot: Robot,
    scene: Scene,
    norm: Normalize,
    gravity: np.ndarray,
    elev: float | None,
    azim: float | None,
    fontsize: float = 8,
    framed: bool = False,
) -> None:
    """The platform magnified on the 3D Axes ``ax`` (gid ``"zoom"``): its hull, the attach
    points, G, the platform frame's axes x', y', z', the weight and the first stretch of each
    cable in its style, seen from the view of the main panel; ``framed`` (for an inset) on a
    white ground in a thin box."""
    size = max(scene.platform_size(), 1e-3 * scene.scene_size(), 1e-12)
    half = 0.62 * size
    for i, state in enumerate(scene.states):
        direction = scene.anchors[i] - scene.attach[i]
        direction /= max(float(np.linalg.norm(direction)), 1e-300)
        seg = np.vstack([scene.attach[i], scene.attach[i] + 0.6 * half * direction])
        style = _cable_style(state, float(scene.tensions[i]), norm)
        ax.plot(*seg.T, gid=f"zoom cable {i}", zorder=3, **style)
    _draw_platform(ax, scene)
    ax.scatter(*scene.center, color="black", s=18, depthshade=False, zorder=6)
    _platform_triad(ax, scene, 0.6 * size, fontsize)
    down = scene.center + 0.45 * half * gravity
    ax.plot(*np.vstack([scene.center, down]).T, color=WEIGHT_COLOR, linewidth=1.6)
    label = PointLabel3D("G", scene.center, xytext=(-5.0, -2.0), ha="right", va="top")
    label.set_fontsize(fontsize)
    label.set_fontweight("bold")
    ax.add_artist(label)
    low, high = scene.center - half, scene.center + half
    ax.set_xlim(low[0], high[0])
    ax.set_ylim(low[1], high[1])
    ax.set_zlim(low[2], high[2])
    ax.set_box_aspect((1, 1, 1), zoom=1.25)
    if gravity[2] > 0 and not ax.zaxis_inverted():
        ax.invert_zaxis()
    ax.view_init(elev=ELEVATION if elev is None else elev, azim=AZIMUTH if azim is None else azim)
    ax.set_axis_off()
    ax.set_gid("zoom")
    factor = scene.scene_size() / (2 * half)
    ax.set_title(f"platform, zoom \u00d7{factor:.2g}", fontsize=fontsize, pad=0)
    if framed:
        ax.patch.set_facecolor((1.0, 1.0, 1.0, 0.92))
        ax.patch.set_edgecolor("#b0b0b0")
        ax.patch.set_linewidth(0.6)
    else:
        ax.patch.set_alpha(0.0)


#: The labels :func:`place_anchor_labels` moves, in this order.
MOVABLE = ("G label", "weight label", "anchor label")


def place_anchor_labels(
    fig: Figure, panels: Sequence[tuple[Axes, Scene]], layout: bool = True
) -> None:
    """Put the labels of G, the weight and the anchors of ``panels`` (3D Axes and their
    scenes) where they cover no tick label, axis label, title, zoom panel, marker, platform
    axis label or each other.

    With ``layout`` the figure is laid out first (a draw without rendering); without, the
    Axes must already be where they will be drawn (a figure without a layout engine)."""
    renderer = fig.canvas.get_renderer()  # type: ignore[attr-defined]
    axes = [ax for ax in fig.axes if ax.name == "3d"]
    if layout:
        fig.draw_without_rendering()
    else:
        for ax in axes:
            ax.apply_aspect()
            if ax.axison:
                ax.get_tightbbox(renderer)  # places the ticks
    obstacles = axes_obstacles(axes, renderer)
    for ax in axes:
        for child in ax.child_axes:
            if child.get_gid() == "zoom":
                obstacles.append(child.get_window_extent(renderer))
    labels = []
    for ax, scene in panels:
        along = np.linspace(0.0, 1.0, 9)[:, None]
        tail, head = scene.weight
        lines = [tail + along * (head - tail)]
        lines += [
            scene.center + along * (tip - scene.center)
            for tip in scene.platform_axes(scene.axes_length())
        ]
        obstacles += marker_boxes(ax, np.vstack([scene.anchors, scene.center, head]))
        obstacles += marker_boxes(ax, np.vstack(lines), 2.0)
        for text in ax.texts:
            if text.get_gid() == "axis label" and isinstance(text, PointLabel3D):
                text.follow()
                obstacles.append(text.get_window_extent(renderer))
        for gid in MOVABLE:
            labels += [a for a in ax.texts if a.get_gid() == gid]
    place_labels(fig, labels, obstacles)


def frame_axes(
    ax: Axes,
    points: np.ndarray,
    robot: Robot,
    elev: float | None,
    azim: float | None,
    ticks: bool = True,
) -> None:
    """Equal scales around ``points``, z along ``robot``'s weight downwards, axes labelled in
    its length unit."""
    gravity = robot.gravity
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
        getattr(ax, f"set_{axis}label")(length_label(axis, robot), fontsize=size, labelpad=-2)
    ax.tick_params(labelsize=size - 1, pad=0)
    most = 5 if ticks else 4
    for axis, extent in zip("xyz", ranges, strict=True):  # fewer ticks on short axes
        ax.locator_params(axis=axis, nbins=max(2, round(most * extent / ranges.max())))
    for axis in (ax.xaxis, ax.yaxis, ax.zaxis):
        axis.set_pane_color((0.97, 0.97, 0.97, 0.6))
        axis._axinfo["grid"].update(color="#e2e2e2", linewidth=0.5)


_STATE_LABELS = {
    "zero": "taut cable at zero tension",
    "pushing": "pushing cable (infeasible)",
    "slack": "slack cable",
}


def legend_handles(states: set[str] | None = None) -> list[Any]:
    """Legend entries: pulling and slack cables always, the zero-tension and pushing cables
    if ``states`` holds them, the platform and its frame's axes, the weight and the frame."""
    states = set() if states is None else states
    handles: list[Any] = [
        Line2D([], [], color=TENSION_CMAP(0.75), linewidth=2.4, label="taut cable (pulling)")
    ]
    for state in ("zero", "pushing", "slack"):
        if state == "slack" or state in states:
            handles.append(Line2D([], [], **CABLE_STYLES[state], label=_STATE_LABELS[state]))
    handles += [
        Patch(facecolor=PLATFORM_COLOR, edgecolor=_EDGE_COLOR, alpha=0.6, label="platform"),
        tuple(Line2D([], [], color=c, linewidth=1.8) for c in AXIS_COLORS),
        Line2D([], [], color=WEIGHT_COLOR, linewidth=2.0, label="weight at G"),
        Line2D([], [], color=_FRAME_COLOR, linewidth=1.0, label="frame"),
    ]
    return handles


def add_legend(fig: Figure, states: set[str], loc: str = "outside lower center") -> None:
    """The figure's legend under the panels (see :func:`legend_handles`)."""
    handles = legend_handles(states)
    labels = [
        "platform axes x', y', z'" if isinstance(h, tuple) else h.get_label() for h in handles
    ]
    fig.legend(
        handles=handles,
        labels=labels,
        handler_map={tuple: HandlerTuple(ndivide=None, pad=0.0)},
        loc=loc,
        ncol=min(len(handles), 4),
        fontsize=8,
        frameon=False,
    )


def colorbar(fig: Figure, axes: list[Axes] | Axes, norm: Normalize) -> None:
    """The tension scale of the pulling cables: beside ``axes`` (a list), or in ``axes``."""
    mappable = plt.cm.ScalarMappable(norm=norm, cmap=TENSION_CMAP)
    if isinstance(axes, list):
        bar = fig.colorbar(mappable, ax=axes, shrink=0.6, pad=0.06, aspect=25)
    else:
        bar = fig.colorbar(mappable, cax=axes)
    bar.set_label("tension of a pulling cable [N]", fontsize=9)
    bar.ax.tick_params(labelsize=8)
