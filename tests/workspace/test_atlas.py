"""Atlases on a real local Dask cluster and a real Zarr store: each point equals the solver's
answer at it, an interrupted atlas resumes without recomputing finished chunks, and one that
loses a worker mid-run completes with the same answer."""

from __future__ import annotations

import os
import signal

import numpy as np
import pytest

import cablestatics as cs

xr = pytest.importorskip("xarray")
distributed = pytest.importorskip("distributed")
zarr = pytest.importorskip("zarr")

from cablestatics.workspace import atlas, length_grid  # noqa: E402
from cablestatics.workspace.points import Spec, solve_region  # noqa: E402
from cablestatics.workspace.store import DONE  # noqa: E402

MARIONET = cs.example("marionet3")
POSITIONS = "3:4.6:3,1.5:3:3,0.3:0.6:2"
TABLE3 = cs.example("table3")
LENGTHS = "7:8:3,9.5:10.5:3,9.5"


@pytest.fixture(scope="module")
def positions_atlas():
    return atlas(MARIONET, positions=POSITIONS, chunk_points=4, workers=2, progress=False)


def test_a_positions_atlas_is_the_inverse_problem_at_every_point(positions_atlas):
    ds = positions_atlas
    assert ds["n_solutions"].dims == ("x", "y", "z")
    assert ds["x"].attrs["units"] == "m" and ds["stable_tensions"].attrs["units"] == "N"
    assert int(ds[DONE].min()) == 1
    # Every point of a task but its first starts warm from the one before.
    assert int((ds["warm_started"] == 1).sum()) == ds["n_solutions"].size - ds[DONE].size
    for ix, x in enumerate(ds["x"].values):
        for iy, y in enumerate(ds["y"].values):
            for iz, z in enumerate(ds["z"].values):
                res = cs.inverse(MARIONET, [x, y, z])
                at = {"x": ix, "y": iy, "z": iz}
                assert int(ds["n_solutions"][at]) == len(res)
                assert int(ds["n_feasible"][at]) == len(res.feasible())
                assert int(ds["n_stable"][at]) == len(res.stable())
                for k, eq in enumerate(res.stable()[:4]):
                    lengths = ds["stable_lengths"][at].values[k]
                    np.testing.assert_allclose(lengths, eq.cable_lengths, rtol=1e-12)
                    np.testing.assert_allclose(
                        ds["stable_quaternion"][at].values[k], eq.quaternion, atol=1e-12
                    )
                assert np.isnan(ds["stable_lengths"][at].values[len(res.stable()) :]).all()


def test_a_lengths_atlas_is_the_direct_problem_at_every_point():
    ds = atlas(TABLE3, lengths=LENGTHS, chunk_points=3, workers=2, progress=False)
    assert ds["n_solutions"].dims == ("length_1", "length_2")
    assert ds["length_1"].attrs["units"] == "m"
    assert int((ds["warm_started"] == 1).sum()) == ds["n_solutions"].size - ds[DONE].size
    for i, a in enumerate(ds["length_1"].values):
        for j, b in enumerate(ds["length_2"].values):
            found = cs.solve(TABLE3.with_lengths([a, b, 9.5]), all=True, progress=False)
            at = {"length_1": i, "length_2": j}
            assert int(ds["n_solutions"][at]) == len(found)
            assert int(ds["n_stable"][at]) == len(found.stable())
            for k, eq in enumerate(found.stable()[:4]):
                np.testing.assert_allclose(
                    ds["stable_position"][at].values[k], eq.position, atol=1e-9
                )


def test_resume_computes_only_the_chunks_not_marked_done(tmp_path):
    store = tmp_path / "ws.zarr"
    full = atlas(MARIONET, positions=POSITIONS, store=store, chunk_points=4, progress=False).load()
    group = zarr.open_group(str(store), mode="r+")
    flags = group[DONE]
    # A finished chunk keeps a sentinel (it is not recomputed); two unfinished chunks are wiped.
    flags[0, 0, 0] = 1
    group["n_solutions"][0, 0:2, 0:2] = 99
    flags[1, 0, 0] = 0
    group["n_solutions"][1, 0:2, 0:2] = -1
    flags[2, 1, 0] = 0
    group["n_stable"][2, 2:3, 0:2] = -1
    resumed = atlas(
        MARIONET, positions=POSITIONS, store=store, resume=True, chunk_points=4, progress=False
    ).load()
    assert (resumed["n_solutions"].values[0, 0:2, 0:2] == 99).all()
    np.testing.assert_array_equal(resumed["n_solutions"].values[1:], full["n_solutions"].values[1:])
    np.testing.assert_array_equal(resumed["n_stable"].values, full["n_stable"].values)
    assert int(resumed[DONE].min()) == 1


def test_a_store_is_not_overwritten_nor_resumed_with_another_grid(tmp_path):
    store = tmp_path / "ws.zarr"
    atlas(MARIONET, positions="3.8,2.3,0.3:0.6:2", store=store, progress=False)
    with pytest.raises(cs.InputError, match="exists; give --resume"):
        atlas(MARIONET, positions="3.8,2.3,0.3:0.6:2", store=store, progress=False)
    with pytest.raises(cs.InputError, match="holds another atlas"):
        atlas(MARIONET, positions="3.8,2.3,0.3:0.6:3", store=store, resume=True, progress=False)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"positions": "0:1:2,0:1,0"}, "positions y: expected A:B:N"),
        ({"positions": "0:1:2,0:1:2"}, "expected three specs"),
        ({"lengths": "1,2,3"}, "no cable varies"),
        ({"lengths": "1:2:2,0:1:2,3"}, "must be > 0"),
        ({"positions": "0,0,1", "lengths": "1:2:2,1,1"}, "exactly one of positions and lengths"),
        ({"positions": "0,0,1", "workers": 0}, "workers must be"),
    ],
)
def test_bad_grids_and_options_raise_input_errors(kwargs, message):
    with pytest.raises(cs.InputError, match=message):
        atlas(MARIONET, progress=False, **kwargs)


def test_an_atlas_that_loses_a_worker_completes_with_the_same_answer(tmp_path):
    """A worker process is killed once the first chunk is in; the scheduler runs its tasks
    elsewhere (its nanny restarts it) and the store equals one computed without Dask."""
    grid = length_grid("7:8:4,9.5:10.5:4,9.5", TABLE3)
    expected = solve_region(Spec(robot=TABLE3, grid=grid), tuple(slice(0, s) for s in grid.shape))
    with (
        distributed.LocalCluster(
            n_workers=2, threads_per_worker=1, dashboard_address=None, silence_logs=40
        ) as cluster,
        distributed.Client(cluster) as client,
    ):
        pids = list(client.run(os.getpid).values())
        killed = []

        def kill_one(done: int, total: int) -> None:
            if not killed:
                os.kill(pids[0], signal.SIGKILL)
                killed.append(done)

        ds = atlas(
            TABLE3,
            lengths=grid,
            store=tmp_path / "ws.zarr",
            chunk_points=1,
            scheduler=cluster.scheduler_address,
            prepare=False,
            progress=kill_one,
        ).load()
    assert killed and killed[0] < grid.size
    assert int(ds[DONE].min()) == 1
    for name in ("n_solutions", "n_feasible", "n_stable", "n_failed"):
        np.testing.assert_array_equal(ds[name].values, expected[name])
    np.testing.assert_allclose(ds["stable_position"].values, expected["stable_position"], atol=1e-9)


def test_the_command_line_writes_a_store_that_xarray_opens(tmp_path, runner):
    store = tmp_path / "ws.zarr"
    code, out, err = runner(
        ["atlas", "marionet3", "--positions", "3.8,2.3,0.3:0.6:2", "-o", str(store), "--json"]
    )
    assert code == 0, err
    import json

    summary = json.loads(out)
    assert summary["points"] == 2 and summary["chunks_done"] == summary["chunks"]
    ds = xr.open_zarr(store, consolidated=False)
    assert {"n_solutions", "n_feasible", "n_stable"} <= set(ds.data_vars)
    assert int(ds["n_stable"].sum()) == summary["points_with_stable"] * 1
    code, out, err = runner(["atlas", "marionet3", "--positions", "3.8,2.3,0.3", "-o", str(store)])
    assert code == 2 and err.startswith("error: ") and "--resume" in err


def test_ctrl_c_leaves_a_store_that_resumes_to_the_whole_atlas(tmp_path):
    """SIGINT to `cablestatics atlas` once the first chunk is flagged: exit 130 with one line,
    every flagged chunk complete, and --resume finishes the atlas with the answer of a solve
    without Dask."""
    import subprocess
    import sys
    import time

    store = tmp_path / "ws.zarr"
    spec = "6:9:12,9:11:12,9.5"
    args = [sys.executable, "-m", "cablestatics", "atlas", "table3", "--lengths", spec]
    args += ["-o", str(store), "--chunk-points", "1"]
    proc = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 120
    flagged = 0
    while time.monotonic() < deadline and proc.poll() is None:
        try:
            flagged = int(np.asarray(zarr.open_group(str(store), mode="r")[DONE][...]).sum())
        except Exception:  # the store is not created yet
            flagged = 0
        if flagged:
            break
        time.sleep(0.05)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 130, err
    assert err.strip().splitlines() == ["error: interrupted"], err
    grid = length_grid(spec, TABLE3)
    expected = solve_region(
        Spec(robot=TABLE3, grid=grid, start_file=str(store) + ".start.json"),
        tuple(slice(0, s) for s in grid.shape),
    )
    partial = xr.open_zarr(store, consolidated=False).load()
    flags = partial[DONE].values
    assert 0 < flags.sum() < flags.size
    for index in np.argwhere(flags == 1):
        at = dict(zip(("length_1", "length_2"), index, strict=True))
        assert int(partial["n_solutions"][at]) == expected["n_solutions"][tuple(index)]
    resumed = atlas(TABLE3, lengths=spec, store=store, resume=True, chunk_points=1, progress=False)
    for name in ("n_solutions", "n_feasible", "n_stable"):
        np.testing.assert_array_equal(resumed[name].values, expected[name])


def test_unique_says_whether_the_lengths_of_a_stable_solution_have_other_stable_poses():
    """--unique, point by point: a stable solution is unique exactly when the direct problem
    at its lengths, solved here, has one stable equilibrium."""
    ds = atlas(TABLE3, positions="1:3:3,3:5:2,5.5", unique=True, progress=False)
    seen = set()
    for ix in range(ds.sizes["x"]):
        for iy in range(ds.sizes["y"]):
            at = {"x": ix, "y": iy, "z": 0}
            for k in range(int(ds["n_stable"][at])):
                lengths = ds["stable_lengths"][at].values[k]
                alone = len(cs.solve(TABLE3.with_lengths(lengths), progress=False).stable()) == 1
                assert int(ds["stable_unique"][at].values[k]) == int(alone)
                seen.add(alone)
            assert (ds["stable_unique"][at].values[int(ds["n_stable"][at]) :] == -1).all()
    assert seen == {True, False}  # the grid has both kinds


def test_five_random_points_agree_with_the_inverse_command(positions_atlas, runner):
    import json

    ds = positions_atlas
    rng = np.random.default_rng(21)
    for _ in range(5):
        at = {d: int(rng.integers(ds.sizes[d])) for d in ("x", "y", "z")}
        position = ",".join(repr(float(ds[d][at[d]])) for d in ("x", "y", "z"))
        code, out, err = runner(["inverse", "marionet3", "--position", position, "--json"])
        assert code == 0, err
        solutions = json.loads(out)["solutions"]
        stable = [s for s in solutions if s["stable"]]
        assert int(ds["n_solutions"][at]) == len(solutions)
        assert int(ds["n_stable"][at]) == len(stable)
        for k, s in enumerate(stable):
            np.testing.assert_allclose(ds["stable_lengths"][at].values[k], s["cable_lengths"])
