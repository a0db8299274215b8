"""The homotopy direct problem from Python and the command line: the paper's Table III robot from
its cable lengths alone."""

from __future__ import annotations

import json

import numpy as np
import paper
import pytest

import cablestatics as cs

TABLE3 = "examples/robots/table3.toml"


@pytest.fixture(scope="module")
def table3_all() -> cs.SolveResult:
    return cs.solve(cs.example("table3"), method="homotopy", all=True)


def test_table3_has_the_six_feasible_equilibria_of_the_paper(table3_all):
    feasible = table3_all.feasible()
    assert len(feasible) == 6
    assert len(table3_all.stable()) == 1
    assert all(list(eq.taut) == [0, 1, 2] for eq in feasible)
    for row in paper.table3_rows():
        hits = [
            eq
            for eq in feasible
            if np.allclose(eq.position, row.position, atol=1e-5)
            and np.allclose(eq.tensions, row.tensions, atol=paper.TENSION_ABS)
        ]
        assert len(hits) == 1, row
        (eq,) = hits
        assert eq.stable == (row.row == 1)
        assert eq.stability == row.spatial
        assert eq.multiplicity == 1
        assert eq.family is None
        assert eq.certified is None


def test_feasible_only_is_the_default(table3_all):
    res = cs.solve(cs.example("table3"), method="homotopy")
    assert len(res) == 6
    assert res.report["equilibria"] == len(table3_all)
    assert res.report["method"] == "homotopy"


def test_report_lists_every_subset(table3_all):
    report = json.loads(json.dumps(table3_all.to_dict()))["report"]
    assert report["method"] == "homotopy"
    assert report["seed"] == 0
    assert report["seconds"] >= 0
    subsets = sorted(tuple(s["taut"]) for s in report["subsets"])
    assert subsets == [(0,), (0, 1), (0, 1, 2), (0, 2), (1,), (1, 2), (2,)]
    paths = {3: 156, 2: 24, 1: 0}
    for s in report["subsets"]:
        assert s["paths"] == paths[len(s["taut"])]
        assert s["finite"] + s["singular"] + s["at_infinity"] + s["failed"] == s["paths"]
        assert 0 <= s["real"] <= s["finite"]
        assert s["seconds"] >= 0


def test_single_cable_configurations_are_families(table3_all):
    single = [eq for eq in table3_all if len(eq.taut) == 1]
    assert single
    for eq in single:
        name = cs.example("table3").names[eq.taut[0]]
        assert eq.family == f"rotation about the vertical through cable {name}"
        assert not eq.feasible


def test_auto_uses_the_homotopy_for_three_cables():
    res = cs.solve(cs.example("table3"), method="auto")
    assert res.report["method"] == "homotopy"
    assert len(res) == 6


def test_auto_keeps_the_closed_form_for_two_cables():
    assert cs.solve(cs.example("fig4"), method="auto").report["method"] == "closed-form"


def test_cli_prints_the_six_feasible_rows(runner):
    code, out, err = runner(["solve", TABLE3, "--method", "auto"])
    assert code == 0, err
    rows = [line.split() for line in out.splitlines()]
    rows = [row for row in rows if row and row[0].isdigit()]
    assert len(rows) == 6
    assert [row[-1] for row in rows].count("stable") == 1
    assert "homotopy (seed 0)" in out
