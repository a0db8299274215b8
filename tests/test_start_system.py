"""The robot's own start system from Python and the command line: the cache (where it lives,
what invalidates it, two writers at once), explicit files, ``--no-prepare``, and the report.

The root counts themselves, the text form and the agreement with the generic start solutions
are tested in ``crates/cablestatics-core/tests/start_system.rs``; the designs that need them in
``test_special_designs.py`` and ``test_gallery.py``.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from clirun import REPO

import cablestatics as cs
from cablestatics.cli import prepare as cli_prepare
from cablestatics.start_system import VERSION, cache_dir, cached


@pytest.fixture
def cache(tmp_path, monkeypatch) -> Path:
    """A fresh, empty cache for one test."""
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    return cache_dir()


def _robot() -> cs.Robot:
    return cs.example("pulley3")


def _positions(result: cs.SolveResult) -> np.ndarray:
    return np.array([eq.position for eq in result.equilibria])


def test_the_cache_lives_under_xdg_cache_home_or_the_home_cache(tmp_path, monkeypatch):
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    assert cache_dir() == tmp_path / "cablestatics" / "start-systems"
    monkeypatch.setenv("XDG_CACHE_HOME", "")
    assert cache_dir() == Path.home() / ".cache" / "cablestatics" / "start-systems"


def test_the_first_solve_prepares_and_caches_and_the_next_one_reads_the_cache(cache):
    robot = _robot()
    first = cs.solve(robot, all=True, progress=False)
    used = first.report["start_system"]
    assert used["source"] == "prepared" and used["version"] == VERSION
    files = list(cache.iterdir())
    assert [f.name for f in files] == [f"{used['key']}-v{VERSION}.txt"]
    again = cs.solve(robot.with_lengths([4.6, 5.1, 4.9]), all=True, progress=False)
    assert again.report["start_system"] == {**used, "source": "cache"}
    subsets = [s for s in first.report["subsets"] if s["start"] is not None]
    assert subsets and all(s["start"] == "robot" for s in subsets)
    assert sum(s["paths"] for s in subsets) == used["paths"]


def test_no_prepare_tracks_the_generic_start_solutions_and_finds_the_same(cache):
    robot = _robot()
    own = cs.solve(robot, all=True, progress=False)
    generic = cs.solve(robot, all=True, prepare=False, progress=False)
    assert generic.report["start_system"] is None
    assert {s["start"] for s in generic.report["subsets"]} == {"generic", None}
    np.testing.assert_allclose(
        np.sort(_positions(own), axis=0), np.sort(_positions(generic), axis=0), atol=1e-9
    )


def test_another_geometry_is_another_entry_and_a_damaged_entry_is_prepared_again(cache):
    robot = _robot()
    start = cs.prepare(robot)
    moved = cs.Robot(
        robot.anchors + np.array([[0, 0, 0], [0, 0, 0], [0, 0, 1e-12]]),
        robot.attach,
        robot.weight,
        lengths=robot.lengths,
    )
    assert not start.matches(moved) and cached(moved) is None
    path = cache / f"{start.key}-v{VERSION}.txt"
    path.write_text(path.read_text()[:500])
    assert cached(robot) is None
    result = cs.solve(robot, progress=False)
    assert result.report["start_system"]["source"] == "prepared"
    assert cached(robot) is not None  # written again, whole


def test_a_start_system_for_another_geometry_is_refused():
    start = cs.prepare(_robot(), cache=False)
    with pytest.raises(cs.InputError, match="another geometry"):
        cs.solve(cs.example("eyelet4"), start_system=start)


def test_two_processes_preparing_one_robot_at_once_leave_one_whole_file(tmp_path):
    env = dict(os.environ, XDG_CACHE_HOME=str(tmp_path))
    command = [sys.executable, "-m", "cablestatics", "prepare", "eyelet4", "--json"]
    procs = [
        subprocess.Popen(command, cwd=REPO, env=env, stdout=subprocess.PIPE, text=True)
        for _ in range(2)
    ]
    outputs = [json.loads(p.communicate(timeout=300)[0]) for p in procs]
    assert [p.returncode for p in procs] == [0, 0]
    assert outputs[0]["key"] == outputs[1]["key"]
    folder = tmp_path / "cablestatics" / "start-systems"
    assert [f.name for f in folder.iterdir()] == [f"{outputs[0]['key']}-v{VERSION}.txt"]
    loaded = cs.load_start_system(next(folder.iterdir()))
    assert loaded.paths == outputs[0]["paths"] == outputs[1]["paths"]


# --- the command line ---------------------------------------------------------------------------


def test_prepare_writes_a_file_that_solve_uses(run, tmp_path, cache):
    target = tmp_path / "pulley3.start"
    code, out, err = run(["prepare", "pulley3", "-o", str(target), "--json"])
    assert code == 0, err
    summary = json.loads(out)
    assert summary["written"] == str(target) and target.is_file()
    assert summary["paths"] == sum(s["solutions"] for s in summary["subsets"])
    assert not cache.exists() or not any(cache.iterdir())  # -o does not fill the cache
    code, out, err = run(["solve", "pulley3", "--start-system", str(target), "--json"])
    assert code == 0, err
    report = json.loads(out)["report"]
    assert report["start_system"]["source"] == "file"
    assert report["start_system"]["key"] == summary["key"]


def test_prepare_prints_the_root_count_of_each_subset(run, cache):
    code, out, err = run(["prepare", "pulley3"])
    assert code == 0, err
    start = cached(_robot())
    assert start is not None
    assert f"start system {start.key}" in out
    for sub in start.subsets:
        name = "{" + ",".join(str(i + 1) for i in sub["taut"]) + "}"
        row = next(line.split() for line in out.splitlines() if line.startswith(name))
        assert row[1] == str(sub["solutions"]), row


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["solve", "pulley3", "--no-prepare", "--start-system", "x"], "exclude each other"),
        (["solve", "pulley3", "--start-system", "does-not-exist"], "does-not-exist"),
        (["prepare", "pulley3", "-o", "no/such/dir/file"], "does not exist"),
    ],
)
def test_bad_start_system_options_are_one_line_errors(run, args, message):
    code, out, err = run(args)
    assert code == 2
    assert out == "" and len(err.strip().splitlines()) == 1 and message in err, err


def test_a_start_system_of_another_robot_or_a_damaged_file_is_a_one_line_error(run, tmp_path):
    other = tmp_path / "other.start"
    cs.prepare(cs.example("eyelet4"), cache=False).save(other)
    code, _, err = run(["solve", "pulley3", "--start-system", str(other)])
    assert code == 2 and "another geometry" in err and len(err.strip().splitlines()) == 1
    damaged = tmp_path / "damaged.start"
    damaged.write_text(other.read_text()[:300])
    code, _, err = run(["solve", "eyelet4", "--start-system", str(damaged)])
    assert code == 2 and str(damaged) in err and len(err.strip().splitlines()) == 1, err


def test_no_prepare_solves_from_the_generic_start(run):
    code, out, err = run(["solve", "pulley3", "--no-prepare", "--json"])
    assert code == 0, err
    assert json.loads(out)["report"]["start_system"] is None


def test_a_long_run_is_announced_with_its_paths_and_a_time_estimate(runner, cache, monkeypatch):
    monkeypatch.setattr(cli_prepare, "LONG_RUN_PATHS", 100)
    code, _, err = runner(["prepare", "table3"])
    assert code == 0, err
    # Table III: a 3-cable subset and three pairs, 156 + 3 * 24 generic paths.
    assert "preparing: 228 paths in 4 taut subsets, about" in err
    code, _, err = runner(["solve", "table3"])
    assert code == 0, err
    assert "solving: 228 paths in 4 taut subsets, about" in err
