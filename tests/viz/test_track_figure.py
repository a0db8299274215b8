"""The figure of a tracked equilibrium (``cablestatics.viz.track``): substeps drawn, event
labels apart, every quantity labelled with its unit and the margin explained."""

from __future__ import annotations

import dataclasses
import itertools

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt
import numpy as np
from clirun import run_runner

import cablestatics as cs
from cablestatics.track import TrackEvent, TrackResult

TRAJECTORY = "table3-slack-fold"


def tracked(substeps: bool = False) -> TrackResult:
    robot, times, lengths = cs.example_trajectory(TRAJECTORY)
    return cs.track(robot, lengths, times, start=0, substeps=substeps, progress=False)


def event_boxes(fig) -> list:
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    return [
        t.get_window_extent(renderer)
        for ax in fig.axes
        for t in ax.texts
        if any(word in t.get_text() for word in ("slack", "taut", "stability", "fold"))
    ]


def overlap(a, b) -> float:
    width = min(a.x1, b.x1) - max(a.x0, b.x0)
    height = min(a.y1, b.y1) - max(a.y0, b.y0)
    return max(width, 0.0) * max(height, 0.0)


def test_event_labels_close_in_time_do_not_overlap():
    res = tracked()
    # Four events within 2 % of the duration, one near the right edge.
    times = [1.0, 1.02, 1.05, 1.08, 3.98]
    kinds = ["slack", "stability_lost", "taut", "stability_gained", "fold"]
    rows = [int(np.searchsorted(res.times, t)) for t in times]
    events = [
        TrackEvent(kind=k, time=t, cables=[0] if k in ("slack", "taut") else [], row=r, fall=None)
        for k, t, r in zip(kinds, times, rows, strict=True)
    ]
    fig = dataclasses.replace(res, events=events).plot()
    boxes = event_boxes(fig)
    assert len(boxes) == 5
    page = fig.bbox
    for a, b in itertools.combinations(boxes, 2):
        assert overlap(a, b) < 1.0
    for box in boxes:
        assert page.x0 <= box.x0 and box.x1 <= page.x1 and page.y0 <= box.y0 <= box.y1 <= page.y1
    plt.close(fig)


def test_units_and_the_margin_are_explained():
    fig = tracked().plot()
    tension, margin, position = fig.axes[1:]
    assert tension.get_ylabel() == "tension [N]"
    assert margin.get_ylabel() == "stability margin [N/m]"
    assert "smallest eigenvalue of the reduced Hessian" in margin.get_title(loc="left")
    assert position.get_ylabel() == "position of G [m]"
    assert position.get_xlabel() == "t [s]"
    plt.close(fig)
    data = cs.example("table3").to_dict()
    data["units"] = "mm"
    robot = cs.Robot.from_dict(data)
    _, times, lengths = cs.example_trajectory(TRAJECTORY)
    fig = cs.track(robot, lengths, times, start=0, progress=False).plot()
    assert fig.axes[3].get_ylabel() == "position of G [mm]"
    assert fig.axes[2].get_ylabel() == "stability margin [N/mm]"
    plt.close(fig)


def test_track_command_draws_the_substeps_by_default(tmp_path, monkeypatch):
    drawn: list[int] = []
    plot = TrackResult.plot

    def record(self, path=None, **options):
        drawn.append(len(self))
        return plot(self, path, **options)

    monkeypatch.setattr(TrackResult, "plot", record)
    csv, png = tmp_path / "s.csv", tmp_path / "s.png"
    code, _, err = run_runner(["track", "table3", TRAJECTORY, "-o", str(csv), "--plot", str(png)])
    assert code == 0, err
    rows = len(csv.read_text().splitlines()) - 1
    assert rows == len(tracked())  # the series: samples and events only
    assert drawn == [len(tracked(substeps=True))] and drawn[0] > 10 * rows
    assert png.read_bytes()[:4] == b"\x89PNG"
