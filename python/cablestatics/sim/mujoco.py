"""MuJoCo model of a robot, and a damped simulation that checks where the platform comes to rest.

:func:`to_mjcf` writes the robot as an MJCF model: the platform is a rigid body with six free
degrees of freedom, and each cable is a spatial tendon from its anchor to its attach point with
the length limit ``[0, rho_i]``, which MuJoCo enforces as a one-sided constraint: the tendon can
pull (when it is at its length) but never push, exactly the unilateral cable of the statics.
:func:`simulate` lets the platform settle under gravity and viscous damping from a pose, and
compares the pose where it comes to rest with the equilibria :func:`cablestatics.solve`
predicts. The statics do not depend on the platform's inertia; the motion does (see
:func:`platform_box`).

Writing MJCF needs nothing but this package; loading and simulating it needs the optional
``mujoco`` package (``pip install 'cablestatics[mujoco]'``), imported on first use.

MuJoCo's constraints are soft: a limit lets the tendon stretch a little, as a stiff damped
spring whose time constant is ``timeconst`` and whose impedance is ``impedance`` (MJCF
``solreflimit`` and ``solimplimit``). At rest a taut cable is longer than its length by about
``(1 - impedance) * timeconst**2 * a``, where ``a`` (about ``g``) is the acceleration the
cable's tension holds back. The defaults (impedance 0.9999, time constant 2 ms) make that a few
nanometres per metre; MuJoCo's own default limits (impedance 0.9 to 0.95, 20 ms) would leave
the platform about 1e-3 away from the equilibrium.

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
from xml.sax.saxutils import quoteattr

import numpy as np
import numpy.typing as npt

from .._shared.arrays import jsonable
from ..equilibrium import Equilibrium, nearest_equilibrium, pose_distance, rotation_angle
from ..errors import InputError, RobotError
from ..pose import Pose, as_pose, quaternion_product
from ..robot import STANDARD_GRAVITY, Robot, require_robot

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

#: Integration time step of the model (s).
DEFAULT_TIMESTEP = 1e-3
#: Time constant of the cables' length limits (s), MJCF ``solreflimit``; MuJoCo needs at least
#: twice the time step.
DEFAULT_TIMECONST = 2e-3
#: Impedance of the cables' length limits, MJCF ``solimplimit`` (1 would be a rigid limit).
DEFAULT_IMPEDANCE = 0.9999

_INSTALL = "pip install 'cablestatics[mujoco]'"


def _require_mujoco() -> Any:
    """The ``mujoco`` module, or an ImportError saying how to install it."""
    try:
        import mujoco
    except ImportError:
        raise ImportError(f"MuJoCo is not installed: {_INSTALL}") from None
    return mujoco


def _num(value: float) -> str:
    return repr(float(value))


def _vec(values: npt.ArrayLike) -> str:
    return " ".join(_num(v) for v in np.asarray(values, dtype=float).ravel())


def _positive(value: Any, name: str) -> float:
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise InputError(f"{name} must be a number, got {value!r}") from None
    if not (number > 0 and math.isfinite(number)):
        raise InputError(f"{name} must be finite and > 0, got {value!r}")
    return number


def _model_robot(robot: Any) -> Robot:
    require_robot(robot)
    if robot.lengths is None:
        raise RobotError("robot has no cable lengths: the tendons' limits need them")
    return robot


def _attach_from_g(robot: Robot) -> np.ndarray:
    """Attach points relative to the centre of mass G, platform frame."""
    return np.asarray(robot.attach - robot.center_of_mass)


def platform_box(robot: Robot) -> tuple[np.ndarray, np.ndarray]:
    """Half extents and principal moments of inertia of the model's platform.

    The platform is modelled as a uniform solid box centred at G, aligned with the platform
    frame, whose half extent along each axis is the farthest attach point from G along it
    (at least a tenth of the largest one, so that the box is never flat), with the mass
    ``weight / STANDARD_GRAVITY``. Only the motion depends on this choice; the statics, and
    so the rest poses, do not.

    Returns
    -------
    half_extents : ndarray, shape (3,)
    inertia : ndarray, shape (3,)
        Moments of inertia about the platform axes through G (kg m^2).

    Examples
    --------
    >>> import cablestatics as cs
    >>> half, inertia = platform_box(cs.example("table3"))
    >>> half.tolist(), inertia.round(4).tolist()
    ([1.0, 1.0, 1.0], [0.6796, 0.6796, 0.6796])
    """
    reach = np.abs(_attach_from_g(robot)).max(axis=0)
    largest = float(reach.max())
    half = np.maximum(reach, 0.1 * largest) if largest > 0 else np.full(3, 0.05)
    mass = robot.weight / STANDARD_GRAVITY
    sq = half**2
    inertia = mass / 3.0 * np.array([sq[1] + sq[2], sq[0] + sq[2], sq[0] + sq[1]])
    return half, inertia


def default_damping(robot: Robot) -> tuple[float, float]:
    """Linear (N s/m) and angular (N m s/rad) damping that let the platform settle quickly.

    The linear damping is twice the mass times ``sqrt(g / l)``, with ``l`` the mean cable
    length: critical damping of a pendulum of that length. The angular damping gives the
    rotations the same decay time, with the mean moment of :func:`platform_box`.

    Examples
    --------
    >>> import cablestatics as cs
    >>> [round(c, 3) for c in default_damping(cs.example("table3"))]
    [2.129, 1.419]
    """
    model = _model_robot(robot)
    assert model.lengths is not None
    mass = model.weight / STANDARD_GRAVITY
    linear = 2.0 * mass * math.sqrt(STANDARD_GRAVITY / float(np.mean(model.lengths)))
    _, inertia = platform_box(model)
    return linear, linear * float(np.mean(inertia)) / mass


def _damping(robot: Robot, damping: float | tuple[float, float] | None) -> tuple[float, float]:
    if damping is None:
        return default_damping(robot)
    if isinstance(damping, tuple | list):
        if len(damping) != 2:
            raise InputError(f"damping must be one number or (linear, angular), got {damping!r}")
        return _positive(damping[0], "linear damping"), _positive(damping[1], "angular damping")
    value = _positive(damping, "damping")
    return value, value


def _solver_settings(timestep: float, timeconst: float, impedance: float) -> tuple[float, ...]:
    step = _positive(timestep, "timestep")
    tc = _positive(timeconst, "timeconst")
    if tc < 2.0 * step:
        raise InputError(
            f"timeconst ({tc:g} s) must be at least twice the timestep ({step:g} s): "
            "MuJoCo would silently soften the limits"
        )
    imp = float(impedance)
    if not 0.0 < imp < 1.0:
        raise InputError(f"impedance must be between 0 and 1 (exclusive), got {impedance!r}")
    return step, tc, imp


def _default_pose(robot: Robot) -> Pose:
    """The first stable equilibrium, else G at the anchors' centroid, not rotated."""
    from ..solve import solve

    stable = solve(robot, progress=False).stable()
    if stable:
        return stable[0].pose
    return Pose(robot.anchors.mean(axis=0))


def to_mjcf(
    robot: Robot,
    pose: Pose | tuple[npt.ArrayLike, npt.ArrayLike] | None = None,
    *,
    damping: float | tuple[float, float] | None = None,
    timestep: float = DEFAULT_TIMESTEP,
    timeconst: float = DEFAULT_TIMECONST,
    impedance: float = DEFAULT_IMPEDANCE,
) -> str:
    """The robot as a MuJoCo model (MJCF XML), with the platform at ``pose``.

    The model has gravity ``STANDARD_GRAVITY`` along the robot's gravity direction; a body
    ``platform`` with its origin at G, the mass ``weight / STANDARD_GRAVITY`` and the inertia of
    :func:`platform_box` (drawn as that box, without collisions); three slide joints along the
    base axes and a ball joint, each with its damping (together a free body whose linear and
    angular damping can differ); sites ``anchor_<name>`` (world) and ``attach_<name>``
    (platform); and for each cable a spatial tendon ``cable_<name>`` limited to
    ``[0, length]``. Contacts are disabled. The pose is the model's initial configuration:
    ``qpos`` holds G's coordinates (slides) and the ball joint's rotation relative to the
    pose; the platform's pose in the base frame is ``data.xpos`` / ``data.xquat`` of body
    ``platform``.

    Parameters
    ----------
    robot : Robot
        A robot with cable lengths.
    pose : Pose or (position, quaternion), optional
        Initial pose; by default the first stable equilibrium :func:`cablestatics.solve`
        finds, or, if there is none, G at the anchors' centroid with no rotation.
    damping : float or (float, float), optional
        Viscous damping, linear (N s/m) and angular (N m s/rad); one number for both. By
        default :func:`default_damping`.
    timestep : float, default DEFAULT_TIMESTEP
        Integration time step (s); implicit-in-velocity integration (``implicitfast``).
    timeconst : float, default DEFAULT_TIMECONST
        Time constant of the length limits (s), at least twice ``timestep``.
    impedance : float, default DEFAULT_IMPEDANCE
        Impedance of the length limits, in (0, 1): how close to rigid they are.

    Returns
    -------
    str

    Raises
    ------
    RobotError
        If the robot has no cable lengths.
    InputError
        On an invalid pose or setting.

    Examples
    --------
    >>> import cablestatics as cs
    >>> xml = to_mjcf(cs.example("table4"), cs.Pose([4.5, 3.7, 6.0]), damping=(2.0, 1.5))
    >>> print(xml.splitlines()[0])
    <mujoco model="Table IV 4-4 robot">
    >>> [line.strip() for line in xml.splitlines() if "<spatial" in line][1]
    '<spatial name="cable_2" limited="true" range="0 7.0" width="0.04">'
    """
    model = _model_robot(robot)
    the_pose = _default_pose(model) if pose is None else as_pose(pose)
    linear, angular = _damping(model, damping)
    step, tc, imp = _solver_settings(timestep, timeconst, impedance)
    lengths = model.lengths
    assert lengths is not None
    half, inertia = platform_box(model)
    mass = model.weight / STANDARD_GRAVITY
    rot = the_pose.rotation_matrix
    names = model.names
    width = 0.02 * max(float(half.max()), 1e-3)

    out = [f"<mujoco model={quoteattr(model.name)}>"]
    out.append('  <compiler angle="radian"/>')
    out.append(
        f'  <option timestep="{_num(step)}" gravity="{_vec(STANDARD_GRAVITY * model.gravity)}"'
        ' integrator="implicitfast" solver="Newton" iterations="200" tolerance="1e-14">'
    )
    out.append('    <flag contact="disable"/>')
    out.append("  </option>")
    out.append("  <default>")
    out.append(
        f'    <tendon solreflimit="{_num(tc)} 1" solimplimit="{_num(imp)} {_num(imp)} 0.001"/>'
    )
    out.append("  </default>")
    out.append("  <worldbody>")
    for name, anchor in zip(names, model.anchors, strict=True):
        out.append(
            f'    <site name={quoteattr("anchor_" + name)} pos="{_vec(anchor)}"'
            f' size="{_num(2 * width)}"/>'
        )
    out.append(
        f'    <body name="platform" pos="{_vec(the_pose.position)}"'
        f' quat="{_vec(the_pose.quaternion)}">'
    )
    for k, axis in enumerate("xyz"):
        # Slide axes are given in the body frame: rot.T maps the base axes into it.
        out.append(
            f'      <joint name="platform_{axis}" type="slide" axis="{_vec(rot.T[:, k])}"'
            f' damping="{_num(linear)}"/>'
        )
    out.append(f'      <joint name="platform_rotation" type="ball" damping="{_num(angular)}"/>')
    out.append(f'      <inertial pos="0 0 0" mass="{_num(mass)}" diaginertia="{_vec(inertia)}"/>')
    out.append(
        f'      <geom type="box" size="{_vec(half)}" contype="0" conaffinity="0"'
        ' rgba="0.3 0.5 0.8 0.5"/>'
    )
    for name, attach in zip(names, _attach_from_g(model), strict=True):
        out.append(
            f'      <site name={quoteattr("attach_" + name)} pos="{_vec(attach)}"'
            f' size="{_num(2 * width)}"/>'
        )
    out.append("    </body>")
    out.append("  </worldbody>")
    out.append("  <tendon>")
    for name, length in zip(names, lengths, strict=True):
        out.append(
            f'    <spatial name={quoteattr("cable_" + name)} limited="true"'
            f' range="0 {_num(length)}" width="{_num(width)}">'
        )
        out.append(f"      <site site={quoteattr('anchor_' + name)}/>")
        out.append(f"      <site site={quoteattr('attach_' + name)}/>")
        out.append("    </spatial>")
    out.append("  </tendon>")
    out.append("</mujoco>")
    return "\n".join(out) + "\n"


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
    model = _model_robot(robot)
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
    attach = _attach_from_g(robot)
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
class SimulationResult:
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
    nearest : Equilibrium or None
        The predicted equilibrium nearest to :attr:`rest` (smallest ``position_error / l +
        angle_error``, ``l`` the robot's characteristic length), None if none was predicted.
    nearest_index : int or None
        Its index in the list of equilibria that was compared.
    position_error : float
        Distance of G at rest from the nearest equilibrium's G (nan if none).
    angle_error : float
        Rotation angle (radians) between the two orientations (nan if none).
    """

    robot_name: str
    cable_names: tuple[str, ...]
    start: Pose
    rest: Pose
    time: float
    at_rest: bool
    tensions: np.ndarray
    stretch: np.ndarray
    nearest: Equilibrium | None
    nearest_index: int | None
    position_error: float
    angle_error: float

    @property
    def taut(self) -> list[int]:
        """Cables that carry a force at the end (0-based indices)."""
        return [int(i) for i in np.flatnonzero(self.tensions > 0)]

    def to_dict(self) -> dict[str, Any]:
        """The result as plain Python data (the JSON of ``cablestatics simulate --json``).

        ``nearest`` is None or ``{"index", "stability", "feasible", "stable", "taut",
        "position", "quaternion", "tensions"}``. Non-finite numbers become None.
        """
        nearest = None
        if self.nearest is not None:
            eq = self.nearest
            nearest = {
                "index": self.nearest_index,
                "stability": eq.stability,
                "feasible": eq.feasible,
                "stable": eq.stable,
                "taut": list(eq.taut),
                "position": jsonable(eq.position),
                "quaternion": jsonable(eq.quaternion),
                "tensions": jsonable(eq.tensions),
            }
        return {
            "robot": self.robot_name,
            "start": self.start.to_dict(),
            "rest": self.rest.to_dict(),
            "time": self.time,
            "at_rest": self.at_rest,
            "taut": self.taut,
            "tensions": jsonable(self.tensions),
            "stretch": jsonable(self.stretch),
            "nearest": nearest,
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


def _step(mj: Any, model: Any, data: Any, count: int, t0: float = 0.0) -> None:
    """``count`` steps of the simulation; an ``InputError`` if it diverges (``t0``: the time
    the simulation's clock starts at, for the message)."""
    mj.mj_step(model, data, nstep=count)
    bad = data.warning[mj.mjtWarning.mjWARN_BADQACC].number > 0
    if bad or not np.all(np.isfinite(data.qpos)):
        raise InputError(
            f"the simulation diverged at t = {t0 + data.time:.3g} s: use a smaller timestep"
        )


def _run_until_rest(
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
        _step(mj, model, data, min(steps, max(1, math.ceil((stop - data.time) / h - 1e-9))))
        if after_window is not None:
            after_window()
        new_position, new_quaternion = data.xpos[body].copy(), data.xquat[body].copy()
        moved = float(np.linalg.norm(new_position - position))
        turned = rotation_angle(quaternion, new_quaternion)
        position, quaternion = new_position, new_quaternion
        if moved + size * turned <= tol * length:
            return True
    return False


def _tendon_forces(mj: Any, data: Any, n: int) -> np.ndarray:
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
    mj = _require_mujoco()
    model = _model_robot(robot)
    start = as_pose(pose)
    stop = _positive(max_time, "max_time")
    rel = _positive(tol, "tol")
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
    at_rest = _run_until_rest(mj, mjmodel, data, body, length, size, rel, stop)
    position, quaternion = data.xpos[body].copy(), data.xquat[body].copy()
    mj.mj_forward(mjmodel, data)
    rest = Pose(position, quaternion)
    index, position_error, angle_error = nearest_equilibrium(model, equilibria, rest)
    return SimulationResult(
        robot_name=model.name,
        cable_names=tuple(model.names),
        start=start,
        rest=rest,
        time=float(data.time),
        at_rest=at_rest,
        tensions=np.asarray(_tendon_forces(mj, data, model.n_cables)),
        stretch=np.asarray(data.ten_length) - lengths,
        nearest=None if index is None else equilibria[index],
        nearest_index=index,
        position_error=position_error,
        angle_error=angle_error,
    )
