"""Direct problem of the 2-2 robot: the closed form against multistart local solving.

The peer is what users of local-optimisation tools do: scipy ``least_squares`` on the eight
spatial equations of two taut cables (two lengths, three force and three moment components; the
unknowns are the position, a rotation vector and the two multipliers) from K random starts. Both run
on the paper's Fig. 4 robot in the same process. The report gives the median times and the fraction
of the closed form's real equilibria (both cables taut, 12 for Fig. 4) that the multistart search
found.

Run: ``python benches/twocable_peer.py [--starts K] [--repeat R]``.
"""

from __future__ import annotations

import argparse
import time

import numpy as np
from scipy.optimize import least_squares
from scipy.spatial.transform import Rotation

import cablestatics as cs


def residuals(u: np.ndarray, robot: cs.Robot) -> np.ndarray:
    b = robot.attach - robot.center_of_mass
    r = Rotation.from_rotvec(u[3:6]).apply(b)
    s = u[:3] + r - robot.anchors
    lam = u[6:, None]
    out = np.empty(8)
    out[:2] = (np.einsum("ij,ij->i", s, s) - robot.lengths**2) / robot.lengths**2
    out[2:5] = ((lam * s).sum(axis=0) - robot.weight * robot.gravity) / robot.weight
    out[5:] = (lam * np.cross(r, s)).sum(axis=0) / robot.weight
    return out


def multistart(robot: cs.Robot, starts: int, rng: np.random.Generator) -> list[np.ndarray]:
    centre = robot.anchors.mean(axis=0)
    span = float(np.max(robot.lengths))
    found = []
    for _ in range(starts):
        guess = np.concatenate(
            [
                centre + rng.uniform(-1.5, 1.5, size=3) * span,
                Rotation.random(random_state=rng).as_rotvec(),
                rng.normal(size=2) * robot.weight / span,
            ]
        )
        sol = least_squares(residuals, guess, args=(robot,), method="lm", xtol=1e-15, ftol=1e-15)
        if np.max(np.abs(sol.fun)) < 1e-10:
            found.append(sol.x)
    return found


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--starts", type=int, default=300)
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args()
    robot = cs.example("fig4")
    closed, peer, found = [], [], []
    for k in range(args.repeat):
        t0 = time.perf_counter()
        result = cs.solve(robot, all=True)
        closed.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        found = multistart(robot, args.starts, np.random.default_rng(k))
        peer.append(time.perf_counter() - t0)
        both = [eq for eq in result if eq.taut == [0, 1]]
        hit = sum(any(np.allclose(u[:3], eq.position, atol=1e-6) for u in found) for eq in both)
        print(f"run {k}: multistart reached {hit} of the {len(both)} two-cable equilibria")
    c, p = float(np.median(closed)), float(np.median(peer))
    print(f"closed form (cs.solve, all=True): median {c * 1e3:.3f} ms")
    print(f"multistart, {args.starts} starts:    median {p * 1e3:.1f} ms")
    print(f"ratio: {p / c:,.0f}x")


if __name__ == "__main__":
    main()
