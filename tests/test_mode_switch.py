"""A 2-cable robot changes operation mode by leaving an unstable configuration (IV-A, IV-E).

The paper's Table I lists, for the Fig. 4 robot, mode II configurations (G7 and G9) whose planar
reduced Hessian is positive definite: a planar model calls them stable. In space they are not:
the platform tilts over the axis B1B2 (G7) or unfolds its crossed cables (G9), and the paper
says it moves away changing its operation mode. The fall simulation, started from each of them
with a small random push, must come to rest at the stable mode I equilibrium of Table I, row 1.

The length change that brings the platform there (``fig4-mode-switch``): it hangs from cable 1
alone, turned so that it faces mode II (a member of the family of rotations about cable 1,
where it can rest at any angle), and cable 2 is taken in from 14 to 6.5 in 10 s. Cable 2
tightens on the far side of the free rotation, and the mode II equilibrium of both cables is
unstable from that instant; a planar model would follow it to G7. The tracker must report the
instability where cable 2 tightens and the fall into mode I; MuJoCo, running the same
trajectory with none of the tracker's assumptions, must turn the platform over after cable 2
tightens and bring it to rest at G1, and, started exactly in the plane, must follow mode II
towards G7 first.
"""

from __future__ import annotations

import numpy as np
import pytest

import cablestatics as cs
from cablestatics.sim.mujoco import perturb
from cablestatics.track import resting_places

ROBOT = cs.example("fig4")
RESULT = cs.solve(ROBOT, all=True, progress=False)
PLANAR_ONLY = [
    eq
    for eq in RESULT.equilibria
    if len(eq.taut) == 2 and eq.feasible and eq.planar_stability == ">" and not eq.stable
]
STABLE = RESULT.stable()


def test_the_planar_model_is_fooled_only_in_mode_two() -> None:
    # Two such configurations, both in mode II (G7 and G9), and one stable one, in mode I (G1).
    assert [eq.mode for eq in PLANAR_ONLY] == ["II", "II"]
    assert [eq.mode for eq in STABLE] == ["I"]
    assert all(eq.stability == "<>" for eq in PLANAR_ONLY)


@pytest.mark.parametrize("index", range(2))
@pytest.mark.parametrize("seed", range(3))
def test_released_from_a_planar_stable_mode_two_configuration_it_lands_in_mode_one(
    index: int, seed: int
) -> None:
    eq = PLANAR_ONLY[index]
    start = perturb(ROBOT, (eq.position, eq.quaternion), 1e-3 * 6.5, 1e-3, seed)
    out = cs.settle(ROBOT, start, nearest=True)
    assert out.at_rest
    assert out.nearest is not None and out.nearest.mode == "I"
    landed = out.nearest
    assert np.allclose(landed.position, STABLE[0].position, atol=1e-6)
    # It moved away: from the mode II pose to the mode I one, about 0.5 apart.
    assert np.linalg.norm(landed.position - eq.position) > 0.3


#: Table I, row 1 (G1) and row 7 (G7): G's x and z.
G1 = np.array([2.8195, 0.0, 6.2996])
G7 = np.array([2.5883, 0.0, 5.8251])


def _mode_one(quaternion: np.ndarray) -> np.ndarray:
    """Whether the platform's y axis points along the base's (mode I), per quaternion row."""
    w, x, y, z = np.atleast_2d(quaternion).T
    return w * w - x * x + y * y - z * z > 0


def _switch_trajectory() -> tuple[cs.Robot, np.ndarray, np.ndarray, list[cs.Equilibrium]]:
    robot, times, lengths = cs.example_trajectory("fig4-mode-switch")
    places = resting_places(cs.solve(robot.with_lengths(lengths[0]), progress=False))
    return robot, times, lengths, places


def test_the_start_hangs_from_cable_one_facing_either_mode() -> None:
    _, _, _, places = _switch_trajectory()
    assert [(e.taut, e.mode, e.stability) for e in places] == [([0], "I", ">="), ([0], "II", ">=")]
    assert [bool(_mode_one(e.quaternion)[0]) for e in places] == [True, False]


@pytest.mark.parametrize("fall_delay", [1.0, 2.0, 4.0])
def test_taking_cable_two_in_turns_the_platform_over_into_mode_one(fall_delay: float) -> None:
    robot, times, lengths, places = _switch_trajectory()
    res = cs.track(robot, lengths, times, start=places[1], fall_delay=fall_delay, progress=False)
    assert [e.kind for e in res.events] == ["taut", "stability_lost"]
    taut, lost = res.events
    assert taut.cables == [1] and lost.time == taut.time
    # Where cable 2 tightens the platform is in mode II and already unstable.
    assert res.modes[taut.row] == "II" and res.stability[taut.row] == "<>"
    assert lost.fall is not None and lost.fall.landed is not None
    assert lost.fall.landed.mode == "I" and lost.fall.landed.stable
    assert res.completed and res.modes[-1] == "I" and res.stability[-1] == ">"
    assert np.allclose(res.positions[-1], G1, atol=1e-4)
    end = cs.solve(robot.with_lengths(lengths[-1]), progress=False).stable()
    assert len(end) == 1 and np.allclose(res.positions[-1], end[0].position, atol=1e-7)


def test_started_in_mode_one_it_stays_in_mode_one() -> None:
    robot, times, lengths, places = _switch_trajectory()
    res = cs.track(robot, lengths, times, start=places[0], progress=False)
    assert [e.kind for e in res.events] == ["taut"]
    assert set(res.modes) == {"I"} and res.stability[-1] == ">"
    assert np.allclose(res.positions[-1], G1, atol=1e-4)


@pytest.mark.parametrize("seed", range(3))
@pytest.mark.parametrize("shake", [1e-3, 1e-6])
def test_mujoco_along_the_same_trajectory_turns_it_over_after_cable_two_tightens(
    seed: int, shake: float
) -> None:
    pytest.importorskip("mujoco")
    from cablestatics.sim.track import simulate_trajectory

    robot, times, lengths, places = _switch_trajectory()
    tracked = cs.track(robot, lengths, times, start=places[1], fall_delay=2.0, progress=False)
    t_taut = tracked.events[0].time
    start = perturb(robot.with_lengths(lengths[0]), places[1].pose, shake * 6.5, shake, seed)
    sim = simulate_trajectory(robot, start, lengths, times)
    mode_one = _mode_one(sim.quaternions)
    assert not mode_one[0] and mode_one[-1]
    # It turns over after cable 2 has tightened (its tension is what turns it), not before.
    flip = sim.times[np.argmax(mode_one)]
    assert flip > t_taut
    assert np.all(sim.tensions[sim.times < t_taut - 0.1, 1] == 0.0)
    assert sim.at_rest and sim.nearest is not None and sim.nearest.stable
    assert sim.nearest.mode == "I" and sim.position_error < 1e-6 * 6.5
    assert np.allclose(sim.rest.position, tracked.positions[-1], atol=1e-6 * 6.5)


def test_mujoco_started_in_the_plane_follows_mode_two_towards_g7_first() -> None:
    # What a planar model predicts: without a push out of the plane, the platform stays in
    # mode II while cable 2 is taken in, near G7 at the end of the trajectory; only rounding
    # errors, growing on the unstable equilibrium, turn it over later, into G1.
    pytest.importorskip("mujoco")
    from cablestatics.sim.track import simulate_trajectory

    robot, times, lengths, places = _switch_trajectory()
    sim = simulate_trajectory(robot, places[1].pose, lengths, times)
    during = sim.times <= times[-1]
    assert not _mode_one(sim.quaternions[during]).any()
    assert np.abs(sim.positions[during, 1]).max() < 1e-3
    # Still swinging (damped) about G7: of every equilibrium there, G7 is the nearest.
    end = sim.positions[during][-1]
    every = cs.solve(robot.with_lengths(lengths[-1]), all=True, progress=False).equilibria
    nearest = min(every, key=lambda e: float(np.linalg.norm(e.position - end)))
    assert np.allclose(nearest.position, G7, atol=1e-4) and nearest.mode == "II"
    assert np.linalg.norm(end - G7) < 0.1
    assert sim.nearest is not None and sim.nearest.mode == "I"
    assert np.allclose(sim.rest.position, G1, atol=1e-4)


def test_with_the_default_fall_delay_the_track_ends_at_g1_or_says_it_cannot_decide() -> None:
    # Lengths frozen a thousandth of the duration after cable 2 tightens leave almost no
    # tension to turn the platform: the fall may not come to rest in its time limit. Then the
    # track must stop and say so; it must never go on from a guessed equilibrium.
    robot, times, lengths, places = _switch_trajectory()
    res = cs.track(robot, lengths, times, start=places[1], progress=False)
    assert res.events[:2] and [e.kind for e in res.events[:2]] == ["taut", "stability_lost"]
    fall = res.events[1].fall
    assert fall is not None
    if res.completed:
        assert res.modes[-1] == "I" and np.allclose(res.positions[-1], G1, atol=1e-4)
    else:
        assert not fall.decided and "undecided" in fall.note and res.stopped == fall.note
        assert res.times[-1] == res.events[1].time


def test_the_docs_figure_script_runs(tmp_path) -> None:
    pytest.importorskip("mujoco")
    import subprocess
    import sys
    from pathlib import Path

    script = Path(__file__).resolve().parents[1] / "examples" / "mode_switch.py"
    out = tmp_path / "mode_switch.png"
    subprocess.run([sys.executable, str(script), str(out)], check=True, timeout=300)
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
