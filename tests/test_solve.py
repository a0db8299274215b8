"""``cs.solve`` with the closed-form 2-2 method: the paper's Tables I and II from the cable lengths
alone, the 24 real solutions of the perturbed Fig. 5 robot, and random robots cross-checked
against local solving from many random starts."""

from __future__ import annotations

import doctest
import importlib
import json
import math

import numpy as np
import paper
import pytest
from scipy.optimize import least_squares
from scipy.spatial.transform import Rotation

import cablestatics as cs
from cablestatics.equilibrium import pose_distance

TWO_PI = 2.0 * math.pi
#: Tables I-II print G and theta with 4 (or 5) decimals.
PRINTED = 1e-4


def angle_gap(a: float, b: float) -> float:
    """Distance between two angles on the circle."""
    return abs((a - b + math.pi) % TWO_PI - math.pi)


@pytest.fixture(scope="module")
def fig4_all() -> cs.SolveResult:
    return cs.solve(cs.example("fig4"), all=True)


@pytest.fixture(scope="module")
def fig5_all() -> cs.SolveResult:
    return cs.solve(cs.example("fig5"), all=True)


def table1() -> list[tuple[str, float, paper.PaperRow]]:
    """(mode, theta, row) of every Table I row; row 13 is mode II, theta = pi/2."""
    out = []
    for printed, row in zip(paper.TABLES["table1"]["rows"], paper.table1_rows(), strict=True):
        mode = "II" if printed[0] == "-" else printed[0]
        out.append((mode, float(printed[3]), row))
    return out


def matching(result: cs.SolveResult, mode: str | None, x: float, z: float, tol: float) -> list:
    return [
        eq
        for eq in result
        if (mode is None or eq.mode == mode)
        and abs(eq.plane_position[0] - x) <= tol
        and abs(eq.plane_position[1] - z) <= tol
    ]


# --- Table I: the Fig. 4 robot -------------------------------------------------------------


def test_table1_has_thirteen_equilibria(fig4_all):
    assert len(fig4_all) == 13
    report = fig4_all.report
    assert report["method"] == "closed-form"
    assert report["equilibria"] == 13
    assert report["feasible"] == 6
    assert report["stable"] == 1
    assert report["collinear"] is False
    assert [m["mode"] for m in report["modes"]] == ["I", "II"]
    for m in report["modes"]:
        assert m["degree"] == 12
        assert m["real_roots"] == 6
        assert m["solutions"] == 6
        assert m["failed"] == 0
    assert report["single_cable"]["kept"] == 1
    assert report["single_cable"]["candidates"] >= 1
    assert sorted(eq.mode for eq in fig4_all) == ["I"] * 6 + ["II"] * 7
    assert all(eq.multiplicity == 1 for eq in fig4_all)


@pytest.mark.parametrize(("mode", "theta", "row"), [pytest.param(*r, id=r[2].id) for r in table1()])
def test_table1_row_from_lengths_alone(fig4_all, mode, theta, row):
    gx, gz = row.position[0], row.position[2]
    found = matching(fig4_all, mode, gx, gz, PRINTED)
    assert len(found) == 1, f"{row.id}: {len(found)} equilibria at G = ({gx}, {gz})"
    eq = found[0]
    assert angle_gap(eq.theta, theta) <= PRINTED
    assert 0.0 <= eq.theta < TWO_PI
    np.testing.assert_allclose(eq.tensions, row.tensions, rtol=0, atol=paper.TENSION_ABS)
    assert eq.taut == list(row.taut)
    assert eq.stability == row.spatial
    assert eq.planar_stability == row.planar
    # The paper's frames are the robot's own: G = (x, 0, z), R = R_I or R_II (eqs. 21-22).
    np.testing.assert_allclose(eq.position, [gx, 0.0, gz], atol=PRINTED)
    np.testing.assert_allclose(eq.pose.rotation_matrix, row.rotation, atol=2 * PRINTED)
    assert eq.equilibrium and eq.residual < 1e-9
    np.testing.assert_allclose(eq.cable_lengths, [6.5, 6.5])
    np.testing.assert_allclose(eq.distances[eq.taut], 6.5, rtol=1e-10)
    assert eq.certified is None


def test_table1_row13_is_the_single_cable_configuration(fig4_all):
    (eq,) = [eq for eq in fig4_all if len(eq.taut) == 1]
    assert eq.taut == [1]
    np.testing.assert_allclose(eq.plane_position, [5.0, 5.0], atol=1e-12)
    assert eq.tensions[0] == 0.0
    assert eq.tensions[1] == pytest.approx(10.0, abs=1e-9)
    # Fig. 4(c): the slack cable is 6.02 long, shorter than its 6.5.
    assert eq.distances[0] == pytest.approx(6.02, abs=0.005)
    assert eq.feasible and not eq.stable
    assert eq.family is not None and "vertical" in eq.family


def test_without_all_only_the_feasible_equilibria_are_kept(fig4_all):
    res = cs.solve(cs.example("fig4"))
    assert not res.all and fig4_all.all
    # The report counts every equilibrium either way.
    assert res.report["equilibria"] == 13
    assert len(res) == 6
    assert all(eq.feasible for eq in res)
    rows = {k for k, (mode, _, row) in enumerate(table1(), start=1) if np.all(row.tensions >= 0)}
    assert rows == {1, 2, 7, 8, 9, 13}
    kept = {
        k
        for k, (mode, _, row) in enumerate(table1(), start=1)
        if matching(res, mode, row.position[0], row.position[2], PRINTED)
    }
    assert kept == rows
    # Of these only Table I row 1 is stable, as the paper says.
    (stable,) = res.stable()
    np.testing.assert_allclose(stable.plane_position, [2.8195, 6.2996], atol=PRINTED)
    assert [eq.plane_position.tolist() for eq in res.feasible()] == [
        eq.plane_position.tolist() for eq in res
    ]


def test_plane_position_is_g_in_the_paper_frame(fig4_all):
    frame = cs.two_cable_frame(cs.example("fig4"))
    np.testing.assert_array_equal(frame.base_rotation, np.eye(3))
    np.testing.assert_array_equal(frame.platform_rotation, np.eye(3))
    for eq in fig4_all:
        np.testing.assert_allclose(frame.to_plane(eq.position), eq.plane_position, atol=1e-12)


# --- Table II: the Fig. 5 robot (coincident modes) -----------------------------------------


def attach_points(eq: cs.Equilibrium, robot: cs.Robot) -> np.ndarray:
    return eq.position + robot.attach @ eq.pose.rotation_matrix.T


def test_table2_rows_and_their_mirror_images(fig5_all):
    robot = cs.example("fig5")
    assert len(fig5_all) == 12
    assert all(eq.multiplicity == 2 for eq in fig5_all)
    assert fig5_all.report["collinear"] is True
    assert [m["real_roots"] for m in fig5_all.report["modes"]] == [12, 12]
    assert fig5_all.report["single_cable"]["kept"] == 0
    for k, row in enumerate(paper.table2_rows(), start=1):
        theta = paper.TABLES["table2"]["rows"][k - 1][2]
        gx, gz = row.position[0], row.position[2]
        (eq,) = matching(fig5_all, None, gx, gz, PRINTED)
        assert angle_gap(eq.theta, theta) <= PRINTED, row.id
        np.testing.assert_allclose(eq.tensions, row.tensions, atol=paper.TENSION_ABS)
        assert (eq.stability, eq.planar_stability) == (row.spatial, row.planar), row.id
        assert eq.feasible
        # The mirror image through the x-axis: same cable geometry, tensions reversed.
        (mirror,) = matching(fig5_all, None, gx, -gz, PRINTED)
        np.testing.assert_allclose(mirror.tensions, -eq.tensions, atol=1e-9)
        assert not mirror.feasible
        flip = np.array([1.0, 1.0, -1.0])
        np.testing.assert_allclose(
            attach_points(mirror, robot), attach_points(eq, robot) * flip, atol=1e-9
        )


def test_table2_special_rows(fig5_all):
    row1 = matching(fig5_all, None, 2.5, 6.32456, PRINTED)[0]
    assert row1.stability == ">=" and row1.planar_stability == ">"
    assert not row1.stable  # semidefinite: the free rotation about B1B2
    assert angle_gap(row1.theta, 0.0) <= 1e-9
    # theta = pi: the root at t = tan(theta / 2) = infinity that eq. (29) alone misses.
    row4 = matching(fig5_all, None, 2.5, 5.47723, PRINTED)[0]
    assert angle_gap(row4.theta, math.pi) <= 1e-9
    np.testing.assert_allclose(row4.tensions, [5.93, 5.93], atol=0.01)
    for eq in fig5_all:
        assert eq.family is not None and eq.family.startswith("rotation about the line B1B2")
    assert cs.solve(cs.example("fig5")).stable() == []


# --- Perturbed Fig. 5 robot: 24 real solutions ---------------------------------------------


def perturbed_fig5(eps: float = 0.002) -> cs.Robot:
    return cs.Robot(
        [[0, 0, 0], [5, 0, eps]],
        [[-1, 0, 0], [1 + eps, 0, eps]],
        weight=10,
        gravity=(0, 0, 1),
        lengths=[6.5, 6.5],
        name="perturbed Fig. 5",
    )


def test_perturbed_fig5_has_24_real_distinct_solutions():
    res = cs.solve(perturbed_fig5(), all=True)
    both = [eq for eq in res if eq.taut == [0, 1]]
    assert len(both) == 24
    assert all(eq.multiplicity == 1 for eq in both)
    assert all(eq.family is None for eq in both)
    assert res.report["collinear"] is False
    assert [(m["mode"], m["real_roots"]) for m in res.report["modes"]] == [("I", 12), ("II", 12)]
    assert sorted(eq.mode for eq in both) == ["I"] * 12 + ["II"] * 12
    poses = np.array(
        [np.concatenate([eq.position, eq.pose.rotation_matrix.ravel()]) for eq in both]
    )
    gaps = np.linalg.norm(poses[:, None, :] - poses[None, :, :], axis=2)
    assert gaps[~np.eye(24, dtype=bool)].min() > 1e-3
    robot = perturbed_fig5()
    for eq in both:
        again = cs.check(robot, eq.pose, taut=[0, 1])
        assert again.residual < 1e-9
        np.testing.assert_allclose(again.tensions, eq.tensions, atol=1e-8)


# --- Random robots: the closed form holds every equilibrium local solving finds ------------


def random_robot(rng: np.random.Generator, index: int) -> cs.Robot:
    """A 2-cable robot with its anchors far apart compared with the platform (assumption A)."""
    tilt = rng.normal(size=3) * 0.3
    gravity = np.array([0.0, 0.0, -1.0]) + tilt
    gravity /= np.linalg.norm(gravity)
    while True:
        a1 = rng.uniform(-2, 2, size=3)
        a2 = a1 + rng.uniform(-6, 6, size=3)
        attach = rng.uniform(-1, 1, size=(2, 3))
        horizontal = (a2 - a1) - np.dot(a2 - a1, gravity) * gravity
        if np.linalg.norm(horizontal) > np.linalg.norm(attach[1] - attach[0]) + 1.0:
            break
    span = np.linalg.norm(a2 - a1)
    return cs.Robot(
        [a1, a2],
        attach,
        weight=rng.uniform(1, 20),
        gravity=gravity,
        center_of_mass=rng.uniform(-0.3, 0.3, size=3),
        lengths=rng.uniform(0.6, 1.2, size=2) * span,
        name=f"random {index}",
    )


def rodrigues(rotvec: np.ndarray) -> np.ndarray:
    """Rotation matrix of a rotation vector."""
    angle = math.sqrt(float(rotvec[0] ** 2 + rotvec[1] ** 2 + rotvec[2] ** 2))
    if angle < 1e-300:
        return np.eye(3)
    x, y, z = (float(v) / angle for v in rotvec)
    c, s = math.cos(angle), math.sin(angle)
    t = 1.0 - c
    return np.array(
        [
            [c + x * x * t, x * y * t - z * s, x * z * t + y * s],
            [y * x * t + z * s, c + y * y * t, y * z * t - x * s],
            [z * x * t - y * s, z * y * t + x * s, c + z * z * t],
        ]
    )


class SpatialEquations:
    """The 8 equations of two taut cables in the unknowns (position, rotation vector, lambda):
    2 lengths, 3 force, 3 moment about G, made relative."""

    def __init__(self, robot: cs.Robot) -> None:
        self.anchors = robot.anchors
        self.b = robot.attach - robot.center_of_mass
        self.rho2 = robot.lengths**2
        self.weight = robot.weight
        self.g = robot.weight * robot.gravity

    def __call__(self, unknowns: np.ndarray) -> np.ndarray:
        lam = unknowns[6:, None]
        r = self.b @ rodrigues(unknowns[3:6]).T
        s = unknowns[:3] + r - self.anchors
        cross = r[:, [1, 2, 0]] * s[:, [2, 0, 1]] - r[:, [2, 0, 1]] * s[:, [1, 2, 0]]
        out = np.empty(8)
        out[:2] = (np.sum(s * s, axis=1) - self.rho2) / self.rho2
        out[2:5] = ((lam * s).sum(axis=0) - self.g) / self.weight
        out[5:] = (lam * cross).sum(axis=0) / self.weight
        return out


def local_equilibria(robot: cs.Robot, rng: np.random.Generator, starts: int) -> list:
    """Solutions of :class:`SpatialEquations` by least squares from random starts."""
    equations = SpatialEquations(robot)
    centre = robot.anchors.mean(axis=0)
    span = float(np.max(robot.lengths))
    found = []
    for _ in range(starts):
        guess = np.concatenate(
            [
                centre + rng.uniform(-1.5, 1.5, size=3) * span,
                Rotation.random(random_state=rng).as_rotvec(),
                rng.normal(size=2) * robot.weight / span,
            ]
        )
        sol = least_squares(
            equations, guess, method="lm", xtol=1e-15, ftol=1e-15, gtol=1e-15, max_nfev=400
        )
        if np.max(np.abs(sol.fun)) < 1e-11:
            found.append(sol.x)
    return found


def one_cable_member(res: cs.SolveResult, robot: cs.Robot, u: np.ndarray, loaded: int) -> bool:
    """Whether a solution with one zero tension is a member of a reported one-cable family: the
    same G, turned about the vertical through the loaded cable."""
    for eq in res:
        if eq.taut != [loaded] or not np.allclose(eq.position, u[:3], atol=1e-7):
            continue
        turn = Rotation.from_matrix(rodrigues(u[3:6]) @ eq.pose.rotation_matrix.T).as_rotvec()
        angle = np.linalg.norm(turn)
        if angle < 1e-7 or np.linalg.norm(np.cross(turn / angle, robot.gravity)) < 1e-7:
            return True
    return False


@pytest.mark.parametrize("index", range(4))
def test_random_robots_local_solutions_are_in_the_closed_form_set(index):
    rng = np.random.default_rng(1000 + index)
    robot = random_robot(rng, index)
    res = cs.solve(robot, all=True)
    both = [eq for eq in res if eq.taut == [0, 1]]
    assert 0 < len(both) <= 24
    assert sum(m["solutions"] for m in res.report["modes"]) == sum(eq.multiplicity for eq in both)
    for eq in both:
        # Each closed-form solution solves the spatial equations.
        unknowns = np.concatenate(
            [
                eq.position,
                Rotation.from_matrix(eq.pose.rotation_matrix).as_rotvec(),
                eq.tensions / eq.cable_lengths,
            ]
        )
        assert np.max(np.abs(SpatialEquations(robot)(unknowns))) < 1e-9
    local = local_equilibria(robot, rng, 100)
    assert len(local) >= 10
    distinct = []
    for u in local:
        tensions = u[6:] * robot.lengths
        zero = np.abs(tensions) < 1e-9 * robot.weight
        if zero.any():
            # One cable at its length without tension: the other one vertical, carrying the
            # whole load. Pulling, that is a member of a one-cable family; pushing (its attach
            # point above its anchor), the paper's condition (4) rules it out.
            loaded = int(np.flatnonzero(~zero)[0])
            assert tensions[loaded] < 0 or one_cable_member(res, robot, u, loaded)
            continue
        rotation = rodrigues(u[3:6])
        hits = [
            eq
            for eq in both
            if np.allclose(eq.position, u[:3], atol=1e-6 * np.max(robot.lengths))
            and np.allclose(eq.pose.rotation_matrix, rotation, atol=1e-6)
        ]
        assert len(hits) == 1, f"local solution {u[:3]} not in the closed-form set"
        np.testing.assert_allclose(hits[0].tensions, tensions, rtol=1e-6, atol=1e-9)
        if not any(h is hits[0] for h in distinct):
            distinct.append(hits[0])
    assert len(distinct) >= 2


# --- API: options, errors, JSON, repr ------------------------------------------------------


def test_solve_with_lengths_and_auto_method():
    robot = cs.example("fig4")
    longer = cs.solve(robot, [6.5, 7.0], all=True)
    np.testing.assert_array_equal(longer.lengths, [6.5, 7.0])
    np.testing.assert_array_equal(longer.robot.lengths, [6.5, 7.0])
    for eq in longer:
        np.testing.assert_allclose(eq.distances[eq.taut], np.array([6.5, 7.0])[eq.taut])
    auto = cs.solve(robot, method="auto", all=True)
    assert [eq.plane_position.tolist() for eq in auto] == [
        eq.plane_position.tolist() for eq in cs.solve(robot, all=True)
    ]
    assert auto.report["method"] == "closed-form"


def test_seed_changes_nothing_but_round_off(fig4_all):
    other = cs.solve(cs.example("fig4"), all=True, seed=12345)
    assert other.report["seed"] == 12345
    assert len(other) == len(fig4_all)
    for eq in fig4_all:
        (twin,) = matching(other, eq.mode, *eq.plane_position, 1e-9)
        np.testing.assert_allclose(twin.tensions, eq.tensions, atol=1e-9)


@pytest.mark.parametrize(
    ("kwargs", "error", "message"),
    [
        ({"method": "newton"}, cs.InputError, 'method must be one of "auto", "closed-form"'),
        ({"seed": -1}, cs.InputError, "seed must be between"),
        ({"seed": 1.5}, cs.InputError, "seed must be an integer"),
        ({"length_tol": 0}, cs.InputError, "length_tol must be finite and > 0"),
        ({"eig_tol": "x"}, cs.InputError, "eig_tol must be a number"),
        ({"lengths": [6.5]}, cs.RobotError, "lengths"),
        ({"lengths": [6.5, -1]}, cs.RobotError, r'cable "2": length must be finite and > 0'),
    ],
)
def test_bad_options(kwargs, error, message):
    with pytest.raises(error, match=message):
        cs.solve(cs.example("fig4"), **kwargs)


def test_scope_errors():
    with pytest.raises(cs.MethodError, match="2 cables"):
        cs.solve(cs.example("table3"), method="closed-form")
    assert issubclass(cs.MethodError, cs.InputError)
    bare = cs.Robot(
        cs.example("fig4").anchors, cs.example("fig4").attach, weight=10.0, gravity=(0, 0, 1)
    )
    with pytest.raises(cs.RobotError, match="no cable lengths"):
        cs.solve(bare)
    with pytest.raises(cs.InputError, match=r"must be a cablestatics\.Robot"):
        cs.solve("fig4")  # type: ignore[arg-type]


def test_to_dict_is_the_json_layout(fig4_all):
    data = json.loads(json.dumps(fig4_all.to_dict(), allow_nan=False))
    assert list(data) == ["kind", "robot", "lengths", "all", "equilibria", "report"]
    assert data["kind"] == "solve" and data["all"] is True
    assert data["robot"] == fig4_all.robot.to_dict()
    assert data["robot"]["name"] == "Fig. 4 2-2 robot with distinct operation modes"
    assert data["lengths"] == [6.5, 6.5]
    assert len(data["equilibria"]) == 13
    first = data["equilibria"][0]
    assert list(first)[:15] == [
        "number",
        "taut",
        "taut_names",
        "position",
        "quaternion",
        "tensions",
        "cable_lengths",
        "stability",
        "eigenvalues",
        "planar_stability",
        "feasible",
        "stable",
        "certified",
        "multiplicity",
        "family",
    ]
    for key in ("mode", "theta", "plane_position", "distances", "residual", "equilibrium"):
        assert key in first
    for eq, d in zip(fig4_all, data["equilibria"], strict=True):
        assert d["mode"] == eq.mode and d["theta"] == eq.theta
        assert d["plane_position"] == eq.plane_position.tolist()
        assert d["tensions"] == eq.tensions.tolist()
        assert d["multiplicity"] == eq.multiplicity and d["family"] == eq.family
    assert data["report"]["equilibria"] == 13
    assert data["report"]["modes"][0]["real_roots"] == 6


def test_result_behaves_like_a_sequence_and_reads_well(fig4_all):
    assert list(fig4_all) == fig4_all.equilibria
    assert fig4_all[0] is fig4_all.equilibria[0]
    assert isinstance(fig4_all[0], cs.Equilibrium)
    assert isinstance(fig4_all[0], cs.CheckResult)
    text = repr(fig4_all)
    assert text.startswith("SolveResult('Fig. 4 2-2 robot with distinct operation modes'")
    assert "13 equilibria, 6 feasible, 1 stable; 13 kept (all)" in text
    assert text.count("Equilibrium(mode=") == 13
    one = repr(fig4_all[0])
    assert "mode='I'" in one and "theta=0.44" in one and "G=(2.8195" in one
    with pytest.raises(AttributeError):
        fig4_all[0].theta = 1.0  # type: ignore[misc]
    assert not fig4_all[0].position.flags.writeable


@pytest.mark.parametrize("name", ["solve", "equilibrium"])
def test_docstring_examples(name):
    module = importlib.import_module(f"cablestatics.{name}")
    failures, tried = doctest.testmod(module, optionflags=doctest.NORMALIZE_WHITESPACE)
    assert tried > 0 and failures == 0


@pytest.mark.parametrize("name", ["fig4", "table3", "pulley3"])
def test_an_equilibrium_has_one_number_with_and_without_all(name):
    """The feasible equilibria are a prefix of every real one, stable first: result[k] (and the
    CLI's #k+1) is the same equilibrium whether or not all=True."""
    robot = cs.example(name)
    feasible = cs.solve(robot)
    every = cs.solve(robot, all=True)
    assert len(feasible) > 0 and len(every) > len(feasible)
    for k, eq in enumerate(feasible):
        assert max(pose_distance(eq, every[k].pose)) < 1e-9
    flags = [(eq.stable, eq.feasible) for eq in every]
    assert flags == sorted(flags, key=lambda f: (not f[1], not f[0]))
