"""An interactive 3D picture of the stable workspace of an atlas, as an HTML page.

:func:`write_atlas_html` draws the grid of an atlas (:func:`cablestatics.atlas`) in a 3D scene
over its varied dimensions (a flat layer if two vary, a line if one does): a marker at each
point with a stable equilibrium, coloured by the smallest tension of the first one (how close a
cable is to going slack); an orange ring where two or more are stable (over lengths: the lengths
do not decide the pose); a red cross where paths failed (equilibria may be missing); faint dots,
hidden until their legend entry is clicked, where none is stable. Hovering a point gives its
counts. As :func:`cablestatics.viz.html.write_html`'s, the page loads plotly.js from the file
beside it and opens offline. :func:`atlas_figure_spec` returns the figure as plain data.
Writing the page needs plotly (``pip install 'cablestatics[html]'``).
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import InputError
from .html import camera, write_page

__all__ = ["atlas_figure_spec", "write_atlas_html"]

AMBIGUOUS_COLOR = "#ff8f00"
FAILED_COLOR = "#d62728"
NO_STABLE_COLOR = "#9e9e9e"
#: The colour scale of the smallest tension (a plotly name), from dark at the grid's smallest
#: to yellow at its largest: clear of the orange rings and the red crosses.
TENSION_SCALE = "Viridis"

#: What two or more stable equilibria at a point mean, by the kind of grid.
_AMBIGUOUS = {
    "lengths": "ambiguous: two or more stable poses<br>share the lengths",
    "positions": "two or more stable orientations<br>at this position of G",
}
#: The camera's distance, relative to that of :func:`cablestatics.viz.html.camera`.
ZOOM = 0.9
_NEEDED = ("n_solutions", "n_feasible", "n_stable", "n_failed", "stable_min_tension")


def _grid(dataset: Any) -> dict[str, Any]:
    """The grid attribute of an atlas, checked to come with the variables drawn."""
    try:
        grid = json.loads(dataset.attrs["grid"])
        missing = [name for name in _NEEDED if name not in dataset.variables]
    except (AttributeError, KeyError, TypeError, ValueError):
        raise InputError("not an atlas: the dataset has no grid attribute") from None
    if missing:
        raise InputError(f"not an atlas: the dataset has no {', '.join(missing)}")
    return dict(grid)


def _drawn_dims(dataset: Any, grid: dict[str, Any]) -> list[str]:
    """The grid's dimensions on the scene's axes, in the grid's order: every varied one, and
    dimensions of a single point (a flat side) up to three.

    Raises
    ------
    InputError
        If more than three dimensions vary.
    """
    dims = list(grid["dims"])
    varied = [d for d in dims if dataset.sizes[d] > 1]
    if len(varied) > 3:
        raise InputError(f"cannot draw an atlas varied along {len(varied)} dimensions (at most 3)")
    flat = [d for d in dims if d not in varied][: 3 - len(varied)]
    return [d for d in dims if d in varied or d in flat]


def _label(dataset: Any, dim: str) -> str:
    units = dataset[dim].attrs.get("units", "")
    name = dim.replace("length_", "length of cable ")
    return f"{name} [{units}]" if units else name


def _scene(dataset: Any, dims: list[str], reverse_z: bool) -> dict[str, Any]:
    """Axes (half a step beyond the grid's ends), aspect ratio and camera of the scene."""
    edges, varied = [], []
    for d in dims:
        values = np.asarray(dataset[d].values, dtype=float)
        step = float(values[1] - values[0]) if len(values) > 1 else 0.0
        edges.append((float(values.min()) - abs(step) / 2, float(values.max()) + abs(step) / 2))
        varied.append(len(values) > 1)
    extent = max([hi - lo for (lo, hi), v in zip(edges, varied, strict=True) if v] or [1.0])
    style = {"backgroundcolor": "#f7f7f7", "gridcolor": "#dddddd", "showbackground": True}
    scene: dict[str, Any] = {"domain": {"x": [0.24, 0.9], "y": [0.0, 1.0]}}
    ratio = np.full(3, 0.1)  # flat sides: thin
    for k, key in enumerate(("xaxis", "yaxis", "zaxis")):
        if k >= len(dims):  # the grid has fewer dimensions: a hidden axis at 0
            scene[key] = {"visible": False, "range": [-1.0, 1.0], "autorange": False}
            continue
        (lo, hi), d = edges[k], dims[k]
        if varied[k]:
            ratio[k] = max((hi - lo) / extent, 1 / 3)
        else:
            lo, hi = lo - 0.05 * extent, hi + 0.05 * extent
        axis = dict(style, range=[lo, hi], autorange=False, title={"text": _label(dataset, d)})
        if not varied[k]:
            axis["tickvals"] = [float(dataset[d].values[0])]
        if reverse_z and d == "z":
            axis["range"] = [hi, lo]  # z along the weight: growing down the page
        scene[key] = axis
    scene["aspectmode"] = "manual"
    scene["aspectratio"] = dict(zip("xyz", ratio.tolist(), strict=True))
    scene["camera"] = _camera(ratio, [k for k in range(len(dims)) if varied[k]])
    return scene


def _camera(ratio: np.ndarray, varied: list[int]) -> dict[str, Any]:
    """The camera of :func:`cablestatics.viz.html.camera` (nearer) for a box, or for a flat
    layer or a line one seen from the front, a little above, its first varied axis to the
    right: the layer's normal up, or for a line the last axis but its own."""
    if len(varied) == 3 or not varied:
        view = camera(ratio)
        view["eye"] = {axis: ZOOM * value for axis, value in view["eye"].items()}
        return view
    right = varied[0]
    if len(varied) == 2:
        up, back, above = next(k for k in range(3) if k not in varied), 1.5, 1.3
    else:
        up, back, above = max(k for k in range(3) if k != right), 1.8, 0.5
    axes = np.eye(3)
    eye = -back * np.cross(axes[up], axes[right]) + above * axes[up]
    return {
        "eye": dict(zip("xyz", eye.tolist(), strict=True)),
        "up": dict(zip("xyz", axes[up].tolist(), strict=True)),
        "center": {"x": 0.0, "y": 0.0, "z": 0.0},
    }


def _marker_size(dataset: Any, dims: list[str]) -> float:
    """Pixels: large for a coarse grid, down to 3 for a fine one (larger on a layer or a line,
    where points do not hide each other)."""
    most = max(dataset.sizes[d] for d in dims)
    spread = 45.0 if sum(dataset.sizes[d] > 1 for d in dims) == 3 else 90.0
    return float(np.clip(spread / max(most - 1, 1), 3.0, 10.0))


def atlas_figure_spec(dataset: Any, *, title: str | None = None) -> dict[str, Any]:
    """The stable workspace of an atlas as a plotly figure in plain Python data
    (``{"data": [...], "layout": {...}}``); needs no plotly.

    Traces, each named by its ``meta``: ``"stable"`` (the points with a stable equilibrium,
    coloured by ``stable_min_tension`` of the first one, with the colour bar), ``"ambiguous"``
    (``n_stable >= 2``), ``"failed"`` (``n_failed > 0``) and ``"no stable"`` (``n_stable ==
    0``, hidden until its legend entry is clicked). Points not computed (``-1``) are in none.
    Each trace's ``customdata`` rows are ``n_stable, n_solutions, n_feasible, n_failed`` and
    that smallest tension.

    Parameters
    ----------
    dataset : xarray.Dataset
        An atlas, as :func:`cablestatics.atlas` returns it or ``xarray.open_zarr`` reads it.
    title : str, optional
        By default the robot, the kind of grid and the counts of points.

    Raises
    ------
    InputError
        If the dataset is not an atlas, or more than three of its dimensions vary.
    """
    grid = _grid(dataset)
    dims = _drawn_dims(dataset, grid)
    rest = {d: 0 for d in grid["dims"] if d not in dims}

    def field(name: str) -> np.ndarray:
        values = dataset[name].isel(rest).transpose(*dims, ...).values
        return np.asarray(values).reshape(-1, *np.shape(values)[len(dims) :])

    n_stable, n_solutions, n_feasible, n_failed = (
        field(name).astype(int) for name in ("n_stable", "n_solutions", "n_feasible", "n_failed")
    )
    tension = field("stable_min_tension")[:, 0].astype(float)
    mesh = np.meshgrid(*(np.asarray(dataset[d].values, float) for d in dims), indexing="ij")
    coords = [m.ravel() for m in mesh] + [np.zeros(n_stable.size)] * (3 - len(dims))
    custom = np.column_stack([n_stable, n_solutions, n_feasible, n_failed, tension])
    where = "".join(
        f"{_label(dataset, d)}: %{{{axis}:.4g}}<br>" for d, axis in zip(dims, "xyz", strict=False)
    )
    counts = (
        "stable equilibria: %{customdata[0]} of %{customdata[1]} real ones"
        " (%{customdata[2]} feasible)<br>failed paths: %{customdata[3]}"
    )
    smallest = "<br>smallest tension of the first stable one: %{customdata[4]:.4g} N"
    size = _marker_size(dataset, dims)
    finite = tension[np.isfinite(tension) & (n_stable > 0)]
    low, high = (float(finite.min()), float(finite.max())) if finite.size else (0.0, 1.0)
    kind = grid.get("kind", "")

    def points(meta: str, name: str, mask: np.ndarray, marker: dict[str, Any]) -> dict[str, Any]:
        pick = np.flatnonzero(mask)
        return {
            "type": "scatter3d",
            "mode": "markers",
            "meta": meta,
            "name": f"{name} ({pick.size})",
            "x": coords[0][pick].tolist(),
            "y": coords[1][pick].tolist(),
            "z": coords[2][pick].tolist(),
            "customdata": custom[pick].tolist(),
            "marker": marker,
            "hovertemplate": f"<b>{name}</b><br>{where}{counts}"
            + (smallest if meta != "no stable" else "")
            + "<extra></extra>",
            "showlegend": bool(pick.size),
            "visible": "legendonly" if meta == "no stable" else True,
        }

    colorbar = {"title": {"text": "smallest tension<br>of the first<br>stable one [N]"}}
    tension_marker = {
        "size": size,
        "symbol": "circle",
        "color": tension[n_stable >= 1].tolist(),
        "colorscale": TENSION_SCALE,
        "cmin": low,
        "cmax": high if high > low else low + 1.0,
        "showscale": True,
        "colorbar": dict(colorbar, len=0.6, x=0.92),
        "line": {"width": 0},
    }
    layers = [
        ("stable", "stable equilibrium", n_stable >= 1, tension_marker),
        (
            "ambiguous",
            _AMBIGUOUS.get(kind, _AMBIGUOUS["lengths"]),
            n_stable >= 2,
            {"size": 2.2 * size, "symbol": "circle-open", "color": AMBIGUOUS_COLOR},
        ),
        (  # a "+": plotly draws "x" as an emoji, in the emoji's colours where a font has it
            "failed",
            "failed paths: equilibria may be missing",
            n_failed > 0,
            {"size": 2.4 * size, "symbol": "cross", "color": FAILED_COLOR},
        ),
        (
            "no stable",
            "no stable equilibrium",
            n_stable == 0,
            {"size": 0.6 * size, "symbol": "circle", "color": NO_STABLE_COLOR, "opacity": 0.5},
        ),
    ]
    traces = [points(*layer) for layer in layers]
    robot = json.loads(dataset.attrs.get("robot", "{}"))
    gravity = robot.get("gravity", [0.0, 0.0, -1.0])
    shown = int((n_stable >= 0).sum())
    summary = (
        f"{n_stable.size} points: {int((n_stable >= 1).sum())} with a stable equilibrium,"
        f" {int((n_stable >= 2).sum())} with two or more,"
        f" {int((n_failed > 0).sum())} with failed paths"
        + (f", {n_stable.size - shown} not computed" if shown < n_stable.size else "")
    )
    heading = title or f"Atlas of {robot.get('name', 'a robot')} over {kind}"
    layout = {
        "title": {"text": f"{heading}<br><sup>{summary}</sup>", "x": 0.5, "xanchor": "center"},
        "scene": _scene(dataset, dims, kind == "positions" and float(gravity[2]) > 0),
        "legend": {"x": 0.0, "y": 0.92, "title": {"text": "click to show or hide"}},
        "margin": {"l": 0, "r": 0, "t": 70, "b": 0},
        "paper_bgcolor": "white",
        "modebar": {"orientation": "v"},
        "hoverlabel": {"align": "left"},
    }
    return {"data": traces, "layout": layout}


def write_atlas_html(dataset: Any, path: str | Path, *, title: str | None = None) -> Path:
    """Write the 3D picture of :func:`atlas_figure_spec` to ``path``, an HTML page that loads
    plotly.js from ``plotly-<version>.min.js`` beside it (written there if it is not).

    Parameters
    ----------
    dataset : xarray.Dataset
        An atlas.
    path : str or Path
        The HTML file to write.
    title : str, optional
        By default the robot, the kind of grid and the counts of points.

    Returns
    -------
    Path
        ``path``.

    Raises
    ------
    InputError
        If the dataset is not an atlas, plotly is not installed, or the file cannot be
        written.
    """
    target = Path(path)
    if not target.parent.is_dir():
        raise InputError(f"directory {target.parent} does not exist")
    spec = atlas_figure_spec(dataset, title=title)
    try:
        import plotly.graph_objects as go
    except ImportError:
        raise InputError("the HTML page needs plotly: pip install 'cablestatics[html]'") from None
    return write_page(go.Figure(spec), target)
