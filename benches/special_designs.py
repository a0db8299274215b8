"""Special designs against generic ones: the generic start solutions against the robot's own.

For each robot (the gallery's special designs, regular polygons at equal lengths, the paper's
robots, generic robots of the same sizes, a platform nearly similar to its base, a regular
9-cable robot with ``--nine``), in one run:

- ``generic``: the solve from the generic start solutions (``prepare=False``), median wall time
  and the failed paths of the last run;
- ``prepare``: the preparation of the robot's own start system (median, not cached) and its
  paths;
- ``own``: the solve from it, median wall time and failed paths;
- the ratio generic / own.

The equilibria of the two solves are compared: the number of real equilibria, and whether every
one of the generic solve is among the robot-start solve's.

Run: ``python benches/special_designs.py [--threads N] [--repeat R] [--nine] [--skip-8]``.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from functools import partial
from pathlib import Path

import numpy as np

import cablestatics as cs

sys.path.insert(0, str(Path(__file__).parent))
from dgp_classes import generic_robot, random_robot


def regular_robot(n: int) -> cs.Robot:
    """Anchors on a regular n-gon of radius 4, 4.5 up; a turned regular platform of radius 0.6;
    equal lengths (a symmetric design at a symmetric point of its length space)."""
    angles = 2 * np.pi * np.arange(n) / n
    anchors = np.c_[4 * np.cos(angles), 4 * np.sin(angles), np.full(n, 4.5)]
    turned = angles + np.pi / n
    attach = np.c_[0.6 * np.cos(turned), 0.6 * np.sin(turned), np.zeros(n)]
    return cs.Robot(anchors, attach, weight=10.0, lengths=np.full(n, 4.2), name=f"regular{n}")


def timed(f, repeat: int):
    times, out = [], None
    for _ in range(repeat):
        t = time.perf_counter()
        out = f()
        times.append(time.perf_counter() - t)
    return statistics.median(times), out


def failed(result: cs.SolveResult) -> int:
    return sum(s["failed"] for s in result.report["subsets"])


def same(robot: cs.Robot, a: cs.SolveResult, b: cs.SolveResult) -> bool:
    """Whether every isolated equilibrium of ``a`` is one of ``b`` (G within 1e-6 of the size)."""
    size = float(np.ptp(robot.anchors, axis=0).max())
    return all(
        any(np.linalg.norm(e.position - f.position) <= 1e-6 * size for f in b.equilibria)
        for e in a.equilibria
        if e.family is None
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--threads", type=int, default=0)
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--nine", action="store_true", help="Add the regular 9-cable robot.")
    parser.add_argument("--skip-8", action="store_true", help="Leave out the 8-cable robots.")
    args = parser.parse_args()
    robots = [
        ("pulley3", cs.example("pulley3")),
        ("eyelet4", cs.example("eyelet4")),
        ("robocrane6", cs.example("robocrane6")),
        ("regular4", regular_robot(4)),
        ("regular6", regular_robot(6)),
        ("table3", cs.example("table3")),
        ("table4", cs.example("table4")),
        ("generic3", generic_robot(3, 0)),
        ("generic4", generic_robot(4, 0)),
        ("generic6", generic_robot(6, 0)),
        ("similar5", random_robot(5, 5)),
    ]
    if not args.skip_8:
        robots.append(("cogiro8", cs.example("cogiro8")))
    if args.nine:
        robots.append(("regular9", regular_robot(9)))
    header = (
        f"{'robot':<11}{'n':>3}{'generic s':>11}{'fail':>6}{'prepare s':>11}{'paths':>7}"
        f"{'own s':>9}{'fail':>6}{'gen/own':>9}{'eq':>6}{'same':>6}"
    )
    print(f"threads {args.threads or 'all'}, medians of {args.repeat}")
    print(header)
    for name, robot in robots:
        opts = {"all": True, "threads": args.threads, "progress": False}
        t_gen, gen = timed(partial(cs.solve, robot, prepare=False, **opts), args.repeat)
        t_prep, start = timed(
            partial(cs.prepare, robot, threads=args.threads, progress=False, cache=False),
            1 if robot.n_cables >= 8 else args.repeat,
        )
        t_own, own = timed(partial(cs.solve, robot, start_system=start, **opts), args.repeat)
        print(
            f"{name:<11}{robot.n_cables:>3}{t_gen:>11.3f}{failed(gen):>6}{t_prep:>11.2f}"
            f"{start.paths:>7}{t_own:>9.3f}{failed(own):>6}{t_gen / t_own:>9.1f}"
            f"{len(own.equilibria):>6}{'yes' if same(robot, gen, own) else 'NO':>6}",
            flush=True,
        )


if __name__ == "__main__":
    main()
