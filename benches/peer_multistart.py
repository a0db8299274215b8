"""Direct problem of any robot: cablestatics against multistart local solving.

The peer is what users of local-optimisation tools (CASPR, cdpyr, ...) do when they want more than
the one equilibrium a guess leads to: for every taut subset S of 2 to min(n, 6) cables (single
cables are analytic and skipped), ``scipy.optimize.least_squares`` (Levenberg-Marquardt, analytic
Jacobian) solves the statics of S from K random starts, and the distinct converged real solutions
are kept. The equations are those of docs/design.md, "Equations", written here again in the
package's conventions (``r_i = R b_i`` with ``b_i`` relative to G, ``s_i = x + r_i - a_i``,
``lambda_i = tau_i / rho_i``, ``g = Q * gravity``):

- taut cable ``i`` of S: ``s_i . s_i = rho_i^2``;
- force: ``sum_i lambda_i s_i = g``;
- moment about G: ``sum_i lambda_i r_i x s_i = 0``.

The unknowns are G (3), a rotation vector ``v`` with ``R = exp([v]x) R0`` about the random start
orientation ``R0`` (3) and the multipliers of S: as many unknowns as equations. The robot is moved
to its anchors' centroid and scaled to unit length and unit weight first. Each converged point is
polished by a few Gauss-Newton steps on the rotations' tangent space and kept if its residual is
below a tiny residual; that polishing is part of the timed work. The solver is the one of the
completeness tests, imported from ``tests/local_search.py``.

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
from pathlib import Path

import numpy as np

import cablestatics as cs

# The local solver and the comparison rules are those of the completeness tests.
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
from local_search import (
    LocalSolution,
    configuration_points,
    known_equilibria,
    length_scale,
    local_equilibria,
    matches,
    one_per_family,
    pushing_alone,
    rotation_matrix,
)

#: Two configurations are the same if their points agree to this, relative to the robot's size.
REL_TOL = 1e-6
#: The robots this benchmark knows.
ROBOTS = ("table3", "table4", "random5")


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
    known = known_equilibria(robot, result)
    every = [sol for sols in found.values() for sol in sols]
    per_subset: dict[str, dict[str, int]] = {}
    total = reached = 0
    for k in known:
        if k.family or len(k.taut) < 2:
            continue
        hit = any(matches(sol, k, tol) for sol in every)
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
        for sol in one_per_family(sols, tol):
            compared += 1
            if any(matches(sol, k, tol) for k in known):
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
