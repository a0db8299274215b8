"""Atlas benchmarks: points per second on 1 and 2 workers, Dask's overhead per task, and the
GRAB-style sweep as the peer, in one run.

Rows:

- a positions atlas of ``marionet3`` (3 cables, every orientation at each position) and a
  lengths atlas of Table III, each on 1 and 2 local workers of a cluster started beforehand
  (starting one takes a few seconds more), with the time per point per core;
- the same grids solved in this process without Dask (``solve_region`` on the whole grid),
  whose time against the 1-worker atlas is Dask's overhead;
- the peer on the lengths grid: a GRAB-style sweep, one ``scipy.optimize.fsolve`` per point of
  the 9 equations of statics (3 lengths, 6 of the wrench) in the pose and the 3 tensions,
  warm-started from the previous point, its stability from ``cablestatics.check``. It reports
  the points where its equilibrium is not stable, or is not one of the atlas's stable ones, and
  the points where the atlas has more stable equilibria than the one it follows.

Run: ``python benches/atlas.py [--positions SPEC] [--lengths SPEC] [--repeat R]``.
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np
from distributed import Client, LocalCluster
from scipy.optimize import fsolve
from scipy.spatial.transform import Rotation

import cablestatics as cs
from cablestatics.workspace import length_grid, position_grid
from cablestatics.workspace.points import Spec, solve_region


def timed(fn, repeat: int) -> list[float]:
    out = []
    for _ in range(repeat):
        began = time.perf_counter()
        fn()
        out.append(time.perf_counter() - began)
    return out


def statics(robot: cs.Robot, lengths: np.ndarray):
    """The 9 equations of statics with every cable taut, in (position, rotation vector,
    tensions)."""
    anchors, attach = robot.anchors, robot.attach - robot.center_of_mass
    weight = robot.weight * robot.gravity

    def equations(v: np.ndarray) -> np.ndarray:
        p, phi, t = v[:3], v[3:6], v[6:]
        r = Rotation.from_rotvec(phi).as_matrix()
        arms = attach @ r.T
        s = anchors - (p + arms)
        d = np.linalg.norm(s, axis=1)
        u = s / d[:, None]
        force = (t[:, None] * u).sum(axis=0) + weight
        moment = np.cross(arms, t[:, None] * u).sum(axis=0)
        return np.concatenate([d - lengths, force, moment])

    return equations


def grab_sweep(robot: cs.Robot, grid, atlas) -> dict[str, float]:
    """One fsolve per point, in row order, each from the previous point's solution."""
    shape = grid.shape
    first = cs.solve(robot.with_lengths(grid.lengths_at((0,) * len(shape))), progress=False)
    eq = first.stable()[0]
    x = np.concatenate(
        [
            eq.position,
            Rotation.from_quat([*eq.quaternion[1:], eq.quaternion[0]]).as_rotvec(),
            eq.tensions,
        ]
    )
    counts = {"points": 0, "not_converged": 0, "not_stable": 0, "not_an_atlas_pose": 0}
    counts["misses_a_stable"] = 0
    scale = robot.characteristic_length
    began = time.perf_counter()
    for index in np.ndindex(*shape):
        lengths = grid.lengths_at(index)
        solution, info, ok, _ = fsolve(statics(robot, lengths), x, full_output=True)
        counts["points"] += 1
        if ok != 1 or np.abs(info["fvec"]).max() > 1e-8:
            counts["not_converged"] += 1
            continue
        x = solution
        q = Rotation.from_rotvec(x[3:6]).as_quat()
        pose = cs.Pose(x[:3], [q[3], q[0], q[1], q[2]])
        check = cs.check(robot.with_lengths(lengths), pose)
        if not check.stable:
            counts["not_stable"] += 1
        at = dict(zip(grid.dims, index, strict=True))
        stable = int(atlas["n_stable"][at])
        poses = atlas["stable_position"][at].values[:stable]
        if not any(np.linalg.norm(p - x[:3]) < 1e-6 * scale for p in poses):
            counts["not_an_atlas_pose"] += 1
        if stable > 1:
            counts["misses_a_stable"] += 1
    counts["seconds_per_point"] = (time.perf_counter() - began) / counts["points"]
    return counts


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--positions", default="2:5.5:20,1:4:20,0.2:1.2:5")
    parser.add_argument("--lengths", default="6:9:16,9:11:16,9.5")
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    marionet, table3 = cs.example("marionet3"), cs.example("table3")
    cases = [
        ("positions, marionet3", marionet, {"positions": args.positions}),
        ("lengths, Table III", table3, {"lengths": args.lengths}),
    ]
    print("| atlas | points | workers | median s | ms per point per core | speed-up |")
    print("|---|---|---|---|---|---|")
    atlases = {}
    for label, robot, grid_spec in cases:
        grid = (position_grid if "positions" in grid_spec else length_grid)(
            next(iter(grid_spec.values())), robot
        )
        start = None
        if grid.kind == "lengths":
            prepared = cs.prepare(robot, progress=False)
            start = "/tmp/atlas-bench.start.json"
            prepared.save(start)
        region = tuple(slice(0, s) for s in grid.shape)
        runs: dict[bool, dict[str, np.ndarray]] = {}
        medians: dict[bool, float] = {}
        for warm in (False, True):
            spec = Spec(robot=robot, grid=grid, start_file=start, warm=warm)

            def one_region(spec=spec, warm=warm, region=region, runs=runs):
                runs[warm] = solve_region(spec, region)

            medians[warm] = statistics.median(timed(one_region, args.repeat))
        same = all(
            np.allclose(runs[False][k], runs[True][k], rtol=1e-8, atol=1e-8, equal_nan=True)
            if runs[True][k].dtype.kind == "f"
            else np.array_equal(runs[False][k], runs[True][k])
            for k in runs[True]
            if k != "warm_started"
        )
        warm_points = int((runs[True]["warm_started"] == 1).sum())
        serial = [medians[True]]
        print(
            f"| {label}, no Dask, cold | {grid.size} | 1 | {medians[False]:.3g} | "
            f"{1e3 * medians[False] / grid.size:.3g} | - |"
        )
        print(
            f"| {label}, no Dask, warm ({warm_points} points warm, "
            f"{'the same' if same else 'DIFFERENT'} equilibria) | {grid.size} | 1 | "
            f"{medians[True]:.3g} | {1e3 * medians[True] / grid.size:.3g} | "
            f"{medians[False] / medians[True]:.2f}x |"
        )
        one = None
        for workers in (1, 2):
            with (
                LocalCluster(
                    n_workers=workers, threads_per_worker=1, dashboard_address=None, silence_logs=40
                ) as cluster,
                Client(cluster),
            ):
                address = cluster.scheduler_address

                def run(
                    robot=robot, grid_spec=grid_spec, address=address, label=label, workers=workers
                ):
                    atlases[label] = cs.atlas(
                        robot, scheduler=address, workers=workers, progress=False, **grid_spec
                    )

                times = timed(run, args.repeat)
            median = statistics.median(times)
            one = median if workers == 1 else one
            print(
                f"| {label} | {grid.size} | {workers} | {median:.3g} | "
                f"{1e3 * median * workers / grid.size:.3g} | "
                f"{'-' if workers == 1 else f'{one / median:.2f}x'} |"
            )
        overhead = (one - serial[0]) / serial[0]
        print(f"| {label}: Dask's overhead, 1 worker against no Dask | | | | {overhead:+.0%} | |")
    grid = length_grid(args.lengths, table3)
    peer = grab_sweep(table3, grid, atlases["lengths, Table III"])
    print()
    print("GRAB-style sweep (fsolve warm-started from the previous point) on the lengths grid:")
    for key, value in peer.items():
        print(f"- {key}: {value:.3g}" if isinstance(value, float) else f"- {key}: {value}")


if __name__ == "__main__":
    main()
