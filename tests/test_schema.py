"""The shipped JSON Schemas describe what ``cablestatics solve --json`` and ``Robot.to_dict()``
emit, and are strict: a missing, renamed or mistyped field does not validate."""

from __future__ import annotations

import copy
import functools
import json
import tomllib
from importlib import resources

import pytest

import cablestatics as cs
from cablestatics import schema
from tests.clirun import run_runner

jsonschema = pytest.importorskip("jsonschema")

#: Every built-in robot but cogiro8, whose solve takes too long for the test command.
SOLVED = ["table3", "table4", "fig4", "fig5", "marionet3", "skycam4"]


@functools.cache
def _validator(name: str):
    return jsonschema.Draft202012Validator(schema.load(name))


def _valid(name: str, document) -> bool:
    return _validator(name).is_valid(document)


@functools.cache
def _solve_json(robot: str, show_all: bool) -> str:
    code, out, err = run_runner(["solve", robot, "--json", *(["--all"] if show_all else [])])
    assert code == 0, err
    return out


@pytest.fixture(
    params=[(r, a) for r in SOLVED for a in (False, True)],
    ids=lambda p: p[0] + ("-all" if p[1] else ""),
)
def solved(request):
    robot, show_all = request.param
    return robot, show_all, json.loads(_solve_json(robot, show_all))


@pytest.fixture(params=["table3", "fig4"])
def small(request):
    """A homotopy and a closed-form document, for the mutations."""
    return json.loads(_solve_json(request.param, False))


def test_the_schemas_are_valid_draft_2020_12_and_listed():
    assert schema.names() == ["check", "inverse", "robot", "solve", "track"]
    for name in schema.names():
        jsonschema.Draft202012Validator.check_schema(schema.load(name))
    with pytest.raises(cs.InputError, match='unknown schema "slove"'):
        schema.load("slove")


def test_every_solve_json_validates_and_its_arrays_have_one_entry_per_cable(solved):
    robot, show_all, document = solved
    errors = list(_validator("solve").iter_errors(document))
    assert not errors, [f"{list(e.absolute_path)}: {e.message}" for e in errors[:3]]
    schema.validate(document, "solve")
    n = cs.example(robot).n_cables
    assert len(document["lengths"]) == n
    assert document["equilibria"], "the example has equilibria to check"
    for eq in document["equilibria"]:
        for key in ("tensions", "cable_lengths", "distances"):
            assert len(eq[key]) == n, key
        assert eq["taut"] == sorted(eq["taut"]) and all(i < n for i in eq["taut"])
        assert show_all or eq["feasible"]


def test_solve_json_names_the_cables_beside_their_indices_and_numbers_as_the_table(solved):
    robot, show_all, document = solved
    names = cs.example(robot).names
    assert document["kind"] == "solve" and document["all"] is show_all
    assert document["robot"]["name"] == cs.example(robot).name
    assert [c["name"] for c in document["robot"]["cable"]] == names
    for k, eq in enumerate(document["equilibria"], start=1):
        assert eq["number"] == k
        assert eq["taut_names"] == [names[i] for i in eq["taut"]]
    for sub in document["report"].get("subsets", []):
        assert sub["taut_names"] == [names[i] for i in sub["taut"]]


def test_solve_numbers_agree_with_and_without_all():
    feasible = json.loads(_solve_json("fig4", False))["equilibria"]
    every = json.loads(_solve_json("fig4", True))["equilibria"]
    by_number = {eq["number"]: eq for eq in every}
    for eq in feasible:
        assert by_number[eq["number"]] == eq


def test_the_schema_files_resolve_their_references_to_each_other():
    referencing = pytest.importorskip("referencing")
    folder = resources.files("cablestatics") / "schema"
    resources_ = [
        (
            f"{name}.schema.json",
            referencing.Resource.from_contents(
                json.loads((folder / f"{name}.schema.json").read_text())
            ),
        )
        for name in schema.names()
    ]
    registry = referencing.Registry().with_resources(resources_)
    raw = json.loads((folder / "solve.schema.json").read_text())
    validator = jsonschema.Draft202012Validator(raw, registry=registry)
    document = json.loads(_solve_json("table3", False))
    assert validator.is_valid(document)
    document["robot"]["weight"] = 0
    assert not validator.is_valid(document)
    for name, args in OTHER_COMMANDS.items():
        raw = json.loads((folder / f"{name}.schema.json").read_text())
        validator = jsonschema.Draft202012Validator(raw, registry=registry)
        assert validator.is_valid(_command_json(args)), name


#: The other commands whose --json has a schema, by schema name.
OTHER_COMMANDS = {
    "check": ("check", "--json"),
    "inverse": ("inverse", "table3", "--position", "3,4,6", "--json"),
    "track": ("track", "table3", "table3-slack-fold", "--json"),
}


@functools.cache
def _command_json(args: tuple[str, ...]) -> dict:
    code, out, err = run_runner(list(args))
    assert code == 0, err
    return json.loads(out)


@pytest.mark.parametrize(
    "args",
    [
        ("check", "--json"),
        ("check", "fig4", "--position", "2.8195,0,6.2996", "--json"),
        ("inverse", "table3", "--position", "3,4,6", "--json"),
        ("inverse", "table4", "--position", "3,4,6", "--taut", "1,2,3", "--json"),
        ("inverse", "fig4", "--x", "2.8", "--z", "6.3", "--json"),
        ("inverse", "fig4", "--mode", "I", "--theta", "0.44", "--x", "2.8", "--json"),
        ("track", "table3", "table3-slack-fold", "--json"),
        ("track", "fig4", "fig4-slack-retaut", "--substeps", "--json"),
    ],
    ids=lambda a: " ".join(a[:2]),
)
def test_check_inverse_and_track_json_validate(args):
    document = _command_json(args)
    name = document["kind"]
    errors = list(_validator(name).iter_errors(document))
    assert not errors, [f"{list(e.absolute_path)}: {e.message}" for e in errors[:3]]
    changed = copy.deepcopy(document)
    changed["kind"] = "solve"
    assert not _valid(name, changed)
    changed = copy.deepcopy(document)
    changed["surprise"] = 1
    assert not _valid(name, changed)
    if name == "check":
        changed = copy.deepcopy(document)
        del changed["taut_names"]
        assert not _valid(name, changed)
    elif name == "track":
        changed = copy.deepcopy(document)
        del changed["events"][0]["cable_names"]
        assert not _valid(name, changed)
        changed = copy.deepcopy(document)
        changed["stability"][0] = "stable"
        assert not _valid(name, changed)
    else:
        changed = copy.deepcopy(document)
        changed["robot"] = changed["robot"]["name"]
        assert not _valid(name, changed)
        if changed["solutions"]:
            changed = copy.deepcopy(document)
            del changed["solutions"][0]["number"]
            assert not _valid(name, changed)


def _first_equilibrium(document):
    return document["equilibria"][0]


MUTATIONS = {
    "missing robot": lambda d: d.pop("robot"),
    "robot by its name only": lambda d: d.update(robot=d["robot"]["name"]),
    "robot without weight": lambda d: d["robot"].pop("weight"),
    "missing kind": lambda d: d.pop("kind"),
    "kind of a check": lambda d: d.update(kind="check"),
    "missing all": lambda d: d.pop("all"),
    "missing number": lambda d: _first_equilibrium(d).pop("number"),
    "number 0": lambda d: _first_equilibrium(d).update(number=0),
    "missing taut_names": lambda d: _first_equilibrium(d).pop("taut_names"),
    "taut_names of indices": lambda d: _first_equilibrium(d).update(taut_names=[0, 1]),
    "missing hessian": lambda d: _first_equilibrium(d).pop("hessian"),
    "hessian of 5 rows": lambda d: _first_equilibrium(d)["hessian"].pop(),
    "extra top-level key": lambda d: d.update(warnings=[]),
    "lengths a string": lambda d: d.update(lengths="7.5,10,9.5"),
    "missing taut": lambda d: _first_equilibrium(d).pop("taut"),
    "renamed tensions": lambda d: _first_equilibrium(d).update(
        tension=_first_equilibrium(d).pop("tensions")
    ),
    "feasible a string": lambda d: _first_equilibrium(d).update(feasible="yes"),
    "unknown stability class": lambda d: _first_equilibrium(d).update(stability="stable"),
    "position of 2 numbers": lambda d: _first_equilibrium(d).update(position=[0.0, 1.0]),
    "multiplicity 0": lambda d: _first_equilibrium(d).update(multiplicity=0),
    "residual without moment": lambda d: _first_equilibrium(d)["residual"].pop("moment"),
    "missing report": lambda d: d.pop("report"),
    "report seed negative": lambda d: d["report"].update(seed=-1),
    "report unknown method": lambda d: d["report"].update(method="newton"),
    "report extra key": lambda d: d["report"].update(timing=1.0),
    "report stopped unknown": lambda d: d["report"].update(stopped="crashed"),
    "report complete a string": lambda d: d["report"].update(complete="true"),
}


@pytest.mark.parametrize("mutation", list(MUTATIONS))
def test_a_mutated_solve_json_does_not_validate(small, mutation):
    document = small
    assert _valid("solve", document)
    changed = copy.deepcopy(document)
    MUTATIONS[mutation](changed)
    assert not _valid("solve", changed)
    with pytest.raises(jsonschema.ValidationError):
        schema.validate(changed, "solve")


def test_report_fields_of_the_method_are_required_and_the_others_rejected(small):
    document = small
    report = document["report"]
    own = ["threads", "subsets"] if report["method"] == "homotopy" else ["modes", "single_cable"]
    for key in own:
        changed = copy.deepcopy(document)
        del changed["report"][key]
        assert not _valid("solve", changed), key
    changed = copy.deepcopy(document)
    if report["method"] == "homotopy":
        changed["report"]["collinear"] = False
        sub = changed["report"]["subsets"][0]
        del sub["finite"]
        unnamed = copy.deepcopy(document)
        del unnamed["report"]["subsets"][0]["taut_names"]
        assert not _valid("solve", unnamed)
    else:
        changed["report"]["threads"] = 1
    assert not _valid("solve", changed)


def test_the_resource_limit_fields_are_optional_and_typed(small):
    document = small
    changed = copy.deepcopy(document)
    changed["report"].update(complete=False, stopped="timeout")
    for sub in changed["report"].get("subsets", []):
        sub["done"] = True
    assert _valid("solve", changed)
    changed["report"]["stopped"] = None
    assert _valid("solve", changed)
    if "subsets" in changed["report"]:
        changed["report"]["subsets"][0]["done"] = "no"
        assert not _valid("solve", changed)


def test_path_statuses_validate_when_kept():
    result = cs.solve(cs.example("table3"), paths=True, progress=False)
    document = json.loads(json.dumps(result.to_dict()))
    assert "path_status" in document["report"]["subsets"][0]
    assert _valid("solve", document)
    document["report"]["subsets"][0]["path_status"][0] = "lost"
    assert not _valid("solve", document)


@pytest.mark.parametrize("name", cs.examples())
def test_every_robot_dict_and_robot_file_validates(name):
    robot = cs.example(name)
    document = json.loads(json.dumps(robot.to_dict()))
    assert _valid("robot", document)
    schema.validate(document, "robot")
    text = (resources.files("cablestatics") / "robots" / f"{name}.toml").read_text()
    assert _valid("robot", tomllib.loads(text))


ROBOT_MUTATIONS = {
    "missing weight": lambda d: d.pop("weight"),
    "weight zero": lambda d: d.update(weight=0),
    "misspelt key": lambda d: d.update(centre_of_mass=d.pop("center_of_mass")),
    "gravity of 2": lambda d: d.update(gravity=[0, -1]),
    "no cables": lambda d: d.update(cable=[]),
    "cable without anchor": lambda d: d["cable"][0].pop("anchor"),
    "cable extra key": lambda d: d["cable"][0].update(lenght=1.0),
    "length negative": lambda d: d["cable"][0].update(length=-1.0),
    "length below the range": lambda d: d["cable"][0].update(length=1e-21),
    "weight above the range": lambda d: d.update(weight=1e21),
    "anchor beyond the range": lambda d: d["cable"][0].update(anchor=[0, -1e21, 0]),
    "anchor with a string": lambda d: d["cable"][0].update(anchor=[0, "1", 0]),
    "two-line description": lambda d: d.update(description="one\ntwo"),
}


@pytest.mark.parametrize("mutation", list(ROBOT_MUTATIONS))
def test_a_mutated_robot_dict_does_not_validate(mutation):
    document = json.loads(json.dumps(cs.example("table3").to_dict()))
    assert _valid("robot", document)
    ROBOT_MUTATIONS[mutation](document)
    assert not _valid("robot", document)
