"""Test-session rule for the whole suite (tests/ and the package's doctests).

With ``CABLESTATICS_NO_SKIP=1`` (set by ``scripts/test_all.sh``, which installs every test
dependency) a skipped test counts as a failure: the optional extras (MuJoCo, pandas, mypy, the
notebook kernel, mkdocs) are then required, and a test cannot go green by skipping. Expected
failures (``xfail``) keep their meaning.

The robots' start systems (:mod:`cablestatics.start_system`) are cached in a fresh directory
for the session.
"""

from __future__ import annotations

import os
import tempfile

import pytest

NO_SKIP = os.environ.get("CABLESTATICS_NO_SKIP") == "1"

# Start systems prepared by the tests go to a cache of this session, not the user's: every
# geometry is prepared once per run, and the command-line tests' subprocesses share it.
os.environ["XDG_CACHE_HOME"] = tempfile.mkdtemp(prefix="cablestatics-test-cache-")


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_makereport(item, call):
    outcome = yield
    report = outcome.get_result()
    if NO_SKIP and report.skipped and not hasattr(report, "wasxfail"):
        reason = report.longrepr[2] if isinstance(report.longrepr, tuple) else report.longrepr
        report.outcome = "failed"
        report.longrepr = f"skipped, but CABLESTATICS_NO_SKIP=1 requires it to run: {reason}"
