"""Independent finite-difference check of the reduced Hessian (eqs. 18-20).

Section III of the paper remarks that the pseudo-Hessian ``H`` of eq. (18) and the true Hessian
of the Lagrangian in any parametrisation of the orientation give the same reduced Hessian. Here
the orientation is parametrised by the rotation vector ``phi``, ``R(phi) = expm(skew(phi)) R0``
(Rodrigues' formula), and

    L(x, phi) = -g . x + sum_i tau_i (|s_i(x, phi)| - rho_i),   s_i = x + R(phi) b_i - a_i

is differentiated numerically at ``phi = 0`` with 4th-order central differences. The tensions
are recomputed by least squares from the equilibrium equations; only the robot geometry and
the published poses are taken from the data. The Hessian is restricted to the tangent space of
the taut-cable constraints ``|s_i| = rho_i`` (their gradients also by finite differences) and
its inertia must equal that of the reduced Hessian returned by ``cs.check``. (The true Hessian
has the extra terms ``-tau_i (s_i . ds_i)^2 / |s_i|^3`` that eq. (18) drops; they vanish on the
tangent space, so the restricted matrices agree, up to the basis.)

Units: the variables are ``u = ((x - x0) / ell, phi)`` with ``ell`` the largest ``|s_i|``, so
that a step ``h`` moves G by ``h * ell`` and turns the platform by ``h`` radians and every
entry of the Hessian is an energy. An eigenvalue ``mu`` of the restricted Hessian counts as
zero if ``|mu| <= ZERO_TOL * ||H_u||_2``.
"""

from __future__ import annotations

import itertools
from collections.abc import Callable

import numpy as np
import paper
import pytest
from inertia import class_of, inertia
from scipy.linalg import null_space

import cablestatics as cs

STEP = 1e-2
ZERO_TOL = 1e-6
#: Relative rank threshold for the constraint gradients (finite differences are ~1e-10 exact).
RANK_TOL = 1e-6


def skew(v: np.ndarray) -> np.ndarray:
    """The matrix of ``v x``."""
    return np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])


def rodrigues(phi: np.ndarray) -> np.ndarray:
    """``expm(skew(phi))`` by Rodrigues' formula."""
    angle = float(np.linalg.norm(phi))
    if angle == 0.0:
        return np.eye(3)
    k = skew(phi / angle)
    return np.eye(3) + np.sin(angle) * k + (1.0 - np.cos(angle)) * (k @ k)


class Lagrangian:
    """``L`` and the cable lengths ``|s_i|`` as functions of the scaled variables ``u``."""

    def __init__(
        self,
        robot: cs.Robot,
        position: np.ndarray,
        rotation: np.ndarray,
        taut: tuple[int, ...] | list[int],
    ) -> None:
        self.taut = list(taut)
        self.anchors = np.asarray(robot.anchors, dtype=float)[self.taut]
        com = np.asarray(robot.center_of_mass, dtype=float)
        self.attach = np.asarray(robot.attach, dtype=float)[self.taut] - com
        self.load = robot.weight * np.asarray(robot.gravity, dtype=float)
        self.x0 = np.asarray(position, dtype=float)
        self.rot0 = np.asarray(rotation, dtype=float)
        s = self.x0 + self.attach @ self.rot0.T - self.anchors
        self.ell = float(np.max(np.linalg.norm(s, axis=1)))
        self.tensions = self._tensions()

    def cables(self, u: np.ndarray) -> np.ndarray:
        """The cable vectors ``s_i`` (rows) at ``u``."""
        x = self.x0 + self.ell * u[:3]
        r = self.attach @ (rodrigues(u[3:]) @ self.rot0).T
        return x + r - self.anchors

    def _tensions(self) -> np.ndarray:
        """Least-squares ``tau`` of ``sum tau_i e_i = g``, ``sum tau_i r_i x e_i = 0``."""
        s = self.cables(np.zeros(6))
        e = s / np.linalg.norm(s, axis=1)[:, None]
        r = self.attach @ self.rot0.T
        wrenches = np.hstack([e, np.cross(r, e)]).T
        tau, *_ = np.linalg.lstsq(wrenches, np.concatenate([self.load, np.zeros(3)]), rcond=None)
        return tau

    def distances(self, u: np.ndarray) -> np.ndarray:
        return np.linalg.norm(self.cables(u), axis=1)

    def __call__(self, u: np.ndarray) -> float:
        # -g . x up to a constant; the constant rho_i terms do not change derivatives.
        return float(-self.ell * self.load @ u[:3] + self.tensions @ self.distances(u))


def fd_gradient(f: Callable[[np.ndarray], np.ndarray], n: int, h: float = STEP) -> np.ndarray:
    """4th-order central differences of a vector function at 0 (rows: components)."""
    columns = []
    for k in range(n):
        e = np.zeros(n)
        e[k] = h
        columns.append((f(-2 * e) - 8 * f(-e) + 8 * f(e) - f(2 * e)) / (12 * h))
    return np.array(columns).T


def fd_hessian(f: Callable[[np.ndarray], float], n: int, h: float = STEP) -> np.ndarray:
    """4th-order central second differences at 0, mixed terms by polarisation."""

    def second(v: np.ndarray) -> float:
        """d^2/dt^2 f(t v) at t = 0."""
        stencil = -f(2 * h * v) + 16 * f(h * v) - 30 * f(0 * v) + 16 * f(-h * v) - f(-2 * h * v)
        return stencil / (12 * h * h)

    eye = np.eye(n)
    hess = np.diag([second(eye[k]) for k in range(n)])
    for i, j in itertools.combinations(range(n), 2):
        hess[i, j] = hess[j, i] = (second(eye[i] + eye[j]) - second(eye[i] - eye[j])) / 4
    return hess


def native_inertia(res: cs.CheckResult, eigenvalues: np.ndarray) -> tuple[int, int, int]:
    """Inertia with the rule of ``cs.check``: zero if ``|mu| <= eig_tol ||S H S||_F``.

    ``S = diag(I, I / L)`` with ``L = res.length_scale`` and ``eig_tol = 1e-8`` (the default).
    """
    scale = np.concatenate([np.ones(3), np.full(3, 1.0 / res.length_scale)])
    scaled = scale[:, None] * res.hessian * scale[None, :]
    return inertia(eigenvalues, 1e-8 * np.linalg.norm(scaled))


SPATIAL = np.eye(6)


def restricted_inertia(lag: Lagrangian, frame: np.ndarray = SPATIAL) -> tuple[int, int, int]:
    """Inertia of the FD Hessian restricted to the constraint tangent space.

    ``frame`` (6 x n) spans the motions considered: all of them, or those of a vertical plane.
    """
    n = frame.shape[1]
    hess = fd_hessian(lambda v: lag(frame @ v), n)
    grads = fd_gradient(lambda v: lag.distances(frame @ v), n)
    basis = null_space(grads, rcond=RANK_TOL)
    assert basis.shape[1] == n - np.linalg.matrix_rank(grads, tol=RANK_TOL * np.abs(grads).max())
    reduced = basis.T @ hess @ basis
    eigenvalues = np.linalg.eigvalsh((reduced + reduced.T) / 2)
    return inertia(eigenvalues, ZERO_TOL * np.linalg.norm(hess, 2))


def planar_frame(robot: cs.Robot, row: paper.PaperRow) -> np.ndarray:
    """Motions in the vertical plane through G and the taut cables (eqs. 30-32).

    The plane is spanned by the gravity direction ``k`` and the horizontal direction ``u`` to
    the farthest anchor or attach point of a taut cable; if the taut cables hang on the vertical
    through G, the slack cables fix it. The motions are translations along ``u`` and ``k`` and
    rotations about the plane normal ``n = u x k``.
    """
    k = np.asarray(robot.gravity, dtype=float)
    attach = (np.asarray(robot.attach) - np.asarray(robot.center_of_mass)) @ row.rotation.T
    points = np.stack([np.asarray(robot.anchors, dtype=float), row.position + attach], axis=1)
    horizontal = points - row.position
    horizontal -= np.einsum("cpj,j->cp", horizontal, k)[..., None] * k
    taut = horizontal[list(row.taut)].reshape(-1, 3)
    candidates = taut if np.abs(taut).max() > 1e-9 else horizontal.reshape(-1, 3)
    u = candidates[np.argmax(np.linalg.norm(candidates, axis=1))]
    u /= np.linalg.norm(u)
    n = np.cross(u, k)
    assert np.abs(taut @ n).max() <= 1e-6 * np.abs(points).max(), "not a planar configuration"
    frame = np.zeros((6, 3))
    frame[:3, 0], frame[:3, 1], frame[3:, 2] = u, k, n
    return frame


ROWS = [pytest.param(row, id=row.id) for row in paper.all_rows()]
#: Every row with two taut cables (or one), where the configuration lies in a vertical plane.
PLANAR_ROWS = [pytest.param(row, id=row.id) for row in paper.all_rows() if len(row.taut) <= 2]


def test_rodrigues_is_the_exponential_map() -> None:
    phi = np.array([0.3, -0.2, 0.5])
    rotation = rodrigues(phi)
    np.testing.assert_allclose(rotation @ rotation.T, np.eye(3), atol=1e-15)
    np.testing.assert_allclose(rotation @ phi, phi, atol=1e-15)
    series = sum(
        (np.linalg.matrix_power(skew(phi), k) / np.prod(np.arange(1, k + 1)) for k in range(25)),
        np.zeros((3, 3)),
    )
    np.testing.assert_allclose(rotation, series, atol=1e-14)


def test_fd_stencils_are_exact_for_quartics() -> None:
    a = np.array([[2.0, -1.0, 0.5], [-1.0, 3.0, 0.2], [0.5, 0.2, -4.0]])

    def f(v: np.ndarray) -> float:
        return float(v @ a @ v / 2 + v[0] ** 3 - v[1] * v[2] ** 2 + v[0] ** 4)

    np.testing.assert_allclose(fd_hessian(f, 3), a, atol=1e-8)
    np.testing.assert_allclose(fd_gradient(lambda v: np.array([f(v)]), 3), 0.0, atol=1e-10)


@pytest.mark.parametrize("row", ROWS)
def test_fd_tensions_are_the_printed_ones(row: paper.PaperRow) -> None:
    lag = Lagrangian(row.robot(), row.position, row.rotation, row.taut)
    printed = row.tensions[list(row.taut)]
    np.testing.assert_allclose(lag.tensions, printed, rtol=0, atol=paper.TENSION_ABS)


@pytest.mark.parametrize("row", ROWS)
def test_fd_reduced_hessian_has_the_inertia_of_check(row: paper.PaperRow) -> None:
    robot = row.robot()
    res = cs.check(robot, row.pose(), taut=list(row.taut))
    lag = Lagrangian(robot, row.position, row.rotation, row.taut)
    counts = restricted_inertia(lag)
    assert counts == native_inertia(res, res.eigenvalues)
    assert sum(counts) == 6 - len(row.taut)
    assert class_of(counts) == res.stability == row.spatial


@pytest.mark.parametrize("row", PLANAR_ROWS)
def test_fd_planar_reduced_hessian_has_the_inertia_of_check(row: paper.PaperRow) -> None:
    """Eqs. (30)-(32): motions in the vertical plane of a configuration with two taut cables."""
    robot = row.robot()
    res = cs.check(robot, row.pose(), taut=list(row.taut))
    lag = Lagrangian(robot, row.position, row.rotation, row.taut)
    counts = restricted_inertia(lag, planar_frame(robot, row))
    assert counts == native_inertia(res, res.planar_eigenvalues)
    assert class_of(counts) == res.planar_stability
    if row.planar is not None:
        assert res.planar_stability == row.planar


def test_fd_special_rows() -> None:
    """Table II row 1: one zero eigenvalue (free turn about B1B2); Table I row 13: one cable."""
    free_turn = paper.table2_rows()[0]
    lag = Lagrangian(free_turn.robot(), free_turn.position, free_turn.rotation, free_turn.taut)
    assert restricted_inertia(lag) == (3, 0, 1)

    single = paper.table1_rows()[12]
    lag = Lagrangian(single.robot(), single.position, single.rotation, single.taut)
    np.testing.assert_allclose(lag.tensions, [10.0], rtol=1e-12)
    # Free turn about the vertical cable, two swinging modes up, two tipping modes down.
    assert restricted_inertia(lag) == (2, 2, 1)
    assert restricted_inertia(lag, planar_frame(single.robot(), single)) == (1, 1, 0)
    # Keeping the slack cable 1 as a constraint (the paper's planar "<") removes the tipping.
    both = Lagrangian(single.robot(), single.position, single.rotation, (0, 1))
    np.testing.assert_allclose(both.tensions, [0.0, 10.0], atol=1e-12)
    xz_plane = np.zeros((6, 3))
    xz_plane[0, 0] = xz_plane[2, 1] = xz_plane[4, 2] = 1.0
    assert restricted_inertia(both, xz_plane) == (0, 1, 0)
