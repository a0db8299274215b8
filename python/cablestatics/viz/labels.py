"""Labels that cover neither each other nor the axes' tick labels (matplotlib).

A label is a :class:`~matplotlib.text.Annotation` at a point with an offset in points.
:func:`place_labels` tries, for each label in turn, a list of offsets round its point and keeps
the first whose box, as the renderer measures it, meets no obstacle (tick labels, axis labels,
titles, markers) and no label placed before it; if every offset meets something, the one that
covers least. :class:`PointLabel3D` is such a label at a point of a 3D Axes: it follows the
point when the view turns.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np
from matplotlib.text import Annotation
from matplotlib.transforms import Bbox
from mpl_toolkits.mplot3d import proj3d

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.backend_bases import RendererBase
    from matplotlib.figure import Figure

__all__ = [
    "AROUND",
    "PointLabel3D",
    "around",
    "axes_obstacles",
    "covered",
    "marker_boxes",
    "place_labels",
]


def around(radius: float, turns: int = 8) -> list[tuple[float, float, str, str]]:
    """Offsets (points) on a circle of ``radius`` round a point, with the text's alignment
    that keeps it on the far side: ``(dx, dy, ha, va)``, starting up and to the right.

    Examples
    --------
    >>> [(round(dx), round(dy), ha, va) for dx, dy, ha, va in around(10.0, 4)]
    [(7, 7, 'left', 'bottom'), (-7, 7, 'right', 'bottom'), (-7, -7, 'right', 'top'), \
(7, -7, 'left', 'top')]
    """
    out = []
    for k in range(turns):
        angle = np.pi / 4 + 2 * np.pi * k / turns
        dx, dy = radius * np.cos(angle), radius * np.sin(angle)
        ha = "left" if dx > 0.3 * radius else "right" if dx < -0.3 * radius else "center"
        va = "bottom" if dy > 0.3 * radius else "top" if dy < -0.3 * radius else "center"
        out.append((float(dx), float(dy), ha, va))
    return out


#: Offsets tried by default: close to the point first, then farther out.
AROUND: tuple[tuple[float, float, str, str], ...] = tuple(
    around(4.0) + around(9.0, 12) + around(16.0, 16)
)


class PointLabel3D(Annotation):
    """A text at a point of a 3D Axes, offset in points, that follows the point as the view
    turns (matplotlib's own 3D text cannot be offset on the page)."""

    def __init__(self, text: str, point: Sequence[float], **kwargs: Any) -> None:
        kwargs.setdefault("textcoords", "offset points")
        kwargs.setdefault("xytext", (4.0, 4.0))
        kwargs.setdefault("annotation_clip", False)
        super().__init__(text, xy=(0.0, 0.0), xycoords="data", **kwargs)
        self.point = np.asarray(point, dtype=float)

    def follow(self) -> None:
        """Move the label's point to where the 3D point is drawn in the current view."""
        ax = self.axes
        if ax is None:
            return
        x, y, _ = proj3d.proj_transform(*self.point, ax.get_proj())
        self.xy = (float(x), float(y))

    def draw(self, renderer: RendererBase) -> None:
        self.follow()
        super().draw(renderer)


def covered(a: Bbox, b: Bbox) -> float:
    """The area (square pixels) of the overlap of two boxes.

    Examples
    --------
    >>> covered(Bbox([[0, 0], [2, 2]]), Bbox([[1, 1], [3, 3]]))
    1.0
    """
    width = float(min(a.x1, b.x1) - max(a.x0, b.x0))
    height = float(min(a.y1, b.y1) - max(a.y0, b.y0))
    return max(width, 0.0) * max(height, 0.0)


def axes_obstacles(axes: Iterable[Axes], renderer: RendererBase) -> list[Bbox]:
    """The boxes of the tick labels, axis labels and titles of ``axes``, as drawn."""
    boxes = []
    for ax in axes:
        texts = [ax.title, ax._left_title, ax._right_title]  # type: ignore[attr-defined]
        for axis in ax._axis_map.values():  # type: ignore[attr-defined]
            if not (ax.axison and axis.get_visible()):
                continue
            texts.append(axis.label)
            texts += [t for t in axis.get_ticklabels(which="both")]
        for text in texts:
            if text.get_visible() and text.get_text().strip():
                boxes.append(text.get_window_extent(renderer))
    return boxes


def marker_boxes(ax: Axes, points: np.ndarray, half: float = 4.0) -> list[Bbox]:
    """Boxes of ``half`` points round data ``points`` of ``ax`` (markers), in pixels; 3D
    points are projected with the current view."""
    points = np.asarray(points, dtype=float).reshape(len(points), -1)
    if points.shape[1] == 3:
        x, y, _ = proj3d.proj_transform(*points.T, ax.get_proj())
        points = np.column_stack([x, y])
    pixels = ax.transData.transform(points)
    size = half * ax.figure.dpi / 72.0
    return [Bbox([[px - size, py - size], [px + size, py + size]]) for px, py in pixels]


def place_labels(
    fig: Figure,
    labels: Sequence[Annotation],
    obstacles: Sequence[Bbox],
    candidates: Sequence[Sequence[tuple[float, float, str, str]]]
    | Sequence[tuple[float, float, str, str]] = AROUND,
    inside: Bbox | None = None,
) -> list[Bbox]:
    """Move each of ``labels`` to the first of its ``candidates`` offsets that covers no
    obstacle and no label placed before it (else to the one that covers least); return the
    boxes of the labels where they end, in pixels.

    ``candidates`` is one list of ``(dx, dy, ha, va)`` for every label, or a list per label.
    A label outside ``inside`` (a box in pixels) counts as covering the part outside. The
    figure must have been drawn (or laid out with ``fig.draw_without_rendering()``).
    """
    renderer = fig.canvas.get_renderer()  # type: ignore[attr-defined]
    per_label = (
        [candidates] * len(labels)
        if candidates and isinstance(candidates[0][0], int | float)
        else candidates
    )
    fixed = np.array([[b.x0, b.y0, b.x1, b.y1] for b in obstacles]).reshape(-1, 4)
    placed: list[Bbox] = []
    for label, options in zip(labels, per_label, strict=True):
        moved = np.array([[b.x0, b.y0, b.x1, b.y1] for b in placed]).reshape(-1, 4)
        boxes = np.vstack([fixed, moved])
        if isinstance(label, PointLabel3D):
            label.follow()
        best: tuple[float, tuple[float, float, str, str]] | None = None
        for option in options:
            dx, dy, ha, va = option  # type: ignore[misc]
            label.xyann = (dx, dy)
            label.set_horizontalalignment(ha)
            label.set_verticalalignment(va)
            box = label.get_window_extent(renderer)
            width = np.minimum(boxes[:, 2], box.x1) - np.maximum(boxes[:, 0], box.x0)
            height = np.minimum(boxes[:, 3], box.y1) - np.maximum(boxes[:, 1], box.y0)
            cost = float(np.sum(np.clip(width, 0.0, None) * np.clip(height, 0.0, None)))
            if inside is not None:
                cost += box.width * box.height - covered(box, inside)
            if best is None or cost < best[0] - 1e-9:
                best = (cost, option)  # type: ignore[assignment]
            if cost <= 0.0:
                break
        if best is not None:
            dx, dy, ha, va = best[1]
            label.xyann = (dx, dy)
            label.set_horizontalalignment(ha)
            label.set_verticalalignment(va)
        placed.append(label.get_window_extent(renderer))
    return placed
