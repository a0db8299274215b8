"""Shared fixtures: the two ways of running the command line."""

from __future__ import annotations

import pytest
from clirun import REPO, Run, run_runner, run_subprocess


@pytest.fixture(params=["subprocess", "runner"])
def run(request, monkeypatch) -> Run:
    """Run the CLI from the repository root, once as a subprocess and once in process, with
    tables at their width for a pipe (no ``COLUMNS`` from the shell that runs the tests)."""
    monkeypatch.chdir(REPO)
    monkeypatch.delenv("COLUMNS", raising=False)
    return run_subprocess if request.param == "subprocess" else run_runner


@pytest.fixture
def runner(monkeypatch) -> Run:
    """Run the CLI in process from the repository root (no ``COLUMNS``, as :func:`run`)."""
    monkeypatch.chdir(REPO)
    monkeypatch.delenv("COLUMNS", raising=False)
    return run_runner
