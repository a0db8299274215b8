"""The ``paper`` command: the paper's Tables I-IV recomputed from the cable lengths, beside the
printed values.

Every table is solved from the cable lengths of its built-in example robot alone
(:func:`cablestatics.paper.reproduction`) and printed row by row in the paper's columns: the
printed row, the computed equilibrium paired with it and their differences. Below each table:
the documented disagreement and its reason, the computed equilibria the table should print but
does not, and the printed rows that were not found.

Exit status: 0 when every printed value is reproduced to its printed precision (one unit in the
last printed digit, 0.01 for tensions; modes and classes exactly), the documented disagreement
(Table I row 13, planar class) apart; 3 (:data:`DRIFT_EXIT_CODE`) when anything else drifts,
with one line ``drift: ...`` per difference on stderr; 2 on bad input; 1 on an internal error.
"""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path
from typing import Any

import click
from rich import box
from rich.console import Console
from rich.markup import escape
from rich.table import Table

from .._shared.atomic import atomic_path
from ..errors import InputError
from ..paper.reproduction import (
    CITATION,
    TABLE_INFO,
    Cell,
    Reproduction,
    RowComparison,
    TableComparison,
    compare_table,
    reproduce,
    table_number,
)
from ..solve import SolveResult

__all__ = ["DRIFT_EXIT_CODE", "paper_command"]

#: Exit status when a computed value differs from the print beyond its precision.
DRIFT_EXIT_CODE = 3

#: The widest table (Table IV) needs about 170 columns; narrower terminals wrap the lines
#: rather than cut the numbers.
_WIDTH = 180

#: The figures that ``-o DIR`` writes: file name and the table whose robot they draw.
FIGURES = {f"fig{info.figure}.png": n for n, info in TABLE_INFO.items() if info.figure}


class TableNumbers(click.ParamType):
    """Comma-separated table numbers, ``1``-``4`` or ``I``-``IV``."""

    name = "tables"

    def get_metavar(self, param: click.Parameter, ctx: click.Context) -> str:
        return "N[,N...]"

    def convert(
        self, value: Any, param: click.Parameter | None, ctx: click.Context | None
    ) -> tuple[int, ...]:
        if isinstance(value, tuple):
            return value
        parts = [part.strip() for part in str(value).split(",") if part.strip()]
        if not parts:
            self.fail("expected a table number, 1-4 or I-IV", param, ctx)
        try:
            return tuple(table_number(part) for part in parts)
        except InputError as err:
            self.fail(str(err), param, ctx)


def _output_dir(output: Path) -> Path:
    """The directory of ``-o``, created if missing."""
    if output.exists() and not output.is_dir():
        raise InputError(f"-o: {output} exists and is not a directory")
    try:
        output.mkdir(parents=True, exist_ok=True)
    except OSError as err:
        raise InputError(f"-o: cannot create directory {output}: {err.strerror or err}") from None
    return output


def _numbered_as_printed(table: TableComparison) -> SolveResult:
    """The table's result with the printed rows' equilibria first, in the printed order (so the
    figure numbers them as the paper does), then the unlisted ones; unprinted ones left out."""
    paired = [row.equilibrium for row in table.rows if row.equilibrium is not None]
    unlisted = [eq for _, eq in table.unlisted]
    return dataclasses.replace(table.result, equilibria=paired + unlisted)


def _write_figures(output: Path, rep: Reproduction, seed: int) -> list[Path]:
    """Figs. 4 and 5: the coupler curves of the robots of Tables I and II with the printed
    equilibria, numbered as in the tables."""
    from ..viz import plot2d as plot

    solved = {table.number: table for table in rep.tables}
    written = []
    for name, number in FIGURES.items():
        table = solved.get(number) or compare_table(number, seed=seed)
        result = _numbered_as_printed(table)
        fig = plot.plot_coupler_curves(result.robot, result)
        rho = ", ".join(f"{v:g}" for v in result.lengths)
        fig.suptitle(
            f"{result.robot.name}\ncable lengths ({rho}); equilibria numbered as in the "
            f"paper's Table {table.info.numeral}",
            fontsize=12,
        )
        path = output / name
        try:
            with atomic_path(path) as temporary:
                fig.savefig(temporary, dpi=150)
        except OSError as err:
            raise InputError(f"-o: cannot write {path}: {err.strerror or err}") from None
        finally:
            plot.plt.close(fig)
        written.append(path)
    return written


#: Computed values are shown with this many more decimals than printed.
_EXTRA_DIGITS = {1: 2, 2: 2, 3: 1, 4: 1}

_STATUS = {
    "match": "match",
    "drift": "[bold red]drift[/bold red]",
    "disagreement": "[yellow]documented[/yellow]",
    "missing": "[bold red]not found[/bold red]",
}


def _styled(text: str, cell: Cell) -> str:
    text = escape(text)
    if cell.status == "drift":
        return f"[bold red]{text}[/bold red]"
    if cell.status == "disagreement":
        return f"[yellow]{text}[/yellow]"
    return text


def _difference(cell: Cell) -> str:
    delta = cell.difference
    if delta is not None:
        return _styled("0" if delta == 0.0 else f"{delta:+.1e}", cell)
    return "" if cell.status == "match" else _styled("differs", cell)


def _comparison_table(table: TableComparison) -> Table:
    """The paper's columns, three lines per printed row: printed, computed, difference."""
    out = Table(box=box.SIMPLE_HEAD, pad_edge=False, show_edge=False)
    out.add_column("Conf.", justify="right", no_wrap=True)
    out.add_column("", no_wrap=True)
    labels = [cell.label for cell in next((r.cells for r in table.rows if r.cells), ())]
    if not labels:
        labels = ["values"]
    for label in labels:
        left = label == "mode" or label.endswith("H_r")
        out.add_column(escape(label), justify="left" if left else "right", no_wrap=True)
    out.add_column("status", no_wrap=True)
    for row in table.rows:
        _add_row(out, row, len(labels))
    return out


def _add_row(out: Table, row: RowComparison, width: int) -> None:
    status = _STATUS[row.status]
    if not row.cells:
        out.add_row(str(row.row), "paper", *["" for _ in range(width)], status, end_section=True)
        return
    out.add_row(str(row.row), "paper", *[escape(c.printed_text()) for c in row.cells], status)
    computed = [_styled(c.computed_text(_EXTRA_DIGITS[row.table]), c) for c in row.cells]
    out.add_row("", f"computed #{row.number}", *computed)
    differences = [_difference(c) for c in row.cells]
    out.add_row("", "[dim]difference[/dim]", *differences, end_section=True)


def _notes(console: Console, table: TableComparison, rep: Reproduction) -> None:
    """Counts, the documented disagreement, unprinted equilibria and rows not found."""
    info, result = table.info, table.result
    paired = sum(row.equilibrium is not None for row in table.rows)
    which = (
        "the paper prints every real equilibrium"
        if info.listed == "all"
        else "the paper prints those with nonnegative tensions"
    )
    line = (
        f"computed {len(result)} real equilibria ({len(result.feasible())} feasible, "
        f"{len(result.stable())} stable); {which}: {len(table.rows)} printed rows, "
        f"{paired} paired with a computed equilibrium"
    )
    if table.unprinted:
        line += f"; {table.unprinted} infeasible ones rightly not printed"
    console.print(line, markup=False, soft_wrap=True)
    for known in rep.disagreements:
        if known.table == info.number:
            console.print(
                f"[yellow]{escape(known.where)}[/yellow]: computed {escape(known.computed)}, "
                f"printed {escape(known.printed)}. {escape(known.reason)}",
                soft_wrap=True,
            )
    for row in table.rows:
        for cell in row.cells:
            if cell.expected != cell.printed:
                console.print(
                    f"Table {info.numeral} row {row.row} {escape(cell.label)}: printed "
                    f"{escape(cell.printed_text())}, read as {escape(str(cell.expected))}",
                    soft_wrap=True,
                )
    for text in table.drifts():
        console.print(f"[bold red]drift[/bold red]: {escape(text)}", soft_wrap=True)


def _print_report(console: Console, rep: Reproduction) -> None:
    which = ("Table " if len(rep.tables) == 1 else "Tables ") + ", ".join(
        t.info.numeral for t in rep.tables
    )
    console.print(
        f"{escape(CITATION)}: {which} recomputed from the robots' cable lengths (seed {rep.seed})",
        soft_wrap=True,
    )
    for table in rep.tables:
        info = table.info
        lengths = ", ".join(f"{v:g}" for v in table.result.lengths)
        console.print()
        console.print(
            f"[bold]Table {info.numeral}[/bold]  {escape(info.caption)}: example "
            f"{info.example}, lengths ({lengths})",
            soft_wrap=True,
        )
        if not info.planar:
            console.print("e0 = 1 and Q = 10 in every printed row", style="dim")
        console.print(_comparison_table(table))
        _notes(console, table, rep)
    console.print()
    rows = sum(len(table.rows) for table in rep.tables)
    if rep.ok:
        line = (
            f"All {rows} printed rows are reproduced to the printed digits (poses to one unit "
            "in the last printed digit, tensions to 0.01, modes and classes exactly)"
        )
        if rep.disagreements:
            where = "; ".join(d.where for d in rep.disagreements)
            line += f", except the documented disagreement at {where} (see above)"
        console.print(line + ".", markup=False, soft_wrap=True)
    else:
        console.print(
            f"[bold red]{len(rep.drifts())} difference(s) from the paper[/bold red] beyond the "
            "printed precision (see the drift lines above).",
            soft_wrap=True,
        )


@click.command("paper")
@click.option(
    "--table",
    "tables",
    type=TableNumbers(),
    multiple=True,
    help="Only these tables: 1-4 or I-IV, comma-separated or repeated (default: all four).",
)
@click.option(
    "-o",
    "--output",
    type=click.Path(path_type=Path),
    metavar="DIR",
    help="Also write Figs. 4 and 5 (coupler curves with the equilibria) as fig4.png and "
    "fig5.png into this directory, created if missing.",
)
@click.option("--json", "as_json", is_flag=True, help="Print the comparison as JSON.")
@click.option(
    "--seed", type=click.IntRange(min=0), default=0, show_default=True, help="Seed of the solver."
)
def paper_command(
    tables: tuple[tuple[int, ...], ...], output: Path | None, as_json: bool, seed: int
) -> None:
    """Recompute the paper's Tables I-IV from the robots' cable lengths and compare with the
    printed values, row by row.

    Carricato and Merlet, IEEE T-RO 29(1), 2013. Poses must agree to one unit in the last
    printed digit, tensions to 0.01, modes and stability classes exactly. The one documented
    disagreement (Table I row 13, planar class) is shown with its reason.

    Exit status: 0 if everything matches but the documented disagreement; 3 if anything
    else drifts (one line "drift: ..." per difference on stderr); 2 on bad input; 1 on an
    internal error.
    """
    selected = sorted({n for group in tables for n in group}) or None
    directory = _output_dir(output) if output is not None else None
    rep = reproduce(selected, seed=seed)
    written = [] if directory is None else _write_figures(directory, rep, seed)
    if as_json:
        data = rep.to_dict()
        data["figures"] = [str(path) for path in written]
        click.echo(json.dumps(data, indent=2))
    else:
        console = Console(highlight=False)
        console = Console(highlight=False, width=max(console.width, _WIDTH))
        _print_report(console, rep)
        for path in written:
            console.print(f"wrote {escape(str(path))}", soft_wrap=True)
    drifts = rep.drifts()
    for line in drifts:
        click.echo(f"drift: {line}", err=True)
    if drifts:
        click.get_current_context().exit(DRIFT_EXIT_CODE)
