"""The README's Python tour runs and prints what it says."""

import re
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


@pytest.mark.parametrize("command", ["solve", "inverse", "plot", "check", "examples", "bench"])
def test_readme_lists_every_cli_command(command):
    assert f"`cablestatics {command}" in README.read_text()
