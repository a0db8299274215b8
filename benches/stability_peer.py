"""Batch stability throughput: cablestatics against a straightforward numpy/scipy implementation.

The peer is what a user without cablestatics would write from the paper: per configuration,
least-squares tensions (numpy.linalg.lstsq), eq. 18 for H, eq. 19 for J, an orthonormal null-space
basis (scipy.linalg.null_space) and the eigenvalues of H_r (numpy.linalg.eigvalsh). Both run on the
same random configurations of the Table III robot with all cables taut, and must agree on every
class before any time is reported.

Run: ``python benches/stability_peer.py [--n N] [--repeat R]``.
"""

from __future__ import annotations

import argparse
import platform
import time

import numpy as np
from scipy.linalg import null_space

import cablestatics as cs


def skew(v: np.ndarray) -> np.ndarray:
    return np.array([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])


def peer_class(robot: cs.Robot, position: np.ndarray, quaternion: np.ndarray) -> str:
    rot = cs.Pose(position, quaternion).rotation_matrix
    b = robot.attach - robot.center_of_mass
    r = b @ rot.T
    s = position + r - robot.anchors
    jac = np.hstack([s, np.cross(r, s)])
    g = robot.weight * robot.gravity
    lam = np.linalg.lstsq(jac.T, np.concatenate([g, np.zeros(3)]), rcond=None)[0]
    h = np.zeros((6, 6))
    for li, ri, ai in zip(lam, r, robot.anchors, strict=True):
        rt, ut = skew(ri), skew(position - ai)
        h[:3, :3] += li * np.eye(3)
        h[:3, 3:] += -li * rt
        h[3:, :3] += li * rt
        h[3:, 3:] += li * 0.5 * (rt @ ut + ut @ rt)
    ell = robot.characteristic_length
    scale = np.diag([1, 1, 1, 1 / ell, 1 / ell, 1 / ell])
    hs = scale @ h @ scale
    n = null_space(jac @ scale)
    ev = np.linalg.eigvalsh(n.T @ hs @ n)
    zero = 1e-8 * np.linalg.norm(hs)
    pos, neg = int((ev > zero).sum()), int((ev < -zero).sum())
    k = len(ev)
    if k == 0:
        return "rigid"
    if pos == k:
        return ">"
    if neg == k:
        return "<"
    if neg == 0:
        return ">="
    if pos == 0:
        return "<="
    return "<>"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=200_000, help="configurations for cablestatics")
    ap.add_argument("--peer-n", type=int, default=5_000, help="configurations for the peer")
    ap.add_argument("--repeat", type=int, default=7)
    args = ap.parse_args()
    robot = cs.example("table3")
    rng = np.random.default_rng(0)
    centre = np.array([2.93, 4.08, 6.05])
    positions = centre + rng.uniform(-1, 1, size=(args.n, 3))
    quaternions = rng.normal(size=(args.n, 4))
    taut = np.ones(robot.n_cables, dtype=bool)

    ours = []
    for _ in range(args.repeat):
        t0 = time.perf_counter()
        batch = cs.classify_batch(robot, positions, quaternions, taut)
        ours.append(time.perf_counter() - t0)
    peer = []
    m = args.peer_n
    for _ in range(args.repeat):
        t0 = time.perf_counter()
        classes = [peer_class(robot, positions[k], quaternions[k]) for k in range(m)]
        peer.append(time.perf_counter() - t0)
    mismatch = sum(a != b for a, b in zip(classes, batch.stability[:m], strict=True))
    if mismatch:
        raise SystemExit(f"the peer disagrees on {mismatch} of {m} classes")

    ours_rate = args.n / np.median(ours)
    peer_rate = m / np.median(peer)
    machine = platform.processor() or platform.machine()
    print(f"machine: {machine}, python {platform.python_version()}")
    print(f"classes agree on all {m} configurations compared")
    print(
        f"cablestatics.classify_batch: {ours_rate:,.0f} configurations/s "
        f"(median of {args.repeat}, spread {min(ours):.4f}-{max(ours):.4f} s for {args.n})"
    )
    print(
        f"numpy/scipy peer:            {peer_rate:,.0f} configurations/s "
        f"(median of {args.repeat}, spread {min(peer):.4f}-{max(peer):.4f} s for {m})"
    )
    print(f"ratio: {ours_rate / peer_rate:,.0f}x")


if __name__ == "__main__":
    main()
