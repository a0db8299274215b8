"""``cs.solve(robot, lengths=(k, n))``: many length vectors in one call, each result what a
separate solve gives, one progress count for all, one DataFrame."""

from __future__ import annotations

import json

import numpy as np
import pytest

import cablestatics as cs


def _without_times(data: dict) -> dict:
    """The JSON of a solve without what depends on the clock and the cache."""
    report = dict(data["report"])
    report.pop("seconds")
    report.pop("start_system", None)
    if "subsets" in report:
        report["subsets"] = [
            {k: v for k, v in s.items() if k != "seconds"} for s in report["subsets"]
        ]
    return {**data, "report": report}


def _lengths(robot: cs.Robot, k: int) -> np.ndarray:
    rng = np.random.default_rng(7)
    assert robot.lengths is not None
    return robot.lengths * (1.0 + 0.02 * rng.standard_normal((k, robot.n_cables)))


@pytest.mark.parametrize("name", ["table3", "fig4", "skycam4"])
def test_a_batch_equals_separate_solves(name):
    robot = cs.example(name)
    lengths = _lengths(robot, 4)
    batch = cs.solve(robot, lengths=lengths, all=True, progress=False, prepare=False)
    assert isinstance(batch, cs.SolveResults) and len(batch) == 4 and batch.complete
    for row, result in zip(lengths, batch, strict=True):
        alone = cs.solve(robot, lengths=row, all=True, progress=False, prepare=False)
        assert isinstance(alone, cs.SolveResult)
        assert np.array_equal(result.lengths, row)
        assert json.dumps(_without_times(result.to_dict()), sort_keys=True) == json.dumps(
            _without_times(alone.to_dict()), sort_keys=True
        )


def test_one_length_vector_still_gives_one_result():
    robot = cs.example("table3")
    for lengths in ([7.5, 10, 9.5], np.array([7.5, 10, 9.5]), None):
        assert isinstance(cs.solve(robot, lengths=lengths, progress=False), cs.SolveResult)
    one_row = cs.solve(robot, lengths=[[7.5, 10, 9.5]], progress=False)
    assert isinstance(one_row, cs.SolveResults) and len(one_row) == 1


@pytest.mark.parametrize(
    ("lengths", "shape"),
    [
        (np.ones((2, 4)), r"\(2, 4\)"),
        (np.ones((0, 3)), r"\(0, 3\)"),
        (np.ones((2, 3, 1)), r"\(2, 3, 1\)"),
        ([1.0, 2.0], r"\(2,\)|shape"),
    ],
)
def test_lengths_of_a_wrong_shape_are_input_errors_naming_the_shape(lengths, shape):
    with pytest.raises(cs.InputError, match=shape):
        cs.solve(cs.example("table3"), lengths=lengths, progress=False)


def test_a_batch_reports_one_progress_for_all_its_paths():
    robot = cs.example("table3")
    calls: list[tuple[int, int]] = []
    cs.solve(
        robot,
        lengths=_lengths(robot, 3),
        prepare=False,
        progress=lambda d, t: calls.append((d, t)),
    )
    assert calls[-1] == (3 * 228, 3 * 228)
    assert {t for _, t in calls} == {3 * 228}
    assert [d for d, _ in calls] == sorted(d for d, _ in calls)


def test_a_batch_gives_one_dataframe_and_reads_back():
    pytest.importorskip("pandas")
    robot = cs.example("fig4")
    batch = cs.solve(robot, lengths=_lengths(robot, 3), progress=False)
    df = batch.to_dataframe()
    assert list(df.columns[:2]) == ["lengths_index", "taut"]
    assert len(df) == sum(len(r) for r in batch)
    for index, result in enumerate(batch):
        part = df[df["lengths_index"] == index].drop(columns="lengths_index")
        assert part.equals(result.to_dataframe())
    document = json.loads(json.dumps(batch.to_dict()))
    back = cs.load_result(document)
    assert isinstance(back, cs.SolveResults) and back.to_dict() == document


def test_a_timeout_bounds_the_whole_batch():
    robot = cs.example("cogiro8")
    lengths = np.tile(robot.lengths, (3, 1))
    batch = cs.solve(robot, lengths=lengths, timeout=0.5, prepare=False, progress=False)
    assert len(batch) == 3 and not batch.complete
    assert all(result.stopped == "timeout" for result in batch)


def test_ctrl_c_in_a_batch_keeps_the_solves_done_and_stops():
    robot = cs.example("cogiro8")
    calls: list[int] = []

    def stop(done: int, total: int) -> None:
        calls.append(done)
        if len(calls) == 3:
            raise KeyboardInterrupt

    lengths = np.tile(robot.lengths, (3, 1))
    with pytest.warns(cs.InterruptedWarning, match="0 of 3 length vectors solved"):
        batch = cs.solve(robot, lengths=lengths, progress=stop, prepare=False, threads=2)
    assert len(batch) == 1 and batch[0].stopped == "interrupted" and not batch.complete


def _equilibria(result: cs.SolveResult) -> list[tuple]:
    return [
        (tuple(eq.taut), tuple(eq.position.round(8)), tuple(eq.quaternion.round(8)), eq.stable)
        for eq in result
    ]


@pytest.mark.parametrize("name", ["table3", "eyelet4", "pulley3"])
def test_a_warm_batch_finds_the_equilibria_of_cold_solves_and_starts_warm(name):
    robot = cs.example(name)
    assert robot.lengths is not None
    walk = robot.lengths + np.outer(
        np.arange(6), 0.01 * np.resize([1.0, -0.6, 0.4, 0.8], robot.n_cables)
    )
    start = cs.prepare(robot, progress=False)
    options = {"all": True, "progress": False, "start_system": start}
    cold = cs.solve(robot, lengths=walk, **options)
    warm = cs.solve(robot, lengths=walk, warm_start=True, **options)
    for k, (a, b) in enumerate(zip(cold, warm, strict=True)):
        assert _equilibria(b) == _equilibria(a), k
        tracked = [s for s in b.report["subsets"] if s["paths"]]
        assert all(s["start"] == ("warm" if k else "robot") for s in tracked), k
        assert all(s["start"] == "robot" for s in a.report["subsets"] if s["paths"])


def test_a_warm_batch_without_the_robots_start_system_solves_cold():
    robot = cs.example("table3")
    walk = robot.lengths + np.outer(np.arange(3), [0.01, 0.0, -0.01])
    res = cs.solve(robot, lengths=walk, warm_start=True, prepare=False, progress=False)
    assert {s["start"] for r in res for s in r.report["subsets"] if s["paths"]} == {"generic"}
