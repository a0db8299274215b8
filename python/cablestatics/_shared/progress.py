"""A progress bar for long solves, shown only once a solve has run for about a second."""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import Any

__all__ = ["DelayedBar"]


class DelayedBar:
    """A ``(done, total)`` callback that draws a rich progress bar on stderr after ``delay``
    seconds, and removes it when the work is done. Nothing is drawn when stderr is neither a
    terminal nor a notebook (a pipe or a file would only receive a blank line).

    Parameters
    ----------
    description : str
        Text in front of the bar.
    delay : float, default 1.0
        Seconds before the bar appears; solves that end sooner print nothing.
    unit : str, default "paths"
        What is counted, shown after the counts.
    rate : bool, default False
        Also show how many are done per second.

    Examples
    --------
    >>> bar = DelayedBar("tracking", delay=3600.0)
    >>> bar(10, 100); bar(100, 100)   # finished before the delay: nothing is drawn
    >>> bar.shown
    False
    """

    def __init__(
        self, description: str, delay: float = 1.0, unit: str = "paths", rate: bool = False
    ) -> None:
        self.description = description
        self.rate = rate
        self.delay = delay
        self.unit = unit
        self.start = time.monotonic()
        self.shown = False
        self._progress: Any = None
        self._task: Any = None
        self._off = False

    def __call__(self, done: int, total: int) -> None:
        if self._progress is None:
            if self._off or done >= total or time.monotonic() - self.start < self.delay:
                return
            from rich.console import Console
            from rich.progress import (
                BarColumn,
                MofNCompleteColumn,
                Progress,
                TimeElapsedColumn,
                TimeRemainingColumn,
            )

            console = Console(stderr=True)
            if not (console.is_terminal or console.is_jupyter):
                self._off = True
                return
            columns: list[Any] = [
                "[progress.description]{task.description}",
                BarColumn(),
                MofNCompleteColumn(),
                self.unit,
            ]
            if self.rate:
                columns.append(_rate_column(self.unit))
            columns += [TimeElapsedColumn(), TimeRemainingColumn()]
            self._progress = Progress(*columns, console=console, transient=True)
            self._progress.start()
            self._task = self._progress.add_task(self.description, total=total)
            self.shown = True
        self._progress.update(self._task, completed=done, total=total)
        if done >= total:
            self.close()

    def close(self) -> None:
        """Remove the bar, if it is shown."""
        if self._progress is not None:
            self._progress.stop()
            self._progress = None


def _rate_column(unit: str) -> Any:
    """A rich progress column: how many are done per second (rich is imported only here)."""
    from rich.progress import ProgressColumn
    from rich.text import Text

    class RateColumn(ProgressColumn):
        def render(self, task: Any) -> Text:
            speed = task.finished_speed or task.speed
            return Text("" if speed is None else f"{speed:.3g} {unit}/s")

    return RateColumn()


ProgressCallback = Callable[[int, int], None]
