"""Completeness of the homotopy direct problem: every equilibrium that an independent local
solver reaches from random starts must be among the solver's, for random and symmetric robots
of 3 to 6 cables; and the CoGiRo-like 8-cable robot solves completely and consistently.

The local solver (``local_search.py``) knows nothing of the package's solvers. For each taut
subset S of at least two cables it solves the statics with exactly those cables taut (tensions
of any sign) from random starts. A solution it reaches must be one of the solver's equilibria:
the same configuration (G and every attach point B_i within ``REL_TOL`` of the robot's size;
quaternions are not compared). The solver lists a pose once, under the taut set it decided, so
a solution of S whose tension in some cable of S vanishes may appear under a smaller taut set
(whose other S-cables are then at their length), and a pose with more cables at their length
than S under a larger one; both are accepted. A solver equilibrium that belongs to a family
(``family`` set: a free rotation about the line through G and its taut attach points) stands
for the whole family: only G and its taut attach points, which the rotation keeps, are
compared. Single-cable subsets are not searched: the solver reports them as families.

Two kinds of local solutions are set apart rather than failed on. A solution of a subset where
only one cable is loaded and it pushes (vertical, above its anchor) sits on a single-cable
configuration that the solver leaves out by design (``pushing_alone``; the strict xfail
``test_single_pushing_cable_configurations_are_listed`` records it). Any other miss fails
``test_*_local_solutions_are_all_found``. ``FORMER_MISSES`` keeps the equilibria that earlier
versions of the solver missed, and ``test_former_miss_is_listed`` checks each one directly.

The CoGiRo-like 8-cable robot (``cogiro8.toml``, 246 subsets) is solved once from its own start
system: no path may fail, every listed equilibrium must have its taut cables
at their lengths and balance the weight with its tensions, and every stable one must be
feasible with a positive definite reduced Hessian (or rigid).

``CABLESTATICS_COMPLETENESS_SCALE`` (default 1) multiplies the number of random robots and of
starts per subset, for a longer run, e.g. ``CABLESTATICS_COMPLETENESS_SCALE=5``; from 2 on, a
regular pentagon and a regular hexagon join the symmetric robots.
"""

from __future__ import annotations

import itertools
import os
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import pytest
from local_search import (
    REL_TOL,
    SINGULAR,
    Comparison,
    compare,
    configuration_points,
    known_equilibria,
    length_scale,
    local_solve,
    matches,
    package_agrees,
    rotation_matrix,
    stretched_member,
)

import cablestatics as cs

SCALE = float(os.environ.get("CABLESTATICS_COMPLETENESS_SCALE", "1"))


def _scaled(count: int) -> int:
    return max(1, round(count * SCALE))


#: Random starts of the local solver per taut subset.
STARTS = _scaled(50)
#: Random robots per number of cables.
ROBOTS_PER_SIZE = _scaled(1)


# --- robots ----------------------------------------------------------------------------------


def random_robot(n: int, seed: int) -> cs.Robot:
    """Anchors around a roughly horizontal frame 4 to 5 units up, attach points within 0.8 of
    the platform's origin, a centre of mass a little off it, and the lengths of every cable at
    a random hanging pose."""
    rng = np.random.default_rng([n, seed])
    angles = np.sort((np.arange(n) + rng.uniform(-0.3, 0.3, n)) * 2 * np.pi / n)
    radius = rng.uniform(3.0, 5.0, n)
    anchors = np.column_stack(
        [radius * np.cos(angles), radius * np.sin(angles), 4.5 + rng.uniform(-0.3, 0.3, n)]
    )
    attach_radius = rng.uniform(0.3, 0.8, n)
    attach_angles = rng.uniform(0, 2 * np.pi, n)
    attach = np.column_stack(
        [
            attach_radius * np.cos(attach_angles),
            attach_radius * np.sin(attach_angles),
            rng.uniform(-0.3, 0.3, n),
        ]
    )
    com = rng.uniform(-0.1, 0.1, 3)
    position = np.array([*rng.uniform(-1.0, 1.0, 2), rng.uniform(0.5, 2.5)])
    tilt = rng.normal(scale=0.15, size=2)
    yaw = rng.uniform(0, 2 * np.pi)
    quaternion = np.array([np.cos(yaw / 2), *tilt, np.sin(yaw / 2)])
    points = configuration_points(
        cs.Robot(anchors, attach, weight=1.0, center_of_mass=com),
        position,
        rotation_matrix(quaternion),
    )
    lengths = np.linalg.norm(points[1:] - anchors, axis=1)
    return cs.Robot(
        anchors,
        attach,
        weight=float(rng.uniform(5.0, 20.0)),
        center_of_mass=com,
        lengths=lengths,
        name=f"random {n}-cable robot (seed {seed})",
    )


def regular_robot(
    n: int, *, base: float = 4.0, platform: float = 0.6, length: float = 4.0, turn: float = 0.0
) -> cs.Robot:
    """Anchors on a horizontal regular n-gon of circumradius ``base``, 4.5 units up, attach
    points on a regular n-gon of circumradius ``platform`` about G turned by ``turn``, and
    equal lengths."""
    k = np.arange(n)
    angles = 2 * np.pi * k / n
    anchors = np.column_stack([base * np.cos(angles), base * np.sin(angles), np.full(n, 4.5)])
    attach = np.column_stack(
        [platform * np.cos(angles + turn), platform * np.sin(angles + turn), np.zeros(n)]
    )
    return cs.Robot(
        anchors,
        attach,
        weight=10.0,
        lengths=np.full(n, length),
        name=f"regular {n}-cable robot (platform turned {turn:g})",
    )


RANDOM = [
    pytest.param(n, seed, id=f"random{n}-{seed}")
    for n in (3, 4, 5, 6)
    for seed in range(ROBOTS_PER_SIZE)
]

SYMMETRIC: dict[str, Callable[[], cs.Robot]] = {
    "triangle": lambda: regular_robot(3),
    "square": lambda: regular_robot(4),
    "square-turned": lambda: regular_robot(4, turn=np.pi / 4, length=4.2),
}
if SCALE >= 2:
    SYMMETRIC |= {
        "pentagon": lambda: regular_robot(5, platform=0.8, length=4.5),
        "hexagon": lambda: regular_robot(6, turn=np.pi / 6),
    }

ROBOTS: dict[str, Callable[[], cs.Robot]] = {
    **{
        f"random{n}-{seed}": (lambda n=n, seed=seed: random_robot(n, seed))
        for n in (3, 4, 5, 6)
        for seed in range(ROBOTS_PER_SIZE)
    },
    **SYMMETRIC,
}


@dataclass(frozen=True)
class FormerMiss:
    """An equilibrium the local solver reaches that an earlier version of the solver did not
    list (a fixed bug, kept as a regression test)."""

    robot: str
    taut: tuple[int, ...]
    position: tuple[float, float, float]
    quaternion: tuple[float, float, float, float]
    what: str

    def points(self, robot: cs.Robot) -> np.ndarray:
        return configuration_points(
            robot, np.array(self.position), rotation_matrix(self.quaternion)
        )


FORMER_MISSES = [
    FormerMiss(
        "random6-0",
        (1, 2, 4, 5),
        (-0.154451389012785, -0.4847865165391329, 6.804561888885816),
        (0.2788460857839773, -0.723555335245548, 0.39199653847481464, 0.4950265155569151),
        "an isolated, nonsingular equilibrium of the 4-cable subset [1, 2, 4, 5] (tensions "
        "-8.885, -4.882, -17.712, 2.002), at the end of a path that failed",
    ),
    FormerMiss(
        "square-turned",
        (0, 2),
        (0.0, 0.0, 6.9657656011875915),
        (0.9233713680820919, -0.03063832892766706, -0.01269081137028762, -0.3824729437666016),
        "the family of rotations about the diagonal B1B3 with G = (0, 0, 6.96577) above the "
        "anchors, both cables pushing (tensions -8.51662)",
    ),
    FormerMiss(
        "square-turned",
        (1, 3),
        (0.0, 0.0, 6.9657656011875915),
        (0.7225740404809883, -0.2384662217788817, 0.5757083867864469, -0.299299967385951),
        "the family of rotations about the diagonal B2B4 with G = (0, 0, 6.96577) above the "
        "anchors, both cables pushing (tensions -8.51662)",
    ),
    FormerMiss(
        "square-turned",
        (1, 3),
        (0.0, 0.0, 2.0342343988124094),
        (0.4302863595124758, 0.33864512043080297, -0.8175616425755152, -0.1782304458142126),
        "the hanging family of rotations about the diagonal B2B4 with G = (0, 0, 2.03423) below "
        "the anchors (tensions 8.51662)",
    ),
]


# --- comparison ------------------------------------------------------------------------------


_SOLVED: dict[str, tuple[cs.Robot, cs.SolveResult]] = {}
_COMPARED: dict[str, Comparison] = {}


def solution(key: str) -> tuple[cs.Robot, cs.SolveResult]:
    """The robot ``ROBOTS[key]`` and every equilibrium the solver lists, once per session."""
    if key not in _SOLVED:
        robot = ROBOTS[key]()
        _SOLVED[key] = (robot, cs.solve(robot, method="homotopy", all=True, progress=False))
    return _SOLVED[key]


def comparison(key: str) -> Comparison:
    """The local search on ``ROBOTS[key]`` against the solver, once per session."""
    if key not in _COMPARED:
        robot, result = solution(key)
        seed = sum(key.encode())
        found = compare(robot, result, STARTS, np.random.default_rng(seed))
        failed = [s["taut"] for s in result.report["subsets"] if s["failed"]]
        print(f"\n{robot.name}: {found.summary()}; subsets with failed paths: {failed}")
        _COMPARED[key] = found
    return _COMPARED[key]


def _rotation_taking(u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """A rotation matrix taking the direction of ``u`` to that of ``v``."""
    u = u / np.linalg.norm(u)
    v = v / np.linalg.norm(v)
    axis = np.cross(u, v)
    sin, cos = float(np.linalg.norm(axis)), float(u @ v)
    if sin < 1e-12:
        if cos > 0:
            return np.eye(3)
        other = np.eye(3)[int(np.argmin(np.abs(u)))]
        axis = np.cross(u, other)
        axis /= np.linalg.norm(axis)
        return 2 * np.outer(axis, axis) - np.eye(3)
    axis /= sin
    k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + sin * k + (1 - cos) * (k @ k)


# --- tests -----------------------------------------------------------------------------------


def _assert_complete(found: Comparison) -> None:
    assert found.compared > 0
    assert not found.disagreements, "\n".join(found.disagreements)
    assert not found.missed, "\n".join(found.missed)


@pytest.mark.parametrize(("n", "seed"), RANDOM)
def test_random_robot_local_solutions_are_all_found(n, seed):
    _assert_complete(comparison(f"random{n}-{seed}"))


@pytest.mark.parametrize("name", list(SYMMETRIC))
def test_symmetric_robot_local_solutions_are_all_found(name):
    _assert_complete(comparison(name))


MISS_CASES = [
    pytest.param(miss, id=f"{miss.robot}-{'-'.join(map(str, miss.taut))}-{miss.position[2]:.3f}")
    for miss in FORMER_MISSES
]


@pytest.mark.parametrize("miss", MISS_CASES)
def test_former_miss_is_an_equilibrium(miss):
    robot = ROBOTS[miss.robot]()
    sol = local_solve(robot, miss.taut, miss.position, miss.quaternion)
    assert sol is not None
    # A member of a family may slide along it: compare what its rotation keeps.
    rows = [0, *(1 + i for i in sol.taut)] if sol.conditioning < SINGULAR else slice(None)
    gap = np.max(np.abs(sol.points[rows] - miss.points(robot)[rows]))
    assert gap <= REL_TOL * length_scale(robot)
    assert package_agrees(robot, sol)


@pytest.mark.parametrize("miss", MISS_CASES)
def test_former_miss_is_listed(miss):
    robot, result = solution(miss.robot)
    sol = local_solve(robot, miss.taut, miss.position, miss.quaternion)
    assert sol is not None
    tol = REL_TOL * length_scale(robot)
    known = known_equilibria(robot, result)
    if stretched_member(robot, sol):
        # A member of a family that stretches a slack cable: the family is listed by its one
        # feasible configuration, with the same G.
        assert any(
            k.taut >= frozenset(sol.taut) and np.max(np.abs(k.points[0] - sol.points[0])) <= tol
            for k in known
        ), miss.what
        return
    assert any(matches(sol, k, tol) for k in known), miss.what


@pytest.mark.xfail(
    strict=True,
    reason="the single-cable configurations listed are the hanging ones (B_i = A_i + rho_i k); "
    "those where the cable pushes (B_i = A_i - rho_i k, G on the vertical through B_i), real "
    "equilibria of that one-cable subset with a negative tension, are left out, and so are the "
    "solutions of 2-cable subsets that sit on them with the other cable at its length",
)
def test_single_pushing_cable_configurations_are_listed():
    robot, result = solution("random3-0")
    k = robot.gravity
    lengths = robot.lengths
    assert lengths is not None
    singles = [eq for eq in result.equilibria if len(eq.taut) == 1]
    for i in range(robot.n_cables):
        attach = robot.attach[i] - robot.center_of_mass
        pushing_attach = robot.anchors[i] - lengths[i] * k
        for sign in (1.0, -1.0):
            g = pushing_attach - sign * np.linalg.norm(attach) * k
            # It is an equilibrium: the cable holds the weight up from below.
            turn = _rotation_taking(attach, sign * k)
            check = cs.check(robot, cs.Pose.from_matrix(g, turn), [i])
            assert check.equilibrium and check.tensions[i] < 0
            assert any(
                eq.taut == [i] and np.allclose(eq.position, g, atol=1e-9 * length_scale(robot))
                for eq in singles
            ), f"no single-cable configuration of cable {i} with G = {g.tolist()}"


# --- the CoGiRo-like 8-cable robot ---------------------------------------------------------------

PATHS = {1: 0, 2: 24, 3: 156, 4: 216, 5: 140, 6: 40}


@pytest.fixture(scope="module")
def cogiro() -> tuple[cs.Robot, cs.SolveResult]:
    robot = cs.example("cogiro8")
    return robot, cs.solve(robot, method="homotopy", all=True, progress=False)


def test_cogiro_every_subset_is_solved(cogiro):
    robot, result = cogiro
    subsets = result.report["subsets"]
    expected = [c for m in range(1, 7) for c in itertools.combinations(range(robot.n_cables), m)]
    assert sorted(tuple(s["taut"]) for s in subsets) == sorted(expected)
    # Its own start system: the root count of each subset, at most the generic one (fewer where
    # its symmetry makes a subset special).
    start = cs.start_system.cached(robot)
    assert start is not None and result.report["start_system"]["key"] == start.key
    roots = {tuple(sub["taut"]): sub["solutions"] for sub in start.subsets}
    for s in subsets:
        m = len(s["taut"])
        assert s["paths"] == roots.get(tuple(s["taut"]), 0 if m == 1 else PATHS[m]), s
        assert s["paths"] <= PATHS[m], s
        assert s["finite"] + s["singular"] + s["at_infinity"] + s["failed"] == s["paths"], s
    assert result.report["stable"] >= 1


def test_cogiro_no_path_fails(cogiro):
    _, result = cogiro
    failed = {tuple(s["taut"]): s["failed"] for s in result.report["subsets"] if s["failed"]}
    assert not failed


def _unbalanced(robot: cs.Robot, eq: cs.Equilibrium) -> float:
    """Largest of the unbalanced force over the weight and the unbalanced moment about G over
    the weight times the robot's size, from the pose and the tensions alone."""
    points = configuration_points(robot, eq.position, rotation_matrix(eq.quaternion))
    force = robot.weight * robot.gravity
    moment = np.zeros(3)
    for i in eq.taut:
        towards = robot.anchors[i] - points[1 + i]
        pull = eq.tensions[i] * towards / np.linalg.norm(towards)
        force = force + pull
        moment = moment + np.cross(points[1 + i] - eq.position, pull)
    size = length_scale(robot)
    return max(
        float(np.linalg.norm(force)) / robot.weight,
        float(np.linalg.norm(moment)) / (robot.weight * size),
    )


def test_cogiro_equilibria_have_their_cables_at_length(cogiro):
    robot, result = cogiro
    lengths = robot.lengths
    assert lengths is not None
    assert result.equilibria
    for eq in result.equilibria:
        points = configuration_points(robot, eq.position, rotation_matrix(eq.quaternion))
        distances = np.linalg.norm(points[1:] - robot.anchors, axis=1)
        np.testing.assert_allclose(eq.distances, distances, rtol=1e-12, atol=1e-12)
        taut = eq.taut
        assert np.all(np.abs(distances[taut] - lengths[taut]) <= 1e-8 * lengths[taut]), eq
        assert _unbalanced(robot, eq) <= 1e-8, eq
        if eq.feasible:
            assert np.all(distances <= lengths * (1 + 1e-8)), eq
            assert np.all(eq.tensions[taut] >= -1e-4 * robot.weight), eq


def test_cogiro_stable_equilibria_are_feasible_balanced_and_positive_definite(cogiro):
    robot, result = cogiro
    stable = result.stable()
    assert stable
    for eq in stable:
        assert eq.feasible and eq.equilibrium
        assert eq.stability in (">", "rigid")
        assert _unbalanced(robot, eq) <= 1e-8
        check = cs.check(robot, eq.pose, eq.taut)
        assert check.equilibrium
        assert check.residual <= 1e-8
        assert not check.stretched
        hessian = np.asarray(eq.reduced_hessian)
        if hessian.size:
            np.testing.assert_allclose(hessian, hessian.T, atol=1e-9 * np.abs(hessian).max())
            assert np.linalg.eigvalsh(hessian).min() > 0, eq
        else:
            assert len(eq.taut) >= 6 and eq.stability == "rigid"
