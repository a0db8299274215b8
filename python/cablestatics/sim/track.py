"""MuJoCo along a cable-length trajectory: the dynamic counterpart of :func:`cablestatics.track`.

:func:`cablestatics.track` follows an equilibrium quasi-statically and, where the platform has
to leave one, simulates the fall with the lengths frozen. :func:`simulate_trajectory` makes no
such assumption: it runs the MuJoCo model of :func:`cablestatics.sim.mujoco.to_mjcf` while the
cables' length limits follow the trajectory, step by step (lengths linear between samples, as
for tracking, in seconds), then holds the last lengths until the platform comes to rest, and
compares the rest pose with the equilibria there. It is an independent check of a track: same
robot and trajectory, a different model of the motion (MuJoCo's soft constraints and its own
integrator instead of continuation, bisection and the fall simulation).

Needs the optional ``mujoco`` package (``pip install 'cablestatics[mujoco]'``).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from .._shared.arrays import readonly
from ..equilibrium import ComparedRest, Equilibrium, NearestEquilibrium, nearest_equilibrium
from ..pose import Pose, as_pose
from ..robot import Robot, require_robot
from ..trajectory import trajectory_samples
from .model import (
    DEFAULT_IMPEDANCE,
    DEFAULT_TIMECONST,
    DEFAULT_TIMESTEP,
    positive,
    require_mujoco,
    to_mjcf,
)
from .mujoco import advance, run_until_rest, tendon_forces

__all__ = ["TrajectorySimulation", "simulate_trajectory"]


@dataclass(frozen=True, eq=False)
class TrajectorySimulation(ComparedRest):
    """A MuJoCo run along a length trajectory, as :func:`simulate_trajectory` returns it.

    Attributes
    ----------
    times : ndarray, shape (K,)
        Recorded simulation times (s), from the trajectory's first time.
    lengths : ndarray, shape (K, n)
        The cables' length limits at those times.
    positions : ndarray, shape (K, 3)
        G at those times.
    quaternions : ndarray, shape (K, 4)
        Orientation at those times (scalar first).
    tensions : ndarray, shape (K, n)
        MuJoCo's tendon forces at those times (N; 0 for a slack cable).
    rest : Pose
        The pose at the end, after the hold at the last lengths.
    at_rest : bool
        Whether the platform came to rest within the hold.
    match : NearestEquilibrium or None
        The equilibrium at the last lengths nearest to ``rest``, with the distances to it;
        also :attr:`nearest`, :attr:`position_error` and :attr:`angle_error`.
    """

    times: np.ndarray
    lengths: np.ndarray
    positions: np.ndarray
    quaternions: np.ndarray
    tensions: np.ndarray
    rest: Pose
    at_rest: bool
    match: NearestEquilibrium | None

    def __repr__(self) -> str:
        where = "at rest" if self.at_rest else "still moving"
        near = (
            "no equilibrium"
            if self.nearest is None
            else (
                f"nearest equilibrium taut {self.nearest.taut} ({self.nearest.stability}) at "
                f"{self.position_error:.3g}, {self.angle_error:.3g} rad"
            )
        )
        return f"TrajectorySimulation({len(self.times)} samples, {where} at {self.rest!r}; {near})"


def simulate_trajectory(
    robot: Robot,
    start: Pose | tuple[npt.ArrayLike, npt.ArrayLike],
    lengths: npt.ArrayLike | Callable[[float], npt.ArrayLike],
    times: npt.ArrayLike | None = None,
    *,
    hold: float = 600.0,
    tol: float = 1e-10,
    record_every: float = 0.05,
    damping: float | tuple[float, float] | None = None,
    timestep: float = DEFAULT_TIMESTEP,
    timeconst: float = DEFAULT_TIMECONST,
    impedance: float = DEFAULT_IMPEDANCE,
    equilibria: Sequence[Equilibrium] | None = None,
) -> TrajectorySimulation:
    """Run MuJoCo while the cable lengths follow a trajectory, then let the platform settle.

    Parameters
    ----------
    robot : Robot
        The robot (its own lengths are not used).
    start : Pose or (position, quaternion)
        Pose the platform is released from, at rest, at the first time.
    lengths, times
        The trajectory, as for :func:`cablestatics.track`; times in seconds.
    hold : float, default 600
        Longest time (s) the last lengths are held for the platform to come to rest.
    tol : float, default 1e-10
        Rest criterion of :func:`cablestatics.sim.mujoco.simulate` during the hold.
    record_every : float, default 0.05
        Recording interval (s).
    damping, timestep, timeconst, impedance
        As for :func:`cablestatics.sim.mujoco.to_mjcf`.
    equilibria : sequence of Equilibrium, optional
        The equilibria at the last lengths to compare the rest pose with; by default every
        feasible one of :func:`cablestatics.solve` there.

    Returns
    -------
    TrajectorySimulation

    Raises
    ------
    ImportError
        If MuJoCo is not installed.
    InputError
        On a bad trajectory or setting, or if the simulation diverges.

    Examples
    --------
    Not run by the doctests, which do not need MuJoCo (``tests/test_mujoco_track.py`` runs it):

    >>> import cablestatics as cs
    >>> robot = cs.example("marionet3")
    >>> eq = cs.solve(robot, progress=False).stable()[0]
    >>> sim = simulate_trajectory(robot, eq.pose, [robot.lengths, robot.lengths * 1.05],
    ...                           [0, 5])  # doctest: +SKIP
    >>> sim.at_rest, sim.nearest.stable  # doctest: +SKIP
    (True, True)
    """
    mj = require_mujoco()
    require_robot(robot)
    t, rho = trajectory_samples(robot, lengths, times)
    pose = as_pose(start)
    hold_s = positive(hold, "hold")
    rel = positive(tol, "tol")
    every = positive(record_every, "record_every")
    first = robot.with_lengths(rho[0])
    last = robot.with_lengths(rho[-1])
    xml = to_mjcf(
        first, pose, damping=damping, timestep=timestep, timeconst=timeconst, impedance=impedance
    )
    model = mj.MjModel.from_xml_string(xml)
    data = mj.MjData(model)
    body = mj.mj_name2id(model, mj.mjtObj.mjOBJ_BODY, "platform")
    n = robot.n_cables
    h = model.opt.timestep
    record_steps = max(1, round(every / h))
    rows: list[tuple[float, np.ndarray, np.ndarray, np.ndarray, np.ndarray]] = []

    def record(limits: np.ndarray) -> None:
        rows.append(
            (
                float(t[0] + data.time),
                limits.copy(),
                data.xpos[body].copy(),
                data.xquat[body].copy(),
                tendon_forces(mj, data, n),
            )
        )

    mj.mj_forward(model, data)
    record(rho[0])
    duration = float(t[-1] - t[0])
    steps = math.ceil(duration / h - 1e-9)
    for k in range(steps):
        now = t[0] + (k + 1) * h
        limits = np.array([np.interp(now, t, rho[:, i]) for i in range(n)])
        model.tendon_range[:, 1] = limits
        advance(mj, model, data, 1, t[0])
        if (k + 1) % record_steps == 0:
            record(limits)
    # Hold the last lengths until nothing moves, as cablestatics.sim.mujoco.simulate does.
    model.tendon_range[:, 1] = rho[-1]
    length = float(np.mean(rho[-1]))
    at_rest = run_until_rest(
        mj,
        model,
        data,
        body,
        length,
        robot.characteristic_length,
        rel,
        data.time + hold_s,
        after_window=lambda: record(rho[-1]),
    )
    position, quaternion = data.xpos[body].copy(), data.xquat[body].copy()
    if equilibria is None:
        from ..solve import solve

        equilibria = solve(last, progress=False).equilibria
    rest = Pose(position, quaternion)
    match = nearest_equilibrium(last, equilibria, rest)
    columns = list(zip(*rows, strict=True))
    return TrajectorySimulation(
        times=readonly(np.array(columns[0])),
        lengths=readonly(np.array(columns[1])),
        positions=readonly(np.array(columns[2])),
        quaternions=readonly(np.array(columns[3])),
        tensions=readonly(np.array(columns[4])),
        rest=rest,
        at_rest=at_rest,
        match=match,
    )
