"""The import graph of the ``cablestatics`` Python package, its cycles and its layers.

Reads every module under ``python/cablestatics`` with :mod:`ast` (nothing is imported),
keeps the imports of one package module by another, and prints:

* ``--check``: the cycles and the upward imports (exit status 1 if there are any);
* ``--dot``: the graph in Graphviz's dot language;
* ``--draw FILE``: a picture of the graph, drawn in layers with matplotlib;
* otherwise: one line per module, its layer and what it imports.

A module's layer is given by :data:`LAYERS`; a module may import only modules of its own
layer or of a lower one, and no import may close a cycle. The one exception is a result's
``plot`` method, which imports its figure from :mod:`cablestatics.viz` when it is called (as
pandas' ``DataFrame.plot`` does): such an import is not counted. ``tests/test_architecture.py``
runs the check.

Examples
--------
::

    python scripts/import_graph.py --check
    python scripts/import_graph.py --draw docs/img/import_graph.png
"""

from __future__ import annotations

import argparse
import ast
import sys
from pathlib import Path

PACKAGE = "cablestatics"
ROOT = Path(__file__).resolve().parent.parent / "python" / PACKAGE

#: The layers, lowest first. A module belongs to the first entry that its dotted name
#: (without the package prefix) equals or starts with, followed by a dot.
LAYERS: list[tuple[str, list[str]]] = [
    ("native and shared", ["_core", "_shared", "errors", "schema"]),
    ("model", ["robot_file", "robot", "pose", "orientation", "io", "trajectory", "tolerances"]),
    ("statics", ["equilibrium", "tables", "statics", "batch", "reach"]),
    ("solvers", ["start_system", "solve", "inverse", "twocable", "dynamics", "track_start", "track"]),
    ("applications", ["viz", "sim", "paper"]),
    ("front", ["cli", "__init__", "__main__"]),
]


def module_name(path: Path) -> str:
    """The dotted name, below the package, of the module at ``path``."""
    rel = path.relative_to(ROOT).with_suffix("")
    parts = list(rel.parts)
    if parts[-1] == "__init__" and len(parts) > 1:
        parts = parts[:-1]
    return ".".join(parts)


def modules() -> dict[str, Path]:
    """Every module of the package, by dotted name (a native module by its ``.pyi`` stub)."""
    found = {module_name(p): p for p in sorted(ROOT.rglob("*.pyi"))}
    found.update({module_name(p): p for p in sorted(ROOT.rglob("*.py"))})
    return found


def _resolve(name: str, known: dict[str, Path]) -> str | None:
    """The package module that ``name`` (below the package) refers to, if any."""
    while name:
        if name in known:
            return name
        if "." not in name:
            return None
        name = name.rsplit(".", 1)[0]
    return None


def _imports_viz(node: ast.AST) -> bool:
    """Whether ``node`` is an import from :mod:`cablestatics.viz`."""
    if isinstance(node, ast.ImportFrom):
        module = (node.module or "").removeprefix(PACKAGE + ".")
        return module == "viz" or module.startswith("viz.")
    return False


def imports(name: str, path: Path, known: dict[str, Path]) -> set[str]:
    """The package modules imported by module ``name``, at any depth of its code."""
    tree = ast.parse(path.read_text(), filename=str(path))
    is_package = path.name == "__init__.py"
    here = name.split(".") if name != "__init__" else []
    found: set[str] = set()
    deferred_plots = {
        id(inner)
        for fn in ast.walk(tree)
        if isinstance(fn, ast.FunctionDef | ast.AsyncFunctionDef) and fn.name == "plot"
        for inner in ast.walk(fn)
    }
    for node in ast.walk(tree):
        targets: list[str] = []
        if id(node) in deferred_plots and _imports_viz(node):
            continue
        if isinstance(node, ast.Import):
            for alias in node.names:
                if alias.name == PACKAGE or alias.name.startswith(PACKAGE + "."):
                    targets.append(alias.name[len(PACKAGE) + 1 :])
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = here if is_package else here[:-1]
                base = base[: len(base) - (node.level - 1)]
                prefix = ".".join(base + ([node.module] if node.module else []))
            elif node.module and (node.module == PACKAGE or node.module.startswith(PACKAGE + ".")):
                prefix = node.module[len(PACKAGE) + 1 :]
            else:
                continue
            for alias in node.names:
                sub = f"{prefix}.{alias.name}" if prefix else alias.name
                targets.append(sub if _resolve(sub, known) == sub else prefix)
        for target in targets:
            resolved = _resolve(target, known) if target else "__init__"
            if resolved and resolved != name:
                found.add(resolved)
    return found


def graph() -> dict[str, set[str]]:
    """Module → the package modules it imports."""
    known = modules()
    return {name: imports(name, path, known) for name, path in known.items()}


def layer(name: str) -> int:
    """The index in :data:`LAYERS` of module ``name``."""
    for index, (_, prefixes) in enumerate(LAYERS):
        for prefix in prefixes:
            if name == prefix or name.startswith(prefix + "."):
                return index
    raise KeyError(f"module {name!r} is in no layer of scripts/import_graph.py")


def cycles(edges: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components with more than one module (Tarjan)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    found: list[list[str]] = []
    counter = 0

    def visit(v: str) -> None:
        nonlocal counter
        index[v] = low[v] = counter
        counter += 1
        stack.append(v)
        on_stack.add(v)
        for w in sorted(edges.get(v, ())):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                found.append(sorted(component))

    for v in sorted(edges):
        if v not in index:
            visit(v)
    return found


def upward(edges: dict[str, set[str]]) -> list[tuple[str, str]]:
    """The imports of a module by one of a lower layer, excluding package ``__init__`` files
    importing their own submodules."""
    bad = []
    for source, targets in sorted(edges.items()):
        for target in sorted(targets):
            if target.startswith(source + ".") and ROOT.joinpath(*source.split(".")).is_dir():
                continue
            if layer(target) > layer(source):
                bad.append((source, target))
    return bad


def problems() -> list[str]:
    """One line per import cycle or upward import; empty when the layering holds."""
    edges = graph()
    lines = [f"cycle: {' -> '.join(c)}" for c in cycles(edges)]
    lines += [
        f"upward import: {s} ({LAYERS[layer(s)][0]}) imports {t} ({LAYERS[layer(t)][0]})"
        for s, t in upward(edges)
    ]
    return lines


def dot(edges: dict[str, set[str]]) -> str:
    """The graph in Graphviz's dot language, one cluster per layer."""
    out = ["digraph cablestatics {", "  rankdir=BT;", "  node [shape=box, fontsize=10];"]
    for index, (title, _) in enumerate(LAYERS):
        out.append(f'  subgraph cluster_{index} {{ label="{title}";')
        out += [f'    "{m}";' for m in sorted(edges) if layer(m) == index]
        out.append("  }")
    for source, targets in sorted(edges.items()):
        out += [f'  "{source}" -> "{t}";' for t in sorted(targets)]
    out.append("}")
    return "\n".join(out)


def draw(edges: dict[str, set[str]], path: Path) -> None:
    """Draw the graph in layers (lowest at the bottom), one box per top-level module or
    subpackage, and save it to ``path``. Imports of the bottom layer are left out: every
    module may use it."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    groups: dict[str, list[str]] = {}
    for m in sorted(edges):
        if m in ("__init__", "__main__"):
            continue
        top = m.split(".")[0]
        groups.setdefault(top, []).append(m)
    rows: list[list[str]] = [[] for _ in LAYERS]
    for top in groups:
        rows[layer(top)].append(top)
    place: dict[str, tuple[float, float]] = {}
    for y, row in enumerate(rows):
        for x, top in enumerate(row):
            place[top] = ((x + 0.5) / max(len(row), 1), float(y))
    fig, ax = plt.subplots(figsize=(11, 6.5))
    seen: set[tuple[str, str]] = set()
    for source, targets in edges.items():
        s = source.split(".")[0]
        for target in targets:
            t = target.split(".")[0]
            if s == t or s not in place or t not in place or (s, t) in seen or layer(t) == 0:
                continue
            seen.add((s, t))
            (x0, y0), (x1, y1) = place[s], place[t]
            same = y0 == y1
            ax.annotate(
                "",
                xy=(x1, y1 + 0.12),
                xytext=(x0, y0 + (0.12 if same else -0.12)),
                arrowprops={
                    "arrowstyle": "->",
                    "color": "0.55",
                    "lw": 0.8,
                    "connectionstyle": f"arc3,rad={-0.3 if x1 > x0 else 0.3}" if same else "arc3",
                },
            )
    for top, (x, y) in place.items():
        label = top + ("/" if ROOT.joinpath(top).is_dir() else "")
        ax.text(
            x,
            y,
            label,
            ha="center",
            va="center",
            fontsize=9,
            bbox={"boxstyle": "round", "fc": "white", "ec": "0.3"},
        )
    for y, (title, _) in enumerate(LAYERS):
        ax.text(-0.02, y, title, ha="right", va="center", fontsize=9, style="italic")
    ax.set_xlim(-0.3, 1.02)
    ax.set_ylim(-0.5, len(LAYERS) - 0.5)
    ax.axis("off")
    ax.set_title(
        "cablestatics: who imports whom (arrows point down the layers or along one);\n"
        "every module may use the bottom layer, whose arrows are not drawn",
        fontsize=10,
    )
    fig.tight_layout()
    fig.savefig(path)


def main(argv: list[str] | None = None) -> int:
    """Command-line entry point."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--check", action="store_true", help="report cycles and upward imports")
    parser.add_argument("--dot", action="store_true", help="print the graph in dot")
    parser.add_argument("--draw", type=Path, help="draw the graph into this file (png, svg, pdf)")
    args = parser.parse_args(argv)
    edges = graph()
    if args.check:
        found = problems()
        print("\n".join(found) if found else "no cycle, no upward import")
        return 1 if found else 0
    if args.dot:
        print(dot(edges))
        return 0
    if args.draw:
        draw(edges, args.draw)
        return 0
    for name in sorted(edges):
        print(f"{name} [{LAYERS[layer(name)][0]}]: {', '.join(sorted(edges[name]))}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
