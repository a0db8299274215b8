"""An independent local solver of the inverse problem with the position of G assigned, for the
completeness tests of :func:`cablestatics.inverse`.

It shares nothing with the package's solver but the robot's data. Unknowns: a quaternion ``q``
(4, scalar first) and the multipliers ``lambda_i = tau_i / rho_i`` of the taut cables. With
``d_i = x - a_i`` and ``r_i = R(q) b_i`` (``b_i`` from G), the equations are

- force: ``sum_i lambda_i (d_i + r_i) = g`` (``g = Q * gravity``);
- moment about G: ``sum_i lambda_i r_i x d_i = 0``;
- the conditions ``q[n] - ratio * q[d] = 0``;
- the normalisation ``q . q = 1``;

as many equations as unknowns. Everything is scaled to a unit length and a unit weight. Each
start draws a uniformly random orientation and fits the multipliers to it by least squares
(the equations are linear in them); ``scipy.optimize.least_squares`` (Levenberg-Marquardt)
solves from there, and a point is kept if its residual is tiny.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from scipy.optimize import least_squares

import cablestatics as cs

__all__ = ["local_orientations"]

#: Largest residual (scaled units) of a point that counts as a solution.
RESIDUAL_TOL = 1e-10


def _rotation(q: np.ndarray) -> np.ndarray:
    w, x, y, z = q / np.linalg.norm(q)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def local_orientations(
    robot: cs.Robot,
    position: Sequence[float],
    taut: Sequence[int],
    conditions: Sequence[tuple[int, int, float]],
    starts: int = 30,
    seed: int = 0,
) -> list[np.ndarray]:
    """Distinct unit quaternions (largest component positive) of the solutions found from
    ``starts`` random starts."""
    size = max(1.0, float(np.ptp(robot.anchors, axis=0).max()))
    x = np.asarray(position, dtype=float) / size
    d = x - robot.anchors[list(taut)] / size
    b = (robot.attach[list(taut)] - robot.center_of_mass) / size
    g = robot.gravity
    forms = []
    for n, den, ratio in conditions:
        f = np.zeros(4)
        f[n], f[den] = 1.0, -ratio
        forms.append(f / np.linalg.norm(f))

    def wrench_columns(q: np.ndarray) -> np.ndarray:
        r = b @ _rotation(q).T
        return np.vstack([(d + r).T, np.cross(r, d).T])

    def residual(u: np.ndarray) -> np.ndarray:
        q, lam = u[:4], u[4:]
        w = wrench_columns(q) @ lam - np.concatenate([g, np.zeros(3)])
        return np.concatenate([w, [f @ q for f in forms], [q @ q - 1.0]])

    rng = np.random.default_rng(seed)
    found: list[np.ndarray] = []
    for _ in range(starts):
        q0 = rng.normal(size=4)
        q0 /= np.linalg.norm(q0)
        lam0 = np.linalg.lstsq(wrench_columns(q0), np.concatenate([g, np.zeros(3)]), rcond=None)[0]
        sol = least_squares(
            residual, np.concatenate([q0, lam0]), method="lm", xtol=1e-15, ftol=1e-15
        )
        if np.abs(residual(sol.x)).max() > RESIDUAL_TOL:
            continue
        q = sol.x[:4] / np.linalg.norm(sol.x[:4])
        q = q if q[np.argmax(np.abs(q))] > 0 else -q
        if not any(np.abs(q - p).max() < 1e-7 for p in found):
            found.append(q)
    return found
