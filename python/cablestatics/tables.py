"""Results as tables: one row per equilibrium, for pandas DataFrames and notebook HTML.

pandas is optional (``pip install pandas``, or the ``cablestatics[pandas]`` extra); it is
imported only by the ``to_dataframe`` methods. The HTML of notebooks needs nothing
(:func:`cablestatics._shared.tables.html_table`).

Examples
--------
>>> import cablestatics as cs
>>> from cablestatics.tables import equilibrium_rows
>>> rows = equilibrium_rows(cs.solve(cs.example("fig4")).stable(), ("1", "2"))
>>> rows[0]["taut"], rows[0]["stability"], round(rows[0]["tau_2"], 2), rows[0]["mode"]
('1,2', '>', 5.87, 'I')
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

from ._shared.tables import require_pandas

if TYPE_CHECKING:
    import pandas as pd

    from .equilibrium import Equilibrium

__all__ = ["equilibrium_rows", "to_dataframe"]


def _min_eigenvalue(eq: Equilibrium) -> float:
    return float(eq.eigenvalues.min()) if eq.eigenvalues.size else math.nan


def equilibrium_rows(
    equilibria: Sequence[Equilibrium], cable_names: Sequence[str], *, lengths: bool = False
) -> list[dict[str, Any]]:
    """One flat dictionary per equilibrium: the columns of ``to_dataframe``.

    Columns: ``taut`` (the taut cables' names, comma-separated), the position ``x, y, z`` of
    G and the quaternion ``qw, qx, qy, qz``, the tension ``tau_<name>`` of every cable (0 if
    slack), with ``lengths=True`` the cable length ``rho_<name>`` of every cable, then
    ``stability``, ``planar_stability``, ``min_eigenvalue`` (of the reduced Hessian; NaN
    when it is empty), ``feasible``, ``stable``, ``certified``, ``multiplicity``, ``family``
    and ``residual``; if any equilibrium has an operation mode (2-cable robots), also ``mode``,
    ``theta`` and the plane position ``plane_x, plane_z``.

    Parameters
    ----------
    equilibria : sequence of Equilibrium
        The rows.
    cable_names : sequence of str
        The robot's cable names, in cable order.
    lengths : bool, default False
        Add the cable lengths (the unknowns of the inverse problem).
    """
    planar = any(eq.mode is not None for eq in equilibria)
    rows = []
    for eq in equilibria:
        row: dict[str, Any] = {"taut": ",".join(cable_names[i] for i in eq.taut)}
        row.update(zip(("x", "y", "z"), (float(v) for v in eq.position), strict=True))
        row.update(zip(("qw", "qx", "qy", "qz"), (float(v) for v in eq.quaternion), strict=True))
        tensions = zip(cable_names, eq.tensions, strict=True)
        row.update({f"tau_{name}": float(t) for name, t in tensions})
        if lengths:
            rho = zip(cable_names, eq.cable_lengths, strict=True)
            row.update({f"rho_{name}": float(r) for name, r in rho})
        row.update(
            stability=eq.stability,
            planar_stability=eq.planar_stability,
            min_eigenvalue=_min_eigenvalue(eq),
            feasible=eq.feasible,
            stable=eq.stable,
            certified=eq.certified,
            multiplicity=eq.multiplicity,
            family=eq.family,
            residual=eq.residual,
        )
        if planar:
            plane = eq.plane_position
            row.update(
                mode=eq.mode,
                theta=math.nan if eq.theta is None else eq.theta,
                plane_x=math.nan if plane is None else float(plane[0]),
                plane_z=math.nan if plane is None else float(plane[1]),
            )
        rows.append(row)
    return rows


def to_dataframe(
    equilibria: Sequence[Equilibrium], cable_names: Sequence[str], *, lengths: bool = False
) -> pd.DataFrame:
    """The rows of :func:`equilibrium_rows` as a DataFrame indexed by ``k`` (``result[k]``).

    Raises
    ------
    ImportError
        If pandas is not installed.
    """
    pandas = require_pandas()
    rows = equilibrium_rows(equilibria, cable_names, lengths=lengths)
    frame: pd.DataFrame = pandas.DataFrame(rows, index=pandas.RangeIndex(len(rows), name="k"))
    return frame
