"""The documentation site: the tutorial runs as printed, the CLI reference covers every command
and option, and ``mkdocs build --strict`` builds the site without a warning."""

from __future__ import annotations

import doctest
import importlib.util
import json
import re
import shlex
import subprocess
import sys
from pathlib import Path
from types import ModuleType

import click
import numpy as np
import pytest
from clirun import run_runner

import cablestatics as cs
from cablestatics.cli import cli

REPO = Path(__file__).resolve().parents[1]
DOCS = REPO / "docs"
TUTORIAL = DOCS / "tutorial.md"


def _hooks() -> ModuleType:
    spec = importlib.util.spec_from_file_location(
        "cli_reference", DOCS / "hooks" / "cli_reference.py"
    )
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _blocks(text: str, language: str) -> list[str]:
    return re.findall(rf"^```{language}\n(.*?)^```", text, flags=re.S | re.M)


@pytest.fixture
def tutorial_dir(tmp_path, monkeypatch) -> Path:
    """A working directory holding the tutorial's ``robot.toml``."""
    (toml,) = _blocks(TUTORIAL.read_text(), "toml")
    (tmp_path / "robot.toml").write_text(toml)
    monkeypatch.chdir(tmp_path)
    monkeypatch.delenv("COLUMNS", raising=False)
    return tmp_path


# --- the tutorial ---------------------------------------------------------------------------


def test_tutorial_robot_is_the_papers_table3_robot(tutorial_dir):
    robot, paper = cs.load_robot("robot.toml"), cs.example("table3")
    for field in ("anchors", "attach", "lengths", "gravity"):
        assert np.array_equal(getattr(robot, field), getattr(paper, field)), field
    assert robot.weight == paper.weight


def test_tutorial_python_examples_run_as_printed(tutorial_dir):
    pytest.importorskip("pandas")
    pytest.importorskip("matplotlib")
    source = "\n".join(_blocks(TUTORIAL.read_text(), "pycon"))
    test = doctest.DocTestParser().get_doctest(source, {}, "tutorial.md", str(TUTORIAL), 0)
    assert len(test.examples) > 30
    runner = doctest.DocTestRunner(optionflags=doctest.NORMALIZE_WHITESPACE)
    runner.run(test)
    assert runner.failures == 0
    assert (tutorial_dir / "stable.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def _commands_and_outputs(text: str) -> list[tuple[str, list[str]]]:
    """Each ``$ command`` of the console blocks with the output lines printed under it (up to
    the next command, or to a line ``...`` that stands for the rest)."""
    found: list[tuple[str, list[str]]] = []
    rest_left_out = False
    for block in _blocks(text, "console"):
        for line in block.splitlines():
            if line.startswith("$ "):
                found.append((line[2:], []))
                rest_left_out = False
            elif line == "...":
                rest_left_out = True
            elif found and not rest_left_out:
                found[-1][1].append(line)
    return found


def test_tutorial_shell_commands_run(tutorial_dir):
    """Every command of the tutorial runs, and prints what the tutorial shows under it."""
    commands = _commands_and_outputs(TUTORIAL.read_text())
    assert len(commands) >= 3
    assert any(shown for _, shown in commands)
    for command, shown in commands:
        program, *args = shlex.split(command)
        assert program == "cablestatics"
        code, out, err = run_runner(args)
        assert code == 0, (command, err)
        if "--json" in args:
            data = json.loads(out)
            assert len(data["equilibria"]) > len(cs.solve(cs.load_robot("robot.toml")))
        printed = [line.rstrip() for line in out.splitlines()]
        assert printed[: len(shown)] == shown, command


# --- the home page ---------------------------------------------------------------------------


def test_home_page_has_the_readme_setup_commands():
    setup = _blocks((REPO / "README.md").read_text(), "sh")[0]
    assert setup in _blocks((DOCS / "index.md").read_text(), "sh")
    assert "cablestatics solve" in setup and "scripts/test_all.sh" in setup


# --- the CLI reference -----------------------------------------------------------------------


def _options(command: click.Command) -> list[str]:
    names = []
    for param in command.params:
        if isinstance(param, click.Option) and not param.hidden:
            names += [*param.opts, *param.secondary_opts]
    return names


def _sections(text: str) -> dict[str, str]:
    parts = re.split(r"^## `(.*)`$", text, flags=re.M)
    return dict(zip(parts[1::2], parts[2::2], strict=True))


def test_cli_reference_covers_every_command_and_option():
    hooks = _hooks()
    sections = _sections(hooks.render())
    commands = hooks.walk(cli, ("cablestatics",))
    names = {" ".join(path) for path, _ in commands}
    assert {"cablestatics solve", "cablestatics check", "cablestatics inverse"} <= names
    assert set(sections) == names
    for path, command in commands:
        section = sections[" ".join(path)]
        assert f"Usage: {' '.join(path)}" in section
        for option in _options(command):
            assert f"`{option}`" in section, (path, option)
        for param in command.params:
            if isinstance(param, click.Argument):
                assert param.name is not None and param.name.upper() in section


def test_cli_reference_follows_new_commands():
    @click.group()
    def tool() -> None:
        """A tool."""

    @tool.group("export")
    def export() -> None:
        """Export things."""

    @export.command("mujoco")
    @click.argument("robot")
    @click.option("-o", "--output", default="robot.xml", help="File to write | here.")
    @click.option("--free/--fixed", default=True, help="Free joint.")
    def mujoco(robot: str, output: str, free: bool) -> None:
        """Write ROBOT as a model <xml>."""

    sections = _sections(_hooks().render(tool, "tool"))
    assert list(sections) == ["tool", "tool export", "tool export mujoco"]
    mujoco_section = sections["tool export mujoco"]
    assert "| `-o`, `--output` | `TEXT` | `robot.xml` | File to write \\| here. |" in mujoco_section
    assert "`--free`, `--fixed`" in mujoco_section and "&lt;xml&gt;" in mujoco_section
    assert "[`mujoco`](#tool-export-mujoco)" in sections["tool export"]


# --- the site --------------------------------------------------------------------------------


def test_site_builds_strictly_with_every_page(tmp_path):
    site = tmp_path / "site"
    proc = subprocess.run(
        [sys.executable, "-m", "mkdocs", "build", "--strict", "--site-dir", str(site)],
        cwd=REPO,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert proc.returncode == 0, proc.stderr
    assert "WARNING" not in proc.stderr, proc.stderr
    pages = {p.stem for p in DOCS.glob("*.md")}
    assert {
        "index",
        "tutorial",
        "theory",
        "cli",
        "dgp",
        "stability",
        "twocable",
        "paper",
        "mujoco",
    } <= pages
    for page in pages - {"index"}:
        assert (site / page / "index.html").is_file(), page
    reference = (site / "cli" / "index.html").read_text()
    assert "cli-reference" not in reference  # the marker was replaced
    for path, command in _hooks().walk(cli, ("cablestatics",)):
        assert f'id="{"-".join(path)}"' in reference
        for option in _options(command):
            assert f"<code>{option}</code>" in reference, option


def test_the_committed_cli_reference_is_current():
    hooks = _hooks()
    text = (DOCS / "cli.md").read_text()
    assert hooks.committed(text) == hooks.render().strip("\n"), (
        "docs/cli.md is stale: run python docs/hooks/cli_reference.py --write"
    )
    assert "| `--tension-tol` |" in text  # the reference is in the file, not only on the site


def test_a_stale_cli_reference_fails_the_site_build():
    hooks = _hooks()
    text = (DOCS / "cli.md").read_text()
    stale = text.replace("| `--tension-tol` |", "| `--tension-tolerance` |", 1)

    class Page:
        class file:  # noqa: N801 (mkdocs' attribute)
            src_uri = "cli.md"

    page = hooks.on_page_markdown(text, Page, None, None)
    assert "cli-reference" not in page and hooks.committed(text) in page
    with pytest.raises(ValueError, match=r"docs/cli\.md is stale"):
        hooks.on_page_markdown(stale, Page, None, None)


def test_every_python_example_of_the_docs_runs_as_printed():
    pages = sorted(DOCS.glob("*.md"))
    runner = doctest.DocTestRunner(optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    examples = 0
    for page in pages:
        blocks = re.findall(r"^```python\n(.*?)^```", page.read_text(), flags=re.S | re.M)
        for k, source in enumerate(blocks):
            test = doctest.DocTestParser().get_doctest(
                source, {}, f"{page.name}[{k}]", str(page), 0
            )
            examples += len(test.examples)
            runner.run(test)
    assert examples >= 19
    assert runner.summarize(verbose=False).failed == 0
