"""Equilibrium tracking: samples against independent statics and the DGP, event times against
independent computations, falls, and bad input."""

from __future__ import annotations

import math

import numpy as np
import pytest

import cablestatics as cs


def _points(robot: cs.Robot, position, quaternion) -> np.ndarray:
    """G and every attach point in the base frame."""
    pose = cs.Pose(position, quaternion)
    rot = pose.rotation_matrix
    com = robot.center_of_mass
    b = (robot.attach - com) @ rot.T + np.asarray(position)
    return np.vstack([np.asarray(position), b])


def _nearest(robot, eqs, position, quaternion):
    target = _points(robot, position, quaternion)
    dists = [
        np.linalg.norm(_points(robot, e.position, e.quaternion) - target, axis=1).max() for e in eqs
    ]
    k = int(np.argmin(dists))
    return eqs[k], dists[k]


MARIONET = cs.example("marionet3")
RHO0 = np.asarray(MARIONET.lengths)


def test_samples_without_events_are_dgp_equilibria_with_the_same_class():
    lengths = [RHO0, RHO0 + np.array([0.3, -0.2, 0.1]), RHO0 + np.array([-0.2, 0.25, -0.15])]
    res = cs.track(MARIONET, lengths, [0.0, 1.0, 2.0])
    assert res.events == [] and res.completed
    assert res.times.tolist() == [0.0, 1.0, 2.0]
    for k in range(len(res)):
        robot = MARIONET.with_lengths(res.lengths[k])
        taut = np.flatnonzero(res.taut[k]).tolist()
        chk = cs.check(robot, cs.Pose(res.positions[k], res.quaternions[k]), taut)
        assert chk.equilibrium and chk.feasible
        assert chk.stability == res.stability[k] == ">"
        np.testing.assert_allclose(chk.tensions, res.tensions[k], rtol=1e-6, atol=1e-6)
        eq, dist = _nearest(robot, cs.solve(robot).equilibria, res.positions[k], res.quaternions[k])
        assert dist < 1e-6
        assert eq.stability == res.stability[k] and eq.taut == taut
        assert res.margin[k] == pytest.approx(min(eq.eigenvalues), rel=1e-6)


def test_quaternion_sign_is_continuous():
    lengths = [RHO0, RHO0 + np.array([0.5, -0.5, 0.2]), RHO0 + np.array([-0.6, 0.4, -0.3])]
    res = cs.track(MARIONET, lengths, [0.0, 1.0, 2.0], max_step=0.02)
    dots = np.einsum("ij,ij->i", res.quaternions[1:], res.quaternions[:-1])
    assert (dots > 0).all()


def test_slack_time_is_where_the_two_cable_equilibrium_reaches_the_length():
    # Cable 3 is let out at 3 m per unit time. Once slack, the platform hangs from cables 1
    # and 2, whose equilibrium does not depend on rho_3: cable 3 goes slack where its distance
    # at that equilibrium equals rho_3(t).
    res = cs.track(MARIONET, [RHO0, RHO0 + np.array([0, 0, 3])], [0.0, 1.0])
    (event,) = res.events
    assert event.kind == "slack" and event.cables == [2]
    hanging = MARIONET.with_lengths(RHO0 + np.array([0, 0, 100]))
    (eq,) = [e for e in cs.solve(hanging).stable() if e.taut == [0, 1]]
    d3 = np.linalg.norm(_points(MARIONET, eq.position, eq.quaternion)[3] - MARIONET.anchors[2])
    t_star = (d3 - RHO0[2]) / 3.0
    assert abs(event.time - t_star) <= 1e-6 + 1e-9
    assert event.time >= t_star - 1e-9  # reported at the end of the bracket where it happened
    row = event.row
    assert res.taut[row].tolist() == [True, True, False]
    np.testing.assert_allclose(res.positions[row], eq.position, atol=1e-7)


def test_taut_time_is_where_the_distance_reaches_the_length_again():
    res = cs.track(MARIONET, [RHO0, RHO0 + np.array([0, 0, 3]), RHO0], [0.0, 1.0, 2.0])
    assert [e.kind for e in res.events] == ["slack", "taut"]
    slack, taut = res.events
    # Linear ramps down and up: the same distance is reached symmetrically about t = 1.
    assert taut.time == pytest.approx(2.0 - slack.time, abs=2.5e-6)
    assert res.taut[-1].all() and res.stability[-1] == ">"
    np.testing.assert_allclose(res.positions[-1], res.positions[0], atol=1e-8)


def test_time_tolerance_is_honoured():
    coarse = cs.track(MARIONET, [RHO0, RHO0 + np.array([0, 0, 3])], [0.0, 1.0], time_tol=1e-3)
    fine = cs.track(MARIONET, [RHO0, RHO0 + np.array([0, 0, 3])], [0.0, 1.0], time_tol=1e-9)
    assert abs(coarse.events[0].time - fine.events[0].time) <= 1e-3
    assert coarse.events[0].time != fine.events[0].time


@pytest.fixture(scope="module")
def fold_track():
    robot, times, lengths = cs.example_trajectory("table3-slack-fold")
    return robot, cs.track(robot, lengths, times)


def test_example_trajectory_has_slack_taut_and_a_fold_with_a_fall(fold_track):
    _, res = fold_track
    assert [e.kind for e in res.events] == ["slack", "taut", "fold"]
    assert res.completed and res.times[-1] == 4.0
    fall = res.events[-1].fall
    assert fall is not None and fall.decided and fall.at_rest
    assert len(fall.candidates) == 2 and fall.landed.stable
    # It landed where the simulation settled, and tracking resumed from that equilibrium.
    assert fall.refined_match or fall.distance < 0.02 * 20
    row = res.events[-1].row + 1
    assert res.times[row] == pytest.approx(fall.time)
    np.testing.assert_allclose(res.positions[row], fall.landed.position, atol=1e-9)


def test_fold_is_where_the_tracked_stable_equilibrium_disappears(fold_track):
    robot, res = fold_track
    event = res.events[-1]
    state = event.row
    t, rho_t = event.time, res.lengths[state]
    times, lengths = cs.example_trajectory("table3-slack-fold")[1:]

    def rho(s):
        return np.array([np.interp(s, times, lengths[:, i]) for i in range(3)])

    np.testing.assert_allclose(rho(t), rho_t, rtol=1e-12)
    pos, quat = res.positions[state], res.quaternions[state]
    before = cs.solve(robot.with_lengths(rho(t - 1e-4))).stable()
    after = cs.solve(robot.with_lengths(rho(t + 1e-4))).stable()
    _, d_before = _nearest(robot, before, pos, quat)
    _, d_after = _nearest(robot, after, pos, quat)
    assert d_before < 0.05  # the tracked branch still exists just before (sqrt(dt) away)
    assert d_after > 0.1  # and is gone just after: only the far one is left
    assert len(before) == len(after) + 1
    assert abs(res.margin[state]) < 1e-2 * res.margin[0]


def test_fall_landing_is_the_stable_equilibrium_the_platform_settles_in(fold_track):
    robot, res = fold_track
    fall = res.events[-1].fall
    rest = robot.with_lengths(fall.lengths)
    chk = cs.check(rest, cs.Pose(fall.landed.position, fall.landed.quaternion), fall.landed.taut)
    assert chk.stable
    _, dist = _nearest(robot, [fall.landed], fall.settled_position, fall.settled_quaternion)
    assert dist == pytest.approx(fall.distance, rel=1e-9)


def test_result_exports(tmp_path, fold_track):
    _, res = fold_track
    data = res.to_dict()
    assert data["events"][2]["kind"] == "fold" and data["events"][2]["fall"]["landed"] in (0, 1)
    assert len(data["times"]) == len(res)
    import json

    json.dumps(data)
    path = tmp_path / "series.csv"
    res.to_csv(path)
    lines = path.read_text().splitlines()
    assert len(lines) == len(res) + 1
    assert lines[0].startswith("t,rho_1,rho_2,rho_3,x,y,z,qw")
    assert "fold" in lines[res.events[2].row + 1]
    assert "TrackResult('Table III 3-3 robot'" in repr(res) and "fold@3.464" in repr(res)


def test_dataframe(fold_track):
    pytest.importorskip("pandas")
    _, res = fold_track
    df = res.to_dataframe()
    assert len(df) == len(res) and df["event"].iloc[res.events[0].row] == "slack 1"


def test_plot_marks_events(tmp_path, fold_track):
    pytest.importorskip("matplotlib")
    import matplotlib

    matplotlib.use("Agg")
    _, res = fold_track
    fig = res.plot(tmp_path / "t.png")
    texts = [t.get_text() for t in fig.axes[0].texts]
    assert texts == ["slack 1", "taut 1", "fold -> fall"]
    assert (tmp_path / "t.png").stat().st_size > 1000


def test_callable_lengths_match_the_array():
    times = np.linspace(0.0, 1.0, 5)
    a = cs.track(MARIONET, lambda t: RHO0 + np.array([0, 0, 3 * t]), times)
    b = cs.track(MARIONET, [RHO0 + np.array([0, 0, 3 * t]) for t in times], times)
    assert a.events[0].time == b.events[0].time
    np.testing.assert_array_equal(a.positions, b.positions)


def test_start_choices():
    robot, times, lengths = cs.example_trajectory("table3-slack-fold")
    event_free = [lengths[0], lengths[0] * 1.01]
    first = cs.track(robot, event_free, start=0)
    eq = cs.solve(robot.with_lengths(lengths[0])).stable()[0]
    same = cs.track(robot, event_free, start=eq)
    np.testing.assert_array_equal(first.positions, same.positions)
    # Two stable equilibria after the fold: when the robot's own lengths cannot tell them
    # apart (they are the first lengths), start=None must refuse, name them and the option.
    fold_lengths = cs.track(robot, lengths, times).events[-1].fall.lengths
    at_fold = robot.with_lengths(fold_lengths)
    with pytest.raises(
        cs.InputError,
        match=r"2 stable equilibria .*choose one with start= \(--start on the command line\): "
        r"0: taut 1,2,3 at .*1: taut 1,2,3",
    ):
        cs.track(at_fold, [fold_lengths, fold_lengths])
    with pytest.raises(cs.InputError, match="start 5 is out of range: 2 stable"):
        cs.track(robot, [fold_lengths, fold_lengths], start=5)


def test_the_default_start_is_the_resting_place_nearest_to_the_home_pose():
    """Of two stable equilibria at the first lengths, start=None takes the one nearest to where
    the robot rests at its own lengths (Table III's unique stable pose), measured here apart
    from the code that chose it, and a clear margin separates it from the other."""
    robot = cs.example("table3")
    first = [6.0, 8.0, 8.55]
    stable = cs.solve(robot.with_lengths(first)).stable()
    assert len(stable) == 2
    (home,) = cs.solve(robot).stable()

    def distance(eq):
        turn = abs(float(np.dot(eq.quaternion, home.quaternion)))
        angle = 2 * math.acos(min(1.0, turn))
        return np.linalg.norm(eq.position - home.position) / robot.characteristic_length + angle

    expected = min(stable, key=distance)
    other = max(stable, key=distance)
    assert distance(other) - distance(expected) > 0.1
    res = cs.track(robot, [first, np.multiply(first, 1.001)])
    np.testing.assert_allclose(res.positions[0], expected.position, atol=1e-9)
    assert np.linalg.norm(res.positions[0] - other.position) > 1e-3


@pytest.mark.parametrize(
    ("lengths", "times", "message"),
    [
        ([[1.0, 2.0, 3.0]], None, "at least 2 samples"),
        ([1.0, 2.0, 3.0], None, r"lengths must have shape \(K, 3\)"),
        ([[4.9, 4.7, 5.4], [4.9, 4.7]], None, "must be numbers"),
        ([[4.9, 4.7, 5.4], [4.9, 4.7, math.nan]], None, "cable 3 at sample 1 must be finite"),
        ([[4.9, 4.7, 5.4], [4.9, 0.0, 5.4]], None, "cable 2 at sample 1 must be finite and > 0"),
        ([[4.9, 4.7, 5.4], [4.9, 4.7, 5.4]], [1.0, 1.0], "times must increase strictly"),
        (
            [[4.9, 4.7, 5.4], [4.9, 4.7, 5.4]],
            [0.0, math.inf],
            "time of sample 1 is not a finite number",
        ),
        ([[4.9, 4.7, 5.4]] * 3, [0.0, 1.0], r"shape \(2, 3\)"),
        (lambda t: [4.9, 4.7, 5.4], None, "times are required"),
        (lambda t: [4.9, 4.7], [0.0, 1.0], "must give 3 lengths"),
    ],
)
def test_bad_trajectories_raise_input_error(lengths, times, message):
    with pytest.raises(cs.InputError, match=message):
        cs.track(MARIONET, lengths, times)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"start": "first"}, "start must be an Equilibrium, an index or None"),
        ({"start": True}, "start must be"),
        ({"time_tol": -1.0}, "time_tol must be finite and >= 0"),
        ({"fall_delay": math.nan}, "fall_delay must be finite"),
        ({"progress": 3}, "progress must be"),
        ({"seed": -1}, "seed must be"),
    ],
)
def test_bad_options_raise_input_error(kwargs, message):
    with pytest.raises(cs.InputError, match=message):
        cs.track(MARIONET, [RHO0, RHO0], **kwargs)


def test_start_that_is_not_an_equilibrium_is_refused():
    eq = cs.solve(MARIONET).stable()[0]
    with pytest.raises(cs.PoseError, match="not an equilibrium"):
        cs.track(MARIONET, [RHO0 + 1.0, RHO0], start=eq)


def test_not_a_robot():
    with pytest.raises(cs.InputError, match=r"robot must be a cablestatics\.Robot"):
        cs.track("marionet3", [RHO0, RHO0])


def test_progress_callback_counts_samples():
    calls = []
    cs.track(MARIONET, [RHO0, RHO0, RHO0], progress=lambda d, t: calls.append((d, t)))
    assert calls == [(2, 3), (3, 3)]


# --- trajectory files -----------------------------------------------------------------------


def test_read_trajectory_any_column_order(tmp_path):
    path = tmp_path / "rho.csv"
    path.write_text("t,3,1,2\n0,5.4,4.9,4.7\n1.5,5.5,4.8,4.6\n")
    t, rho = cs.read_trajectory(path, MARIONET)
    assert t.tolist() == [0.0, 1.5]
    assert rho.tolist() == [[4.9, 4.7, 5.4], [4.8, 4.6, 5.5]]


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("", "the file is empty"),
        ("time,1,2,3\n0,1,1,1\n1,1,1,1\n", "first column of the header must be t"),
        ("t,1,2\n0,1,1\n1,1,1\n", "no column for cable '3'"),
        ("t,1,2,3,4\n0,1,1,1,1\n1,1,1,1,1\n", "unknown cable '4'"),
        ("t,1,2,2\n0,1,1,1\n1,1,1,1\n", "cable '2' appears twice"),
        ("t,1,2,3\n0,1,1,1\n1,1,nan,1\n", "line 3, column 2: 'nan' is not finite"),
        ("t,1,2,3\n0,1,1,1\n1,1,x,1\n", "line 3, column 2: 'x' is not a number"),
        ("t,1,2,3\n0,1,1,1\n1,1,1\n", "line 3: 3 values for 4 columns"),
        ("t,1,2,3\n0,1,1,1\n1,1,-1,1\n", "length of cable 2 at sample 1 must be finite and > 0"),
        ("t,1,2,3\n0,1,1,1\n0,1,1,1\n", r"times must increase strictly \(sample 1"),
        ("t,1,2,3\n0,1,1,1\n", "at least 2 samples"),
    ],
)
def test_bad_trajectory_files(tmp_path, text, message):
    path = tmp_path / "bad.csv"
    path.write_text(text)
    with pytest.raises(cs.InputError, match=message) as info:
        cs.read_trajectory(path, MARIONET)
    assert str(path) in str(info.value)


def test_missing_trajectory_file(tmp_path):
    with pytest.raises(cs.InputError, match="cannot read the file"):
        cs.read_trajectory(tmp_path / "absent.csv", MARIONET)


def test_unknown_example_trajectory():
    with pytest.raises(cs.InputError, match="unknown example trajectory"):
        cs.example_trajectory("nope")


# --- operation modes of the 2-cable robot ---------------------------------------------------


def test_fig4_every_stable_two_cable_equilibrium_is_in_mode_one():
    # The docs' claim: for lengths 3 to 10 the Fig. 4 robot has no stable mode II equilibrium.
    robot = cs.example("fig4")
    seen = set()
    for r1 in np.arange(3.0, 10.01, 1.0):
        for r2 in np.arange(3.0, 10.01, 1.0):
            for eq in cs.solve(robot.with_lengths([r1, r2])).stable():
                assert eq.taut == [0, 1]
                seen.add(eq.mode)
    assert seen == {"I"}


def test_fig4_slack_and_taut_again_keeps_the_mode():
    robot, times, lengths = cs.example_trajectory("fig4-slack-retaut")
    res = cs.track(robot, lengths, times)
    assert [e.kind for e in res.events] == ["slack", "taut"]
    assert res.modes[0] == res.modes[-1] == "I"
    slack_row = res.events[0].row
    assert res.taut[slack_row].tolist() == [True, False]
    # On one cable the rotation about it is free: class >=, zero margin, not an event.
    assert res.stability[slack_row] == ">=" and abs(res.margin[slack_row]) < 1e-9
    np.testing.assert_allclose(res.positions[-1], res.positions[0], atol=1e-8)


def test_an_undecided_fall_stops_tracking_and_says_why():
    # Shortening every cable of the crane lifts the platform until the lengths cannot hold it
    # at all: the branch folds and no equilibrium is left to fall into.
    res = cs.track(MARIONET, [RHO0, RHO0 - 2.0, RHO0 - 3.5], [0.0, 1.0, 2.0])
    (event,) = res.events
    assert event.kind == "fold" and not event.fall.decided
    assert event.fall.candidates == [] and event.fall.landed is None
    assert not res.completed and res.stopped.startswith("undecided: no feasible stable")
    assert res.times[-1] == event.time < 2.0
    # There is indeed no feasible equilibrium just after the fold (only pushing cables).
    assert cs.solve(MARIONET.with_lengths(event.fall.lengths)).equilibria == []
