"""Adversarial geometry: designs and lengths at the edges of what the solver handles.

Each case is a robot that real users build by accident or on purpose: attach points almost on a
line through G, anchors almost (or exactly) at the same place, a robot lying in one vertical
plane, lengths with no feasible equilibrium or at the edge of reachability, cables just taut
with no tension, and weights of a microgram or a million tonnes.

For every case the rule is the same. Either the answer is complete and certified, or the report
says which subsets are uncertain and the CLI warns:

- every listed equilibrium re-checks as an equilibrium at its pose, with its taut cables at
  their lengths;
- every listed isolated feasible equilibrium of 2 to 6 taut cables is certified, unless its
  subset reports failed or singular paths;
- a subset with failed paths is named in the CLI's warning;
- a local solver started from random poses in every taut subset finds no real equilibrium that
  the solver missed, except in subsets that report failed paths (there the miss is declared).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pytest
from clirun import run_runner
from local_search import Comparison, compare, length_scale

import cablestatics as cs
from cablestatics.cli.solve import _failed_paths_warning

#: Random starts of the local solver per taut subset.
STARTS = 30


def _edited(name: str, edit) -> cs.Robot:
    data = cs.example(name).to_dict()
    edit(data)
    return cs.Robot.from_dict(data)


def _move_anchor(name: str, i: int, onto: int, offset: float) -> cs.Robot:
    def edit(data):
        target = data["cable"][onto]["anchor"]
        data["cable"][i]["anchor"] = [target[0] + offset, target[1], target[2]]

    return _edited(name, edit)


def _near_collinear(offset: float) -> cs.Robot:
    """A 3-cable robot whose attach points lie on a line through G, but for one that is
    ``offset`` off it."""
    return cs.Robot(
        anchors=[[0, 0, 0], [6, 0, 0], [3, 5, 0]],
        attach=[[-0.5, 0, 0], [0.5, 0, 0], [0.2, offset, 0]],
        weight=10.0,
        gravity=[0, 0, 1],
        lengths=[5.0, 5.5, 5.2],
        name=f"attach points {offset:g} off a line through G",
    )


def _vertical_plane() -> cs.Robot:
    """Anchors and attach points all in the vertical plane y = 0."""
    return cs.Robot(
        anchors=[[0, 0, 0], [8, 0, 0], [4, 0, -1]],
        attach=[[-0.6, 0, 0], [0.6, 0, 0], [0, 0, -0.4]],
        weight=10.0,
        gravity=[0, 0, 1],
        lengths=[5.0, 5.5, 4.0],
        name="planar robot",
    )


def _just_reaching(extra: float) -> cs.Robot:
    """The Fig. 4 robot with its cables just long enough to span the anchors with the platform
    between them: rho_1 + |B1 B2| + rho_2 = |A1 A2| (1 + extra)."""
    robot = cs.example("fig4")
    span = float(np.linalg.norm(robot.anchors[1] - robot.anchors[0]))
    bar = float(np.linalg.norm(robot.attach[1] - robot.attach[0]))
    free = span * (1 + extra) - bar
    return robot.with_lengths([0.45 * free, 0.55 * free])


def _just_taut(slack: float) -> cs.Robot:
    """The Table III robot with cable 3 let out by ``slack`` (relative) beyond its distance at the
    stable equilibrium: a cable just slack (or just taut, at zero tension)."""
    robot = cs.example("table3")
    eq = cs.solve(robot, progress=False).stable()[0]
    lengths = np.array(robot.lengths, dtype=float)
    lengths[2] = eq.distances[2] * (1 + slack)
    return robot.with_lengths(lengths)


def _weighted(weight: float) -> cs.Robot:
    return _edited("table3", lambda data: data.update(weight=weight))


@dataclass(frozen=True)
class Case:
    name: str
    build: object

    def robot(self) -> cs.Robot:
        return self.build()


CASES = [
    Case("near-collinear attach points 1e-9", lambda: _near_collinear(1e-9)),
    Case("near-collinear attach points 1e-6", lambda: _near_collinear(1e-6)),
    Case("near-coincident anchors 1e-9", lambda: _move_anchor("table3", 1, 0, 1e-9)),
    Case("coincident anchors", lambda: _move_anchor("table3", 1, 0, 0.0)),
    Case("near-coincident anchors 1e-6, 4 cables", lambda: _move_anchor("table4", 3, 2, 1e-6)),
    Case("everything in a vertical plane", _vertical_plane),
    Case(
        "no feasible equilibrium (short cables)",
        lambda: cs.example("table3").with_lengths([1, 1, 1]),
    ),
    Case("edge of reachability", lambda: _just_reaching(1e-6)),
    Case("cable just taut at zero tension", lambda: _just_taut(0.0)),
    Case("cable slack by 1e-9", lambda: _just_taut(1e-9)),
    Case("weight 1e-6 N", lambda: _weighted(1e-6)),
    Case("weight 1e9 N", lambda: _weighted(1e9)),
    Case("Fig. 5 robot", lambda: cs.example("fig5")),
    Case(
        "Fig. 5 robot perturbed by 1e-7",
        lambda: _edited("fig5", lambda data: data["cable"][1].update(attach=[-0.5, 1e-7, 1.0e-7])),
    ),
]

_SOLVED: dict[str, tuple[cs.Robot, cs.SolveResult]] = {}
_COMPARED: dict[str, Comparison] = {}


def solved(case: Case) -> tuple[cs.Robot, cs.SolveResult]:
    if case.name not in _SOLVED:
        robot = case.robot()
        _SOLVED[case.name] = (robot, cs.solve(robot, all=True, progress=False))
    return _SOLVED[case.name]


def _uncertain(result: cs.SolveResult) -> dict[frozenset[int], dict]:
    """The subsets whose paths did not all end at a regular point."""
    return {
        frozenset(s["taut"]): s
        for s in result.report.get("subsets") or []
        if s["failed"] or s["singular"]
    }


IDS = [case.name for case in CASES]


@pytest.mark.parametrize("case", CASES, ids=IDS)
def test_every_listed_equilibrium_rechecks(case):
    robot, result = solved(case)
    lengths = robot.lengths
    for eq in result:
        taut = list(eq.taut)
        check = cs.check(robot, eq.pose, taut)
        assert check.equilibrium, (case.name, taut, check.residual)
        gap = np.abs(check.distances[taut] - lengths[taut]) / lengths[taut]
        assert float(gap.max()) < 1e-6, (case.name, taut, gap)
        if eq.feasible:
            assert np.all(eq.tensions >= -1e-6 * robot.weight)


@pytest.mark.parametrize("case", CASES, ids=IDS)
def test_isolated_feasible_equilibria_are_certified_or_their_subset_is_uncertain(case):
    _, result = solved(case)
    uncertain = _uncertain(result)
    for eq in result.feasible():
        if eq.family is not None or not 2 <= len(eq.taut) <= 6 or eq.certified is None:
            continue
        if frozenset(eq.taut) in uncertain:
            continue
        assert eq.certified, (case.name, list(eq.taut), eq.position)


@pytest.mark.parametrize("case", CASES, ids=IDS)
def test_failed_paths_are_named_by_the_warning(case):
    _, result = solved(case)
    failed = [s for s in result.report.get("subsets") or [] if s["failed"]]
    warning = _failed_paths_warning(result)
    if not failed:
        assert warning is None
        return
    assert warning is not None
    for s in failed:
        assert "{" + ",".join(str(i + 1) for i in s["taut"]) + "}" in warning


@pytest.mark.parametrize("case", CASES, ids=IDS)
def test_local_search_finds_nothing_missed_outside_declared_subsets(case):
    robot, result = solved(case)
    if case.name not in _COMPARED:
        rng = np.random.default_rng(sum(case.name.encode()))
        _COMPARED[case.name] = compare(robot, result, STARTS, rng)
    found = _COMPARED[case.name]
    print(f"\n{case.name}: {found.summary()}")
    # The search reaches something, unless there is nothing with two taut cables to reach, or
    # the cables are nearly straight (a stiff problem that defeats it: see the closed form's
    # cross-check below).
    reachable = any(len(eq.taut) >= 2 for eq in result)
    assert found.compared > 0 or not reachable or case.name == "edge of reachability"
    assert not found.disagreements, "\n".join(found.disagreements)
    failed = {tuple(sorted(s["taut"])) for s in result.report.get("subsets") or [] if s["failed"]}
    undeclared = [m for m in found.missed if not any(f"taut {list(t)}" in m for t in failed)]
    assert not undeclared, "\n".join(undeclared)


def test_no_feasible_equilibrium_is_an_empty_answer_not_an_error():
    _, result = solved(CASES[IDS.index("no feasible equilibrium (short cables)")])
    assert result.feasible() == []
    assert result.report["feasible"] == 0
    assert len(result) > 0  # infeasible real equilibria exist (a cable hanging alone)
    code, out, err = run_runner(["solve", "--lengths", "1,1,1"])
    assert code == 0, err
    assert "no feasible equilibrium" in out.lower() or "0 feasible" in out


def test_scale_of_the_weight_changes_only_the_tensions():
    _, light = solved(CASES[IDS.index("weight 1e-6 N")])
    _, heavy = solved(CASES[IDS.index("weight 1e9 N")])
    robot = cs.example("table3")
    base = cs.solve(robot, all=True, progress=False)
    for other, weight in ((light, 1e-6), (heavy, 1e9)):
        assert len(other) == len(base)
        for a, b in zip(base, other, strict=True):
            assert list(a.taut) == list(b.taut)
            assert np.allclose(a.position, b.position, atol=1e-9 * length_scale(robot))
            assert a.stability == b.stability
            assert np.allclose(b.tensions, a.tensions * weight / robot.weight, rtol=1e-7, atol=0)


def test_edge_of_reachability_hangs_almost_straight():
    robot, result = solved(CASES[IDS.index("edge of reachability")])
    both = [eq for eq in result.feasible() if len(eq.taut) == 2]
    assert both, "the cables can still span the anchors"
    span = float(np.linalg.norm(robot.anchors[1] - robot.anchors[0]))
    # Nearly straight: the tensions are large against the weight (sag ~ sqrt(1e-6) of the span).
    assert max(float(np.max(eq.tensions)) for eq in both) > 50 * robot.weight
    assert all(math.isfinite(float(t)) for eq in both for t in eq.tensions)
    assert span > 0


def test_edge_of_reachability_closed_form_and_homotopy_agree():
    robot, closed = solved(CASES[IDS.index("edge of reachability")])
    assert closed.report["method"] == "closed-form"
    homotopy = cs.solve(robot, method="homotopy", all=True, progress=False)
    scale = length_scale(robot)

    def key(eq):
        return sorted(int(i) for i in eq.taut)

    for a in closed:
        twins = [
            b
            for b in homotopy
            if key(b) == key(a) and np.allclose(b.position, a.position, atol=1e-6 * scale)
        ]
        assert twins, (key(a), a.position)
        assert twins[0].stability == a.stability
    assert len(homotopy.feasible()) == len(closed.feasible())
