"""The 3D HTML page of an atlas (``viz/atlas_html.py``): its traces hold exactly the grid points
they name, coloured by the smallest tension; flat grids; what is not an atlas; the
``plot-atlas -o FILE.html`` command; and the scene as a headless Chromium renders it.

The atlases are real ones, of Table III over cable lengths: a band of lengths there has two
stable poses, so the ambiguous points are the solver's, not made up. Failed paths do not happen
on these grids, so one test marks a few points of a copy as failed (and one as not computed).
"""

from __future__ import annotations

import json
import re

import numpy as np
import pytest

import cablestatics as cs

xr = pytest.importorskip("xarray")
pytest.importorskip("distributed")
pytest.importorskip("plotly")

from test_html import near, screenshot  # noqa: E402  (the headless Chromium of the HTML view)

from cablestatics.viz.atlas_html import (  # noqa: E402
    AMBIGUOUS_COLOR,
    atlas_figure_spec,
    write_atlas_html,
)

DIMS = ("length_1", "length_2", "length_3")


@pytest.fixture(scope="module")
def store(tmp_path_factory):
    """Table III over the lengths of its three cables, 4 x 4 x 3 points, five of them with
    two stable poses."""
    path = tmp_path_factory.mktemp("atlas") / "lengths.zarr"
    robot = cs.example("table3")
    cs.atlas(robot, lengths="7.2:8.2:4,9.6:10.6:4,9.3:9.7:3", store=path, workers=1, progress=False)
    return path


@pytest.fixture
def atlas(store):
    return xr.open_zarr(store, consolidated=False).load()


def trace(spec: dict, meta: str) -> dict:
    (found,) = [t for t in spec["data"] if t["meta"] == meta]
    return found


def drawn(t: dict) -> set[tuple[float, ...]]:
    return {tuple(round(v, 9) for v in p) for p in zip(t["x"], t["y"], t["z"], strict=True)}


def where(ds, mask, dims=DIMS) -> set[tuple[float, ...]]:
    """The grid points (coordinates, padded with 0 to three) where ``mask`` holds."""
    mask = mask.transpose(*dims).values
    coords = [ds[d].values for d in dims]
    return {
        tuple(round(float(c[i]), 9) for c, i in zip(coords, index, strict=True))
        + (0.0,) * (3 - len(dims))
        for index in np.argwhere(mask)
    }


def test_the_traces_hold_exactly_the_points_they_name(atlas):
    ds = atlas.copy(deep=True)
    failed, stable = ds["n_failed"].values, ds["n_stable"].values
    failed[0, 1, 2], failed[3, 3, 0] = 1, 2  # paths failed there
    stable[1, 2, 1] = 0  # no stable equilibrium there
    stable[2, 0, 0] = -1  # not computed
    spec = atlas_figure_spec(ds)
    assert [t["meta"] for t in spec["data"]] == ["stable", "ambiguous", "failed", "no stable"]
    n_stable = ds["n_stable"]
    assert len(where(ds, n_stable >= 2)) == 5  # the solver's, on this grid
    assert drawn(trace(spec, "stable")) == where(ds, n_stable >= 1)
    assert drawn(trace(spec, "ambiguous")) == where(ds, n_stable >= 2)
    assert drawn(trace(spec, "failed")) == where(ds, ds["n_failed"] > 0)
    assert drawn(trace(spec, "no stable")) == where(ds, n_stable == 0)
    assert trace(spec, "no stable")["visible"] == "legendonly"
    assert all(trace(spec, m)["visible"] is True for m in ("stable", "ambiguous", "failed"))
    assert trace(spec, "ambiguous")["name"].startswith("ambiguous: two or more stable poses")
    assert trace(spec, "failed")["marker"]["symbol"] == "cross"
    # Each point's counts ride along for its hover text.
    for t in spec["data"]:
        for x, y, z, row in zip(t["x"], t["y"], t["z"], t["customdata"], strict=True):
            at = ds.sel(length_1=x, length_2=y, length_3=z)
            names = ("n_stable", "n_solutions", "n_feasible", "n_failed")
            assert row[:4] == [int(at[name]) for name in names]
    title = spec["layout"]["title"]["text"]
    assert title.startswith("Atlas of Table III 3-3 robot over lengths")
    assert "48 points: 46 with a stable equilibrium, 5 with two or more" in title
    assert "2 with failed paths, 1 not computed" in title


def test_the_colours_are_the_smallest_tension_of_the_first_stable_equilibrium(atlas):
    spec = atlas_figure_spec(atlas)
    stable = trace(spec, "stable")
    expected = [
        float(atlas["stable_min_tension"].sel(length_1=x, length_2=y, length_3=z, stable=0))
        for x, y, z in zip(stable["x"], stable["y"], stable["z"], strict=True)
    ]
    marker = stable["marker"]
    assert marker["color"] == expected and len(expected) == 48
    assert [row[4] for row in stable["customdata"]] == expected
    assert (marker["cmin"], marker["cmax"]) == (min(expected), max(expected))
    assert marker["showscale"] and marker["colorbar"]["title"]["text"].endswith("[N]")
    scene = spec["layout"]["scene"]
    titles = [scene[f"{a}axis"]["title"]["text"] for a in "xyz"]
    assert titles == ["length of cable 1 [m]", "length of cable 2 [m]", "length of cable 3 [m]"]
    # The axes reach half a step beyond the grid's ends.
    assert scene["xaxis"]["range"] == pytest.approx([7.2 - 1 / 6, 8.2 + 1 / 6])


def test_a_grid_of_two_varied_lengths_draws_a_flat_layer_and_one_a_line(tmp_path, atlas):
    robot = cs.example("table3")
    flat = cs.atlas(robot, lengths="7.2:8.2:4,9.6:10.6:4,9.5", workers=1, progress=False)
    assert list(json.loads(flat.attrs["grid"])["dims"]) == ["length_1", "length_2"]
    spec = atlas_figure_spec(flat)
    dims = ("length_1", "length_2")
    assert drawn(trace(spec, "stable")) == where(flat, flat["n_stable"] >= 1, dims)
    assert drawn(trace(spec, "ambiguous")) == where(flat, flat["n_stable"] >= 2, dims)
    assert trace(spec, "ambiguous")["x"]  # two stable poses on this layer too
    scene = spec["layout"]["scene"]
    assert scene["zaxis"]["visible"] is False
    assert scene["xaxis"]["title"]["text"] == "length of cable 1 [m]"
    assert scene["camera"]["up"] == {"x": 0.0, "y": 0.0, "z": 1.0}  # the layer seen from above
    # One varied length of three: a line along it, the two others flat at their one value.
    line = atlas.isel(length_2=[1], length_3=[2])
    spec = atlas_figure_spec(line)
    stable = trace(spec, "stable")
    assert stable["x"] == atlas["length_1"].values.tolist()
    assert set(stable["y"]) == {float(atlas["length_2"][1])}
    assert set(stable["z"]) == {float(atlas["length_3"][2])}
    assert spec["layout"]["scene"]["zaxis"]["tickvals"] == [float(atlas["length_3"][2])]
    assert write_atlas_html(flat, tmp_path / "flat.html").stat().st_size < 100_000


def test_what_is_not_an_atlas_is_refused(atlas, tmp_path, runner):
    with pytest.raises(cs.InputError, match="not an atlas: the dataset has no grid attribute"):
        atlas_figure_spec(xr.Dataset())
    with pytest.raises(cs.InputError, match="not an atlas: the dataset has no n_failed"):
        atlas_figure_spec(atlas.drop_vars("n_failed"))
    four = atlas.expand_dims(extra=[0.0, 1.0])
    grid = json.loads(atlas.attrs["grid"])
    four.attrs["grid"] = json.dumps(dict(grid, dims=[*grid["dims"], "extra"]))
    with pytest.raises(cs.InputError, match="varied along 4 dimensions"):
        atlas_figure_spec(four)
    other = tmp_path / "other.zarr"
    xr.Dataset({"n_stable": ("x", np.arange(3))}).to_zarr(other, consolidated=False)
    page = tmp_path / "page.html"
    code, _, err = runner(["plot-atlas", str(other), "-o", str(page)])
    assert (code, err) == (2, f"error: {other}: not an atlas store (no grid attribute)\n")
    assert not page.exists()


def test_the_command_writes_the_page_and_plotly_beside_it(store, tmp_path, runner):
    import plotly

    page = tmp_path / "volume.html"
    code, out, err = runner(["plot-atlas", str(store), "-o", str(page)])
    assert code == 0, err
    assert out == f"wrote {page}\n"
    text = page.read_text(encoding="utf-8")
    sources = re.findall(r"<script[^>]*\bsrc\s*=\s*[\"']([^\"']+)", text, flags=re.IGNORECASE)
    assert sources == [f"plotly-{plotly.__version__}.min.js"]
    assert (tmp_path / sources[0]).stat().st_size > 1_000_000
    assert "Plotly.newPlot" in text and "Table III 3-3 robot" in text
    assert len(text) < 60_000  # the library is beside the page, not in it
    code, _, err = runner(["plot-atlas", str(store), "-o", str(tmp_path / "no" / "a.html")])
    assert (code, err) == (2, f"error: -o: directory {tmp_path / 'no'} does not exist\n")


def test_chromium_renders_the_stable_volume_with_its_ambiguous_points(store, tmp_path):
    ds = xr.open_zarr(store, consolidated=False)
    assert int((ds["n_stable"] >= 2).sum()) > 0
    page = write_atlas_html(ds, tmp_path / "volume.html")
    img = screenshot(page, tmp_path / "volume.png")
    spec = atlas_figure_spec(ds)
    left, right = (int(v * 1200) for v in spec["layout"]["scene"]["domain"]["x"])
    scene = img[:, left:right]
    background = np.all(scene >= 240, axis=-1)
    assert 1.0 - background.mean() > 0.04  # the points and the axes' panes are drawn
    assert len(np.unique(scene.reshape(-1, 3), axis=0)) > 300
    # The orange rings of the five ambiguous points (the legend's sample is left of the scene).
    assert near(scene, AMBIGUOUS_COLOR, tol=30).sum() > 5 * 40
    # The tension colours: the lowest and the highest of the scale (viridis's ends).
    assert near(scene, "#440154", tol=40).sum() > 40
    assert near(scene, "#fde725", tol=40).sum() > 40
