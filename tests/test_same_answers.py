"""The record comparison of ``benches/same_answers.py``, which proves that a tracker change
keeps every equilibrium: it must match a record with itself (up to the sign of a quaternion and
the order of the equilibria) and refuse one where an equilibrium moved, vanished or changed its
stability."""

from __future__ import annotations

import copy
import importlib
import json
import sys
from pathlib import Path

import pytest

BENCHES = Path(__file__).resolve().parents[1] / "benches"


@pytest.fixture(scope="module")
def same_answers():
    sys.path.insert(0, str(BENCHES))
    try:
        yield importlib.import_module("same_answers")
    finally:
        sys.path.remove(str(BENCHES))


def record() -> dict:
    eq = [
        {
            "taut": [0, 1, 2],
            "position": [2.93, 4.08, 6.05],
            "quaternion": [0.9, 0.1, -0.3, 0.3],
            "feasible": True,
            "stable": True,
        },
        {
            "taut": [0, 2],
            "position": [0.0, 4.42, 7.25],
            "quaternion": [0.7, 0.0, 0.7, 0.14],
            "feasible": False,
            "stable": False,
        },
    ]
    counts = {"paths": 228, "singular": 0, "at_infinity": 0, "failed": 0, "untracked": 0}
    return {"table3 (generic start)": {"seconds": 0.1, "counts": counts, "equilibria": eq}}


def write(tmp_path: Path, name: str, data: dict) -> str:
    path = tmp_path / name
    path.write_text(json.dumps(data))
    return str(path)


def test_a_record_matches_itself_reordered_and_with_negated_quaternions(
    same_answers, tmp_path, capsys
):
    before = record()
    after = copy.deepcopy(before)
    eqs = after["table3 (generic start)"]["equilibria"]
    eqs.reverse()
    eqs[0]["quaternion"] = [-q for q in eqs[0]["quaternion"]]
    status = same_answers.compare(
        write(tmp_path, "a.json", before), write(tmp_path, "b.json", after)
    )
    assert status == 0
    assert "| table3 (generic start) | 2 / 2 | 2 |" in capsys.readouterr().out


@pytest.mark.parametrize(
    "change",
    ["moved", "missing", "stability", "extra"],
)
def test_a_changed_equilibrium_is_reported(same_answers, tmp_path, change):
    before = record()
    after = copy.deepcopy(before)
    eqs = after["table3 (generic start)"]["equilibria"]
    if change == "moved":
        eqs[0]["position"][2] += 1e-3
    elif change == "missing":
        eqs.pop()
    elif change == "stability":
        eqs[0]["stable"] = False
    else:
        eqs.append(copy.deepcopy(eqs[1]) | {"taut": [1, 2]})
    status = same_answers.compare(
        write(tmp_path, "a.json", before), write(tmp_path, "b.json", after)
    )
    assert status == 1
