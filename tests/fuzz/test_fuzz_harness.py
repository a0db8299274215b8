"""The atheris harness runs a bounded coverage-guided fuzz of the robot loader and the CLI, and
its checks do catch a loader or a command that misbehaves."""

from __future__ import annotations

import importlib.util
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

pytest.importorskip("atheris")

HERE = Path(__file__).resolve().parent
HARNESS = HERE / "fuzz_robot_loader.py"
CORPUS = HERE / "corpus"


def _harness():
    spec = importlib.util.spec_from_file_location("fuzz_robot_loader", HARNESS)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_seed_corpus_is_small_and_passes_the_checks():
    files = sorted(CORPUS.iterdir())
    assert 0 < len(files) <= 20 and sum(f.stat().st_size for f in files) < 8192
    harness = _harness()
    targets = {f.read_bytes()[0] % 2 for f in files}
    assert targets == {0, 1}, "the corpus seeds both targets"
    for file in files:
        harness.test_one_input(file.read_bytes())


def test_the_checks_fail_on_an_unexpected_exception_or_a_two_line_error(monkeypatch):
    harness = _harness()
    robot = (CORPUS / "robot_hoist").read_bytes()

    def broken(path):
        raise ZeroDivisionError("loader bug")

    monkeypatch.setattr(harness.cablestatics, "load_robot", broken)
    with pytest.raises(ZeroDivisionError):
        harness.test_one_input(robot)
    monkeypatch.undo()

    def two_lines(path):
        raise harness.cablestatics.RobotFileError(path, "x") from None

    monkeypatch.setattr(
        harness.cablestatics.RobotFileError, "__str__", lambda self: "first\nsecond"
    )
    monkeypatch.setattr(harness.cablestatics, "load_robot", two_lines)
    with pytest.raises(AssertionError, match="badly formed error"):
        harness.test_one_input(robot)
    monkeypatch.undo()

    monkeypatch.setattr(harness.cablestatics.cli.app, "check", lambda *a, **k: 1 / 0)
    with pytest.raises(AssertionError, match="exit 1"):
        harness.test_one_input(b"\x01--position\x003,4,6")


def test_a_bounded_fuzz_run_finds_no_crash(tmp_path):
    corpus = tmp_path / "corpus"
    shutil.copytree(CORPUS, corpus)
    proc = subprocess.run(
        [
            sys.executable,
            str(HARNESS),
            "-runs=3000",
            "-seed=1",
            "-max_len=4096",
            f"-artifact_prefix={tmp_path}/",
            str(corpus),
        ],
        capture_output=True,
        text=True,
        timeout=300,
        check=False,
    )
    assert proc.returncode == 0, proc.stderr[-3000:]
    assert "Done 3000 runs" in proc.stderr
    assert not list(tmp_path.glob("crash-*"))
