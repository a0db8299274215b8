"""Stability classes of many configurations at once (computed natively, no Python loop)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt

from . import _core
from ._shared.arrays import jsonable
from ._shared.tables import html_table, require_pandas
from .errors import InputError
from .robot import Robot, require_robot
from .tolerances import Tolerances, resolve_tolerances

if TYPE_CHECKING:
    import pandas as pd

__all__ = ["STABILITY_CLASSES", "BatchStability", "classify_batch"]

STABILITY_CLASSES: tuple[str, ...] = tuple(_core.STABILITY_CLASSES)
"""Stability classes, in the order of :attr:`BatchStability.code`:
``">"`` positive definite (stable), ``">="`` semidefinite, ``"<"``, ``"<="``, ``"<>"``
indefinite, ``"rigid"`` (six taut cables)."""


def _rows(value: npt.ArrayLike, field: str, width: int) -> np.ndarray:
    try:
        arr = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise InputError(f"{field} must be numbers with shape (N, {width})") from None
    if arr.ndim == 1 and arr.shape[0] == width:
        arr = arr[np.newaxis, :]
    if arr.ndim != 2 or arr.shape[1] != width:
        raise InputError(f"{field} must have shape (N, {width}) or ({width},), got {arr.shape}")
    return arr


def _frozen(value: Any, dtype: type) -> np.ndarray:
    """``value`` as a read-only array; no copy when the native array has the dtype already."""
    arr: np.ndarray = np.asarray(value, dtype=dtype)
    arr.flags.writeable = False
    return arr


@dataclass(frozen=True, eq=False, repr=False)
class BatchStability:
    """Per-configuration results of :func:`classify_batch`; read-only arrays of length N.

    Attributes
    ----------
    code : ndarray of uint8
        Index into :data:`STABILITY_CLASSES`.
    min_eigenvalue : ndarray of float
        Smallest eigenvalue of the reduced Hessian.
    feasible : ndarray of bool
        No taut cable pushes, no cable is stretched and no taut cable is short.
    stable : ndarray of bool
        In equilibrium, feasible and positive definite (or rigid).
    residual : ndarray of float
        Relative equilibrium residual.
    """

    code: np.ndarray
    min_eigenvalue: np.ndarray
    feasible: np.ndarray
    stable: np.ndarray
    residual: np.ndarray

    @property
    def stability(self) -> np.ndarray:
        """Stability classes as strings, shape (N,)."""
        names: np.ndarray = np.asarray(STABILITY_CLASSES, dtype=object)[self.code]
        return names.astype(str)

    def counts(self) -> dict[str, int]:
        """Number of configurations in each stability class (classes that occur).

        Examples
        --------
        >>> from cablestatics import example
        >>> b = classify_batch(example("table3"), [[2.931333, 4.07689, 6.045191]] * 2,
        ...                    [1, -3.355398, 0.542536, 1.711023], [True, True, True])
        >>> b.counts()
        {'>': 2}
        """
        values, counts = np.unique(self.code, return_counts=True)
        return {STABILITY_CLASSES[int(v)]: int(c) for v, c in zip(values, counts, strict=True)}

    def __len__(self) -> int:
        return int(self.code.shape[0])

    def to_dict(self) -> dict[str, list[Any]]:
        """The arrays as plain lists: ``stability`` (the class names), ``min_eigenvalue``,
        ``feasible``, ``stable`` and ``residual``; non-finite numbers become None.

        Examples
        --------
        >>> from cablestatics import example
        >>> b = classify_batch(example("table3"), [2.931333, 4.07689, 6.045191],
        ...                    [1, -3.355398, 0.542536, 1.711023], [True, True, True])
        >>> d = b.to_dict()
        >>> d["stability"], d["stable"], d["min_eigenvalue"][0] > 0
        (['>'], [True], True)
        """
        return {
            "stability": self.stability.tolist(),
            "min_eigenvalue": jsonable(self.min_eigenvalue),
            "feasible": self.feasible.tolist(),
            "stable": self.stable.tolist(),
            "residual": jsonable(self.residual),
        }

    def to_dataframe(self) -> pd.DataFrame:
        """One row per configuration: ``stability``, ``code``, ``min_eigenvalue``,
        ``feasible``, ``stable`` and ``residual``.

        Raises
        ------
        ImportError
            If pandas is not installed (``pip install pandas``).
        """
        pandas = require_pandas()
        columns = {
            "stability": self.stability,
            "code": self.code,
            "min_eigenvalue": self.min_eigenvalue,
            "feasible": self.feasible,
            "stable": self.stable,
            "residual": self.residual,
        }
        index = pandas.RangeIndex(len(self), name="k")
        frame: pd.DataFrame = pandas.DataFrame(columns, index=index)
        return frame

    def __repr__(self) -> str:
        return (
            f"BatchStability(N={len(self)}, stable={int(np.count_nonzero(self.stable))}, "
            f"feasible={int(np.count_nonzero(self.feasible))}, classes={self.counts()})"
        )

    def _repr_html_(self) -> str:
        rows = [{"class": name, "configurations": count} for name, count in self.counts().items()]
        return html_table(repr(self), rows)


def classify_batch(
    robot: Robot,
    positions: npt.ArrayLike,
    quaternions: npt.ArrayLike,
    taut: npt.ArrayLike,
    *,
    length_tol: float = 1e-4,
    residual_tol: float = 1e-4,
    tension_tol: float = 1e-4,
    eig_tol: float = 1e-8,
    tol: Tolerances | None = None,
) -> BatchStability:
    """Stability class, feasibility and residual of N configurations, computed natively.

    Parameters
    ----------
    robot : Robot
        The robot.
    positions : array_like, shape (N, 3) or (3,)
        Positions of G; a single row is used for every configuration.
    quaternions : array_like, shape (N, 4) or (4,)
        Orientations ``(w, x, y, z)``, any non-zero scale; a single row is used for every
        configuration.
    taut : array_like of bool, shape (N, n) or (n,)
        Which cables are taut, per configuration or once for all.
    length_tol, residual_tol, tension_tol, eig_tol : float
        Relative tolerances, as in :func:`cablestatics.check`.
    tol : Tolerances, optional
        The four tolerances as one value, in place of the separate keywords.

    Returns
    -------
    BatchStability

    Raises
    ------
    InputError
        On wrong shapes or a non-boolean ``taut``.

    Examples
    --------
    >>> from cablestatics import example
    >>> b = classify_batch(example("table3"),
    ...                    [[2.931333, 4.07689, 6.045191], [3.024095, 4.730974, 3.301921]],
    ...                    [[1, -3.355398, 0.542536, 1.711023], [1, 0.543433, -0.145506, 0.569622]],
    ...                    [True, True, True])
    >>> b.stability.tolist(), b.stable.tolist()
    (['>', '<'], [True, False])
    """
    require_robot(robot)
    n = robot.n_cables
    pos = _rows(positions, "positions", 3)
    quat = _rows(quaternions, "quaternions", 4)
    rows_p, rows_q = pos.shape[0], quat.shape[0]
    if rows_p != rows_q and 1 not in (rows_p, rows_q):
        raise InputError(
            "positions and quaternions must have the same number of rows, "
            f"got {rows_p} and {rows_q}"
        )
    count = rows_q if rows_p == 1 else rows_p
    pos = np.ascontiguousarray(np.broadcast_to(pos, (count, 3)))
    quat = np.ascontiguousarray(np.broadcast_to(quat, (count, 4)))

    mask: Any = np.asarray(taut)
    if mask.dtype != np.bool_:
        raise InputError(f"taut must be a boolean mask of shape (N, {n}) or ({n},)")
    if mask.shape != (n,) and mask.shape != (count, n):
        raise InputError(f"taut must have shape ({count}, {n}) or ({n},), got {mask.shape}")
    mask = np.ascontiguousarray(mask.reshape(-1, n))

    raw = _core.classify_batch(
        robot._native,
        pos,
        quat,
        mask,
        **resolve_tolerances(tol, length_tol, residual_tol, tension_tol, eig_tol, validate=False),
    )
    return BatchStability(
        code=_frozen(raw["code"], np.uint8),
        min_eigenvalue=_frozen(raw["min_eigenvalue"], np.float64),
        feasible=_frozen(raw["feasible"], np.bool_),
        stable=_frozen(raw["stable"], np.bool_),
        residual=_frozen(raw["residual"], np.float64),
    )
