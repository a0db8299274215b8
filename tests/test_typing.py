"""The type annotations: ``mypy --strict`` passes on the usage example and on the result modules,
the types it sees are precise (not Any), misuse is caught, and the example runs."""

from __future__ import annotations

import os
import re
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
EXAMPLE = REPO / "examples" / "typed_usage.py"

# The modules of the public API whose annotations are checked in full (--strict on their code).
API_MODULES = [
    "batch",
    "twocable/coupler",
    "dynamics",
    "equilibrium",
    "errors",
    "inverse",
    "twocable/inverse",
    "pose",
    "_shared/progress",
    "solve",
    "solve_result",
    "results",
    "statics",
    "tables",
    "track",
    "__init__",
]

# What mypy must infer for user code: expression -> expected revealed type (a regex).
REVEALS = {
    'cs.load_robot("r.toml")': r"cablestatics\.robot\.Robot",
    "cs.solve(robot)": r"cablestatics\.solve_result\.SolveResult",
    "cs.solve(robot, lengths=[[1.0, 2.0]])": (
        r"cablestatics\.solve_result\.SolveResult \| cablestatics\.solve_result\.SolveResults"
    ),
    "cs.load_result({})": r"cablestatics\.solve_result\.SolveResult \|.*TrackResult",
    "cs.solve(robot)[0]": r"cablestatics\.equilibrium\.Equilibrium",
    "cs.solve(robot).equilibria": r"list\[cablestatics\.equilibrium\.Equilibrium\]",
    "cs.solve(robot)[0].certified": r"bool \| None",
    "cs.solve(robot)[0].tensions": r"numpy\.ndarray\[.*\]",
    "cs.solve(robot).to_dict()": r"dict\[str, Any\]",
    "cs.solve(robot).to_dataframe()": r"pandas\.core\.frame\.DataFrame",
    "cs.check(robot, pose)": r"cablestatics\.statics\.CheckResult",
    "cs.check(robot, pose).stability": r"str",
    "cs.check(robot, pose).pose": r"cablestatics\.pose\.Pose",
    "cs.classify_batch(robot, [0, 0, 1], [1, 0, 0, 0], [True])": r"cablestatics\.batch\."
    r"BatchStability",
    "cs.classify_batch(robot, [0, 0, 1], [1, 0, 0, 0], [True]).counts()": r"dict\["
    r"str, int\]",
    "cs.inverse_two_cable(robot, x=1.0, z=2.0)": r"cablestatics\.twocable\.inverse\."
    r"InverseResult",
    "cs.inverse_two_cable(robot, x=1.0, z=2.0).families": r"list\[cablestatics\."
    r"twocable\.inverse\.SolutionFamily\]",
    "cs.coupler_curves(robot)": r"list\[cablestatics\.twocable\."
    r"coupler\.CouplerBranch\]",
    "cs.Pose([0, 0, 1]).rotation_matrix": r"numpy\.ndarray\[.*\]",
}

# Misuse that the annotations must reject.
MISUSE = [
    "cs.solve(robot, method=3)",
    "label: int = cs.check(robot, pose).stability",
    'cs.classify_batch(robot, [0, 0, 1], [1, 0, 0, 0], [True]).counts()["x"] + "y"',
    "cs.solve(robot).feasible()[0].mode + 1",
]


def _snippet(lines: list[str]) -> str:
    header = """\
        import cablestatics as cs

        robot = cs.load_robot("r.toml")
        pose = cs.Pose([0, 0, 1], [1, 0, 0, 0])
        """
    return textwrap.dedent(header) + "\n".join(lines) + "\n"


@pytest.fixture(scope="module")
def mypy_output(tmp_path_factory: pytest.TempPathFactory) -> dict[str, str]:
    """One run of ``mypy --strict`` over every checked file; its messages, per file."""
    pytest.importorskip("mypy")
    tmp = tmp_path_factory.mktemp("typing")
    reveal = tmp / "reveal.py"
    reveal.write_text(_snippet([f"reveal_type({expr})" for expr in REVEALS]))
    misuse = tmp / "misuse.py"
    misuse.write_text(_snippet(MISUSE))
    package = REPO / "python" / "cablestatics"
    modules = [str(package / f"{name}.py") for name in API_MODULES] + [str(package / "_core.pyi")]
    env = dict(os.environ, MYPYPATH=str(REPO / "python"))
    cmd = [sys.executable, "-m", "mypy", "--strict", "--follow-imports=silent"]
    cmd += ["--cache-dir", str(tmp / "cache"), "--no-error-summary", "--show-absolute-path"]
    proc = subprocess.run(
        [*cmd, str(EXAMPLE), *modules, str(reveal), str(misuse)],
        capture_output=True,
        text=True,
        env=env,
        cwd=tmp,
        timeout=300,
    )
    assert proc.returncode in (0, 1), proc.stderr
    by_file: dict[str, str] = {"example": "", "modules": "", "reveal": "", "misuse": ""}
    for line in proc.stdout.splitlines():
        if line.startswith(str(reveal)):
            by_file["reveal"] += line + "\n"
        elif line.startswith(str(misuse)):
            by_file["misuse"] += line + "\n"
        elif line.startswith(str(EXAMPLE)):
            by_file["example"] += line + "\n"
        else:
            by_file["modules"] += line + "\n"
    return by_file


def test_mypy_strict_passes_on_the_usage_example(mypy_output):
    assert mypy_output["example"] == ""


def test_mypy_strict_passes_on_the_result_modules(mypy_output):
    assert mypy_output["modules"] == ""


def test_the_public_api_has_precise_types(mypy_output):
    revealed = re.findall(r'Revealed type is "(.*)"', mypy_output["reveal"])
    assert len(revealed) == len(REVEALS), mypy_output["reveal"]
    for (expr, expected), got in zip(REVEALS.items(), revealed, strict=True):
        plain = got.replace("builtins.", "")  # mypy versions differ in spelling it out
        assert re.fullmatch(expected, plain), f"{expr}: {got}"
    assert "error" not in mypy_output["reveal"]


def test_misuse_is_rejected(mypy_output):
    lines = {int(m) for m in re.findall(r"misuse\.py:(\d+): error", mypy_output["misuse"])}
    first = len(_snippet([]).splitlines())
    assert lines == set(range(first, first + len(MISUSE))), mypy_output["misuse"]


def test_the_native_stub_matches_the_extension_module(tmp_path):
    pytest.importorskip("mypy")
    env = dict(os.environ, MYPYPATH=str(REPO / "python"), PYTHONPATH=str(REPO / "python"))
    proc = subprocess.run(
        [sys.executable, "-m", "mypy.stubtest", "cablestatics._core"],
        capture_output=True,
        text=True,
        env=env,
        cwd=tmp_path,
        timeout=300,
    )
    assert proc.returncode == 0, proc.stdout + proc.stderr


def test_the_usage_example_runs():
    env = dict(os.environ, PYTHONPATH=str(REPO / "python"))
    proc = subprocess.run(
        [sys.executable, str(EXAMPLE)], capture_output=True, text=True, env=env, timeout=120
    )
    assert proc.returncode == 0, proc.stderr
    # Table III of the paper: six feasible equilibria, one of them stable.
    assert "Table III 3-3 robot: 6 feasible equilibria, 1 stable" in proc.stdout
    assert "batch of 3: {'>': 3}" in proc.stdout
