"""Robots as people build them: cables sharing an anchor (two cables over one pulley), sharing
an attach point (two cables at one eyelet), both (the octahedral layout of the NIST RoboCrane),
and symmetric layouts. On each, solved from the robot's own start system (the default):

- no homotopy path fails and the solve is complete (no completeness warning);
- the independent local solver (``local_search.py``) reaches nothing from random starts that
  the solver missed;
- every real equilibrium that a solve from the generic start solutions finds (however many of
  its paths fail) is found too, and each pose is listed once.

The designs are random (seeded): anchors around a frame 4 to 5 units up, attach points within
0.8 of G, the lengths of every cable at a random hanging pose. ``CABLESTATICS_SPECIAL_SCALE``
(default 1) multiplies the robots per kind and the starts of the local solver; from 2 on, 6-cable
designs and regular polygons of 7 to 9 cables join (a 9-cable preparation tracks about 62,000
generic paths).
"""

from __future__ import annotations

import os

import numpy as np
import pytest
from local_search import compare, configuration_points, length_scale, rotation_matrix

import cablestatics as cs

SCALE = float(os.environ.get("CABLESTATICS_SPECIAL_SCALE", "1"))
ROBOTS_PER_KIND = max(1, round(SCALE))
STARTS = max(1, round(30 * SCALE))
SIZES = (3, 4, 5, 6) if SCALE >= 2 else (3, 4, 5)
REGULAR = (3, 4, 5, 6, 7, 8, 9) if SCALE >= 2 else (3, 4, 5, 6)
KINDS = ("shared-anchors", "shared-attach", "shared-both")


def _pairs(n: int) -> list[tuple[int, int]]:
    """Consecutive pairs of cables: (0, 1), (2, 3), ..."""
    return [(i, i + 1) for i in range(0, n - 1, 2)]


def special_robot(kind: str, n: int, seed: int) -> cs.Robot:
    """A random robot of ``n`` cables whose pairs of cables share an anchor, an attach point, or
    (``shared-both``) an anchor per pair and an attach point per neighbouring pair, as in an
    octahedron; the lengths are the distances at a random hanging pose."""
    rng = np.random.default_rng([n, seed, KINDS.index(kind)])
    angles = np.sort((np.arange(n) + rng.uniform(-0.3, 0.3, n)) * 2 * np.pi / n)
    radius = rng.uniform(3.0, 5.0, n)
    anchors = np.column_stack(
        [radius * np.cos(angles), radius * np.sin(angles), 4.5 + rng.uniform(-0.3, 0.3, n)]
    )
    r, a = rng.uniform(0.3, 0.8, n), rng.uniform(0, 2 * np.pi, n)
    attach = np.column_stack([r * np.cos(a), r * np.sin(a), rng.uniform(-0.3, 0.3, n)])
    if kind in ("shared-anchors", "shared-both"):
        for i, j in _pairs(n):
            anchors[j] = anchors[i]
    if kind == "shared-attach":
        for i, j in _pairs(n):
            attach[j] = attach[i]
    if kind == "shared-both":
        # Cable 2k+1 and cable 2k+2 (mod n) end at one point: each anchor pair spreads to two
        # platform points, each platform point hangs from two anchors.
        for i in range(1, n - 1, 2):
            attach[i + 1] = attach[i]
        if n % 2 == 0 and n > 2:
            attach[0] = attach[n - 1]
    com = rng.uniform(-0.1, 0.1, 3)
    position = np.array([*rng.uniform(-0.8, 0.8, 2), rng.uniform(0.8, 2.5)])
    tilt = rng.normal(scale=0.15, size=2)
    yaw = rng.uniform(0, 2 * np.pi)
    quaternion = np.array([np.cos(yaw / 2), *tilt, np.sin(yaw / 2)])
    shape = cs.Robot(anchors, attach, weight=1.0, center_of_mass=com)
    points = configuration_points(shape, position, rotation_matrix(quaternion))
    lengths = np.linalg.norm(points[1:] - anchors, axis=1)
    return cs.Robot(
        anchors,
        attach,
        weight=float(rng.uniform(5.0, 20.0)),
        center_of_mass=com,
        lengths=lengths,
        name=f"{kind} {n}-cable robot (seed {seed})",
    )


def regular_robot(n: int) -> cs.Robot:
    """Anchors on a regular n-gon of circumradius 4, 4.5 up; attach points on a regular n-gon of
    circumradius 0.6 turned by half a sector; equal lengths."""
    k = np.arange(n)
    angles = 2 * np.pi * k / n
    anchors = np.column_stack([4 * np.cos(angles), 4 * np.sin(angles), np.full(n, 4.5)])
    turned = angles + np.pi / n
    attach = np.column_stack([0.6 * np.cos(turned), 0.6 * np.sin(turned), np.zeros(n)])
    return cs.Robot(anchors, attach, weight=10.0, lengths=np.full(n, 4.2), name=f"regular {n}-gon")


CASES = {
    **{
        f"{kind}-{n}-{seed}": (lambda kind=kind, n=n, seed=seed: special_robot(kind, n, seed))
        for kind in KINDS
        for n in SIZES
        for seed in range(ROBOTS_PER_KIND)
    },
    **{f"regular-{n}": (lambda n=n: regular_robot(n)) for n in REGULAR},
}

_SOLVED: dict[str, tuple[cs.Robot, cs.SolveResult]] = {}


def solved(key: str) -> tuple[cs.Robot, cs.SolveResult]:
    """The robot ``CASES[key]`` and its solve (every real equilibrium), once per session."""
    if key not in _SOLVED:
        robot = CASES[key]()
        _SOLVED[key] = (robot, cs.solve(robot, method="homotopy", all=True, progress=False))
    return _SOLVED[key]


def _points(robot: cs.Robot, eq: cs.Equilibrium) -> np.ndarray:
    return configuration_points(robot, eq.position, rotation_matrix(eq.quaternion))


@pytest.mark.parametrize("key", list(CASES))
def test_no_path_fails_and_the_solve_is_complete(key):
    robot, result = solved(key)
    report = result.report
    assert report["complete"], report
    assert report["start_system"] is not None
    for sub in report["subsets"]:
        assert sub["failed"] == 0, (robot.name, sub)
        assert sub["finite"] + sub["singular"] + sub["at_infinity"] == sub["paths"], sub
        if sub["paths"]:
            assert sub["start"] == "robot", sub


@pytest.mark.parametrize("key", list(CASES))
def test_the_local_solver_finds_nothing_the_solver_missed(key):
    robot, result = solved(key)
    found = compare(robot, result, STARTS, np.random.default_rng(sum(key.encode())))
    assert found.compared > 0
    assert not found.disagreements, "\n".join(found.disagreements)
    assert not found.missed, "\n".join(found.missed)


@pytest.mark.parametrize("key", [k for k in CASES if k.endswith("-4-0") or k == "regular-4"])
def test_the_generic_start_finds_nothing_more_and_each_pose_is_listed_once(key):
    robot, result = solved(key)
    generic = cs.solve(robot, method="homotopy", all=True, prepare=False, progress=False)
    assert generic.report["start_system"] is None
    tol = 1e-6 * length_scale(robot)
    ours = [(_points(robot, eq), eq.family is not None) for eq in result.equilibria]
    for eq in generic.equilibria:
        if eq.family is not None:
            continue
        points = _points(robot, eq)
        # A member of a family keeps G; an isolated pose keeps every point.
        assert any(np.max(np.abs((points - p)[: 1 if fam else None])) <= tol for p, fam in ours), (
            f"{robot.name}: {eq!r} found from the generic start only"
        )
    # One pose, one entry.
    isolated = [p for p, fam in ours if not fam]
    for i, p in enumerate(isolated):
        for q in isolated[i + 1 :]:
            assert np.max(np.abs(p - q)) > tol, f"{robot.name}: a pose listed twice"


#: Regular robots whose preparation (seed 0) still loses a root: docs/reliability.md.
LOST_ROOTS = {4: "the square's 3-cable subsets: 92 roots in two, 91 in the two others"}


@pytest.mark.parametrize(
    "n",
    [
        pytest.param(n, marks=pytest.mark.xfail(strict=True, reason=LOST_ROOTS[n]))
        if n in LOST_ROOTS
        else n
        for n in REGULAR
    ],
)
def test_subsets_that_a_turn_of_a_regular_robot_swaps_have_one_root_count(n):
    # Turning the regular robot by 2 pi / n maps cable k onto cable k + 1 and every taut
    # subset onto another with the same system up to a rotation: a preparation that lost a
    # root in one of them (a seed path that failed, in an orbit no loop reaches) shows here.
    robot, _ = solved(f"regular-{n}")
    start = cs.start_system.cached(robot)
    assert start is not None
    counts: dict[tuple[int, ...], set[int]] = {}
    for sub in start.subsets:
        turns = [tuple(sorted((i + r) % n for i in sub["taut"])) for r in range(n)]
        counts.setdefault(min(turns), set()).add(sub["solutions"])
    assert all(len(found) == 1 for found in counts.values()), counts
