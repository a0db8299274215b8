"""The ``track`` command: event table, series files, figure and bad input."""

from __future__ import annotations

import json

import pytest

import cablestatics as cs
from cablestatics.track import EVENT_KINDS

TRAJ = "python/cablestatics/trajectories/table3-slack-fold.csv"


def test_track_prints_the_events_and_a_summary(run):
    code, out, err = run(["track", "table3", TRAJ])
    assert code == 0, err
    rows = [line.split() for line in out.splitlines() if len(line.split()) > 1]
    kinds = [r[1] for r in rows if r[0][0].isdigit() and r[1] in EVENT_KINDS]
    assert kinds == ["slack", "taut", "fold"]
    assert "falls into taut 1,2,3" in out
    assert "3 events" in out and "reached the end" in out


def test_track_json_is_the_python_result(runner):
    code, out, err = runner(["track", "table3", "table3-slack-fold", "--json"])
    assert code == 0, err
    data = json.loads(out)
    robot, times, lengths = cs.example_trajectory("table3-slack-fold")
    expect = cs.track(robot, lengths, times).to_dict()
    assert [e["kind"] for e in data["events"]] == [e["kind"] for e in expect["events"]]
    assert data["times"] == expect["times"]


def test_track_writes_series_and_figure(runner, tmp_path):
    csv_path, json_path, png = tmp_path / "s.csv", tmp_path / "s.json", tmp_path / "e.png"
    code, _, err = runner(["track", "table3", TRAJ, "-o", str(csv_path), "--plot", str(png)])
    assert code == 0, err
    assert csv_path.read_text().startswith("t,rho_1,rho_2,rho_3,")
    assert png.read_bytes()[:4] == b"\x89PNG"
    code, _, err = runner(["track", "table3", TRAJ, "-o", str(json_path)])
    assert code == 0, err
    assert [e["kind"] for e in json.loads(json_path.read_text())["events"]][-1] == "fold"


@pytest.mark.parametrize(
    ("text", "extra", "message"),
    [
        ("t,1,2\n0,7.5,10\n1,7.5,10\n", [], "no column for cable '3'"),
        ("t,1,2,3\n0,7.5,10,nan\n1,7.5,10,9.5\n", [], "line 2, column 3: 'nan' is not finite"),
        ("t,1,2,3\n0,7.5,10,9.5\n1,7.5,0,9.5\n", [], "length of cable 2 at sample 1"),
        ("t,1,2,3\n1,7.5,10,9.5\n0,7.5,10,9.5\n", [], "times must increase strictly"),
        ("t,1,2,3\n0,7.5,10,9.5\n1,7.5,10,9.5\n", ["--start", "3"], "start 3 is out of range"),
        ("t,1,2,3\n0,7.5,10,9.5\n1,7.5,10,9.5\n", ["-o", "x.txt"], "must end in .csv or .json"),
    ],
)
def test_bad_input_is_one_line_and_exit_2(run, tmp_path, text, extra, message):
    path = tmp_path / "rho.csv"
    path.write_text(text)
    code, out, err = run(["track", "table3", str(path), *extra])
    assert code == 2
    assert out == ""
    assert err.startswith("error: ") and message in err
    assert err.count("\n") == 1


def test_missing_files_exit_2(run, tmp_path):
    code, _, err = run(["track", "table3", str(tmp_path / "absent.csv")])
    assert code == 2 and "cannot read the file" in err and err.count("\n") == 1
    code, _, err = run(["track", "nonsense", TRAJ])
    assert code == 2 and err.startswith("error: nonsense: file not found")


def test_a_wrong_trajectory_name_lists_the_built_in_ones(run):
    code, _, err = run(["track", "fig4", "fig4-mode-swich"])
    assert code == 2 and err.count("\n") == 1
    assert "cannot read the file" in err
    for name in cs.example_trajectories():
        assert name in err


def test_several_stable_starts_name_the_start_option(run):
    code, _, err = run(["track", "fig4", "fig4-mode-switch"])
    assert code == 2 and err.count("\n") == 1
    assert "choose one with start= (--start on the command line): 0: taut 1" in err
