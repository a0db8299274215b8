"""The dictionaries of the native module are exactly what ``_core.pyi`` declares.

``_core.pyi`` declares one ``TypedDict`` per dictionary a native function returns, so that
``mypy --strict`` (tests/test_typing.py) catches a key that the package misspells. Here the
native functions run on real robots and every dictionary they return, at every depth, is held
to its declaration: no undeclared key, no missing required key. A key renamed on the Rust side
fails here; one renamed in the package fails in mypy.
"""

from __future__ import annotations

import ast
import functools
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import cablestatics as cs
from cablestatics import _core

STUB = Path(_core.__file__).with_name("_core.pyi")


def _typed_dicts() -> dict[str, tuple[dict[str, ast.expr], set[str]]]:
    """TypedDict name -> (field -> annotation, the required fields), bases included."""
    tree = ast.parse(STUB.read_text())
    found: dict[str, tuple[dict[str, ast.expr], set[str]]] = {}
    for node in tree.body:
        if not isinstance(node, ast.ClassDef):
            continue
        bases = [b.id for b in node.bases if isinstance(b, ast.Name)]
        if not any(b == "TypedDict" or b in found for b in bases):
            continue
        fields: dict[str, ast.expr] = {}
        required: set[str] = set()
        for base in bases:
            if base in found:
                fields.update(found[base][0])
                required |= found[base][1]
        for item in node.body:
            if isinstance(item, ast.AnnAssign) and isinstance(item.target, ast.Name):
                annotation = item.annotation
                optional = (
                    isinstance(annotation, ast.Subscript)
                    and isinstance(annotation.value, ast.Name)
                    and annotation.value.id == "NotRequired"
                )
                if optional:
                    annotation = annotation.slice  # type: ignore[assignment]
                else:
                    required.add(item.target.id)
                fields[item.target.id] = annotation
        found[node.name] = (fields, required)
    return found


TYPED = _typed_dicts()
BASES = {
    node.name: {b.id for b in node.bases if isinstance(b, ast.Name) and b.id in TYPED}
    for node in ast.parse(STUB.read_text()).body
    if isinstance(node, ast.ClassDef) and node.name in TYPED
}


def _returns() -> dict[str, ast.expr]:
    """Native function (or method) name -> its declared return annotation."""
    tree = ast.parse(STUB.read_text())
    out: dict[str, ast.expr] = {}
    for node in ast.walk(tree):
        if isinstance(node, ast.FunctionDef) and node.returns is not None:
            out[node.name] = node.returns
    return out


RETURNS = _returns()


def _conform(value: Any, annotation: ast.expr, where: str) -> list[str]:
    """The ways ``value`` differs from ``annotation`` (TypedDicts, lists, tuples, unions)."""
    if isinstance(annotation, ast.BinOp) and isinstance(annotation.op, ast.BitOr):
        if value is None and "None" in ast.unparse(annotation):
            return []
        parts = [annotation.left, annotation.right]
        parts = [p for p in parts if ast.unparse(p) != "None"]
        if len(parts) == 1:
            return _conform(value, parts[0], where)
        problems = [_conform(value, p, where) for p in parts]
        return [] if any(not p for p in problems) else problems[0]
    if isinstance(annotation, ast.Name) and annotation.id in TYPED:
        if not isinstance(value, dict):
            return [f"{where}: a {type(value).__name__}, declared {annotation.id}"]
        fields, required = TYPED[annotation.id]
        problems = [
            f"{where}: undeclared key {k!r} in {annotation.id}" for k in value if k not in fields
        ]
        problems += [
            f"{where}: missing key {k!r} of {annotation.id}" for k in required - set(value)
        ]
        for key, sub in value.items():
            if key in fields:
                problems += _conform(sub, fields[key], f"{where}.{key}")
        return problems
    if isinstance(annotation, ast.Subscript) and isinstance(annotation.value, ast.Name):
        if annotation.value.id == "list":
            if not isinstance(value, list):
                return [f"{where}: a {type(value).__name__}, declared a list"]
            return [
                p
                for k, item in enumerate(value)
                for p in _conform(item, annotation.slice, f"{where}[{k}]")
            ]
    return []


@pytest.fixture(scope="module")
def returned() -> dict[str, list[Any]]:
    """What the native functions returned while the public API ran on real robots."""
    seen: dict[str, list[Any]] = {}
    originals = {}

    def record(name: str, function: Any) -> Any:
        @functools.wraps(function)
        def wrapper(*args: Any, **kwargs: Any) -> Any:
            value = function(*args, **kwargs)
            seen.setdefault(name, []).append(value)
            return value

        return wrapper

    names = [n for n in RETURNS if callable(getattr(_core, n, None))]
    for name in names:
        originals[name] = getattr(_core, name)
        setattr(_core, name, record(name, originals[name]))
    try:
        table3, fig4, marionet = cs.example("table3"), cs.example("fig4"), cs.example("marionet3")
        eq = cs.solve(table3, progress=False).stable()[0]
        cs.check(table3, eq.pose)
        cs.classify_batch(table3, [eq.position], [eq.quaternion], [[True, True, True]])
        cs.solve(fig4)
        cs.solve(cs.example("pulley3"), progress=False, paths=True, prepare=False)
        cs.two_cable_frame(fig4)
        lower = eq.position + np.array([0.0, 0.0, -0.05])
        cs.settle(table3, cs.Pose(lower, eq.quaternion), max_time=2.0)
        planar = cs.solve(fig4).stable()[0]
        cs.inverse_two_cable(fig4, mode=planar.mode, theta=planar.theta, x=planar.plane_position[0])
        cs.inverse(table3, eq.position)
        rho = np.asarray(marionet.lengths)
        cs.track(marionet, [rho, rho + np.array([0, 0, 3]), rho], [0.0, 1.0, 2.0], progress=False)
        start = cs.prepare(cs.example("pulley3"), cache=False)
    finally:
        for name, function in originals.items():
            setattr(_core, name, function)
    seen["subsets"] = [start._native.subsets()]
    return seen


def test_every_declared_typed_dict_is_returned_by_a_function():
    used = {ast.unparse(r) for r in RETURNS.values()}
    reachable = set()

    def visit(name: str) -> None:
        if name in reachable or name not in TYPED:
            return
        reachable.add(name)
        for base in BASES[name]:
            visit(base)
        for annotation in TYPED[name][0].values():
            for node in ast.walk(annotation):
                if isinstance(node, ast.Name):
                    visit(node.id)

    for text in used:
        for node in ast.walk(ast.parse(text, mode="eval")):
            if isinstance(node, ast.Name):
                visit(node.id)
    assert set(TYPED) == reachable


def test_no_native_function_returns_an_untyped_dict():
    untyped = [name for name, r in RETURNS.items() if ast.unparse(r).startswith("dict[")]
    assert untyped == []


def test_the_native_dictionaries_match_their_declarations(returned):
    dict_returning = {
        name
        for name, r in RETURNS.items()
        if any(isinstance(n, ast.Name) and n.id in TYPED for n in ast.walk(r))
    }
    assert dict_returning <= set(returned), sorted(dict_returning - set(returned))
    problems = [
        problem
        for name in sorted(dict_returning)
        for k, value in enumerate(returned[name])
        for problem in _conform(value, RETURNS[name], f"{name}#{k}")
    ]
    assert problems == []


def test_a_renamed_key_is_caught():
    raw = _core.check(
        cs.example("table3")._native,
        np.array([2.931333, 4.076890, 6.045191]),
        np.array([1, -3.355398, 0.542536, 1.711023]),
    )
    assert _conform(raw, RETURNS["check"], "check") == []
    raw["tensionz"] = raw.pop("tensions")
    assert sorted(_conform(raw, RETURNS["check"], "check")) == [
        "check: missing key 'tensions' of CheckDict",
        "check: undeclared key 'tensionz' in CheckDict",
    ]
