"""An interactive 3D view of a robot and its equilibria, as an HTML page that opens offline.

:func:`write_html` writes a page that any browser opens without network access: the robot's
frame and anchors, and for each equilibrium its cables (pulling solid and coloured by tension,
zero tension dotted, pushing dash-dotted in a colour off the tension scale, slack dashed grey),
the platform with its frame's axes x', y', z' drawn at a visible length, G and the weight. A
menu shows one equilibrium or all of them; the legend has one entry per equilibrium to toggle
it. Hovering a cable gives its tension, length and state, hovering G the pose, the stability
class and the verdict. The axis ranges hold every equilibrium with a margin and the camera
sees all of them. The plotly.js library is not repeated in every page: it is written once,
as ``plotly-<version>.min.js``, beside the page, which loads it from there (pass
``standalone=True`` for one file that holds it, about 5 MB). :func:`figure_spec` returns the
figure as plain data, :func:`html_figure` as a plotly figure.

Needs the optional dependency plotly (``pip install 'cablestatics[html]'``).
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from .._shared.atomic import atomic_path, atomic_write_text
from ..errors import InputError
from ..robot import Robot
from ..statics import CheckResult
from .scene import (
    STATE_COLORS,
    TENSION_COLORS,
    Scene,
    anchor_labels,
    build_scene,
    class_symbol,
    configuration,
    tension_color,
    verdict,
)

if TYPE_CHECKING:
    import plotly.graph_objects as go

__all__ = ["figure_spec", "html_figure", "write_html"]

_FRAME_COLOR = "#a6a6a6"
_PLATFORM_COLOR = "#f2c14e"
_WEIGHT_COLOR = "#00838f"
_AXIS_COLORS = ("#c62828", "#2e7d32", "#1565c0")
#: Line styles of the cables that do not pull (plotly's dash names).
_DASH = {"zero": "dot", "pushing": "dashdot", "slack": "dash"}
_STATE_TEXT = {"zero": "taut at zero tension", "pushing": "taut, pushes (infeasible)"}


def _library_name() -> str:
    import plotly

    return f"plotly-{plotly.__version__}.min.js"


def plotly_library(folder: Path) -> Path:
    """``folder/plotly-<version>.min.js``: the plotly.js of the installed plotly, written (once)
    for the pages of ``folder`` to load.

    Raises
    ------
    OSError
        If the file cannot be written.
    """
    from plotly.offline import get_plotlyjs

    path = folder / _library_name()
    if not path.is_file():
        atomic_write_text(path, get_plotlyjs())
    return path


def _plotly() -> Any:
    try:
        import plotly.graph_objects as go
    except ImportError:
        raise InputError("the HTML view needs plotly: pip install 'cablestatics[html]'") from None
    return go


def _numbered(
    equilibria: Any, numbers: Sequence[int] | None
) -> list[tuple[int, CheckResult | Any]]:
    """``(number, configuration)`` pairs: a SolveResult's equilibria numbered as in
    ``cablestatics solve`` (its own order), or a sequence numbered 1, 2, ... or by ``numbers``."""
    from ..solve import SolveResult

    if isinstance(equilibria, SolveResult):
        items = list(equilibria.equilibria)
    elif isinstance(equilibria, CheckResult):
        items = [equilibria]
    else:
        try:
            items = list(equilibria)
        except TypeError:
            raise InputError(
                "equilibria must be a SolveResult, an Equilibrium or a sequence of them"
            ) from None
    if numbers is None:
        labels = list(range(1, len(items) + 1))
    else:
        labels = [int(k) for k in numbers]
        if len(labels) != len(items):
            raise InputError(f"numbers has {len(labels)} entries, equilibria {len(items)}")
    return list(zip(labels, items, strict=True))


def _vec(point: np.ndarray) -> str:
    return "(" + ", ".join(f"{v:.4f}" for v in point) + ")"


def _eq_label(number: int, eq: CheckResult) -> str:
    return f"#{number} H_r {class_symbol(eq.stability)} {verdict(eq)}"


def _hover_center(robot: Robot, number: int, eq: CheckResult) -> str:
    taut = ", ".join(robot.names[i] for i in eq.taut) or "none"
    tensions = "<br>".join(
        f"  cable {name}: " + (f"\u03c4 = {eq.tensions[i]:.4g} N" if i in eq.taut else "slack")
        for i, name in enumerate(robot.names)
    )
    lines = [
        f"<b>#{number}: G</b> {_vec(eq.position)}",
        "quaternion (w, x, y, z) " + _vec(eq.quaternion),
        f"class of H_r: {class_symbol(eq.stability)}  ({verdict(eq)})",
        f"feasible: {'yes' if eq.feasible else 'no'}; taut cables: {taut}",
        "tensions:<br>" + tensions,
    ]
    if getattr(eq, "family", None) is not None:
        lines.append(f"family: {eq.family}")
    return "<br>".join(lines)


def _segments(pairs: Sequence[tuple[np.ndarray, np.ndarray]]) -> dict[str, list[float | None]]:
    """x, y, z of line segments separated by gaps, for one Scatter3d trace."""
    coords: dict[str, list[float | None]] = {"x": [], "y": [], "z": []}
    for start, end in pairs:
        for axis, key in enumerate("xyz"):
            coords[key] += [float(start[axis]), float(end[axis]), None]
    return coords


def _platform_mesh(scene: Scene) -> dict[str, Any] | None:
    """Vertices and triangles (fans of the hull's faces) of the platform, or None if flat."""
    faces = [face for face in scene.platform if len(face) >= 3]
    if not faces:
        return None
    vertices = np.vstack(faces)
    triangles = []
    start = 0
    for face in faces:
        triangles += [(start, start + k, start + k + 1) for k in range(1, len(face) - 1)]
        start += len(face)
    i, j, k = (list(t) for t in zip(*triangles, strict=True))
    x, y, z = (vertices[:, axis].tolist() for axis in range(3))
    return {"x": x, "y": y, "z": z, "i": i, "j": j, "k": k}


def _equilibrium_traces(
    robot: Robot, number: int, eq: CheckResult, scene: Scene, scale: tuple[float, float]
) -> list[dict[str, Any]]:
    """Every trace of one equilibrium, in legend group ``#number``; the G marker leads it."""
    group = f"eq{number}"
    common = {"legendgroup": group, "meta": number}
    traces = [
        dict(
            type="scatter3d",
            x=[scene.center[0]],
            y=[scene.center[1]],
            z=[scene.center[2]],
            mode="markers",
            marker={"size": 5, "color": "black", "symbol": "circle"},
            name=_eq_label(number, eq),
            hovertext=[_hover_center(robot, number, eq)],
            hoverinfo="text",
            showlegend=True,
            **common,
        )
    ]
    for i, name in enumerate(robot.names):
        a, b = scene.anchors[i], scene.attach[i]
        kind = scene.states[i]
        if kind == "taut":
            color = tension_color(float(scene.tensions[i]), *scale)
            line = {"color": color, "width": 7}
            state = f"taut, \u03c4 = {scene.tensions[i]:.4g} N"
        elif kind == "slack":
            line = {"color": STATE_COLORS["slack"], "width": 4, "dash": _DASH["slack"]}
            state = "slack"
        else:
            line = {"color": STATE_COLORS[kind], "width": 6, "dash": _DASH[kind]}
            state = f"{_STATE_TEXT[kind]}, \u03c4 = {scene.tensions[i]:.4g} N"
        text = (
            f"#{number} cable {name}: {state}<br>length {eq.cable_lengths[i]:.4f},"
            f" distance |B - A| {eq.distances[i]:.4f}<br>class {class_symbol(eq.stability)}"
            f" ({verdict(eq)})"
        )
        traces.append(
            dict(
                type="scatter3d",
                x=[a[0], b[0]],
                y=[a[1], b[1]],
                z=[a[2], b[2]],
                mode="lines",
                line=line,
                name=f"#{number} cable {name}",
                hovertext=[text, text],
                hoverinfo="text",
                showlegend=False,
                **common,
            )
        )
    mesh = _platform_mesh(scene)
    platform_text = f"#{number} platform<br>G {_vec(scene.center)}"
    if mesh is not None:
        traces.append(
            dict(
                type="mesh3d",
                **mesh,
                color=_PLATFORM_COLOR,
                opacity=0.55,
                flatshading=True,
                name=f"#{number} platform",
                hovertext=platform_text,
                hoverinfo="text",
                showlegend=False,
                **common,
            )
        )
    else:
        segment = scene.platform[0]
        traces.append(
            dict(
                type="scatter3d",
                x=segment[:, 0].tolist(),
                y=segment[:, 1].tolist(),
                z=segment[:, 2].tolist(),
                mode="lines+markers",
                line={"color": "#8a6d1f", "width": 10},
                marker={"size": 3, "color": "#8a6d1f"},
                name=f"#{number} platform",
                hovertext=[platform_text] * len(segment),
                hoverinfo="text",
                showlegend=False,
                **common,
            )
        )
    length = scene.axes_length()
    for tip, axis, color in zip(scene.platform_axes(length), "xyz", _AXIS_COLORS, strict=True):
        traces.append(
            dict(
                type="scatter3d",
                x=[scene.center[0], tip[0]],
                y=[scene.center[1], tip[1]],
                z=[scene.center[2], tip[2]],
                mode="lines+text",
                line={"color": color, "width": 5},
                text=["", f"{axis}'"],
                textfont={"color": color, "size": 13},
                textposition="middle right",
                name=f"#{number} platform {axis}'",
                hovertext=[f"#{number} platform axis {axis}'"] * 2,
                hoverinfo="text",
                showlegend=False,
                **common,
            )
        )
    tail, head = scene.weight
    traces.append(
        dict(
            type="scatter3d",
            x=[tail[0], head[0]],
            y=[tail[1], head[1]],
            z=[tail[2], head[2]],
            mode="lines",
            line={"color": _WEIGHT_COLOR, "width": 5},
            name=f"#{number} weight",
            hovertext=[f"weight Q = {robot.weight:g} N"] * 2,
            hoverinfo="text",
            showlegend=False,
            **common,
        )
    )
    direction = head - tail
    traces.append(
        dict(
            type="cone",
            x=[head[0]],
            y=[head[1]],
            z=[head[2]],
            u=[direction[0]],
            v=[direction[1]],
            w=[direction[2]],
            anchor="tip",
            sizemode="raw",
            sizeref=0.3,
            colorscale=[[0, _WEIGHT_COLOR], [1, _WEIGHT_COLOR]],
            showscale=False,
            name=f"#{number} weight",
            hovertext=f"weight Q = {robot.weight:g} N",
            hoverinfo="text",
            showlegend=False,
            **common,
        )
    )
    return traces


def _robot_traces(robot: Robot, scene: Scene) -> list[dict[str, Any]]:
    """The frame and the anchors, shown with every equilibrium."""
    anchors = scene.anchors
    return [
        dict(
            type="scatter3d",
            **_segments(scene.frame_edges),
            mode="lines",
            line={"color": _FRAME_COLOR, "width": 2},
            name="frame",
            hoverinfo="skip",
            showlegend=True,
        ),
        dict(
            type="scatter3d",
            x=anchors[:, 0].tolist(),
            y=anchors[:, 1].tolist(),
            z=anchors[:, 2].tolist(),
            mode="markers",
            marker={"size": 4, "color": "black", "symbol": "diamond"},
            hovertext=[
                f"anchor A{name} {_vec(a)}" for name, a in zip(robot.names, anchors, strict=True)
            ],
            hoverinfo="text",
            name="anchors",
            showlegend=True,
        ),
    ]


def _anchor_labels(robot: Robot) -> list[dict[str, Any]]:
    """The anchors' names, drawn over the scene (3D text can hide behind the axes' panes)."""
    return [
        {
            "x": float(a[0]),
            "y": float(a[1]),
            "z": float(a[2]),
            "text": text,
            "showarrow": False,
            "yshift": 13,
            "font": {"size": 13, "color": "#222222"},
        }
        for text, a in anchor_labels(robot.names, robot.anchors)
    ]


def _colorbar_trace(scene: Scene, scale: tuple[float, float]) -> dict[str, Any]:
    """An invisible marker that carries the colour bar of the tensions."""
    stops = [[k / (len(TENSION_COLORS) - 1), c] for k, c in enumerate(TENSION_COLORS)]
    return dict(
        type="scatter3d",
        x=[scene.anchors[0, 0]],
        y=[scene.anchors[0, 1]],
        z=[scene.anchors[0, 2]],
        mode="markers",
        marker={
            "size": 0.1,
            "opacity": 0,
            "color": [scale[1]],
            "colorscale": stops,
            "cmin": scale[0],
            "cmax": scale[1],
            "showscale": True,
            "colorbar": {"title": {"text": "tension [N]"}, "len": 0.6, "x": 0.93},
        },
        hoverinfo="skip",
        showlegend=False,
        name="tension scale",
    )


#: Margin round the drawn points, as a fraction of the scene's largest extent.
MARGIN = 0.06


def scene_box(scenes: Sequence[Scene]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Axis ranges (low, high) that hold every point drawn in ``scenes`` (the platform axes'
    tips too) with a margin of :data:`MARGIN` of the largest extent, and the aspect ratio of
    equal scales (largest side 1). No side is under a third of the largest."""
    points = np.vstack([np.vstack([s.points(), s.platform_axes(s.axes_length())]) for s in scenes])
    low, high = points.min(axis=0), points.max(axis=0)
    extent = max(float(np.max(high - low)), 1e-9)
    middle = 0.5 * (low + high)
    half = np.maximum(0.5 * (high - low), extent / 6.0) + MARGIN * extent
    return middle - half, middle + half, half / half.max()


def camera(ratio: np.ndarray) -> dict[str, Any]:
    """A camera that sees the whole box of aspect ``ratio`` (largest side 1) from the front
    right, a little above (the view's up is the screen's; a z axis along the weight is drawn
    reversed, so that the weight points down the page either way)."""
    direction = np.array([1.0, -1.1, 0.62])
    distance = 1.4 * float(np.linalg.norm(ratio))
    eye = direction / np.linalg.norm(direction) * max(distance, 1.4)
    return {
        "eye": dict(zip("xyz", eye.tolist(), strict=True)),
        "up": {"x": 0.0, "y": 0.0, "z": 1.0},
        "center": {"x": 0.0, "y": 0.0, "z": 0.0},
    }


def figure_spec(
    robot: Robot, equilibria: Any, *, numbers: Sequence[int] | None = None, title: str | None = None
) -> dict[str, Any]:
    """The view as a plotly figure in plain Python data (``{"data": [...], "layout": {...}}``).

    Traces: the frame and the anchors, then per equilibrium (``meta`` = its number) G (the
    equilibrium's legend entry), the cables, the platform and the weight, and last a trace that
    carries the tension colour bar. The first menu button shows every equilibrium, button
    ``k + 1`` the k-th alone; at first only the first equilibrium is shown. Needs no plotly.

    Examples
    --------
    >>> import cablestatics as cs
    >>> robot = cs.example("table4")
    >>> spec = figure_spec(robot, cs.solve(robot))
    >>> [t["name"] for t in spec["data"] if t.get("showlegend")]
    ['frame', 'anchors', '#1 H_r > stable', '#2 H_r <> feasible, unstable', \
'#3 H_r <> feasible, unstable']
    >>> [t["line"].get("dash", "solid") for t in spec["data"] if t.get("meta") == 1
    ...  and t["name"].startswith("#1 cable")]
    ['solid', 'dash', 'solid', 'dash']
    >>> [b["label"] for b in spec["layout"]["updatemenus"][0]["buttons"]][:2]
    ['all equilibria', '#1 H_r > stable']
    """
    items = [(k, configuration(robot, eq)) for k, eq in _numbered(equilibria, numbers)]
    if not items:
        raise InputError("no equilibrium to show")
    first = [build_scene(robot, eq) for _, eq in items]
    below = np.vstack([np.vstack([s.attach, s.center, s.weight]) for s in first])
    scenes = [build_scene(robot, eq, below) for _, eq in items]
    values = [float(eq.tensions[i]) for _, eq in items for i in eq.taut]
    # The scale of the pulling cables: pushing ones have a colour of their own, off it.
    scale = (0.0, max(values, default=1.0))
    if scale[1] <= 0.0:
        scale = (0.0, 1.0)
    traces = _robot_traces(robot, scenes[0])
    owner: list[int | None] = [None] * len(traces)
    for (number, eq), scene in zip(items, scenes, strict=True):
        made = _equilibrium_traces(robot, number, eq, scene, scale)
        traces += made
        owner += [number] * len(made)
    traces.append(_colorbar_trace(scenes[0], scale))
    owner.append(None)

    def visibility(only: int | None) -> list[bool | str]:
        return [True if who is None or only in (None, who) else "legendonly" for who in owner]

    for trace, shown in zip(traces, visibility(items[0][0]), strict=True):
        trace["visible"] = shown
    buttons = [
        {"label": "all equilibria", "method": "restyle", "args": [{"visible": visibility(None)}]}
    ]
    buttons += [
        {
            "label": _eq_label(number, eq),
            "method": "restyle",
            "args": [{"visible": visibility(number)}],
        }
        for number, eq in items
    ]
    lengths = ", ".join(f"{v:g}" for v in robot.lengths) if robot.lengths is not None else "?"
    low, high, ratio = scene_box(scenes)

    def axis_title(name: str) -> dict[str, str]:
        return {"text": f"{name} [{robot.units}]"}

    axis = {"backgroundcolor": "#f7f7f7", "gridcolor": "#e0e0e0", "showbackground": True}
    ranges = [[float(lo), float(hi)] for lo, hi in zip(low, high, strict=True)]
    if robot.gravity[2] > 0:
        ranges[2] = ranges[2][::-1]  # z along the weight: growing down the page
    layout = {
        "title": {
            "text": title or f"{robot.name}, cable lengths ({lengths})",
            "x": 0.5,
            "xanchor": "center",
        },
        "scene": {
            "domain": {"x": [0.2, 0.9], "y": [0.0, 1.0]},
            "aspectmode": "manual",
            "aspectratio": dict(zip("xyz", ratio.tolist(), strict=True)),
            "xaxis": dict(axis, range=ranges[0], autorange=False, title=axis_title("x")),
            "yaxis": dict(axis, range=ranges[1], autorange=False, title=axis_title("y")),
            "zaxis": dict(axis, range=ranges[2], autorange=False, title=axis_title("z")),
            "camera": camera(ratio),
            "annotations": _anchor_labels(robot),
        },
        "updatemenus": [
            {
                "type": "dropdown",
                "buttons": buttons,
                "active": 1,
                "x": 0.0,
                "xanchor": "left",
                "y": 1.0,
                "yanchor": "top",
                "showactive": True,
            }
        ],
        "legend": {"x": 0.0, "y": 0.9, "title": {"text": "click to show or hide"}},
        "margin": {"l": 0, "r": 0, "t": 50, "b": 0},
        "paper_bgcolor": "white",
        "modebar": {"orientation": "v"},
        "hoverlabel": {"align": "left"},
    }
    return {"data": traces, "layout": layout}


def html_figure(
    robot: Robot, equilibria: Any, *, numbers: Sequence[int] | None = None, title: str | None = None
) -> go.Figure:
    """:func:`figure_spec` as a ``plotly.graph_objects.Figure`` (needs plotly)."""
    go = _plotly()
    return go.Figure(figure_spec(robot, equilibria, numbers=numbers, title=title))


def write_html(
    robot: Robot,
    equilibria: Any,
    path: str | Path,
    *,
    numbers: Sequence[int] | None = None,
    title: str | None = None,
    standalone: bool = False,
) -> Path:
    """Write an interactive 3D view of ``robot`` in ``equilibria`` to ``path`` (an HTML page).

    The page opens in a browser without network access: it loads the plotly.js library from
    ``plotly-<version>.min.js`` beside it, written there if it is not (once for every page in
    the folder); with ``standalone`` the page holds the library itself instead. A menu shows
    one equilibrium (the first at first) or all; the legend toggles each one.

    Parameters
    ----------
    robot : Robot
    equilibria : SolveResult, Equilibrium, CheckResult, Pose or a sequence of them
        A SolveResult's equilibria are numbered as in ``cablestatics solve`` (``--all`` if it
        was solved with ``all=True``); a sequence 1, 2, ... unless ``numbers`` is given.
    path : str or Path
        The HTML file to write.
    numbers : sequence of int, optional
        The number shown for each equilibrium.
    title : str, optional
        Page title; by default the robot's name and cable lengths.
    standalone : bool, default False
        One file holding plotly.js (about 5 MB) rather than a page of a few tens of kB that
        loads it from beside it.

    Returns
    -------
    Path
        ``path``.

    Raises
    ------
    InputError
        If plotly is not installed, there is nothing to show, or the file cannot be written.
    """
    target = Path(path)
    if not target.parent.is_dir():
        raise InputError(f"directory {target.parent} does not exist")
    return write_page(
        html_figure(robot, equilibria, numbers=numbers, title=title), target, standalone
    )


def write_page(fig: Any, target: Path, standalone: bool = False) -> Path:
    """Write the plotly figure ``fig`` as a whole page at ``target`` (atomically), loading
    plotly.js from the file :func:`plotly_library` writes beside it, or holding it with
    ``standalone``; an ``InputError`` names a file that cannot be written."""
    try:
        library: bool | str = True if standalone else _library_name()
        with atomic_path(target) as temporary:
            fig.write_html(
                temporary,
                include_plotlyjs=library,
                full_html=True,
                config={"displaylogo": False, "responsive": True},
                default_width="100%",
                default_height="96vh",
            )
            if not standalone:  # after the page, so that an interrupted write leaves nothing
                plotly_library(target.parent)
    except OSError as err:
        raise InputError(f"cannot write {target}: {err.strerror or err}") from None
    return target
