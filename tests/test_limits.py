"""Resource bounds of ``solve``: a wall-clock timeout, a prompt Ctrl-C (Python and command line)
and the peak memory of an 8-cable solve.

The 8-cable CoGiRo-like robot takes about 40 s to solve in full on two cores, so every test on it
stops it early: with ``--timeout``, with SIGINT, or with a progress callback that raises.
"""

from __future__ import annotations

import json
import math
import signal
import subprocess
import sys
import time

import pytest
from clirun import REPO

import cablestatics as cs
from cablestatics.cli.solve import WARNING_SUBSETS
from cablestatics.errors import InputError

COUNTS = ("finite", "singular", "at_infinity", "failed", "untracked")
#: Generous bound on the peak resident memory of an 8-cable solve (MB).
PEAK_RSS_MB = 300


def check_report(report: dict) -> None:
    """Every path counted once, and no subset with an untracked path marked done."""
    for sub in report["subsets"]:
        assert sum(sub[key] for key in COUNTS) == sub["paths"], sub
        assert isinstance(sub["done"], bool), sub
        if sub["untracked"]:
            assert sub["done"] is False, sub
    assert report["complete"] == all(sub["done"] for sub in report["subsets"])
    assert (report["stopped"] is None) == report["complete"]


def without_times(data: dict) -> dict:
    """``data`` without its wall times, and without where its start system came from (prepared
    by the first solve of a robot, from the cache by the next)."""
    data = json.loads(json.dumps(data))
    data["report"].pop("seconds")
    if data["report"].get("start_system"):
        data["report"]["start_system"].pop("source")
    for sub in data["report"]["subsets"]:
        sub.pop("seconds")
    return data


# --- the timeout in Python ------------------------------------------------------------------


@pytest.mark.parametrize("value", [0, 0.0, -1.0, math.nan, math.inf, "1", True])
def test_invalid_timeouts_are_input_errors(value):
    with pytest.raises(InputError, match="timeout"):
        cs.solve(cs.example("table3"), timeout=value)
    with pytest.raises(InputError, match="timeout"):
        cs.solve(cs.example("fig4"), timeout=value)


def test_a_full_solve_is_complete_and_a_timeout_that_does_not_fire_changes_nothing():
    full = cs.solve(cs.example("table3"), all=True, threads=2)
    assert full.complete and full.stopped is None and full.unfinished() == []
    check_report(full.report)
    assert all(sub["done"] and sub["untracked"] == 0 for sub in full.report["subsets"])
    bounded = cs.solve(cs.example("table3"), all=True, threads=1, timeout=600)
    assert bounded.complete
    one, two = without_times(full.to_dict()), without_times(bounded.to_dict())
    one["report"].pop("threads"), two["report"].pop("threads")
    assert one == two
    closed = cs.solve(cs.example("fig4"), timeout=600)
    assert closed.complete and closed.report["stopped"] is None


@pytest.fixture(scope="module")
def partial() -> tuple[cs.SolveResult, float]:
    """The 8-cable robot solved for 0.3 s from the generic start solutions (whether its own
    start system is cached depends on the tests run before), with the path statuses, and the
    seconds it took."""
    start = time.monotonic()
    res = cs.solve(
        cs.example("cogiro8"), all=True, timeout=0.3, threads=2, paths=True, prepare=False
    )
    return res, time.monotonic() - start


def test_a_timeout_returns_a_partial_result_that_says_so(partial):
    res, seconds = partial
    assert seconds < 1.5, seconds
    assert not res.complete and res.stopped == "timeout"
    assert "incomplete (stopped: timeout)" in repr(res)
    check_report(res.report)
    unfinished = res.unfinished()
    assert unfinished and all(not sub["done"] for sub in unfinished)
    untracked = sum(sub["untracked"] for sub in res.report["subsets"])
    paths = sum(sub["paths"] for sub in res.report["subsets"])
    assert paths == 28 * 40 + 56 * 140 + 70 * 216 + 56 * 156 + 28 * 24
    assert 0 < untracked < paths
    for sub in res.report["subsets"]:
        statuses = res.path_statuses(sub["taut"])
        assert len(statuses) == sub["paths"]
        assert statuses.count(cs.PathStatus.UNTRACKED) == sub["untracked"]
        assert statuses.count(cs.PathStatus.SUCCESS) == sub["finite"]
    # What was found is real: every listed equilibrium is one, at its pose.
    for eq in res:
        check = cs.check(res.robot, eq.pose, taut=list(eq.taut))
        assert check.equilibrium


def test_a_partial_solve_follows_the_json_schema(partial):
    pytest.importorskip("jsonschema")
    from cablestatics import schema

    document = json.loads(json.dumps(partial[0].to_dict()))
    schema.validate(document, "solve")
    assert any(
        "untracked" in sub["path_status"] and sub["done"] is False
        for sub in document["report"]["subsets"]
    )


def test_an_exception_in_the_progress_callback_stops_the_solve_promptly():
    start = time.monotonic()

    def progress(done: int, total: int) -> None:
        if time.monotonic() - start > 0.3:
            raise RuntimeError("enough")

    with pytest.raises(RuntimeError, match="enough"):
        cs.solve(cs.example("cogiro8"), progress=progress, threads=2)
    assert time.monotonic() - start < 1.5


# --- the timeout on the command line --------------------------------------------------------


@pytest.mark.parametrize("value", ["0", "-1", "nan", "inf", "abc"])
def test_cli_invalid_timeout_is_one_line_error(run, value):
    code, out, err = run(["solve", "table3", f"--timeout={value}"])
    assert code == 2
    assert out == ""
    assert err.startswith("error: ") and err.count("\n") == 1 and "timeout" in err


def test_cli_timeout_on_cogiro8_returns_partial_json_and_warns():
    start = time.monotonic()
    proc = subprocess.run(
        [sys.executable, "-m", "cablestatics", "solve", "cogiro8", "--timeout", "1", "--json"],
        capture_output=True,
        text=True,
        cwd=REPO,
        timeout=120,
        check=False,
    )
    wall = time.monotonic() - start
    assert proc.returncode == 0, proc.stderr
    data = json.loads(proc.stdout)
    report = data["report"]
    assert report["complete"] is False and report["stopped"] == "timeout"
    assert report["seconds"] < 1.5, report["seconds"]
    # Interpreter start and imports come on top of the solve.
    assert wall < 4.0, wall
    check_report(report)
    unfinished = [sub for sub in report["subsets"] if not sub["done"]]
    assert unfinished
    warning = [line for line in proc.stderr.splitlines() if "stopped by timeout" in line]
    assert len(warning) == 1
    # The warning names the first unfinished subsets and counts the rest; the JSON has them all.
    shown = unfinished[:WARNING_SUBSETS]
    for sub in shown:
        name = "{" + ",".join(str(i + 1) for i in sub["taut"]) + "}"
        assert f"{name} ({sub['untracked']})" in warning[0]
    assert warning[0].count("{") == len(shown)
    if len(unfinished) > WARNING_SUBSETS:
        more = len(unfinished) - WARNING_SUBSETS
        assert f"and {more} more (see the --json report)" in warning[0]
    assert len(warning[0]) < 1000


def test_cli_timeout_table_mentions_the_incomplete_solve(run):
    code, out, err = run(["solve", "cogiro8", "--timeout", "0.2", "--threads", "2"])
    assert code == 0, err
    assert "incomplete: stopped by timeout" in out
    assert "untracked" in out
    assert "warning: stopped by timeout" in err


# --- Ctrl-C -----------------------------------------------------------------------------------


def interrupt(proc: subprocess.Popen, after: float) -> tuple[float, str, str]:
    """Send SIGINT to ``proc`` after ``after`` seconds; seconds until it ended, stdout, stderr."""
    time.sleep(after)
    assert proc.poll() is None, "the solve ended before it was interrupted"
    sent = time.monotonic()
    proc.send_signal(signal.SIGINT)
    out, err = proc.communicate(timeout=60)
    return time.monotonic() - sent, out, err


#: The 8-cable solve on the command line, from the generic start solutions (the tests' cache is
#: empty, and an interrupted preparation has found nothing to print).
SOLVE_COGIRO = [sys.executable, "-m", "cablestatics", "solve", "cogiro8", "--threads", "2"]
SOLVE_COGIRO += ["--no-prepare"]


def test_ctrl_c_on_the_cli_prints_what_was_found_and_exits_130_at_once():
    proc = subprocess.Popen(
        [*SOLVE_COGIRO, "--json"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        cwd=REPO,
    )
    seconds, out, err = interrupt(proc, 2.0)
    assert seconds < 1.0, seconds
    assert proc.returncode == 130
    # What was found, marked incomplete, as with --timeout.
    document = json.loads(out)
    report = document["report"]
    assert (report["complete"], report["stopped"]) == (False, "interrupted")
    check_report(report)
    assert any(not sub["done"] for sub in report["subsets"])
    assert len(document["equilibria"]) <= report["equilibria"]
    # Before a long run the CLI says how many paths it tracks; then the warnings of --timeout.
    *before, last = err.splitlines()
    assert last.startswith("warning: stopped by interrupted: "), last
    assert "InterruptedWarning" not in err and "Traceback" not in err
    assert all(line.startswith(("preparing", "solving", "warning: ")) for line in before), before


def test_ctrl_c_on_the_cli_table_prints_the_incomplete_solve():
    proc = subprocess.Popen(
        SOLVE_COGIRO,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        cwd=REPO,
    )
    seconds, out, err = interrupt(proc, 2.0)
    assert seconds < 1.0, seconds
    assert proc.returncode == 130
    assert "incomplete: stopped by interrupted" in out
    assert "warning: stopped by interrupted" in err


CHILD = """
import json, sys, warnings
import cablestatics as cs
robot = cs.example("cogiro8")
print("ready", flush=True)
with warnings.catch_warnings(record=True) as caught:
    warnings.simplefilter("always")
    res = cs.solve(robot, threads=2, prepare=False)
kinds = [type(w.message).__name__ for w in caught]
print(json.dumps({"complete": res.complete, "stopped": res.stopped, "kinds": kinds,
                  "unfinished": len(res.unfinished()), "found": res.report["equilibria"]}),
      flush=True)
"""


def test_ctrl_c_in_python_returns_what_was_found_marked_incomplete_at_once():
    proc = subprocess.Popen(
        [sys.executable, "-c", CHILD],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        cwd=REPO,
    )
    assert proc.stdout is not None
    assert proc.stdout.readline() == "ready\n"
    seconds, out, err = interrupt(proc, 1.0)
    assert seconds < 1.0, seconds
    assert (proc.returncode, err) == (0, "")
    outcome = json.loads(out)
    assert (outcome["complete"], outcome["stopped"]) == (False, "interrupted")
    assert outcome["kinds"] == ["InterruptedWarning"]
    assert outcome["unfinished"] > 0


def test_a_keyboard_interrupt_of_the_progress_callback_returns_the_partial_result():
    calls: list[int] = []

    def stop(done: int, total: int) -> None:
        calls.append(done)
        if len(calls) == 2:
            raise KeyboardInterrupt

    with pytest.warns(cs.InterruptedWarning, match="solve interrupted"):
        res = cs.solve(cs.example("cogiro8"), threads=2, progress=stop, prepare=False)
    assert (res.complete, res.stopped) == (False, "interrupted")
    check_report(res.report)
    assert res.unfinished() and res.report["equilibria"] >= len(res)
    document = json.loads(json.dumps(res.to_dict()))
    assert cs.load_result(document).to_dict() == document


def test_another_exception_of_the_progress_callback_is_raised():
    def fail(done: int, total: int) -> None:
        raise RuntimeError("stop here")

    with pytest.raises(RuntimeError, match="stop here"):
        cs.solve(cs.example("cogiro8"), threads=2, progress=fail, prepare=False)


# --- memory -----------------------------------------------------------------------------------


# The peak resident size of this process's memory (VmHWM), not getrusage's ru_maxrss, which
# Linux carries over from the parent across fork and exec: under a large pytest run it would
# report the parent's peak.
MEASURE = """
import json, sys
import cablestatics as cs
res = cs.solve(cs.example("cogiro8"), all=True, timeout=float(sys.argv[1]), threads=2)
tracked = sum(s["paths"] - s["untracked"] for s in res.report["subsets"])
status = open("/proc/self/status").read()
peak = next(int(l.split()[1]) for l in status.splitlines() if l.startswith("VmHWM:")) / 1024.0
print(json.dumps({"peak_mb": peak, "tracked": tracked, "complete": res.complete}))
"""


def test_peak_memory_of_an_8_cable_solve_stays_bounded():
    runs = []
    for seconds in ("0.5", "4"):
        proc = subprocess.run(
            [sys.executable, "-c", MEASURE, seconds],
            capture_output=True,
            text=True,
            cwd=REPO,
            timeout=120,
            check=True,
        )
        runs.append(json.loads(proc.stdout))
    short, long = runs
    assert long["tracked"] > short["tracked"] > 0
    assert long["peak_mb"] < PEAK_RSS_MB, runs
    # Memory does not grow with the paths tracked: many times the paths, a few MB more at most.
    assert long["peak_mb"] - short["peak_mb"] < 50, runs
