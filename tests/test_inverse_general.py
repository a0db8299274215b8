"""The general inverse problem (position of G assigned, 3 to 5 taut cables): round trips with
the direct problem on the gallery's robots, completeness against an independent local search,
and bad input."""

from __future__ import annotations

import doctest
import json
import re
import time
from pathlib import Path

import numpy as np
import pytest
from clirun import run_runner, run_subprocess

import cablestatics as cs
from cablestatics.inverse import parse_conditions

pytest.importorskip("scipy")
from local_inverse import local_orientations

GENERIC = {3: 24, 4: 16, 5: 6}


def _same_orientation(p: np.ndarray, q: np.ndarray, tol: float = 1e-6) -> bool:
    return bool(min(np.abs(p - q).max(), np.abs(p + q).max()) < tol)


def _ratios(q: np.ndarray, k: int) -> list[str]:
    """``k`` ratios that ``q`` satisfies, over its largest component."""
    big = int(np.argmax(np.abs(q)))
    others = [i for i in range(4) if i != big][:k]
    return [f"e{i}/e{big}={float(q[i] / q[big])!r}" for i in others]


@pytest.fixture(scope="module")
def direct() -> dict[str, cs.SolveResult]:
    """Every real equilibrium of the gallery's 3-, 4- and 5-cable robots."""
    return {
        name: cs.solve(cs.example(name), all=True)
        for name in ("table3", "table4", "marionet3", "suspended5")
    }


@pytest.mark.parametrize("name", ["table3", "table4", "marionet3", "suspended5"])
def test_direct_equilibria_are_inverse_solutions(direct, name):
    robot = cs.example(name)
    full = [
        eq for eq in direct[name].equilibria if len(eq.taut) == robot.n_cables and eq.family is None
    ]
    assert full, "the gallery robot has equilibria with every cable taut"
    for eq in full[:4]:
        m = len(eq.taut)
        res = cs.inverse(robot, eq.position, fix=_ratios(eq.quaternion, m - 3))
        assert res.report["paths"] == GENERIC[m]
        assert res.report["failed"] == 0
        hits = [s for s in res if _same_orientation(s.quaternion, eq.quaternion)]
        assert len(hits) == 1
        s = hits[0]
        np.testing.assert_allclose(s.cable_lengths, robot.lengths, atol=1e-8)
        np.testing.assert_allclose(s.tensions, eq.tensions, atol=1e-6 * robot.weight)
        assert s.stability == eq.stability
        assert s.feasible == eq.feasible
        assert s.certified


def test_four_taut_cables_of_a_five_cable_robot(direct):
    robot = cs.example("suspended5")
    four = [eq for eq in direct["suspended5"].equilibria if len(eq.taut) == 4][:3]
    assert four
    for eq in four:
        res = cs.inverse(robot, eq.position, fix=_ratios(eq.quaternion, 1), taut=eq.taut)
        assert res.report["paths"] == 16
        hit = [s for s in res if _same_orientation(s.quaternion, eq.quaternion)]
        assert len(hit) == 1
        assert hit[0].stability == eq.stability
        taut = list(eq.taut)
        np.testing.assert_allclose(hit[0].cable_lengths[taut], robot.lengths[taut], atol=1e-8)


@pytest.mark.parametrize(
    ("name", "pulling"), [("table3", True), ("table4", True), ("suspended5", False)]
)
def test_inverse_solutions_are_direct_equilibria(direct, name, pulling):
    """Real solutions, their lengths fed to the direct problem: every one with positive tensions
    (the gallery's 5-cable robot has no feasible pose with its 5 cables taut; there, two
    solutions whatever their tensions, found among all the real equilibria)."""
    robot = cs.example(name)
    m = robot.n_cables
    eq = next(
        e
        for e in direct[name].equilibria
        if len(e.taut) == m and e.family is None and (e.feasible or not pulling)
    )
    res = cs.inverse(robot, eq.position, fix=_ratios(eq.quaternion, m - 3))
    chosen = [s for s in res if np.all(s.tensions > 0)] if pulling else list(res)[:2]
    assert chosen
    for s in chosen:
        back = cs.solve(robot.with_lengths(s.cable_lengths), all=not pulling)
        hit = [
            e
            for e in back.equilibria
            if _same_orientation(e.quaternion, s.quaternion)
            and np.abs(e.position - s.position).max() < 1e-6
        ]
        assert len(hit) == 1, f"{name}: solution {s.quaternion} not found by the direct problem"
        assert hit[0].stability == s.stability
        assert sorted(hit[0].taut) == list(range(m))


@pytest.mark.parametrize(
    ("name", "position", "fix"),
    [
        ("table3", [3.0, 4.0, 6.0], []),
        ("marionet3", None, []),
        ("table4", None, ["e1/e0=0.3"]),
        ("suspended5", None, ["e1=0.1", "e3/e2=-0.4"]),
    ],
)
def test_local_search_finds_nothing_new(direct, name, position, fix):
    robot = cs.example(name)
    if position is None:
        position = direct[name].equilibria[0].position.tolist()
    m = robot.n_cables
    res = cs.inverse(robot, position, fix=fix)
    local = local_orientations(robot, position, list(range(m)), parse_conditions(fix))
    assert local, "the local search converged somewhere"
    for q in local:
        assert any(_same_orientation(s.quaternion, q) for s in res), f"{name}: missed {q}"


def test_every_solution_is_an_equilibrium_at_the_position():
    robot = cs.example("table4")
    res = cs.inverse(robot, [0.5, 0.3, -4.0], fix={"e3/e0": 0.1})
    assert len(res) > 0
    for s in res:
        np.testing.assert_allclose(s.position, [0.5, 0.3, -4.0], atol=1e-12)
        assert abs(s.quaternion[3] / s.quaternion[0] - 0.1) < 1e-9
        check = cs.check(robot.with_lengths(s.cable_lengths), s.pose, taut=s.taut)
        assert check.equilibrium and check.stability == s.stability
        np.testing.assert_allclose(check.tensions, s.tensions, atol=1e-9 * robot.weight)


def test_two_cable_robot_uses_the_closed_form():
    robot = cs.example("fig4")
    eq = cs.solve(robot).stable()[0]
    res = cs.inverse(robot, eq.position)
    assert res.report is None
    assert any(_same_orientation(s.quaternion, eq.quaternion) for s in res)
    with pytest.raises(cs.MethodError, match="vertical plane"):
        cs.inverse(robot, eq.position + np.array([0.0, 0.5, 0.0]))


def test_point_mass_is_a_clear_error():
    robot = cs.example("skycam4")
    with pytest.raises(cs.MethodError, match="point mass"):
        cs.inverse(robot, [0.0, 0.0, -2.0], fix=["e1=0.1"])


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"fix": ["e1=0.2"]}, "exactly 0 quaternion conditions"),
        ({"position": [1.0, float("nan"), 2.0]}, "finite"),
        ({"position": [1.0, 2.0]}, "three numbers"),
        ({"taut": [0, 1]}, "3, 4 or 5 taut cables"),
        ({"taut": [0, 1, 1]}, "twice"),
        ({"taut": [0, 1, 7]}, "out of range"),
        ({"seed": -1}, "seed"),
    ],
)
def test_bad_input(kwargs, message):
    robot = cs.example("table3")
    args = {"position": [3.0, 4.0, 6.0], **kwargs}
    position = args.pop("position")
    with pytest.raises(cs.InputError, match=message):
        cs.inverse(robot, position, **args)


@pytest.mark.parametrize(
    ("fix", "message"),
    [
        (["e1==2"], "not of the form"),
        (["e5=1"], "not of the form"),
        (["e0=1"], "not a ratio"),
        ({"e1/e1": 1.0}, "not a ratio"),
        ({"e1/e0": "x"}, "must be a number"),
        ({"e1/e0": float("inf")}, "finite"),
        (["e1=0.2", "e1/e0=0.3"], "given twice"),
        ([3], "expected a string"),
        (42, "must be a dict or a list"),
    ],
)
def test_malformed_conditions(fix, message):
    with pytest.raises(cs.InputError, match=message):
        cs.inverse(cs.example("table4"), [0.5, 0.3, -4.0], fix=fix)


def test_conditions_count_for_four_and_five_cables():
    with pytest.raises(cs.InputError, match="exactly 1 quaternion condition "):
        cs.inverse(cs.example("table4"), [0.5, 0.3, -4.0])
    with pytest.raises(cs.InputError, match="exactly 2 quaternion conditions"):
        cs.inverse(cs.example("suspended5"), [0.0, 0.0, 1.0], fix=["e1=0.1"])


def test_cli_table_and_json():
    code, out, err = run_runner(["ik", "table3", "--position", "3,4,6"])
    assert code == 0, err
    assert "rho 1" in out and "paths 24: 24 finite" in out
    code, out, err = run_runner(
        ["ik", "table4", "--position", "0.5,0.3,-4", "--fix", "e3=0.1", "--json"]
    )
    assert code == 0, err
    data = json.loads(out)
    assert data["report"]["paths"] == 16 and data["query"]["fix"] == ["e3/e0=0.1"]
    api = cs.inverse(cs.example("table4"), [0.5, 0.3, -4.0], fix={"e3/e0": 0.1})
    assert len(data["solutions"]) == len(api)
    for got, want in zip(data["solutions"], api, strict=True):
        np.testing.assert_allclose(got["quaternion"], want.quaternion, atol=1e-12)
        np.testing.assert_allclose(got["cable_lengths"], want.cable_lengths, atol=1e-12)


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--position", "3,4,6", "--fix", "e1=0.2"], "exactly 0 quaternion conditions"),
        (["--position", "3,4,6", "--fix", "e1==0.2"], "not of the form"),
        (["--position", "3,nan,6"], "not a finite number"),
        (["--position", "3,4"], "expected 3 comma-separated numbers"),
        (["--position", "3,4,6", "--taut", "1,2"], "3, 4 or 5 taut cables"),
        (["--position", "3,4,6", "--taut", "1,2,9"], "--taut"),
        (["--position", "3,4,6", "--x", "1"], "cannot be combined with --x"),
        (["--fix", "e1=0.2"], "go with --position"),
    ],
)
def test_cli_bad_input(args, message):
    code, _out, err = run_runner(["ik", "table3", *args])
    assert code == 2
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error:") and message in lines[0], err


def test_cli_subprocess_exit_code():
    code, _out, err = run_subprocess(["ik", "table3", "--position", "3,4,6", "--fix", "e1=1"])
    assert code == 2 and err.strip().startswith("error:") and len(err.strip().splitlines()) == 1


def test_solve_time_is_milliseconds():
    """Not a benchmark: a guard that a solve stays far from the direct problem's cost."""
    for name, fix in (("table3", []), ("table4", ["e1=0.3"]), ("suspended5", ["e1=0.1", "e2=0"])):
        robot = cs.example(name)
        start = time.perf_counter()
        cs.inverse(robot, [0.3, 0.2, 0.5], fix=fix)
        assert time.perf_counter() - start < 5.0


def test_docs_examples_run_as_printed():
    page = Path(__file__).resolve().parents[1] / "docs" / "inverse.md"
    blocks = re.findall(r"^```python\n(.*?)^```", page.read_text(), flags=re.S | re.M)
    assert blocks
    runner = doctest.DocTestRunner(optionflags=doctest.ELLIPSIS)
    for k, source in enumerate(blocks):
        test = doctest.DocTestParser().get_doctest(source, {}, f"inverse.md[{k}]", str(page), 0)
        runner.run(test)
    assert runner.summarize(verbose=False).failed == 0


def test_statically_indeterminate_pose_is_listed_not_dropped():
    """A square robot hanging level under its centre: the four cables can share the load in
    many ways, so the multipliers are not isolated and the paths end at singular points; the
    level pose is still listed (uncertified), and the report counts the singular paths."""
    square = [[1, 1, 0], [-1, 1, 0], [-1, -1, 0], [1, -1, 0]]
    robot = cs.Robot(square, np.array(square) * 0.2, weight=1.0)
    res = cs.inverse(robot, [0.0, 0.0, -2.0], fix=["e3=0"])
    assert res.report["singular"] > 0
    assert sum(res.report[k] for k in ("finite", "singular", "at_infinity", "failed")) == 16
    level = [s for s in res if _same_orientation(s.quaternion, np.array([1.0, 0, 0, 0]), 1e-5)]
    assert len(level) == 1
    assert level[0].certified is False and level[0].stability == ">"
    assert cs.check(robot.with_lengths(level[0].cable_lengths), level[0].pose).equilibrium


def test_inverse_along_a_walk_has_the_solutions_of_separate_solves():
    robot = cs.example("table4")
    walk = [[0.5 + 0.05 * k, 0.3, -4.0 + 0.02 * k] for k in range(6)]
    along = cs.inverse_along(robot, walk, fix={"e3/e0": 0.1})
    assert [r.report["start"] for r in along] == ["generic"] + ["warm"] * 5
    for position, result in zip(walk, along, strict=True):
        alone = cs.inverse(robot, position, fix={"e3/e0": 0.1})
        assert alone.report["start"] == "generic"
        assert len(result) == len(alone)
        for a, b in zip(result, alone, strict=True):
            np.testing.assert_allclose(a.quaternion, b.quaternion, atol=1e-9)
            np.testing.assert_allclose(a.cable_lengths, b.cable_lengths, rtol=1e-9)
            assert a.stability == b.stability
    cold = cs.inverse_along(robot, walk, fix={"e3/e0": 0.1}, warm_start=False)
    assert {r.report["start"] for r in cold} == {"generic"}


@pytest.mark.parametrize(
    ("positions", "message"),
    [
        ([1.0, 2.0, 3.0], r"shape \(k, 3\), got shape \(3,\)"),
        ([[1.0, 2.0]], r"got shape \(1, 2\)"),
        ([[1.0, 2.0, float("nan")]], "positions\\[0\\]"),
    ],
)
def test_inverse_along_refuses_positions_of_a_wrong_shape(positions, message):
    with pytest.raises(cs.InputError, match=message):
        cs.inverse_along(cs.example("table3"), positions)
