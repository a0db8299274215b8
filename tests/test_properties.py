"""Properties of ``cs.check`` on random genuine equilibria and on the paper's rows.

Random equilibria are built backwards, so that they are exact: pick a pose and the attach
points, solve the six linear equilibrium equations ``sum w_i = g``, ``sum r_i x w_i = 0`` for
cable forces ``w_i`` (a particular solution plus a random element of the null space), pick
distances ``d_i > 0`` and put the anchors at ``a_i = B_i - d_i w_i / |w_i|``. Then
``s_i = d_i w_i / |w_i|``, ``lambda_i = |w_i| / d_i > 0`` and the tension of cable ``i`` with
length ``d_i`` is ``|w_i|``.

Hypothesis runs derandomized (the same examples every run) with a bounded number of examples.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import paper
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from inertia import class_of, inertia
from scipy.linalg import null_space
from scipy.stats import special_ortho_group

import cablestatics as cs

DETERMINISTIC = settings(derandomize=True, max_examples=150, deadline=None, database=None)

SEEDS = st.integers(min_value=0, max_value=2**32 - 1)
TAUT_COUNTS = st.integers(min_value=3, max_value=6)
PAPER_ROWS = st.sampled_from(paper.all_rows())

#: Default relative zero threshold of ``cs.check`` for the eigenvalues of ``H_r``.
EIG_TOL = 1e-8


def skew(v: np.ndarray) -> np.ndarray:
    """The matrix of ``v x``."""
    return np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])


def axis_rotation(axis: np.ndarray, angle: float) -> np.ndarray:
    """Rotation by ``angle`` about the unit vector ``axis`` (Rodrigues)."""
    k = skew(axis / np.linalg.norm(axis))
    return np.eye(3) + np.sin(angle) * k + (1.0 - np.cos(angle)) * (k @ k)


def zero_threshold(res: cs.CheckResult) -> float:
    """The zero rule of ``cs.check``: ``EIG_TOL ||S H S||_F`` with ``S = diag(I, I / L)``."""
    scale = np.concatenate([np.ones(3), np.full(3, 1.0 / res.length_scale)])
    return EIG_TOL * float(np.linalg.norm(scale[:, None] * res.hessian * scale[None, :]))


def check_inertia(res: cs.CheckResult) -> tuple[int, int, int]:
    """Inertia of the returned eigenvalues with the zero rule of ``cs.check``."""
    return inertia(res.eigenvalues, zero_threshold(res))


@dataclass
class Equilibrium:
    """A robot with cable lengths, a pose at which all its cables are taut, and the tensions."""

    robot: cs.Robot
    position: np.ndarray
    rotation: np.ndarray
    tensions: np.ndarray

    @property
    def pose(self) -> cs.Pose:
        return cs.Pose.from_matrix(self.position, self.rotation)


def random_equilibrium(seed: int, m: int) -> Equilibrium:
    """A well-conditioned genuine equilibrium with ``m`` taut cables (see the module docs)."""
    rng = np.random.default_rng(seed)
    while True:
        weight = float(rng.uniform(1.0, 100.0))
        gravity = rng.normal(size=3)
        gravity /= np.linalg.norm(gravity)
        load = weight * gravity
        position = rng.uniform(-5.0, 5.0, size=3)
        rotation = special_ortho_group.rvs(3, random_state=rng)
        center_of_mass = rng.uniform(-0.3, 0.3, size=3)
        attach = rng.uniform(-1.0, 1.0, size=(m, 3))
        r = (attach - center_of_mass) @ rotation.T

        # sum w_i = g and sum r_i x w_i = 0: 6 equations in the 3m components of the w_i.
        system = np.vstack([np.hstack([np.eye(3)] * m), np.hstack([skew(ri) for ri in r])])
        rhs = np.concatenate([load, np.zeros(3)])
        particular = np.linalg.lstsq(system, rhs, rcond=None)[0]
        free = null_space(system)
        forces = particular + free @ rng.normal(scale=weight, size=free.shape[1])
        forces = forces.reshape(m, 3)
        magnitudes = np.linalg.norm(forces, axis=1)

        directions = forces / magnitudes[:, None]
        wrenches = np.hstack([directions, np.cross(r, directions)])
        if magnitudes.min() < 0.05 * weight or np.linalg.cond(wrenches) > 1e4:
            continue
        distances = rng.uniform(1.0, 10.0, size=m)
        anchors = position + r - distances[:, None] * directions
        robot = cs.Robot(
            anchors,
            attach,
            weight=weight,
            gravity=gravity,
            center_of_mass=center_of_mass,
            lengths=distances,
            name=f"random-{seed}",
        )
        return Equilibrium(robot, position, rotation, magnitudes)


def recomputed_residuals(
    robot: cs.Robot, res: cs.CheckResult, rotation: np.ndarray, position: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Force and moment about G of the returned tensions and the weight.

    Cable ``i`` pulls B_i towards A_i with the force ``-tau_i s_i / |s_i|``, so with
    ``lambda_i = tau_i / |s_i|`` the residuals are ``sum lambda_i s_i - g`` and
    ``sum lambda_i r_i x s_i``.
    """
    r = (np.asarray(robot.attach) - np.asarray(robot.center_of_mass)) @ rotation.T
    s = position + r - np.asarray(robot.anchors)
    lam = np.asarray(res.tensions) / np.linalg.norm(s, axis=1)
    force = lam @ s - robot.weight * np.asarray(robot.gravity)
    moment = lam @ np.cross(r, s)
    return force, moment


# (c) genuine random equilibria ---------------------------------------------------------------


@DETERMINISTIC
@given(seed=SEEDS, m=TAUT_COUNTS)
def test_random_equilibrium_is_recognised(seed: int, m: int) -> None:
    eq = random_equilibrium(seed, m)
    res = cs.check(eq.robot, eq.pose)
    assert list(res.taut) == list(range(m))
    assert res.equilibrium
    assert res.residual <= 1e-10
    np.testing.assert_allclose(res.tensions, eq.tensions, rtol=1e-8)
    assert res.feasible
    assert list(res.stretched) == []
    assert len(res.eigenvalues) == 6 - m
    if m == 6:
        assert res.stability == "rigid"
        assert res.stable
    else:
        assert res.stability != "rigid"
        assert res.stable == (res.stability == ">")


# (d) the tensions satisfy the equilibrium equations ------------------------------------------


@DETERMINISTIC
@given(seed=SEEDS, m=TAUT_COUNTS)
def test_tensions_balance_the_weight(seed: int, m: int) -> None:
    eq = random_equilibrium(seed, m)
    res = cs.check(eq.robot, eq.pose, taut=list(range(m)))
    force, moment = recomputed_residuals(eq.robot, res, eq.rotation, eq.position)
    weight, scale = eq.robot.weight, res.length_scale
    assert np.linalg.norm(force) <= 1e-10 * weight
    assert np.linalg.norm(moment) <= 1e-10 * weight * scale
    np.testing.assert_allclose(res.force_residual, force, rtol=0, atol=1e-10 * weight)
    np.testing.assert_allclose(res.moment_residual, moment, rtol=0, atol=1e-10 * weight * scale)


@DETERMINISTIC
@given(seed=SEEDS, m=st.integers(min_value=1, max_value=6))
def test_residuals_are_those_of_the_returned_tensions(seed: int, m: int) -> None:
    """At an arbitrary pose (no equilibrium) the reported residual is that of the tensions."""
    rng = np.random.default_rng(seed)
    robot = cs.Robot(
        rng.uniform(-10.0, 10.0, size=(m, 3)),
        rng.uniform(-1.0, 1.0, size=(m, 3)),
        weight=float(rng.uniform(1.0, 100.0)),
        gravity=(0.0, 0.0, -1.0),
    )
    rotation = special_ortho_group.rvs(3, random_state=rng)
    position = rng.uniform(-3.0, 3.0, size=3)
    res = cs.check(robot, cs.Pose.from_matrix(position, rotation), taut=list(range(m)))
    force, moment = recomputed_residuals(robot, res, rotation, position)
    atol = 1e-9 * robot.weight
    np.testing.assert_allclose(res.force_residual, force, rtol=1e-9, atol=atol)
    np.testing.assert_allclose(res.moment_residual, moment, rtol=1e-9, atol=atol * res.length_scale)
    relative = max(
        np.linalg.norm(force) / robot.weight,
        np.linalg.norm(moment) / (robot.weight * res.length_scale),
    )
    assert abs(res.residual - relative) <= 1e-9 * max(1.0, relative)
    assert res.equilibrium == (res.residual <= 1e-4)


@DETERMINISTIC
@given(row=PAPER_ROWS)
def test_paper_tensions_balance_the_weight(row: paper.PaperRow) -> None:
    robot = row.robot()
    res = cs.check(robot, row.pose(), taut=list(row.taut))
    force, moment = recomputed_residuals(robot, res, row.rotation, row.position)
    np.testing.assert_allclose(res.force_residual, force, rtol=0, atol=1e-9)
    np.testing.assert_allclose(res.moment_residual, moment, rtol=0, atol=1e-9)
    # Poses printed with 4 decimals balance the weight to about 1e-4 of it.
    assert np.linalg.norm(force) <= 1e-4 * robot.weight
    assert np.linalg.norm(moment) <= 1e-4 * robot.weight * res.length_scale


# (e) the class is the inertia of N^T H N -----------------------------------------------------


@DETERMINISTIC
@given(seed=SEEDS, m=st.integers(min_value=3, max_value=5))
def test_class_is_the_inertia_of_the_reduced_hessian(seed: int, m: int) -> None:
    eq = random_equilibrium(seed, m)
    res = cs.check(eq.robot, eq.pose)
    hessian, jacobian, basis = res.hessian, res.jacobian, res.null_space
    assert hessian.shape == (6, 6)
    np.testing.assert_allclose(hessian, hessian.T, atol=1e-12 * np.linalg.norm(hessian))
    assert jacobian.shape == (m, 6)
    assert basis.shape == (6, 6 - m)
    assert np.linalg.norm(jacobian @ basis) <= 1e-10 * np.linalg.norm(jacobian)
    assert np.linalg.matrix_rank(basis) == 6 - m
    reduced = basis.T @ hessian @ basis
    np.testing.assert_allclose(res.reduced_hessian, reduced, atol=1e-10 * np.linalg.norm(hessian))
    eigenvalues = np.linalg.eigvalsh(reduced)
    np.testing.assert_allclose(
        np.sort(res.eigenvalues), eigenvalues, atol=1e-10 * np.linalg.norm(hessian)
    )
    tol = zero_threshold(res)
    assume(np.abs(eigenvalues).min() > 1e3 * tol)
    assert res.stability == class_of(inertia(eigenvalues, tol))


# (a) the class does not depend on the null-space basis ---------------------------------------


def random_invertible(rng: np.random.Generator, k: int) -> np.ndarray:
    """A random k x k matrix with singular values in [0.5, 2] (condition number <= 4)."""
    if k == 0:
        return np.zeros((0, 0))
    u = special_ortho_group.rvs(k, random_state=rng) if k > 1 else np.eye(1)
    v = special_ortho_group.rvs(k, random_state=rng) if k > 1 else np.eye(1)
    return u @ np.diag(rng.uniform(0.5, 2.0, size=k) * rng.choice([-1.0, 1.0], size=k)) @ v


def assert_basis_independent(res: cs.CheckResult, rng: np.random.Generator) -> None:
    basis = res.null_space
    for _ in range(3):
        other = basis @ random_invertible(rng, basis.shape[1])
        eigenvalues = np.linalg.eigvalsh(other.T @ res.hessian @ other)
        # Congruence by M scales eigenvalues by at most ||M||^2 <= 4.
        tol = 4.0 * zero_threshold(res)
        assert inertia(eigenvalues, tol) == check_inertia(res)
        assert class_of(inertia(eigenvalues, tol)) == res.stability


@DETERMINISTIC
@given(seed=SEEDS, m=st.integers(min_value=3, max_value=5))
def test_class_does_not_depend_on_the_basis(seed: int, m: int) -> None:
    eq = random_equilibrium(seed, m)
    res = cs.check(eq.robot, eq.pose)
    assume(np.abs(res.eigenvalues).min() > 1e3 * zero_threshold(res))
    assert_basis_independent(res, np.random.default_rng(seed + 1))


@DETERMINISTIC
@given(row=PAPER_ROWS, seed=SEEDS)
def test_paper_class_does_not_depend_on_the_basis(row: paper.PaperRow, seed: int) -> None:
    res = cs.check(row.robot(), row.pose(), taut=list(row.taut))
    assert_basis_independent(res, np.random.default_rng(seed))


# (b) invariance under rotation about the gravity axis and translation ------------------------


def moved(
    robot: cs.Robot, position: np.ndarray, rotation: np.ndarray, angle: float, shift: np.ndarray
) -> tuple[cs.Robot, cs.Pose]:
    """The robot and pose turned by ``angle`` about the gravity axis and shifted by ``shift``."""
    turn = axis_rotation(np.asarray(robot.gravity), angle)
    other = cs.Robot(
        np.asarray(robot.anchors) @ turn.T + shift,
        robot.attach,
        weight=robot.weight,
        gravity=robot.gravity,
        center_of_mass=robot.center_of_mass,
        lengths=robot.lengths,
        names=list(robot.names),
        name=robot.name,
    )
    return other, cs.Pose.from_matrix(turn @ position + shift, turn @ rotation)


def assert_same_statics(a: cs.CheckResult, b: cs.CheckResult, weight: float) -> None:
    assert list(a.taut) == list(b.taut)
    np.testing.assert_allclose(b.tensions, a.tensions, rtol=1e-7, atol=1e-9 * weight)
    np.testing.assert_allclose(b.distances, a.distances, rtol=1e-10)
    assert b.stability == a.stability
    assert check_inertia(b) == check_inertia(a)
    assert b.planar_stability == a.planar_stability
    assert b.feasible == a.feasible
    assert b.stable == a.stable


ANGLES = st.floats(min_value=-np.pi, max_value=np.pi, allow_nan=False)
SHIFTS = st.tuples(*[st.floats(min_value=-100.0, max_value=100.0, allow_nan=False)] * 3)


@DETERMINISTIC
@given(seed=SEEDS, m=TAUT_COUNTS, angle=ANGLES, shift=SHIFTS)
def test_random_equilibrium_invariance(seed: int, m: int, angle: float, shift: tuple) -> None:
    eq = random_equilibrium(seed, m)
    before = cs.check(eq.robot, eq.pose)
    assume(np.abs(before.eigenvalues).min(initial=np.inf) > 1e3 * zero_threshold(before))
    robot, pose = moved(eq.robot, eq.position, eq.rotation, angle, np.array(shift))
    after = cs.check(robot, pose)
    assert_same_statics(before, after, eq.robot.weight)


@DETERMINISTIC
@given(row=PAPER_ROWS, angle=ANGLES, shift=SHIFTS)
def test_paper_row_invariance(row: paper.PaperRow, angle: float, shift: tuple) -> None:
    robot = row.robot()
    before = cs.check(robot, row.pose(), taut=list(row.taut))
    other, pose = moved(robot, row.position, row.rotation, angle, np.array(shift))
    after = cs.check(other, pose, taut=list(row.taut))
    assert_same_statics(before, after, robot.weight)
    assert after.stability == row.spatial
    if row.planar is not None:
        assert after.planar_stability == row.planar
