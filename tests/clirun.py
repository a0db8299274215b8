"""Running the command line in tests: as a subprocess (``python -m cablestatics``, which shows what
a user sees, exit codes and stderr included) and through click's CliRunner (fast, in process)."""

from __future__ import annotations

import os
import subprocess
import sys
from collections.abc import Callable
from pathlib import Path

from click.testing import CliRunner

import cablestatics.cli

REPO = Path(__file__).resolve().parents[1]

#: A way to run the CLI: arguments in, (exit code, stdout, stderr) out.
Run = Callable[[list[str]], tuple[int, str, str]]


def run_subprocess(args: list[str]) -> tuple[int, str, str]:
    """Run ``python -m cablestatics ARGS`` with this process's environment, as given (an
    explicit copy: a ``COLUMNS`` the test runner left at the C level does not reach it)."""
    proc = subprocess.run(
        [sys.executable, "-m", "cablestatics", *args],
        capture_output=True,
        text=True,
        cwd=REPO,
        env=dict(os.environ),
        timeout=300,
        check=False,
    )
    return proc.returncode, proc.stdout, proc.stderr


def run_runner(args: list[str]) -> tuple[int, str, str]:
    result = CliRunner().invoke(cablestatics.cli.cli, args, prog_name="cablestatics")
    return result.exit_code, result.stdout, result.stderr
