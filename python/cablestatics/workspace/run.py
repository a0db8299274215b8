"""Running an atlas: chunks of the grid as Dask tasks, each writing its own region of the store
and marking itself done, so that an interrupted atlas resumes where it stopped.

Dask (``distributed``), Zarr and xarray are optional: ``pip install cablestatics[atlas]``.
"""

from __future__ import annotations

import contextlib
import dataclasses
import shutil
import tempfile
from collections.abc import Callable, Iterable, Iterator
from os import PathLike
from pathlib import Path
from typing import TYPE_CHECKING, Any

from .._shared import options as _options
from .._shared.progress import DelayedBar
from ..errors import InputError
from ..robot import Robot, require_robot
from ..start_system import resolve
from .grid import Grid, length_grid, position_grid
from .points import Spec, solve_region
from .store import create, done_chunks, mark_done, write_region

if TYPE_CHECKING:
    import xarray as xr

__all__ = ["MAX_CHUNK_POINTS", "START_SUFFIX", "atlas", "auto_chunk_points"]

#: The robot's start system of a lengths atlas is saved beside its store, as the store's name
#: with this suffix, for the workers (and for a resume).
START_SUFFIX = ".start.json"


def _require_engines() -> None:
    try:
        import dask  # noqa: F401
        import distributed  # noqa: F401
        import xarray  # noqa: F401
        import zarr  # noqa: F401
    except ImportError as err:
        raise ImportError(
            f"an atlas needs Dask, Zarr and xarray ({err.name} is missing): "
            "pip install 'cablestatics[atlas]'"
        ) from None


def solve_chunk(spec: Spec, path: str, index: tuple[int, ...], region: tuple[slice, ...]) -> int:
    """One task: solve a chunk, write its region, then mark it done; the number of points."""
    values = solve_region(spec, region)
    write_region(Path(path), region, values)
    mark_done(Path(path), index)
    return int(values["n_solutions"].size)


@contextlib.contextmanager
def _client(workers: int, scheduler: str | None) -> Iterator[Any]:
    from distributed import Client, LocalCluster

    if scheduler is not None:
        with Client(scheduler) as client:  # type: ignore[no-untyped-call]
            yield client
        return
    import dask

    # The workers' statistical profiler samples every thread's stack every 10 ms, which slows
    # the Python side of a solve by a fifth; an atlas has no use for it.
    with (
        dask.config.set({"distributed.worker.profile.enabled": False}),
        LocalCluster(  # type: ignore[no-untyped-call]
            n_workers=workers,
            threads_per_worker=1,
            processes=True,
            dashboard_address=None,
            silence_logs=40,
        ) as cluster,
        Client(cluster) as client,  # type: ignore[no-untyped-call]
    ):
        yield client


#: Most points in one task by default. A task costs Dask and the store about 70 ms whatever
#: its size (docs/benchmarks.md), under 5 % of 512 points of even the cheapest solves (4 ms).
MAX_CHUNK_POINTS = 512


def auto_chunk_points(points: int, workers: int) -> int:
    """Points per task: enough tasks to keep ``workers`` busy to the end (four each), each
    as large as that allows, up to :data:`MAX_CHUNK_POINTS`.

    Examples
    --------
    >>> auto_chunk_points(100_000, 2), auto_chunk_points(256, 2), auto_chunk_points(3, 8)
    (512, 32, 1)
    """
    return max(1, min(MAX_CHUNK_POINTS, points // (4 * max(1, workers))))


def _grid(robot: Robot, positions: str | Grid | None, lengths: str | Grid | None) -> Grid:
    if (positions is None) == (lengths is None):
        raise InputError("give exactly one of positions and lengths")
    if positions is not None:
        return positions if isinstance(positions, Grid) else position_grid(positions, robot)
    assert lengths is not None
    return lengths if isinstance(lengths, Grid) else length_grid(lengths, robot)


def atlas(
    robot: Robot,
    *,
    positions: str | Grid | None = None,
    lengths: str | Grid | None = None,
    taut: Iterable[int] | None = None,
    fix: Iterable[str] | None = None,
    store: str | PathLike[str] | None = None,
    resume: bool = False,
    chunk_points: int | None = None,
    workers: int = 2,
    scheduler: str | None = None,
    max_stable: int = 4,
    unique: bool = False,
    seed: int = 0,
    prepare: bool = True,
    warm: bool = True,
    progress: bool | Callable[[int, int], None] | None = None,
) -> xr.Dataset:
    """Every equilibrium over a grid of positions of G or of cable lengths, with its counts and
    the stable ones, computed on Dask and stored in Zarr.

    Parameters
    ----------
    robot : Robot
        The robot.
    positions : str or Grid, optional
        ``"X0:X1:NX,Y0:Y1:NY,Z0:Z1:NZ"`` (each may be one number): at each position of G,
        every orientation from the inverse problem (:func:`cablestatics.inverse`), with the
        cable lengths that hold it; ``taut`` and ``fix`` as there.
    lengths : str or Grid, optional
        ``"SPEC1,SPEC2,..."``, one per cable, ``A:B:N`` or a fixed length: at each point,
        every equilibrium of the direct problem (:func:`cablestatics.solve`, all real ones).
    taut, fix
        For positions: the taut cables (indices from 0) and the quaternion conditions.
    store : path, optional
        The Zarr store to write (it must not exist, unless ``resume``); without it a
        temporary one, loaded into memory and removed.
    resume : bool
        Continue the atlas in ``store``: the chunks marked done are not computed again.
        A lengths atlas keeps the robot's start system beside the store, in
        ``<store>`` + :data:`START_SUFFIX`.
    chunk_points : int, optional
        Points per task (about). By default :func:`auto_chunk_points`: at least four tasks
        per worker, and at most :data:`MAX_CHUNK_POINTS` points each.
    workers : int
        Worker processes of the local Dask cluster (one thread each).
    scheduler : str, optional
        Address of a running Dask scheduler to use instead of a local cluster.
    max_stable : int
        Stable equilibria recorded per point (``n_stable`` counts them all).
    unique : bool
        For positions: also solve the direct problem at each stable solution's lengths, and
        record in ``stable_unique`` whether it is the only stable pose there (1) or the
        platform could hang stably elsewhere for those lengths (0).
    seed : int
        Of the homotopies.
    prepare : bool
        For lengths (and ``unique``): solve from the robot's own start system (prepared
        once, here, and saved beside the store for the workers), not the generic one.
    warm : bool
        Solve each point of a task from its neighbour's complete solution set, along a short
        complex path (:func:`cablestatics.inverse_along` for positions,
        ``solve(..., warm_start=True)`` for lengths, which needs ``prepare``); the first
        point of each task, and every point or subset whose checks fail, from the start
        solutions. The equilibria are the same as without; ``warm_started`` records the
        points that started warm.
    progress : None, bool or callable
        A bar of points done, points per second and time left on stderr (None: after a
        second; True: at once; False: none), or a ``(done, total)`` callback.

    Returns
    -------
    xarray.Dataset
        Dims ``x, y, z`` (positions) or ``length_<cable>`` (lengths) with their coordinates
        and units, then ``stable`` (up to ``max_stable``), ``cable``, ``quaternion`` and ``xyz``.
        Variables: ``n_solutions``, ``n_feasible``, ``n_stable``, ``n_failed`` (paths that
        failed: equilibria may be missing there), ``stable_quaternion``, ``stable_tensions``,
        ``stable_min_tension``, ``stable_min_eigenvalue``, and ``stable_lengths`` (positions,
        with ``stable_unique`` when ``unique``) or ``stable_position`` (lengths), and
        ``warm_started`` (1 where the point, or for lengths every homotopy subset, started
        warm);
        ``chunk_done`` flags the finished chunks. Attributes ``robot``, ``grid`` and
        ``options`` are JSON text.

    Raises
    ------
    InputError
        On a bad grid or option, or a store that exists (without ``resume``) or holds another
        atlas.
    ImportError
        If Dask, Zarr or xarray is not installed.
    """
    require_robot(robot)
    _require_engines()
    import xarray as xr

    grid = _grid(robot, positions, lengths)
    if chunk_points is None:
        chunk_points = auto_chunk_points(grid.size, workers)
    if isinstance(chunk_points, bool) or not isinstance(chunk_points, int) or chunk_points < 1:
        raise InputError(f"chunk_points must be an integer >= 1, got {chunk_points!r}")
    if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
        raise InputError(f"workers must be an integer >= 1, got {workers!r}")
    if isinstance(max_stable, bool) or not isinstance(max_stable, int) or max_stable < 1:
        raise InputError(f"max_stable must be an integer >= 1, got {max_stable!r}")
    if grid.kind == "lengths" and (taut is not None or fix or unique):
        raise InputError("taut, fix and unique go with positions (the inverse problem)")
    temporary = store is None
    path = Path(tempfile.mkdtemp(prefix="atlas-")) / "atlas.zarr" if store is None else Path(store)
    spec = Spec(
        robot=robot,
        grid=grid,
        max_stable=max_stable,
        taut=None if taut is None else tuple(int(i) for i in taut),
        fix=tuple(fix or ()),
        seed=_options.seed(seed),
        unique=bool(unique),
        warm=bool(warm),
        options={
            "warm": bool(warm),
            **({"prepare": bool(prepare)} if grid.kind == "lengths" or unique else {}),
        },
    )
    chunk = grid.chunk_shape(chunk_points)
    try:
        create(path, spec, chunk, resume)
        if (grid.kind == "lengths" or unique) and prepare:
            start_file = path.with_name(path.name + START_SUFFIX)
            if not start_file.exists():
                start = resolve(robot, None, True, seed=spec.seed)
                if start is not None:
                    start.save(start_file)
            if start_file.exists():
                spec = dataclasses.replace(spec, start_file=str(start_file))
        _run(spec, path, chunk, workers, scheduler, progress)
        if not temporary:
            dataset: xr.Dataset = xr.open_zarr(path, consolidated=False, chunks=None)
            return dataset
        with xr.open_zarr(path, consolidated=False, chunks=None) as opened:
            loaded: xr.Dataset = opened.load()
            return loaded
    finally:
        if temporary:
            shutil.rmtree(path.parent, ignore_errors=True)


def _run(
    spec: Spec,
    path: Path,
    chunk: tuple[int, ...],
    workers: int,
    scheduler: str | None,
    progress: bool | Callable[[int, int], None] | None,
) -> None:
    from distributed import as_completed

    done = done_chunks(path)
    todo = [(index, region) for index, region in spec.grid.chunks(chunk) if index not in done]
    total = spec.grid.size
    finished = total - sum(
        _points(region) for index, region in spec.grid.chunks(chunk) if index not in done
    )
    bar: DelayedBar | None = None
    callback: Callable[[int, int], None] | None
    if progress is None or progress is True:
        bar = DelayedBar("atlas", delay=1.0 if progress is None else 0.0, unit="points", rate=True)
        callback = bar
    elif progress is False:
        callback = None
    elif callable(progress):
        callback = progress
    else:
        raise InputError(f"progress must be None, True, False or a callable, got {progress!r}")
    if not todo:
        return
    try:
        with _client(workers, scheduler) as client:
            futures = [
                client.submit(solve_chunk, spec, str(path), index, region, pure=False)
                for index, region in todo
            ]
            try:
                for future in as_completed(futures):  # type: ignore[no-untyped-call]
                    finished += int(future.result())
                    if callback is not None:
                        callback(finished, total)
            except BaseException:
                client.cancel(futures)
                raise
    finally:
        if bar is not None:
            bar.close()


def _points(region: tuple[slice, ...]) -> int:
    count = 1
    for s in region:
        count *= s.stop - s.start
    return count
