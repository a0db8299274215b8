"""The Zarr store of an atlas: its layout, how a chunk writes its region and marks itself
done, and how an interrupted atlas is opened again.

The store is an xarray Dataset in Zarr: the grid's dimensions with their coordinates and units,
the variables of :func:`~cablestatics.workspace.points.variables`, and ``chunk_done`` (one
flag per chunk of the grid, dims ``chunk_<dim>``). Its attributes hold the robot
(``robot``, JSON of ``Robot.to_dict``), the grid (``grid``) and every option (``options``), as
JSON text. A chunk writes its region first and its flag last, so a flag set means the region is
complete; a chunk cut short leaves its flag unset and is computed again on resume.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import InputError
from .points import Spec, variables

__all__ = ["DONE", "create", "done_chunks", "mark_done", "write_region"]

#: The variable of per-chunk flags.
DONE = "chunk_done"


def _attrs(spec: Spec, chunk: Sequence[int]) -> dict[str, str]:
    options = {
        "max_stable": spec.max_stable,
        "taut": None if spec.taut is None else list(spec.taut),
        "fix": list(spec.fix),
        "seed": spec.seed,
        "unique": spec.unique,
        "chunk": list(chunk),
        **spec.options,
    }
    return {
        "title": f"cablestatics atlas of {spec.robot.name} over {spec.grid.kind}",
        "robot": json.dumps(spec.robot.to_dict()),
        "grid": json.dumps(spec.grid.to_dict()),
        "options": json.dumps(options, sort_keys=True),
    }


def create(path: Path, spec: Spec, chunk: Sequence[int], resume: bool) -> None:
    """Create the store's layout (no data), or check that an existing one is this atlas.

    Raises
    ------
    InputError
        If ``path`` exists and ``resume`` is False, or it holds another atlas.
    """
    import dask.array as da
    import xarray as xr

    attrs = _attrs(spec, chunk)
    if path.exists():
        if not resume:
            raise InputError(f"{path}: exists; give --resume to continue it, or another name")
        try:
            old = xr.open_zarr(path, consolidated=False)
        except Exception as err:  # any failure to read is the same problem to the user
            raise InputError(f"{path}: not an atlas store ({err})") from None
        differ = [key for key, value in attrs.items() if old.attrs.get(key) != value]
        if differ:
            raise InputError(
                f"{path}: holds another atlas ({', '.join(differ)} differ); resume it with the "
                "same robot, grid and options"
            )
        return
    grid, robot = spec.grid, spec.robot
    units = robot.units
    sizes = {"stable": spec.max_stable, "quaternion": 4, "cable": robot.n_cables, "xyz": 3}
    data: dict[str, Any] = {}
    encoding: dict[str, Any] = {}
    for name, (extra, dtype, fill) in variables(spec).items():
        shape = grid.shape + tuple(sizes[d] for d in extra)
        chunks = tuple(chunk) + tuple(sizes[d] for d in extra)
        full = da.full(shape, fill, dtype=dtype, chunks=chunks)  # type: ignore[no-untyped-call]
        data[name] = (grid.dims + extra, full)
        encoding[name] = {"chunks": chunks}
    counts = [len(range(0, s, c)) for s, c in zip(grid.shape, chunk, strict=True)]
    done_dims = tuple(f"chunk_{d}" for d in grid.dims)
    data[DONE] = (done_dims, da.zeros(counts, dtype="int8", chunks=(1,) * len(counts)))
    encoding[DONE] = {"chunks": (1,) * len(counts)}
    coords: dict[str, Any] = {d: (d, grid.coords[d]) for d in grid.dims}
    coords["cable"] = ("cable", np.array(robot.names, dtype=object))
    coords["quaternion"] = ("quaternion", np.array(["w", "x", "y", "z"], dtype=object))
    coords["xyz"] = ("xyz", np.array(["x", "y", "z"], dtype=object))
    dataset = xr.Dataset(data, coords=coords, attrs=attrs)
    for d in grid.dims:
        dataset[d].attrs["units"] = units
    for name in ("stable_tensions", "stable_min_tension"):
        dataset[name].attrs["units"] = "N"
    if "stable_lengths" in dataset:
        dataset["stable_lengths"].attrs["units"] = units
    if "stable_position" in dataset:
        dataset["stable_position"].attrs["units"] = units
    dataset["stable_min_eigenvalue"].attrs["units"] = f"N/{units}"
    import dask

    # Only the layout is written; in this process, not on a cluster a Client may have made the
    # default scheduler (which would run a task per chunk of fill values).
    with dask.config.set(scheduler="synchronous"):
        dataset.to_zarr(path, compute=False, encoding=encoding, mode="w-", consolidated=False)


def write_region(path: Path, region: tuple[slice, ...], values: dict[str, np.ndarray]) -> None:
    """Write one chunk's values into its region of the store."""
    import zarr

    group = zarr.open_group(str(path), mode="r+")
    for name, block in values.items():
        target: Any = group[name]
        target[region + (slice(None),) * (block.ndim - len(region))] = block


def mark_done(path: Path, index: Sequence[int]) -> None:
    """Set one chunk's flag: its region is complete."""
    import zarr

    group = zarr.open_group(str(path), mode="r+")
    target: Any = group[DONE]
    target[tuple(index)] = 1


def done_chunks(path: Path) -> set[tuple[int, ...]]:
    """The indices of the chunks whose flag is set."""
    import zarr

    group = zarr.open_group(str(path), mode="r")
    target: Any = group[DONE]
    flags = np.asarray(target[...])
    return {tuple(int(i) for i in k) for k in np.argwhere(flags == 1)}
