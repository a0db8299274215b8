"""The ``solve`` command of the ``cablestatics`` command line.

Registered on the command group by :mod:`cablestatics.cli.app`, which also turns errors into one
line on stderr and the exit code (2 for bad input).
"""

from __future__ import annotations

import json
import math
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import click
from rich.console import Console
from rich.markup import escape

from .._shared import options as _options
from ..equilibrium import Equilibrium
from ..errors import InputError
from ..reach import why_none_is_feasible
from ..solve import METHODS, SolveResult, solve
from ..start_system import cached, load_start_system, plan, preparation_estimate, resolve
from .common import (
    lengths_option,
    load_robot_argument,
    table_options,
    threads_option,
    tolerance_options,
    tolerances_of,
    with_lengths,
)
from .display import make_console, print_equilibria, print_families
from .prepare import announce

__all__ = [
    "DEFAULT_SOLVE_EXAMPLE",
    "solve_command",
]

#: Robot of ``cablestatics solve`` without a ROBOT argument.
DEFAULT_SOLVE_EXAMPLE = "table3"


#: Taut subsets a warning lists by name; past that it gives the count and points to the report.
WARNING_SUBSETS = 8


def _subsets(result: SolveResult, subsets: Sequence[dict[str, Any]], key: str) -> str:
    """The subsets by their cables' names, each with its count ``key`` in brackets: at most
    :data:`WARNING_SUBSETS` of them, then how many more."""
    names = result.robot.names
    listed = [
        "{" + ",".join(names[i] for i in sub["taut"]) + "}" + f" ({sub.get(key, 0)})"
        for sub in subsets[:WARNING_SUBSETS]
    ]
    more = len(subsets) - WARNING_SUBSETS
    if more > 0:
        listed.append(f"and {more} more (see the --json report)")
    return ", ".join(listed)


def _failed_paths_warning(result: SolveResult) -> str | None:
    """The warning for paths the tracker gave up on (equilibria may be missing), or None."""
    bad = [sub for sub in result.report.get("subsets") or [] if sub.get("failed")]
    if not bad:
        return None
    count = sum(int(sub["failed"]) for sub in bad)
    return (
        f"warning: {count} path(s) failed after a conservative retry, in taut subsets "
        f"{_subsets(result, bad, 'failed')}: equilibria of those subsets may be missing"
    )


def _unfinished_warning(result: SolveResult) -> str | None:
    """The warning for a solve that stopped before every taut subset was solved, or None."""
    if result.complete:
        return None
    unfinished = result.unfinished()
    untracked = sum(int(sub.get("untracked", 0)) for sub in unfinished)
    return (
        f"warning: stopped by {result.stopped or 'a limit'}: {len(unfinished)} taut subset(s)"
        f" not solved to their end, {untracked} path(s) untracked (per subset in brackets): "
        f"{_subsets(result, unfinished, 'untracked')}; equilibria of those subsets may be missing"
    )


def _nothing_found(result: SolveResult, show_all: bool) -> str:
    """The line printed instead of the table when no equilibrium is listed, with why none is
    feasible: the cables that cannot be taut together, and what is wrong with each real
    equilibrium (solved again with ``all=True`` when only the feasible ones were kept)."""
    head = "no equilibrium" + ("" if show_all else " is feasible")
    equilibria = result.equilibria
    if not show_all and result.report["equilibria"] and result.complete:
        options = {key: result.report[key] for key in ("seed", "threads") if key in result.report}
        equilibria = solve(result.robot, all=True, progress=False, **options).equilibria
    return f"{head}: {why_none_is_feasible(result.robot, equilibria)}"


def _indeterminate(console: Console, equilibria: Sequence[Equilibrium]) -> None:
    """One line per statically indeterminate equilibrium: the range of each tension, and
    whether it is stable at every admissible distribution (or the class at each vertex)."""
    for number, eq in enumerate(equilibria, start=1):
        if eq.tension_range is None:
            continue
        ranges = ", ".join(
            f"{eq.cable_names[i]}: {eq.tension_range[i, 0]:.4g}..{eq.tension_range[i, 1]:.4g}"
            for i in eq.taut
        )
        classes = eq.vertex_stability or []
        if eq.stable_distributions == "every":
            stability = "; stable at every admissible distribution"
        elif len(set(classes)) > 1:
            stability = "; classes at the vertices " + ", ".join(classes)
        else:
            stability = ""
        console.print(
            f"#{number} statically indeterminate (tensions listed: the mean of the"
            f" {len(classes)} vertices of the admissible distributions); tension ranges"
            f" {ranges}{stability}",
            soft_wrap=True,
        )


def _summary(result: SolveResult) -> str:
    """One line: what the solver did and what it found."""
    report = result.report
    parts = [str(report.get("method", "?"))]
    if "seed" in report:
        parts[0] += f" (seed {report['seed']})"
    modes = [
        f"mode {m.get('mode')} {m.get('real_roots', '?')} real of {m.get('degree', '?')} roots"
        + (f", {m['failed']} failed" if m.get("failed") else "")
        for m in report.get("modes", [])
    ]
    if modes:
        parts.append(", ".join(modes))
    subsets = report.get("subsets") or []
    if subsets:
        total = {
            key: sum(int(sub.get(key, 0)) for sub in subsets)
            for key in ("paths", "finite", "singular", "at_infinity", "failed", "untracked")
        }
        parts.append(
            f"{len(subsets)} taut subsets, {total['paths']} paths: {total['finite']} finite, "
            f"{total['singular']} singular, {total['at_infinity']} at infinity, "
            f"{total['failed']} failed"
            + (f", {total['untracked']} untracked" if total["untracked"] else "")
        )
    if not result.complete:
        parts.append(f"incomplete: stopped by {result.stopped}")
    single = report.get("single_cable")
    if single:
        parts.append(
            f"{single.get('kept', 0)} of {single.get('candidates', 0)} one-cable candidates kept"
        )
    parts.append(
        f"{report['equilibria']} equilibria, {report['feasible']} feasible, "
        f"{report['stable']} stable"
    )
    tried = [eq for eq in result.equilibria if eq.certified is not None and eq.family is None]
    if tried:
        proved = sum(bool(eq.certified) for eq in tried)
        parts.append(f"{proved} of {len(tried)} listed isolated equilibria certified")
    if "seconds" in report:
        parts.append(f"{1e3 * float(report['seconds']):.3g} ms")
    line = "; ".join(parts)
    if not result.all and len(result) != report["equilibria"]:
        line += f" (showing the feasible ones; --all shows all {report['equilibria']})"
    return line


@click.command("solve")
@click.argument("robot", required=False)
@lengths_option
@click.option("--all", "show_all", is_flag=True, help="List infeasible equilibria too.")
@click.option(
    "--method",
    type=click.Choice(list(METHODS)),
    default="auto",
    show_default=True,
    help="Solution method; auto picks the closed form for 2 cables, the homotopy otherwise.",
)
@click.option("--seed", type=click.IntRange(min=0), default=0, show_default=True, help="Seed.")
@threads_option(
    "Worker threads of the homotopy; 0 uses every core. The result does not depend on it."
)
@click.option(
    "--timeout",
    type=float,
    metavar="SECONDS",
    help="Wall-clock budget of the homotopy; when it passes, print what was found, warn on "
    "stderr which taut subsets were not solved to their end, and exit with 0.",
)
@click.option(
    "--no-prepare",
    "no_prepare",
    is_flag=True,
    help="Track the generic start solutions of every taut subset instead of the robot's own "
    "start system (see `cablestatics prepare`).",
)
@click.option(
    "--start-system",
    "start_file",
    type=click.Path(dir_okay=False, path_type=Path),
    help="The robot's start system, from `cablestatics prepare -o FILE` (default: the cache).",
)
@tolerance_options
@table_options
@click.option("--json", "as_json", is_flag=True, help="Print the result as JSON.")
def solve_command(
    robot: str | None,
    lengths: tuple[float, ...] | None,
    show_all: bool,
    method: str,
    seed: int,
    threads: int,
    timeout: float | None,
    no_prepare: bool,
    start_file: Path | None,
    orientation: str,
    wide: bool,
    as_json: bool,
    **tolerances: float,
) -> None:
    """Every equilibrium of ROBOT for its cable lengths (the direct problem).

    ROBOT is a robot file (TOML) or the name of a built-in example; without it, the paper's
    Table III robot. Lists the feasible equilibria (all real ones with --all), as in the paper's
    Table I: G and theta in the paper's frame (origin at the first anchor, z along the weight).

    With --timeout the solve stops starting paths once SECONDS have passed and prints what it
    found; the JSON report then has "complete": false and "stopped": "timeout", and "done":
    false for each unfinished subset. Ctrl-C stops at once, prints nothing and exits with 130.
    """
    if timeout is not None and not (math.isfinite(timeout) and timeout > 0):
        raise InputError(f"--timeout: must be a finite number of seconds > 0, got {timeout:g}")
    threads = _options.threads(threads)
    tol = tolerances_of(tolerances)
    model = with_lengths(load_robot_argument(robot, DEFAULT_SOLVE_EXAMPLE), lengths)
    if no_prepare and start_file is not None:
        raise InputError("--no-prepare and --start-system exclude each other")
    start = None
    if start_file is not None:
        start = load_start_system(start_file)
    use_own = not no_prepare
    if method == "homotopy" or (method == "auto" and model.n_cables != 2):
        began = time.monotonic()
        if start is None and use_own and cached(model) is None:
            announce(
                "preparing this robot's start system (once)",
                *preparation_estimate(model, threads),
            )
        # As in solve(): a preparation gets half of a time budget, or the generic start is used.
        start = resolve(
            model,
            start,
            use_own,
            timeout=None if timeout is None else timeout / 2,
            seed=seed,
            threads=threads,
        )
        use_own = start is not None
        if timeout is not None:
            timeout = max(timeout - (time.monotonic() - began), 1e-3)
        announce("solving", *plan(model, start, threads))
    result = solve(
        model,
        method=method,
        all=show_all,
        seed=seed,
        threads=threads,
        timeout=timeout,
        prepare=use_own,
        start_system=start,
        tol=tol,
    )
    for warning in (_failed_paths_warning(result), _unfinished_warning(result)):
        if warning is not None:
            click.echo(warning, err=True)
    if as_json:
        click.echo(json.dumps(result.to_dict(), indent=2))
        return
    console = make_console()
    rho = ", ".join(f"{v:g}" for v in result.lengths)
    console.print(f"[bold]{escape(model.name)}[/bold]  lengths ({rho})", soft_wrap=True)
    if len(result):
        print_equilibria(console, model, result.equilibria, orientation=orientation, wide=wide)
        print_families(console, result.equilibria)
        _indeterminate(console, result.equilibria)
    else:
        console.print(_nothing_found(result, show_all), markup=False, soft_wrap=True)
    console.print(_summary(result), markup=False, soft_wrap=True)
