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
>>> eq = cs.solve(cs.example("fig4")).stable()[0]     # every equilibrium of a 2-cable robot
>>> eq.mode, eq.plane_position.round(4).tolist(), eq.tensions.round(2).tolist()
('I', [2.8195, 6.2996], [4.4, 5.87])

The figures (:func:`plot_coupler_curves`, :func:`plot_configuration`, :func:`plot_equilibrium`,
:func:`plot_equilibria`) need matplotlib, which is imported on first use; :func:`write_html`
needs plotly (the ``html`` extra), and :func:`atlas` Dask, Zarr and xarray (the ``atlas``
extra).
"""

from typing import Any

from . import schema
from ._core import __version__
from .batch import STABILITY_CLASSES, BatchStability, classify_batch
from .dynamics import SettleResult, settle
from .equilibrium import Equilibrium, NearestEquilibrium
from .errors import (
    CablestaticsError,
    InputError,
    MethodError,
    PoseError,
    RobotError,
    RobotFileError,
)
from .inverse import inverse, inverse_along
from .io import example, examples, load_robot, loads_robot
from .pose import Pose
from .results import load_result
from .robot import Robot
from .solve import InterruptedWarning, PathStatus, SolveResult, SolveResults, solve
from .start_system import StartSystem, load_start_system, prepare
from .statics import CheckResult, check
from .tolerances import Tolerances
from .track import Fall, TrackEvent, TrackResult, track
from .trajectory import example_trajectories, example_trajectory, read_trajectory
from .twocable.coupler import CouplerBranch, TwoCableFrame, coupler_curves, two_cable_frame
from .twocable.inverse import InverseResult, SolutionFamily, inverse_two_cable

__all__ = [
    "STABILITY_CLASSES",
    "BatchStability",
    "CablestaticsError",
    "CheckResult",
    "CouplerBranch",
    "Equilibrium",
    "Fall",
    "InputError",
    "InterruptedWarning",
    "InverseResult",
    "MethodError",
    "NearestEquilibrium",
    "PathStatus",
    "Pose",
    "PoseError",
    "Robot",
    "RobotError",
    "RobotFileError",
    "SettleResult",
    "SolutionFamily",
    "SolveResult",
    "SolveResults",
    "StartSystem",
    "Tolerances",
    "TrackEvent",
    "TrackResult",
    "TwoCableFrame",
    "__version__",
    "atlas",
    "check",
    "classify_batch",
    "coupler_curves",
    "example",
    "example_trajectories",
    "example_trajectory",
    "examples",
    "inverse",
    "inverse_along",
    "inverse_two_cable",
    "load_result",
    "load_robot",
    "load_start_system",
    "loads_robot",
    "plot_configuration",
    "plot_coupler_curves",
    "plot_equilibria",
    "plot_equilibrium",
    "plot_track",
    "prepare",
    "read_trajectory",
    "schema",
    "settle",
    "solve",
    "track",
    "two_cable_frame",
    "write_html",
]

#: Functions imported with their module (and matplotlib, plotly or Dask) on first use.
_PLOTS = {
    "atlas": "workspace.run",
    "plot_configuration": "viz.plot2d",
    "plot_coupler_curves": "viz.plot2d",
    "plot_equilibrium": "viz.plot3d",
    "plot_equilibria": "viz.plot3d",
    "plot_track": "viz.track",
    "write_html": "viz.html",
}


def __getattr__(name: str) -> Any:
    """The plotting functions and the atlas, imported (with their engines) on first use."""
    if name in _PLOTS:
        from importlib import import_module

        return getattr(import_module(f".{_PLOTS[name]}", __name__), name)
    raise AttributeError(f"module 'cablestatics' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_PLOTS))
