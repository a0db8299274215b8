"""Cable-length trajectories: sample times and the lengths of every cable at each of them.

A trajectory is an array of times ``t`` (shape ``(K,)``, strictly increasing) and an array of
lengths (shape ``(K, n)``, one column per cable, all finite and > 0); the lengths vary linearly
between samples. On disk it is a CSV file with a header row: a column ``t`` first, then one
column per cable named by the cable names (in any order, all present).

The built-in example trajectories (:func:`example_trajectories`) are named
``<robot>-<what>`` after the built-in robot they drive.
"""

from __future__ import annotations

import csv
import math
from collections.abc import Callable
from importlib import resources
from os import PathLike
from typing import Any

import numpy as np
import numpy.typing as npt

from .errors import InputError
from .io import example
from .robot import Robot

__all__ = [
    "example_trajectories",
    "example_trajectory",
    "read_trajectory",
    "trajectory_samples",
    "write_trajectory",
]


def _check_times(times: np.ndarray, where: str) -> None:
    if times.ndim != 1 or times.size < 2:
        raise InputError(f"{where}times must be a 1-D array of at least 2 samples")
    if not np.all(np.isfinite(times)):
        k = int(np.flatnonzero(~np.isfinite(times))[0])
        raise InputError(f"{where}time of sample {k} is not a finite number")
    steps = np.diff(times)
    if np.any(steps <= 0):
        k = int(np.flatnonzero(steps <= 0)[0]) + 1
        raise InputError(
            f"{where}times must increase strictly (sample {k}: t = {times[k]:g} "
            f"after {times[k - 1]:g})"
        )


def _check_lengths(robot: Robot, lengths: np.ndarray, k_total: int, where: str) -> None:
    n = robot.n_cables
    if lengths.shape != (k_total, n):
        raise InputError(
            f"{where}lengths must have shape ({k_total}, {n}) (one row per time, one column "
            f"per cable), got {lengths.shape}"
        )
    bad = ~(np.isfinite(lengths) & (lengths > 0))
    if bad.any():
        k, i = (int(v) for v in np.argwhere(bad)[0])
        raise InputError(
            f"{where}length of cable {robot.names[i]} at sample {k} must be finite and > 0 "
            f"(got {lengths[k, i]:g})"
        )


def _floats(value: Any, what: str) -> np.ndarray:
    if isinstance(value, str | bytes):
        raise InputError(f"{what} must be numbers, got a string")
    try:
        arr = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise InputError(f"{what} must be numbers") from None
    return arr


def trajectory_samples(
    robot: Robot,
    lengths: npt.ArrayLike | Callable[[float], npt.ArrayLike],
    times: npt.ArrayLike | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Validated ``(times, lengths)`` arrays of a trajectory for ``robot``.

    Parameters
    ----------
    robot : Robot
        The robot the lengths are for.
    lengths : array_like, shape (K, n), or callable
        The lengths at each time, or a function ``t -> lengths`` (shape ``(n,)``) evaluated
        at each of ``times``.
    times : array_like, shape (K,)
        Strictly increasing sample times; required with a callable, and default
        ``0, 1, ..., K - 1`` with an array.

    Raises
    ------
    InputError
        Naming the first bad sample.

    Examples
    --------
    >>> import cablestatics as cs
    >>> t, rho = trajectory_samples(cs.example("fig4"), lambda t: [6.5, 6.5 + t], [0, 0.5, 1])
    >>> rho.tolist()
    [[6.5, 6.5], [6.5, 7.0], [6.5, 7.5]]
    """
    if callable(lengths):
        if times is None:
            raise InputError("times are required when lengths is a function of time")
        t = _floats(times, "times")
        _check_times(t, "")
        rows = []
        for k, tk in enumerate(t):
            row = _floats(lengths(float(tk)), f"lengths({tk:g})")
            if row.shape != (robot.n_cables,):
                raise InputError(
                    f"lengths({tk:g}) must give {robot.n_cables} lengths, got shape {row.shape}"
                )
            rows.append(row)
            del k
        rho = np.array(rows)
    else:
        rho = _floats(lengths, "lengths")
        if rho.ndim != 2:
            raise InputError(
                f"lengths must have shape (K, {robot.n_cables}) (one row per time), got {rho.shape}"
            )
        t = np.arange(rho.shape[0], dtype=np.float64) if times is None else _floats(times, "times")
        _check_times(t, "")
    _check_lengths(robot, rho, t.size, "")
    return t, rho


def read_trajectory(path: str | PathLike[str], robot: Robot) -> tuple[np.ndarray, np.ndarray]:
    """Read a trajectory CSV file for ``robot``: ``(times, lengths)``.

    The first row is a header: ``t``, then the cable names in any order, each once. Every
    other row is one sample: its time, then the length of each cable.

    Raises
    ------
    InputError
        If the file cannot be read, a column is missing, unknown or repeated, a value is not
        a finite number, a length is not > 0 or the times do not increase strictly; the
        message names the file and the row.

    Examples
    --------
    >>> import cablestatics as cs, tempfile, pathlib
    >>> path = pathlib.Path(tempfile.mkdtemp()) / "rho.csv"
    >>> _ = path.write_text("t,2,1\\n0,6.5,6.5\\n2,7,6\\n")
    >>> t, rho = read_trajectory(path, cs.example("fig4"))
    >>> t.tolist(), rho.tolist()
    ([0.0, 2.0], [[6.5, 6.5], [6.0, 7.0]])
    """
    where = f"{path}: "
    try:
        with open(path, newline="", encoding="utf-8") as handle:
            rows = [row for row in csv.reader(handle) if any(cell.strip() for cell in row)]
    except (OSError, UnicodeDecodeError, csv.Error) as err:
        raise InputError(f"{where}cannot read the file ({err})") from None
    if not rows:
        raise InputError(f"{where}the file is empty (a header row t,<cable names> is required)")
    header = [cell.strip() for cell in rows[0]]
    if not header or header[0] != "t":
        raise InputError(f"{where}the first column of the header must be t (got {header[0]!r})")
    names = header[1:]
    for name in names:
        if name not in robot.names:
            raise InputError(f"{where}unknown cable {name!r} in the header ({robot.names} exist)")
        if names.count(name) > 1:
            raise InputError(f"{where}cable {name!r} appears twice in the header")
    missing = [name for name in robot.names if name not in names]
    if missing:
        raise InputError(f"{where}no column for cable {missing[0]!r} in the header")
    values = np.empty((len(rows) - 1, len(header)))
    for k, row in enumerate(rows[1:]):
        line = k + 2
        if len(row) != len(header):
            raise InputError(f"{where}line {line}: {len(row)} values for {len(header)} columns")
        for j, cell in enumerate(row):
            try:
                number = float(cell)
            except ValueError:
                raise InputError(
                    f"{where}line {line}, column {header[j]}: {cell!r} is not a number"
                ) from None
            if not math.isfinite(number):
                raise InputError(f"{where}line {line}, column {header[j]}: {cell!r} is not finite")
            values[k, j] = number
    order = [names.index(name) + 1 for name in robot.names]
    times, lengths = values[:, 0], values[:, order]
    _check_times(times, where)
    _check_lengths(robot, lengths, times.size, where)
    return times, lengths


def write_trajectory(
    path: str | PathLike[str], robot: Robot, times: npt.ArrayLike, lengths: npt.ArrayLike
) -> None:
    """Write a trajectory CSV file that :func:`read_trajectory` reads back.

    Examples
    --------
    >>> import cablestatics as cs, tempfile, pathlib
    >>> path = pathlib.Path(tempfile.mkdtemp()) / "rho.csv"
    >>> robot = cs.example("fig4")
    >>> write_trajectory(path, robot, [0, 1], [[6.5, 6.5], [6.0, 7.0]])
    >>> read_trajectory(path, robot)[1].tolist()
    [[6.5, 6.5], [6.0, 7.0]]
    """
    t, rho = trajectory_samples(robot, lengths, times)
    with open(path, "w", newline="", encoding="utf-8") as handle:
        out = csv.writer(handle)
        out.writerow(["t", *robot.names])
        for tk, row in zip(t, rho, strict=True):
            out.writerow([repr(float(tk)), *(repr(float(v)) for v in row)])


def _trajectories_dir() -> Any:
    return resources.files("cablestatics") / "trajectories"


def example_trajectories() -> list[str]:
    """Names of the built-in example trajectories, ``<robot>-<what>``.

    Examples
    --------
    >>> "table3-slack-fold" in example_trajectories()
    True
    """
    folder = _trajectories_dir()
    if not folder.is_dir():
        return []
    return sorted(
        entry.name.removesuffix(".csv")
        for entry in folder.iterdir()
        if entry.name.endswith(".csv") and entry.is_file()
    )


def example_trajectory(name: str) -> tuple[Robot, np.ndarray, np.ndarray]:
    """A built-in example trajectory: ``(robot, times, lengths)``.

    Raises
    ------
    InputError
        If there is no example trajectory of that name.

    Examples
    --------
    >>> robot, t, rho = example_trajectory("table3-slack-fold")
    >>> robot.n_cables, rho.shape[1], bool(t[0] < t[-1])
    (3, 3, True)
    """
    available = example_trajectories()
    if name not in available:
        listed = ", ".join(available) or "none installed"
        raise InputError(f'unknown example trajectory "{name}" (examples: {listed})')
    robot = example(name.split("-", 1)[0])
    with resources.as_file(_trajectories_dir() / f"{name}.csv") as file:
        times, lengths = read_trajectory(file, robot)
    return robot, times, lengths
