"""A damped simulation in MuJoCo that checks where the platform comes to rest.

:func:`simulate` lets the platform of the model of :mod:`cablestatics.sim.model` settle under
gravity and viscous damping from a pose, and compares the pose where it comes to rest with the
equilibria :func:`cablestatics.solve` predicts; :func:`perturb` gives the start poses. The
statics do not depend on the platform's inertia; the motion does (see :func:`platform_box`).
Simulating needs the optional ``mujoco`` package (``pip install 'cablestatics[mujoco]'``),
imported on first use. The model's functions are exported here too.

Examples
--------
>>> import cablestatics as cs
>>> from cablestatics.sim.mujoco import to_mjcf
>>> robot = cs.example("table3")
>>> pose = cs.Pose([2.931333, 4.076890, 6.045191], [1, -3.355398, 0.542536, 1.711023])
>>> xml = to_mjcf(robot, pose)
>>> xml.count("<spatial "), 'range="0 7.5"' in xml
(3, True)
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from .._shared.arrays import jsonable
from ..equilibrium import (
    ComparedRest,
    Equilibrium,
    NearestEquilibrium,
    nearest_equilibrium,
    pose_distance,
    rotation_angle,
)
from ..errors import InputError
from ..pose import Pose, as_pose, quaternion_product
from ..robot import STANDARD_GRAVITY, Robot
from .model import (
    DEFAULT_IMPEDANCE,
    DEFAULT_TIMECONST,
    DEFAULT_TIMESTEP,
    attach_from_g,
    default_damping,
    model_robot,
    platform_box,
    positive,
    require_mujoco,
    to_mjcf,
)

__all__ = [
    "DEFAULT_IMPEDANCE",
    "DEFAULT_TIMECONST",
    "DEFAULT_TIMESTEP",
    "STANDARD_GRAVITY",
    "SimulationResult",
    "default_damping",
    "perturb",
    "platform_box",
    "pose_distance",
    "simulate",
    "to_mjcf",
]


def _random_rotation(rng: np.random.Generator, angle: float) -> np.ndarray:
    axis = rng.normal(size=3)
    axis /= np.linalg.norm(axis)
    return np.concatenate([[math.cos(angle / 2)], math.sin(angle / 2) * axis])


def perturb(
    robot: Robot,
    pose: Pose | tuple[npt.ArrayLike, npt.ArrayLike],
    displacement: float,
    rotation: float,
    seed: int | np.random.Generator = 0,
) -> Pose:
    """``pose`` moved by a random displacement and turned by a random rotation, then pulled
    back so that no cable is longer than its length.

    G moves by ``displacement`` in a uniformly random direction and the platform turns by
    ``rotation`` radians about a uniformly random axis through G (in the base frame). A
    perturbation of a pose with taut cables usually stretches some of them; a few Gauss-Newton
    steps of least norm then shorten every stretched cable back to its length (a start that
    MuJoCo's limits would otherwise throw back violently). The result is at most about
    ``displacement + rotation * size`` from ``pose``.

    Parameters
    ----------
    robot : Robot
        A robot with cable lengths.
    pose : Pose or (position, quaternion)
    displacement : float
        Distance G moves, >= 0.
    rotation : float
        Rotation angle (radians), >= 0.
    seed : int or numpy Generator, default 0

    Examples
    --------
    >>> import cablestatics as cs
    >>> robot = cs.example("table3")
    >>> eq = cs.solve(robot, progress=False).stable()[0]
    >>> start = perturb(robot, eq.pose, 1e-3, 1e-3, seed=1)
    >>> bool(cs.check(robot, start).stretched == [])
    True
    >>> 0 < pose_distance(eq, start)[0] < 2e-3
    True
    """
    model = model_robot(robot)
    the_pose = as_pose(pose)
    for value, name in ((displacement, "displacement"), (rotation, "rotation")):
        if not (float(value) >= 0 and math.isfinite(float(value))):
            raise InputError(f"{name} must be finite and >= 0, got {value!r}")
    rng = seed if isinstance(seed, np.random.Generator) else np.random.default_rng(seed)
    direction = rng.normal(size=3)
    position = np.array(the_pose.position) + displacement * direction / np.linalg.norm(direction)
    quaternion = quaternion_product(
        _random_rotation(rng, float(rotation)), np.array(the_pose.quaternion)
    )
    return _unstretch(model, Pose(position, quaternion))


def _unstretch(robot: Robot, pose: Pose, max_steps: int = 50) -> Pose:
    """Least-norm Gauss-Newton steps that bring every stretched cable back to its length."""
    lengths = np.asarray(robot.lengths)
    anchors = robot.anchors
    attach = attach_from_g(robot)
    position = np.array(pose.position)
    quaternion = np.array(pose.quaternion)
    held = np.zeros(robot.n_cables, dtype=bool)
    for _ in range(max_steps):
        rot = Pose(position, quaternion).rotation_matrix
        arms = attach @ rot.T
        cables = position + arms - anchors
        distances = np.linalg.norm(cables, axis=1)
        if (distances <= lengths).all():
            return Pose(position, quaternion)
        # Aim a hair inside the limit, so that round-off leaves no cable stretched.
        excess = distances - lengths * (1.0 - 1e-10)
        worst = float(excess.max())
        # Cables near their length join the stretched ones (and stay): shortening only the
        # stretched ones could stretch a neighbour, and the steps would cycle.
        held |= excess > -2.0 * worst
        units = cables[held] / distances[held, None]
        jac = np.hstack([units, np.cross(arms[held], units)])
        step = -np.linalg.pinv(jac) @ excess[held]
        position = position + step[:3]
        angle = float(np.linalg.norm(step[3:]))
        if angle > 0:
            turn = np.concatenate([[math.cos(angle / 2)], math.sin(angle / 2) * step[3:] / angle])
            quaternion = quaternion_product(turn, quaternion)
    raise InputError("could not bring the perturbed pose inside the cable lengths")


@dataclass(frozen=True, eq=False, repr=False)
class SimulationResult(ComparedRest):
    """Where the platform came to rest in a MuJoCo simulation, as :func:`simulate` returns it.

    Attributes
    ----------
    robot_name : str
        Name of the robot.
    cable_names : tuple of str
        Cable names.
    start : Pose
        The pose the platform was released from, at rest.
    rest : Pose
        The pose at the end of the simulation.
    time : float
        Simulated time (s) until the platform came to rest, or ``max_time``.
    at_rest : bool
        Whether the platform came to rest before ``max_time``.
    tensions : ndarray, shape (n,)
        MuJoCo's forces in the tendons at the end (N); 0 for a slack cable.
    stretch : ndarray, shape (n,)
        Tendon length minus cable length at the end: slightly positive for a taut cable (the
        limits are soft), negative for a slack one.
    match : NearestEquilibrium or None
        The compared equilibrium nearest to :attr:`rest`, with the distances to it; None if
        none was predicted. Its parts are also :attr:`nearest`, :attr:`nearest_index`,
        :attr:`position_error` and :attr:`angle_error`.
    """

    robot_name: str
    cable_names: tuple[str, ...]
    start: Pose
    rest: Pose
    time: float
    at_rest: bool
    tensions: np.ndarray
    stretch: np.ndarray
    match: NearestEquilibrium | None

    @property
    def taut(self) -> list[int]:
        """Cables that carry a force at the end (0-based indices)."""
        return [int(i) for i in np.flatnonzero(self.tensions > 0)]

    def to_dict(self) -> dict[str, Any]:
        """The result as plain Python data (the JSON of ``cablestatics simulate --json``).

        ``nearest`` is None or ``{"index", "stability", "feasible", "stable", "taut",
        "position", "quaternion", "tensions"}``. Non-finite numbers become None.
        """
        return {
            "robot": self.robot_name,
            "start": self.start.to_dict(),
            "rest": self.rest.to_dict(),
            "time": self.time,
            "at_rest": self.at_rest,
            "taut": self.taut,
            "tensions": jsonable(self.tensions),
            "stretch": jsonable(self.stretch),
            "nearest": None if self.match is None else self.match.to_dict(),
            "position_error": jsonable(self.position_error),
            "angle_error": jsonable(self.angle_error),
        }

    def __repr__(self) -> str:
        where = "at rest" if self.at_rest else "still moving"
        near = "no equilibrium predicted"
        if self.nearest is not None:
            near = (
                f"nearest equilibrium {self.nearest_index} ({self.nearest.stability}, "
                f"{'stable' if self.nearest.stable else 'not stable'}) at "
                f"{self.position_error:.3g}, {self.angle_error:.3g} rad"
            )
        return f"SimulationResult({where} after {self.time:.4g} s at {self.rest!r}; {near})"


def advance(mj: Any, model: Any, data: Any, count: int, t0: float = 0.0) -> None:
    """``count`` steps of the simulation; an ``InputError`` if it diverges (``t0``: the time
    the simulation's clock starts at, for the message)."""
    mj.mj_step(model, data, nstep=count)
    bad = data.warning[mj.mjtWarning.mjWARN_BADQACC].number > 0
    if bad or not np.all(np.isfinite(data.qpos)):
        raise InputError(
            f"the simulation diverged at t = {t0 + data.time:.3g} s: use a smaller timestep"
        )


def run_until_rest(
    mj: Any,
    model: Any,
    data: Any,
    body: int,
    length: float,
    size: float,
    tol: float,
    stop: float,
    after_window: Callable[[], None] | None = None,
) -> bool:
    """Step in windows of ``sqrt(length / g)`` until, over one window, G moves less than
    ``tol * length`` and the platform turns less than ``tol * length / size``, or until the
    simulation's time reaches ``stop``; whether it came to rest. ``after_window`` is called
    after every window."""
    h = model.opt.timestep
    steps = max(1, round(math.sqrt(length / STANDARD_GRAVITY) / h))
    position, quaternion = data.xpos[body].copy(), data.xquat[body].copy()
    while data.time < stop:
        advance(mj, model, data, min(steps, max(1, math.ceil((stop - data.time) / h - 1e-9))))
        if after_window is not None:
            after_window()
        new_position, new_quaternion = data.xpos[body].copy(), data.xquat[body].copy()
        moved = float(np.linalg.norm(new_position - position))
        turned = rotation_angle(quaternion, new_quaternion)
        position, quaternion = new_position, new_quaternion
        if moved + size * turned <= tol * length:
            return True
    return False


def tendon_forces(mj: Any, data: Any, n: int) -> np.ndarray:
    forces = np.zeros(n)
    limit = mj.mjtConstraint.mjCNSTR_LIMIT_TENDON
    for row in range(data.nefc):
        if data.efc_type[row] == limit:
            forces[data.efc_id[row]] += data.efc_force[row]
    return forces


def simulate(
    robot: Robot,
    pose: Pose | tuple[npt.ArrayLike, npt.ArrayLike],
    *,
    damping: float | tuple[float, float] | None = None,
    max_time: float = 600.0,
    tol: float = 1e-10,
    timestep: float = DEFAULT_TIMESTEP,
    timeconst: float = DEFAULT_TIMECONST,
    impedance: float = DEFAULT_IMPEDANCE,
    equilibria: Sequence[Equilibrium] | None = None,
) -> SimulationResult:
    """Release the platform at rest from ``pose`` in MuJoCo and let it settle.

    The model is :func:`to_mjcf` at ``pose``. The simulation runs in windows of
    ``sqrt(l / g)`` seconds (``l`` the mean cable length) and stops when, over one window, G
    moves less than ``tol * l`` and the platform turns less than ``tol * l / s`` radians
    (``s`` the robot's characteristic length), or at ``max_time``. The rest pose is compared
    with the predicted equilibria.

    Parameters
    ----------
    robot : Robot
        A robot with cable lengths.
    pose : Pose or (position, quaternion)
        Start pose; a cable longer than its length there is pulled in by the limit at once.
    damping : float or (float, float), optional
        Linear and angular viscous damping; by default :func:`default_damping`.
    max_time : float, default 600
        Longest simulated time (s).
    tol : float, default 1e-10
        Relative motion per window below which the platform is at rest.
    timestep, timeconst, impedance : float
        Integration step and softness of the cable limits, as in :func:`to_mjcf`.
    equilibria : sequence of Equilibrium, optional
        The predicted equilibria to compare with; by default the feasible ones of
        ``cablestatics.solve(robot)``.

    Returns
    -------
    SimulationResult

    Raises
    ------
    ImportError
        If MuJoCo is not installed.
    InputError
        On an invalid setting, or if the simulation diverges (a too large time step).
    RobotError
        If the robot has no cable lengths.

    Examples
    --------
    Not run by the doctests, which do not need MuJoCo (``tests/test_mujoco.py`` runs it):

    >>> import cablestatics as cs
    >>> robot = cs.example("table3")
    >>> eq = cs.solve(robot, progress=False)[1]  # an unstable equilibrium
    >>> res = simulate(robot, perturb(robot, eq.pose, 1e-3, 1e-3))  # doctest: +SKIP
    >>> res.at_rest, res.nearest_index, res.nearest.stable  # doctest: +SKIP
    (True, 0, True)
    >>> res.position_error < 1e-7, res.angle_error < 1e-7  # doctest: +SKIP
    (True, True)
    """
    mj = require_mujoco()
    model = model_robot(robot)
    start = as_pose(pose)
    stop = positive(max_time, "max_time")
    rel = positive(tol, "tol")
    xml = to_mjcf(
        model, start, damping=damping, timestep=timestep, timeconst=timeconst, impedance=impedance
    )
    if equilibria is None:
        from ..solve import solve

        equilibria = solve(model, progress=False).equilibria
    mjmodel = mj.MjModel.from_xml_string(xml)
    data = mj.MjData(mjmodel)
    body = mj.mj_name2id(mjmodel, mj.mjtObj.mjOBJ_BODY, "platform")
    lengths = np.asarray(model.lengths)
    length = float(np.mean(lengths))
    size = model.characteristic_length
    mj.mj_forward(mjmodel, data)
    at_rest = run_until_rest(mj, mjmodel, data, body, length, size, rel, stop)
    position, quaternion = data.xpos[body].copy(), data.xquat[body].copy()
    mj.mj_forward(mjmodel, data)
    rest = Pose(position, quaternion)
    match = nearest_equilibrium(model, equilibria, rest)
    return SimulationResult(
        robot_name=model.name,
        cable_names=tuple(model.names),
        start=start,
        rest=rest,
        time=float(data.time),
        at_rest=at_rest,
        tensions=np.asarray(tendon_forces(mj, data, model.n_cables)),
        stretch=np.asarray(data.ten_length) - lengths,
        match=match,
    )
