"""An independent local solver of the statics of a crane-type robot with a given set of taut
cables, for the completeness tests of the direct problem.

It shares nothing with the package's solvers but the robot's data: the equations are written
here again, in the package's conventions (``s_i = x + R b_i - a_i``, ``lambda_i = tau_i /
rho_i``, ``g = Q * gravity``):

- taut cable ``i``: ``s_i . s_i = rho_i^2``;
- force: ``sum_i lambda_i s_i = g`` (the cables pull ``B_i`` towards ``A_i``, the weight pulls G
  along gravity);
- moment about G: ``sum_i lambda_i (R b_i) x s_i = 0``.

The unknowns are G (3), a rotation vector ``v`` with ``R = exp([v]x) R0`` about a random start
orientation ``R0`` (3) and the multipliers (one per taut cable): as many unknowns as equations.
Everything is solved on the robot moved to the anchors' centroid and scaled to a unit length
and a unit weight, where every unknown and every residual is of order one. Starts are random
poses (positions in a box about the anchors, above and below them; uniformly random
orientations) with multipliers either drawn at random or fitted to the statics at the start
pose. ``scipy.optimize.least_squares`` (Levenberg-Marquardt, analytic Jacobian) solves from
each start; a few Newton steps on the tangent space of the rotations then polish each
converged point, which is kept if its residual is tiny, and distinct configurations are
listed once.

It also compares local solutions with the solver's equilibria (``known_equilibria``,
``matches``, ``one_per_family``, ``pushing_alone``), for the completeness tests and for the
multistart benchmark (``benches/peer_multistart.py``).
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import least_squares

import cablestatics as cs

__all__ = [
    "LocalSolution",
    "configuration_points",
    "length_scale",
    "local_equilibria",
    "local_solve",
    "rotation_matrix",
    "stretched_member",
]

# Largest residual (scaled units) of a polished point that counts as a solution.
RESIDUAL_TOL = 1e-10
# Two solutions are the same configuration if their points agree to this (scaled units).
SAME_TOL = 1e-7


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
    """Rotation matrix of a quaternion ``(w, x, y, z)``, Hamilton convention (any scale)."""
    w, x, y, z = np.asarray(quaternion, dtype=float) / np.linalg.norm(quaternion)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def _random_rotation(rng: np.random.Generator) -> np.ndarray:
    return rotation_matrix(rng.normal(size=4))


def configuration_points(robot: cs.Robot, position: np.ndarray, rotation: np.ndarray) -> np.ndarray:
    """G then every attach point ``B_i`` in the base frame, shape ``(n + 1, 3)``."""
    attach = robot.attach - robot.center_of_mass
    return np.vstack([position, position + attach @ rotation.T])


@dataclass(frozen=True)
class LocalSolution:
    """One equilibrium of the robot with the cables ``taut`` taut, found by local solving.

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


def length_scale(robot: cs.Robot) -> float:
    """The length the solver scales by: the anchors' spread about their centroid or the
    longest cable, whichever is larger."""
    anchors = robot.anchors
    spread = float(np.max(np.linalg.norm(anchors - anchors.mean(axis=0), axis=1)))
    lengths = robot.lengths
    longest = 0.0 if lengths is None else float(np.max(lengths))
    return max(spread, longest, 1e-12)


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
        # Size of the box of start positions: anchors' spread plus the longest reach.
        reach = float(np.max(self.rho)) + float(np.max(np.linalg.norm(self.b, axis=1)))
        self.low = self.a.min(axis=0) - reach
        self.high = self.a.max(axis=0) + reach

    def _parts(self, x: np.ndarray, rot: np.ndarray):
        r = self.b @ rot.T
        s = x + r - self.a
        return r, s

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

    def physical(self, x: np.ndarray, mu: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Position of G and tensions in the robot's units."""
        # lambda = tau / rho; scaled lambda mu = lambda * scale / Q, so tau = mu * rho' * Q.
        return self.center + self.scale * x, mu * self.rho * self.weight


def _polish(
    problem: _Scaled, x: np.ndarray, rot: np.ndarray, mu: np.ndarray, steps: int = 40
) -> tuple[np.ndarray, np.ndarray, np.ndarray, float]:
    """Gauss-Newton steps, keeping the best point. Singular values below 1e-10 of the largest
    are cut, so that the steps stay bounded where the solution is not isolated (a family, or
    tensions that are not unique); near a multiple root, where the convergence is only linear
    and the first steps may raise the residual, the steps go on until eight in a row bring no
    improvement."""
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
    m = problem.m

    def unpack(z: np.ndarray):
        return z[:3], _exp(z[3:6]) @ rot0, z[6:]

    def fun(z: np.ndarray) -> np.ndarray:
        x, rot, mu = unpack(z)
        return problem.residual(x, rot, mu)

    def jac(z: np.ndarray) -> np.ndarray:
        x, rot, mu = unpack(z)
        tangent = problem.tangent_jacobian(x, rot, mu)
        tangent[:, 3:6] = tangent[:, 3:6] @ _left_jacobian(z[3:6])
        return tangent

    z0 = np.concatenate([x0, np.zeros(3), mu0])
    assert z0.shape == (6 + m,)
    try:
        sol = least_squares(
            fun, z0, jac=jac, method="lm", xtol=1e-14, ftol=1e-14, gtol=1e-14, max_nfev=max_nfev
        )
    except (ValueError, np.linalg.LinAlgError):
        return None
    if not np.all(np.isfinite(sol.x)) or float(np.max(np.abs(sol.fun))) > 1e-6:
        return None
    return unpack(sol.x)


def _fitted_multipliers(problem: _Scaled, x: np.ndarray, rot: np.ndarray) -> np.ndarray:
    """Multipliers that best balance the weight at a pose (least squares)."""
    r, s = problem._parts(x, rot)
    lhs = np.vstack([s.T, _cross(r, s).T])
    rhs = np.concatenate([problem.gravity, np.zeros(3)])
    return np.linalg.lstsq(lhs, rhs, rcond=None)[0]


def _solution(
    robot: cs.Robot,
    problem: _Scaled,
    start: tuple[np.ndarray, np.ndarray, np.ndarray],
    max_nfev: int,
) -> LocalSolution | None:
    """Solve from a start in scaled units and polish; None if it does not converge."""
    reached = _solve_from(problem, *start, max_nfev)
    if reached is None:
        return None
    x, rot, mu, res = _polish(problem, *reached)
    if not res <= RESIDUAL_TOL:
        return None
    position, tensions = problem.physical(x, mu)
    singular = np.linalg.svd(problem.tangent_jacobian(x, rot, mu), compute_uv=False)
    return LocalSolution(
        taut=problem.taut,
        position=position,
        rotation=rot,
        tensions=tensions,
        points=configuration_points(robot, position, rot),
        residual=res,
        conditioning=float(singular[-1] / singular[0]),
    )


def local_solve(
    robot: cs.Robot,
    taut: Sequence[int],
    position: Sequence[float],
    quaternion: Sequence[float],
    *,
    max_nfev: int = 100,
) -> LocalSolution | None:
    """The equilibrium with the cables ``taut`` taut reached from one start pose (multipliers
    fitted to the statics there), or None."""
    problem = _Scaled(robot, taut)
    x0 = (np.asarray(position, dtype=float) - problem.center) / problem.scale
    rot0 = rotation_matrix(quaternion)
    return _solution(robot, problem, (x0, rot0, _fitted_multipliers(problem, x0, rot0)), max_nfev)


def local_equilibria(
    robot: cs.Robot,
    taut: Sequence[int],
    starts: int,
    rng: np.random.Generator,
    *,
    max_nfev: int = 100,
) -> tuple[list[LocalSolution], int]:
    """Distinct equilibria of ``robot`` with exactly the cables ``taut`` taut (any sign of the
    tensions), reached from ``starts`` random starts.

    Returns the solutions and the number of starts that converged.
    """
    problem = _Scaled(robot, taut)
    found: list[LocalSolution] = []
    converged = 0
    for k in range(starts):
        x0 = rng.uniform(problem.low, problem.high)
        rot0 = _random_rotation(rng)
        if k % 2 == 0:
            mu0 = _fitted_multipliers(problem, x0, rot0)
        else:
            mu0 = rng.normal(size=problem.m) / (problem.m * float(np.mean(problem.rho)))
        sol = _solution(robot, problem, (x0, rot0, mu0), max_nfev)
        if sol is None:
            continue
        converged += 1
        tol = SAME_TOL * problem.scale
        if any(float(np.max(np.abs(sol.points - s.points))) < tol for s in found):
            continue
        found.append(sol)
    return found, converged


# --- comparison with the solver's equilibria ---------------------------------------------

#: Below this conditioning (smallest over largest singular value of the scaled Jacobian) a local
#: solution is not isolated: a member of a family, or a multiple root.
SINGULAR = 1e-8


@dataclass(frozen=True)
class Known:
    """A solver equilibrium and what is compared of it."""

    taut: frozenset[int]
    points: np.ndarray
    family: bool
    equilibrium: cs.Equilibrium


def known_equilibria(robot: cs.Robot, result: cs.SolveResult) -> list[Known]:
    """The solver's equilibria of ``result``, as compared with local solutions."""
    return [
        Known(
            frozenset(int(i) for i in eq.taut),
            configuration_points(robot, eq.position, rotation_matrix(eq.quaternion)),
            eq.family is not None,
            eq,
        )
        for eq in result.equilibria
    ]


def matches(sol: LocalSolution, known: Known, tol: float) -> bool:
    """Whether ``sol`` is ``known``: compatible taut sets (one within the other) and the same
    configuration within ``tol``."""
    subset = frozenset(sol.taut)
    if not (known.taut <= subset or subset <= known.taut):
        return False
    if known.family:
        axis = known.equilibrium.family_axis
        if axis is None:  # the whole orientation is free: compare G alone
            return float(np.max(np.abs(known.points[0] - sol.points[0]))) <= tol
        return _rotated_onto(known.points, sol.points, np.asarray(axis, dtype=float), tol)
    return float(np.max(np.abs(known.points - sol.points))) <= tol


def _rotated_onto(points: np.ndarray, other: np.ndarray, axis: np.ndarray, tol: float) -> bool:
    """Whether a rotation about ``axis`` through the first point (G, which lies on the axis of
    every family) takes ``points`` onto ``other`` within ``tol``."""
    if float(np.max(np.abs(points[0] - other[0]))) > tol:
        return False
    u = axis / np.linalg.norm(axis)
    x, y = points - points[0], other - other[0]
    xp, yp = x - np.outer(x @ u, u), y - np.outer(y @ u, u)
    k = int(np.argmax(np.linalg.norm(xp, axis=1)))
    angle = np.arctan2(u @ np.cross(xp[k], yp[k]), xp[k] @ yp[k])
    c, s = np.cos(angle), np.sin(angle)
    turned = x * c + np.cross(u, x) * s + np.outer(x @ u, u) * (1 - c)
    return float(np.max(np.abs(turned - y))) <= tol


def stretched_member(robot: cs.Robot, sol: LocalSolution) -> bool:
    """Whether ``sol`` is not isolated (a member of a family) and stretches a cable outside its
    taut set beyond that cable's length: not a configuration the robot can take at its lengths.
    The solver lists a family whose only feasible member is one angle (a point arc) as that
    configuration, so its other members are not in its list."""
    lengths = robot.lengths
    assert lengths is not None
    if sol.conditioning >= SINGULAR:
        return False
    slack = [i for i in range(robot.n_cables) if i not in sol.taut]
    distances = np.linalg.norm(sol.points[1:] - robot.anchors, axis=1)
    return bool(np.any(distances[slack] > lengths[slack] * (1 + 1e-6)))


def pushing_alone(robot: cs.Robot, sol: LocalSolution) -> bool:
    """Whether only one cable of ``sol`` is loaded, and it pushes: it is then vertical with
    ``B_i = A_i - rho_i k`` (k along gravity) and every other taut cable merely at its length.

    That is a member of a single-cable family that the solver leaves out by design, as the paper
    does and as the closed form does (the single-cable configurations it lists hang,
    ``B_i = A_i + rho_i k``).
    """
    loaded = np.abs(sol.tensions) > 1e-9 * robot.weight
    if np.count_nonzero(loaded) != 1:
        return False
    k = int(np.flatnonzero(loaded)[0])
    cable = sol.taut[k]
    s = sol.points[1 + cable] - robot.anchors[cable]
    vertical = np.linalg.norm(np.cross(s, robot.gravity)) <= 1e-9 * length_scale(robot)
    return bool(sol.tensions[k] < 0 and vertical)


def one_per_family(found: list[LocalSolution], tol: float) -> list[LocalSolution]:
    """``found`` with one member of each family: solutions that are not isolated and have the
    same G and the same taut attach points (what a rotation about their line keeps) are listed
    once."""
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


# --- a local search over every taut subset, against the solver ------------------------------

#: Two configurations are the same if their points agree to this, relative to the robot's size.
REL_TOL = 1e-6


@dataclass
class Comparison:
    """What the local solver found on one robot and how it compares with the solver."""

    subsets: int = 0
    starts: int = 0
    converged: int = 0
    compared: int = 0
    same_taut: int = 0
    smaller_taut: int = 0
    larger_taut: int = 0
    family: int = 0
    pushing_alone: list[LocalSolution] = field(default_factory=list)
    stretched_members: int = 0
    singular: int = 0
    solver_isolated: int = 0
    solver_found_locally: int = 0
    missed: list[str] = field(default_factory=list)
    disagreements: list[str] = field(default_factory=list)

    def summary(self) -> str:
        return (
            f"{self.compared} local equilibria compared over {self.subsets} subsets "
            f"({self.converged}/{self.starts} starts converged): {self.same_taut} under the same "
            f"taut set, {self.smaller_taut} under a smaller one, {self.larger_taut} under a "
            f"larger one, {self.family} in a family, {len(self.pushing_alone)} single pushing "
            f"cables, {self.stretched_members} family members stretching a slack cable (not"
            f" compared), {len(self.missed)} misses; "
            f"{self.singular} not isolated; the local solver reached "
            f"{self.solver_found_locally} of the solver's {self.solver_isolated} isolated "
            f"equilibria with 2 or more taut cables"
        )


def _describe(robot: cs.Robot, sol: LocalSolution) -> str:
    pose = cs.Pose.from_matrix(sol.position, sol.rotation)
    lengths = robot.lengths
    assert lengths is not None
    return (
        f"{robot.name}, lengths {lengths.tolist()}, taut {list(sol.taut)}: "
        f"G = {pose.position.tolist()}, quaternion {pose.quaternion.tolist()}, "
        f"tensions {sol.tensions.tolist()}, residual {sol.residual:.1e}, "
        f"conditioning {sol.conditioning:.1e}"
    )


def package_agrees(robot: cs.Robot, sol: LocalSolution) -> bool:
    """Whether ``cablestatics.check`` finds ``sol`` in equilibrium with its taut cables at their
    lengths and, where they are unique, the same tensions: the two sides solve the same
    equations."""
    pose = cs.Pose.from_matrix(sol.position, sol.rotation)
    check = cs.check(robot, pose, list(sol.taut))
    lengths = robot.lengths
    assert lengths is not None
    taut = list(sol.taut)
    if check.residual > 1e-8:
        return False
    if np.max(np.abs(check.distances[taut] - lengths[taut]) / lengths[taut]) > 1e-9:
        return False
    if check.rank == len(taut):
        return bool(np.allclose(check.tensions[taut], sol.tensions, atol=1e-7 * robot.weight))
    return True


def compare(
    robot: cs.Robot,
    result: cs.SolveResult,
    starts: int,
    rng: np.random.Generator,
) -> Comparison:
    """Search every taut subset of 2 to min(n, 6) cables locally and match each solution
    against ``result`` (solved with ``all=True``)."""
    tol = REL_TOL * length_scale(robot)
    known = known_equilibria(robot, result)
    out = Comparison()
    n = robot.n_cables
    for m in range(2, min(n, 6) + 1):
        for subset in itertools.combinations(range(n), m):
            out.subsets += 1
            out.starts += starts
            found, converged = local_equilibria(robot, subset, starts, rng)
            out.converged += converged
            for sol in one_per_family(found, tol):
                if stretched_member(robot, sol):
                    out.stretched_members += 1
                    continue
                out.compared += 1
                if not package_agrees(robot, sol):
                    out.disagreements.append(_describe(robot, sol))
                out.singular += sol.conditioning < SINGULAR
                hit = next((k for k in known if matches(sol, k, tol)), None)
                if hit is None:
                    if pushing_alone(robot, sol):
                        out.pushing_alone.append(sol)
                    else:
                        out.missed.append(_describe(robot, sol))
                elif hit.family:
                    out.family += 1
                elif hit.taut == frozenset(subset):
                    out.same_taut += 1
                elif hit.taut < frozenset(subset):
                    out.smaller_taut += 1
                else:
                    out.larger_taut += 1
            isolated = [k for k in known if k.taut == frozenset(subset) and not k.family]
            out.solver_isolated += len(isolated)
            out.solver_found_locally += sum(
                any(float(np.max(np.abs(k.points - s.points))) <= tol for s in found)
                for k in isolated
            )
    return out
