"""Type stub of the native module ``cablestatics._core``."""

from collections.abc import Callable
from typing import Any, final

import numpy as np
import numpy.typing as npt

__version__: str
STABILITY_CLASSES: list[str]
START_SYSTEM_VERSION: int

_F64 = npt.NDArray[np.float64]

__all__ = [
    "STABILITY_CLASSES",
    "START_SYSTEM_VERSION",
    "CablestaticsError",
    "InputError",
    "MethodError",
    "NativeRobot",
    "NativeStartSystem",
    "PoseError",
    "RobotError",
    "__version__",
    "check",
    "classify_batch",
    "homotopy_subsets",
    "ik_general",
    "ik_two_cable",
    "matrix_to_quaternion",
    "normalize_quaternion",
    "prepare",
    "quaternion_to_matrix",
    "settle",
    "solve_homotopy",
    "solve_two_cable",
    "track_equilibrium",
    "two_cable_frame",
]

class CablestaticsError(ValueError): ...
class InputError(CablestaticsError): ...
class RobotError(InputError): ...
class PoseError(InputError): ...

@final
class NativeRobot:
    def __new__(
        cls,
        anchors: _F64,
        attach: _F64,
        weight: float,
        gravity: _F64,
        center_of_mass: _F64,
        lengths: _F64 | None,
        names: list[str],
        name: str,
    ) -> NativeRobot: ...
    @property
    def n_cables(self) -> int: ...
    @property
    def name(self) -> str: ...
    @property
    def names(self) -> list[str]: ...
    @property
    def anchors(self) -> _F64: ...
    @property
    def attach(self) -> _F64: ...
    @property
    def center_of_mass(self) -> _F64: ...
    @property
    def lengths(self) -> _F64 | None: ...
    @property
    def weight(self) -> float: ...
    @property
    def gravity(self) -> _F64: ...
    @property
    def characteristic_length(self) -> float: ...
    @property
    def geometry_key(self) -> str: ...
    def with_lengths(self, lengths: _F64) -> NativeRobot: ...

def quaternion_to_matrix(q: _F64) -> _F64: ...
def matrix_to_quaternion(m: _F64) -> _F64: ...
def normalize_quaternion(q: _F64) -> _F64: ...
def check(
    robot: NativeRobot,
    position: _F64,
    quaternion: _F64,
    taut: list[int] | None = None,
    *,
    length_tol: float = 1e-4,
    residual_tol: float = 1e-4,
    tension_tol: float = 1e-4,
    eig_tol: float = 1e-8,
) -> dict[str, Any]: ...
def classify_batch(
    robot: NativeRobot,
    positions: _F64,
    quaternions: _F64,
    taut: npt.NDArray[np.bool_],
    *,
    length_tol: float = 1e-4,
    residual_tol: float = 1e-4,
    tension_tol: float = 1e-4,
    eig_tol: float = 1e-8,
) -> dict[str, Any]: ...

class MethodError(InputError): ...

def two_cable_frame(robot: NativeRobot) -> dict[str, Any]: ...
def settle(
    robot: NativeRobot,
    position: _F64,
    quaternion: _F64,
    lengths: list[float] | None = None,
    *,
    velocity: _F64 | None = None,
    angular_velocity: _F64 | None = None,
    damping: tuple[float, float] | None = None,
    strain: float | None = None,
    axial_stiffness: float | None = None,
    inertia: _F64 | None = None,
    gravity_acceleration: float = 9.81,
    timestep: float | None = None,
    max_time: float | None = None,
    rest_tol: float = 1e-9,
    rest_window: float | None = None,
    taut_tol: float = 1e-6,
    unstretch_start: bool = True,
    record_every: int | None = None,
    polish: bool = True,
) -> dict[str, Any]: ...
def solve_two_cable(
    robot: NativeRobot,
    *,
    seed: int = 0,
    length_tol: float = 1e-4,
    residual_tol: float = 1e-4,
    tension_tol: float = 1e-4,
    eig_tol: float = 1e-8,
) -> dict[str, Any]: ...
def solve_homotopy(
    robot: NativeRobot,
    *,
    seed: int = 0,
    length_tol: float = 1e-4,
    residual_tol: float = 1e-4,
    tension_tol: float = 1e-4,
    eig_tol: float = 1e-8,
    threads: int = 0,
    progress: Callable[[int, int], None] | None = None,
    paths: bool = False,
    timeout: float | None = None,
    start_system: NativeStartSystem | None = None,
) -> dict[str, Any]: ...

@final
class NativeStartSystem:
    @staticmethod
    def from_text(text: str) -> NativeStartSystem: ...
    def to_text(self) -> str: ...
    def matches(self, robot: NativeRobot) -> bool: ...
    @property
    def key(self) -> str: ...
    @property
    def seed(self) -> int: ...
    @property
    def n_cables(self) -> int: ...
    @property
    def paths(self) -> int: ...
    def subsets(self) -> list[dict[str, Any]]: ...

def prepare(
    robot: NativeRobot,
    *,
    seed: int = 0,
    threads: int = 0,
    quiet_loops: int = 3,
    progress: Callable[[int, int], None] | None = None,
    timeout: float | None = None,
) -> NativeStartSystem: ...
def homotopy_subsets(robot: NativeRobot) -> list[list[int]]: ...
def ik_general(
    robot: NativeRobot,
    position: tuple[float, float, float],
    *,
    taut: list[int],
    conditions: list[tuple[int, int, float]],
    seed: int = 0,
    length_tol: float = 1e-4,
    residual_tol: float = 1e-4,
    tension_tol: float = 1e-4,
    eig_tol: float = 1e-8,
) -> dict[str, Any]: ...
def track_equilibrium(
    robot: NativeRobot,
    times: _F64,
    lengths: _F64,
    position: _F64,
    quaternion: _F64,
    taut: list[int],
    *,
    time_tol: float = 0.0,
    max_step: float = 0.0,
    fall_delay: float = 0.0,
    substeps: bool = False,
    seed: int = 0,
    threads: int = 0,
    length_tol: float = 1e-4,
    residual_tol: float = 1e-4,
    tension_tol: float = 1e-4,
    eig_tol: float = 1e-8,
    progress: Callable[[int, int], None] | None = None,
) -> dict[str, Any]: ...
def ik_two_cable(
    robot: NativeRobot,
    *,
    mode: str | None = None,
    theta: float | None = None,
    x: float | None = None,
    z: float | None = None,
    target: tuple[float, float] | None = None,
    length_tol: float = 1e-4,
    residual_tol: float = 1e-4,
    tension_tol: float = 1e-4,
    eig_tol: float = 1e-8,
) -> dict[str, Any]: ...
