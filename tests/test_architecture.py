"""The shape of the Python package: no import cycle, no upward import, modules of a readable size.

The import graph is read by ``scripts/import_graph.py`` (with :mod:`ast`, nothing is
imported); docs/architecture.md describes the layers it checks.
"""

from __future__ import annotations

import ast
import importlib.util
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
PACKAGE = REPO / "python" / "cablestatics"

#: Longest module, in lines; past it a module holds more than one concept.
MAX_LINES = 600


@pytest.fixture(scope="module")
def graph_module():
    spec = importlib.util.spec_from_file_location(
        "import_graph", REPO / "scripts" / "import_graph.py"
    )
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules["import_graph"] = module
    spec.loader.exec_module(module)
    return module


def test_the_package_has_no_import_cycle_and_no_upward_import(graph_module):
    assert graph_module.problems() == []


def test_every_module_is_in_a_layer(graph_module):
    for name in graph_module.graph():
        graph_module.layer(name)  # raises KeyError for a module in no layer


def test_the_graph_sees_the_package_imports(graph_module):
    edges = graph_module.graph()
    assert {"robot", "solve", "equilibrium"} <= edges["__init__"]
    assert "robot_file" in edges["robot"]
    assert "_shared.arrays" in edges["statics"]
    assert "viz.style" in edges["viz.plot3d"]  # a relative import inside a subpackage
    assert "cli.app" in edges["cli"]


def test_a_cycle_is_found(graph_module):
    module = graph_module
    edges = {"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}
    assert module.cycles(edges) == [["a", "b", "c"]]
    assert module.cycles({"a": {"b"}, "b": set()}) == []


def test_an_upward_import_is_found(graph_module):
    # statics (a lower layer) importing solve (a higher one)
    assert graph_module.upward({"statics": {"solve"}, "solve": {"statics"}}) == [
        ("statics", "solve")
    ]


def test_a_plot_method_may_import_its_figure_on_first_use(graph_module, tmp_path):
    source = tmp_path / "m.py"
    source.write_text(
        "class Result:\n"
        "    def plot(self):\n"
        "        from .viz.track import plot_track\n"
        "        return plot_track(self)\n"
        "    def other(self):\n"
        "        from .viz.plot2d import plot_configuration\n"
    )
    known = {"m": source, "viz.track": source, "viz.plot2d": source}
    assert graph_module.imports("m", source, known) == {"viz.plot2d"}


def test_no_module_is_too_long():
    long = {
        str(path.relative_to(PACKAGE)): count
        for path in PACKAGE.rglob("*.py")
        if (count := len(path.read_text().splitlines())) > MAX_LINES
    }
    assert long == {}


def test_the_architecture_picture_is_current(graph_module, tmp_path):
    """docs/img/import_graph.dot (drawn as docs/img/import_graph.png) is today's graph."""
    drawn = tmp_path / "graph.dot"
    drawn.write_text(graph_module.dot(graph_module.graph()) + "\n")
    stored = REPO / "docs" / "img" / "import_graph.dot"
    assert stored.read_text() == drawn.read_text(), (
        "the import graph changed: run python scripts/import_graph.py --dot > "
        "docs/img/import_graph.dot and --draw docs/img/import_graph.png"
    )


def test_no_module_imports_a_private_name_of_another():
    """Helpers shared between modules have plain names (the private layer is ``_shared/``)."""
    found = []
    for path in PACKAGE.rglob("*.py"):
        for node in ast.walk(ast.parse(path.read_text())):
            if not isinstance(node, ast.ImportFrom):
                continue
            inside = node.level > 0 or (node.module or "").startswith("cablestatics")
            for alias in node.names if inside else []:
                private = alias.name.startswith("_") and not alias.name.startswith("__")
                if private and alias.name not in ("_core", "_shared"):
                    found.append(f"{path.relative_to(PACKAGE)}: {alias.name}")
    assert found == []
