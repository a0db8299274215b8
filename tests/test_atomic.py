"""Output files are written atomically: a write that fails half-way leaves the old file (or no
file) and no temporary file, through the helper and through every command that writes one."""

from __future__ import annotations

import os
import stat
from pathlib import Path

import pytest

from cablestatics._shared.atomic import atomic_path, atomic_write_text
from tests.clirun import run_runner


class HalfWrittenError(Exception):
    """Raised by a writer after it has written part of its output."""


def _names(folder: Path) -> list[str]:
    return sorted(p.name for p in folder.iterdir())


def test_a_complete_write_replaces_the_file_and_keeps_its_permissions(tmp_path):
    target = tmp_path / "out.txt"
    target.write_text("old")
    target.chmod(0o640)
    atomic_write_text(target, "new")
    assert target.read_text() == "new"
    assert stat.S_IMODE(target.stat().st_mode) == 0o640
    assert _names(tmp_path) == ["out.txt"]


def test_a_new_file_gets_the_default_permissions_not_the_temporary_files(tmp_path):
    umask = os.umask(0o022)
    try:
        atomic_write_text(tmp_path / "new.txt", "x")
    finally:
        os.umask(umask)
    assert stat.S_IMODE((tmp_path / "new.txt").stat().st_mode) == 0o644


@pytest.mark.parametrize("error", [HalfWrittenError, KeyboardInterrupt])
@pytest.mark.parametrize("existed", [True, False])
def test_a_write_that_raises_half_way_leaves_the_old_file_or_none(tmp_path, error, existed):
    target = tmp_path / "picture.png"
    if existed:
        target.write_bytes(b"old picture")
    with pytest.raises(error), atomic_path(target) as temporary:
        assert temporary.parent == tmp_path and temporary.suffix == ".png"
        temporary.write_bytes(b"half a pict")
        raise error()
    if existed:
        assert target.read_bytes() == b"old picture"
        assert _names(tmp_path) == ["picture.png"]
    else:
        assert _names(tmp_path) == []


def test_a_missing_directory_is_an_oserror_and_creates_nothing(tmp_path):
    with pytest.raises(OSError):
        atomic_write_text(tmp_path / "absent" / "out.txt", "x")
    assert _names(tmp_path) == []


def _failing_savefig(self, fname, *args, **kwargs):
    Path(fname).write_bytes(b"\x89PNG half")
    raise OSError(28, "No space left on device")


@pytest.mark.parametrize(
    "args",
    [
        ["plot", "fig4", "-o", "{out}.png"],
        ["view", "fig4", "--grid", "-o", "{out}.png"],
    ],
    ids=["plot", "view"],
)
def test_an_image_command_that_fails_half_way_leaves_no_partial_file(tmp_path, monkeypatch, args):
    import matplotlib.figure

    monkeypatch.setattr(matplotlib.figure.Figure, "savefig", _failing_savefig)
    out = tmp_path / "image"
    code, _, err = run_runner([a.format(out=out) for a in args])
    assert code == 2, err
    assert err.startswith("error: -o: cannot write") and "No space left" in err
    assert err.count("\n") == 1
    assert _names(tmp_path) == []


def test_an_image_command_that_fails_keeps_the_previous_image(tmp_path, monkeypatch):
    import matplotlib.figure

    out = tmp_path / "coupler.png"
    code, _, err = run_runner(["plot", "fig4", "-o", str(out)])
    assert code == 0, err
    before = out.read_bytes()
    assert before.startswith(b"\x89PNG")
    monkeypatch.setattr(matplotlib.figure.Figure, "savefig", _failing_savefig)
    code, _, err = run_runner(["plot", "fig4", "-o", str(out)])
    assert code == 2, err
    assert out.read_bytes() == before
    assert _names(tmp_path) == ["coupler.png"]


def test_an_interrupted_html_view_leaves_no_partial_file(tmp_path, monkeypatch):
    plotly = pytest.importorskip("plotly.graph_objects")

    def half(self, file, *args, **kwargs):
        Path(file).write_text("<html><head><script>")
        raise KeyboardInterrupt

    monkeypatch.setattr(plotly.Figure, "write_html", half)
    code, _, _ = run_runner(["view", "fig4", "--html", str(tmp_path / "view.html")])
    assert code != 0
    assert _names(tmp_path) == []


def test_a_mujoco_export_that_fails_half_way_leaves_no_partial_file(tmp_path, monkeypatch):
    def full_disk(fd):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(os, "fsync", full_disk)
    out = tmp_path / "robot.xml"
    code, _, err = run_runner(["export", "mujoco", "table3", "--position", "3,4,5", "-o", str(out)])
    assert code == 2, err
    assert "cannot write" in err and err.count("\n") == 1
    assert _names(tmp_path) == []
    monkeypatch.undo()
    code, _, err = run_runner(["export", "mujoco", "table3", "--position", "3,4,5", "-o", str(out)])
    assert code == 0, err
    assert out.read_text().startswith("<mujoco")
