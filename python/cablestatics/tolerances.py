"""The tolerances of an equilibrium test, as one value.

Every solver and :func:`~cablestatics.check` decide with the same four tolerances which cables
are taut, whether a pose balances, whether a cable pushes and which eigenvalues are zero. They
are given together as ``tol=Tolerances(...)``; the four keyword arguments ``length_tol``,
``residual_tol``, ``tension_tol`` and ``eig_tol`` remain for one tolerance at a time.

Examples
--------
>>> import cablestatics as cs
>>> loose = cs.Tolerances(residual_tol=1e-3)
>>> loose
Tolerances(length_tol=0.0001, residual_tol=0.001, tension_tol=0.0001, eig_tol=1e-08)
>>> cs.solve(cs.example("table3"), tol=loose).report["method"]
'homotopy'
"""

from __future__ import annotations

import dataclasses

from ._shared import options as _options
from .errors import InputError

__all__ = ["DEFAULTS", "Tolerances", "resolve_tolerances"]

#: The defaults of every solver: the values of :class:`Tolerances()`.
DEFAULTS: dict[str, float] = {
    "length_tol": 1e-4,
    "residual_tol": 1e-4,
    "tension_tol": 1e-4,
    "eig_tol": 1e-8,
}


@dataclasses.dataclass(frozen=True)
class Tolerances:
    """The four tolerances of an equilibrium test. Each is finite and > 0.

    Attributes
    ----------
    length_tol : float, default 1e-4
        Relative tolerance on ``| |s_i| - rho_i |``: which cables are taut, and whether a slack
        cable is stretched.
    residual_tol : float, default 1e-4
        Largest relative residual of the force and moment balance counted as an equilibrium.
    tension_tol : float, default 1e-4
        A taut cable pushes if its tension is below ``-tension_tol * weight``.
    eig_tol : float, default 1e-8
        An eigenvalue of the reduced Hessian is zero if its magnitude is at most ``eig_tol``
        times the norm of the (scaled) Hessian.

    Raises
    ------
    InputError
        If a tolerance is not a finite number > 0.
    """

    length_tol: float = DEFAULTS["length_tol"]
    residual_tol: float = DEFAULTS["residual_tol"]
    tension_tol: float = DEFAULTS["tension_tol"]
    eig_tol: float = DEFAULTS["eig_tol"]

    def __post_init__(self) -> None:
        checked = _options.tolerances(
            self.length_tol, self.residual_tol, self.tension_tol, self.eig_tol
        )
        for name, value in checked.items():
            object.__setattr__(self, name, value)

    def as_kwargs(self) -> dict[str, float]:
        """The four tolerances as keyword arguments.

        Examples
        --------
        >>> Tolerances(eig_tol=1e-6).as_kwargs()["eig_tol"]
        1e-06
        """
        return dataclasses.asdict(self)


def resolve_tolerances(
    tol: Tolerances | None,
    length_tol: float,
    residual_tol: float,
    tension_tol: float,
    eig_tol: float,
    *,
    validate: bool = True,
) -> dict[str, float]:
    """The checked tolerances of a call that takes ``tol=`` and the four separate ones.

    With ``validate=False`` the separate tolerances are passed on as floats, for the native
    check to judge (:func:`~cablestatics.check` and :func:`~cablestatics.classify_batch`).

    Raises
    ------
    InputError
        If ``tol`` is not a :class:`Tolerances`, if a tolerance is not a finite number > 0, or
        if ``tol`` is given together with a separate tolerance other than its default.

    Examples
    --------
    >>> resolve_tolerances(None, 1e-4, 1e-3, 1e-4, 1e-8)["residual_tol"]
    0.001
    >>> resolve_tolerances(Tolerances(residual_tol=1e-2), 1e-4, 1e-4, 1e-4, 1e-8)["residual_tol"]
    0.01
    """
    separate = {
        "length_tol": length_tol,
        "residual_tol": residual_tol,
        "tension_tol": tension_tol,
        "eig_tol": eig_tol,
    }
    if tol is None:
        if not validate:
            return {name: float(value) for name, value in separate.items()}
        return _options.tolerances(**separate)
    if not isinstance(tol, Tolerances):
        raise InputError(f"tol must be a cablestatics.Tolerances, got {type(tol).__name__}")
    both = [name for name, value in separate.items() if value != DEFAULTS[name]]
    if both:
        raise InputError(f"give the tolerances as tol= or separately, not both ({both[0]})")
    return tol.as_kwargs()
