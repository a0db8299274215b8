"""The fall simulation ``cablestatics.settle``: stable equilibria attract and unstable ones repel
(the DGP of ``cablestatics.solve`` is the reference), rest poses satisfy the statics, free fall
and a pendulum follow the analytic motion, MuJoCo lands in the same equilibria, and bad input
raises typed errors."""

from __future__ import annotations

import functools
import json
import math

import numpy as np
import pytest

import cablestatics as cs
from cablestatics.sim.mujoco import STANDARD_GRAVITY as G
from cablestatics.sim.mujoco import perturb

# The Table III geometry with other lengths has two stable equilibria, both with every cable
# taut: the platform can land in either, so which one is a real question.
TWO_STABLE = [5.6, 10.8, 12.7]


def _robot(name: str) -> cs.Robot:
    if name == "table3-two-stable":
        return cs.example("table3").with_lengths(TWO_STABLE)
    return cs.example(name)


@functools.cache
def _feasible(name: str) -> list[cs.Equilibrium]:
    """The feasible equilibria of the DGP, solved once per robot."""
    return cs.solve(_robot(name), progress=False).feasible()


@pytest.fixture(scope="module", params=["table3", "table4", "table3-two-stable"])
def case(request: pytest.FixtureRequest) -> tuple[str, cs.Robot, list[cs.Equilibrium]]:
    return request.param, _robot(request.param), _feasible(request.param)


def test_two_stable_robot_has_two_stable_equilibria():
    stable = [e for e in _feasible("table3-two-stable") if e.stable]
    assert len(stable) == 2
    position, angle = cs.sim.mujoco.pose_distance(stable[0], stable[1].pose)
    assert position + angle > 0.01


def test_stable_equilibria_attract(case):
    name, robot, eqs = case
    stable = [k for k, e in enumerate(eqs) if e.stable]
    assert stable, name
    for k in stable:
        for seed in range(3):
            start = perturb(robot, eqs[k].pose, 1e-3, 1e-3, seed=seed)
            res = cs.settle(robot, start, nearest=eqs)
            assert res.at_rest, (name, k, seed)
            assert res.nearest_index == k, (name, k, seed)
            assert res.position_error < 1e-9 and res.angle_error < 1e-9
            assert res.taut == list(eqs[k].taut)


def test_unstable_equilibria_repel(case):
    name, robot, eqs = case
    unstable = [k for k, e in enumerate(eqs) if not e.stable]
    assert unstable, name
    for k in unstable:
        for seed in range(2):
            start = perturb(robot, eqs[k].pose, 1e-3, 1e-3, seed=seed)
            res = cs.settle(robot, start, nearest=eqs)
            assert res.at_rest, (name, k, seed)
            assert res.nearest_index != k and res.nearest.stable, (name, k, seed)
            assert res.position_error < 1e-9 and res.angle_error < 1e-9
            moved, turned = cs.sim.mujoco.pose_distance(eqs[k], res.rest)
            assert moved + turned > 0.05


@pytest.mark.parametrize("name", ["table3", "table4", "table3-two-stable"])
def test_released_platform_rests_where_the_statics_hold(name):
    robot = _robot(name)
    base = cs.Pose(robot.anchors.mean(axis=0) + 0.5 * np.mean(robot.lengths) * robot.gravity)
    res = cs.settle(robot, base)
    assert res.at_rest
    # The statics at the simulated pose itself (not polished), with its taut set.
    chk = cs.check(robot, res.pose, res.taut)
    assert chk.residual < 1e-5
    assert (chk.tensions >= 0).all()
    assert chk.stability == ">"
    np.testing.assert_allclose(res.tensions, chk.tensions, atol=1e-4 * robot.weight)
    # Every cable is within the model's small static stretch of its length or slack.
    assert 0 < res.final_relative_stretch < 1e-6
    assert res.max_relative_stretch < 1e-4
    # And the rest pose is one of the DGP's stable equilibria.
    stable = [e for e in _feasible(name) if e.stable]
    errors = [cs.sim.mujoco.pose_distance(e, res.rest) for e in stable]
    assert min(p + a for p, a in errors) < 1e-9


def _pendulum(length: float) -> cs.Robot:
    """A point-mass platform (attach point at G) on one cable from the origin; z up."""
    return cs.Robot([[0, 0, 0]], [[0, 0, 0]], weight=10, lengths=[length], name="pendulum")


def test_free_fall_is_a_parabola_and_a_free_rotation():
    robot = _pendulum(100.0)
    v0 = np.array([0.4, 0.3, 1.0])
    w0 = np.array([0.5, -1.0, 2.0])  # the point-mass platform's inertia is isotropic
    start = cs.Pose([0, 0, -1.0], [1, 0, 0, 0])
    h = 1e-3
    res = cs.settle(
        robot,
        start,
        velocity=v0,
        angular_velocity=w0,
        damping=0,
        timestep=h,
        max_time=1.5,
        record_every=1,
    )
    assert res.stop == "max_time" and res.max_stretch < 0
    traj = res.trajectory
    assert traj is not None and len(traj) == res.steps + 1
    t = traj.time[:, None]
    gravity = np.array([0.0, 0.0, -G])
    exact = start.position + v0 * t + 0.5 * gravity * t**2
    # First-order position update: off by at most g h t / 2.
    err = np.linalg.norm(traj.position - exact, axis=1)
    assert (err <= 0.5 * G * h * traj.time + 1e-12).all()
    assert err[-1] > 0.25 * G * h * traj.time[-1]  # and not exact: the bound is meaningful
    # The points lie on a parabola: their second differences are exactly g h^2.
    second = traj.position[2:] - 2 * traj.position[1:-1] + traj.position[:-2]
    np.testing.assert_allclose(second, np.tile(gravity * h * h, (len(second), 1)), atol=1e-12)
    np.testing.assert_allclose(traj.velocity, v0 + gravity * t, atol=1e-10)
    # A torque-free isotropic body turns at constant angular velocity: q(t) = exp(w t) q0.
    angle = np.linalg.norm(w0) * traj.time
    axis = w0 / np.linalg.norm(w0)
    expected = np.column_stack([np.cos(angle / 2), np.sin(angle / 2)[:, None] * axis])
    sign = np.sign(np.sum(expected * traj.quaternion, axis=1))[:, None]
    np.testing.assert_allclose(traj.quaternion * sign, expected, atol=1e-9)
    np.testing.assert_allclose(traj.angular_velocity, np.tile(w0, (len(traj), 1)), atol=1e-12)


def test_pendulum_has_the_small_oscillation_period():
    length, theta0 = 2.0, 0.03
    robot = _pendulum(length)
    start = cs.Pose([length * math.sin(theta0), 0, -length * math.cos(theta0)])
    period = 2 * math.pi * math.sqrt(length / G)
    res = cs.settle(robot, start, damping=0, max_time=8.25 * period, record_every=1)
    x, t = res.trajectory.position[:, 0], res.trajectory.time
    down = np.flatnonzero((x[:-1] > 0) & (x[1:] <= 0))
    crossings = t[down] + (t[down + 1] - t[down]) * x[down] / (x[down] - x[down + 1])
    measured = (crossings[-1] - crossings[0]) / (len(crossings) - 1)
    # l_eff: the cable stretched by the model's static strain (1e-7 under the whole weight);
    # the amplitude lengthens the period by theta0^2 / 16.
    l_eff = length * (1 + 1e-7)
    expected = 2 * math.pi * math.sqrt(l_eff / G) * (1 + theta0**2 / 16)
    assert len(crossings) == 8
    assert abs(measured - expected) < 1e-3 * expected, (measured, expected)
    # Undamped, the swing keeps its amplitude.
    first = np.abs(x[t < period]).max()
    last = np.abs(x[t > 7 * period]).max()
    assert abs(last / first - 1) < 0.01


def test_damping_brings_the_pendulum_to_rest_below_the_anchor():
    robot = _pendulum(2.0)
    res = cs.settle(robot, cs.Pose([0.5, 0.2, -1.0]), nearest=True)
    assert res.at_rest and res.taut == [0]
    np.testing.assert_allclose(res.rest.position, [0, 0, -2.0], atol=1e-9)
    assert res.nearest is not None and res.position_error < 1e-9


def test_settle_accepts_an_equilibrium_and_other_lengths():
    robot = cs.example("table3")
    eq = cs.solve(robot, progress=False).stable()[0]
    res = cs.settle(robot, eq)
    # Started at the equilibrium, it stays there (within the springs' static stretch).
    assert res.at_rest
    assert cs.sim.mujoco.pose_distance(eq, res.rest)[0] < 1e-9
    shorter = cs.settle(robot, eq, lengths=[7.3, 10, 9.5], nearest=True)
    assert shorter.at_rest and shorter.nearest.stable
    assert np.allclose(shorter.nearest.cable_lengths, [7.3, 10, 9.5])
    assert cs.sim.mujoco.pose_distance(eq, shorter.rest)[0] > 0.01


def test_settle_is_deterministic_and_serialisable():
    robot = cs.example("table4")
    start = cs.Pose([4.0, 3.0, 4.0], [1, 0.1, -0.2, 0.05])
    a = cs.settle(robot, start, record_every=50)
    b = cs.settle(robot, start, record_every=50)
    assert a.to_dict() == b.to_dict()
    np.testing.assert_array_equal(a.trajectory.position, b.trajectory.position)
    np.testing.assert_array_equal(a.trajectory.position[-1], a.pose.position)
    json.dumps(a.to_dict())
    assert "at rest" in repr(a)


def test_mujoco_lands_in_the_same_equilibrium():
    pytest.importorskip("mujoco")
    agree, total, lines = 0, 0, []
    for name in ["table3-two-stable", "table4"]:
        robot = _robot(name)
        eqs = _feasible(name)
        rng = np.random.default_rng(7)
        size = float(np.mean(robot.lengths))
        base = cs.Pose(robot.anchors.mean(axis=0) + 0.6 * size * robot.gravity)
        landed = set()
        for _ in range(10):
            start = perturb(robot, base, rng.uniform(0, 0.4 * size), rng.uniform(0, math.pi), rng)
            ours = cs.settle(robot, start, nearest=eqs)
            theirs = cs.sim.mujoco.simulate(robot, start, equilibria=eqs)
            assert ours.at_rest and theirs.at_rest
            assert ours.nearest.stable and ours.position_error < 1e-9
            total += 1
            agree += ours.nearest_index == theirs.nearest_index
            landed.add(ours.nearest_index)
            lines.append(f"{name}: ours {ours.nearest_index}, MuJoCo {theirs.nearest_index}")
        if name == "table3-two-stable":
            assert len(landed) == 2, "the starts should reach both stable equilibria"
    rate = agree / total
    print(f"agreement with MuJoCo: {agree}/{total} = {rate:.0%}")
    # Inertia, damping and cable models are the same; the contact of a cable snapping taut is
    # not (an implicit stiff spring here, a soft constraint in MuJoCo), which can send a fall
    # near the boundary of two basins to the other equilibrium.
    assert rate >= 0.8, "\n".join(lines)


@pytest.mark.parametrize(
    ("kwargs", "error"),
    [
        ({"start": cs.Pose([3, 4, 5])}, None),
        ({"start": ([np.nan, 4, 5], [1, 0, 0, 0])}, cs.PoseError),
        ({"start": "somewhere"}, cs.InputError),
        ({"lengths": [7.5, 10]}, cs.RobotError),
        ({"lengths": [7.5, -10, 9.5]}, cs.RobotError),
        ({"velocity": [1, 2]}, cs.InputError),
        ({"angular_velocity": [0, np.inf, 0]}, cs.InputError),
        ({"damping": -1}, cs.InputError),
        ({"damping": (1, 2, 3)}, cs.InputError),
        ({"timestep": 0}, cs.InputError),
        ({"max_time": "long"}, cs.InputError),
        ({"strain": 1e-7, "axial_stiffness": 1e8}, cs.InputError),
        ({"inertia": [1, 1, -1]}, cs.InputError),
        ({"record_every": 0}, cs.InputError),
        ({"record_every": 1.5}, cs.InputError),
        ({"nearest": "yes"}, cs.InputError),
    ],
)
def test_bad_input_raises_typed_errors(kwargs, error):
    robot = cs.example("table3")
    start = kwargs.pop("start", cs.Pose([3, 4, 5]))
    if error is None:
        assert cs.settle(robot, start, max_time=0.01, **kwargs).stop == "max_time"
        return
    with pytest.raises(error) as info:
        cs.settle(robot, start, **kwargs)
    assert "\n" not in str(info.value)


def test_robot_without_lengths_is_refused():
    robot = cs.Robot([[0, 0, 0]], [[0, 0, 0]], weight=1)
    with pytest.raises(cs.RobotError, match="no cable lengths"):
        cs.settle(robot, cs.Pose([0, 0, -1]))
    assert cs.settle(robot, cs.Pose([0, 0, -1]), lengths=[2.0]).taut == [0]
    with pytest.raises(cs.InputError, match="robot must be"):
        cs.settle("robot", cs.Pose([0, 0, -1]))  # type: ignore[arg-type]


def test_defaults_are_the_mujoco_exports_body_and_damping():
    # The same inertia and damping as cablestatics.sim.mujoco, passed explicitly: the same fall.
    robot = cs.example("table4")
    start = cs.Pose([4.0, 3.0, 4.0], [1, 0.1, -0.2, 0.05])
    _, inertia = cs.sim.mujoco.platform_box(robot)
    damping = cs.sim.mujoco.default_damping(robot)
    implicit = cs.settle(robot, start)
    explicit = cs.settle(robot, start, inertia=inertia, damping=damping)
    assert implicit.steps == explicit.steps
    np.testing.assert_allclose(implicit.pose.position, explicit.pose.position, atol=1e-9)
    # And other choices change the motion (so the comparison above can fail).
    heavier = cs.settle(robot, start, inertia=3 * inertia, damping=damping)
    assert heavier.steps != implicit.steps


def test_native_default_gravity_is_the_mujoco_exports():
    import inspect

    from cablestatics import _core

    default = inspect.signature(_core.settle).parameters["gravity_acceleration"].default
    assert default == G == cs.dynamics.STANDARD_GRAVITY


@pytest.mark.parametrize("name", [n for n in cs.examples() if cs.example(n).lengths is not None])
def test_every_example_released_comes_to_rest_in_equilibrium(name):
    # Released level from half a mean length below the anchors' centroid: for some robots
    # (cogiro8, skycam4) cables are stretched there, by metres, and the start is moved first.
    robot = cs.example(name)
    base = cs.Pose(robot.anchors.mean(axis=0) + 0.5 * np.mean(robot.lengths) * robot.gravity)
    res = cs.settle(robot, base)
    assert cs.check(robot, res.start, []).stretched == []
    assert res.at_rest and res.polished is not None
    chk = cs.check(robot, res.rest, res.taut)
    assert chk.equilibrium and chk.feasible and chk.residual < 1e-10
    # Fig. 5's attach points are collinear with G: it rests on a family (free rotation).
    assert chk.stability == (">=" if name == "fig5" else ">")


def test_a_settled_pose_shows_the_one_sign_of_its_rotation():
    """Started from the negated quaternion of Table III's stable pose (the same rotation), the
    fall ends at that pose written with w >= 0, as every result writes a rotation."""
    robot = cs.example("table3")
    eq = cs.solve(robot, progress=False).stable()[0]
    res = cs.settle(robot, cs.Pose(eq.position, -np.asarray(eq.quaternion)))
    assert res.pose.quaternion[0] >= 0
    np.testing.assert_allclose(res.pose.quaternion, eq.quaternion, atol=1e-6)
