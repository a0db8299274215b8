"""First timings of the complete direct problem per robot class (every taut subset).

Solves, on the given number of threads, the paper's Table III (3 cables) and Table IV (4 cables)
robots, seeded random 5- and 6-cable suspended robots (generic ones, and ones whose platform is
nearly a scaled copy of the base), and the CoGiRo-like 8-cable robot of the gallery, and prints
for each the median wall time, the paths tracked, the microseconds per path, and the path counts
(failed, singular, at infinity) of the last run.

Run: ``python benches/dgp_classes.py [--threads N] [--repeat R] [--skip-8]``.
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np

import cablestatics as cs


def random_robot(n: int, seed: int) -> cs.Robot:
    """A suspended robot: anchors on a 4 m circle 3 m up, a 0.5 m platform, lengths of a pose.

    The platform's attach points sit at the anchors' angles turned by 0.4 rad, so the platform is
    nearly a scaled, turned copy of the base: a common layout, and a special one (some solutions
    of its subsets lie at infinity). :func:`generic_robot` has no such structure.
    """
    rng = np.random.default_rng(seed)
    angles = np.sort(rng.uniform(0, 2 * np.pi, n))
    anchors = np.c_[4 * np.cos(angles), 4 * np.sin(angles), 3 + 0.3 * rng.standard_normal(n)]
    tilt = 0.1 * rng.standard_normal(n)
    attach = np.c_[0.5 * np.cos(angles + 0.4), 0.5 * np.sin(angles + 0.4), tilt]
    g = np.array([0.3, -0.2, 0.5])
    lengths = np.linalg.norm(g + attach - anchors, axis=1) * (1 + 0.02 * rng.uniform(size=n))
    return cs.Robot(
        anchors=anchors, attach=attach, weight=100.0, gravity=[0, 0, -1], lengths=lengths
    )


def generic_robot(n: int, seed: int) -> cs.Robot:
    """A suspended robot with no structure: anchors spread over a 10 m x 10 m ceiling, attach
    points in a 2 m box around G, lengths of a random pose about 6 m below."""
    rng = np.random.default_rng(1000 + seed)
    anchors = np.c_[rng.uniform(-5, 5, (n, 2)), rng.uniform(-0.5, 0.5, n)]
    attach = rng.uniform(-1, 1, (n, 3))
    g = np.array([*rng.uniform(-1, 1, 2), -6 + rng.uniform(-1, 1)])
    lengths = np.linalg.norm(g + attach - anchors, axis=1)
    return cs.Robot(
        anchors=anchors, attach=attach, weight=100.0, gravity=[0, 0, -1], lengths=lengths
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--threads", type=int, default=1)
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--skip-8", action="store_true", help="Leave out the 8-cable robot.")
    args = parser.parse_args()
    robots = [
        ("3 cables, Table III", cs.example("table3")),
        ("4 cables, Table IV", cs.example("table4")),
        ("5 cables, generic random (seed 5)", generic_robot(5, 5)),
        ("6 cables, generic random (seed 6)", generic_robot(6, 6)),
        ("5 cables, similar platform (seed 5)", random_robot(5, 5)),
        ("6 cables, similar platform (seed 6)", random_robot(6, 6)),
    ]
    if not args.skip_8:
        robots.append(("8 cables, CoGiRo-like", cs.example("cogiro8")))
    print(f"threads {args.threads}, median of {args.repeat}")
    print("| robot | median s | paths | us/path | failed | singular | at infinity | feasible |")
    print("|---|---|---|---|---|---|---|---|")
    for label, robot in robots:
        times = []
        for _ in range(args.repeat):
            start = time.perf_counter()
            res = cs.solve(robot, method="homotopy", threads=args.threads, progress=False)
            times.append(time.perf_counter() - start)
        subsets = res.report["subsets"]
        keys = ("paths", "failed", "singular", "at_infinity")
        count = {k: sum(s[k] for s in subsets) for k in keys}
        median = statistics.median(times)
        print(
            f"| {label} | {median:.3g} | {count['paths']} | {1e6 * median / count['paths']:.0f} |"
            f" {count['failed']} | {count['singular']} | {count['at_infinity']} |"
            f" {len(res.feasible())} |"
        )


if __name__ == "__main__":
    main()
