"""Follow one equilibrium while the winches change the cable lengths, with its events.

:func:`track` follows an equilibrium along a cable-length trajectory (lengths at sample times,
linear in between) by predictor-corrector continuation on the equilibrium equations of the
current taut set, and reports the events on the way, each located in time by bisection:

- ``slack``: a taut cable's tension reaches zero; it leaves the taut set and tracking goes on;
- ``taut``: a slack cable's distance ``|B_i - A_i|`` reaches its length; it joins the set;
- ``stability_lost`` / ``stability_gained``: the smallest eigenvalue of the reduced Hessian
  ``H_r`` (the *stability margin*) becomes negative (stops being negative);
- ``fold``: the branch cannot be followed further (it turns back in the lengths).

After ``stability_lost`` or ``fold`` the platform leaves. The fall is assumed fast compared
with the winches: the lengths are frozen just after the event (``fall_delay``), every stable
equilibrium there is computed by :func:`cablestatics.solve`, the fall is simulated from the
pose at the event, and the settled pose is matched to the nearest stable equilibrium
(:class:`Fall`); tracking resumes from it. If the simulation cannot decide (it does not come to
rest, or rests away from every stable equilibrium), the event says so and tracking stops.

**Stability margin.** The smallest eigenvalue of ``H_r = N^T H N`` with ``N = S N_s``,
``S = diag(I, I / L)`` (``L``: the robot's length scale, its largest attach-point radius) and
``N_s`` orthonormal in the scaled twist coordinates ``(dx, L dTheta)``: a stiffness in newtons
per unit length, a rotation counted by the arc it makes at distance ``L``. NaN when six cables
hold the platform rigidly. Its sign, not its size, is basis independent.
"""

from __future__ import annotations

import json
import math
from collections.abc import Callable
from dataclasses import dataclass
from os import PathLike
from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt

from . import _core
from ._shared import options as _options
from ._shared.arrays import jsonable, readonly
from ._shared.progress import DelayedBar
from .equilibrium import Equilibrium, equilibrium_from_native
from .errors import InputError
from .robot import Robot, require_robot
from .track_start import resting_places, start_equilibrium
from .trajectory import trajectory_samples

if TYPE_CHECKING:
    import pandas as pd
    from matplotlib.figure import Figure

    from ._core import FallDict, TrackDict

__all__ = ["EVENT_KINDS", "Fall", "TrackEvent", "TrackResult", "resting_places", "track"]

#: The kinds of :class:`TrackEvent`.
EVENT_KINDS: tuple[str, ...] = ("slack", "taut", "stability_lost", "stability_gained", "fold")


@dataclass(frozen=True, eq=False)
class Fall:
    """Where the platform went after a stability loss or a fold.

    Attributes
    ----------
    time : float
        Time whose lengths the fall was simulated at (the event's plus ``fall_delay``), and
        tracking resumed from.
    lengths : ndarray, shape (n,)
        The lengths at ``time``.
    candidates : list of Equilibrium
        Every place the platform can come to rest at ``lengths`` (the direct problem): the
        feasible stable equilibria, and the families with a free rotation whose reduced
        Hessian is positive semidefinite (a platform on one vertical cable), which rest at
        whatever angle the fall leaves them.
    landed : Equilibrium or None
        The candidate the simulated fall came to rest in (for a family, its representative:
        the member it rests at is the row where tracking resumed); None if undecided.
    settled_position, settled_quaternion : ndarray or None
        Where the simulation came to rest (None if it did not run).
    settled_taut : list of int
        Cables stretched there.
    settle_time : float
        Simulated time of the fall, seconds (NaN if it did not run).
    at_rest : bool
        Whether the simulation came to rest.
    distance : float
        Largest distance of ``G`` and the attach points between the settled pose and
        ``landed`` (NaN if undecided).
    refined_match : bool
        Whether the settled pose, refined as an equilibrium of its taut cables, is ``landed``.
    note : str
        One line saying what happened.
    """

    time: float
    lengths: np.ndarray
    candidates: list[Equilibrium]
    landed: Equilibrium | None
    settled_position: np.ndarray | None
    settled_quaternion: np.ndarray | None
    settled_taut: list[int]
    settle_time: float
    at_rest: bool
    distance: float
    refined_match: bool
    note: str

    @property
    def decided(self) -> bool:
        """Whether the fall ended in a known stable equilibrium."""
        return self.landed is not None

    @classmethod
    def _from_native(cls, robot: Robot, raw: FallDict) -> Fall:
        robot_l = robot.with_lengths(raw["lengths"])
        cands = [equilibrium_from_native(robot_l, c) for c in raw["candidates"]]
        settled = raw["settled"]
        landed = raw["landed"]
        return cls(
            time=float(raw["time"]),
            lengths=readonly(raw["lengths"]),
            candidates=cands,
            landed=None if landed is None else cands[landed],
            settled_position=None if settled is None else readonly(settled["position"]),
            settled_quaternion=None if settled is None else readonly(settled["quaternion"]),
            settled_taut=[] if settled is None else list(settled["taut"]),
            settle_time=math.nan if settled is None else float(settled["time"]),
            at_rest=bool(settled and settled["at_rest"]),
            distance=float(raw["distance"]),
            refined_match=bool(raw["refined_match"]),
            note=str(raw["note"]),
        )

    def to_dict(self) -> dict[str, Any]:
        """Plain Python data (``candidates`` and ``landed`` as equilibrium dicts)."""
        return {
            "time": self.time,
            "lengths": jsonable(self.lengths),
            "candidates": [c.to_dict() for c in self.candidates],
            "landed": None if self.landed is None else self.candidates.index(self.landed),
            "settled_position": jsonable(self.settled_position),
            "settled_quaternion": jsonable(self.settled_quaternion),
            "settled_taut": self.settled_taut,
            "settle_time": jsonable(self.settle_time),
            "at_rest": self.at_rest,
            "distance": jsonable(self.distance),
            "refined_match": self.refined_match,
            "note": self.note,
        }


@dataclass(frozen=True, eq=False)
class TrackEvent:
    """One event along a track.

    Attributes
    ----------
    kind : str
        One of :data:`EVENT_KINDS`.
    time : float
        When it happened, to the bisection tolerance ``time_tol`` (the first bracketing time
        at which it has happened).
    cables : list of int
        The cable that went slack or taut (0-based); empty for the other kinds.
    row : int
        Row of :class:`TrackResult`'s arrays holding the state at the event (after the change
        of taut set, for ``slack`` and ``taut``).
    fall : Fall or None
        After ``stability_lost`` and ``fold``: where the platform went.
    """

    kind: str
    time: float
    cables: list[int]
    row: int
    fall: Fall | None

    def to_dict(self) -> dict[str, Any]:
        """Plain Python data."""
        return {
            "kind": self.kind,
            "time": self.time,
            "cables": self.cables,
            "row": self.row,
            "fall": None if self.fall is None else self.fall.to_dict(),
        }


#: Per-sample arrays of :class:`TrackResult`, in the order of ``to_dict`` and the CSV.
_SERIES = (
    "times",
    "lengths",
    "positions",
    "quaternions",
    "tensions",
    "taut",
    "stability",
    "margin",
    "modes",
)


@dataclass(frozen=True, eq=False, repr=False)
class TrackResult:
    """An equilibrium followed along a trajectory, as :func:`track` returns it.

    Rows are the sample times reached, every event, every time tracking resumed after a fall
    and, with ``substeps=True``, every substep, in time order (samples during a fall, when the
    platform is moving, are left out).

    Attributes
    ----------
    robot : Robot
        The robot.
    times : ndarray, shape (K,)
    lengths : ndarray, shape (K, n)
    positions : ndarray, shape (K, 3)
        Position of the centre of mass.
    quaternions : ndarray, shape (K, 4)
        Orientation ``(w, x, y, z)``, sign continuous along the track.
    tensions : ndarray, shape (K, n)
        Zero for slack cables.
    taut : ndarray of bool, shape (K, n)
    stability : list of str
        Class of ``H_r`` at each row (``">"``, ``">="``, ``"<>"``, ...).
    margin : ndarray, shape (K,)
        Stability margin: smallest eigenvalue of ``H_r`` (see the module documentation).
    modes : list of str or None
        Operation mode ``"I"``/``"II"`` of each row of a 2-cable robot, else None.
    events : list of TrackEvent
    completed : bool
        Whether the end of the trajectory was reached.
    stopped : str or None
        Why tracking stopped early, if it did.
    report : dict
        ``steps`` (accepted substeps), ``seconds``, and the options used.
    """

    robot: Robot
    times: np.ndarray
    lengths: np.ndarray
    positions: np.ndarray
    quaternions: np.ndarray
    tensions: np.ndarray
    taut: np.ndarray
    stability: list[str]
    margin: np.ndarray
    modes: list[str | None]
    events: list[TrackEvent]
    completed: bool
    stopped: str | None
    report: dict[str, Any]

    def __len__(self) -> int:
        return int(self.times.size)

    def to_dict(self) -> dict[str, Any]:
        """Plain Python data (JSON-ready: non-finite numbers become None).

        Examples
        --------
        >>> import cablestatics as cs
        >>> res = cs.track(cs.example("fig4"), [[6.5, 6.5], [6.6, 6.4]], [0, 1])
        >>> sorted(res.to_dict())[:4]
        ['cable_names', 'completed', 'events', 'lengths']
        """
        data: dict[str, Any] = {"robot": self.robot.name, "cable_names": self.robot.names}
        for name in _SERIES:
            data[name] = jsonable(getattr(self, name))
        data["events"] = [e.to_dict() for e in self.events]
        data["completed"] = self.completed
        data["stopped"] = self.stopped
        data["report"] = jsonable(self.report)
        return data

    def to_json(self, path: str | PathLike[str]) -> None:
        """Write :meth:`to_dict` as JSON."""
        with open(path, "w", encoding="utf-8") as handle:
            json.dump(self.to_dict(), handle, indent=1)

    def _columns(self) -> dict[str, Any]:
        names = self.robot.names
        cols: dict[str, Any] = {"t": self.times}
        for i, name in enumerate(names):
            cols[f"rho_{name}"] = self.lengths[:, i]
        for a, axis in enumerate("xyz"):
            cols[axis] = self.positions[:, a]
        for a, comp in enumerate("wxyz"):
            cols[f"q{comp}"] = self.quaternions[:, a]
        for i, name in enumerate(names):
            cols[f"tau_{name}"] = self.tensions[:, i]
        for i, name in enumerate(names):
            cols[f"taut_{name}"] = self.taut[:, i]
        cols["stability"] = self.stability
        cols["margin"] = self.margin
        cols["mode"] = self.modes
        event = [""] * len(self)
        for e in self.events:
            event[e.row] = e.kind if not e.cables else f"{e.kind} {names[e.cables[0]]}"
        cols["event"] = event
        return cols

    def to_dataframe(self) -> pd.DataFrame:
        """One row per sample (needs pandas, the ``pandas`` extra).

        Columns ``t``, ``rho_<cable>``, ``x, y, z``, ``qw, qx, qy, qz``, ``tau_<cable>``,
        ``taut_<cable>``, ``stability``, ``margin``, ``mode`` and ``event`` (the event at that
        row, if any).
        """
        import pandas as pd

        return pd.DataFrame(self._columns())

    def to_csv(self, path: str | PathLike[str]) -> None:
        """Write the columns of :meth:`to_dataframe` as CSV (without pandas).

        Examples
        --------
        >>> import cablestatics as cs, tempfile, pathlib
        >>> path = pathlib.Path(tempfile.mkdtemp()) / "track.csv"
        >>> cs.track(cs.example("fig4"), [[6.5, 6.5], [6.6, 6.4]], [0, 1]).to_csv(path)
        >>> path.read_text().splitlines()[0][:28]
        't,rho_1,rho_2,x,y,z,qw,qx,qy'
        """
        import csv

        cols = self._columns()
        with open(path, "w", newline="", encoding="utf-8") as handle:
            out = csv.writer(handle)
            out.writerow(cols)
            for k in range(len(self)):
                row = []
                for values in cols.values():
                    v = values[k]
                    if isinstance(v, np.bool_ | bool):
                        row.append(str(bool(v)).lower())
                    elif isinstance(v, float | np.floating):
                        row.append(repr(float(v)))
                    else:
                        row.append("" if v is None else str(v))
                out.writerow(row)

    def plot(self, path: str | PathLike[str] | None = None, **options: Any) -> Figure:
        """Tensions, stability margin and position over time, events marked (matplotlib);
        see :func:`cablestatics.viz.track.plot_track`."""
        from .viz.track import plot_track

        return plot_track(self, path, **options)

    def __repr__(self) -> str:
        kinds = ", ".join(
            f"{e.kind}@{e.time:.4g}" + (f"[{self.robot.names[e.cables[0]]}]" if e.cables else "")
            for e in self.events
        )
        end = "completed" if self.completed else f"stopped: {self.stopped}"
        return (
            f"TrackResult({self.robot.name!r}, {len(self)} rows, t in "
            f"[{self.times[0]:.4g}, {self.times[-1]:.4g}], events=[{kinds}], {end})"
        )


def _nonnegative(value: float, name: str) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float | np.integer | np.floating):
        raise InputError(f"{name} must be a number, got {value!r}")
    v = float(value)
    if not (math.isfinite(v) and v >= 0):
        raise InputError(f"{name} must be finite and >= 0 (got {value!r})")
    return v


def track(
    robot: Robot,
    lengths: npt.ArrayLike | Callable[[float], npt.ArrayLike],
    times: npt.ArrayLike | None = None,
    *,
    start: Equilibrium | int | None = None,
    time_tol: float = 0.0,
    max_step: float = 0.0,
    fall_delay: float = 0.0,
    substeps: bool = False,
    seed: int = 0,
    threads: int = 0,
    progress: bool | Callable[[int, int], None] | None = None,
) -> TrackResult:
    """Follow one equilibrium of ``robot`` along a cable-length trajectory.

    Parameters
    ----------
    robot : Robot
        The robot (its own lengths only choose a default start).
    lengths : array_like, shape (K, n), or callable
        Lengths at each of ``times`` (linear in between), or a function ``t -> lengths``
        evaluated at ``times``.
    times : array_like, shape (K,), optional
        Strictly increasing sample times (default ``0, 1, ..., K - 1`` for an array).
    start : Equilibrium, int or None
        The start: an equilibrium (e.g. from :func:`cablestatics.solve` at the first lengths),
        an index into :func:`resting_places` at the first lengths (the feasible stable
        equilibria, then the members of families with a free rotation that the platform can
        hang at), or None: the only one; else, if the robot has lengths of its own (not the
        first lengths) where it rests in one pose, the resting place nearest to that pose (by
        ``position / l + angle``, when the next is farther by
        :data:`~cablestatics.track_start.HOME_MARGIN`); else an
        error names them.
    time_tol : float
        Events are located to this time; 0: a millionth of the duration.
    max_step : float
        Largest substep; 0: a fiftieth of the duration.
    fall_delay : float
        Time after a stability loss or fold whose lengths the fall is simulated at; 0: a
        thousandth of the duration.
    substeps : bool
        Also record a row after every accepted substep of the continuation (for smooth
        curves), not only at the samples, the events and where tracking resumed after a fall.
    seed, threads : int
        Of the direct problems solved (at the start and after each fall).
    progress : None, bool or callable
        As for :func:`cablestatics.solve`: a bar on stderr for runs longer than a second
        (None), always (True), never (False), or a ``(done, total)`` callback over samples.

    Returns
    -------
    TrackResult

    Raises
    ------
    InputError
        On a bad trajectory, start or option, naming it.

    Examples
    --------
    >>> import cablestatics as cs
    >>> robot = cs.example("marionet3")
    >>> rho0 = robot.lengths
    >>> res = cs.track(robot, [rho0, rho0 + [0, 0, 3], rho0], [0, 1, 2])
    >>> [(e.kind, round(e.time, 4), robot.names[e.cables[0]]) for e in res.events]
    [('slack', 0.7662, '3'), ('taut', 1.2338, '3')]
    >>> res.stability[-1], res.taut[-1].tolist()
    ('>', [True, True, True])
    """
    require_robot(robot)
    t, rho = trajectory_samples(robot, lengths, times)
    options = {
        "time_tol": _nonnegative(time_tol, "time_tol"),
        "max_step": _nonnegative(max_step, "max_step"),
        "fall_delay": _nonnegative(fall_delay, "fall_delay"),
    }
    seed, threads = _options.seed(seed), _options.threads(threads)
    eq = start_equilibrium(robot, start, rho[0], seed=seed, threads=threads)
    if progress is None or progress is True:
        bar: DelayedBar | None = DelayedBar("tracking", delay=1.0 if progress is None else 0.0)
        callback: Callable[[int, int], None] | None = bar
    elif progress is False:
        bar, callback = None, None
    elif callable(progress):
        bar, callback = None, progress
    else:
        raise InputError(f"progress must be None, True, False or a callable, got {progress!r}")
    try:
        raw = _core.track_equilibrium(
            robot._native,
            t,
            np.ascontiguousarray(rho),
            np.asarray(eq.position, dtype=np.float64),
            np.asarray(eq.quaternion, dtype=np.float64),
            list(eq.taut),
            substeps=bool(substeps),
            seed=seed,
            threads=threads,
            progress=callback,
            **options,
        )
    finally:
        if bar is not None:
            bar.close()
    return _result(robot, raw, {"seed": seed, **options})


def _result(robot: Robot, raw: TrackDict, options: dict[str, Any]) -> TrackResult:
    st = raw["states"]
    n = robot.n_cables
    events = [
        TrackEvent(
            kind=str(e["kind"]),
            time=float(e["time"]),
            cables=list(e["cables"]),
            row=int(e["row"]),
            fall=None if e["fall"] is None else Fall._from_native(robot, e["fall"]),
        )
        for e in raw["events"]
    ]
    taut = np.array(st["taut"], dtype=bool).reshape(-1, n)
    taut.flags.writeable = False
    return TrackResult(
        robot=robot,
        times=readonly(st["time"]),
        lengths=readonly(st["lengths"]).reshape(-1, n),
        positions=readonly(st["position"]).reshape(-1, 3),
        quaternions=readonly(st["quaternion"]).reshape(-1, 4),
        tensions=readonly(st["tensions"]).reshape(-1, n),
        taut=taut,
        stability=[str(s) for s in st["stability"]],
        margin=readonly(st["margin"]),
        modes=[None if m is None else str(m) for m in st["mode"]],
        events=events,
        completed=bool(raw["completed"]),
        stopped=None if raw["stopped"] is None else str(raw["stopped"]),
        report={"steps": int(raw["steps"]), "seconds": float(raw["seconds"]), **options},
    )
