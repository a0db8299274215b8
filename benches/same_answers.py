"""Whether two builds find the same equilibria: record every real equilibrium of a set of robots,
then match two records one to one.

A change to the tracker (its step control, its predictor) changes every path, so its proof is
that the answers do not change: the same real equilibria (``all=True``), matched by taut set,
position and quaternion, the same feasible and stable ones, and no more failed or singular
paths. Run the record step with each build, then compare::

    python benches/same_answers.py record before.json      # with the build before the change
    python benches/same_answers.py record after.json       # with the build after it
    python benches/same_answers.py compare before.json after.json

The robots are the built-in examples and the seeded random 5- and 6-cable robots of
``benches/dgp_classes.py``, each solved from the stored generic start systems
(``prepare=False``, every path a generic one) and, for the examples, from the robot's own start
system as well (the default). ``--skip-8`` leaves out the 8-cable robot, whose generic solve
tracks 33,488 paths.
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np
from dgp_classes import generic_robot, random_robot

import cablestatics as cs

#: Positions (m) and unit quaternions of one equilibrium in two records agree to these.
POSITION_TOL = 1e-5
QUATERNION_TOL = 1e-6


def robots(skip_8: bool) -> list[tuple[str, cs.Robot, bool]]:
    """The robots, each with whether to solve it from its own start system as well."""
    out = [
        (name, cs.example(name), True)
        for name in cs.examples()
        if not (skip_8 and name == "cogiro8")
    ]
    for n in (5, 6):
        out.append((f"generic{n}", generic_robot(n, n), False))
        out.append((f"similar{n}", random_robot(n, n), False))
    return out


def record(path: str, skip_8: bool) -> None:
    """Solve every robot and write its real equilibria and path counts to ``path``."""
    runs = {}
    for name, robot, own in robots(skip_8):
        for prepare in (False, True) if own else (False,):
            t0 = time.perf_counter()
            result = cs.solve(robot, all=True, prepare=prepare)
            seconds = time.perf_counter() - t0
            counts = {
                k: sum(s[k] for s in result.report.get("subsets", []))
                for k in ("paths", "singular", "at_infinity", "failed", "untracked")
            }
            key = f"{name} ({'own start' if prepare else 'generic start'})"
            runs[key] = {
                "seconds": seconds,
                "counts": counts,
                "equilibria": [
                    {
                        "taut": list(e.taut),
                        "position": list(map(float, e.position)),
                        "quaternion": list(map(float, e.quaternion)),
                        "feasible": bool(e.feasible),
                        "stable": bool(e.stable),
                    }
                    for e in result.equilibria
                ],
            }
            print(f"{key:<36} {len(result.equilibria):>5} real  {seconds:7.2f} s  {counts}")
    Path(path).write_text(json.dumps(runs))


def same(a: dict, b: dict) -> bool:
    """Whether two recorded equilibria are one: the same taut set, feasibility and stability,
    position and orientation (a quaternion and its negative are one)."""
    if any(a[k] != b[k] for k in ("taut", "feasible", "stable")):
        return False
    qa, qb = np.array(a["quaternion"]), np.array(b["quaternion"])
    dq = min(np.abs(qa - qb).max(), np.abs(qa + qb).max())
    dx = np.abs(np.subtract(a["position"], b["position"])).max()
    return dx <= POSITION_TOL and dq <= QUATERNION_TOL


def matched(before: list[dict], after: list[dict]) -> int:
    """How many equilibria of ``before`` pair off one to one with equilibria of ``after``."""
    unmatched = list(after)
    for e in before:
        hit = next((f for f in unmatched if same(e, f)), None)
        if hit is not None:
            unmatched.remove(hit)
    return len(after) - len(unmatched)


def compare(before_path: str, after_path: str) -> int:
    """Print the matching of two records; exit status 1 if an equilibrium differs."""
    before = json.loads(Path(before_path).read_text())
    after = json.loads(Path(after_path).read_text())
    bad = 0
    print(
        "| robot | real equilibria | matched | feasible | stable | failed paths | singular "
        "| at infinity | seconds |"
    )
    print("|---|---|---|---|---|---|---|---|---|")
    for key in before:
        if key not in after:
            print(f"| {key} | missing in {after_path} |")
            bad += 1
            continue
        b, a = before[key], after[key]
        eb, ea = b["equilibria"], a["equilibria"]
        pairs = matched(eb, ea)
        bad += pairs != len(eb) or pairs != len(ea)
        flags = [
            f"{sum(e[f] for e in eb)} / {sum(e[f] for e in ea)}" for f in ("feasible", "stable")
        ]
        counts = [
            f"{b['counts'][c]} / {a['counts'][c]}" for c in ("failed", "singular", "at_infinity")
        ]
        print(
            f"| {key} | {len(eb)} / {len(ea)} | {pairs} | {' | '.join(flags + counts)} | "
            f"{b['seconds']:.2f} / {a['seconds']:.2f} |"
        )
    print("every equilibrium matched" if not bad else f"{bad} robots differ")
    return 1 if bad else 0


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True)
    rec = sub.add_parser("record", help="solve every robot and write a record")
    rec.add_argument("output")
    rec.add_argument("--skip-8", action="store_true", help="leave out the 8-cable robot")
    cmp = sub.add_parser("compare", help="match two records one to one")
    cmp.add_argument("before")
    cmp.add_argument("after")
    args = parser.parse_args()
    if args.command == "record":
        record(args.output, args.skip_8)
        return 0
    return compare(args.before, args.after)


if __name__ == "__main__":
    raise SystemExit(main())
