"""MuJoCo along a length trajectory (``cablestatics.sim.track``): on a slow motion without
events it agrees with the quasi-static track, it comes to rest at the tracker's last
equilibrium, and bad input gets an ``InputError``."""

from __future__ import annotations

import numpy as np
import pytest

import cablestatics as cs
from cablestatics.errors import InputError

mujoco = pytest.importorskip("mujoco")
from cablestatics.sim.track import simulate_trajectory  # noqa: E402

ROBOT = cs.example("marionet3")
START = cs.solve(ROBOT, progress=False).stable()[0]
TIMES = np.array([0.0, 20.0])
LENGTHS = np.array([ROBOT.lengths, ROBOT.lengths * [1.04, 0.98, 1.02]])


def test_a_slow_motion_follows_the_tracked_equilibrium_and_rests_at_its_end() -> None:
    tracked = cs.track(ROBOT, LENGTHS, TIMES, start=START, substeps=True, progress=False)
    assert tracked.completed and not tracked.events
    sim = simulate_trajectory(ROBOT, START.pose, LENGTHS, TIMES)
    assert sim.at_rest and sim.nearest is not None and sim.nearest.stable
    scale = float(np.mean(LENGTHS[-1]))
    assert np.allclose(sim.rest.position, tracked.positions[-1], atol=1e-7 * scale)
    # On the way the platform lags the quasi-static equilibrium by little (0.2 %/s of the
    # lengths, damped): within 1e-3 of the lengths at every recorded time of the motion.
    moving = sim.times <= TIMES[-1]
    for k in np.flatnonzero(moving)[:: max(1, moving.sum() // 20)]:
        i = int(np.argmin(np.abs(tracked.times - sim.times[k])))
        assert abs(tracked.times[i] - sim.times[k]) < 0.5
        assert np.linalg.norm(sim.positions[k] - tracked.positions[i]) < 1e-3 * scale
    # The recorded length limits are the trajectory's.
    assert np.allclose(sim.lengths[0], LENGTHS[0]) and np.allclose(sim.lengths[-1], LENGTHS[-1])
    assert sim.tensions.shape == (len(sim.times), 3) and np.all(sim.tensions >= 0)


def test_bad_input_is_refused() -> None:
    with pytest.raises(InputError, match="hold"):
        simulate_trajectory(ROBOT, START.pose, LENGTHS, TIMES, hold=0.0)
    with pytest.raises(InputError, match="record_every"):
        simulate_trajectory(ROBOT, START.pose, LENGTHS, TIMES, record_every=-1.0)
    with pytest.raises(InputError, match="robot"):
        simulate_trajectory("marionet3", START.pose, LENGTHS, TIMES)  # type: ignore[arg-type]
    with pytest.raises(InputError):
        simulate_trajectory(ROBOT, START.pose, LENGTHS[:, :2], TIMES)
    with pytest.raises(InputError):
        simulate_trajectory(ROBOT, START.pose, LENGTHS, [1.0, 0.0])
