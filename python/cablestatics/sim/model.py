"""The robot as a MuJoCo model (MJCF): the platform a rigid body with six free degrees of
freedom, each cable a spatial tendon from its anchor to its attach point with the length limit
``[0, rho_i]``, which MuJoCo enforces as a one-sided constraint: the tendon can pull (when it is
at its length) but never push, exactly the unilateral cable of the statics.

MuJoCo's constraints are soft: a limit lets the tendon stretch a little, as a stiff damped
spring whose time constant is ``timeconst`` and whose impedance is ``impedance`` (MJCF
``solreflimit`` and ``solimplimit``). At rest a taut cable is longer than its length by about
``(1 - impedance) * timeconst**2 * a``, where ``a`` (about ``g``) is the acceleration the
cable's tension holds back. The defaults (impedance 0.9999, time constant 2 ms) make that a few
nanometres per metre; MuJoCo's own default limits (impedance 0.9 to 0.95, 20 ms) would leave
the platform about 1e-3 away from the equilibrium.

Writing MJCF needs nothing but this package; loading it needs the optional ``mujoco`` package
(``pip install 'cablestatics[mujoco]'``), imported on first use.

Examples
--------
>>> import cablestatics as cs
>>> from cablestatics.sim.model import to_mjcf
>>> robot = cs.example("table3")
>>> pose = cs.Pose([2.931333, 4.076890, 6.045191], [1, -3.355398, 0.542536, 1.711023])
>>> xml = to_mjcf(robot, pose)
>>> xml.count("<spatial "), 'range="0 7.5"' in xml
(3, True)
"""

from __future__ import annotations

import math
from typing import Any
from xml.sax.saxutils import quoteattr

import numpy as np
import numpy.typing as npt

from ..errors import InputError, RobotError
from ..pose import Pose, as_pose
from ..robot import STANDARD_GRAVITY, Robot, require_robot

__all__ = [
    "DEFAULT_IMPEDANCE",
    "DEFAULT_TIMECONST",
    "DEFAULT_TIMESTEP",
    "attach_from_g",
    "damping_pair",
    "default_damping",
    "platform_box",
    "positive",
    "require_mujoco",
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


def require_mujoco() -> Any:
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


def positive(value: Any, name: str) -> float:
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise InputError(f"{name} must be a number, got {value!r}") from None
    if not (number > 0 and math.isfinite(number)):
        raise InputError(f"{name} must be finite and > 0, got {value!r}")
    return number


def model_robot(robot: Any) -> Robot:
    require_robot(robot)
    if robot.lengths is None:
        raise RobotError("robot has no cable lengths: the tendons' limits need them")
    return robot


def attach_from_g(robot: Robot) -> np.ndarray:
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
    reach = np.abs(attach_from_g(robot)).max(axis=0)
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
    model = model_robot(robot)
    assert model.lengths is not None
    mass = model.weight / STANDARD_GRAVITY
    linear = 2.0 * mass * math.sqrt(STANDARD_GRAVITY / float(np.mean(model.lengths)))
    _, inertia = platform_box(model)
    return linear, linear * float(np.mean(inertia)) / mass


def damping_pair(robot: Robot, damping: float | tuple[float, float] | None) -> tuple[float, float]:
    if damping is None:
        return default_damping(robot)
    if isinstance(damping, tuple | list):
        if len(damping) != 2:
            raise InputError(f"damping must be one number or (linear, angular), got {damping!r}")
        return positive(damping[0], "linear damping"), positive(damping[1], "angular damping")
    value = positive(damping, "damping")
    return value, value


def _solver_settings(timestep: float, timeconst: float, impedance: float) -> tuple[float, ...]:
    step = positive(timestep, "timestep")
    tc = positive(timeconst, "timeconst")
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
    model = model_robot(robot)
    the_pose = _default_pose(model) if pose is None else as_pose(pose)
    linear, angular = damping_pair(model, damping)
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
    for name, attach in zip(names, attach_from_g(model), strict=True):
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
