"""Workspace atlases: every equilibrium over a grid of positions or of cable lengths, computed
in chunks on Dask and stored in Zarr (:func:`cablestatics.atlas`)."""

from __future__ import annotations

from .grid import Grid, length_grid, position_grid
from .run import atlas

__all__ = ["Grid", "atlas", "length_grid", "position_grid"]
