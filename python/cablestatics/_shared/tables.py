"""Generic tables: the notebook HTML of a list of rows, and pandas on demand.

pandas is optional (``pip install pandas``, or the ``cablestatics[pandas]`` extra); it is
imported only when a ``to_dataframe`` method asks for it.
"""

from __future__ import annotations

import html
import math
from collections.abc import Mapping, Sequence
from types import ModuleType
from typing import Any

__all__ = ["PANDAS_HINT", "html_table", "require_pandas"]

#: What the ImportError of a ``to_dataframe`` method tells the user to run.
PANDAS_HINT = "pip install pandas"


def require_pandas() -> ModuleType:
    """The pandas module, or an ImportError that says how to install it.

    Raises
    ------
    ImportError
        If pandas is not installed; the message names ``pip install pandas``.
    """
    try:
        import pandas
    except ImportError as err:
        raise ImportError(
            f"to_dataframe needs pandas, which is not installed: {PANDAS_HINT} "
            "(or pip install 'cablestatics[pandas]')"
        ) from err
    return pandas


def _cell(value: Any) -> str:
    if value is None:
        return ""
    if isinstance(value, float):
        return "" if math.isnan(value) else f"{value:.6g}"
    return html.escape(str(value))


def html_table(title: str, rows: Sequence[Mapping[str, Any]], *, limit: int = 50) -> str:
    """A small HTML table (for ``_repr_html_``): a title line, then at most ``limit`` rows.

    Examples
    --------
    >>> print(html_table("two rows", [{"a": 1.0, "b": "<"}, {"a": None, "b": ">"}]))
    <div><p><b>two rows</b></p><table><thead><tr><th>k</th><th>a</th><th>b</th></tr></thead><tbody>
    <tr><td>0</td><td>1</td><td>&lt;</td></tr>
    <tr><td>1</td><td></td><td>&gt;</td></tr>
    </tbody></table></div>
    """
    columns = list(rows[0]) if rows else []
    head = "".join(f"<th>{html.escape(c)}</th>" for c in ["k", *columns])
    body = [
        "<tr>" + f"<td>{k}</td>" + "".join(f"<td>{_cell(row[c])}</td>" for c in columns) + "</tr>"
        for k, row in enumerate(rows[:limit])
    ]
    if len(rows) > limit:
        body.append(f"<tr><td colspan={len(columns) + 1}>... {len(rows) - limit} more</td></tr>")
    return (
        f"<div><p><b>{html.escape(title)}</b></p><table><thead><tr>{head}</tr></thead><tbody>\n"
        + "".join(line + "\n" for line in body)
        + "</tbody></table></div>"
    )
