"""The robot's own start system: computed once per geometry, cached, used by every solve.

A robot keeps its geometry while its winches change the cable lengths. For every taut subset
that :func:`cablestatics.solve` solves by homotopy, :func:`prepare` computes the isolated
solutions of its polynomial system at one random complex point of that robot's own parameter
space (only the lengths vary), by monodromy in the lengths seeded from the generic start
solutions. Every later solve of that robot, at any lengths, tracks only those paths, along a
path on which only the lengths change. On special designs (shared pulleys and eyelets,
octahedral cranes, symmetric layouts) that is exactly the robot's own root count, far fewer than
the generic 24/156/216/140/40 per subset, and no path runs into the degenerate sets; on generic
designs the paths are shorter.

Start systems are cached on disk, one file per geometry, under
``$XDG_CACHE_HOME/cablestatics/start-systems`` (``~/.cache/...`` when the variable is unset),
named by the geometry's key and the format version. A file of another version, of another
geometry, or that cannot be read is never used: it is computed again. Files are written to a
temporary file and renamed into place, so two processes preparing the same robot at once both
leave a complete file.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from os import PathLike
from pathlib import Path
from typing import Any

from . import _core
from ._shared import options as _options
from ._shared.atomic import atomic_write_text
from .errors import InputError, MethodError
from .robot import Robot, require_robot

__all__ = ["VERSION", "StartSystem", "cache_dir", "cached", "load_start_system", "prepare"]

#: Version of the start systems' method and file format; files of another version are ignored.
VERSION: int = int(_core.START_SYSTEM_VERSION)


class StartSystem:
    """A robot's own start system, as :func:`prepare` returns it.

    Attributes
    ----------
    key : str
        Sixteen hexadecimal digits identifying the geometry it was prepared for (anchors,
        attach points relative to the centre of mass, gravity; not the lengths, names or
        weight).
    seed : int
        Seed of the preparation's random choices.
    paths : int
        Paths a solve tracks from it (the sum of the root counts).
    source : str
        Where it came from: ``"prepared"`` (computed now), ``"cache"`` or ``"file"``.

    Examples
    --------
    >>> import cablestatics as cs
    >>> start = cs.prepare(cs.example("table3"), cache=False)
    >>> [(sub["taut"], sub["solutions"]) for sub in start.subsets]
    [([0, 1, 2], 156), ([0, 1], 24), ([0, 2], 24), ([1, 2], 24)]
    >>> start.paths, start.matches(cs.example("table3"))
    (228, True)
    """

    def __init__(self, native: Any, source: str) -> None:
        self._native = native
        self.source = source

    @property
    def key(self) -> str:
        return str(self._native.key)

    @property
    def seed(self) -> int:
        return int(self._native.seed)

    @property
    def n_cables(self) -> int:
        return int(self._native.n_cables)

    @property
    def paths(self) -> int:
        return int(self._native.paths)

    @property
    def subsets(self) -> list[dict[str, Any]]:
        """One dict per taut subset: ``taut`` (cable indices), ``solutions`` (its root count,
        the paths a solve tracks), and what the preparation did: ``generic`` (the generic start
        solutions tracked to the base point, counted by status: ``paths``, ``finite``,
        ``singular``, ``at_infinity``, ``failed``), ``seeds`` (distinct regular endpoints),
        ``loops`` (monodromy loops in the lengths), ``history`` (known solutions after each
        loop; the last ones equal: the completeness check), ``dropped`` (seeds no loop reached
        again), ``loop_failures`` and ``seconds``."""
        return list(self._native.subsets())

    def matches(self, robot: Robot) -> bool:
        """Whether it was prepared for exactly the geometry of ``robot``."""
        require_robot(robot)
        return bool(self._native.matches(robot._native))

    def to_text(self) -> str:
        """The text form, as :meth:`save` writes it."""
        return str(self._native.to_text())

    def save(self, path: str | PathLike[str]) -> Path:
        """Write the start system to ``path`` (atomically) and return the path."""
        target = Path(path)
        atomic_write_text(target, self.to_text())
        return target

    def to_dict(self) -> dict[str, Any]:
        """A summary as plain data: ``key``, ``version``, ``seed``, ``source``, ``paths`` and
        ``subsets`` (as :attr:`subsets`); this is what ``cablestatics prepare --json`` prints."""
        return {
            "key": self.key,
            "version": VERSION,
            "seed": self.seed,
            "source": self.source,
            "paths": self.paths,
            "subsets": self.subsets,
        }

    def _summary(self) -> dict[str, Any]:
        """What a solve report says of the start system it used."""
        return {"key": self.key, "version": VERSION, "source": self.source, "paths": self.paths}

    def __repr__(self) -> str:
        counts = ", ".join(
            "{" + ",".join(str(i + 1) for i in s["taut"]) + f"}}: {s['solutions']}"
            for s in self.subsets[:6]
        )
        more = ", ..." if len(self.subsets) > 6 else ""
        return (
            f"StartSystem(key={self.key!r}, {len(self.subsets)} subsets, {self.paths} paths:"
            f" {counts}{more})"
        )


def cache_dir() -> Path:
    """The directory of cached start systems: ``$XDG_CACHE_HOME/cablestatics/start-systems``,
    or ``~/.cache/cablestatics/start-systems`` when ``XDG_CACHE_HOME`` is unset or empty.

    Examples
    --------
    >>> cache_dir().parts[-2:]
    ('cablestatics', 'start-systems')
    """
    base = os.environ.get("XDG_CACHE_HOME") or ""
    root = Path(base) if base else Path.home() / ".cache"
    return root / "cablestatics" / "start-systems"


def _cache_file(key: str) -> Path:
    return cache_dir() / f"{key}-v{VERSION}.txt"


def _key(robot: Robot) -> str:
    return str(robot._native.geometry_key)


def load_start_system(path: str | PathLike[str]) -> StartSystem:
    """Read a start system written by :meth:`StartSystem.save` or ``cablestatics prepare -o``.

    Raises
    ------
    InputError
        If the file cannot be read, is not a start system, is of another version, or is
        malformed (the message names the file and the line).
    """
    target = Path(path)
    try:
        text = target.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        reason = exc.strerror if isinstance(exc, OSError) and exc.strerror else "cannot read"
        raise InputError(f"{target}: {reason.lower()}") from None
    try:
        native = _core.NativeStartSystem.from_text(text)
    except InputError as exc:
        raise InputError(f"{target}: {exc}") from None
    return StartSystem(native, "file")


def cached(robot: Robot) -> StartSystem | None:
    """The cached start system of ``robot``'s geometry, or None when there is none (or the
    file is unreadable, of another version, or of another geometry)."""
    path = _cache_file(_key(robot))
    if not path.is_file():
        return None
    try:
        start = load_start_system(path)
    except InputError:
        return None
    if not start.matches(robot):
        return None
    start.source = "cache"
    return start


def _store(start: StartSystem) -> None:
    """Write ``start`` into the cache; a cache that cannot be written is skipped silently (the
    solve does not depend on it)."""
    path = _cache_file(start.key)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        start.save(path)
    except OSError:
        pass


def prepare(
    robot: Robot,
    *,
    seed: int = 0,
    threads: int = 0,
    progress: bool | Callable[[int, int], None] | None = None,
    timeout: float | None = None,
    cache: bool = True,
) -> StartSystem:
    """Compute the start system of ``robot``'s geometry (its lengths play no role).

    Parameters
    ----------
    robot : Robot
        The robot.
    seed : int, default 0
        Seed of the random base point and loops.
    threads : int, default 0
        Worker threads (0: every core). The start system does not depend on it.
    progress : bool or callable, optional
        As in :func:`cablestatics.solve`, counting prepared subsets.
    timeout : float, optional
        Wall-clock budget in seconds; a preparation cut short raises :class:`MethodError`.
    cache : bool, default True
        Store the result in the cache (:func:`cache_dir`), where :func:`cablestatics.solve`
        finds it.

    Returns
    -------
    StartSystem

    Examples
    --------
    >>> import cablestatics as cs
    >>> robot = cs.example("table3")
    >>> cs.prepare(robot, cache=False).paths
    228
    """
    require_robot(robot)
    callback, bar = _options.progress(progress, "preparing", unit="subsets")
    try:
        native = _core.prepare(
            robot._native,
            seed=_options.seed(seed),
            threads=_options.threads(threads),
            progress=callback,
            timeout=_options.timeout(timeout),
        )
    finally:
        if bar is not None:
            bar.close()
    start = StartSystem(native, "prepared")
    if cache:
        _store(start)
    return start


def resolve(
    robot: Robot,
    start_system: StartSystem | str | PathLike[str] | None,
    use_own: bool,
    *,
    timeout: float | None = None,
    **options: Any,
) -> StartSystem | None:
    """The start system a homotopy solve of ``robot`` uses: ``start_system`` if given (a
    :class:`StartSystem` or a file); else, with ``use_own``, the cached one or a new one
    (cached); else None (the generic start solutions).

    With a ``timeout`` (seconds), a new preparation gets at most that long; one that cannot
    finish in time is given up, and the solve uses the generic start solutions (None).

    Raises
    ------
    InputError
        If the given start system was prepared for another geometry, or its file is unusable.
    """
    if start_system is not None:
        start = (
            start_system
            if isinstance(start_system, StartSystem)
            else load_start_system(start_system)
        )
        if not start.matches(robot):
            raise InputError(
                f"the start system {start.key} was prepared for another geometry than"
                f" {robot.name!r} (anchors, attach points, centre of mass or gravity differ)"
            )
        return start
    if not use_own:
        return None
    found = cached(robot)
    if found is not None:
        return found
    if timeout is None:
        return prepare(robot, **options)
    try:
        return prepare(robot, timeout=timeout, **options)
    except MethodError:
        return None


#: Generic number of solutions of the m-m system (the paths of a subset without a start system).
GENERIC_PATHS = {2: 24, 3: 156, 4: 216, 5: 140, 6: 40}

#: Rough cost of one path on one core, seconds: from the generic start solutions (of a robot
#: whose design is special, many paths end at infinity and cost more), and from a robot's own
#: start system (docs/benchmarks.md).
SECONDS_PER_GENERIC_PATH = 1e-3
SECONDS_PER_PREPARED_PATH = 1.5e-4


def plan(robot: Robot, start: StartSystem | None, threads: int) -> tuple[int, int, float]:
    """The taut subsets a homotopy solve of ``robot`` tracks, its paths, and a rough estimate of
    its wall time in seconds on ``threads`` threads (0: every core): from ``start`` when given,
    else from the generic start solutions."""
    subsets = [list(t) for t in _core.homotopy_subsets(robot._native)]
    cores = threads or os.cpu_count() or 1
    own = {} if start is None else {tuple(s["taut"]): s["solutions"] for s in start.subsets}
    generic = sum(GENERIC_PATHS[len(t)] for t in subsets if tuple(t) not in own)
    prepared = sum(own.values())
    seconds = (generic * SECONDS_PER_GENERIC_PATH + prepared * SECONDS_PER_PREPARED_PATH) / cores
    return len(subsets), generic + prepared, seconds


def preparation_estimate(robot: Robot, threads: int) -> tuple[int, int, float]:
    """The taut subsets :func:`prepare` handles, the generic paths it tracks first, and a rough
    estimate of its wall time in seconds (the generic paths, plus a third for the loops)."""
    subsets, paths, seconds = plan(robot, None, threads)
    return subsets, paths, 1.3 * seconds
