"""One ``Tolerances`` value for every equilibrium test: ``tol=`` in Python, one option group on
the command line."""

from __future__ import annotations

import inspect
import json
import math

import pytest

import cablestatics as cs
from cablestatics.tolerances import DEFAULTS

TABLE3 = cs.example("table3")
POSE = cs.Pose.from_euler_parameters(
    [2.931333, 4.076890, 6.045191], [1, -3.355398, 0.542536, 1.711023]
)

TAKING_TOL = [cs.check, cs.classify_batch, cs.solve, cs.inverse, cs.inverse_two_cable]


def test_the_defaults_are_those_of_every_function_that_takes_tol():
    assert cs.Tolerances().as_kwargs() == DEFAULTS
    for function in TAKING_TOL:
        parameters = inspect.signature(function).parameters
        assert parameters["tol"].default is None, function.__name__
        for name, value in DEFAULTS.items():
            assert parameters[name].default == value, (function.__name__, name)


@pytest.mark.parametrize("bad", [0.0, -1e-4, math.nan, math.inf, "tight", None])
def test_a_tolerance_that_is_not_finite_and_positive_is_refused(bad):
    with pytest.raises(cs.InputError, match="length_tol"):
        cs.Tolerances(length_tol=bad)


def test_tol_is_not_a_tolerances_value():
    with pytest.raises(cs.InputError, match=r"tol must be a cablestatics\.Tolerances"):
        cs.check(TABLE3, POSE, tol={"eig_tol": 1.0})


def test_tol_and_a_separate_tolerance_exclude_each_other():
    with pytest.raises(cs.InputError, match=r"not both \(eig_tol\)"):
        cs.check(TABLE3, POSE, tol=cs.Tolerances(), eig_tol=1e-3)


def test_check_with_tol_is_check_with_the_separate_tolerances():
    coarse = cs.Tolerances(eig_tol=10.0)  # every eigenvalue counts as zero
    by_value = cs.check(TABLE3, POSE, tol=coarse)
    separate = cs.check(TABLE3, POSE, **coarse.as_kwargs())
    assert by_value.to_dict() == separate.to_dict()
    assert cs.check(TABLE3, POSE).stability == ">"
    assert by_value.stability == ">="


def test_solve_with_tol_is_solve_with_the_separate_tolerances():
    lenient = cs.Tolerances(tension_tol=100.0)  # no taut cable counts as pushing
    by_value = cs.solve(TABLE3, tol=lenient, progress=False)
    separate = cs.solve(TABLE3, tension_tol=100.0, progress=False)
    default = cs.solve(TABLE3, progress=False)
    assert [eq.to_dict() for eq in by_value] == [eq.to_dict() for eq in separate]
    assert len(by_value) > len(default)


def test_the_inverse_problem_takes_tol():
    eq = cs.solve(TABLE3, progress=False).stable()[0]
    lenient = cs.Tolerances(tension_tol=100.0)
    by_value = cs.inverse(TABLE3, eq.position, tol=lenient)
    separate = cs.inverse(TABLE3, eq.position, tension_tol=100.0)
    assert [s.to_dict() for s in by_value.solutions] == [s.to_dict() for s in separate.solutions]
    fig4 = cs.example("fig4")
    planar = cs.solve(fig4).stable()[0]
    query = {"mode": planar.mode, "theta": planar.theta, "x": planar.plane_position[0]}
    strict = cs.inverse_two_cable(fig4, **query, tol=cs.Tolerances(eig_tol=1e-6))
    assert strict.to_dict() == cs.inverse_two_cable(fig4, **query, eig_tol=1e-6).to_dict()


def test_the_command_line_shares_the_tolerance_options(runner):
    code, out, err = runner(["solve", "--tension-tol", "100", "--json"])
    assert code == 0, err
    assert len(json.loads(out)["equilibria"]) == len(cs.solve(TABLE3, tension_tol=100.0))
    code, out, err = runner(["check", "--eig-tol", "10", "--json"])
    assert code == 0, err
    assert json.loads(out)["stability"] == ">="
    code, _, err = runner(["inverse", "table3", "--position", "3,4,6", "--residual-tol", "0"])
    assert code == 2
    assert err.strip() == "error: residual_tol must be finite and > 0 (got 0.0)"


def test_ik_is_the_earlier_name_of_inverse(runner):
    args = ["fig4", "--mode", "I", "--theta", "0.3", "--x", "2", "--json"]
    code, new, err = runner(["inverse", *args])
    assert code == 0, err
    code, old, err = runner(["ik", *args])
    assert code == 0, err
    assert json.loads(old) == json.loads(new)
    code, out, _ = runner(["--help"])
    assert "inverse" in out and " ik " not in out
