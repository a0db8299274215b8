"""Scale invariance and determinism of the direct problem, through the Python API and the CLI.

The same robot in millimetres, metres and kilometres has the same equilibria, scaled, with the
same classes and the same per-subset path counts; one seed gives the same ``solve --json`` on one
and two threads and on a repeat. The JSON's report carries wall times and the thread count,
which legitimately differ: those fields are removed, everything else is compared byte for byte.
"""

from __future__ import annotations

import json
from typing import Any

import numpy as np
import pytest
from clirun import run_subprocess

import cablestatics as cs

#: A generic 3-cable robot (not one of the paper's): anchors, attach points, lengths, gravity.
GENERIC = {
    "anchors": [[0.3, -4.1, 0.2], [4.6, 1.7, -0.4], [-3.9, 3.2, 0.1]],
    "attach": [[0.6, -0.2, 0.4], [-0.5, 0.7, -0.1], [0.1, -0.6, -0.8]],
    "lengths": [6.1, 5.8, 6.6],
    "gravity": [0.1, -0.05, -1.0],
}


def _robot(spec: dict[str, Any], unit: float, weight: float = 10.0) -> cs.Robot:
    return cs.Robot(
        np.asarray(spec["anchors"]) * unit,
        np.asarray(spec["attach"]) * unit,
        weight=weight,
        gravity=spec["gravity"],
        lengths=np.asarray(spec["lengths"]) * unit,
        name="generic",
    )


def _table3(unit: float) -> cs.Robot:
    r = cs.example("table3")
    return cs.Robot(
        r.anchors * unit,
        r.attach * unit,
        weight=r.weight,
        gravity=r.gravity,
        center_of_mass=r.center_of_mass * unit,
        lengths=r.lengths * unit,
        name=r.name,
    )


def _points(eq: Any, robot: cs.Robot) -> np.ndarray:
    """G and every attach point in the base frame."""
    rot = cs.Pose(eq.position, eq.quaternion).rotation_matrix
    b = (robot.attach - robot.center_of_mass) @ rot.T + eq.position
    return np.vstack([eq.position, b])


def _counts(result: cs.SolveResult) -> list[tuple[Any, ...]]:
    keys = ("paths", "finite", "real", "singular", "at_infinity", "failed", "analytic")
    return sorted((tuple(s["taut"]), *(s[k] for k in keys)) for s in result.report["subsets"])


def _assert_same(a: cs.SolveResult, b: cs.SolveResult, unit: float, tension: float) -> None:
    """``b`` is ``a`` with lengths times ``unit`` and tensions times ``tension``."""
    assert len(a.equilibria) == len(b.equilibria)
    size = float(np.abs(b.robot.anchors).max() + np.abs(b.lengths).max())
    unused = list(b.equilibria)
    for ea in a.equilibria:
        pa = _points(ea, a.robot) * unit
        if ea.family is not None:  # only G and the taut attach points are fixed on a family
            pa = pa[[0, *(i + 1 for i in ea.taut)]]

        def close(eb: Any, ea: Any = ea, pa: np.ndarray = pa) -> bool:
            if list(eb.taut) != list(ea.taut) or (eb.family is None) != (ea.family is None):
                return False
            pb = _points(eb, b.robot)
            if ea.family is not None:
                pb = pb[[0, *(i + 1 for i in ea.taut)]]
            return bool(np.abs(pb - pa).max() <= 1e-6 * size)

        match = next((eb for eb in unused if close(eb)), None)
        assert match is not None, f"no match for {ea.taut} at {ea.position}"
        unused.remove(match)
        assert match.stability == ea.stability
        assert match.planar_stability == ea.planar_stability
        assert (match.feasible, match.stable) == (ea.feasible, ea.stable)
        assert match.multiplicity == ea.multiplicity
        scale = a.robot.weight + np.abs(ea.tensions).max()
        atol = 1e-6 * tension * scale
        np.testing.assert_allclose(match.tensions, tension * ea.tensions, atol=atol)
    assert not unused


@pytest.mark.parametrize("make", [_table3, lambda u: _robot(GENERIC, u)], ids=["table3", "generic"])
def test_millimetres_metres_kilometres(make: Any) -> None:
    base = cs.solve(make(1.0), all=True, seed=4)
    assert len(base.equilibria) > 0
    for unit in (1e3, 1e-3):
        scaled = cs.solve(make(unit), all=True, seed=4)
        _assert_same(base, scaled, unit, 1.0)
        assert _counts(scaled) == _counts(base)


def test_weight_scales_the_tensions_only() -> None:
    base = cs.solve(_robot(GENERIC, 1.0), all=True, seed=2)
    for factor in (1e-3, 1e6):
        heavier = cs.solve(_robot(GENERIC, 1.0, weight=10.0 * factor), all=True, seed=2)
        _assert_same(base, heavier, 1.0, factor)
        assert _counts(heavier) == _counts(base)


def _example(name: str, unit: float, weight: float) -> cs.Robot:
    r = cs.example(name)
    return cs.Robot(
        r.anchors * unit,
        r.attach * unit,
        weight=weight,
        gravity=r.gravity,
        center_of_mass=r.center_of_mass * unit,
        lengths=r.lengths * unit,
        name=r.name,
    )


def _edge_units(robot: cs.Robot) -> tuple[float, float]:
    """The units that put the robot's largest coordinate or length at the largest accepted
    magnitude, 1e20, and its shortest cable at the smallest, 1e-20 (to the last bit: the
    products are rounded, so the unit is moved until they are inside)."""
    values = np.abs(np.concatenate([robot.anchors.ravel(), robot.attach.ravel(), robot.lengths]))
    largest, shortest = float(values.max()), float(robot.lengths.min())
    up, down = 1e20 / largest, 1e-20 / shortest
    while largest * up > 1e20:
        up = float(np.nextafter(up, 0.0))
    while shortest * down < 1e-20:
        down = float(np.nextafter(down, 1.0))
    return up, down


def _finite_json(text: str) -> Any:
    """The JSON document, failing on NaN or infinities (``json`` reads them by default)."""

    def refuse(constant: str) -> None:
        raise AssertionError(f"{constant} in the JSON")

    return json.loads(text, parse_constant=refuse)


@pytest.mark.parametrize("name", ["table3", "fig4"])
def test_the_largest_and_smallest_accepted_scales_give_the_same_equilibria(name: str) -> None:
    """At the edges of the supported range (coordinates or lengths at 1e20, the shortest cable
    at 1e-20, the weight at 1e20 or 1e-20) the robot has the metre-scale equilibria, scaled,
    and its JSON holds no infinity and no NaN."""
    base = cs.solve(_example(name, 1.0, 10.0), all=True, seed=4)
    assert len(base.equilibria) > 0
    up, down = _edge_units(base.robot)
    for unit, weight in ((up, 1e20), (up, 1e-20), (down, 1e20), (down, 1e-20)):
        robot = _example(name, unit, weight)
        scaled = cs.solve(robot, all=True, seed=4)
        _assert_same(base, scaled, unit, weight / 10.0)
        if "subsets" in base.report:
            assert _counts(scaled) == _counts(base)
        else:  # the closed form of a 2-2 robot: the same real roots in both modes

            def roots(result: cs.SolveResult) -> list[tuple[Any, ...]]:
                keys = ("mode", "real_roots", "solutions", "failed")
                return [tuple(m[k] for k in keys) for m in result.report["modes"]]

            assert roots(scaled) == roots(base)
        _finite_json(json.dumps(scaled.to_dict()))
    assert np.abs(_example(name, up, 1e20).anchors).max() <= 1e20


def test_the_cli_json_at_the_largest_accepted_scale_is_finite(tmp_path) -> None:
    robot = cs.example("table3")
    up, _ = _edge_units(robot)
    lines = ["gravity = [0, 0, 1]", "weight = 1e20"]
    for a, b, length in zip(robot.anchors, robot.attach, robot.lengths, strict=True):
        lines += [
            "[[cable]]",
            f"anchor = [{', '.join(repr(float(v) * up) for v in a)}]",
            f"attach = [{', '.join(repr(float(v) * up) for v in b)}]",
            f"length = {float(length) * up!r}",
        ]
    path = tmp_path / "largest.toml"
    path.write_text("\n".join(lines) + "\n")
    code, out, err = run_subprocess(["solve", str(path), "--all", "--json", "--seed", "4"])
    assert code == 0, err
    document = _finite_json(out)
    metres = cs.solve(cs.example("table3"), all=True, seed=4)
    assert len(document["equilibria"]) == len(metres.equilibria) == 40
    stable = [e for e in document["equilibria"] if e["stable"]]
    assert len(stable) == 1 and stable[0]["certified"] is True
    np.testing.assert_allclose(
        np.array(stable[0]["position"]) / up,
        next(e.position for e in metres.equilibria if e.stable),
        rtol=1e-9,
    )
    pose = [",".join(repr(v) for v in stable[0][key]) for key in ("position", "quaternion")]
    code, out, err = run_subprocess(
        ["check", str(path), "--position", pose[0], "--quaternion", pose[1], "--json"]
    )
    assert code == 0, err
    assert _finite_json(out)["stable"] is True


def _without_timing(text: str) -> str:
    """The JSON with the report's wall times and thread count removed, re-serialised."""
    data = json.loads(text)
    report = data["report"]
    del report["seconds"], report["threads"]
    for s in report["subsets"]:
        del s["seconds"]
    return json.dumps(data, indent=2)


@pytest.mark.parametrize("robot", ["table3", "skycam4"])
def test_solve_json_is_deterministic(robot: str) -> None:
    outputs = []
    for threads in ("1", "2", "2"):
        code, out, err = run_subprocess(
            ["solve", robot, "--all", "--json", "--seed", "9", "--threads", threads]
        )
        assert code == 0, err
        outputs.append(out)
    equilibria = [json.dumps(json.loads(o)["equilibria"]) for o in outputs]
    assert len(json.loads(outputs[0])["equilibria"]) > 0
    assert equilibria[0] == equilibria[1] == equilibria[2]
    stripped = [_without_timing(o) for o in outputs]
    assert stripped[0] == stripped[1] == stripped[2]
