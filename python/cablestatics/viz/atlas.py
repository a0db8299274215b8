"""Pictures of an atlas (:func:`cablestatics.atlas`): maps of the stable equilibria over the
grid, a panel per slice.

Each column of panels is one slice of the grid (a value of its third dimension, if it has
one). The rows show the number of stable equilibria, the smallest tension of the first stable
one (its distance from a cable going slack), and where the lengths do not decide the pose: two
or more stable equilibria (orange), or failed paths (a cross: equilibria may be missing there).
"""

from __future__ import annotations

import json
from typing import TYPE_CHECKING, Any

import numpy as np

from ..errors import InputError
from .style import plt

if TYPE_CHECKING:
    from matplotlib.figure import Figure

__all__ = ["plot_atlas"]


def _label(dataset: Any, dim: str) -> str:
    units = dataset[dim].attrs.get("units", "")
    name = dim.replace("length_", "length of cable ")
    return f"{name} [{units}]" if units else name


def _edges(values: np.ndarray) -> tuple[float, float]:
    """The outer edges of cells centred on evenly spaced ``values`` (half a step beyond)."""
    step = float(values[1] - values[0]) if len(values) > 1 else 1.0
    return float(values[0]) - step / 2, float(values[-1]) + step / 2


def plot_atlas(dataset: Any, *, max_slices: int = 6) -> Figure:
    """The stable workspace of an atlas, slice by slice.

    Parameters
    ----------
    dataset : xarray.Dataset
        An atlas, as :func:`cablestatics.atlas` returns it or ``xarray.open_zarr`` reads it.
    max_slices : int
        Largest number of slices (columns) drawn; evenly spaced along the third dimension.

    Raises
    ------
    InputError
        If the dataset is not an atlas, or its grid has more than three varied dimensions.
    """
    try:
        grid = json.loads(dataset.attrs["grid"])
    except (KeyError, TypeError, ValueError):
        raise InputError("not an atlas: the dataset has no grid attribute") from None
    dims = [d for d in grid["dims"] if dataset.sizes[d] > 1] or list(grid["dims"][:1])
    if len(dims) > 3:
        raise InputError(f"cannot draw an atlas varied along {len(dims)} dimensions (at most 3)")
    stable = dataset["n_stable"]
    tension = dataset["stable_min_tension"].isel(stable=0)
    failed = dataset["n_failed"]
    other = [d for d in stable.dims if d not in dims]
    stable, tension, failed = (v.isel({d: 0 for d in other}) for v in (stable, tension, failed))
    slices: list[Any] = [None]
    if len(dims) == 3:
        count = dataset.sizes[dims[2]]
        picks = np.unique(np.linspace(0, count - 1, min(max_slices, count)).round().astype(int))
        slices = [int(k) for k in picks]
    fig, axes = plt.subplots(
        2, len(slices), figsize=(3.6 * len(slices) + 1.2, 6.4), squeeze=False, layout="constrained"
    )
    high = max(1, int(stable.max()))
    cmap = plt.get_cmap("viridis", high + 1)
    finite = tension.values[np.isfinite(tension.values)]
    tension_range = (0.0, float(finite.max())) if finite.size else (0.0, 1.0)
    images = []
    for column, k in enumerate(slices):
        pick = {} if k is None else {dims[2]: k}
        s, t, f = (v.isel(pick) for v in (stable, tension, failed))
        title = "" if k is None else f"{dims[2]} = {float(dataset[dims[2]][k]):.4g}"
        for row, (values, style) in enumerate(
            [
                (s, {"cmap": cmap, "vmin": -0.5, "vmax": high + 0.5}),
                (t, {"cmap": "magma", "vmin": tension_range[0], "vmax": tension_range[1]}),
            ]
        ):
            ax = axes[row, column]
            if len(dims) == 1:
                ax.plot(dataset[dims[0]].values, values.values, marker="o", ms=3)
                ax.set_xlabel(_label(dataset, dims[0]))
                images.append(None)
            else:
                extent = [*_edges(dataset[dims[0]].values), *_edges(dataset[dims[1]].values)]
                image = values.transpose(dims[1], dims[0]).values
                images.append(
                    ax.imshow(image, origin="lower", extent=extent, aspect="auto", **style)
                )
                x = dataset[dims[0]].values
                y = dataset[dims[1]].values
                xx, yy = np.meshgrid(x, y)
                several = s.transpose(dims[1], dims[0]).values > 1
                lost = f.transpose(dims[1], dims[0]).values > 0
                if row == 0 and several.any():
                    ax.scatter(xx[several], yy[several], s=14, c="#ff8f00", label=">= 2 stable")
                if row == 0 and lost.any():
                    ax.scatter(xx[lost], yy[lost], s=18, marker="x", c="red", label="failed paths")
                ax.set_xlabel(_label(dataset, dims[0]))
                ax.set_ylabel(_label(dataset, dims[1]))
            if row == 0:
                ax.set_title(title, fontsize=10)
    if len(dims) > 1:
        bar = fig.colorbar(images[0], ax=axes[0, :], ticks=range(high + 1), shrink=0.9)
        bar.set_label("stable equilibria")
        bar = fig.colorbar(images[1], ax=axes[1, :], shrink=0.9)
        bar.set_label("smallest tension of the first stable one [N]")
        found = {}
        for ax in axes[0, :]:
            for handle, label in zip(*ax.get_legend_handles_labels(), strict=True):
                found.setdefault(label, handle)
        handles, labels = list(found.values()), list(found)
        if handles:
            fig.legend(handles, labels, loc="outside lower center", ncols=2, fontsize=9)
    else:
        axes[0, 0].set_ylabel("stable equilibria")
        axes[1, 0].set_ylabel("smallest tension [N]")
    robot = json.loads(dataset.attrs.get("robot", "{}")).get("name", "")
    fig.suptitle(f"Atlas of {robot} over {grid['kind']}")
    return fig
