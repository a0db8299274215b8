"""Shared fixtures: the two ways of running the command line."""

from __future__ import annotations

import pytest
from clirun import REPO, Run, run_runner, run_subprocess


@pytest.fixture(params=["subprocess", "runner"])
def run(request, monkeypatch) -> Run:
    """Run the CLI from the repository root, once as a subprocess and once in process."""
    monkeypatch.chdir(REPO)
    return run_subprocess if request.param == "subprocess" else run_runner


@pytest.fixture
def runner(monkeypatch) -> Run:
    """Run the CLI in process from the repository root."""
    monkeypatch.chdir(REPO)
    return run_runner
