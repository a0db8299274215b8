"""Readable forms of a platform's orientation, for tables: tilt, axis-angle, roll-pitch-yaw.

Results keep the unit quaternion ``(w, x, y, z)`` (JSON too). People read angles better, so the
tables show one of these, all in degrees and all about the base frame's axes:

- **tilt**: the angle between the platform's vertical and the vertical. The platform's
  vertical is the platform-frame direction that points along the weight at the rest attitude
  (``q = 1``, platform frame parallel to the base frame). 0 is level, 180 hangs upside down.
  Turning about the vertical does not change it.
- **axis-angle**: the rotation from the rest attitude, ``angle`` in ``[0, 180]`` about the unit
  ``axis`` (base frame); the axis is ``None`` when the angle is 0.
- **roll-pitch-yaw**: ``R = Rz(yaw) Ry(pitch) Rx(roll)``, rotations about the fixed base axes
  x, then y, then z; ``pitch`` in ``[-90, 90]``, the others in ``(-180, 180]``.

Examples
--------
>>> import numpy as np
>>> half_turn_about_x = np.array([0.0, 1.0, 0.0, 0.0])
>>> float(tilt(half_turn_about_x, gravity=(0, 0, -1)))
180.0
>>> angle, axis = axis_angle(half_turn_about_x)
>>> float(angle), axis.tolist()
(180.0, [1.0, 0.0, 0.0])
>>> [round(float(v), 6) + 0.0 for v in roll_pitch_yaw(half_turn_about_x)]
[180.0, 0.0, 0.0]
"""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt

__all__ = ["HALF_TURN_W", "ORIENTATION_FORMS", "axis_angle", "roll_pitch_yaw", "tilt"]

#: Below this ``|w|`` an orientation counts as a half-turn for the sign of its axis (its angle
#: is within 2e-7 degrees of 180).
HALF_TURN_W = 1e-9

#: The forms a table can show an orientation in: ``"axis-angle"`` (tilt, then the rotation
#: angle and axis), ``"rpy"`` (tilt, then roll, pitch and yaw) and ``"quaternion"`` (the unit
#: quaternion ``(w, x, y, z)``, w >= 0).
ORIENTATION_FORMS: tuple[str, ...] = ("axis-angle", "rpy", "quaternion")


def _unit(quaternion: npt.ArrayLike) -> np.ndarray:
    q = np.asarray(quaternion, dtype=np.float64)
    return q / np.linalg.norm(q)


def _matrix(q: np.ndarray) -> np.ndarray:
    w, x, y, z = q
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def tilt(quaternion: npt.ArrayLike, gravity: npt.ArrayLike) -> float:
    """The angle, in degrees in ``[0, 180]``, between the platform's vertical and the vertical.

    Parameters
    ----------
    quaternion : array_like, shape (4,)
        The orientation ``(w, x, y, z)``; normalised here.
    gravity : array_like, shape (3,)
        The direction of the weight (any non-zero scale), base frame.

    Examples
    --------
    >>> import math
    >>> yaw_only = [math.cos(0.4), 0.0, 0.0, math.sin(0.4)]
    >>> tilt(yaw_only, gravity=(0, 0, 1)) == 0.0
    True
    >>> round(tilt([math.cos(0.25), math.sin(0.25), 0.0, 0.0], gravity=(0, 0, 1)), 6)
    28.64789
    """
    g = np.asarray(gravity, dtype=np.float64)
    g = g / np.linalg.norm(g)
    cosine = float(g @ _matrix(_unit(quaternion)) @ g)
    return math.degrees(math.acos(min(1.0, max(-1.0, cosine))))


def axis_angle(quaternion: npt.ArrayLike) -> tuple[float, np.ndarray | None]:
    """The rotation as an angle in degrees, in ``[0, 180]``, about a unit axis (base frame).

    The axis is None for the rest attitude (angle 0). A quaternion and its negative give the
    same answer. Within :data:`HALF_TURN_W` of a half-turn (``|w|`` below it) the axis is the
    one whose first non-zero component is positive, as for the results' quaternions.

    Examples
    --------
    >>> import math
    >>> angle, axis = axis_angle([math.cos(0.5), 0.0, -math.sin(0.5), 0.0])
    >>> round(angle, 6), axis.tolist()
    (57.29578, [0.0, -1.0, 0.0])
    >>> axis_angle([1.0, 0.0, 0.0, 0.0])
    (0.0, None)
    """
    q = _unit(quaternion)
    if q[0] < 0:
        q = -q
    if q[0] < HALF_TURN_W:
        first = next((v for v in q[1:] if abs(v) > 1e-12), 1.0)
        q = q if first > 0 else -q
        q[0] = abs(q[0])
    vector = q[1:]
    sine = float(np.linalg.norm(vector))
    if sine == 0.0:
        return 0.0, None
    angle = math.degrees(2.0 * math.atan2(sine, float(q[0])))
    return angle, vector / sine


def roll_pitch_yaw(quaternion: npt.ArrayLike) -> np.ndarray:
    """Roll, pitch and yaw in degrees, with ``R = Rz(yaw) Ry(pitch) Rx(roll)`` (fixed axes).

    At a pitch of +-90 degrees (gimbal lock) roll and yaw are not separate; roll is then 0.

    Examples
    --------
    >>> import math
    >>> roll_pitch_yaw([math.cos(0.5), 0.0, 0.0, math.sin(0.5)]).round(6).tolist()
    [0.0, 0.0, 57.29578]
    """
    r = _matrix(_unit(quaternion))
    pitch = math.asin(min(1.0, max(-1.0, -float(r[2, 0]))))
    if abs(float(r[2, 0])) < 1.0 - 1e-12:
        roll = math.atan2(float(r[2, 1]), float(r[2, 2]))
        yaw = math.atan2(float(r[1, 0]), float(r[0, 0]))
    else:
        roll = 0.0
        yaw = math.atan2(-float(r[0, 1]), float(r[1, 1]))
    return np.degrees([roll, pitch, yaw]) + 0.0  # no negative zeros
