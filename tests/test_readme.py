"""The README's Python tour runs and prints what it says."""

import re
import subprocess
import sys
from pathlib import Path

import pytest

README = Path(__file__).resolve().parents[1] / "README.md"


def python_blocks() -> list[str]:
    return re.findall(r"```python\n(.*?)```", README.read_text(), flags=re.S)


def test_readme_has_a_python_tour():
    assert len(python_blocks()) == 1


def test_readme_python_tour_runs(capsys, monkeypatch):
    monkeypatch.chdir(README.parent)
    exec(compile(python_blocks()[0], "README.md", "exec"), {})
    out = capsys.readouterr().out.splitlines()
    assert out[0] == "> [5.26 5.11 5.81]"
    assert "13 6 1" in out
    assert out[-1] == "['>' '<'] [ True False]"


def test_readme_python_tour_runs_outside_the_repository(tmp_path):
    """From any directory, as a user who installed the package runs it: no path into the
    repository."""
    proc = subprocess.run(
        [sys.executable, "-c", python_blocks()[0]],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert proc.returncode == 0, proc.stderr
    out = proc.stdout.splitlines()
    assert out[0] == "> [5.26 5.11 5.81]"
    assert out[-1] == "['>' '<'] [ True False]"


@pytest.mark.parametrize("command", ["solve", "inverse", "plot", "check", "examples", "bench"])
def test_readme_lists_every_cli_command(command):
    assert f"`cablestatics {command}" in README.read_text()
