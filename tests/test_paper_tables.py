"""Tables I-IV of Carricato & Merlet, IEEE T-RO 29(1), 2013, checked at the published poses.

Every printed row is given to ``cs.check`` as it is printed (pose, taut cables); the tensions
must agree with the printed ones to the printed two decimals and the stability classes must be
the printed ones. The single exception is the planar class of Table I row 13, explained in
``paper.TABLE1_ROW13_PLANAR_PRINTED`` and tested on its own below.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import paper
import pytest

import cablestatics as cs

ROBOT_DIR = Path(__file__).resolve().parents[1] / "examples" / "robots"
PAPER_EXAMPLES = ["fig4", "fig5", "table3", "table4"]


def params(rows: list[paper.PaperRow]) -> list:
    """Parametrize over rows with ids such as ``table1-row3``."""
    return [pytest.param(row, id=row.id) for row in rows]


def check(row: paper.PaperRow, *, find_taut: bool = False) -> cs.CheckResult:
    """``cs.check`` at a printed row with the printed taut cables, or finding them itself."""
    return cs.check(row.robot(), row.pose(), taut=None if find_taut else list(row.taut))


def assert_printed_statics(res: cs.CheckResult, row: paper.PaperRow) -> None:
    """Taut set, cable lengths, equilibrium and tensions as printed."""
    assert list(res.taut) == list(row.taut)
    lengths = np.asarray(paper.robot_data(row.example)["lengths"], dtype=float)
    taut = list(row.taut)
    # Poses printed with 4 decimals put the taut cables within 1e-4 of their lengths.
    np.testing.assert_allclose(res.distances[taut], lengths[taut], rtol=1e-4)
    assert res.equilibrium
    assert res.residual <= 1e-4
    np.testing.assert_allclose(res.tensions, row.tensions, rtol=0, atol=paper.TENSION_ABS)
    slack = [i for i in range(len(lengths)) if i not in row.taut]
    np.testing.assert_array_equal(res.tensions[slack], 0.0)


@pytest.mark.parametrize("name", PAPER_EXAMPLES)
def test_robot_files_are_the_published_robots(name: str) -> None:
    data = paper.robot_data(name)
    assert name in cs.examples()
    for robot in (cs.Robot.from_toml(ROBOT_DIR / f"{name}.toml"), cs.example(name)):
        np.testing.assert_array_equal(robot.anchors, data["anchors"])
        np.testing.assert_array_equal(robot.attach, data["attach"])
        np.testing.assert_array_equal(robot.lengths, data["lengths"])
        np.testing.assert_array_equal(robot.gravity, paper.GRAVITY)
        np.testing.assert_array_equal(robot.center_of_mass, 0.0)
        assert robot.weight == data["weight"] == paper.WEIGHT
        assert list(robot.names) == [str(i + 1) for i in range(len(data["anchors"]))]
        assert len(robot.name) > 10


def test_mode_matrices_are_rotations() -> None:
    for theta in np.linspace(0.0, 2.0 * np.pi, 9):
        for rotation in (paper.rotation_mode_i(theta), paper.rotation_mode_ii(theta)):
            np.testing.assert_allclose(rotation @ rotation.T, np.eye(3), atol=1e-15)
            assert np.linalg.det(rotation) == pytest.approx(1.0)
        # Mode II turns y' against y: a half-turn about an axis in the xz-plane.
        assert np.trace(paper.rotation_mode_ii(theta)) == pytest.approx(-1.0)
        np.testing.assert_allclose(
            cs.Pose.from_matrix([0, 0, 0], paper.rotation_mode_ii(theta)).rotation_matrix,
            paper.rotation_mode_ii(theta),
            atol=1e-12,
        )


@pytest.mark.parametrize("row", params(paper.table1_rows()))
def test_table1(row: paper.PaperRow) -> None:
    res = check(row)
    assert_printed_statics(res, row)
    assert res.stability == row.spatial
    assert res.planar_stability == row.planar
    assert len(res.eigenvalues) == 6 - len(row.taut)


def test_table1_row13_planar_class_comes_from_the_taut_cable_alone() -> None:
    """Table I row 13: only cable 2 is taut, so the planar class is "<>" and not "<".

    Cable 2 hangs vertically from A2 with G below B2 and carries the whole weight; cable 1 is
    slack (``|B1 - A1| = 6.02 < 6.5``, Fig. 4(c)). In the vertical plane the platform keeps
    two freedoms: swinging about A2 raises G (positive), tipping about B2 lowers it (negative),
    so the planar reduced Hessian is indefinite. The printed "<" is the scalar obtained by
    keeping the slack cable 1 as a second constraint, which removes the tipping freedom.
    """
    row = paper.table1_rows()[12]
    assert (row.taut, row.planar_printed) == ((1,), paper.TABLE1_ROW13_PLANAR_PRINTED)
    robot, pose = row.robot(), row.pose()

    alone = cs.check(robot, pose, taut=[1])
    assert alone.distances[0] == pytest.approx(6.02, abs=0.005)
    assert alone.feasible
    assert alone.planar_stability == paper.TABLE1_ROW13_PLANAR == "<>"
    planar = np.sort(alone.planar_eigenvalues)
    assert len(planar) == 2
    assert planar[0] < 0.0 < planar[1]
    assert alone.stability == row.spatial == "<>"

    both = cs.check(robot, pose, taut=[0, 1])
    np.testing.assert_allclose(both.tensions, [0.0, 10.0], atol=1e-9)
    # Cable 1 is 0.48 shorter than its length there: it cannot really be taut.
    assert not both.feasible
    assert both.planar_stability == row.planar_printed == "<"
    assert len(both.planar_eigenvalues) == 1
    assert both.stability == "<>"


@pytest.mark.parametrize("row", params(paper.table2_rows()))
def test_table2(row: paper.PaperRow) -> None:
    res = check(row)
    assert_printed_statics(res, row)
    assert res.stability == row.spatial
    assert res.planar_stability == row.planar


def test_table2_row1_zero_eigenvalue_is_the_free_rotation_about_b1b2() -> None:
    row = paper.table2_rows()[0]
    res = check(row)
    assert res.stability == ">="
    scale = np.linalg.norm(res.hessian)
    eigenvalues = np.sort(res.eigenvalues)
    assert abs(eigenvalues[0]) <= 1e-8 * scale
    assert np.all(eigenvalues[1:] > 1e-3 * scale)
    # B1, B2 and G lie on the x axis: turning about it moves no attach point and costs nothing.
    turn = np.array([0.0, 0.0, 0.0, 1.0, 0.0, 0.0])
    assert np.linalg.norm(res.jacobian @ turn) <= 1e-12 * np.linalg.norm(res.jacobian)
    assert np.linalg.norm(res.hessian @ turn) <= 1e-8 * scale


@pytest.mark.parametrize("row", params(paper.table3_rows()))
def test_table3(row: paper.PaperRow) -> None:
    res = check(row)
    assert row.taut == (0, 1, 2)
    assert_printed_statics(res, row)
    assert res.stability == row.spatial
    assert len(res.eigenvalues) == 3
    # Three taut cables that are not in one vertical plane: no planar variant.
    assert res.planar_stability is None


@pytest.mark.parametrize("row", params(paper.table4_rows()))
def test_table4(row: paper.PaperRow) -> None:
    res = check(row)
    assert_printed_statics(res, row)
    assert res.stability == row.spatial
    assert len(res.eigenvalues) == 6 - len(row.taut)


def test_table4_row3_slack_cables_are_found() -> None:
    row = paper.table4_rows()[2]
    assert row.taut == (0, 2)
    given = check(row)
    found = check(row, find_taut=True)
    assert list(found.taut) == [0, 2]
    for res in (given, found):
        assert_printed_statics(res, row)
        assert res.stability == ">"
        assert res.feasible
        assert list(res.stretched) == []
        # Cables 2 and 4 are slack: shorter than their lengths.
        assert np.all(res.distances[[1, 3]] < np.array([7.0, 9.0]))
    np.testing.assert_allclose(found.eigenvalues, given.eigenvalues)


@pytest.mark.parametrize("row", params(paper.all_rows()))
def test_taut_cables_found_automatically(row: paper.PaperRow) -> None:
    res = check(row, find_taut=True)
    assert list(res.taut) == list(row.taut)
    assert res.stability == row.spatial
    np.testing.assert_allclose(res.tensions, row.tensions, rtol=0, atol=paper.TENSION_ABS)


def printed_feasible(rows: list[paper.PaperRow]) -> set[int]:
    """Rows whose printed tensions are all non-negative."""
    return {row.row for row in rows if np.all(row.tensions >= 0.0)}


@pytest.mark.parametrize(
    ("rows", "stable"),
    [
        pytest.param(paper.table1_rows(), {1}, id="table1"),
        pytest.param(paper.table3_rows(), {1}, id="table3"),
        pytest.param(paper.table4_rows(), {3}, id="table4"),
    ],
)
def test_only_the_narrated_equilibria_are_stable(rows: list[paper.PaperRow], stable: set) -> None:
    """Section IV-E: in Table I only G1 is stable; section V: Table III row 1, Table IV row 3."""
    results = {row.row: check(row) for row in rows}
    assert {k for k, res in results.items() if res.stable} == stable
    assert {k for k, res in results.items() if res.feasible} == printed_feasible(rows)


def test_table1_planar_model_calls_three_feasible_equilibria_stable() -> None:
    """Section IV-E: the planar H_r is positive at G1, G7 and G9; only G1 survives in space."""
    rows = paper.table1_rows()
    results = {row.row: check(row) for row in rows}
    feasible = printed_feasible(rows)
    assert feasible == {1, 2, 7, 8, 9, 13}
    assert {k for k in feasible if results[k].planar_stability == ">"} == {1, 7, 9}
    assert {k for k in feasible if results[k].stability == ">"} == {1}


def test_table2_only_g1_is_not_unstable() -> None:
    """Section IV-E, Example 2: planar minima at G1, G3, G5; in space only G1 is not unstable.

    G1 is a marginal minimum (">="): the platform may turn freely about B1B2, so it is not
    ``stable`` in the strict sense of a positive definite reduced Hessian.
    """
    rows = paper.table2_rows()
    results = {row.row: check(row) for row in rows}
    assert {k for k, res in results.items() if res.feasible} == {1, 2, 3, 4, 5, 6}
    assert {k for k, res in results.items() if res.planar_stability == ">"} == {1, 3, 5}
    assert {k for k, res in results.items() if res.stability in (">", ">=")} == {1}
    assert not any(res.stable for res in results.values())
