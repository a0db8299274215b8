"""Type stub of the native module ``cablestatics._core``."""

from collections.abc import Callable
from typing import Literal, NotRequired, TypedDict, final, type_check_only

import numpy as np
import numpy.typing as npt

__version__: str
STABILITY_CLASSES: list[str]
START_SYSTEM_VERSION: int

_F64 = npt.NDArray[np.float64]

# --- the dictionaries the native functions return -------------------------------------------
# Every key a native function writes is declared here, so that mypy --strict catches a renamed
# key in the package; tests/test_typing.py compares these declarations with what the native
# functions really return.

@type_check_only
class CheckDict(TypedDict):
    """Statics and stability at one pose (``check``); the fields of ``CheckResult``."""

    taut: list[int]
    position: _F64
    quaternion: _F64
    distances: _F64
    cable_lengths: _F64
    tensions: _F64
    force_residual: _F64
    moment_residual: _F64
    residual: float
    rank: int
    equilibrium: bool
    stability: str
    eigenvalues: _F64
    planar_stability: str | None
    planar_eigenvalues: _F64 | None
    plane_normal: _F64 | None
    feasible: bool
    stable: bool
    stretched: list[int]
    short: list[int]
    pushing: list[int]
    hessian: _F64
    jacobian: _F64
    null_space: _F64
    reduced_hessian: _F64
    length_scale: float

@type_check_only
class EquilibriumDict(CheckDict):
    """One equilibrium found by a solver: the check at its pose and what the solver adds."""

    multiplicity: int
    family: str | None
    family_axis: list[float] | None
    family_arcs: list[list[float]] | None
    certified: bool | None
    polish_residual: float
    # the 2-cable closed form (and a tracked fall's candidates: mode None)
    mode: NotRequired[str | None]
    theta: NotRequired[float]
    plane_position: NotRequired[_F64]
    # the homotopy: a statically indeterminate pose
    tension_range: NotRequired[list[list[float]] | None]
    tension_vertices: NotRequired[list[list[float]] | None]
    vertex_stability: NotRequired[list[str] | None]
    stable_distributions: NotRequired[str | None]

@type_check_only
class PathCountsDict(TypedDict):
    """How the paths of one homotopy ended."""

    paths: int
    finite: int
    real: int
    singular: int
    at_infinity: int
    failed: int

@type_check_only
class SubsetReportDict(PathCountsDict):
    """One taut subset of a homotopy solve."""

    taut: list[int]
    untracked: int
    done: bool
    analytic: int
    start: Literal["robot", "generic", "warm"] | None
    path_status: NotRequired[list[str]]
    seconds: float

@type_check_only
class HomotopyReportDict(TypedDict):
    method: str
    seed: int
    threads: int
    seconds: float
    complete: bool
    stopped: str | None
    start_system: str | None
    subsets: list[SubsetReportDict]

@type_check_only
class HomotopyDict(TypedDict):
    """What ``solve_homotopy`` returns."""

    equilibria: list[EquilibriumDict]
    report: HomotopyReportDict
    warm: NativeWarmStart | None

@type_check_only
class ModeReportDict(TypedDict):
    """One operation mode of the 2-cable closed form."""

    mode: str
    degree: int
    real_roots: int
    solutions: int
    failed: int
    degree_check: float

@type_check_only
class SingleCableDict(TypedDict):
    candidates: int
    kept: int

@type_check_only
class TwoCableReportDict(TypedDict):
    method: str
    seed: int
    theta0: float
    seconds: float
    collinear: bool
    modes: list[ModeReportDict]
    single_cable: SingleCableDict

@type_check_only
class TwoCableDict(TypedDict):
    """What ``solve_two_cable`` returns."""

    equilibria: list[EquilibriumDict]
    report: TwoCableReportDict

@type_check_only
class TwoCableFrameDict(TypedDict):
    """The paper's frames of a 2-cable robot (``two_cable_frame``)."""

    origin: _F64
    base_rotation: _F64
    platform_rotation: _F64
    a2: _F64
    b: _F64
    collinear: bool
    rho: _F64 | None

@type_check_only
class BatchDict(TypedDict):
    """Classes of many poses (``classify_batch``)."""

    code: npt.NDArray[np.uint8]
    min_eigenvalue: _F64
    feasible: npt.NDArray[np.bool_]
    stable: npt.NDArray[np.bool_]
    residual: _F64

@type_check_only
class SettleTrajectoryDict(TypedDict):
    time: _F64
    position: _F64
    quaternion: _F64
    velocity: _F64
    angular_velocity: _F64

@type_check_only
class SettleDict(TypedDict):
    """Where a fall under gravity comes to rest (``settle``)."""

    position: list[float]
    quaternion: list[float]
    start_position: list[float]
    start_quaternion: list[float]
    taut: list[int]
    tensions: _F64
    stop: str
    time: float
    steps: int
    timestep: float
    max_stretch: float
    max_relative_stretch: float
    final_relative_stretch: float
    velocity: list[float]
    angular_velocity: list[float]
    polished_position: list[float]
    polished_quaternion: list[float]
    polish_residual: float
    polish_converged: bool
    trajectory: SettleTrajectoryDict

@type_check_only
class InverseReportDict(PathCountsDict):
    method: str
    taut: list[int]
    start: Literal["generic", "warm"]
    seed: int
    seconds: float

@type_check_only
class InverseDict(TypedDict):
    """What ``inverse_general`` returns."""

    solutions: list[EquilibriumDict]
    report: InverseReportDict
    warm: NativeInverseWarmStart | None

@type_check_only
class InverseFamilyDict(TypedDict):
    kind: str
    mode: str
    theta: float
    x: float | None
    z: float | None
    description: str

@type_check_only
class InverseTwoCableDict(TypedDict):
    """What ``inverse_two_cable`` returns."""

    solutions: list[EquilibriumDict]
    families: list[InverseFamilyDict]

@type_check_only
class TrackStatesDict(TypedDict):
    time: list[float]
    lengths: list[list[float]]
    position: list[list[float]]
    quaternion: list[list[float]]
    tensions: list[list[float]]
    distances: list[list[float]]
    taut: list[list[bool]]
    stability: list[str]
    margin: list[float]
    residual: list[float]
    mode: list[str | None]

@type_check_only
class SettledDict(TypedDict):
    position: list[float]
    quaternion: list[float]
    taut: list[int]
    time: float
    at_rest: bool

@type_check_only
class FallDict(TypedDict):
    time: float
    lengths: list[float]
    start_position: list[float]
    start_quaternion: list[float]
    candidates: list[EquilibriumDict]
    settled: SettledDict | None
    landed: int | None
    distance: float
    refined_match: bool
    note: str

@type_check_only
class TrackEventDict(TypedDict):
    kind: str
    time: float
    cables: list[int]
    row: int
    fall: FallDict | None

@type_check_only
class TrackDict(TypedDict):
    """What ``track_equilibrium`` returns."""

    states: TrackStatesDict
    events: list[TrackEventDict]
    completed: bool
    stopped: str | None
    steps: int
    seconds: float

@type_check_only
class GenericPathsDict(TypedDict):
    paths: int
    finite: int
    singular: int
    at_infinity: int
    failed: int

@type_check_only
class StartSubsetDict(TypedDict):
    """One taut subset of a prepared start system (``NativeStartSystem.subsets``)."""

    taut: list[int]
    solutions: int
    generic: GenericPathsDict
    seeds: int
    loops: int
    history: list[int]
    dropped: int
    loop_failures: int
    seconds: float

__all__ = [
    "STABILITY_CLASSES",
    "START_SYSTEM_VERSION",
    "CablestaticsError",
    "InputError",
    "MethodError",
    "NativeInverseWarmStart",
    "NativeRobot",
    "NativeStartSystem",
    "NativeWarmStart",
    "PoseError",
    "RobotError",
    "__version__",
    "check",
    "classify_batch",
    "homotopy_subsets",
    "inverse_general",
    "inverse_two_cable",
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
) -> CheckDict: ...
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
) -> BatchDict: ...

class MethodError(InputError): ...

def two_cable_frame(robot: NativeRobot) -> TwoCableFrameDict: ...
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
) -> SettleDict: ...
def solve_two_cable(
    robot: NativeRobot,
    *,
    seed: int = 0,
    length_tol: float = 1e-4,
    residual_tol: float = 1e-4,
    tension_tol: float = 1e-4,
    eig_tol: float = 1e-8,
) -> TwoCableDict: ...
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
    warm: NativeWarmStart | None = None,
    keep_warm: bool = False,
) -> HomotopyDict: ...

@final
class NativeInverseWarmStart: ...

@final
class NativeWarmStart:
    def subsets(self) -> list[list[int]]: ...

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
    def subsets(self) -> list[StartSubsetDict]: ...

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
def inverse_general(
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
    warm: NativeInverseWarmStart | None = None,
    keep_warm: bool = False,
) -> InverseDict: ...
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
) -> TrackDict: ...
def inverse_two_cable(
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
) -> InverseTwoCableDict: ...
