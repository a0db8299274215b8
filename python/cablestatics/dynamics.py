"""Fall simulation: where a released platform comes to rest.

When an equilibrium loses stability the platform falls; :func:`settle` integrates its damped
motion as a rigid body hanging from massless unilateral cables until it comes to rest, and
tells which stable equilibrium of :func:`cablestatics.solve` it came to.

The model (the native ``cablestatics_core::dynamics`` module documents it in full):

- the platform's mass is ``weight / STANDARD_GRAVITY`` and its inertia that of the box of
  :func:`cablestatics.sim.mujoco.platform_box`, with the damping of
  :func:`cablestatics.sim.mujoco.default_damping`: the same body as the MuJoCo export, so that the
  two simulations can be compared. The statics do not depend on the inertia; the equilibrium a
  falling platform lands in can;
- each cable is a very stiff spring that only pulls: a cable holding the whole weight stretches
  by ``strain`` (default ``1e-7``) of its length. Its force is implicit in a linearly implicit
  Euler step that solves for the set of pulling cables exactly, so the step is stable whatever
  the stiffness and a cable never pushes. The rest pose is an equilibrium up to that small
  stretch, which a Newton polish on the taut cables removes (:attr:`SettleResult.polished`);
- the orientation is a unit quaternion advanced by the exponential map; the simulation is
  deterministic.

A start at an exact equilibrium stays there, stable or not: to see an unstable equilibrium
fall, perturb it first (for example with :func:`cablestatics.sim.mujoco.perturb`).

Examples
--------
>>> import cablestatics as cs
>>> from cablestatics.sim.mujoco import perturb
>>> robot = cs.example("table3")
>>> unstable = cs.solve(robot, progress=False)[1]
>>> start = perturb(robot, unstable.pose, 1e-3, 1e-3)
>>> res = cs.settle(robot, start, nearest=True)
>>> res.at_rest, res.taut, res.nearest.stable, bool(res.position_error < 1e-9)
(True, [0, 1, 2], True, True)
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt

from . import _core
from ._shared.arrays import jsonable
from .equilibrium import ComparedRest, Equilibrium, NearestEquilibrium, nearest_equilibrium
from .errors import InputError
from .pose import Pose, as_pose, canonical_quaternion
from .robot import STANDARD_GRAVITY, Robot, robot_with_lengths
from .statics import CheckResult

if TYPE_CHECKING:
    from ._core import SettleTrajectoryDict

__all__ = ["STANDARD_GRAVITY", "SettleResult", "Trajectory", "settle"]


@dataclass(frozen=True, eq=False)
class Trajectory:
    """States recorded along the motion (every ``record_every`` steps, the first and last).

    Attributes
    ----------
    time : ndarray, shape (k,)
        Simulated times (s).
    position : ndarray, shape (k, 3)
        Positions of G (base frame).
    quaternion : ndarray, shape (k, 4)
        Orientations (unit quaternions ``w, x, y, z``).
    velocity : ndarray, shape (k, 3)
        Velocities of G (base frame).
    angular_velocity : ndarray, shape (k, 3)
        Angular velocities (base frame, rad/s).
    """

    time: np.ndarray
    position: np.ndarray
    quaternion: np.ndarray
    velocity: np.ndarray
    angular_velocity: np.ndarray

    def __len__(self) -> int:
        return len(self.time)


@dataclass(frozen=True, eq=False, repr=False)
class SettleResult(ComparedRest):
    """Where the platform came to rest, as :func:`settle` returns it.

    Attributes
    ----------
    robot_name : str
        Name of the robot.
    cable_names : tuple of str
        Cable names.
    start : Pose
        The pose the motion started from (moved inside the cable lengths if a cable was
        longer than its length).
    pose : Pose
        The pose at the end of the simulation.
    polished : Pose or None
        :attr:`pose` refined by Newton's method as an equilibrium with the cables :attr:`taut`,
        None if that did not converge.
    polish_residual : float
        Relative residual of the statics at :attr:`polished` (nan without a polish).
    taut : list of int
        Cables at their length at the end (0-based), within ``taut_tol``.
    tensions : ndarray, shape (n,)
        Cable tensions at the end (N); 0 for slack cables.
    stop : str
        Why the simulation stopped: ``"at_rest"``, ``"max_time"`` or ``"diverged"``.
    time : float
        Simulated time (s).
    steps : int
        Number of time steps.
    timestep : float
        Time step (s).
    max_stretch : float
        Largest ``|B_i - A_i| - rho_i`` over the motion (negative if no cable was taut).
    max_relative_stretch : float
        The same relative to the cable length.
    final_relative_stretch : float
        Largest relative stretch at the end: the taut cables' static stretch.
    velocity, angular_velocity : ndarray, shape (3,)
        Velocities at the end (base frame).
    trajectory : Trajectory or None
        The recorded states, if ``record_every`` was given.
    match : NearestEquilibrium or None
        The compared equilibrium nearest to :attr:`rest`, with the distances to it; None if
        not asked for or none to compare with. Its parts are also :attr:`nearest`,
        :attr:`nearest_index`, :attr:`position_error` and :attr:`angle_error`.
    """

    robot_name: str
    cable_names: tuple[str, ...]
    start: Pose
    pose: Pose
    polished: Pose | None
    polish_residual: float
    taut: list[int]
    tensions: np.ndarray
    stop: str
    time: float
    steps: int
    timestep: float
    max_stretch: float
    max_relative_stretch: float
    final_relative_stretch: float
    velocity: np.ndarray
    angular_velocity: np.ndarray
    trajectory: Trajectory | None
    match: NearestEquilibrium | None

    @property
    def at_rest(self) -> bool:
        """Whether the platform came to rest."""
        return self.stop == "at_rest"

    @property
    def rest(self) -> Pose:
        """The polished rest pose, or the final pose where the polish did not converge."""
        return self.pose if self.polished is None else self.polished

    def to_dict(self) -> dict[str, Any]:
        """The result as plain Python data (no trajectory; ``nearest`` as its index, taut set,
        pose and stability). Non-finite numbers become None."""
        return {
            "robot": self.robot_name,
            "start": self.start.to_dict(),
            "pose": self.pose.to_dict(),
            "polished": None if self.polished is None else self.polished.to_dict(),
            "polish_residual": jsonable(self.polish_residual),
            "taut": list(self.taut),
            "tensions": jsonable(self.tensions),
            "stop": self.stop,
            "time": self.time,
            "steps": self.steps,
            "timestep": self.timestep,
            "max_stretch": jsonable(self.max_stretch),
            "max_relative_stretch": jsonable(self.max_relative_stretch),
            "final_relative_stretch": jsonable(self.final_relative_stretch),
            "nearest": None if self.match is None else self.match.to_dict(),
            "position_error": jsonable(self.position_error),
            "angle_error": jsonable(self.angle_error),
        }

    def __repr__(self) -> str:
        where = {"at_rest": "at rest", "max_time": "still moving"}.get(self.stop, self.stop)
        near = ""
        if self.nearest is not None:
            near = (
                f"; nearest equilibrium {self.nearest_index} ({self.nearest.stability}) at "
                f"{self.position_error:.3g}, {self.angle_error:.3g} rad"
            )
        return (
            f"SettleResult({where} after {self.time:.4g} s, taut {self.taut}, "
            f"at {self.rest!r}{near})"
        )


def _number(value: Any, name: str, *, minimum: float = 0.0, strict: bool = True) -> float:
    """A finite float > minimum (>= if not strict), or an InputError naming ``name``."""
    if isinstance(value, bool):
        raise InputError(f"{name} must be a number, got {value!r}")
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise InputError(f"{name} must be a number, got {value!r}") from None
    ok = number > minimum if strict else number >= minimum
    if not (math.isfinite(number) and ok):
        relation = ">" if strict else ">="
        raise InputError(f"{name} must be finite and {relation} {minimum:g}, got {value!r}")
    return number


def _optional(value: Any, name: str, **kw: Any) -> float | None:
    return None if value is None else _number(value, name, **kw)


def _vector(value: Any, name: str) -> np.ndarray | None:
    if value is None:
        return None
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise InputError(f"{name} must be 3 numbers, got {value!r}") from None
    if arr.shape != (3,):
        raise InputError(f"{name} must have shape (3,), got {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise InputError(f"{name} must be finite, got {arr.tolist()}")
    return np.ascontiguousarray(arr)


def _damping(value: Any) -> tuple[float, float] | None:
    if value is None:
        return None
    if isinstance(value, tuple | list):
        if len(value) != 2:
            raise InputError(f"damping must be one number or (linear, angular), got {value!r}")
        pair = (
            _number(value[0], "linear damping", strict=False),
            _number(value[1], "angular damping", strict=False),
        )
        return pair
    number = _number(value, "damping", strict=False)
    return number, number


def _record_every(value: Any) -> int | None:
    if value is None:
        return None
    if isinstance(value, bool) or not isinstance(value, int | np.integer) or value < 1:
        raise InputError(f"record_every must be an integer >= 1, got {value!r}")
    return int(value)


def _start_pose(start: Any) -> Pose:
    if isinstance(start, CheckResult):
        return start.pose
    return as_pose(start)


def _compare(robot: Robot, nearest: bool | Sequence[Equilibrium]) -> Sequence[Equilibrium] | None:
    if nearest is False or nearest is None:
        return None
    if nearest is True:
        from .solve import solve

        return solve(robot, progress=False).stable()
    if isinstance(nearest, Equilibrium):
        raise InputError("nearest must be True, False or a sequence of equilibria")
    equilibria = list(nearest)
    if not all(isinstance(e, Equilibrium) for e in equilibria):
        raise InputError("nearest must be True, False or a sequence of equilibria")
    return equilibria


def _trajectory(raw: SettleTrajectoryDict) -> Trajectory:
    return Trajectory(
        time=np.asarray(raw["time"]),
        position=np.asarray(raw["position"]),
        quaternion=np.asarray(raw["quaternion"]),
        velocity=np.asarray(raw["velocity"]),
        angular_velocity=np.asarray(raw["angular_velocity"]),
    )


def settle(
    robot: Robot,
    start: Pose | CheckResult | tuple[npt.ArrayLike, npt.ArrayLike],
    lengths: npt.ArrayLike | None = None,
    *,
    velocity: npt.ArrayLike | None = None,
    angular_velocity: npt.ArrayLike | None = None,
    damping: float | tuple[float, float] | None = None,
    strain: float | None = None,
    axial_stiffness: float | None = None,
    inertia: npt.ArrayLike | None = None,
    gravity_acceleration: float = STANDARD_GRAVITY,
    timestep: float | None = None,
    max_time: float | None = None,
    rest_tol: float = 1e-9,
    rest_window: float | None = None,
    taut_tol: float = 1e-6,
    record_every: int | None = None,
    nearest: bool | Sequence[Equilibrium] = False,
) -> SettleResult:
    """Release the platform from ``start`` and let it fall and settle under gravity.

    Durations default to multiples of ``t0 = sqrt(l / g)``, ``l`` the mean cable length.

    Parameters
    ----------
    robot : Robot
        The robot.
    start : Pose, (position, quaternion), Equilibrium or CheckResult
        Start pose. A cable longer than its length there is first brought back to its length
        by the smallest steps (one small quadratic program each).
    lengths : array_like, shape (n,), optional
        Cable lengths; by default the robot's.
    velocity, angular_velocity : array_like, shape (3,), optional
        Initial velocity of G (m/s) and angular velocity (rad/s), base frame; default zero.
    damping : float or (float, float), optional
        Linear (N s/m) and angular (N m s/rad) viscous damping, >= 0; one number for both. By
        default :func:`cablestatics.sim.mujoco.default_damping`.
    strain : float, optional
        Cable stiffness as the relative stretch of a cable holding the whole weight (default
        ``1e-7``).
    axial_stiffness : float, optional
        Cable stiffness ``EA`` (N) instead of ``strain``.
    inertia : array_like, shape (3,), optional
        Principal moments of inertia about the platform axes through G (kg m^2); by default
        those of :func:`cablestatics.sim.mujoco.platform_box`.
    gravity_acceleration : float, default STANDARD_GRAVITY
        Acceleration of gravity (m/s^2); the mass is ``weight / gravity_acceleration``.
    timestep : float, optional
        Time step (s); by default ``t0 / 500``.
    max_time : float, optional
        Longest simulated time (s); by default ``1000 t0``.
    rest_tol : float, default 1e-9
        At rest when, over ``rest_window``, the speeds (G's and the rotation's times the
        robot's length scale) stay below ``rest_tol * sqrt(g l)`` and the accelerations below
        ``rest_tol * g``.
    rest_window : float, optional
        Duration of that window (s); by default ``t0``.
    taut_tol : float, default 1e-6
        A cable is taut at the end if its distance is at least ``1 - taut_tol`` times its
        length.
    record_every : int, optional
        Record the state every this many steps (:attr:`SettleResult.trajectory`).
    nearest : bool or sequence of Equilibrium, default False
        Compare the rest pose with equilibria: True for the stable equilibria of
        :func:`cablestatics.solve`, or the equilibria to compare with.

    Returns
    -------
    SettleResult

    Raises
    ------
    InputError
        On a setting that is not a valid number or vector.
    RobotError
        If the robot has no cable lengths and none are given, or ``lengths`` is invalid.
    PoseError
        On an invalid start pose.

    Examples
    --------
    A platform released level above the Table IV robot's base lands on its stable
    equilibrium, with cables 2 and 4 slack:

    >>> import cablestatics as cs
    >>> robot = cs.example("table4")
    >>> res = cs.settle(robot, cs.Pose([4.5, 3.7, 3.0]), nearest=True)
    >>> res.at_rest, res.taut, res.nearest.stability
    (True, [0, 2], '>')
    >>> bool(res.max_relative_stretch < 1e-4), bool(res.position_error < 1e-9)
    (True, True)
    """
    model = robot_with_lengths(robot, lengths)
    pose = _start_pose(start)
    equilibria = _compare(model, nearest)
    raw = _core.settle(
        model._native,
        np.asarray(pose.position, dtype=float),
        np.asarray(pose.quaternion, dtype=float),
        velocity=_vector(velocity, "velocity"),
        angular_velocity=_vector(angular_velocity, "angular_velocity"),
        damping=_damping(damping),
        strain=_optional(strain, "strain"),
        axial_stiffness=_optional(axial_stiffness, "axial_stiffness"),
        inertia=_vector(inertia, "inertia"),
        gravity_acceleration=_number(gravity_acceleration, "gravity_acceleration"),
        timestep=_optional(timestep, "timestep"),
        max_time=_optional(max_time, "max_time"),
        rest_tol=_number(rest_tol, "rest_tol"),
        rest_window=_optional(rest_window, "rest_window"),
        taut_tol=_number(taut_tol, "taut_tol", strict=False),
        record_every=_record_every(record_every),
        polish=True,
    )
    polished = None
    if raw["polish_converged"]:
        polished = Pose(raw["polished_position"], canonical_quaternion(raw["polished_quaternion"]))
    final = Pose(raw["position"], canonical_quaternion(raw["quaternion"]))
    match = (
        None if equilibria is None else nearest_equilibrium(model, equilibria, polished or final)
    )
    return SettleResult(
        robot_name=model.name,
        cable_names=tuple(model.names),
        start=Pose(raw["start_position"], raw["start_quaternion"]),
        pose=final,
        polished=polished,
        polish_residual=float(raw.get("polish_residual", math.nan)),
        taut=[int(i) for i in raw["taut"]],
        tensions=np.asarray(raw["tensions"]),
        stop=str(raw["stop"]),
        time=float(raw["time"]),
        steps=int(raw["steps"]),
        timestep=float(raw["timestep"]),
        max_stretch=float(raw["max_stretch"]),
        max_relative_stretch=float(raw["max_relative_stretch"]),
        final_relative_stretch=float(raw["final_relative_stretch"]),
        velocity=np.asarray(raw["velocity"]),
        angular_velocity=np.asarray(raw["angular_velocity"]),
        trajectory=None if record_every is None else _trajectory(raw["trajectory"]),
        match=match,
    )
