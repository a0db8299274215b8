"""MuJoCo export and the physical cross-check: a damped simulation of the platform in MuJoCo
comes to rest exactly where the solver predicts a stable equilibrium, and only there.

Tolerances. MuJoCo's length limits are soft: at rest a taut cable is longer than its length by
about ``(1 - impedance) * timeconst**2 * a``, ``a`` the acceleration its tension holds back
(about g to 2 g here): with the defaults 1e-4 * 4e-6 s^2 * 20 m/s^2 = 8e-9 m. The rest pose is
off by that stretch times the conditioning of the taut cables' geometry (a few units), and the
rest test stops once the platform moves less than 1e-10 of a cable length per window. So a rest
pose within ``REST_TOL`` = 1e-7 (relative to the mean cable length, about 8 m here: under 1e-6
m) of a predicted equilibrium is that equilibrium, and a tolerance 1000 times smaller than the
perturbations (1e-3) cannot mistake a platform that stayed for one that left.
"""

from __future__ import annotations

import json
import sys

import numpy as np
import pytest
from clirun import run_runner

import cablestatics as cs
from cablestatics.sim.mujoco import (
    STANDARD_GRAVITY,
    default_damping,
    perturb,
    platform_box,
    pose_distance,
    simulate,
    to_mjcf,
)

#: The paper's robots and two special designs of the gallery (two cables over one pulley, a beam
#: on two eyes).
ROBOTS = ("table3", "table4", "pulley3", "eyelet4")
#: Feasible and real equilibria of the paper's robots (Tables III and IV; the real counts as in
#: tests/test_paper_module.py).
PAPER_COUNTS = {"table3": (6, 40), "table4": (3, 94)}
#: Largest distance (relative to the mean cable length) and angle between a rest pose and the
#: predicted equilibrium it is counted as (see the module docstring).
REST_TOL = 1e-7
#: Size of the perturbations: distance (relative to the mean cable length) and angle (radians).
SHAKE = 1e-3


@pytest.fixture(scope="module")
def mj():
    return pytest.importorskip("mujoco")


@pytest.fixture(scope="module")
def solved() -> dict[str, cs.SolveResult]:
    """Every real equilibrium of the Table III and Table IV robots."""
    return {name: cs.solve(cs.example(name), all=True, progress=False) for name in ROBOTS}


def _scale(robot: cs.Robot) -> float:
    return float(np.mean(robot.lengths))


def _load(mj, robot: cs.Robot, pose: cs.Pose):
    model = mj.MjModel.from_xml_string(to_mjcf(robot, pose))
    data = mj.MjData(model)
    mj.mj_forward(model, data)
    return model, data


def _world_pose(mj, model, data) -> cs.Pose:
    body = mj.mj_name2id(model, mj.mjtObj.mjOBJ_BODY, "platform")
    return cs.Pose(data.xpos[body].copy(), data.xquat[body].copy())


def _rotation_angle(pose: cs.Pose, eq: cs.Equilibrium) -> float:
    return float(2 * np.arccos(min(1.0, abs(pose.quaternion @ eq.quaternion))))


def _is_at(robot: cs.Robot, eq: cs.Equilibrium, pose: cs.Pose) -> bool:
    position, angle = pose_distance(eq, pose)
    return position <= REST_TOL * _scale(robot) and angle <= REST_TOL


def _random_pose(robot: cs.Robot, rng: np.random.Generator, centre: np.ndarray) -> cs.Pose:
    """A uniformly random orientation and a position in a box around ``centre`` (half a mean
    cable length wide each way), with no cable longer than its length."""
    half = 0.5 * _scale(robot)
    while True:
        pose = cs.Pose(centre + rng.uniform(-half, half, size=3), rng.normal(size=4))
        if not cs.check(robot, pose).stretched:
            return pose


# --- the model ---------------------------------------------------------------------------


@pytest.mark.parametrize("name", ROBOTS)
def test_exported_model_loads_with_the_robots_geometry_weight_and_cable_lengths(mj, name, solved):
    robot = cs.example(name)
    rng = np.random.default_rng(1)
    poses = [eq.pose for eq in solved[name]][:5] + [
        cs.Pose(robot.anchors.mean(axis=0) + rng.normal(size=3), rng.normal(size=4))
        for _ in range(5)
    ]
    for pose in poses:
        model, data = _load(mj, robot, pose)
        assert model.nq == 7 and model.nv == 6 and model.ntendon == robot.n_cables
        assert model.opt.gravity == pytest.approx(STANDARD_GRAVITY * robot.gravity, abs=1e-12)
        body = mj.mj_name2id(model, mj.mjtObj.mjOBJ_BODY, "platform")
        assert model.body_mass[body] * STANDARD_GRAVITY == pytest.approx(robot.weight, rel=1e-12)
        assert model.body_inertia[body] == pytest.approx(platform_box(robot)[1], rel=1e-12)
        # The tendons run from the anchors to the attach points placed by the pose.
        rot = pose.rotation_matrix
        for i, cable in enumerate(robot.names):
            anchor = mj.mj_name2id(model, mj.mjtObj.mjOBJ_SITE, f"anchor_{cable}")
            attach = mj.mj_name2id(model, mj.mjtObj.mjOBJ_SITE, f"attach_{cable}")
            assert data.site_xpos[anchor] == pytest.approx(robot.anchors[i], abs=1e-12)
            expected = pose.position + rot @ (robot.attach[i] - robot.center_of_mass)
            assert data.site_xpos[attach] == pytest.approx(expected, abs=1e-12)
        assert data.ten_length == pytest.approx(cs.check(robot, pose).distances, rel=1e-12)
        world = _world_pose(mj, model, data)
        assert world.position == pytest.approx(pose.position, abs=1e-12)
        assert abs(world.quaternion @ pose.quaternion) == pytest.approx(1.0, abs=1e-12)
        # Unilateral cables: limited to [0, length].
        assert model.tendon_limited.all()
        assert model.tendon_range[:, 0] == pytest.approx(0.0)
        assert model.tendon_range[:, 1] == pytest.approx(robot.lengths, rel=1e-15)


def test_export_needs_cable_lengths_and_valid_settings():
    robot = cs.Robot([[0, 0, 0], [1, 0, 0]], [[0, 0, 0], [1, 0, 1]], weight=10)
    with pytest.raises(cs.RobotError, match="no cable lengths"):
        to_mjcf(robot, cs.Pose([0, 0, -1]))
    table3 = cs.example("table3")
    pose = cs.Pose([3, 4, 6])
    with pytest.raises(cs.InputError, match="twice the timestep"):
        to_mjcf(table3, pose, timestep=0.01, timeconst=0.015)
    with pytest.raises(cs.InputError, match="impedance"):
        to_mjcf(table3, pose, impedance=1.0)
    with pytest.raises(cs.InputError, match="damping"):
        to_mjcf(table3, pose, damping=(1.0, -1.0))


def test_default_damping_is_critical_for_a_pendulum_of_the_mean_cable_length():
    robot = cs.example("table3")
    linear, angular = default_damping(robot)
    mass = 10 / STANDARD_GRAVITY
    omega = np.sqrt(STANDARD_GRAVITY / 9.0)  # mean of 7.5, 10 and 9.5
    assert linear == pytest.approx(2 * mass * omega)
    # A unit box (attach points at distance 1 along each axis): I = m (1 + 1) / 3.
    assert angular / linear == pytest.approx(2 / 3)


def test_cable_names_are_escaped_in_the_xml(mj):
    robot = cs.Robot(
        [[0, 0, 0], [4, 0, 0]],
        [[-1, 0, 0], [1, 0, 0]],
        weight=10,
        gravity=(0, 0, 1),
        lengths=[5, 5],
        names=['a"<&', "b"],
    )
    model = mj.MjModel.from_xml_string(to_mjcf(robot, cs.Pose([2, 0, 4])))
    assert mj.mj_id2name(model, mj.mjtObj.mjOBJ_TENDON, 0) == 'cable_a"<&'


# --- statics in MuJoCo -------------------------------------------------------------------


@pytest.mark.parametrize("name", ROBOTS)
def test_platform_released_at_each_feasible_equilibrium_is_held_by_our_tensions(mj, name, solved):
    """Released at rest exactly at an equilibrium, the platform hangs on its cables: a moment
    later it has not moved and MuJoCo's tendon forces are the tensions we compute.

    The moment is half a second for a stable equilibrium, and a twentieth of one for the others.
    The stiff tendon limits still leave a static offset of 1e-8 to 7e-8 robot sizes. An unstable
    equilibrium amplifies that offset: on Table IV's first ``<>`` equilibrium about 1.7 times
    every tenth of a second (the turn grows from 2e-8 rad at 0.1 s to 1.3e-7 rad at 0.5 s), on
    the pulley crane's upper ``<>`` one fast enough to leave the tolerance within 0.2 s. That
    growth measures MuJoCo's softness and the instability, not our pose."""
    robot = cs.example(name)
    feasible = solved[name].feasible()
    if name in PAPER_COUNTS:
        assert len(feasible) == PAPER_COUNTS[name][0]
    for eq in feasible:
        model, data = _load(mj, robot, eq.pose)
        hold = 0.5 if eq.stable else 0.05
        mj.mj_step(model, data, nstep=round(hold / model.opt.timestep))
        forces = np.zeros(robot.n_cables)
        for row in range(data.nefc):
            assert data.efc_type[row] == mj.mjtConstraint.mjCNSTR_LIMIT_TENDON
            forces[data.efc_id[row]] += data.efc_force[row]
        assert forces == pytest.approx(eq.tensions, abs=1e-6 * robot.weight)
        assert set(np.flatnonzero(forces > 0)) == set(eq.taut)
        assert _is_at(robot, eq, _world_pose(mj, model, data))


# --- stability in MuJoCo -----------------------------------------------------------------


#: The beam on two eyes turns about the line through its eyes with little stiffness (G hangs
#: 0.3 m below it), so MuJoCo's soft limits leave a platform that fell onto its stable pose
#: 1.2e-7 rad off it, above REST_TOL; its random drops are checked below.
PERTURBED = [name for name in ROBOTS if name != "eyelet4"]


@pytest.mark.parametrize("name", PERTURBED)
def test_perturbed_equilibria_return_if_stable_and_leave_if_not(mj, name, solved):
    """Every real equilibrium (infeasible ones too), perturbed: the stable ones return to
    where they were, every other one leaves for a predicted stable equilibrium."""
    robot = cs.example(name)
    equilibria = solved[name].equilibria
    stable = [eq for eq in equilibria if eq.stable]
    assert len(stable) == 1
    if name in PAPER_COUNTS:
        assert len(equilibria) == PAPER_COUNTS[name][1]
    scale = _scale(robot)
    rng = np.random.default_rng(7)
    wrong = []
    for k, eq in enumerate(equilibria):
        start = perturb(robot, eq.pose, SHAKE * scale, SHAKE, seed=rng)
        assert not cs.check(robot, start).stretched
        res = simulate(robot, start, equilibria=equilibria)
        landed = res.nearest
        assert res.at_rest, f"#{k} did not come to rest"
        assert landed is not None and _is_at(robot, landed, res.rest), f"#{k}: {res!r}"
        if eq.stable and res.nearest_index != k:
            wrong.append(f"stable #{k} did not return: {res!r}")
        if not eq.stable:
            moved = pose_distance(eq, res.rest)
            stayed = moved[0] <= 1e3 * REST_TOL * scale and moved[1] <= 1e3 * REST_TOL
            if not landed.stable or res.nearest_index == k or stayed:
                wrong.append(f"unstable #{k} ({eq.stability}, feasible {eq.feasible}): {res!r}")
    assert not wrong, "\n".join(wrong)


@pytest.mark.parametrize("name", ROBOTS)
def test_from_random_starts_the_platform_rests_at_a_predicted_stable_equilibrium(mj, name, solved):
    robot = cs.example(name)
    equilibria = solved[name].equilibria
    centre = solved[name].stable()[0].position
    rng = np.random.default_rng(2013)
    for trial in range(20):
        start = _random_pose(robot, rng, centre)
        res = simulate(robot, start, equilibria=equilibria)
        assert res.at_rest, f"start {trial} did not come to rest: {res!r}"
        assert res.nearest is not None and res.nearest.stable, f"start {trial}: {res!r}"
        assert _is_at(robot, res.nearest, res.rest), f"start {trial}: {res!r}"
        # At rest the tendons carry the predicted tensions, and only the taut cables pull.
        assert res.tensions == pytest.approx(res.nearest.tensions, abs=1e-6 * robot.weight)
        assert res.taut == res.nearest.taut


def test_stiff_limits_are_needed_mujoco_default_softness_rests_visibly_off(mj, solved):
    """With MuJoCo's default limit softness (impedance about 0.9, 20 ms) the cables stretch by
    about 0.1 * 0.02**2 * g = 4e-4 at rest, so the platform rests that far from the
    equilibrium; the stiff defaults bring it within REST_TOL."""
    robot = cs.example("table3")
    eq = solved["table3"].stable()[0]
    start = perturb(robot, eq.pose, 1e-3, 1e-3, seed=3)
    soft = simulate(robot, start, impedance=0.9, timeconst=0.02, equilibria=[eq])
    stiff = simulate(robot, start, equilibria=[eq])
    assert soft.at_rest and stiff.at_rest
    assert 1e-4 < soft.stretch.max() < 2e-3
    assert 1e-4 < soft.position_error < 1e-2
    assert stiff.stretch.max() < 1e-7
    assert stiff.position_error < REST_TOL * _scale(robot) < 1e-2 * soft.position_error


# --- helpers -----------------------------------------------------------------------------


def test_perturb_moves_by_the_requested_amount_without_stretching_a_cable(solved):
    robot = cs.example("table4")
    for eq in solved["table4"].equilibria:
        for seed in range(3):
            start = perturb(robot, eq.pose, 1e-3, 2e-3, seed=seed)
            assert not cs.check(robot, start).stretched
            if eq.stretched:
                continue  # not an admissible pose: pulled back as far as it takes
            position, angle = pose_distance(eq, start)
            # From an admissible pose the pull-back is a step of the perturbation's size.
            assert 0 < position < 1e-3 + 2e-3 * robot.characteristic_length * 3
            assert 0 < angle < 1e-2
    # Away from the cables' lengths nothing is pulled back: the perturbation is exact.
    free = cs.Pose([4.5, 3.7, 3.0])
    assert (cs.check(robot, free).distances < robot.lengths - 0.1).all()
    start = perturb(robot, free, 0.01, 0.02, seed=5)
    assert np.linalg.norm(start.position - free.position) == pytest.approx(0.01, rel=1e-12)
    turn = 2 * np.arccos(abs(start.quaternion @ free.quaternion))
    assert turn == pytest.approx(0.02, rel=1e-6)
    with pytest.raises(cs.InputError, match="displacement"):
        perturb(robot, free, -1.0, 0.0)


def test_distance_to_a_family_ignores_its_free_rotation():
    robot = cs.example("fig5")  # attach points collinear with G: rotation about B1B2
    eq = cs.solve(robot, progress=False)[0]
    assert eq.family is not None
    b1, b2 = (robot.attach - robot.center_of_mass) @ eq.pose.rotation_matrix.T
    axis = (b2 - b1) / np.linalg.norm(b2 - b1)
    turn = np.concatenate([[np.cos(0.35)], np.sin(0.35) * axis])  # 0.7 rad about the axis
    w1, v1 = turn[0], turn[1:]
    w2, v2 = eq.quaternion[0], eq.quaternion[1:]
    turned = np.concatenate([[w1 * w2 - v1 @ v2], w1 * v2 + w2 * v1 + np.cross(v1, v2)])
    assert pose_distance(eq, cs.Pose(eq.position, turned)) == pytest.approx((0, 0), abs=1e-12)
    # A turn about a perpendicular axis is seen in full.
    other = np.cross(axis, [0.0, 0.0, 1.0])
    other = other / np.linalg.norm(other) if np.linalg.norm(other) > 0 else np.array([1, 0, 0])
    tilt = np.concatenate([[np.cos(0.1)], np.sin(0.1) * other])
    w1, v1 = tilt[0], tilt[1:]
    tilted = np.concatenate([[w1 * w2 - v1 @ v2], w1 * v2 + w2 * v1 + np.cross(v1, v2)])
    assert pose_distance(eq, cs.Pose(eq.position, tilted))[1] == pytest.approx(0.2, rel=1e-9)
    # A family of one vertical cable: the solver's axis is used.
    table3 = cs.solve(cs.example("table3"), all=True, progress=False)
    vertical = next(e for e in table3 if e.family_axis is not None)
    spin = np.array([np.cos(0.5), *(np.sin(0.5) * np.asarray(vertical.family_axis))])
    w1, v1 = spin[0], spin[1:]
    w2, v2 = vertical.quaternion[0], vertical.quaternion[1:]
    spun = np.concatenate([[w1 * w2 - v1 @ v2], w1 * v2 + w2 * v1 + np.cross(v1, v2)])
    assert pose_distance(vertical, cs.Pose(vertical.position, spun))[1] == pytest.approx(
        0, abs=1e-12
    )


def test_simulate_without_mujoco_says_how_to_install_it(monkeypatch):
    monkeypatch.setitem(sys.modules, "mujoco", None)
    robot = cs.example("table3")
    with pytest.raises(ImportError, match=r"pip install 'cablestatics\[mujoco\]'"):
        simulate(robot, cs.Pose([3, 4, 5]), equilibria=[])
    code, out, err = run_runner(["simulate", "table3", "--from", "1"])
    assert code == 2 and out == ""
    assert err.strip() == "error: MuJoCo is not installed: pip install 'cablestatics[mujoco]'"
    # Writing the model needs no MuJoCo.
    code, out, err = run_runner(["export", "mujoco", "table3", "--position", "3,4,5"])
    assert code == 0 and out.startswith('<mujoco model="Table III 3-3 robot">'), err


# --- command line ------------------------------------------------------------------------


def test_cli_export_writes_a_model_mujoco_loads_at_the_given_pose(mj, run, tmp_path):
    out_file = tmp_path / "table3.xml"
    pose = "2.931333,4.076890,6.045191,1,-3.355398,0.542536,1.711023"
    code, out, err = run(["export", "mujoco", "table3", "--pose", pose, "-o", str(out_file)])
    assert code == 0 and err == "" and out == ""
    model = mj.MjModel.from_xml_path(str(out_file))
    data = mj.MjData(model)
    mj.mj_forward(model, data)
    expected = cs.Pose([2.931333, 4.076890, 6.045191], [1, -3.355398, 0.542536, 1.711023])
    got = _world_pose(mj, model, data)
    assert got.position == pytest.approx(expected.position, abs=1e-12)
    assert abs(got.quaternion @ expected.quaternion) == pytest.approx(1.0, abs=1e-12)
    # --position/--quaternion give the same model; without a pose, the stable equilibrium.
    code, same, _ = run_runner(
        [
            "export",
            "mujoco",
            "table3",
            "--position",
            "2.931333,4.076890,6.045191",
            "--quaternion",
            "1,-3.355398,0.542536,1.711023",
        ]
    )
    assert code == 0 and same == out_file.read_text()
    code, default, _ = run_runner(["export", "mujoco", "table3"])
    stable = cs.solve(cs.example("table3"), progress=False).stable()[0]
    assert code == 0 and default == to_mjcf(cs.example("table3"), stable.pose)


def test_cli_simulate_from_an_unstable_equilibrium_reports_the_stable_one(mj, run):
    code, out, err = run(["simulate", "table3", "--from", "3", "--perturb", "0.001", "--json"])
    assert code == 0, err
    data = json.loads(out)
    assert data["at_rest"] is True
    assert data["nearest"]["number"] == 1 and data["nearest"]["index"] == 0
    assert data["nearest"]["stable"] is True and data["nearest"]["stability"] == ">"
    assert data["position_error"] < 1e-6 and data["angle_error"] < 1e-6
    assert data["tensions"] == pytest.approx([5.26, 5.11, 5.81], abs=0.01)
    assert data["taut"] == [0, 1, 2]
    unstable = cs.solve(cs.example("table3"), progress=False)[2]
    start = cs.Pose(data["start"]["position"], data["start"]["quaternion"])
    assert 0 < pose_distance(unstable, start)[0] < 2e-3


def test_cli_simulate_table_from_a_pose(mj):
    code, out, err = run_runner(
        ["simulate", "table4", "--from", "4.5,3.7,5.0,1,0,0,0", "--damping", "2,1.5"]
    )
    assert code == 0, err
    assert "came to rest after" in out
    assert "nearest predicted equilibrium: #1 (stable, H_r >)" in out
    assert "tensions at rest: 1: 7.5449, 2: slack, 3: 6.2500, 4: slack" in out


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["simulate", "table3"], "give the start with --from"),
        (
            ["simulate", "table3", "--from", "7"],
            "no equilibrium #7 (the listed equilibria are 1 to 6",
        ),
        (["simulate", "table3", "--from", "x"], '"x" is neither an equilibrium number nor a pose'),
        (["simulate", "table3", "--from", "1,2,3"], "expected 7 comma-separated numbers"),
        (["simulate", "table3", "--from", "1", "--position", "1,2,3"], "either with --from"),
        (["simulate", "table3", "--from", "1", "--perturb", "1,2,3"], "--perturb: expected 1 or 2"),
        (["simulate", "table3", "--from", "1", "--perturb", "-1"], "must be >= 0"),
        (["simulate", "table3", "--from", "1", "--timeconst", "0.001"], "twice the timestep"),
        (["simulate", "table3", "--from", "1", "--max-time", "0"], "max_time must be finite"),
        (["simulate", "table3", "--from", "1", "--damping", "1,2,3"], "--damping: expected"),
        (["simulate", "nosuch", "--from", "1"], "nosuch: file not found"),
        (["export", "mujoco", "table3", "--quaternion", "1,0,0,0"], "--quaternion needs"),
        (["export", "mujoco", "table3", "--pose", "1,2,3"], "expected 7 comma-separated"),
        (["export", "mujoco", "table3", "--pose", "1,2,3,0,0,0,0"], "quaternion"),
        (["export", "mujoco", "table3", "--lengths", "1,2"], "--lengths: expected 3 numbers"),
        (["export", "mujoco", "table3", "-o", "/nonexistent/dir/x.xml"], "cannot write"),
    ],
)
def test_cli_bad_input_is_one_line_and_exit_2(request, args, message):
    if args[0] == "simulate":
        request.getfixturevalue("mj")  # without MuJoCo, simulate reports that first
    code, out, err = run_runner(args)
    assert code == 2, (out, err)
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: ") and message in lines[0], err


def test_cli_robot_without_lengths_is_bad_input(mj, tmp_path):
    path = tmp_path / "robot.toml"
    path.write_text(
        "weight = 10.0\n[[cable]]\nanchor = [0, 0, 0]\nattach = [0, 0, 0]\n"
        "[[cable]]\nanchor = [1, 0, 0]\nattach = [1, 0, 0]\n"
    )
    for args in (["export", "mujoco", str(path)], ["simulate", str(path), "--from", "1"]):
        code, _, err = run_runner(args)
        assert code == 2 and "no cable lengths" in err and len(err.strip().splitlines()) == 1


def test_a_family_of_rotations_is_where_the_platform_rests_at_some_angle(mj):
    """The Fig. 5 robot's attach points are collinear with G: its equilibria are families of
    rotations about B1B2 (class >=). Started turned about that line and moved, the platform
    comes to rest on the family (at some angle about the line) and nowhere else."""
    robot = cs.example("fig5")
    result = cs.solve(robot, progress=False)
    family = [eq for eq in result if eq.feasible and eq.stability == ">="]
    assert family and all(eq.family is not None for eq in family)
    rng = np.random.default_rng(5)
    for _ in range(3):
        start = perturb(robot, family[0].pose, 0.05, 0.5, seed=rng)
        res = simulate(robot, start, equilibria=result.equilibria)
        assert res.at_rest and res.nearest is not None and res.nearest.family is not None
        assert res.position_error <= REST_TOL * _scale(robot) and res.angle_error <= REST_TOL
        # The angle about B1B2 is free: the rest orientation is not the listed one.
        assert _rotation_angle(res.rest, res.nearest) > 1e-3
