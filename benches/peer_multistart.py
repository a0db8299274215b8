"""Direct problem of any robot: cablestatics against multistart local solving.

The peer is what users of local-optimisation tools (CASPR, cdpyr, ...) do when they want more than
the one equilibrium a guess leads to: for every taut subset S of 2 to min(n, 6) cables (single
cables are analytic and skipped), ``scipy.optimize.least_squares`` (Levenberg-Marquardt, analytic
Jacobian) solves the statics of S from K random starts, and the distinct converged real solutions
are kept. The equations are those of DESIGN.md section 2, written here again in the package's
conventions (``r_i = R b_i`` with ``b_i`` relative to G, ``s_i = x + r_i - a_i``,
``lambda_i = tau_i / rho_i``, ``g = Q * gravity``):

- taut cable ``i`` of S: ``s_i . s_i = rho_i^2``;
- force: ``sum_i lambda_i s_i = g``;
- moment about G: ``sum_i lambda_i r_i x s_i = 0``.

The unknowns are G (3), a rotation vector ``v`` with ``R = exp([v]x) R0`` about the random start
orientation ``R0`` (3) and the multipliers of S: as many unknowns as equations. The robot is moved
to its anchors' centroid and scaled to unit length and unit weight first. Each converged point is
polished by a few Gauss-Newton steps on the rotations' tangent space and kept if its residual is
below ``RESIDUAL_TOL``; that polishing is part of the timed work. The solver is the one of the
completeness tests (``tests/local_search.py`` in commit 6dfc498), in one file.

``cablestatics.solve(robot, all=True)`` (every real equilibrium, feasible or not) is then timed
(median of ``--repeat`` runs, ``--threads`` worker threads) and the two are compared on the
configurations (G and every attach point B_i, within ``REL_TOL`` of the robot's size):

- *found fraction*: the share of cablestatics' isolated real equilibria of 2 or more taut cables
  that the multistart reached;
- *missed by cablestatics*: multistart solutions that are none of cablestatics' equilibria. Each
  is a completeness bug of cablestatics and is printed loudly. As in the completeness tests, a
  solution may be listed by cablestatics under a smaller or larger taut set (a vanishing tension,
  or more cables at their length), a member of a family is compared on what the family's rotation
  keeps, and a solution whose only loaded cable pushes straight up (a single-cable configuration
  that cablestatics leaves out by design) is counted apart.

Run: ``python benches/peer_multistart.py [--robot table3|table4|random5] [--starts K] [--seed S]
[--repeat R] [--threads N] [--json]``.
"""

from __future__ import annotations

import argparse
import itertools
import json
import statistics
import sys
import time
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from scipy.optimize import least_squares

import cablestatics as cs

#: Largest residual (scaled units) of a polished point that counts as a solution.
RESIDUAL_TOL = 1e-10
#: Two configurations are the same if their points agree to this, relative to the robot's size.
REL_TOL = 1e-6
#: Below this conditioning (smallest over largest singular value of the scaled Jacobian) a local
#: solution is not isolated: a member of a family, or a multiple root.
SINGULAR = 1e-8
#: The robots this benchmark knows.
ROBOTS = ("table3", "table4", "random5")


# --- rotations -------------------------------------------------------------------------------


def _skew(w: np.ndarray) -> np.ndarray:
    return np.array([[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]])


def _cross(u: np.ndarray, w: np.ndarray) -> np.ndarray:
    """Row-wise cross product of two ``(k, 3)`` arrays (numpy's is slow on small arrays)."""
    out = np.empty_like(u)
    out[:, 0] = u[:, 1] * w[:, 2] - u[:, 2] * w[:, 1]
    out[:, 1] = u[:, 2] * w[:, 0] - u[:, 0] * w[:, 2]
    out[:, 2] = u[:, 0] * w[:, 1] - u[:, 1] * w[:, 0]
    return out


def _exp(v: np.ndarray) -> np.ndarray:
    """Rotation matrix ``exp([v]x)`` (Rodrigues)."""
    theta = float(np.linalg.norm(v))
    k = _skew(v)
    if theta < 1e-8:
        return np.eye(3) + k + 0.5 * k @ k
    return np.eye(3) + np.sin(theta) / theta * k + (1.0 - np.cos(theta)) / theta**2 * (k @ k)


def _left_jacobian(v: np.ndarray) -> np.ndarray:
    """``J`` with ``d exp([v]x) exp([v]x)^T = [J dv]x``."""
    theta = float(np.linalg.norm(v))
    k = _skew(v)
    if theta < 1e-4:
        c1 = 0.5 - theta**2 / 24.0
        c2 = 1.0 / 6.0 - theta**2 / 120.0
    else:
        c1 = (1.0 - np.cos(theta)) / theta**2
        c2 = (theta - np.sin(theta)) / theta**3
    return np.eye(3) + c1 * k + c2 * (k @ k)


def rotation_matrix(quaternion: Sequence[float]) -> np.ndarray:
    """Rotation matrix of a quaternion ``(w, x, y, z)``, Hamilton convention (any scale).

    Parameters
    ----------
    quaternion : sequence of float, length 4
        The quaternion, scalar first.

    Returns
    -------
    ndarray, shape (3, 3)
    """
    w, x, y, z = np.asarray(quaternion, dtype=float) / np.linalg.norm(quaternion)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def configuration_points(robot: cs.Robot, position: np.ndarray, rotation: np.ndarray) -> np.ndarray:
    """G then every attach point ``B_i`` in the base frame.

    Parameters
    ----------
    robot : cablestatics.Robot
        The robot.
    position : ndarray, shape (3,)
        G, base frame.
    rotation : ndarray, shape (3, 3)
        Orientation of the platform.

    Returns
    -------
    ndarray, shape (n + 1, 3)
    """
    attach = robot.attach - robot.center_of_mass
    return np.vstack([position, position + attach @ rotation.T])


def length_scale(robot: cs.Robot) -> float:
    """The length the solver scales by: the anchors' spread about their centroid or the longest
    cable, whichever is larger.

    Parameters
    ----------
    robot : cablestatics.Robot
        The robot (with lengths).

    Returns
    -------
    float
    """
    anchors = robot.anchors
    spread = float(np.max(np.linalg.norm(anchors - anchors.mean(axis=0), axis=1)))
    lengths = robot.lengths
    longest = 0.0 if lengths is None else float(np.max(lengths))
    return max(spread, longest, 1e-12)


# --- robots ----------------------------------------------------------------------------------


def random_robot(n: int, seed: int) -> cs.Robot:
    """A seeded random suspended robot of ``n`` cables.

    Anchors on a ring of radius 2 to 3 m, 2.5 to 3 m up (z up, gravity ``[0, 0, -1]``), attach
    points on a platform of radius 0.15 to 0.3 m, a centre of mass a little off the platform's
    origin, and the lengths of every cable at a random pose below the anchors, so that the
    platform can hang there (an equilibrium exists for any such lengths).

    Parameters
    ----------
    n : int
        Number of cables.
    seed : int
        Seed of the draw.

    Returns
    -------
    cablestatics.Robot
    """
    rng = np.random.default_rng([n, seed, 5])
    angles = (np.arange(n) + rng.uniform(-0.25, 0.25, n)) * 2 * np.pi / n
    radius = rng.uniform(2.0, 3.0, n)
    anchors = np.column_stack(
        [radius * np.cos(angles), radius * np.sin(angles), rng.uniform(2.5, 3.0, n)]
    )
    attach_angles = angles + rng.uniform(-0.4, 0.4, n)
    attach_radius = rng.uniform(0.15, 0.3, n)
    attach = np.column_stack(
        [
            attach_radius * np.cos(attach_angles),
            attach_radius * np.sin(attach_angles),
            rng.uniform(-0.05, 0.05, n),
        ]
    )
    com = rng.uniform(-0.03, 0.03, 3)
    position = np.array([*rng.uniform(-0.5, 0.5, 2), rng.uniform(0.5, 1.5)])
    tilt = rng.normal(scale=0.1, size=2)
    yaw = rng.uniform(-0.3, 0.3)
    quaternion = np.array([np.cos(yaw / 2), *tilt, np.sin(yaw / 2)])
    model = cs.Robot(anchors, attach, weight=1.0, center_of_mass=com)
    points = configuration_points(model, position, rotation_matrix(quaternion))
    lengths = np.linalg.norm(points[1:] - anchors, axis=1)
    return cs.Robot(
        anchors,
        attach,
        weight=float(rng.uniform(5.0, 50.0)),
        center_of_mass=com,
        lengths=lengths,
        name=f"random {n}-cable robot (seed {seed})",
    )


def load_robot(name: str, seed: int) -> cs.Robot:
    """The robot ``name`` of :data:`ROBOTS` (``random5`` drawn with ``seed``).

    Parameters
    ----------
    name : str
        ``"table3"``, ``"table4"`` (the paper's built-in robots) or ``"random5"``.
    seed : int
        Seed of the random robot.

    Returns
    -------
    cablestatics.Robot
    """
    if name == "random5":
        return random_robot(5, seed)
    return cs.example(name)


# --- the local solver ------------------------------------------------------------------------


@dataclass(frozen=True)
class LocalSolution:
    """One equilibrium of a taut subset found by local solving.

    Attributes
    ----------
    taut : tuple of int
        The taut cables.
    position : ndarray, shape (3,)
        G, base frame.
    rotation : ndarray, shape (3, 3)
        Orientation of the platform.
    tensions : ndarray, shape (m,)
        Tensions of the taut cables, in ``taut`` order (any sign).
    points : ndarray, shape (n + 1, 3)
        G then every attach point, base frame.
    residual : float
        Largest residual, scaled (lengths by the robot's scale, forces by the weight).
    conditioning : float
        Smallest singular value of the scaled Jacobian over its largest: near zero where the
        solution is not isolated (a family) or is a multiple root.
    """

    taut: tuple[int, ...]
    position: np.ndarray
    rotation: np.ndarray
    tensions: np.ndarray
    points: np.ndarray
    residual: float
    conditioning: float


class _Scaled:
    """The statics of one taut subset on the translated and scaled robot."""

    def __init__(self, robot: cs.Robot, taut: Sequence[int]):
        lengths = robot.lengths
        if lengths is None:
            raise ValueError("the robot needs cable lengths")
        idx = np.asarray(taut, dtype=int)
        anchors = robot.anchors
        self.center = anchors.mean(axis=0)
        self.scale = length_scale(robot)
        self.weight = robot.weight
        self.gravity = robot.gravity / np.linalg.norm(robot.gravity)
        self.a = (anchors[idx] - self.center) / self.scale
        self.b = (robot.attach[idx] - robot.center_of_mass) / self.scale
        self.rho = lengths[idx] / self.scale
        self.m = len(idx)
        self.taut = tuple(int(i) for i in idx)
        # Box of start positions: the anchors' spread plus the longest reach, above and below.
        reach = float(np.max(self.rho)) + float(np.max(np.linalg.norm(self.b, axis=1)))
        self.low = self.a.min(axis=0) - reach
        self.high = self.a.max(axis=0) + reach

    def _parts(self, x: np.ndarray, rot: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        r = self.b @ rot.T
        return r, x + r - self.a

    def residual(self, x: np.ndarray, rot: np.ndarray, mu: np.ndarray) -> np.ndarray:
        r, s = self._parts(x, rot)
        cables = (np.einsum("ij,ij->i", s, s) - self.rho**2) / (2.0 * self.rho)
        force = mu @ s - self.gravity
        moment = mu @ _cross(r, s)
        return np.concatenate([cables, force, moment])

    def tangent_jacobian(self, x: np.ndarray, rot: np.ndarray, mu: np.ndarray) -> np.ndarray:
        """Jacobian with respect to ``(dx, dw, dmu)``, ``dw`` a rotation ``exp([dw]x) R``."""
        r, s = self._parts(x, rot)
        m = self.m
        jac = np.zeros((m + 6, 6 + m))
        rs = _cross(r, s)
        jac[:m, :3] = s / self.rho[:, None]
        jac[:m, 3:6] = rs / self.rho[:, None]
        jac[m : m + 3, :3] = float(np.sum(mu)) * np.eye(3)
        weighted = _skew(mu @ r)
        jac[m + 3 :, :3] = weighted
        jac[m : m + 3, 3:6] = -weighted
        # sum_i mu_i [u_i]x [r_i]x with u_i = x - a_i, and [u]x [r]x = r u^T - (u . r) I.
        u = x - self.a
        jac[m + 3 :, 3:6] = (mu[:, None] * r).T @ u - float(
            mu @ np.einsum("ij,ij->i", u, r)
        ) * np.eye(3)
        jac[m : m + 3, 6:] = s.T
        jac[m + 3 :, 6:] = rs.T
        return jac

    def fitted_multipliers(self, x: np.ndarray, rot: np.ndarray) -> np.ndarray:
        """Multipliers that best balance the weight at a pose (least squares)."""
        r, s = self._parts(x, rot)
        lhs = np.vstack([s.T, _cross(r, s).T])
        rhs = np.concatenate([self.gravity, np.zeros(3)])
        return np.linalg.lstsq(lhs, rhs, rcond=None)[0]

    def physical(self, x: np.ndarray, mu: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Position of G and tensions in the robot's units."""
        # Scaled mu = lambda * scale / Q and tau = lambda * rho, so tau = mu * rho' * Q.
        return self.center + self.scale * x, mu * self.rho * self.weight


def _polish(
    problem: _Scaled, x: np.ndarray, rot: np.ndarray, mu: np.ndarray, steps: int = 40
) -> tuple[np.ndarray, np.ndarray, np.ndarray, float]:
    """Gauss-Newton steps keeping the best point (singular values below 1e-10 of the largest
    are cut, so steps stay bounded on families); stops after eight steps without progress."""
    best = (x, rot, mu, float(np.max(np.abs(problem.residual(x, rot, mu)))))
    stale = 0
    for _ in range(steps):
        if best[3] < 1e-15 or stale >= 8:
            break
        jac = problem.tangent_jacobian(x, rot, mu)
        step = np.linalg.lstsq(jac, -problem.residual(x, rot, mu), rcond=1e-10)[0]
        x, rot, mu = x + step[:3], _exp(step[3:6]) @ rot, mu + step[6:]
        value = float(np.max(np.abs(problem.residual(x, rot, mu))))
        if not np.isfinite(value):
            break
        if value < best[3]:
            best, stale = (x, rot, mu, value), 0
        else:
            stale += 1
    return best


def _solve_from(
    problem: _Scaled, x0: np.ndarray, rot0: np.ndarray, mu0: np.ndarray, max_nfev: int
) -> tuple[np.ndarray, np.ndarray, np.ndarray] | None:
    def unpack(z: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        return z[:3], _exp(z[3:6]) @ rot0, z[6:]

    def fun(z: np.ndarray) -> np.ndarray:
        return problem.residual(*unpack(z))

    def jac(z: np.ndarray) -> np.ndarray:
        tangent = problem.tangent_jacobian(*unpack(z))
        tangent[:, 3:6] = tangent[:, 3:6] @ _left_jacobian(z[3:6])
        return tangent

    z0 = np.concatenate([x0, np.zeros(3), mu0])
    try:
        sol = least_squares(
            fun, z0, jac=jac, method="lm", xtol=1e-14, ftol=1e-14, gtol=1e-14, max_nfev=max_nfev
        )
    except (ValueError, np.linalg.LinAlgError):
        return None
    if not np.all(np.isfinite(sol.x)) or float(np.max(np.abs(sol.fun))) > 1e-6:
        return None
    return unpack(sol.x)


def local_equilibria(
    robot: cs.Robot,
    taut: Sequence[int],
    starts: int,
    rng: np.random.Generator,
    *,
    max_nfev: int = 100,
) -> tuple[list[LocalSolution], int]:
    """Distinct equilibria of ``robot`` with exactly the cables ``taut`` taut (tensions of any
    sign), reached from ``starts`` random starts.

    Starts are uniformly random positions in a box about the anchors (above and below them),
    uniformly random orientations, and multipliers fitted to the statics at the start pose
    (even starts) or drawn at random (odd starts).

    Parameters
    ----------
    robot : cablestatics.Robot
        The robot, with lengths.
    taut : sequence of int
        The taut cables (2 or more).
    starts : int
        Number of random starts.
    rng : numpy.random.Generator
        Source of the starts.
    max_nfev : int, default 100
        Evaluation budget of each ``least_squares`` run.

    Returns
    -------
    solutions : list of LocalSolution
        The distinct solutions.
    converged : int
        The number of starts that converged.
    """
    problem = _Scaled(robot, taut)
    tol = REL_TOL * length_scale(robot)
    found: list[LocalSolution] = []
    converged = 0
    for k in range(starts):
        x0 = rng.uniform(problem.low, problem.high)
        rot0 = rotation_matrix(rng.normal(size=4))
        if k % 2 == 0:
            mu0 = problem.fitted_multipliers(x0, rot0)
        else:
            mu0 = rng.normal(size=problem.m) / (problem.m * float(np.mean(problem.rho)))
        reached = _solve_from(problem, x0, rot0, mu0, max_nfev)
        if reached is None:
            continue
        x, rot, mu, res = _polish(problem, *reached)
        if not res <= RESIDUAL_TOL:
            continue
        converged += 1
        position, tensions = problem.physical(x, mu)
        points = configuration_points(robot, position, rot)
        if any(float(np.max(np.abs(points - s.points))) < tol for s in found):
            continue
        singular = np.linalg.svd(problem.tangent_jacobian(x, rot, mu), compute_uv=False)
        found.append(
            LocalSolution(
                taut=problem.taut,
                position=position,
                rotation=rot,
                tensions=tensions,
                points=points,
                residual=res,
                conditioning=float(singular[-1] / singular[0]),
            )
        )
    return found, converged


def taut_subsets(n: int) -> list[tuple[int, ...]]:
    """Every subset of 2 to min(n, 6) cables, smallest first.

    Parameters
    ----------
    n : int
        Number of cables.

    Returns
    -------
    list of tuple of int
    """
    return [s for m in range(2, min(n, 6) + 1) for s in itertools.combinations(range(n), m)]


def multistart(
    robot: cs.Robot, starts: int, seed: int
) -> tuple[dict[tuple[int, ...], list[LocalSolution]], int, float]:
    """The multistart search over every taut subset of 2 to min(n, 6) cables.

    Parameters
    ----------
    robot : cablestatics.Robot
        The robot, with lengths.
    starts : int
        Random starts per subset.
    seed : int
        Seed of the starts.

    Returns
    -------
    found : dict
        The distinct solutions of each subset.
    converged : int
        The number of starts that converged, over all subsets.
    seconds : float
        Wall time of the whole search.
    """
    rng = np.random.default_rng(seed)
    found: dict[tuple[int, ...], list[LocalSolution]] = {}
    converged = 0
    t0 = time.perf_counter()
    for subset in taut_subsets(robot.n_cables):
        found[subset], count = local_equilibria(robot, subset, starts, rng)
        converged += count
    return found, converged, time.perf_counter() - t0


# --- comparison ------------------------------------------------------------------------------


@dataclass(frozen=True)
class Known:
    """One of cablestatics' equilibria, as compared."""

    taut: frozenset[int]
    points: np.ndarray
    family: bool
    equilibrium: cs.Equilibrium


def _known(robot: cs.Robot, result: cs.SolveResult) -> list[Known]:
    return [
        Known(
            frozenset(int(i) for i in eq.taut),
            configuration_points(robot, eq.position, rotation_matrix(eq.quaternion)),
            eq.family is not None,
            eq,
        )
        for eq in result.equilibria
    ]


def _matches(sol: LocalSolution, known: Known, tol: float) -> bool:
    """Whether ``sol`` is ``known``: compatible taut sets (one within the other) and the same
    configuration (for a family, G and its taut attach points, which its rotation keeps)."""
    subset = frozenset(sol.taut)
    if not (known.taut <= subset or subset <= known.taut):
        return False
    rows = [0, *(1 + i for i in sorted(known.taut))] if known.family else slice(None)
    return float(np.max(np.abs(known.points[rows] - sol.points[rows]))) <= tol


def _one_per_family(found: list[LocalSolution], tol: float) -> list[LocalSolution]:
    """``found`` with one member of each family (solutions that are not isolated and have the
    same G and taut attach points)."""
    kept: list[LocalSolution] = []
    for sol in found:
        rows = [0, *(1 + i for i in sol.taut)]
        if sol.conditioning < SINGULAR and any(
            k.conditioning < SINGULAR
            and float(np.max(np.abs(k.points[rows] - sol.points[rows]))) <= tol
            for k in kept
        ):
            continue
        kept.append(sol)
    return kept


def pushing_alone(robot: cs.Robot, sol: LocalSolution) -> bool:
    """Whether only one cable of ``sol`` is loaded and it pushes, vertical above its anchor: a
    single-cable configuration that cablestatics leaves out by design.

    Parameters
    ----------
    robot : cablestatics.Robot
        The robot.
    sol : LocalSolution
        A local solution.

    Returns
    -------
    bool
    """
    loaded = np.abs(sol.tensions) > 1e-9 * robot.weight
    if np.count_nonzero(loaded) != 1:
        return False
    k = int(np.flatnonzero(loaded)[0])
    cable = sol.taut[k]
    s = sol.points[1 + cable] - robot.anchors[cable]
    vertical = np.linalg.norm(np.cross(s, robot.gravity)) <= 1e-9 * length_scale(robot)
    return bool(sol.tensions[k] < 0 and vertical)


def describe(sol: LocalSolution) -> dict[str, object]:
    """A local solution as plain data (position, quaternion, tensions, residual, conditioning).

    Parameters
    ----------
    sol : LocalSolution
        A local solution.

    Returns
    -------
    dict
    """
    pose = cs.Pose.from_matrix(sol.position, sol.rotation)
    return {
        "taut": list(sol.taut),
        "position": pose.position.tolist(),
        "quaternion": pose.quaternion.tolist(),
        "tensions": sol.tensions.tolist(),
        "residual": sol.residual,
        "conditioning": sol.conditioning,
    }


def compare(
    robot: cs.Robot,
    result: cs.SolveResult,
    found: dict[tuple[int, ...], list[LocalSolution]],
) -> dict[str, object]:
    """Compare the multistart solutions with cablestatics' equilibria.

    Parameters
    ----------
    robot : cablestatics.Robot
        The robot.
    result : cablestatics.SolveResult
        ``cablestatics.solve(robot, all=True)``.
    found : dict
        The multistart solutions of each taut subset.

    Returns
    -------
    dict
        ``cablestatics_real`` (isolated real equilibria of 2 or more taut cables),
        ``found_by_multistart`` (how many of them the multistart reached), ``per_subset`` (both
        counts per taut set), ``multistart_distinct`` (solutions compared, one per family),
        ``pushing_alone`` (single pushing cables, left out by design) and
        ``missed_by_cablestatics`` (the solutions cablestatics does not list, described).
    """
    tol = REL_TOL * length_scale(robot)
    known = _known(robot, result)
    every = [sol for sols in found.values() for sol in sols]
    per_subset: dict[str, dict[str, int]] = {}
    total = reached = 0
    for k in known:
        if k.family or len(k.taut) < 2:
            continue
        hit = any(_matches(sol, k, tol) for sol in every)
        key = ",".join(str(i) for i in sorted(k.taut))
        entry = per_subset.setdefault(key, {"cablestatics": 0, "multistart": 0})
        entry["cablestatics"] += 1
        entry["multistart"] += int(hit)
        total += 1
        reached += int(hit)
    compared = 0
    alone = 0
    missed: list[dict[str, object]] = []
    for sols in found.values():
        for sol in _one_per_family(sols, tol):
            compared += 1
            if any(_matches(sol, k, tol) for k in known):
                continue
            if pushing_alone(robot, sol):
                alone += 1
            else:
                missed.append(describe(sol))
    order = sorted(per_subset, key=lambda key: (key.count(","), key))
    return {
        "cablestatics_real": total,
        "found_by_multistart": reached,
        "per_subset": {key: per_subset[key] for key in order},
        "multistart_distinct": compared,
        "pushing_alone": alone,
        "missed_by_cablestatics": missed,
    }


def time_cablestatics(
    robot: cs.Robot, repeat: int, threads: int
) -> tuple[cs.SolveResult, list[float]]:
    """``cablestatics.solve(robot, all=True)`` run ``repeat`` times, with its wall times.

    Parameters
    ----------
    robot : cablestatics.Robot
        The robot.
    repeat : int
        Number of runs.
    threads : int
        Worker threads (0: every core).

    Returns
    -------
    result : cablestatics.SolveResult
        The last run's result.
    seconds : list of float
        The wall time of each run.
    """
    times = []
    result = None
    for _ in range(max(1, repeat)):
        t0 = time.perf_counter()
        result = cs.solve(robot, all=True, threads=threads, progress=False)
        times.append(time.perf_counter() - t0)
    assert result is not None
    return result, times


def run(name: str, starts: int, seed: int, repeat: int, threads: int) -> dict[str, object]:
    """The benchmark on one robot, as plain data.

    Parameters
    ----------
    name : str
        One of :data:`ROBOTS`.
    starts : int
        Random starts per subset.
    seed : int
        Seed of the starts and of the random robot.
    repeat : int
        Runs of cablestatics (the median time is reported).
    threads : int
        Worker threads of cablestatics.

    Returns
    -------
    dict
    """
    robot = load_robot(name, seed)
    found, converged, ms_seconds = multistart(robot, starts, seed)
    result, times = time_cablestatics(robot, repeat, threads)
    cs_seconds = statistics.median(times)
    paths = sum(int(sub["paths"]) for sub in result.report["subsets"])
    failed_subsets = {
        ",".join(str(i) for i in sub["taut"]): int(sub["failed"])
        for sub in result.report["subsets"]
        if int(sub["failed"])
    }
    comparison = compare(robot, result, found)
    total = int(comparison["cablestatics_real"])
    return {
        "robot": name,
        "name": robot.name,
        "cables": robot.n_cables,
        "lengths": robot.lengths.tolist(),
        "subsets": len(found),
        "starts_per_subset": starts,
        "starts_converged": converged,
        "seed": seed,
        "multistart_seconds": ms_seconds,
        "cablestatics_seconds": cs_seconds,
        "cablestatics_seconds_all": times,
        "cablestatics_threads": threads,
        "cablestatics_paths": paths,
        "cablestatics_failed_paths": sum(failed_subsets.values()),
        "cablestatics_failed_by_subset": failed_subsets,
        "ratio": ms_seconds / cs_seconds,
        "found_fraction": comparison["found_by_multistart"] / total if total else float("nan"),
        **comparison,
    }


def _table(rows: list[dict[str, object]]) -> str:
    head = (
        f"{'robot':<8} {'subsets':>7} {'starts':>6} {'multistart s':>12} {'cablestatics s':>14} "
        f"{'ratio':>7} {'found':>13} {'missed by cs':>12}"
    )
    lines = [head, "-" * len(head)]
    for r in rows:
        found = f"{r['found_by_multistart']}/{r['cablestatics_real']}"
        frac = f"{found} {100 * float(r['found_fraction']):.0f}%"
        lines.append(
            f"{r['robot']:<8} {r['subsets']:>7} {r['starts_per_subset']:>6} "
            f"{r['multistart_seconds']:>12.3f} {r['cablestatics_seconds']:>14.4f} "
            f"{r['ratio']:>7.1f} {frac:>13} {len(r['missed_by_cablestatics']):>12}"
        )
    return "\n".join(lines)


def _details(r: dict[str, object]) -> str:
    lines = [
        f"{r['name']}: {r['subsets']} taut subsets x {r['starts_per_subset']} starts, "
        f"{r['starts_converged']} converged, {r['multistart_distinct']} distinct local solutions "
        f"({r['pushing_alone']} single pushing cables, left out by design); cablestatics: "
        f"{r['cablestatics_paths']} paths, {r['cablestatics_failed_paths']} failed "
        f"{r['cablestatics_failed_by_subset'] or ''}, median of "
        f"{len(r['cablestatics_seconds_all'])} runs on {r['cablestatics_threads'] or 'all'} "
        "thread(s)",
        "  per taut set (reached by multistart / cablestatics' real equilibria): "
        + ", ".join(
            f"[{k}] {v['multistart']}/{v['cablestatics']}" for k, v in r["per_subset"].items()
        ),
    ]
    return "\n".join(lines)


def main(argv: Sequence[str] | None = None) -> int:
    """Command line; returns 1 if the multistart found an equilibrium cablestatics missed."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--robot", choices=[*ROBOTS, "all"], default="table3")
    ap.add_argument("--starts", type=int, default=50, help="random starts per taut subset")
    ap.add_argument("--seed", type=int, default=0, help="seed of the starts and of random5")
    ap.add_argument("--repeat", type=int, default=5, help="runs of cablestatics (median)")
    ap.add_argument("--threads", type=int, default=1, help="threads of cablestatics (0: all)")
    ap.add_argument("--json", action="store_true", help="print the results as JSON")
    args = ap.parse_args(argv)
    names = ROBOTS if args.robot == "all" else (args.robot,)
    rows = [run(name, args.starts, args.seed, args.repeat, args.threads) for name in names]
    if args.json:
        print(json.dumps(rows, indent=2))
    else:
        print(_table(rows))
        for r in rows:
            print(_details(r))
    bad = [(r["robot"], m) for r in rows for m in r["missed_by_cablestatics"]]
    for robot, miss in bad:
        print(
            f"!!! COMPLETENESS BUG: the multistart found an equilibrium of {robot} that "
            f"cablestatics does not list: {json.dumps(miss)}",
            file=sys.stderr,
        )
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
