"""The gallery of built-in robots (``python/cablestatics/robots``): every robot solves with
its default lengths without a failed homotopy path, its feasible equilibria satisfy the statics
when re-checked at their poses, one of them is stable (class ">"; for the paper's Fig. 5 robot,
whose platform turns freely about B1B2, the best is ">="), and every file carries its
description and source; plus the metadata keys of the robot format and the ``examples``
command.

Each robot is solved once per session, on first use (the 8-cable one takes about a minute).
"""

from __future__ import annotations

import json
import pickle
import re
from pathlib import Path

import numpy as np
import pytest
from clirun import run_runner

import cablestatics as cs

ROBOTS_DIR = Path(cs.__file__).parent / "robots"
FILES = sorted(ROBOTS_DIR.glob("*.toml"))
NAMES = [path.stem for path in FILES]
PAPER = ("fig4", "fig5", "table3", "table4")
# Robots whose attach points are collinear with G: the platform turns freely about that line,
# so no equilibrium is strictly stable; the best is class ">=" with one zero eigenvalue.
FAMILIES = {"fig5": "rotation about the line B1B2"}

# Statics tolerances, relative to the weight and to the cable lengths.
RESIDUAL = 1e-6
LENGTH = 1e-6


def _rotation(quaternion: np.ndarray) -> np.ndarray:
    """Rotation matrix of a (w, x, y, z) quaternion, normalised here."""
    w, x, y, z = np.asarray(quaternion, dtype=float) / np.linalg.norm(quaternion)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def _attach_points(robot: cs.Robot, eq: cs.Equilibrium) -> np.ndarray:
    """Attach points in the base frame; the pose's position is the centre of mass G."""
    offsets = robot.attach - robot.center_of_mass
    return eq.position + offsets @ _rotation(eq.quaternion).T


def _size(robot: cs.Robot) -> float:
    points = np.vstack([robot.anchors, robot.attach])
    return float(np.max(np.linalg.norm(points - points.mean(axis=0), axis=1)))


@pytest.fixture(scope="module")
def solved() -> dict[str, tuple[cs.Robot, cs.SolveResult]]:
    """Each built-in robot and its solve with the default lengths, computed on first use."""

    class Cache(dict):
        def __missing__(self, name: str) -> tuple[cs.Robot, cs.SolveResult]:
            robot = cs.example(name)
            self[name] = (robot, cs.solve(robot, progress=False))
            return self[name]

    return Cache()


# --- the solve of every built-in robot ---------------------------------------------------------


def test_the_gallery_holds_the_paper_robots_and_designs_from_the_literature_and_practice():
    assert set(PAPER) <= set(NAMES)
    assert NAMES == cs.examples()
    others = {cs.example(name).n_cables for name in NAMES if name not in PAPER}
    assert {3, 4, 5, 6, 8} <= others


@pytest.mark.parametrize("name", NAMES)
def test_default_lengths_give_a_feasible_equilibrium(name, solved):
    robot, result = solved[name]
    assert robot.lengths is not None
    assert result.feasible(), f"{name}: no feasible equilibrium with the default lengths"
    assert result.report["feasible"] == len(result.feasible())


@pytest.mark.parametrize("name", NAMES)
def test_no_path_fails(name, solved):
    _, result = solved[name]
    report = result.report
    if report["method"] == "closed-form":
        assert all(mode["failed"] == 0 for mode in report["modes"]), report["modes"]
        return
    assert report["subsets"]
    for sub in report["subsets"]:
        assert (
            sub["finite"] + sub["singular"] + sub["at_infinity"] + sub["failed"] == sub["paths"]
        ), sub
    failed = {tuple(s["taut"]): s["failed"] for s in report["subsets"] if s["failed"]}
    assert not failed, f"{name}: failed paths per taut subset {failed}"
    assert result.complete


#: Built-in robots whose design is special, with what makes it so.
SPECIAL = {
    "pulley3": "cables 1 and 2 leave one pulley",
    "eyelet4": "two platform points take two cables each",
    "robocrane6": "three anchors and three attach points, each shared by two cables",
}


@pytest.mark.parametrize("name", sorted(SPECIAL))
def test_special_designs_track_fewer_paths_than_generic_robots(name, solved):
    _, result = solved[name]
    report = result.report
    assert report["start_system"] is not None
    homotopy = [sub for sub in report["subsets"] if sub["start"] is not None]
    assert homotopy and all(sub["start"] == "robot" for sub in homotopy)
    generic = {2: 24, 3: 156, 4: 216, 5: 140, 6: 40}
    assert sum(sub["paths"] for sub in homotopy) < sum(generic[len(s["taut"])] for s in homotopy)


def test_the_robocrane_has_the_16_assembly_modes_of_the_octahedral_platform(solved):
    # With all six cables taut the RoboCrane is the octahedral (3-3) Stewart platform, whose
    # forward kinematics has 16 solutions over the complex numbers, against 40 for a general
    # one (Griffis and Duffy, 1989; Nanua, Waldron and Murthy, 1990).
    robot, _ = solved["robocrane6"]
    start = cs.start_system.cached(robot)
    assert start is not None
    six = [sub for sub in start.subsets if len(sub["taut"]) == 6]
    assert [sub["solutions"] for sub in six] == [16]


def test_the_pulley_pair_hangs_as_a_pendulum_in_closed_form(solved):
    robot, result = solved["pulley3"]
    pair = next(sub for sub in result.report["subsets"] if sub["taut"] == [0, 1])
    assert pair["paths"] == 0 and pair["start"] is None
    # In every equilibrium with the three cables taut, G lies in the vertical plane through the
    # two exit points (the moments about the shared one leave cable 3 and the weight).
    a, b = robot.anchors[0], robot.anchors[2]
    normal = np.cross(b - a, robot.gravity)
    for eq in result.equilibria:
        if len(eq.taut) == 3:
            assert abs((eq.position - a) @ normal) <= 1e-9 * np.linalg.norm(normal) * _size(robot)


@pytest.mark.parametrize("name", NAMES)
def test_feasible_equilibria_satisfy_the_statics(name, solved):
    robot, result = solved[name]
    lengths = robot.lengths
    assert lengths is not None
    weight = robot.weight
    for eq in result.feasible():
        taut = eq.taut
        slack = [i for i in range(robot.n_cables) if i not in taut]
        # Re-checked by the library at the pose, with the same taut cables.
        res = cs.check(robot, eq.pose, taut)
        assert res.equilibrium and res.residual <= RESIDUAL, (name, eq)
        assert np.all(res.tensions[taut] >= -RESIDUAL * weight), (name, eq)
        assert not res.stretched and not res.pushing, (name, eq)
        # And from the pose alone: distances, cable lengths, and the balance of forces and
        # moments about G with the reported tensions.
        points = _attach_points(robot, eq)
        distances = np.linalg.norm(points - robot.anchors, axis=1)
        np.testing.assert_allclose(distances[taut], lengths[taut], rtol=LENGTH)
        assert np.all(distances[slack] <= lengths[slack] * (1 + LENGTH)), (name, eq)
        assert np.all(eq.tensions[taut] >= -RESIDUAL * weight), (name, eq)
        assert np.all(eq.tensions[slack] == 0), (name, eq)
        units = (robot.anchors - points) / distances[:, None]
        pulls = eq.tensions[:, None] * units
        force = pulls.sum(axis=0) + weight * robot.gravity
        moment = np.cross(points - eq.position, pulls).sum(axis=0)
        assert np.linalg.norm(force) <= RESIDUAL * weight, (name, force)
        assert np.linalg.norm(moment) <= RESIDUAL * weight * _size(robot), (name, moment)


@pytest.mark.parametrize("name", [name for name in NAMES if name not in FAMILIES])
def test_one_equilibrium_is_stable_and_hangs_below_the_anchors(name, solved):
    robot, result = solved[name]
    stable = [eq for eq in result.feasible() if eq.stability == ">"]
    assert stable, f"{name}: no stable (class '>') feasible equilibrium"
    for eq in stable:
        assert eq.stable
        hessian = np.asarray(eq.reduced_hessian)
        assert hessian.size
        np.testing.assert_allclose(hessian, hessian.T, atol=1e-9 * np.abs(hessian).max())
        assert np.linalg.eigvalsh(hessian).min() > 0, (name, eq)
        # A crane: the platform hangs under every exit point (along the weight).
        depth = (eq.position - robot.anchors) @ robot.gravity
        assert np.all(depth > 0), (name, eq.position)


@pytest.mark.parametrize("name", sorted(FAMILIES))
def test_a_robot_with_a_free_rotation_is_at_best_positive_semidefinite(name, solved):
    robot, result = solved[name]
    assert result.feasible()
    assert not [eq for eq in result.feasible() if eq.stability == ">"]
    best = [eq for eq in result.feasible() if eq.stability == ">="]
    assert best, f"{name}: no feasible equilibrium of class '>='"
    for eq in best:
        assert eq.family is not None and FAMILIES[name] in eq.family
        eigenvalues = np.linalg.eigvalsh(np.asarray(eq.reduced_hessian))
        scale = np.abs(eigenvalues).max()
        assert np.sum(np.abs(eigenvalues) <= 1e-9 * scale) == 1, eigenvalues
        assert eigenvalues.min() >= -1e-9 * scale
        assert np.all((eq.position - robot.anchors) @ robot.gravity > 0)


def test_the_point_mass_camera_is_solved_in_closed_form_where_it_was_placed(solved):
    # skycam4.toml: the lengths of cables 1 and 3 are the distances from their anchors to a
    # point 8 m high on the vertical plane of the diagonal A1A3, at 0.62 of the way from A1;
    # the camera hanging from them is at the lowest point of their circle, that point.
    robot, result = solved["skycam4"]
    assert np.all(robot.attach == 0) and np.all(robot.center_of_mass == 0)
    anchors = robot.anchors
    placed = anchors[0] + 0.62 * (anchors[2] - anchors[0])
    placed[2] = 8.0
    stable = [eq for eq in result.feasible() if eq.stability == ">"]
    assert [eq.taut for eq in stable] == [[0, 2]]
    np.testing.assert_allclose(stable[0].position, placed, atol=5e-3)
    subsets = result.report["subsets"]
    assert all(sub["paths"] == 0 for sub in subsets)  # no homotopy path was tracked
    assert sum(sub["analytic"] for sub in subsets) >= len(result.feasible())


def test_cables_may_share_an_anchor_or_an_attach_point_but_not_both():
    anchors = [[0, 0, 5], [0, 0, 5], [4, 0, 5]]
    # Two cables leaving one anchor for two attach points, as in an inverted Stewart platform.
    cs.Robot(anchors, [[0, 0, 0], [1, 0, 0], [0, 1, 0]], weight=10)
    # Two cables meeting at one attach point from two anchors (a point-mass camera).
    cs.Robot([[0, 0, 5], [4, 0, 5], [0, 4, 5]], np.zeros((3, 3)), weight=10)
    # The same anchor and the same attach point twice is one constraint counted twice.
    with pytest.raises(cs.RobotError, match="same anchor and the same attach point"):
        cs.Robot(anchors, [[0, 0, 0], [0, 0, 0], [0, 1, 0]], weight=10)


# --- the files and their metadata --------------------------------------------------------------


def _header(path: Path) -> str:
    lines = path.read_text(encoding="utf-8").splitlines()
    comments = []
    for line in lines:
        if not line.startswith("#"):
            break
        comments.append(line.lstrip("# "))
    return " ".join(comments)


@pytest.mark.parametrize("path", FILES, ids=NAMES)
def test_every_file_has_a_description_and_a_source_cited_in_its_header(path):
    robot = cs.load_robot(path)
    assert robot.description and "\n" not in robot.description
    assert len(robot.description) <= 80, robot.description
    assert robot.source
    years = re.findall(r"\b(?:19|20)\d\d\b", robot.source)
    assert years, f"{path.name}: no year in the source {robot.source!r}"
    header = _header(path)
    assert years[0] in header, f"{path.name}: the header comment does not cite the source"
    surname = re.search(r"[A-Z]\. ([A-Z][a-z]+)", robot.source)
    assert surname and surname.group(1) in header, (path.name, robot.source)
    # Every file also says what it takes from the source and what it does not.
    if path.stem in PAPER:
        assert "Carricato" in robot.source and re.search(r"Table|Fig\.", robot.source)
    else:
        assert re.search(r"illustrative|approximate", header, re.IGNORECASE), path.name


def test_metadata_keys_are_read_kept_and_round_tripped():
    text = (
        'name = "hoist"\ndescription = "one-cable hoist"\nsource = "A. Author, 2001"\n'
        "weight = 2.0\n[[cable]]\nanchor = [0, 0, 3]\nattach = [0, 0, 0]\nlength = 2.5\n"
    )
    robot = cs.loads_robot(text)
    assert (robot.description, robot.source) == ("one-cable hoist", "A. Author, 2001")
    data = robot.to_dict()
    assert (data["description"], data["source"]) == ("one-cable hoist", "A. Author, 2001")
    assert cs.Robot.from_dict(data).to_dict() == data
    assert json.loads(json.dumps(data)) == data
    copy = pickle.loads(pickle.dumps(robot))
    assert (copy.description, copy.source) == (robot.description, robot.source)
    moved = robot.with_lengths([2.8])
    assert (moved.description, moved.source) == (robot.description, robot.source)


def test_metadata_is_none_when_absent_and_left_out_of_to_dict():
    robot = cs.Robot([[0, 0, 3]], [[0, 0, 0]], weight=2.0)
    assert robot.description is None and robot.source is None
    assert "description" not in robot.to_dict() and "source" not in robot.to_dict()
    given = cs.Robot([[0, 0, 3]], [[0, 0, 0]], weight=2.0, description="d", source="s")
    assert (given.description, given.source) == ("d", "s")


@pytest.mark.parametrize(
    ("text", "problem"),
    [
        ('descripton = "x"\n', 'unknown key "descripton" (did you mean "description"?)'),
        ('sorce = "x"\n', 'unknown key "sorce" (did you mean "source"?)'),
        ("description = 3\n", "description must be a string, got a number"),
        ("source = [1]\n", "source must be a string, got an array"),
        ('description = """two\nlines"""\n', "description must be one line"),
    ],
)
def test_metadata_errors_name_the_key_and_its_line(tmp_path, text, problem):
    path = tmp_path / "bad.toml"
    path.write_text(
        'name = "x"\n' + text + "weight = 1\n[[cable]]\nanchor = [0, 0, 1]\nattach = [0, 0, 0]\n"
    )
    with pytest.raises(cs.RobotFileError) as info:
        cs.load_robot(path)
    assert info.value.problem == problem
    assert info.value.line == 2
    with pytest.raises(cs.RobotError, match="must be a string"):
        cs.Robot([[0, 0, 3]], [[0, 0, 0]], weight=2.0, source=3)


# --- cablestatics examples ---------------------------------------------------------------------


def test_examples_table_lists_every_file(run):
    code, out, err = run(["examples"])
    assert code == 0, err
    lines = out.splitlines()
    assert lines[0].split() == ["example", "cables", "lengths", "description", "source"]
    # Long cells wrap onto continuation lines, which start blank.
    rows = [line.split() for line in lines[2:] if line[:1].strip()]
    assert [row[0] for row in rows] == NAMES
    for row, name in zip(rows, NAMES, strict=True):
        robot = cs.example(name)
        assert row[1:3] == [str(robot.n_cables), "yes"], row


def test_examples_table_shows_each_description_and_source(run, monkeypatch):
    monkeypatch.setenv("COLUMNS", "1000")  # wide enough for one line per robot
    code, out, err = run(["examples"])
    assert code == 0, err
    lines = [line for line in out.splitlines()[2:] if line.strip()]
    assert len(lines) == len(NAMES)
    for line, name in zip(lines, NAMES, strict=True):
        robot = cs.example(name)
        assert robot.description is not None and robot.source is not None
        assert line.split()[0] == name
        assert robot.description in line and robot.source in line, line


def test_examples_json_gives_the_same_rows():
    code, out, err = run_runner(["examples", "--json"])
    assert code == 0, err
    expected = []
    for path in FILES:
        robot = cs.load_robot(path)
        expected.append(
            {
                "name": path.stem,
                "robot": robot.name,
                "cables": robot.n_cables,
                "lengths": robot.lengths is not None,
                "description": robot.description,
                "source": robot.source,
            }
        )
    assert json.loads(out) == expected
