"""The ``solve``, ``ik`` and ``plot`` commands of the ``cablestatics`` command line.

Registered on the command group by :mod:`cablestatics.cli`, which also turns errors into one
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
from rich import box
from rich.console import Console
from rich.markup import escape
from rich.table import Table

from .._shared import options as _options
from .._shared.atomic import atomic_path
from ..equilibrium import Equilibrium
from ..errors import InputError
from ..inverse import inverse
from ..robot import Robot
from ..solve import METHODS, SolveResult, solve
from ..start_system import cached, load_start_system, plan, preparation_estimate, resolve
from ..twocable.inverse import InverseResult, inverse_two_cable
from .common import Numbers, dpi_option, lengths_option, load_robot_argument, with_lengths
from .prepare import announce

__all__ = [
    "DEFAULT_SOLVE_EXAMPLE",
    "DEFAULT_TWO_CABLE_EXAMPLE",
    "ik_command",
    "plot_command",
    "solve_command",
]

#: Robot of ``cablestatics solve`` without a ROBOT argument.
DEFAULT_SOLVE_EXAMPLE = "table3"
#: ``ik`` and ``plot`` are for 2-cable robots: the paper's Fig. 4 robot by default.
DEFAULT_TWO_CABLE_EXAMPLE = "fig4"


def _position(eq: Equilibrium) -> str:
    if eq.plane_position is not None:
        x, z = eq.plane_position
        return f"({x:+.4f}, {z:+.4f})"
    return "(" + ", ".join(f"{v:+.4f}" for v in eq.position) + ")"


def _angle(theta: float | None) -> str:
    """Theta with 4 decimals in [0, 2 pi): an angle a hair below 2 pi prints as 0."""
    if theta is None:
        return "-"
    turn = 2.0 * math.pi
    value = theta % turn
    if value >= turn - 0.5e-4:
        value = 0.0
    return f"{value:.4f}"


def _status(eq: Equilibrium) -> str:
    if eq.stable:
        return "[bold green]stable[/bold green]"
    if eq.feasible:
        return "feasible"
    return "[dim]infeasible[/dim]"


def _euler(eq: Equilibrium) -> str:
    """The paper's Euler parameters (e0 = 1 unless a half-turn) of an equilibrium."""
    return "(" + ", ".join(f"{v:+.6f}" for v in eq.pose.euler_parameters) + ")"


def _equilibria_table(
    robot: Robot, equilibria: Sequence[Equilibrium], *, lengths: bool = False
) -> Table:
    """The paper's layouts: Table I for 2-cable robots (number, mode, G, theta, tensions, both
    classes, status), Tables III-IV otherwise (number, Euler parameters, G, tensions, class)."""
    table = Table(box=box.SIMPLE_HEAD, pad_edge=False, show_edge=False)
    plane = all(eq.plane_position is not None for eq in equilibria)
    if plane:
        columns = ["#", "mode", "G (x, z)", "theta"]
    else:
        columns = ["#", "(e0, e1, e2, e3)", "G (x, y, z)"]
    if lengths:
        columns += [f"rho {escape(name)}" for name in robot.names]
    columns += [f"tau {escape(name)}" for name in robot.names]
    columns += ["planar H_r", "spatial H_r"] if plane else ["H_r"]
    multiple = any(eq.multiplicity != 1 for eq in equilibria)
    if multiple:
        columns.append("mult.")
    left = {"mode", "planar H_r", "spatial H_r", "H_r"}
    for column in columns:
        table.add_column(column, justify="left" if column in left else "right", no_wrap=True)
    table.add_column("", no_wrap=True)
    for number, eq in enumerate(equilibria, start=1):
        taut = set(eq.taut)
        if plane:
            row = [str(number), eq.mode or "-", _position(eq), _angle(eq.theta)]
        else:
            row = [str(number), _euler(eq), _position(eq)]
        if lengths:
            row += [f"{rho:.4f}" for rho in eq.cable_lengths]
        row += [
            f"{round(float(t), 2) + 0.0:+.2f}" if i in taut else "slack"
            for i, t in enumerate(eq.tensions)
        ]
        if plane:
            row += [escape(eq.planar_stability or "n/a"), escape(eq.stability)]
        else:
            row.append(escape(eq.stability))
        if multiple:
            row.append(str(eq.multiplicity))
        row.append(_status(eq))
        table.add_row(*row)
    return table


def _families(console: Console, equilibria: Sequence[Equilibrium]) -> None:
    """One line per kind of family: which equilibria are not isolated, and why."""
    members: dict[str, list[int]] = {}
    for number, eq in enumerate(equilibria, start=1):
        if eq.family is not None:
            members.setdefault(eq.family, []).append(number)
    for family, numbers in members.items():
        which = (
            "every equilibrium"
            if len(numbers) == len(equilibria) > 1
            else ", ".join(f"#{k}" for k in numbers)
        )
        console.print(f"not isolated ({escape(family)}): {which}", soft_wrap=True)
    for number, eq in enumerate(equilibria, start=1):
        arcs = eq.family_arcs
        if arcs is None or arcs == [(-math.pi, math.pi)]:
            continue
        text = (
            ", ".join(f"[{math.degrees(lo):.4g}, {math.degrees(hi):.4g}]" for lo, hi in arcs)
            or "none"
        )
        console.print(
            f"#{number} feasible for rotation angles (degrees, from the listed pose): {text}",
            soft_wrap=True,
        )


def _failed_paths_warning(result: SolveResult) -> str | None:
    """The warning for paths the tracker gave up on (equilibria may be missing), or None."""
    bad = [sub for sub in result.report.get("subsets") or [] if sub.get("failed")]
    if not bad:
        return None
    count = sum(int(sub["failed"]) for sub in bad)
    where = ", ".join(
        "{" + ",".join(str(i + 1) for i in sub["taut"]) + "}" + f" ({sub['failed']})" for sub in bad
    )
    return (
        f"warning: {count} path(s) failed after a conservative retry, in taut subsets {where}:"
        " equilibria of those subsets may be missing"
    )


def _subset_name(sub: dict[str, Any]) -> str:
    return "{" + ",".join(str(i + 1) for i in sub["taut"]) + "}"


def _unfinished_warning(result: SolveResult) -> str | None:
    """The warning for a solve that stopped before every taut subset was solved, or None."""
    if result.complete:
        return None
    unfinished = result.unfinished()
    untracked = sum(int(sub.get("untracked", 0)) for sub in unfinished)
    where = ", ".join(f"{_subset_name(sub)} ({sub.get('untracked', 0)})" for sub in unfinished)
    return (
        f"warning: stopped by {result.stopped or 'a limit'}: {len(unfinished)} taut subset(s)"
        f" not solved to their end, {untracked} path(s) untracked (per subset in brackets): "
        f"{where}; equilibria of those subsets may be missing"
    )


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


def _console() -> Console:
    """Rich console; wide when the output is not a terminal, so table rows never wrap."""
    console = Console(highlight=False)
    if not console.is_terminal:
        console = Console(highlight=False, width=200)
    return console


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
@click.option(
    "--threads",
    type=click.IntRange(min=0),
    default=0,
    show_default=True,
    help="Worker threads of the homotopy; 0 uses every core. The result does not depend on it.",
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
    as_json: bool,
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
    )
    for warning in (_failed_paths_warning(result), _unfinished_warning(result)):
        if warning is not None:
            click.echo(warning, err=True)
    if as_json:
        click.echo(json.dumps(result.to_dict(), indent=2))
        return
    console = _console()
    rho = ", ".join(f"{v:g}" for v in result.lengths)
    console.print(f"[bold]{escape(model.name)}[/bold]  lengths ({rho})", soft_wrap=True)
    if len(result):
        console.print(_equilibria_table(model, result.equilibria))
        _families(console, result.equilibria)
        _indeterminate(console, result.equilibria)
    else:
        console.print("no equilibrium" + ("" if show_all else " is feasible"))
    console.print(_summary(result), markup=False, soft_wrap=True)


def _print_inverse(console: Console, result: InverseResult) -> None:
    given = ", ".join(f"{k} {v}" for k, v in result.query.items() if v is not None)
    console.print(f"[bold]{escape(result.robot.name)}[/bold]  given {escape(given)}")
    if len(result):
        console.print(_equilibria_table(result.robot, result.solutions, lengths=True))
    for family in result.families:
        where = f"x = {family.x:g}" if family.x is not None else f"z = {family.z:g}"
        console.print(
            f"family: {family.kind} {where} (mode {family.mode}, theta {family.theta:.4f}): "
            f"{escape(family.description)}",
            soft_wrap=True,
        )
    if not len(result) and not result.families:
        console.print("no solution")
    else:
        console.print(
            f"{len(result)} solutions, {len(result.feasible())} feasible, "
            f"{len(result.stable())} stable"
            + (f"; {len(result.families)} families" if result.families else "")
        )


def _taut_names(robot: Robot, names: str | None) -> list[int] | None:
    """Cable indices of the comma-separated cable names of --taut."""
    if names is None:
        return None
    indices = []
    for name in (part.strip() for part in names.split(",")):
        if not name:
            raise InputError(f"--taut: empty cable name in {names!r}")
        try:
            indices.append(robot.cable_index(name))
        except InputError as err:
            raise InputError(f"--taut: {err}") from None
    return indices


def _print_report(console: Console, report: dict[str, Any]) -> None:
    console.print(
        f"paths {report['paths']}: {report['finite']} finite, {report['real']} real, "
        f"{report['singular']} singular, {report['at_infinity']} at infinity, "
        f"{report['failed']} failed ({1000 * report['seconds']:.1f} ms)",
        markup=False,
        soft_wrap=True,
    )


@click.command("ik")
@click.argument("robot")
@click.option("--position", type=Numbers(3, "x,y,z"), help="Position of G (base frame): x,y,z.")
@click.option(
    "--fix",
    "fix",
    multiple=True,
    metavar="EI/EJ=R",
    help="Quaternion ratio, e.g. e1/e0=0.2 or e1=0.2 (for e1/e0); m - 3 of them. Repeatable.",
)
@click.option("--taut", metavar="NAMES", help="Taut cables by name, e.g. 1,2,3 (with --position).")
@click.option("--seed", type=click.IntRange(min=0), default=0, show_default=True, help="Seed.")
@click.option("--mode", metavar="I|II", help="Operation mode, I or II.")
@click.option("--theta", type=float, help="Angle theta of the platform, radians.")
@click.option("--x", "x", type=float, help="x of G in the paper's frame.")
@click.option("--z", "z", type=float, help="z of G in the paper's frame (along the weight).")
@click.option("--target", type=Numbers(2, "xd,zd"), help="Desired position of G: xd,zd.")
@click.option("--json", "as_json", is_flag=True, help="Print the result as JSON.")
def ik_command(
    robot: str,
    position: tuple[float, float, float] | None,
    fix: tuple[str, ...],
    taut: str | None,
    seed: int,
    mode: str | None,
    theta: float | None,
    x: float | None,
    z: float | None,
    target: tuple[float, float] | None,
    as_json: bool,
) -> None:
    """Poses, cable lengths and tensions of ROBOT from assigned coordinates.

    With --position x,y,z (base frame): every orientation that holds G there with 3 to 5 taut
    cables (all of them by default, or --taut), and the lengths that put it there. With m taut
    cables give m - 3 quaternion ratios by --fix, e.g. --fix e1/e0=0.2 (e1=0.2 is short for
    it; the linear condition e1 - 0.2 e0 = 0 also admits e0 = e1 = 0).

    For a 2-cable ROBOT, without --position: the orientation (--mode, --theta) and one of
    --x, --z or --target, or the position (--x and --z, optionally --mode). These coordinates
    are in the paper's frame: origin at the first anchor, z along the weight, x horizontal
    towards the second anchor.
    """
    model = load_robot_argument(robot, DEFAULT_TWO_CABLE_EXAMPLE)
    if position is not None:
        planar = [
            f"--{name}"
            for name, value in (
                ("mode", mode),
                ("theta", theta),
                ("x", x),
                ("z", z),
                ("target", target),
            )
            if value is not None
        ]
        if planar:
            raise InputError(
                f"--position cannot be combined with {', '.join(planar)} (the 2-cable "
                "coordinates of the paper's frame)"
            )
        result = inverse(model, position, fix=list(fix), taut=_taut_names(model, taut), seed=seed)
    else:
        if fix or taut is not None:
            raise InputError("--fix and --taut go with --position x,y,z")
        result = inverse_two_cable(
            model,
            mode=mode,
            theta=theta,
            x=x,
            z=z,
            target=target,
        )
    if as_json:
        click.echo(json.dumps(result.to_dict(), indent=2))
    else:
        console = _console()
        _print_inverse(console, result)
        if result.report is not None:
            _print_report(console, result.report)


def _default_index(result: SolveResult) -> int:
    for wanted in (lambda eq: eq.stable, lambda eq: eq.feasible):
        for number, eq in enumerate(result.equilibria, start=1):
            if wanted(eq):
                return number
    return 1


def save_figure(fig: Any, output: Path, dpi: int) -> None:
    formats = fig.canvas.get_supported_filetypes()
    suffix = output.suffix.lower().lstrip(".")
    if suffix not in formats:
        listed = ", ".join(f".{f}" for f in sorted(formats))
        raise InputError(f'-o: unknown image format "{output.suffix}" (use one of {listed})')
    if not output.parent.is_dir():
        raise InputError(f"-o: directory {output.parent} does not exist")
    try:
        with atomic_path(output) as temporary:
            fig.savefig(temporary, dpi=dpi)
    except OSError as err:
        raise InputError(f"-o: cannot write {output}: {err.strerror or err}") from None


@click.command("plot")
@click.argument("robot", required=False)
@click.option(
    "-o",
    "--output",
    type=click.Path(dir_okay=False, path_type=Path),
    required=True,
    help="Image file to write (.png, .pdf, .svg, ...).",
)
@click.option(
    "--kind",
    type=click.Choice(["coupler", "configuration"]),
    default="coupler",
    show_default=True,
    help="Coupler curves with the equilibria, or one configuration.",
)
@click.option(
    "--index",
    type=click.IntRange(min=1),
    help="Configuration to draw: its # in `cablestatics solve --all` (default: the first "
    "stable one, else the first feasible one).",
)
@lengths_option
@dpi_option
def plot_command(
    robot: str | None,
    output: Path,
    kind: str,
    index: int | None,
    lengths: tuple[float, ...] | None,
    dpi: int,
) -> None:
    """Draw the coupler curves and equilibria of a 2-cable ROBOT, or one configuration.

    ROBOT is a robot file (TOML) or the name of a built-in example; without it, the paper's
    Fig. 4 robot. The equilibria are those of `cablestatics solve ROBOT --all`, numbered alike.
    """
    model = with_lengths(load_robot_argument(robot, DEFAULT_TWO_CABLE_EXAMPLE), lengths)
    if kind == "coupler" and index is not None:
        raise InputError("--index applies to --kind configuration")
    if kind == "coupler" and model.n_cables != 2:
        raise InputError(
            f"coupler curves are for 2-cable robots (this one has {model.n_cables}); "
            "use --kind configuration"
        )
    result = solve(model, method="auto", all=True)
    from ..viz import plot2d as plot

    if kind == "coupler":
        fig = plot.plot_coupler_curves(model, result)
    else:
        if not len(result):
            raise InputError("the robot has no equilibrium to draw for these lengths")
        number = _default_index(result) if index is None else index
        if not 1 <= number <= len(result):
            raise InputError(f"--index: {number} is out of range (1 to {len(result)})")
        fig = plot.plot_configuration(model, result[number - 1], number=number)
    try:
        save_figure(fig, output, dpi)
    finally:
        plot.plt.close(fig)
    click.echo(f"wrote {output}")
