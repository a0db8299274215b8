"""The homotopy direct problem from Python and the command line: the paper's Table III robot from
its cable lengths alone."""

from __future__ import annotations

import json
import warnings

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
        assert eq.certified is True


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


def _without_times(data: dict) -> dict:
    """The JSON of a solve without its timings, thread count, and where its start system came
    from (prepared in this process, or read from the cache: the same start system)."""
    report = dict(data["report"])
    report.pop("seconds")
    report.pop("threads")
    if report.get("start_system"):
        report["start_system"] = {k: v for k, v in report["start_system"].items() if k != "source"}
    report["subsets"] = [{k: v for k, v in s.items() if k != "seconds"} for s in report["subsets"]]
    return {**data, "report": report}


def test_result_does_not_depend_on_the_thread_count(table3_all):
    one = cs.solve(cs.example("table3"), method="homotopy", all=True, threads=1)
    two = cs.solve(cs.example("table3"), method="homotopy", all=True, threads=2)
    assert one.report["threads"] == 1 and two.report["threads"] == 2
    a, b = (json.dumps(_without_times(r.to_dict()), sort_keys=True) for r in (one, two))
    assert a == b
    assert a == json.dumps(_without_times(table3_all.to_dict()), sort_keys=True)


def test_progress_callback_sees_every_path():
    calls: list[tuple[int, int]] = []
    cs.solve(cs.example("table3"), method="homotopy", progress=lambda d, t: calls.append((d, t)))
    assert calls, "called at least once at the end"
    assert calls[-1] == (228, 228)
    assert all(0 <= d <= t == 228 for d, t in calls)
    assert [d for d, _ in calls] == sorted(d for d, _ in calls)


def test_an_exception_in_the_progress_callback_stops_the_solve():
    def fail(done: int, total: int) -> None:
        raise ValueError("enough")

    with pytest.raises(ValueError, match="enough"):
        cs.solve(cs.example("table3"), method="homotopy", progress=fail)


def test_a_keyboard_interrupt_in_the_progress_callback_returns_what_was_found():
    def stop(done: int, total: int) -> None:
        raise KeyboardInterrupt

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        res = cs.solve(cs.example("table3"), method="homotopy", progress=stop, prepare=False)
    kinds = [type(w.message) for w in caught]
    if res.complete:  # done before the first check, and the final report interrupted: all kept
        assert res.stopped is None and kinds == []
    else:
        assert res.stopped == "interrupted" and kinds == [cs.InterruptedWarning]


@pytest.mark.parametrize(
    ("option", "value"), [("threads", -1), ("threads", 1.5), ("progress", "yes")]
)
def test_bad_options_are_input_errors(option, value):
    with pytest.raises(cs.InputError, match=option):
        cs.solve(cs.example("table3"), method="homotopy", **{option: value})


def test_single_cable_families_carry_axis_and_feasible_arcs(table3_all):
    for eq in (eq for eq in table3_all if len(eq.taut) == 1):
        assert np.allclose(eq.family_axis, [0, 0, 1])  # gravity of the Table III robot
        # Not feasible: the listed member stretches the other cables least, and no angle helps.
        assert eq.family_arcs == []
        assert eq.tension_range is None
        d = eq.to_dict()
        assert d["family_arcs"] == [] and d["family_axis"] == [0.0, 0.0, 1.0]


def test_fig5_general_solver_lists_the_closed_form_configurations_as_families():
    # The general solver takes a collinear pair through the 2-2 closed form as well, then lists
    # each configuration as a family (the Rust tests compare the homotopy on this pair).
    robot = cs.example("fig5")
    homotopy = cs.solve(robot, method="homotopy", all=True)
    closed = cs.solve(robot, method="closed-form", all=True)
    two = [eq for eq in homotopy if list(eq.taut) == [0, 1]]
    assert len(two) == len([eq for eq in closed if list(eq.taut) == [0, 1]]) == 12
    for eq in closed:
        match = [h for h in two if np.allclose(h.position, eq.position, atol=1e-6)]
        assert len(match) == 1, eq.position
        (h,) = match
        assert h.stability == eq.stability and h.feasible == eq.feasible
        assert h.family == "rotation about the line B1B2 through G"
        b12 = h.pose.rotation_matrix @ (robot.attach[1] - robot.attach[0])
        assert np.linalg.norm(np.cross(h.family_axis, b12)) < 1e-9
        assert h.family_arcs == [(-np.pi, np.pi)]
        # The closed form describes the same family, with the same axis and arcs.
        assert eq.family == h.family
        assert np.linalg.norm(np.cross(eq.family_axis, b12)) < 1e-9
        assert eq.family_arcs == h.family_arcs


def test_cli_warns_about_failed_paths():
    from cablestatics.cli.solve import _failed_paths_warning

    res = cs.solve(cs.example("table3"), method="homotopy")
    assert _failed_paths_warning(res) is None
    report = dict(res.report)
    report["subsets"] = [dict(s) for s in report["subsets"]]
    report["subsets"][0]["failed"] = 3
    broken = cs.SolveResult(res.robot, res.lengths, res.equilibria, res.all, report)
    message = _failed_paths_warning(broken)
    assert message is not None and "3 path(s) failed" in message and "{1,2,3} (3)" in message
