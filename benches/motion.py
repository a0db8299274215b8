"""Timings of the inverse problem (3 to 5 taut cables), the fall simulation and tracking.

Usage (from the repository root, after ``pip install .``)::

    python benches/motion.py [--repeat 30]

Prints a Markdown table: for each case the median and the spread (min-max) of ``--repeat``
runs, in milliseconds, after one warm-up run.
"""

from __future__ import annotations

import argparse
import statistics
import time
from collections.abc import Callable
from functools import partial
from pathlib import Path

import cablestatics as cs
from cablestatics.sim.mujoco import perturb

ROOT = Path(__file__).resolve().parent.parent


def _times(fn: Callable[[], object], repeat: int) -> list[float]:
    fn()
    out = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        out.append(1e3 * (time.perf_counter() - t0))
    return out


def _row(name: str, samples: list[float]) -> None:
    median, low, high = statistics.median(samples), min(samples), max(samples)
    print(f"| {name} | {median:.2f} | {low:.2f}-{high:.2f} |")


def _inverse_case(name: str) -> tuple[str, Callable[[], object]]:
    """The inverse problem at the position of the real direct-problem equilibrium of the robot
    with the most taut cables (at most 5), feasible or not."""
    robot = cs.example(name)
    real = cs.solve(robot, all=True, progress=False).equilibria
    eq = max((e for e in real if len(e.taut) <= 5), key=lambda e: len(e.taut))
    taut = list(eq.taut)
    q = eq.quaternion
    fix = [f"e{k}/e0={float(q[k] / q[0])!r}" for k in range(1, len(taut) - 2)] or None
    subset = taut if len(taut) < robot.n_cables else None
    call = partial(cs.inverse, robot, eq.position, fix=fix, taut=subset)
    return f"inverse, {len(taut)} taut cables ({name})", call


def _settle_case(name: str) -> tuple[str, Callable[[], object]]:
    """The fall back to the stable equilibrium after a push of 1e-3 of the robot's size."""
    robot = cs.example(name)
    eq = cs.solve(robot, progress=False).stable()[0]
    push = 1e-3 * robot.characteristic_length
    start = perturb(robot, (eq.position, eq.quaternion), push, 1e-3)
    return f"settle after a push ({name})", partial(cs.settle, robot, start)


def _track_case() -> tuple[str, Callable[[], object]]:
    robot = cs.example("table3")
    path = ROOT / "examples" / "trajectories" / "table3-slack-fold.csv"
    times, lengths = cs.read_trajectory(path, robot)
    start = cs.solve(robot.with_lengths(lengths[0]), progress=False).stable()[0]
    call = partial(cs.track, robot, lengths, times, start=start, progress=False)
    return "track table3-slack-fold (3 events, one fall)", call


def main() -> None:
    parser = argparse.ArgumentParser(description="Timings of inverse, settle and track.")
    parser.add_argument("--repeat", type=int, default=30)
    args = parser.parse_args()
    cases = [_inverse_case(n) for n in ("table3", "table4", "suspended5")]
    cases += [_settle_case(n) for n in ("table3", "table4")]
    cases.append(_track_case())
    print("| case | median ms | spread ms |")
    print("|---|---|---|")
    for name, call in cases:
        _row(name, _times(call, args.repeat))


if __name__ == "__main__":
    main()
