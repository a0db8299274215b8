"""The robots and published equilibria of Tables I-IV of the paper, as test data.

M. Carricato and J.-P. Merlet, "Stability Analysis of Underconstrained Cable-Driven Parallel
Robots", IEEE Transactions on Robotics 29(1), 2013. The printed tables are transcribed in the
package (``python/cablestatics/data/paper_tables.json``, which the Rust tests read too) and read
row by row by :mod:`cablestatics.paper.data`; this module re-exports that reading under the
names the tests use.
"""

from __future__ import annotations

from importlib import resources
from pathlib import Path

from cablestatics.paper.data import (
    GRAVITY,
    ROBOT_KEYS,
    TABLE1_ROW13_PLANAR,
    TABLE1_ROW13_PLANAR_PRINTED,
    TABLE_ROBOT,
    TABLES,
    TENSION_ABS,
    WEIGHT,
    PaperRow,
    all_rows,
    paper_robot,
    robot_data,
    rotation_mode_i,
    rotation_mode_ii,
    table1_rows,
    table2_rows,
    table3_rows,
    table4_rows,
)

__all__ = [
    "DATA_FILE",
    "GRAVITY",
    "ROBOT_KEYS",
    "TABLE1_ROW13_PLANAR",
    "TABLE1_ROW13_PLANAR_PRINTED",
    "TABLES",
    "TABLE_ROBOT",
    "TENSION_ABS",
    "WEIGHT",
    "PaperRow",
    "all_rows",
    "paper_robot",
    "robot_data",
    "rotation_mode_i",
    "rotation_mode_ii",
    "table1_rows",
    "table2_rows",
    "table3_rows",
    "table4_rows",
]

#: The package's copy of the transcribed tables, the only one.
DATA_FILE = Path(str(resources.files("cablestatics") / "data" / "paper_tables.json"))
