"""The command line interface, run as ``python -m cablestatics`` and through click's CliRunner."""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np
import pytest
from clirun import REPO, run_runner

import cablestatics as cs
import cablestatics.cli

TABLE3 = "examples/robots/table3.toml"
POSITION = "2.931333,4.076890,6.045191"
QUATERNION = "1,-3.355398,0.542536,1.711023"


def test_check_json_reports_the_published_equilibrium(run):
    code, out, err = run(
        ["check", TABLE3, "--position", POSITION, "--quaternion", QUATERNION, "--json"]
    )
    assert code == 0, err
    assert err == ""
    data = json.loads(out)
    assert data["tensions"] == pytest.approx([5.26, 5.11, 5.81], abs=0.01)
    assert data["stability"] == ">"
    assert data["taut"] == [0, 1, 2]
    assert data["stable"] is True and data["feasible"] is True and data["equilibrium"] is True
    assert data["cable_lengths"] == pytest.approx([7.5, 10, 9.5])
    assert data["certified"] is None and data["multiplicity"] == 1 and data["family"] is None
    assert data["residual"]["relative"] < 1e-5


def test_check_without_arguments_uses_the_table3_robot_at_its_stable_pose(run):
    code, out, err = run(["check"])
    assert code == 0, err
    lines = out.splitlines()
    assert lines[0].startswith("Table III 3-3 robot  position (2.931333, 4.07689, 6.045191)")
    assert "quaternion (" in lines[0]
    header = ["cable", "distance", "[m]", "length", "[m]", "taut", "tension", "[N]"]
    assert lines[1].split() == header
    rows = [line.split() for line in lines if line[:1] in "123" and "yes" in line]
    assert [row[0] for row in rows] == ["1", "2", "3"]
    assert [float(row[-1]) for row in rows] == pytest.approx([5.26, 5.11, 5.81], abs=0.01)
    assert [float(row[2]) for row in rows] == [7.5, 10.0, 9.5]
    assert re.search(r"spatial: >  \(eigenvalues [0-9., ]+ N/m\)", out)
    for expected in ("equilibrium: yes", "planar: n/a", "feasible: yes", "stable: yes"):
        assert expected in lines
    assert any(line.startswith("residual: ") and line.endswith("(relative)") for line in lines)


def test_check_json_without_arguments():
    code, out, _ = run_runner(["check", "--json"])
    assert code == 0
    assert json.loads(out)["stability"] == ">"


def test_planar_class_is_shown_for_a_two_cable_robot():
    code, out, err = run_runner(["check", "fig5", "--position", "2.5,0,6.32456"])
    assert code == 0, err
    assert "spatial: >=  (eigenvalues " in out
    assert "planar: >  (eigenvalues " in out
    assert "stable: no" in out.splitlines()


def test_example_name_and_negative_numbers(run):
    for position in (["--position", "-1,2,3"], ["--position=-1,2,3"]):
        code, out, err = run(["check", "table3", *position, "--taut", "1,2,3", "--json"])
        assert code == 0, err
        data = json.loads(out)
        assert data["position"] == [-1.0, 2.0, 3.0]
        assert data["quaternion"] == [1.0, 0.0, 0.0, 0.0]
        assert data["taut"] == [0, 1, 2]


def test_taut_takes_cable_names(tmp_path):
    robot = tmp_path / "named.toml"
    robot.write_text(Path(REPO / TABLE3).read_text().replace('name = "2"', 'name = "right"'))
    code, out, err = run_runner(
        [
            "check",
            str(robot),
            "--position",
            POSITION,
            "--quaternion",
            QUATERNION,
            "--taut",
            "1, right",
            "--json",
        ]
    )
    assert code == 0, err
    data = json.loads(out)
    assert data["taut"] == [0, 1]
    assert data["tensions"][2] == 0.0


def test_lengths_override_the_file():
    code, out, err = run_runner(
        [
            "check",
            "--position",
            POSITION,
            "--quaternion",
            QUATERNION,
            "--lengths",
            "7.5,10,9.8",
            "--json",
        ]
    )
    assert code == 0, err
    data = json.loads(out)
    assert data["cable_lengths"] == [7.5, 10.0, 9.8]
    assert data["taut"] == [0, 1]


def test_stretched_cable_makes_the_pose_infeasible():
    code, out, err = run_runner(
        [
            "check",
            "table3",
            "--position",
            POSITION,
            "--quaternion",
            QUATERNION,
            "--lengths",
            "7.5,10,9",
            "--taut",
            "1,2",
        ]
    )
    assert code == 0, err
    assert "no (stretched)" in out
    assert "feasible: no (cable 3 stretched)" in out.splitlines()
    assert "stable: no" in out.splitlines()


BAD_TOML = "weight = 10.0\n[[cable]]\nanchor = [0, 0, 0\nattach = [1, 0, 0]\n"
UNKNOWN_KEY = "[[cable]]\nanchor = [0, 0, 0]\nattach = [1, 0, 0]\nlenght = 2\n"
NAN_WEIGHT = "weight = nan\n[[cable]]\nanchor = [0, 0, 0]\nattach = [1, 0, 0]\nlength = 2\n"
NO_LENGTHS = "weight = 10.0\n[[cable]]\nanchor = [0, 0, 0]\nattach = [1, 0, 0]\n"


@pytest.mark.parametrize(
    ("file_text", "args", "expected"),
    [
        (BAD_TOML, ["--position", "0,0,1"], "{file}:4: invalid TOML: "),
        (UNKNOWN_KEY, ["--position", "0,0,1"], '{file}:4: unknown key "lenght" in cable 1'),
        (NAN_WEIGHT, ["--position", "0,0,1"], "{file}:1: weight must be finite and > 0 (got "),
        (NO_LENGTHS, ["--position", "0,0,1"], "robot has no cable lengths"),
        (NO_LENGTHS, [], "give the pose with --position x,y,z"),
        (None, ["--position", "nan,0,0"], '"nan" is not a finite number'),
        (None, ["--position", "1,a,3"], '"a" is not a number'),
        (None, ["--position", "1;2;3"], "expected 3 comma-separated numbers (x,y,z), got 1"),
        (None, ["--position", "1,2"], "expected 3 comma-separated numbers (x,y,z), got 2"),
        (None, ["--position", "1,2,3,4"], "expected 3 comma-separated numbers (x,y,z), got 4"),
        (None, ["--quaternion", "1,0,0"], "expected 4 comma-separated numbers (w,x,y,z), got 3"),
        (None, ["--position", "1,2,3", "--quaternion", "0,0,0,0"], "quaternion"),
        (None, ["--taut", "1,7"], '--taut: no cable named "7" (cables: 1, 2, 3)'),
        (None, ["--lengths", "1,2"], "--lengths: expected 3 numbers (one per cable), got 2"),
        (None, ["--lengths", "7.5,-1,9.5"], 'cable "2": length must be '),
        (None, ["--bogus"], "--bogus"),
        (None, ["--position"], "--position"),
        (None, ["--quaternion", "1,0,0,0"], "give the pose with --position"),
    ],
)
def test_bad_input_exits_2_with_one_line(run, tmp_path, file_text, args, expected):
    argv = ["check"]
    file = None
    if file_text is not None:
        file = tmp_path / "robot.toml"
        file.write_text(file_text)
        argv.append(str(file))
    code, out, err = run(argv + args)
    assert code == 2
    assert out == ""
    lines = err.splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith("error: ")
    assert expected.format(file=file) in lines[0]
    assert "Traceback" not in err


def table3_file(
    folder: Path, unit: float = 1.0, weight: float = 10.0, platform: float | None = None
) -> Path:
    """The Table III robot with coordinates and lengths times ``unit`` (attach points times
    ``platform``, default ``unit``) and the given weight, as a robot file."""
    platform = unit if platform is None else platform
    robot = cs.example("table3")
    lines = ["gravity = [0, 0, 1]", f"weight = {weight!r}"]
    for a, b, length in zip(robot.anchors, robot.attach, robot.lengths, strict=True):
        lines += [
            "",
            "[[cable]]",
            f"anchor = [{', '.join(repr(float(v) * unit) for v in a)}]",
            f"attach = [{', '.join(repr(float(v) * platform) for v in b)}]",
            f"length = {float(length) * unit!r}",
        ]
    path = folder / "scaled.toml"
    path.write_text("\n".join(lines) + "\n")
    return path


OUT_OF_RANGE = [
    (1e300, 10.0, None, '6: cable "1": attach coordinates must be at most 1e20 in magnitude'),
    (1.0, 1e308, None, "2: weight must be from 1e-20 to 1e20 (got 1e308): use a larger unit"),
    (1e300, 1e308, None, "2: weight must be from 1e-20 to 1e20 (got 1e308)"),
    (1e-300, 10.0, None, '7: cable "1": length must be from 1e-20 to 1e20 (got 7.5e-300)'),
    (5e-320, 10.0, None, '7: cable "1": length must be from 1e-20 to 1e20 (got 3.74996e-319)'),
    (1e200, 10.0, 1e-200, '7: cable "1": length must be from 1e-20 to 1e20 (got 7.'),
]


@pytest.mark.parametrize(("unit", "weight", "platform", "expected"), OUT_OF_RANGE)
@pytest.mark.parametrize(
    "args",
    [
        ["solve"],
        ["solve", "--all", "--json"],
        [
            "check",
            "--position",
            "2.931333e300,4.07689e300,6.045191e300",
            "--quaternion",
            QUATERNION,
        ],
        ["check", "--position", POSITION, "--json"],
    ],
    ids=["solve", "solve-json", "check", "check-json"],
)
def test_a_robot_outside_the_supported_range_exits_2_with_one_line(
    run, tmp_path, unit, weight, platform, expected, args
):
    file = table3_file(tmp_path, unit, weight, platform)
    code, out, err = run([args[0], str(file), *args[1:]])
    assert code == 2
    assert out == ""
    assert err.splitlines() == [err.rstrip("\n")], err
    assert err.startswith(f"error: {file}:{expected}"), err
    assert "Traceback" not in err and "inf" not in err and "nan" not in err.lower()


@pytest.mark.parametrize(
    ("args", "expected"),
    [
        (["check", "table3", "--position", "1e300,0,0", "--json"], "position coordinates"),
        (["ik", "table3", "--position", "0,-2e30,0"], "position coordinates"),
        (["ik", "fig4", "--mode", "I", "--theta", "0.3", "--x", "1e300"], "x"),
        (["ik", "fig4", "--x", "1", "--z", "-1e31"], "z"),
    ],
)
def test_positions_beyond_the_supported_range_exit_2(run, args, expected):
    code, out, err = run(args)
    assert code == 2
    assert out == ""
    assert err.startswith(f"error: {expected} must be at most 1e30 in magnitude (got "), err
    assert err.count("\n") == 1 and len(err) < 120, err


def test_a_quaternion_of_any_scale_gives_the_same_check(run):
    base = ["check", "table3", "--position", POSITION, "--json"]
    code, out, err = run([*base, "--quaternion", QUATERNION])
    assert code == 0, err
    for scale in (1e300, 1e-300):
        q = ",".join(repr(float(v) * scale) for v in QUATERNION.split(","))
        code, scaled, err = run([*base, "--quaternion", q])
        assert code == 0, err
        a, b = json.loads(out), json.loads(scaled)
        np.testing.assert_allclose(b["quaternion"], a["quaternion"], rtol=0, atol=1e-15)
        assert (b["stability"], b["feasible"], b["taut"]) == (
            a["stability"],
            a["feasible"],
            a["taut"],
        )


@pytest.mark.parametrize(
    ("args", "expected"),
    [
        (["check", "missing.toml", "--position", "0,0,1"], "error: missing.toml: file not found"),
        (["check", "nosuchrobot", "--position", "0,0,1"], "no built-in example has that name"),
        (["chek"], "No such command 'chek'"),
        (["bench", "--n", "0"], "--n"),
        (["examples", "extra"], "unexpected extra argument"),
    ],
)
def test_other_bad_input_exits_2(run, args, expected):
    code, out, err = run(args)
    assert code == 2
    assert out == ""
    assert len(err.splitlines()) == 1, err
    assert expected in err


def test_internal_error_exits_1_with_one_line(monkeypatch):
    def broken(*args, **kwargs):
        raise RuntimeError("boom")

    monkeypatch.setattr(cablestatics.cli.app, "check", broken)
    code, _, err = run_runner(["check"])
    assert code == 1
    assert err == "error: internal error: RuntimeError: boom\n"


def test_main_exits_with_the_code(capsys, tmp_path):
    with pytest.raises(SystemExit) as info:
        cablestatics.cli.main(["check", "--json"])
    assert info.value.code == 0
    assert json.loads(capsys.readouterr().out)["stability"] == ">"
    with pytest.raises(SystemExit) as info:
        cablestatics.cli.main(["check", str(tmp_path / "absent.toml"), "--position", "1,2,3"])
    assert info.value.code == 2
    assert capsys.readouterr().err == f"error: {tmp_path / 'absent.toml'}: file not found\n"


def test_examples_command(run):
    code, out, err = run(["examples"])
    assert code == 0, err
    # Long descriptions and sources wrap onto lines that start blank.
    names = [line.split()[0] for line in out.splitlines()[2:] if line[:1].strip()]
    assert names == cs.examples()
    assert "Carricato" in out
    code, out, _ = run_runner(["examples", "--json"])
    rows = json.loads(out)
    table3 = next(row for row in rows if row["name"] == "table3")
    assert (table3["robot"], table3["cables"]) == ("Table III 3-3 robot", 3)
    assert table3["lengths"] is True


def test_bench_command(run):
    code, out, err = run(["bench", "--n", "200", "--repeat", "1"])
    assert code == 0, err
    assert out.startswith(
        "classify_batch: 200 configurations of Table III 3-3 robot (3 cables, all taut)"
    )
    assert out.rstrip().endswith("configurations/second")
    code, out, err = run(["bench", "--n", "50", "--repeat", "1", "--random-taut"])
    assert code == 0, err
    assert "(3 cables, random taut)" in out
    code, out, _ = run_runner(["bench", "--n", "100", "--repeat", "2", "--robot", "fig4", "--json"])
    report = json.loads(out)
    assert report["configurations"] == 100
    assert report["taut"] == "all" and report["repeat"] == 2
    assert report["min_seconds"] <= report["median_seconds"] <= report["max_seconds"]
    assert report["per_second"] > 0
    assert sum(report["classes"].values()) == 100


def test_version_and_help(run):
    code, out, _ = run(["--version"])
    assert code == 0
    assert out.strip() == f"cablestatics, version {cs.__version__}"
    code, out, _ = run(["check", "--help"])
    assert code == 0
    assert "--position" in out and "--quaternion" in out and "--taut" in out


def test_no_command_prints_help():
    code, out, _ = run_runner([])
    assert code == 0
    assert "check" in out and "examples" in out and "bench" in out


def test_a_pose_that_is_not_an_equilibrium_is_not_called_feasible(run):
    # Table III's stable pose moved 0.3 along x, each cable exactly at its length there: the
    # tensions are positive but cannot balance the weight (relative residual 0.028).
    lengths = "7.64519755,9.77624991,9.57579407"
    moved = "3.231333,4.076890,6.045191"
    code, out, err = run(
        ["check", "table3", "--position", moved, "--quaternion", QUATERNION, "--lengths", lengths]
    )
    assert code == 0, err
    lines = out.splitlines()
    verdict = [line.split(":")[0] for line in lines if ": " in line and not line[0].isdigit()]
    assert verdict.index("equilibrium") < verdict.index("feasible")
    assert "equilibrium: no (the taut cables cannot balance the weight here)" in lines
    assert "feasible: no (not an equilibrium)" in lines
    assert "stable: no" in lines
    code, out, err = run(
        [
            "check",
            "table3",
            "--position",
            moved,
            "--quaternion",
            QUATERNION,
            "--lengths",
            lengths,
            "--json",
        ]
    )
    data = json.loads(out)
    assert data["equilibrium"] is False and data["residual"]["relative"] > 1e-2
