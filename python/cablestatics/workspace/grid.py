"""The grid of an atlas: its kind (positions or lengths), its dimensions and coordinates, and
how it is cut into chunks.

Examples
--------
>>> import cablestatics as cs
>>> grid = position_grid("0:1:3, 0:2:2, 4:4:1", cs.example("marionet3"))
>>> grid.dims, grid.shape, grid.coords["y"].tolist()
(('x', 'y', 'z'), (3, 2, 1), [0.0, 2.0])
>>> lengths = length_grid("4.9:5.1:3,4.694,5:6:2", cs.example("marionet3"))
>>> lengths.dims, lengths.shape, lengths.lengths_at((2, 1)).tolist()
(('length_1', 'length_3'), (3, 2), [5.1, 4.694, 6.0])
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Iterator, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..errors import InputError
from ..robot import Robot

__all__ = ["KINDS", "Grid", "length_grid", "position_grid"]

#: The kinds of atlas: over positions of G (the inverse problem at each), or over cable lengths
#: (the direct problem at each).
KINDS: tuple[str, ...] = ("positions", "lengths")


def _axis(spec: str, what: str) -> np.ndarray:
    """``A:B:N`` (N points from A to B) or a single value ``A``."""
    parts = [p.strip() for p in spec.split(":")]
    try:
        if len(parts) == 1:
            values = np.array([float(parts[0])])
        elif len(parts) == 3:
            start, stop, count = float(parts[0]), float(parts[1]), int(parts[2])
            if count < 1:
                raise InputError(f"{what}: the number of points must be >= 1, got {count}")
            if count == 1 and start != stop:
                raise InputError(f"{what}: one point needs A = B in A:B:1, got {spec!r}")
            values = np.linspace(start, stop, count)
        else:
            raise ValueError
    except ValueError:
        raise InputError(f"{what}: expected A:B:N or a number, got {spec!r}") from None
    if not np.all(np.isfinite(values)):
        raise InputError(f"{what}: values must be finite, got {spec!r}")
    return values


@dataclass(frozen=True)
class Grid:
    """A grid of an atlas.

    Attributes
    ----------
    kind : {"positions", "lengths"}
        What varies: the position of G (base frame) or cable lengths.
    dims : tuple of str
        The dimension names: ``x, y, z``, or ``length_<cable>`` for each varied cable.
    coords : dict of str to ndarray
        The values along each dimension.
    fixed : dict of str to float
        For lengths: the cables whose length is fixed, by name.
    """

    kind: str
    dims: tuple[str, ...]
    coords: dict[str, np.ndarray]
    fixed: dict[str, float] = field(default_factory=dict)
    cables: tuple[str, ...] = ()

    @property
    def shape(self) -> tuple[int, ...]:
        """Points along each dimension."""
        return tuple(len(self.coords[d]) for d in self.dims)

    @property
    def size(self) -> int:
        """Number of points."""
        return math.prod(self.shape)

    def chunk_shape(self, points: int) -> tuple[int, ...]:
        """A chunk of about ``points`` points: whole rows of the last dimensions first."""
        shape = list(self.shape)
        chunk = [1] * len(shape)
        left = max(1, points)
        for k in reversed(range(len(shape))):
            chunk[k] = min(shape[k], left)
            left = max(1, left // chunk[k])
        return tuple(chunk)

    def chunks(self, chunk: Sequence[int]) -> Iterator[tuple[tuple[int, ...], tuple[slice, ...]]]:
        """Each chunk's index (in the grid of chunks) and its region of the grid."""
        counts = [math.ceil(s / c) for s, c in zip(self.shape, chunk, strict=True)]
        for index in itertools.product(*(range(c) for c in counts)):
            region = tuple(
                slice(i * c, min((i + 1) * c, s))
                for i, c, s in zip(index, chunk, self.shape, strict=True)
            )
            yield index, region

    def position_at(self, index: Sequence[int]) -> np.ndarray:
        """For positions: G at a grid index."""
        return np.array([self.coords[d][i] for d, i in zip(self.dims, index, strict=True)])

    def lengths_at(self, index: Sequence[int]) -> np.ndarray:
        """For lengths: every cable's length at a grid index."""
        varied = {
            d[len("length_") :]: self.coords[d][i] for d, i in zip(self.dims, index, strict=True)
        }
        return np.array([varied.get(name, self.fixed.get(name, math.nan)) for name in self.cables])

    def to_dict(self) -> dict[str, Any]:
        """Plain data: the kind, dims, coordinates and fixed lengths (for the store's attrs)."""
        return {
            "kind": self.kind,
            "dims": list(self.dims),
            "coords": {d: self.coords[d].tolist() for d in self.dims},
            "fixed": dict(self.fixed),
            "cables": list(self.cables),
        }


def position_grid(spec: str, robot: Robot) -> Grid:
    """The grid of ``--positions X0:X1:NX,Y0:Y1:NY,Z0:Z1:NZ`` (each may be one value)."""
    parts = spec.split(",")
    if len(parts) != 3:
        raise InputError(
            f"positions: expected three specs X,Y,Z (each A:B:N or a number), got {spec!r}"
        )
    coords = {d: _axis(p, f"positions {d}") for d, p in zip("xyz", parts, strict=True)}
    return Grid("positions", ("x", "y", "z"), coords, cables=tuple(robot.names))


def length_grid(spec: str, robot: Robot) -> Grid:
    """The grid of ``--lengths SPEC1,SPEC2,...``: one spec per cable, ``A:B:N`` or a fixed
    length; at least one cable varies."""
    parts = spec.split(",")
    if len(parts) != robot.n_cables:
        raise InputError(
            f"lengths: expected {robot.n_cables} specs (one per cable), got {len(parts)}"
        )
    coords: dict[str, np.ndarray] = {}
    fixed: dict[str, float] = {}
    for name, part in zip(robot.names, parts, strict=True):
        values = _axis(part, f"lengths of cable {name!r}")
        if np.any(values <= 0):
            raise InputError(f"lengths of cable {name!r}: must be > 0, got {part.strip()!r}")
        if ":" in part:
            coords[f"length_{name}"] = values
        else:
            fixed[name] = float(values[0])
    if not coords:
        raise InputError("lengths: no cable varies; give at least one A:B:N")
    return Grid("lengths", tuple(coords), coords, fixed, tuple(robot.names))
