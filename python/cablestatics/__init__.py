"""Statics and stability of crane-type (suspended) cable-driven parallel robots.

Examples
--------
>>> import cablestatics as cs
>>> robot = cs.example("table3")
>>> pose = cs.Pose.from_euler_parameters([2.931333, 4.076890, 6.045191],
...                                      [1, -3.355398, 0.542536, 1.711023])
>>> res = cs.check(robot, pose)
>>> res.stability, res.tensions.round(2).tolist()
('>', [5.26, 5.11, 5.81])
"""

from ._core import __version__
from .batch import STABILITY_CLASSES, BatchStability, classify_batch
from .errors import CablestaticsError, InputError, PoseError, RobotError, RobotFileError
from .io import example, examples, load_robot, loads_robot
from .pose import Pose
from .robot import Robot
from .statics import CheckResult, check

__all__ = [
    "STABILITY_CLASSES",
    "BatchStability",
    "CablestaticsError",
    "CheckResult",
    "InputError",
    "Pose",
    "PoseError",
    "Robot",
    "RobotError",
    "RobotFileError",
    "__version__",
    "check",
    "classify_batch",
    "example",
    "examples",
    "load_robot",
    "loads_robot",
]
