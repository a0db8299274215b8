"""``cablestatics solve``, ``ik`` and ``plot``: the paper's tables on the command line, JSON equal
to the Python results, and one-line errors with exit code 2."""

from __future__ import annotations

import json

import numpy as np
import paper
import pytest
from clirun import REPO
from scipy.spatial.transform import Rotation

import cablestatics as cs

FIG4 = "examples/robots/fig4.toml"


def table_rows(out: str) -> list[list[str]]:
    """The rows of a printed table: number, mode, G, ..."""
    rows = [line.split() for line in out.splitlines()]
    return [row for row in rows if len(row) > 6 and row[0].isdigit() and row[1] in ("I", "II")]


def numbers(cell: str) -> float:
    return float(cell.strip("(),"))


def without_timing(data: dict) -> dict:
    data = json.loads(json.dumps(data))
    data["report"].pop("seconds")
    return data


# --- solve ----------------------------------------------------------------------------------


def test_solve_all_prints_table1(run):
    code, out, err = run(["solve", FIG4, "--all"])
    assert code == 0, err
    assert err == ""
    lines = out.splitlines()
    assert lines[0] == "Fig. 4 2-2 robot with distinct operation modes  lengths (6.5, 6.5)"
    header = lines[1].split()
    assert header[:6] == ["#", "mode", "G", "(x,", "z)", "theta"]
    assert header[6:] == ["tau", "1", "tau", "2", "planar", "H_r", "spatial", "H_r"]
    rows = table_rows(out)
    assert [int(row[0]) for row in rows] == list(range(1, 14))
    printed = [
        ("II" if mode == "-" else mode, gx, gz, tau1, tau2, planar, spatial)
        for mode, gx, gz, _, tau1, tau2, planar, spatial in paper.TABLES["table1"]["rows"]
    ]
    seen = set()
    for row in rows:
        mode, x, z = row[1], numbers(row[2]), numbers(row[3])
        (k,) = [
            k
            for k, p in enumerate(printed)
            if p[0] == mode and abs(p[1] - x) <= 1.01e-4 and abs(p[2] - z) <= 1.01e-4
        ]
        seen.add(k)
        _, _, _, tau1, tau2, planar, spatial = printed[k]
        if k == 12:  # row 13: one taut cable, and the planar class explained in the docs
            planar = paper.TABLE1_ROW13_PLANAR
        if k == 12:
            assert row[5] == "slack"
        else:
            assert row[5][0] in "+-" and float(row[5]) == pytest.approx(tau1, abs=0.01)
        assert float(row[6]) == pytest.approx(tau2, abs=0.01)
        assert row[7:9] == [planar, spatial]
        assert row[9] == ("stable" if k == 0 else ("feasible" if tau1 >= 0 else "infeasible"))
    assert len(seen) == 13
    assert sum(row[9] == "stable" for row in rows) == 1
    assert sum(row[9] == "feasible" for row in rows) == 5
    assert "not isolated (rotation about the vertical through cable 2): #6" in out
    summary = lines[-1]
    assert summary.startswith("closed-form (seed 0); mode I 6 real of 12 roots, mode II 6 real")
    assert "1 of 8 one-cable candidates kept; 13 equilibria, 6 feasible, 1 stable" in summary


def test_solve_fig4_lists_the_feasible_equilibria(runner):
    code, out, err = runner(["solve", "fig4"])
    assert code == 0, err
    rows = table_rows(out)
    assert len(rows) == 6
    first = rows[0]
    assert first[:4] == ["1", "I", "(+2.8195,", "+6.2996)"]
    assert first[4] == "0.4401"
    assert [float(first[5]), float(first[6])] == [4.40, 5.87]
    assert first[7:] == [">", ">", "stable"]
    assert out.splitlines()[-1].endswith("(showing the feasible ones; --all shows all 13)")


def test_solve_without_robot_prints_table_three_from_the_lengths(runner):
    """Each row of the paper's Table III, found by G, with its orientation as tilt, angle and
    axis (computed here by scipy from the paper's Euler parameters), tensions and class."""
    code, out, err = runner(["solve"])
    assert code == 0, err
    rows = [line.split() for line in out.splitlines() if line[:1].isdigit()]
    assert len(rows) == 6
    tables = paper.TABLES["table3"]["rows"]
    for printed in tables:
        position = printed[4:7]
        (row,) = [
            r
            for r in rows
            if all(abs(numbers(c) - v) <= 1.01e-4 for c, v in zip(r[6:9], position, strict=True))
        ]
        e0, e1, e2, e3 = printed[:4]
        rotation = Rotation.from_quat([e1, e2, e3, e0])  # scipy: scalar last
        vector = rotation.as_rotvec()
        angle = np.linalg.norm(vector)
        down = np.array([0.0, 0.0, 1.0])  # the paper's z is along the weight
        tilt = np.degrees(np.arccos(np.clip(down @ rotation.apply(down), -1, 1)))
        assert float(row[1]) == pytest.approx(tilt, abs=0.051)
        assert float(row[2]) == pytest.approx(np.degrees(angle), abs=0.051)
        axis = [numbers(c) for c in row[3:6]]
        assert axis == pytest.approx(vector / angle, abs=0.0051)
        taus = [float(v) for v in row[9:12]]
        assert taus == pytest.approx(printed[7:10], abs=0.011)
        assert row[12] == printed[10]
    assert [r[-1] for r in rows].count("stable") == 1
    assert "homotopy" in out.splitlines()[-1]


def test_solve_fig5_shows_multiplicities_and_the_family(runner):
    code, out, err = runner(["solve", "fig5"])
    assert code == 0, err
    rows = table_rows(out)
    assert len(rows) == 6
    assert all(row[-2] == "2" for row in rows)  # the mult. column
    theta_zero = [row for row in rows if row[2:4] == ["(+2.5000,", "+6.3246)"]]
    assert theta_zero[0][4] == "0.0000"
    assert theta_zero[0][7:9] == [">", ">="]
    assert "not isolated (rotation about the line B1B2" in out
    assert "every equilibrium" in out


@pytest.mark.parametrize("extra", [[], ["--all"], ["--seed", "7", "--method", "auto"]])
def test_solve_json_is_the_python_result(run, extra):
    code, out, err = run(["solve", FIG4, "--json", *extra])
    assert code == 0, err
    data = json.loads(out)
    seed = int(extra[extra.index("--seed") + 1]) if "--seed" in extra else 0
    expected = cs.solve(cs.load_robot(REPO / FIG4), all="--all" in extra, seed=seed)
    assert without_timing(data) == without_timing(expected.to_dict())
    assert data["report"]["seconds"] >= 0
    assert len(data["equilibria"]) == (13 if "--all" in extra else 6)


def test_solve_with_lengths(runner):
    code, out, err = runner(["solve", "fig4", "--lengths", "6.5,7", "--json", "--all"])
    assert code == 0, err
    data = json.loads(out)
    assert data["lengths"] == [6.5, 7.0]
    expected = cs.solve(cs.example("fig4"), [6.5, 7.0], all=True)
    assert without_timing(data) == without_timing(expected.to_dict())


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (
            ["solve", "table3", "--method", "closed-form"],
            "error: the closed-form method is for robots with 2 cables",
        ),
        (["solve", "fig4", "--lengths", "6.5"], "error: --lengths: expected 2 numbers"),
        (["solve", "fig4", "--lengths", "6.5,-1"], 'error: cable "2": length must be'),
        (["solve", "fig4", "--lengths", "6.5,x"], "error: Invalid value for '--lengths': \"x\""),
        (["solve", "fig4", "--method", "newton"], "error: Invalid value for '--method'"),
        (["solve", "fig4", "--seed", "-1"], "error: Invalid value for '--seed'"),
        (["solve", "absent.toml"], "error: absent.toml: file not found"),
        (["solve", "nonsense"], "error: nonsense: file not found, and no built-in example"),
    ],
)
def test_solve_bad_input_is_one_line_and_exit_2(run, args, message):
    code, out, err = run(args)
    assert code == 2
    assert out == ""
    assert err.startswith(message)
    assert err.count("\n") == 1


# --- plot -----------------------------------------------------------------------------------


def test_plot_coupler_writes_a_png(run, tmp_path):
    target = tmp_path / "fig4.png"
    code, out, err = run(["plot", FIG4, "-o", str(target)])
    assert code == 0, err
    assert out.strip() == f"wrote {target}"
    data = target.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    assert len(data) > 50_000


@pytest.mark.parametrize(("index", "title"), [(None, "#1 mode I"), ("13", "#13 mode II")])
def test_plot_configuration(runner, tmp_path, index, title, monkeypatch):
    import cablestatics.viz.plot2d as plot

    titles = []
    original = plot.plot_configuration

    def spy(*args, **kwargs):
        fig = original(*args, **kwargs)
        titles.append(fig.axes[0].get_title())
        return fig

    monkeypatch.setattr(plot, "plot_configuration", spy)
    target = tmp_path / "conf.svg"
    args = ["plot", "fig4", "--kind", "configuration", "-o", str(target)]
    code, _, err = runner([*args, *(["--index", index] if index else [])])
    assert code == 0, err
    assert target.read_text().lstrip().startswith("<?xml")
    (shown,) = titles
    assert shown.startswith(title)


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["plot", "fig4", "-o", "out.xyz"], 'error: -o: unknown image format ".xyz"'),
        (["plot", "fig4", "-o", "no/such/dir/out.png"], "error: -o: directory no/such/dir"),
        (["plot", "fig4", "--index", "2", "-o", "a.png"], "error: --index applies to --kind"),
        (
            ["plot", "fig4", "--kind", "configuration", "--index", "14", "-o", "a.png"],
            "error: --index: 14 is out of range (1 to 13)",
        ),
        (["plot", "fig4"], "error: Missing option '-o'"),
        (["plot", "table3", "-o", "a.png"], "error: coupler curves are for 2-cable robots"),
    ],
)
def test_plot_bad_input(runner, tmp_path, monkeypatch, args, message):
    monkeypatch.chdir(tmp_path)
    code, _, err = runner(args)
    assert code == 2
    assert err.startswith(message)
    assert err.count("\n") == 1
    assert not any(tmp_path.iterdir())


def test_solve_output_matches_the_python_tables(runner):
    """The table's numbers are the Python result's, rounded."""
    code, out, _ = runner(["solve", "fig4", "--all"])
    assert code == 0
    result = cs.solve(cs.example("fig4"), all=True)
    for row, eq in zip(table_rows(out), result, strict=True):
        np.testing.assert_allclose([numbers(row[2]), numbers(row[3])], eq.plane_position, atol=5e-5)
        assert row[1] == eq.mode


# --- ik -------------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def row1() -> cs.Equilibrium:
    """Table I row 1 as the direct problem computes it."""
    return cs.solve(cs.example("fig4")).stable()[0]


def test_ik_json_is_the_python_result(run, row1):
    theta, x = row1.theta, row1.plane_position[0]
    args = ["ik", FIG4, "--mode", "I", "--theta", repr(theta), "--x", repr(float(x)), "--json"]
    code, out, err = run(args)
    assert code == 0, err
    data = json.loads(out)
    expected = cs.inverse_two_cable(cs.load_robot(REPO / FIG4), mode="I", theta=theta, x=x)
    assert data == json.loads(json.dumps(expected.to_dict()))
    (solution,) = data["solutions"]
    assert solution["cable_lengths"] == pytest.approx([6.5, 6.5], rel=1e-9)
    assert solution["plane_position"] == pytest.approx(row1.plane_position.tolist(), abs=1e-9)


def test_ik_table(runner, row1):
    x, z = (repr(float(v)) for v in row1.plane_position)
    code, out, err = runner(["ik", "fig4", "--x", x, "--z", z])
    assert code == 0, err
    lines = out.splitlines()
    assert lines[0].startswith("Fig. 4 2-2 robot with distinct operation modes  given x 2.8195")
    assert lines[1].split()[6:10] == ["rho", "1", "rho", "2"]
    rows = table_rows(out)
    assert 1 <= len(rows) <= 8
    stable = [row for row in rows if row[-1] == "stable"]
    assert stable[0][1:5] == ["I", "(+2.8195,", "+6.2996)", "0.4401"]
    assert stable[0][5:7] == ["6.5000", "6.5000"]
    count = len(rows)
    assert lines[-1].startswith(f"{count} solutions, ")


def test_ik_family(runner, tmp_path):
    robot = tmp_path / "fig3a.toml"
    robot.write_text(
        "gravity = [0, 0, 1]\nweight = 10\n"
        "[[cable]]\nanchor = [0, 0, 0]\nattach = [-1, 0, -0.5]\n"
        "[[cable]]\nanchor = [4, 0, 1]\nattach = [1, 0, 0]\n"
    )
    code, out, err = runner(["ik", str(robot), "--mode", "I", "--theta", "0", "--x", "2"])
    assert code == 0, err
    assert "family: vertical line x = 2 (mode I, theta 0.0000): " in out
    assert out.splitlines()[-1] == "0 solutions, 0 feasible, 0 stable; 1 families"


def test_ik_negative_numbers(runner):
    code, out, err = runner(["ik", "fig4", "--mode", "II", "--theta", "-0.5", "--target", "-1,6"])
    assert code == 0, err
    assert table_rows(out)
    code, out, err = runner(["ik", "fig4", "--x", "-0.5", "--z", "5.5", "--json"])
    assert code == 0, err
    assert json.loads(out)["query"]["x"] == -0.5


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (
            ["ik", "fig4", "--theta", "1", "--x", "2"],
            "error: an assigned theta needs the operation",
        ),
        (["ik", "fig4", "--mode", "I", "--theta", "1"], "error: with the orientation (mode and"),
        (["ik", "fig4", "--x", "1"], "error: give the orientation (mode and theta)"),
        (
            ["ik", "table3", "--x", "1", "--z", "5"],
            "error: the closed-form method is for robots with 2",
        ),
        (
            ["ik", "fig4", "--mode", "III", "--x", "1", "--z", "5"],
            'error: mode must be "I" or "II"',
        ),
        (["ik", "fig4", "--mode", "I", "--theta", "1", "--target", "1"], "error: Invalid value"),
        (["ik", "fig4", "--x", "nan", "--z", "5"], "error: x must be a finite number"),
        (["ik"], "error: Missing argument 'ROBOT'"),
    ],
)
def test_ik_bad_input(run, args, message):
    code, out, err = run(args)
    assert code == 2
    assert out == ""
    assert err.startswith(message)
    assert err.count("\n") == 1


def test_a_long_warning_is_summarised_and_names_the_cables():
    from cablestatics.cli.solve import WARNING_SUBSETS, _failed_paths_warning

    base = cs.example("cogiro8")
    names = ["N", "NE", "E", "SE", "S", "SW", "W", "NW"]
    robot = cs.Robot(
        base.anchors, base.attach, base.weight, base.gravity, lengths=base.lengths, names=names
    )
    res = cs.solve(cs.example("table3"))
    subsets = [{"taut": [i, (i + 1) % 8, (i + 3) % 8], "failed": 2} for i in range(8)] + [
        {"taut": [i, (i + 2) % 8], "failed": 1} for i in range(8)
    ]
    broken = cs.SolveResult(robot, robot.lengths, [], False, {**res.report, "subsets": subsets})
    message = _failed_paths_warning(broken)
    assert message is not None and message.count("\n") == 0
    assert message.startswith("warning: 24 path(s) failed")
    assert "{N,NE,SE} (2)" in message  # cables by name, not by index
    assert f"and {len(subsets) - WARNING_SUBSETS} more (see the --json report)" in message
    assert message.count("{") == WARNING_SUBSETS


def test_the_inverse_header_names_the_taut_cables(runner, tmp_path):
    text = (cs.io._robots_dir() / "table3.toml").read_text()
    for old, new in (('name = "1"', 'name = "N"'), ('name = "2"', 'name = "E"')):
        text = text.replace(old, new)
    robot = tmp_path / "named.toml"
    robot.write_text(text.replace('name = "3"', 'name = "W"'))
    code, out, err = runner(["inverse", str(robot), "--position", "3,4,6", "--taut", "N,E,W"])
    assert code == 0, err
    header = out.splitlines()[0]
    assert header.endswith("taut cables N,E,W"), header
    assert "[0, 1, 2]" not in header
