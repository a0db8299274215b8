"""Tables of equilibria fit the terminal without cutting a number, show readable orientations
and label units (``cablestatics.cli.display``)."""

from __future__ import annotations

import json
import re

import numpy as np
import pytest
from clirun import run_subprocess

import cablestatics as cs
from cablestatics.orientation import axis_angle, tilt


def table(out: str) -> list[str]:
    """The table's lines: from the header to the line under it that explains or summarises."""
    lines = out.splitlines()[1:]
    end = next(k for k, line in enumerate(lines) if re.match(r"(tilt|rotation|left out)", line))
    return lines[:end]


def rows(out: str) -> list[str]:
    """The table's row lines: those that start with an equilibrium's number."""
    return [line for line in out.splitlines() if re.match(r"^\s*\d+\s", line)]


def test_table_three_fits_100_columns_with_every_quantity(monkeypatch):
    """The acceptance case: #, orientation (tilt, angle, axis), G, every tension, the class
    and feasibility, in 100 columns or fewer."""
    monkeypatch.setenv("COLUMNS", "100")
    code, out, err = run_subprocess(["solve"])
    assert code == 0, err
    lines = out.splitlines()
    assert max(len(line) for line in table(out)) <= 100
    assert lines[1].split() == [
        "#", "tilt", "rotation", "axis", "G", "(x,", "y,", "z)", "tau", "1", "tau", "2",
        "tau", "3", "H_r",
    ]  # fmt: skip
    assert lines[2].split() == ["[deg]", "[deg]", "(base", "frame)", "[m]", "[N]", "[N]", "[N]"]
    data = json.loads(run_subprocess(["solve", "--json"])[1])
    for line, eq in zip(rows(out), data["equilibria"], strict=True):
        cells = line.split()
        q = eq["quaternion"]
        assert float(cells[1]) == pytest.approx(tilt(q, (0, 0, 1)), abs=0.051)
        assert float(cells[2]) == pytest.approx(axis_angle(q)[0], abs=0.051)
        taus = [float(c) for c in cells[9:12]]
        assert taus == pytest.approx(eq["tensions"], abs=0.0051)
        assert cells[12] == eq["stability"]
        assert cells[13] == ("stable" if eq["stable"] else "feasible")


def test_a_pipe_gets_100_columns_and_wide_gets_every_column(monkeypatch):
    monkeypatch.delenv("COLUMNS", raising=False)
    code, out, _ = run_subprocess(["solve", "--all"])
    assert code == 0
    assert max(len(line) for line in rows(out)) <= 100
    assert "left out to fit 100 columns: tilt (--wide shows every column)" in out
    code, wide, _ = run_subprocess(["solve", "--all", "--wide"])
    assert code == 0
    assert "left out" not in wide
    assert wide.splitlines()[1].split()[:2] == ["#", "tilt"]
    assert max(len(line) for line in rows(wide)) > 100


@pytest.mark.parametrize(("robot", "columns"), [("cogiro8", "100"), ("table4", "60")])
def test_many_tensions_wrap_and_no_number_is_cut(monkeypatch, robot, columns):
    """CoGiRo's 8 tensions do not fit beside the pose in 100 columns: they wrap into one
    column of name-value pairs. Too narrow for the pose columns alone (Table IV in 60), the
    table is wider than asked but whole."""
    monkeypatch.setenv("COLUMNS", columns)
    code, out, err = run_subprocess(["solve", robot])
    assert code == 0, err
    data = cs.solve(cs.example(robot), progress=False).to_dict()
    n = cs.example(robot).n_cables
    assert "tensions" in out.splitlines()[1].split()
    width = max(len(line) for line in table(out))
    assert width <= int(columns) if robot == "cogiro8" else width > int(columns)
    blocks = re.split(r"\n\s*\n", "\n".join(table(out)))
    numbered = [b for b in blocks if rows(b)]
    assert len(numbered) == len(data["equilibria"])
    decimals = 0 if robot == "cogiro8" else 2
    for block, eq in zip(numbered, data["equilibria"], strict=True):
        pairs = dict(re.findall(r"(?<![\w.+-])(\d) +(slack|[+-]\d+(?:\.\d+)?)(?![\w.])", block))
        assert sorted(pairs) == [str(k) for k in range(1, n + 1)]
        for k, tension in enumerate(eq["tensions"]):
            if k in eq["taut"]:
                assert float(pairs[str(k + 1)]) == pytest.approx(tension, abs=0.51 * 10**-decimals)
            else:
                assert pairs[str(k + 1)] == "slack"


def test_orientation_forms_state_their_convention(monkeypatch):
    monkeypatch.setenv("COLUMNS", "200")
    code, out, _ = run_subprocess(["solve", "--orientation", "rpy"])
    assert code == 0
    assert "(roll, pitch, yaw)" in out.splitlines()[1]
    assert "R = Rz(yaw) Ry(pitch) Rx(roll) about the base axes" in out
    code, out, _ = run_subprocess(["solve", "--orientation", "quaternion"])
    assert code == 0
    first = rows(out)[0]
    q = [float(v) for v in re.search(r"\(([^)]*)\)", first).group(1).split(",")]
    assert np.linalg.norm(q) == pytest.approx(1.0, abs=1e-5) and q[0] >= 0


def test_units_label_the_headers_and_a_millimetre_robot_gets_a_hint(tmp_path, monkeypatch):
    monkeypatch.setenv("COLUMNS", "200")
    data = cs.example("table3").to_dict()
    for cable in data["cable"]:
        cable["anchor"] = [1000 * v for v in cable["anchor"]]
        cable["attach"] = [1000 * v for v in cable["attach"]]
        cable["length"] *= 1000
    unstated = tmp_path / "unstated.toml"
    stated = tmp_path / "stated.toml"
    unstated.write_text(toml(data))
    stated.write_text(toml({**data, "units": "mm"}))
    code, out, err = run_subprocess(["solve", str(unstated)])
    assert code == 0
    assert err.count("\n") == 1 and err.startswith("hint: ")
    assert 'add units = "mm"' in err
    code, out, err = run_subprocess(["solve", str(stated)])
    assert code == 0 and err == ""
    assert "[mm]" in out.splitlines()[2].split()
    position = rows(out)[0]
    assert "+2931.3" in position  # G in millimetres, one decimal
    bad = tmp_path / "bad.toml"
    bad.write_text(toml({**data, "units": "km"}))
    code, out, err = run_subprocess(["solve", str(bad)])
    assert code == 2 and out == ""
    assert err.count("\n") == 1 and 'units must be one of "m", "cm", "mm"' in err


def toml(data: dict) -> str:
    """A robot file from the mapping of ``Robot.to_dict``."""

    def value(v: object) -> str:
        return json.dumps(v)

    top = [f"{key} = {value(v)}" for key, v in data.items() if key != "cable"]
    cables = [
        "[[cable]]\n" + "\n".join(f"{key} = {value(v)}" for key, v in cable.items())
        for cable in data["cable"]
    ]
    return "\n".join(top) + "\n\n" + "\n\n".join(cables) + "\n"
