"""The result objects as a user meets them: repr, to_dict, to_dataframe, arrays, notebook HTML."""

from __future__ import annotations

import dataclasses
import json
import math
import sys
from html.parser import HTMLParser

import numpy as np
import pytest

import cablestatics as cs
from cablestatics._shared.tables import html_table

# Table III, rows 1 and 6 of the paper (stable and unstable).
ROW1 = ([2.931333, 4.076890, 6.045191], [1, -3.355398, 0.542536, 1.711023])
ROW6 = ([3.024095, 4.730974, 3.301921], [1, 0.543433, -0.145506, 0.569622])

# docs/design.md, "Results": the keys of one equilibrium, in order, and of one subset's report.
EQUILIBRIUM_KEYS = [
    "number",
    "taut",
    "taut_names",
    "position",
    "quaternion",
    "tensions",
    "cable_lengths",
    "stability",
    "eigenvalues",
    "planar_stability",
    "feasible",
    "stable",
    "certified",
    "multiplicity",
    "family",
]
SUBSET_KEYS = {
    "taut",
    "taut_names",
    "paths",
    "finite",
    "real",
    "singular",
    "at_infinity",
    "failed",
    "seconds",
}


@pytest.fixture(scope="module")
def table3_all() -> cs.SolveResult:
    return cs.solve(cs.example("table3"), all=True, progress=False)


@pytest.fixture(scope="module")
def fig4_all() -> cs.SolveResult:
    return cs.solve(cs.example("fig4"), all=True)


@pytest.fixture(scope="module")
def inverse() -> cs.InverseResult:
    robot = cs.example("fig4")
    eq = cs.solve(robot).stable()[0]
    return cs.inverse_two_cable(robot, x=float(eq.plane_position[0]), z=eq.plane_position[1])


@pytest.fixture(scope="module")
def batch() -> cs.BatchStability:
    positions = np.array([ROW1[0], ROW6[0]])
    quaternions = np.array([ROW1[1], ROW6[1]])
    return cs.classify_batch(cs.example("table3"), positions, quaternions, [True, True, True])


def _strict_json(data: object) -> object:
    return json.loads(json.dumps(data, allow_nan=False))


# --- to_dict: the JSON of docs/design.md, "Results" ----------------------------------------


def test_solve_to_dict_is_the_design_json(table3_all):
    data = _strict_json(table3_all.to_dict())
    assert list(data) == ["kind", "robot", "lengths", "all", "equilibria", "report"]
    assert data["kind"] == "solve" and data["robot"] == table3_all.robot.to_dict()
    assert data["lengths"] == table3_all.lengths.tolist()
    assert len(data["equilibria"]) == len(table3_all) == data["report"]["equilibria"]
    for eq, d in zip(table3_all, data["equilibria"], strict=True):
        assert list(d)[: len(EQUILIBRIUM_KEYS)] == EQUILIBRIUM_KEYS
        assert d["taut"] == eq.taut and d["stability"] == eq.stability
        assert np.allclose(d["position"], eq.position) and np.allclose(d["tensions"], eq.tensions)
        assert d["certified"] is eq.certified and d["feasible"] is eq.feasible
    report = data["report"]
    assert {"seconds", "seed", "subsets"} <= set(report)
    for sub in report["subsets"]:
        assert SUBSET_KEYS <= set(sub)
        assert sub["finite"] + sub["singular"] + sub["at_infinity"] + sub["failed"] == sub["paths"]


def test_every_result_object_has_to_dict_and_its_own_repr(fig4_all, inverse, batch):
    robot = cs.example("fig4")
    objects = [
        fig4_all,
        fig4_all[0],
        cs.check(cs.example("table3"), cs.Pose(*ROW1)),
        inverse,
        batch,
        cs.Pose(*ROW1),
        cs.coupler_curves(robot)[0],
        cs.two_cable_frame(robot),
    ]
    for obj in objects:
        name = type(obj).__name__
        text = repr(obj)
        assert text.startswith(f"{name}("), text
        assert "array(" not in text  # no numpy dumps
        _strict_json(obj.to_dict())


def test_solution_family_to_dict_round_trips():
    family = cs.SolutionFamily("vertical line", "I", 0.5, 2.0, None, "parallel segments")
    assert _strict_json(family.to_dict()) == {
        "kind": "vertical line",
        "mode": "I",
        "theta": 0.5,
        "x": 2.0,
        "z": None,
        "description": "parallel segments",
    }
    assert cs.SolutionFamily(**family.to_dict()) == family


def test_coupler_and_frame_to_dict_hold_the_arrays():
    robot = cs.example("fig4")
    branch = cs.coupler_curves(robot, samples=64)[0]
    d = branch.to_dict()
    assert d["mode"] == "I"
    assert np.array_equal(d["theta"], branch.theta)
    assert np.array_equal(d["position"], branch.position)
    frame = cs.two_cable_frame(robot)
    fd = frame.to_dict()
    assert np.array_equal(fd["base_rotation"], frame.base_rotation)
    assert fd["rho"] == robot.lengths.tolist()


def test_batch_to_dict_matches_the_arrays(batch):
    d = _strict_json(batch.to_dict())
    assert (
        d["stability"] == batch.stability.tolist() == [">", "<"]
    )  # the paper: row 1 stable, row 6 not
    assert d["stable"] == batch.stable.tolist()
    assert d["min_eigenvalue"] == batch.min_eigenvalue.tolist()


# --- repr: short, with the counts ----------------------------------------------------------


def test_solve_repr_shows_counts_and_a_few_rows(table3_all):
    text = repr(table3_all)
    first = text.splitlines()[0]
    report = table3_all.report
    assert f"{report['equilibria']} equilibria, {report['feasible']} feasible" in first
    assert f"{report['stable']} stable" in first
    assert len(table3_all) > 20
    assert text.count("Equilibrium(") == 20
    assert f"... {len(table3_all) - 20} more" in text


def test_coupler_repr_is_short_however_many_points():
    branch = cs.coupler_curves(cs.example("fig4"), samples=4000)[0]
    assert len(branch.theta) > 4000
    assert f"{len(branch.theta)} points" in repr(branch) and len(repr(branch)) < 120


# --- arrays: ndarray everywhere, read-only -------------------------------------------------


def _array_fields(obj: object) -> list[str]:
    return [f.name for f in dataclasses.fields(obj) if "ndarray" in str(f.type)]  # type: ignore[arg-type]


def _assert_readonly_arrays(obj: object) -> int:
    checked = 0
    for name in _array_fields(obj):
        value = getattr(obj, name)
        if value is None:
            assert "None" in str(next(f.type for f in dataclasses.fields(obj) if f.name == name))
            continue
        assert isinstance(value, np.ndarray), f"{type(obj).__name__}.{name}"
        assert not value.flags.writeable, f"{type(obj).__name__}.{name} is writeable"
        with pytest.raises(ValueError):
            value.flat[0] = 0
        checked += 1
    return checked


def test_every_array_attribute_is_a_readonly_ndarray(table3_all, fig4_all, inverse, batch):
    robot = cs.example("fig4")
    objects = [
        *table3_all,
        *fig4_all,
        *inverse,
        table3_all,
        batch,
        cs.Pose(*ROW1),
        *cs.coupler_curves(robot, samples=64),
        cs.two_cable_frame(robot),
    ]
    checked = sum(_assert_readonly_arrays(obj) for obj in objects)
    assert checked > 100
    pose = cs.Pose(*ROW1)
    for arr in (pose.rotation_matrix, pose.euler_parameters):
        assert isinstance(arr, np.ndarray) and not arr.flags.writeable
    assert isinstance(batch.stability, np.ndarray)


# --- to_dataframe ---------------------------------------------------------------------------


def test_solve_dataframe_rows_are_the_equilibria(table3_all):
    pytest.importorskip("pandas")
    df = table3_all.to_dataframe()
    assert len(df) == len(table3_all) and list(df.index) == list(range(len(table3_all)))
    names = table3_all.robot.names
    assert [f"tau_{n}" for n in names] == [c for c in df.columns if c.startswith("tau_")]
    assert "mode" not in df.columns
    for k, eq in enumerate(table3_all):
        row = df.loc[k]
        assert row["taut"] == ",".join(names[i] for i in eq.taut)
        assert np.allclose(row[["x", "y", "z"]].to_numpy(float), eq.position)
        assert np.allclose(row[["qw", "qx", "qy", "qz"]].to_numpy(float), eq.quaternion)
        assert np.allclose(row[[f"tau_{n}" for n in names]].to_numpy(float), eq.tensions)
        assert row["stability"] == eq.stability and bool(row["stable"]) is eq.stable
        if eq.eigenvalues.size:
            assert row["min_eigenvalue"] == eq.eigenvalues.min()
    assert int(df["stable"].sum()) == len(table3_all.stable())
    assert int(df["feasible"].sum()) == len(table3_all.feasible())


def test_two_cable_dataframe_has_the_mode_and_the_plane(fig4_all):
    pytest.importorskip("pandas")
    df = fig4_all.to_dataframe()
    for k, eq in enumerate(fig4_all):
        assert df.loc[k, "mode"] == eq.mode
        if eq.plane_position is not None:
            assert df.loc[k, "plane_x"] == eq.plane_position[0]
            assert df.loc[k, "plane_z"] == eq.plane_position[1]


def test_inverse_dataframe_has_the_lengths(inverse):
    pytest.importorskip("pandas")
    df = inverse.to_dataframe()
    assert len(df) == len(inverse) > 0
    for k, eq in enumerate(inverse):
        assert np.allclose(df.loc[k, ["rho_1", "rho_2"]].to_numpy(float), eq.cable_lengths)


def test_batch_dataframe_matches_the_arrays(batch):
    pytest.importorskip("pandas")
    df = batch.to_dataframe()
    assert df["stability"].tolist() == batch.stability.tolist()
    assert df["code"].tolist() == batch.code.tolist()
    assert df["residual"].tolist() == batch.residual.tolist()


def test_dataframe_without_pandas_says_how_to_install(monkeypatch, fig4_all, batch, inverse):
    monkeypatch.setitem(sys.modules, "pandas", None)  # makes `import pandas` fail
    for result in (fig4_all, batch, inverse):
        with pytest.raises(ImportError, match=r"pip install pandas"):
            result.to_dataframe()


# --- notebooks -------------------------------------------------------------------------------


class _Cells(HTMLParser):
    def __init__(self) -> None:
        super().__init__()
        self.rows: list[list[str]] = []
        self.title = ""
        self._in: str | None = None

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        if tag == "tr":
            self.rows.append([])
        elif tag in ("td", "th", "b"):
            self._in = tag
            if tag != "b":
                self.rows[-1].append("")

    def handle_endtag(self, tag: str) -> None:
        self._in = None

    def handle_data(self, data: str) -> None:
        if self._in == "b":
            self.title += data
        elif self._in in ("td", "th"):
            self.rows[-1][-1] += data


def test_solve_html_is_a_table_of_the_equilibria(table3_all):
    parser = _Cells()
    parser.feed(table3_all._repr_html_())
    assert parser.title == table3_all._summary()
    header, *body = parser.rows
    assert header[:3] == ["k", "taut", "x"]
    assert len(body) == len(table3_all)  # 40 rows, under the limit of 50
    for cells, eq in zip(body, table3_all, strict=True):
        row = dict(zip(header, cells, strict=True))
        assert math.isclose(float(row["x"]), eq.position[0], rel_tol=1e-5, abs_tol=1e-9)
        assert row["stability"] == eq.stability


def test_html_tables_stop_at_their_limit():
    parser = _Cells()
    parser.feed(html_table("t", [{"a": float(k)} for k in range(60)], limit=50))
    assert len(parser.rows) == 1 + 50 + 1 and parser.rows[-1] == ["... 10 more"]


def test_inverse_and_batch_html(inverse, batch):
    parser = _Cells()
    parser.feed(inverse._repr_html_())
    assert len(parser.rows) == 1 + len(inverse) and "rho_1" in parser.rows[0]
    parser = _Cells()
    parser.feed(batch._repr_html_())
    assert {row[1]: int(row[2]) for row in parser.rows[1:]} == batch.counts()


def test_check_and_equilibrium_html_list_every_cable(fig4_all):
    for result in (cs.check(cs.example("table3"), cs.Pose(*ROW1)), fig4_all[0]):
        parser = _Cells()
        parser.feed(result._repr_html_())
        header, *body = parser.rows
        assert header == ["k", "cable", "distance", "length", "taut", "tension"]
        assert [row[1] for row in body] == list(result.cable_names)
        for i, row in enumerate(body):
            assert row[4] == str(i in result.taut)
            assert math.isclose(float(row[5]), result.tensions[i], rel_tol=1e-5, abs_tol=1e-9)
        assert parser.title.startswith(type(result).__name__ + "(")
