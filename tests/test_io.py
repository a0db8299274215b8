"""Robot files: loading, defaults, built-in examples and every validation error."""

from __future__ import annotations

import textwrap
from pathlib import Path

import numpy as np
import pytest

import cablestatics as cs

REPO = Path(__file__).resolve().parents[1]

GOOD = """\
name = "two cables"
gravity = [0, 0, 1]
weight = 4.0
center_of_mass = [0, 0, 0.5]

[[cable]]
name = "left"
anchor = [0, 0, 0]
attach = [-1, 0, 0]
length = 6.5

[[cable]]
name = "right"
anchor = [5, 0, 0]
attach = [1, 0, 0]
length = 6.5
"""


def write(tmp_path: Path, text: str, name: str = "robot.toml") -> Path:
    path = tmp_path / name
    path.write_text(textwrap.dedent(text))
    return path


def load_error(tmp_path: Path, text: str) -> cs.RobotFileError:
    path = write(tmp_path, text)
    with pytest.raises(cs.RobotFileError) as info:
        cs.load_robot(path)
    err = info.value
    assert err.path == str(path)
    message = str(err)
    assert "\n" not in message
    expected = f"{path}:{err.line}: " if err.line is not None else f"{path}: "
    assert message == expected + err.problem
    return err


def test_load_a_complete_file(tmp_path):
    robot = cs.load_robot(write(tmp_path, GOOD))
    assert robot.name == "two cables"
    assert robot.names == ["left", "right"]
    assert robot.weight == 4.0
    np.testing.assert_array_equal(robot.gravity, [0, 0, 1])
    np.testing.assert_array_equal(robot.center_of_mass, [0, 0, 0.5])
    np.testing.assert_array_equal(robot.anchors, [[0, 0, 0], [5, 0, 0]])
    np.testing.assert_array_equal(robot.attach, [[-1, 0, 0], [1, 0, 0]])
    np.testing.assert_array_equal(robot.lengths, [6.5, 6.5])


def test_from_toml_and_load_robot_agree(tmp_path):
    path = write(tmp_path, GOOD)
    assert cs.Robot.from_toml(path).to_dict() == cs.load_robot(str(path)).to_dict()


def test_defaults(tmp_path):
    path = write(
        tmp_path,
        """
        weight = 10.0
        [[cable]]
        anchor = [0, 0, 3]
        attach = [0, 0, 0]
        [[cable]]
        anchor = [1, 0, 3]
        attach = [1, 0, 0]
        """,
        name="little crane.toml",
    )
    robot = cs.load_robot(path)
    assert robot.name == "little crane"
    assert robot.names == ["1", "2"]
    assert robot.weight == 10.0
    np.testing.assert_array_equal(robot.gravity, [0, 0, -1])
    np.testing.assert_array_equal(robot.center_of_mass, [0, 0, 0])
    assert robot.lengths is None


def test_integers_are_numbers(tmp_path):
    robot = cs.load_robot(
        write(tmp_path, "weight = 3\n[[cable]]\nanchor = [0, 0, 2]\nattach = [0, 0, 0]\nlength = 1")
    )
    assert robot.weight == 3.0
    np.testing.assert_array_equal(robot.lengths, [1.0])


def test_loads_robot_uses_the_given_path_in_errors():
    robot = cs.loads_robot(GOOD)
    assert robot.names == ["left", "right"]
    with pytest.raises(cs.RobotFileError) as info:
        cs.loads_robot("weight = 0\n[[cable]]\nanchor = [0, 0, 1]\nattach = [0, 0, 0]", "mem")
    assert str(info.value).startswith("mem:1: weight must be finite and > 0")


def test_robot_from_dict_errors_have_no_path():
    with pytest.raises(cs.RobotError) as info:
        cs.Robot.from_dict({"cable": [{"anchor": [0, 0, 1], "attach": [0, 0, 0], "lenght": 1}]})
    assert not isinstance(info.value, cs.RobotFileError)
    assert str(info.value) == 'unknown key "lenght" in cable 1 (did you mean "length"?)'


# --- the built-in examples -------------------------------------------------------------------


def test_examples_are_listed():
    names = cs.examples()
    assert names == sorted(names)
    assert {"fig4", "fig5", "table3", "table4"} <= set(names)


def test_example_table3_is_the_paper_robot():
    robot = cs.example("table3")
    np.testing.assert_array_equal(robot.anchors, [[0, 0, 0], [10, 0, 0], [0, 12, 0]])
    np.testing.assert_array_equal(robot.attach, [[1, 0, 0], [0, 1, 0], [0, 0, 1]])
    np.testing.assert_array_equal(robot.lengths, [7.5, 10, 9.5])
    np.testing.assert_array_equal(robot.gravity, [0, 0, 1])
    assert robot.weight == 10.0
    assert robot.names == ["1", "2", "3"]


def test_example_matches_the_file_in_the_repository():
    for name in ("fig4", "fig5", "table3", "table4"):
        from_file = cs.load_robot(REPO / "examples" / "robots" / f"{name}.toml")
        assert cs.example(name).to_dict() == from_file.to_dict()


def test_unknown_example_lists_the_examples():
    with pytest.raises(cs.InputError, match=r'unknown example "nope" \(examples: .*table3'):
        cs.example("nope")


# --- every validation error ------------------------------------------------------------------

CABLE = "[[cable]]\nanchor = [0, 0, 0]\nattach = [1, 0, 0]\n"


@pytest.mark.parametrize(
    ("text", "problem", "line"),
    [
        # unknown keys, named, with their line
        ("lenghts = [1, 2]\n" + CABLE, 'unknown key "lenghts"', 1),
        (
            CABLE + "length = 2\n" + CABLE + "lenght = 2\n",
            'unknown key "lenght" in cable 2 (did you mean "length"?)',
            8,
        ),
        ("[robot]\nweight = 2\n" + CABLE, 'unknown key "robot"', 1),
        # wrong types and shapes
        ('weight = "heavy"\n' + CABLE, "weight must be a number, got a string", 1),
        ("weight = true\n" + CABLE, "weight must be a number, got a boolean", 1),
        ("name = 5\n" + CABLE, "name must be a string, got a number", 1),
        ("gravity = [0, 1]\n" + CABLE, "gravity must be an array of 3 numbers, got 2", 1),
        ("gravity = 1.0\n" + CABLE, "gravity must be an array of 3 numbers, got a number", 1),
        (
            'center_of_mass = [0, "a", 0]\n' + CABLE,
            "center_of_mass must contain numbers, got a string",
            1,
        ),
        (
            "[[cable]]\nanchor = [0, 0]\nattach = [1, 0, 0]\n",
            "cable 1: anchor must be an array of 3 numbers, got 2",
            2,
        ),
        (
            CABLE + '[[cable]]\nanchor = [0, 0, 1]\nattach = "here"\n',
            "cable 2: attach must be an array of 3 numbers, got a string",
            6,
        ),
        (
            CABLE + "length = [1]\n",
            "cable 1: length must be a number, got an array",
            4,
        ),
        (
            "[[cable]]\nname = 1\nanchor = [0, 0, 0]\nattach = [1, 0, 0]\n",
            "cable 1: name must be a string, got a number",
            2,
        ),
        ("[[cable]]\nattach = [1, 0, 0]\n", 'cable 1: missing "anchor"', 1),
        (CABLE + "[[cable]]\nanchor = [0, 0, 0]\n", 'cable 2: missing "attach"', 4),
        ("weight = 1\n", "no cables: add at least one [[cable]] table", None),
        ("cable = []\n", "no cables: add at least one [[cable]] table", 1),
        (
            "[cable]\nanchor = [0, 0, 0]\nattach = [1, 0, 0]\n",
            "cable must be an array of tables: write [[cable]], not [cable]",
            1,
        ),
        ("cable = [1, 2]\n", "cable 1 must be a table with anchor and attach, got a number", 1),
        # lengths all or none
        (
            CABLE + "length = 2\n" + "[[cable]]\nanchor = [5, 0, 0]\nattach = [1, 0, 0]\n",
            "cable 2 has no length but cable 1 has one: give every cable a length or none",
            5,
        ),
        (
            CABLE
            + CABLE.replace("0, 0, 0", "1, 0, 0")
            + "length = 3\n"
            + CABLE.replace("0, 0, 0", "2, 0, 0")
            + "length = 4\n",
            "cable 1 has no length but cables 2, 3 have one: give every cable a length or none",
            1,
        ),
    ],
)
def test_structure_errors(tmp_path, text, problem, line):
    err = load_error(tmp_path, text)
    assert err.problem == problem
    assert err.line == line


@pytest.mark.parametrize(
    ("text", "pattern", "line"),
    [
        # non-finite numbers (TOML has nan and inf)
        ("weight = nan\n" + CABLE, r"^weight must be finite and > 0 \(got (nan|NaN)\)$", 1),
        ("weight = inf\n" + CABLE, r"^weight must be finite and > 0 \(got inf\)$", 1),
        ("[[cable]]\nanchor = [0, nan, 0]\nattach = [1, 0, 0]\n", r"^cable \"1\": anchor", 2),
        ("[[cable]]\nanchor = [0, 0, 0]\nattach = [1, 0, -inf]\n", r"^cable \"1\": attach", 3),
        ("gravity = [0, 0, nan]\n" + CABLE, r"^gravity", 1),
        ("center_of_mass = [inf, 0, 0]\n" + CABLE, r"^center_of_mass", 1),
        (CABLE + "length = nan\n", r'^cable "1": length', 4),
        # weight and length <= 0
        ("weight = 0\n" + CABLE, r"^weight must be finite and > 0 \(got 0", 1),
        ("weight = -10.0\n" + CABLE, r"^weight must be finite and > 0 \(got -10", 1),
        (
            CABLE + "length = 2\n" + CABLE + "length = -1\n",
            r'^cable "2": length must be (finite and )?> 0 \(got -1',
            8,
        ),
        (CABLE + "length = 0.0\n", r'^cable "1": length must be (finite and )?> 0 \(got 0', 4),
        # zero gravity
        ("gravity = [0, 0, 0]\n" + CABLE, r"^gravity must be a non-zero vector", 1),
        # outside the supported range
        ("weight = 1e308\n" + CABLE, r"^weight must be from 1e-20 to 1e20 \(got 1e308\)", 1),
        ("weight = 1e-21\n" + CABLE, r"^weight must be from 1e-20 to 1e20 \(got 1e-21\)", 1),
        (CABLE + "length = 1e21\n", r'^cable "1": length must be from 1e-20 to 1e20', 4),
        (CABLE + "length = 5e-324\n", r'^cable "1": length must be from 1e-20 to 1e20', 4),
        (
            "[[cable]]\nanchor = [0, 0, 1e300]\nattach = [1, 0, 0]\n",
            r'^cable "1": anchor coordinates must be at most 1e20 in magnitude',
            2,
        ),
        (
            "[[cable]]\nanchor = [0, 0, 0]\nattach = [1, -1e21, 0]\n",
            r'^cable "1": attach coordinates must be at most 1e20 in magnitude',
            3,
        ),
        (
            "center_of_mass = [0, 0, 1e21]\n" + CABLE,
            r"^center_of_mass coordinates must be at most 1e20 in magnitude",
            1,
        ),
        (
            "[[cable]]\nanchor = [0, 0, 0]\nattach = [1e-25, 0, 0]\n",
            r"^the robot is only 1e-25 across",
            None,
        ),
        # duplicate cables: same anchor and same attach point
        (
            CABLE + CABLE.replace("[1, 0, 0]", "[0, 1, 0]") + CABLE,
            r'^cables "1" and "3" have the same anchor and (the same )?attach point$',
            7,
        ),
        # duplicate names
        (
            '[[cable]]\nname = "a"\nanchor = [0, 0, 0]\nattach = [1, 0, 0]\n'
            '[[cable]]\nname = "a"\nanchor = [1, 0, 0]\nattach = [1, 0, 0]\n',
            r"name",
            None,
        ),
    ],
)
def test_value_errors(tmp_path, text, pattern, line):
    if "weight" not in text:
        # Every file needs a weight; it goes first, so the expected line moves down by one.
        text = "weight = 10.0\n" + text
        line = None if line is None else line + 1
    err = load_error(tmp_path, text)
    assert err.problem == err.problem.strip()
    import re

    assert re.search(pattern, err.problem), err.problem
    if line is not None:
        assert err.line == line


@pytest.mark.parametrize(
    ("text", "line"),
    [
        ("weight = 10.0\n[[cable]]\nanchor = [0, 0, 0\nattach = [1, 0, 0]\n", 4),
        ("weight = \n", 1),
        ('name = "x"\n\n\nweight = 1 2\n', 4),
        ("[[cable]\nanchor = [0, 0, 0]\n", 1),
        ('name = "unterminated\n', 1),
        ("weight = 1\nweight = 2\n", 2),
    ],
)
def test_syntax_errors_give_the_line(tmp_path, text, line):
    err = load_error(tmp_path, text)
    assert err.problem.startswith("invalid TOML: ")
    assert err.line == line
    assert str(err).startswith(f"{tmp_path / 'robot.toml'}:{line}: invalid TOML: ")


def test_missing_file(tmp_path):
    path = tmp_path / "absent.toml"
    with pytest.raises(cs.RobotFileError) as info:
        cs.load_robot(path)
    assert str(info.value) == f"{path}: file not found"
    assert info.value.line is None


def test_directory_is_not_a_robot_file(tmp_path):
    with pytest.raises(cs.RobotFileError, match="is a directory"):
        cs.load_robot(tmp_path)


def test_file_that_is_not_utf8(tmp_path):
    path = tmp_path / "binary.toml"
    path.write_bytes(b'name = "\xff\xfe"\n')
    with pytest.raises(cs.RobotFileError, match="not UTF-8 text"):
        cs.load_robot(path)


def test_robot_file_error_pickles():
    import pickle

    err = cs.RobotFileError("a.toml", "bad thing", 3)
    copy = pickle.loads(pickle.dumps(err))
    assert (copy.path, copy.line, copy.problem, str(copy)) == ("a.toml", 3, "bad thing", str(err))


def test_built_in_robots_are_real_package_files():
    # Wheels do not follow symbolic links: the robots must live in the package directory itself.
    robots = Path(cs.__file__).parent / "robots"
    assert robots.is_dir() and not robots.is_symlink()
    assert sorted(p.stem for p in robots.glob("*.toml")) == cs.examples()


def test_weight_is_required(tmp_path):
    err = load_error(tmp_path, "[[cable]]\nanchor = [0, 0, 1]\nattach = [0, 0, 0]\n")
    assert err.problem == 'missing key "weight": the magnitude of the platform\'s weight (> 0)'
