"""``cablestatics paper``: Tables I-IV recomputed from the cable lengths beside the printed values.

The printed values the comparison must use are read here straight from the package's JSON
transcription; drifts are provoked by changing one printed value or one robot length in process
and must give exit status 3 with a line naming what drifted.
"""

from __future__ import annotations

import copy
import json
from pathlib import Path

import numpy as np
import paper
import pytest
from clirun import Run

import cablestatics as cs
import cablestatics.paper.data
import cablestatics.paper.reproduction

NUMERALS = ("I", "II", "III", "IV")


def printed_rows(table: int) -> list[list]:
    return paper.TABLES[f"table{table}"]["rows"]


def perturbed(monkeypatch: pytest.MonkeyPatch, change) -> None:
    """Make the package read a copy of the printed tables changed by ``change(tables)``."""
    tables = copy.deepcopy(paper.TABLES)
    change(tables)
    monkeypatch.setattr(cablestatics.paper.data, "printed_tables", lambda: copy.deepcopy(tables))


def drift_lines(stderr: str) -> list[str]:
    lines = [line for line in stderr.splitlines() if line.strip()]
    assert lines, "expected drift lines on stderr"
    assert all(line.startswith("drift: ") for line in lines), stderr
    return lines


def test_paper_exits_0_and_shows_all_four_tables(run: Run) -> None:
    code, out, err = run(["paper"])
    assert code == 0, err
    assert err == ""
    for numeral in NUMERALS:
        assert f"Table {numeral} " in out
    # Every printed row appears with its computed partner.
    total = sum(len(printed_rows(k)) for k in (1, 2, 3, 4))
    assert out.count("computed #") == total == 28
    assert f"All {total} printed rows are reproduced" in out
    assert "drift" not in out
    # The documented disagreement is named, with its reason.
    assert "Table I row 13 planar H_r: computed <>, printed <." in out
    assert "slack cable imposes no constraint" in out
    assert "Table I row 13 mode: printed -, read as II" in out
    # Counts of what the paper leaves out, per table.
    assert "computed 40 real equilibria (6 feasible, 1 stable)" in out
    assert "34 infeasible ones rightly not printed" in out


def test_json_is_valid_and_every_row_is_matched(runner: Run) -> None:
    code, out, err = runner(["paper", "--json"])
    assert code == 0, err
    data = json.loads(out)
    assert data["ok"] is True
    assert data["drifts"] == []
    assert [t["table"] for t in data["tables"]] == [1, 2, 3, 4]
    for table in data["tables"]:
        rows = printed_rows(table["table"])
        assert table["printed_rows"] == len(table["rows"]) == len(rows)
        assert table["matched"] == len(rows)
        assert table["unlisted"] == []
        assert table["robot_differences"] == []
        numbers = [row["number"] for row in table["rows"]]
        assert None not in numbers
        assert len(set(numbers)) == len(numbers)
        for row, printed in zip(table["rows"], rows, strict=True):
            expected = "match"
            if (table["table"], row["row"]) == (1, 13):
                expected = "disagreement"
            assert row["status"] == expected
            # The printed values compared are the transcribed ones, in the paper's columns
            # (Tables III-IV without e0 = 1).
            assert [cell["printed"] for cell in row["cells"]] == (
                printed if table["table"] <= 2 else printed[1:]
            )
            for cell in row["cells"]:
                if cell["tolerance"] is None:
                    assert cell["computed"] == cell["expected"] or expected == "disagreement"
                    continue
                assert abs(cell["difference"]) <= cell["tolerance"]
                if cell["column"] != "theta":
                    assert cell["difference"] == pytest.approx(cell["computed"] - cell["printed"])
    (disagreement,) = data["disagreements"]
    assert (disagreement["table"], disagreement["row"], disagreement["column"]) == (1, 13, "planar")
    assert (disagreement["printed"], disagreement["computed"]) == ("<", "<>")
    assert data["figures"] == []


def test_json_tensions_are_within_001_of_the_print(runner: Run) -> None:
    code, out, _ = runner(["paper", "--json", "--table", "3"])
    assert code == 0
    (table,) = json.loads(out)["tables"]
    for row, printed in zip(table["rows"], printed_rows(3), strict=True):
        cells = {cell["column"]: cell for cell in row["cells"]}
        computed = [cells[f"tau{i}"]["computed"] for i in (1, 2, 3)]
        np.testing.assert_allclose(computed, printed[7:10], rtol=0, atol=0.01)


def test_a_drifting_printed_tension_exits_3(runner: Run, monkeypatch) -> None:
    def change(tables: dict) -> None:
        tables["table3"]["rows"][1][7] = 6.90  # printed 6.84, computed 6.8433

    perturbed(monkeypatch, change)
    code, out, err = runner(["paper", "--table", "3"])
    assert code == 3
    (line,) = drift_lines(err)
    assert line.startswith("drift: Table III row 2 tau1: computed 6.8433, printed 6.90")
    assert "tolerance 0.01" in line
    assert "1 difference(s) from the paper" in out


def test_a_drifting_class_exits_3_also_with_json(runner: Run, monkeypatch) -> None:
    def change(tables: dict) -> None:
        tables["table4"]["rows"][2][-1] = "<>"  # printed ">"

    perturbed(monkeypatch, change)
    code, out, err = runner(["paper", "--table", "IV", "--json"])
    assert code == 3
    (line,) = drift_lines(err)
    assert line == "drift: Table IV row 3 spatial H_r: computed >, printed <>"
    data = json.loads(out)
    assert data["ok"] is False
    assert data["drifts"] == [line.removeprefix("drift: ")]
    assert data["tables"][0]["rows"][2]["status"] == "drift"


def test_a_printed_row_that_is_not_found_is_reported_with_the_unlisted_equilibrium(
    runner: Run, monkeypatch
) -> None:
    def change(tables: dict) -> None:
        tables["table3"]["rows"][0][4] += 1.0  # x of the stable row, 1 m off

    perturbed(monkeypatch, change)
    code, _, err = runner(["paper", "--table", "3"])
    assert code == 3
    lines = drift_lines(err)
    assert any(line.startswith("drift: Table III row 1: not found") for line in lines)
    assert any(
        "computed equilibrium #1 (feasible, taut 1, 2, 3" in line and "is not printed" in line
        for line in lines
    )


def test_a_changed_robot_length_exits_3(runner: Run, monkeypatch) -> None:
    original = cablestatics.paper.reproduction.example

    def longer(name: str) -> cs.Robot:
        robot = original(name)
        if name == "fig4":
            robot = robot.with_lengths([6.5, 6.52])
        return robot

    monkeypatch.setattr(cablestatics.paper.reproduction, "example", longer)
    code, _, err = runner(["paper", "--table", "1"])
    assert code == 3
    lines = drift_lines(err)
    assert lines[0] == (
        "drift: Table I: the built-in robot has cable lengths [6.5, 6.52], the paper [6.5, 6.5]"
    )
    # 2 cm more cable moves the poses and tensions beyond the printed digits.
    assert any(" Gz: computed " in line for line in lines)
    assert any(" tau2: computed " in line for line in lines)


def test_the_documented_disagreement_must_show(runner: Run, monkeypatch) -> None:
    """If the print said what we compute, the documentation of the disagreement would be wrong."""

    def change(tables: dict) -> None:
        tables["table1"]["rows"][12][6] = "<>"

    perturbed(monkeypatch, change)
    code, _, err = runner(["paper", "--table", "1"])
    assert code == 3
    (line,) = drift_lines(err)
    assert "Table I row 13 planar H_r: the documented disagreement" in line


def test_output_writes_figs_4_and_5(runner: Run, tmp_path: Path) -> None:
    import matplotlib.image

    target = tmp_path / "new" / "figures"
    code, out, err = runner(["paper", "--table", "3", "-o", str(target)])
    assert code == 0, err
    for name in ("fig4.png", "fig5.png"):
        path = target / name
        assert f"wrote {path}" in out
        assert path.stat().st_size > 30_000
        image = matplotlib.image.imread(path)
        assert image.shape[0] > 600 and image.shape[1] > 600
        rgb = np.round(image[..., :3] * 255).astype(np.uint32)
        colours = np.unique((rgb[..., 0] << 16) | (rgb[..., 1] << 8) | rgb[..., 2])
        assert len(colours) > 50
        # Not a blank page: a fair share of the pixels is not white.
        ink = np.any(image[..., :3] < 0.9, axis=-1)
        assert 0.02 < ink.mean() < 0.6


def test_output_in_json_lists_the_figures(runner: Run, tmp_path: Path) -> None:
    code, out, _ = runner(["paper", "--table", "2", "--json", "-o", str(tmp_path)])
    assert code == 0
    assert json.loads(out)["figures"] == [str(tmp_path / "fig4.png"), str(tmp_path / "fig5.png")]


def test_tables_and_seed_options(runner: Run) -> None:
    code, out, _ = runner(["paper", "--table", "III", "--table", "1,2", "--seed", "7", "--json"])
    assert code == 0
    data = json.loads(out)
    assert data["seed"] == 7
    assert [t["table"] for t in data["tables"]] == [1, 2, 3]
    code, out, _ = runner(["paper", "--table", "2"])
    assert code == 0
    assert "Table II " in out and "Table I " not in out and "Table III " not in out


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--table", "5"], 'unknown table "5"'),
        (["--table", "V"], 'unknown table "V"'),
        (["--table", ","], "expected a table number"),
        (["--seed", "-1"], "--seed"),
    ],
)
def test_bad_options_exit_2_with_one_line(run: Run, args: list[str], message: str) -> None:
    code, out, err = run(["paper", *args])
    assert code == 2
    assert out == ""
    (line,) = err.strip().splitlines()
    assert line.startswith("error: ")
    assert message in line


def test_unwritable_output_exits_2_with_one_line(run: Run, tmp_path: Path) -> None:
    blocker = tmp_path / "a-file"
    blocker.write_text("not a directory\n")
    for target, message in (
        (blocker, "exists and is not a directory"),
        (blocker / "sub", "cannot create directory"),
    ):
        code, out, err = run(["paper", "--table", "1", "-o", str(target)])
        assert code == 2
        assert out == ""
        (line,) = err.strip().splitlines()
        assert line.startswith("error: -o: ")
        assert message in line


def test_readme_lists_the_paper_command() -> None:
    readme = (Path(__file__).resolve().parents[2] / "README.md").read_text()
    assert "`cablestatics paper" in readme
    assert "docs/paper.md" in readme
