"""Saved results read back exactly: ``cs.load_result`` of any ``--json`` output (or
``to_dict()``) gives the result that wrote it, arrays equal bit for bit, robot included."""

from __future__ import annotations

import dataclasses
import functools
import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from clirun import run_runner

import cablestatics as cs

#: Robots whose full solve takes too long for the test command (a minute or more on two cores);
#: they are read back from solves cut short by a timeout.
SLOW = ("cogiro8", "robocrane6")
#: Every other built-in robot.
SOLVED = [name for name in cs.examples() if name not in SLOW]


def same(a: Any, b: Any, where: str = "result") -> None:
    """``a`` and ``b`` hold the same values of the same types; arrays equal bit for bit."""
    if isinstance(a, np.ndarray):
        assert isinstance(b, np.ndarray), where
        assert (a.dtype, a.shape) == (b.dtype, b.shape), where
        assert a.tobytes() == b.tobytes(), where
        assert not b.flags.writeable, where
    elif isinstance(a, cs.Robot):
        assert isinstance(b, cs.Robot) and a.to_dict() == b.to_dict(), where
        for name in ("anchors", "attach", "center_of_mass", "gravity"):
            same(getattr(a, name), getattr(b, name), f"{where}.{name}")
    elif dataclasses.is_dataclass(a) and not isinstance(a, type):
        assert type(a) is type(b), where
        for field in dataclasses.fields(a):
            same(getattr(a, field.name), getattr(b, field.name), f"{where}.{field.name}")
    elif isinstance(a, list | tuple):
        assert type(a) is type(b) and len(a) == len(b), where
        for k, (x, y) in enumerate(zip(a, b, strict=True)):
            same(x, y, f"{where}[{k}]")
    elif isinstance(a, dict):
        assert isinstance(b, dict) and a.keys() == b.keys(), where
        for key in a:
            same(a[key], b[key], f"{where}.{key}")
    elif isinstance(a, float) and np.isnan(a):
        assert isinstance(b, float) and np.isnan(b), where
    else:
        assert type(a) is type(b) and a == b, (where, a, b)


def reloaded(result: Any) -> Any:
    """The result read back from the JSON text of its ``to_dict()``, checked to be exact."""
    data = result.to_dict()
    text = json.dumps(data, allow_nan=False)
    back = cs.load_result(json.loads(text))
    assert type(back) is type(result)
    assert back.to_dict() == data
    assert json.dumps(back.to_dict(), allow_nan=False) == text
    return back


@functools.cache
def _solve(name: str, show_all: bool) -> cs.SolveResult:
    # The generic start solutions: the robot's own would be prepared first (the tests use an
    # empty cache), and reading back does not depend on the start.
    return cs.solve(cs.example(name), all=show_all, progress=False, prepare=False)


@pytest.mark.parametrize("show_all", [False, True], ids=["feasible", "all"])
@pytest.mark.parametrize("name", SOLVED)
def test_a_solve_result_reads_back_exactly(name, show_all):
    result = _solve(name, show_all)
    back = reloaded(result)
    same(result, back)
    assert back.robot.name == result.robot.name and back.all is show_all


@pytest.mark.parametrize("name", SOLVED)
def test_a_check_result_reads_back_exactly(name):
    robot = cs.example(name)
    for eq in _solve(name, True).equilibria[:3]:
        result = cs.check(robot, eq.pose)
        same(result, reloaded(result))


@pytest.mark.parametrize("name", SLOW)
def test_an_incomplete_solve_reads_back_with_its_report(name):
    result = cs.solve(cs.example(name), all=True, timeout=1.0, prepare=False, progress=False)
    assert not result.complete
    back = reloaded(result)
    same(result, back)
    assert not back.complete and back.stopped == "timeout"
    assert back.unfinished() == result.unfinished()


def test_inverse_results_read_back_exactly():
    general = cs.inverse(cs.example("table3"), [3.0, 4.0, 6.0])
    rest = _solve("table4", False)[0]
    q = rest.quaternion
    four = cs.inverse(cs.example("table4"), rest.position, fix={"e1/e0": q[1] / q[0]})
    assert len(four) > 0
    robot = cs.example("fig4")
    eq = _solve("fig4", False).stable()[0]
    x, z = eq.plane_position
    two_cable = [
        cs.inverse_two_cable(robot, mode="I", theta=eq.theta, x=x),
        cs.inverse_two_cable(robot, x=x, z=z),
        cs.inverse(robot, [x, 0.0, z]),
    ]
    for result in [general, four, *two_cable]:
        back = reloaded(result)
        same(result, back)
    assert general.to_dict()["query"]["taut_names"] == ["1", "2", "3"]
    assert "taut_names" not in reloaded(general).query


@pytest.mark.parametrize("name", cs.example_trajectories())
def test_track_results_read_back_exactly_falls_included(name):
    robot, times, lengths = cs.example_trajectory(name)
    for start in range(2):
        try:
            result = cs.track(robot, lengths, times, start=start, substeps=True, progress=False)
        except cs.InputError:  # fewer places to start from
            break
        same(result, reloaded(result))


def test_a_fall_reads_back_with_its_candidates_and_landing():
    robot, times, lengths = cs.example_trajectory("table3-slack-fold")
    result = cs.track(robot, lengths, times, start=0, progress=False)
    falls = [e.fall for e in result.events if e.fall is not None]
    assert falls and falls[0].landed is not None and falls[0].settled_position is not None
    back = reloaded(result)
    same(result, back)
    fall = next(e.fall for e in back.events if e.fall is not None)
    assert fall.landed is fall.candidates[falls[0].candidates.index(falls[0].landed)]
    event = next(e for e in result.to_dict()["events"] if e["fall"] is not None)
    names = robot.names
    assert event["fall"]["settled_taut_names"] == [names[i] for i in event["fall"]["settled_taut"]]


# --- the --json of every command ---------------------------------------------------------------

COMMANDS = {
    "solve": ["solve", "table3", "--json"],
    "solve --all": ["solve", "fig4", "--all", "--json"],
    "check": ["check", "--json"],
    "inverse": ["inverse", "table3", "--position", "3,4,6", "--json"],
    "inverse two-cable": ["inverse", "fig4", "--x", "2.8", "--z", "6.3", "--json"],
    "track": ["track", "table3", "table3-slack-fold", "--json"],
}

KINDS = {
    "solve": cs.SolveResult,
    "check": cs.CheckResult,
    "inverse": cs.InverseResult,
    "track": cs.TrackResult,
}


@pytest.mark.parametrize("command", list(COMMANDS))
def test_load_result_reads_every_json_output_from_a_file(command, tmp_path):
    code, out, err = run_runner(COMMANDS[command])
    assert code == 0, err
    path = tmp_path / "result.json"
    path.write_text(out)
    document = json.loads(out)
    result = cs.load_result(path)
    assert isinstance(result, KINDS[document["kind"]])
    assert result.to_dict() == document
    assert cs.load_result(str(path)).to_dict() == document


def test_a_reloaded_result_needs_no_robot_file(tmp_path):
    robot = cs.Robot(
        [[0, 0, 0], [10, 0, 0], [0, 12, 0]],
        [[1, 0, 0], [0, 1, 0], [0, 0, 1]],
        weight=10,
        gravity=(0, 0, 1),
        lengths=[7.5, 10, 9.5],
        names=["left", "right", "back"],
        name="made here",
    )
    result = cs.solve(robot, progress=False)
    back = reloaded(result)
    assert back.robot.names == ["left", "right", "back"]
    assert back.to_dataframe().equals(result.to_dataframe())
    first = result.to_dict()["equilibria"][0]
    assert first["taut_names"] == [robot.names[i] for i in first["taut"]]


# --- bad input ---------------------------------------------------------------------------------


def _solve_document() -> dict[str, Any]:
    return json.loads(json.dumps(_solve("fig4", False).to_dict()))


BAD = {
    "a list": ([], "not a result: expected a JSON object|load_result takes"),
    "no kind": ({"equilibria": []}, 'it has no "kind"'),
    "an unknown kind": ({"kind": "slove"}, 'unknown "kind" "slove"'),
    "a kind that is not text": ({"kind": 3}, 'unknown "kind" 3'),
    "a solve without its robot": (
        {k: v for k, v in _solve_document().items() if k != "robot"},
        "not a valid solve result: missing key 'robot'",
    ),
    "a solve with a robot name only": (
        {**_solve_document(), "robot": "fig4"},
        "a robot must be a table",
    ),
    "lengths of the wrong size": (
        {**_solve_document(), "lengths": [6.5]},
        "not a valid solve result: lengths of shape",
    ),
    "an equilibrium without its tensions": (
        {
            **_solve_document(),
            "equilibria": [
                {k: v for k, v in eq.items() if k != "tensions"}
                for eq in _solve_document()["equilibria"]
            ],
        },
        "missing key 'tensions'",
    ),
    "a check with a string for a position": (
        {
            **json.loads(
                json.dumps(cs.check(cs.example("fig4"), _solve("fig4", False)[0].pose).to_dict())
            ),
            "position": "here",
        },
        "not a valid check result",
    ),
}


@pytest.mark.parametrize("case", list(BAD))
def test_bad_documents_raise_one_line_input_errors(case):
    document, message = BAD[case]
    with pytest.raises(cs.InputError, match=message) as info:
        cs.load_result(document)
    assert "\n" not in str(info.value)


def test_bad_files_raise_one_line_input_errors(tmp_path):
    with pytest.raises(cs.InputError, match="file not found"):
        cs.load_result(tmp_path / "missing.json")
    broken = tmp_path / "broken.json"
    broken.write_text('{"kind": "solve",\n  "robot": }')
    with pytest.raises(cs.InputError, match=r"broken\.json:2: not JSON"):
        cs.load_result(broken)
    listed = tmp_path / "list.json"
    listed.write_text("[1, 2]")
    with pytest.raises(cs.InputError, match="not a result"):
        cs.load_result(listed)
    with pytest.raises(cs.InputError, match="load_result takes"):
        cs.load_result(42)  # type: ignore[arg-type]


def test_from_dict_refuses_a_result_of_another_kind():
    check = cs.check(cs.example("fig4"), _solve("fig4", False)[0].pose).to_dict()
    with pytest.raises(cs.InputError, match='not a solve result: its "kind" is "check"'):
        cs.SolveResult.from_dict(check)
    with pytest.raises(cs.InputError, match='not a check result: its "kind" is "solve"'):
        cs.CheckResult.from_dict(_solve_document())
    with pytest.raises(cs.InputError, match="not a track result"):
        cs.TrackResult.from_dict(_solve_document())
    with pytest.raises(cs.InputError, match="not an inverse result"):
        cs.InverseResult.from_dict(_solve_document())


def test_the_result_kinds_are_documented():
    assert cs.results.RESULT_KINDS == ("solve", "solves", "check", "inverse", "track")
    assert Path(cs.results.__file__).name == "results.py"
