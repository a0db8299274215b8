"""The events along a track (:class:`TrackEvent`) and the falls after them (:class:`Fall`), as
:func:`cablestatics.track` reports them in its :class:`~cablestatics.TrackResult`."""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from ._shared.arrays import jsonable, readonly
from ._shared.documents import number
from .equilibrium import Equilibrium, equilibrium_from_native
from .pose import canonical_quaternion
from .robot import Robot
from .statics import native_check_dict

if TYPE_CHECKING:
    from ._core import FallDict

__all__ = ["Fall", "TrackEvent", "native_fall"]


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
            settled_quaternion=(
                None if settled is None else readonly(canonical_quaternion(settled["quaternion"]))
            ),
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


def native_fall(data: Mapping[str, Any] | None) -> Any:
    """The native dictionary of a fall that :meth:`Fall.to_dict` wrote (None for None)."""
    if data is None:
        return None
    settled = None
    if data["settled_position"] is not None:
        settled = {k: data[f"settled_{k}"] for k in ("position", "quaternion", "taut")}
        settled.update(time=number(data["settle_time"]), at_rest=data["at_rest"])
    cands = [native_check_dict(c) for c in data["candidates"]]
    return {**data, "candidates": cands, "settled": settled, "distance": number(data["distance"])}
