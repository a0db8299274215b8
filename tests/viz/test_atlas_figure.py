"""Pictures of an atlas (``viz/atlas.py``): one column per slice, the ambiguous points where the
grid has two or more stable equilibria, and the command line's image and errors."""

from __future__ import annotations

import numpy as np
import pytest

import cablestatics as cs

xr = pytest.importorskip("xarray")
pytest.importorskip("distributed")

from cablestatics.viz.atlas import plot_atlas  # noqa: E402


@pytest.fixture(scope="module")
def lengths_store(tmp_path_factory):
    """Table III over lengths of cables 1 and 2, with a few points of two stable poses."""
    store = tmp_path_factory.mktemp("atlas") / "lengths.zarr"
    cs.atlas(cs.example("table3"), lengths="7.2:8.2:6,9.6:10.6:6,9.5", store=store, progress=False)
    return store


def test_the_ambiguous_points_are_drawn_where_two_stable_equilibria_share_the_lengths(
    lengths_store,
):
    ds = xr.open_zarr(lengths_store, consolidated=False)
    several = np.argwhere(ds["n_stable"].values > 1)
    assert len(several) > 0
    fig = plot_atlas(ds)
    top = fig.axes[0]
    (dots,) = [c for c in top.collections if c.get_label() == ">= 2 stable"]
    drawn = {tuple(np.round(p, 9)) for p in dots.get_offsets()}
    expected = {
        (round(float(ds["length_1"][i]), 9), round(float(ds["length_2"][j]), 9)) for i, j in several
    }
    assert drawn == expected
    image = top.get_images()[0].get_array()
    np.testing.assert_array_equal(image, ds["n_stable"].values.T)
    assert "failed paths" not in [c.get_label() for c in top.collections]


def test_a_positions_atlas_gets_a_column_per_slice():
    ds = cs.atlas(cs.example("marionet3"), positions="3:4.6:3,1.5:3:3,0.3:0.9:4", progress=False)
    fig = plot_atlas(ds, max_slices=3)
    panels = [ax for ax in fig.axes if ax.get_images()]
    assert len(panels) == 6
    titles = [ax.get_title() for ax in panels if ax.get_title()]
    assert titles == ["z = 0.3", "z = 0.7", "z = 0.9"]  # the ends and the middle, rounded
    assert panels[0].get_xlabel() == "x [m]" and panels[0].get_ylabel() == "y [m]"


def test_the_command_writes_an_image_and_refuses_what_is_not_an_atlas(
    lengths_store, tmp_path, runner
):
    out = tmp_path / "atlas.png"
    code, _, err = runner(["plot-atlas", str(lengths_store), "-o", str(out)])
    assert code == 0, err
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    code, _, err = runner(["plot-atlas", str(tmp_path / "none.zarr"), "-o", str(out)])
    assert code == 2 and err == f"error: {tmp_path / 'none.zarr'}: no atlas store there\n"
