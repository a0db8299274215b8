"""The paper (Carricato & Merlet, IEEE T-RO 2013) as data and as a check: the printed Tables
I-IV and robots (:mod:`~cablestatics.paper.data`) and their recomputation from the cable
lengths alone (:mod:`~cablestatics.paper.reproduction`).

Examples
--------
>>> from cablestatics import paper
>>> paper.table_rows(3)[0].position.tolist()
[2.931333, 4.07689, 6.045191]
"""

from .data import (
    CITATION,
    GRAVITY,
    ROBOT_KEYS,
    ROMAN,
    TABLE1_ROW13_PLANAR,
    TABLE1_ROW13_PLANAR_PRINTED,
    TABLE_INFO,
    TABLE_ROBOT,
    TABLES,
    TENSION_ABS,
    WEIGHT,
    PaperRow,
    TableInfo,
    all_rows,
    paper_robot,
    printed_tables,
    robot_data,
    rotation_mode_i,
    rotation_mode_ii,
    table1_rows,
    table2_rows,
    table3_rows,
    table4_rows,
    table_number,
    table_rows,
)
from .reproduction import (
    KNOWN_DISAGREEMENTS,
    MATCH_RADIUS,
    Cell,
    Disagreement,
    Reproduction,
    RowComparison,
    TableComparison,
    compare_table,
    reproduce,
)

__all__ = [
    "CITATION",
    "GRAVITY",
    "KNOWN_DISAGREEMENTS",
    "MATCH_RADIUS",
    "ROBOT_KEYS",
    "ROMAN",
    "TABLE1_ROW13_PLANAR",
    "TABLE1_ROW13_PLANAR_PRINTED",
    "TABLES",
    "TABLE_INFO",
    "TABLE_ROBOT",
    "TENSION_ABS",
    "WEIGHT",
    "Cell",
    "Disagreement",
    "PaperRow",
    "Reproduction",
    "RowComparison",
    "TableComparison",
    "TableInfo",
    "all_rows",
    "compare_table",
    "paper_robot",
    "printed_tables",
    "reproduce",
    "robot_data",
    "rotation_mode_i",
    "rotation_mode_ii",
    "table1_rows",
    "table2_rows",
    "table3_rows",
    "table4_rows",
    "table_number",
    "table_rows",
]
