"""``cablestatics.paper``: the pairing of printed rows with computed equilibria, the tolerances,
and the one copy of the transcribed tables."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import paper
import pytest

import cablestatics as cs
from cablestatics import paper as cpaper

REPO = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def reproduction() -> cpaper.Reproduction:
    return cpaper.reproduce()


def test_there_is_one_copy_of_the_tables() -> None:
    package_copy = REPO / "python" / "cablestatics" / "data" / "paper_tables.json"
    assert paper.DATA_FILE.resolve() == package_copy.resolve()
    assert not (REPO / "tests" / "data" / "paper_tables.json").exists()


def test_reproduce_matches_every_printed_row(reproduction: cpaper.Reproduction) -> None:
    assert [t.number for t in reproduction.tables] == [1, 2, 3, 4]
    assert reproduction.ok
    assert reproduction.drifts() == []
    assert reproduction.disagreements == list(cpaper.KNOWN_DISAGREEMENTS)
    for table in reproduction.tables:
        assert len(table.rows) == len(cpaper.table_rows(table.number))
        assert table.unlisted == ()
        assert table.robot_differences == ()
        for row in table.rows:
            assert row.equilibrium is not None
            expected = "disagreement" if (row.table, row.row) == (1, 13) else "match"
            assert row.status == expected


def test_paired_equilibria_are_at_the_printed_poses(reproduction: cpaper.Reproduction) -> None:
    """Independently of the cells: each paired equilibrium sits at its printed pose, with the
    printed taut cables, and is the one numbered so in ``solve(..., all=True)``."""
    for table in reproduction.tables:
        decimals = table.info.position_decimals
        for row in table.rows:
            eq = row.equilibrium
            assert eq is not None and row.number is not None
            assert table.result[row.number - 1] is eq
            assert tuple(eq.taut) == row.printed.taut
            np.testing.assert_allclose(
                eq.position, row.printed.position, rtol=0, atol=10.0**-decimals
            )
            np.testing.assert_allclose(eq.pose.rotation_matrix, row.printed.rotation, atol=2e-4)


def test_unprinted_equilibria_are_the_infeasible_ones(reproduction: cpaper.Reproduction) -> None:
    """Section V: Tables II-IV print only equilibria with nonnegative tensions; Table I all."""
    counts = {t.number: (len(t.result), t.unprinted) for t in reproduction.tables}
    assert counts == {1: (13, 0), 2: (12, 6), 3: (40, 34), 4: (94, 91)}
    for table in reproduction.tables:
        paired = {id(row.equilibrium) for row in table.rows}
        left_out = [eq for eq in table.result if id(eq) not in paired]
        assert not any(eq.feasible for eq in left_out)


def test_pairing_needs_the_printed_taut_cables(reproduction: cpaper.Reproduction) -> None:
    """Table IV row 3 (cables 1 and 3 taut) has an infeasible equilibrium with cables 1, 3, 4
    taut within a few centimetres; the pairing must not take it."""
    table = reproduction.tables[3]
    row = table.rows[2]
    assert row.printed.taut == (0, 2)
    near = [
        eq
        for eq in table.result
        if tuple(eq.taut) == (0, 2, 3)
        and np.linalg.norm(eq.position - row.printed.position) < cpaper.MATCH_RADIUS
    ]
    assert len(near) == 1 and not near[0].feasible
    assert row.equilibrium is not None and tuple(row.equilibrium.taut) == (0, 2)


def test_tolerance_is_one_unit_in_the_last_printed_digit(
    reproduction: cpaper.Reproduction,
) -> None:
    table1, table2, table3, _ = reproduction.tables
    assert table1.rows[0].cell("Gx").tolerance == pytest.approx(1e-4)
    assert table2.rows[0].cell("Gz").tolerance == pytest.approx(1e-5)
    assert table3.rows[0].cell("e1").tolerance == pytest.approx(1e-6)
    assert table3.rows[0].cell("tau1").tolerance == pytest.approx(cpaper.TENSION_ABS)
    assert table3.rows[0].cell("spatial").tolerance is None
    # The largest difference anywhere is well inside one unit (the print is rounded).
    worst = max(
        abs(cell.difference) / cell.tolerance
        for table in reproduction.tables
        for row in table.rows
        for cell in row.cells
        if cell.tolerance is not None
    )
    assert worst < 0.6


def test_cells_in_the_papers_columns(reproduction: cpaper.Reproduction) -> None:
    columns = [[c.column for c in t.rows[0].cells] for t in reproduction.tables]
    assert columns[0] == ["mode", "Gx", "Gz", "theta", "tau1", "tau2", "planar", "spatial"]
    assert columns[1] == ["Gx", "Gz", "theta", "tau1", "tau2", "planar", "spatial"]
    assert columns[2] == ["e1", "e2", "e3", "x", "y", "z", "tau1", "tau2", "tau3", "spatial"]
    assert columns[3][-5:] == ["tau1", "tau2", "tau3", "tau4", "spatial"]


def test_printed_text_as_the_paper_prints_it(reproduction: cpaper.Reproduction) -> None:
    table1, table2 = reproduction.tables[:2]
    assert [row.cell("theta").printed_text() for row in table2.rows] == [
        "0",
        "2pi/3",
        "2.5410",
        "pi",
        "3.7422",
        "4pi/3",
    ]
    row13 = table1.rows[12]
    assert row13.cell("theta").printed_text() == "pi/2"
    assert (row13.cell("mode").printed, row13.cell("mode").expected) == ("-", "II")
    assert row13.cell("mode").status == "match"
    assert table1.rows[0].cell("tau1").printed_text() == "4.40"


def test_theta_differences_wrap_around_the_turn() -> None:
    cell = cpaper.Cell("theta", 0.0001, 2.0 * math.pi - 0.0001, 0.0001, 1e-4, 4, "match")
    assert cell.difference == pytest.approx(-0.0002)
    assert cell.computed_text() == "6.283085"


def test_documented_disagreement_is_the_planar_class_of_table1_row13(
    reproduction: cpaper.Reproduction,
) -> None:
    (known,) = cpaper.KNOWN_DISAGREEMENTS
    cell = reproduction.tables[0].rows[12].cell("planar")
    assert (cell.printed, cell.computed, cell.status) == ("<", "<>", "disagreement")
    assert known.where == "Table I row 13 planar H_r"
    # The reason holds: keeping the slack cable 1 as a constraint gives the printed class.
    row = paper.table1_rows()[12]
    both = cs.check(row.robot(), row.pose(), taut=[0, 1])
    assert both.planar_stability == known.printed


@pytest.mark.parametrize("bad", [0, 5, "V", "", "one", True, 2.5])
def test_unknown_tables_are_input_errors(bad) -> None:
    with pytest.raises(cs.InputError, match="unknown table"):
        cpaper.table_number(bad)
    with pytest.raises(cs.InputError):
        cpaper.reproduce([bad])


def test_reproduce_rejects_an_empty_selection_and_a_bad_seed() -> None:
    with pytest.raises(cs.InputError, match="no table"):
        cpaper.reproduce([])
    with pytest.raises(cs.InputError, match="seed"):
        cpaper.reproduce([1], seed=-1)


def test_the_seed_does_not_change_the_comparison() -> None:
    a, b = cpaper.reproduce([3], seed=0), cpaper.reproduce([3], seed=12345)
    assert b.seed == 12345 and b.ok
    for row_a, row_b in zip(a.tables[0].rows, b.tables[0].rows, strict=True):
        for ca, cb in zip(row_a.cells, row_b.cells, strict=True):
            if isinstance(ca.computed, float):
                assert ca.computed == pytest.approx(cb.computed, abs=1e-9)
            else:
                assert ca.computed == cb.computed
