"""The interactive HTML view (``cablestatics.viz.html``): its content, that it opens offline,
and that a headless Chromium renders it (the 3D scene needs WebGL).

The configurations are the paper's Table IV poses, so the cables' states and tensions that the
page must show are the printed ones. Chromium is installed by ``scripts/test_all.sh``; a
missing browser fails the render test rather than skipping it.
"""

from __future__ import annotations

import re
import shutil
import subprocess
import sys
from pathlib import Path

import matplotlib.image
import numpy as np
import paper
import pytest
from clirun import run_runner

import cablestatics as cs
import cablestatics.viz.html as cs_html
from cablestatics.viz.html import figure_spec, html_figure, write_html
from cablestatics.viz.scene import tension_color

pytest.importorskip("plotly")

#: Table IV rows in the order shown: row 3 (cables 2 and 4 slack) first.
ROWS = (3, 1, 2)


def table4() -> tuple[cs.Robot, list[cs.CheckResult], list[paper.PaperRow]]:
    rows = [paper.table4_rows()[k - 1] for k in ROWS]
    robot = rows[0].robot()
    return robot, [cs.check(robot, row.pose()) for row in rows], rows


def traces_of(spec: dict, number: int) -> list[dict]:
    return [t for t in spec["data"] if t.get("meta") == number]


def test_spec_shows_the_papers_cables_and_classes():
    robot, checks, rows = table4()
    spec = figure_spec(robot, checks, numbers=ROWS)
    high = max(float(t) for row in rows for t in row.tensions)
    for row in rows:
        traces = traces_of(spec, row.row)
        center = traces[0]
        assert center["showlegend"] and center["name"].startswith(f"#{row.row} H_r {row.spatial}")
        hover = center["hovertext"][0]
        assert f"class of H_r: {row.spatial}" in hover
        shown = dict(re.findall(r"cable (\d+): (slack|\u03c4 = [-+\d.e]+)", hover))
        for i in range(robot.n_cables):
            if i in row.taut:
                assert tension(shown[str(i + 1)]) == pytest.approx(row.tensions[i], abs=0.006)
            else:
                assert shown[str(i + 1)] == "slack"
        cables = [t for t in traces if " cable " in t["name"]]
        assert len(cables) == robot.n_cables
        attach = row.position + robot.attach @ row.rotation.T
        for i, trace in enumerate(cables):
            start = [trace[k][0] for k in "xyz"]
            end = [trace[k][1] for k in "xyz"]
            np.testing.assert_allclose(start, robot.anchors[i], atol=1e-9)
            np.testing.assert_allclose(end, attach[i], atol=1e-5)
            if i in row.taut:
                assert "dash" not in trace["line"]
                expected = tension_color(float(row.tensions[i]), 0.0, high)
                got = trace["line"]["color"]
                assert np.abs(rgb(got) - rgb(expected)).max() <= 3  # printed tensions rounded
                (text,) = re.findall(r"taut, (\u03c4 = [-+\d.e]+)", trace["hovertext"][0])
                assert tension(text) == pytest.approx(row.tensions[i], abs=0.006)
            else:
                assert trace["line"]["dash"] == "dash" and "slack" in trace["hovertext"][0]
        kinds = [t["type"] for t in traces]
        assert kinds.count("mesh3d") == 1 and kinds.count("cone") == 1


def tension(text: str) -> float:
    return float(text.split("=")[1])


def rgb(colour: str) -> np.ndarray:
    return np.array([int(colour[k : k + 2], 16) for k in (1, 3, 5)])


def test_menu_and_legend_toggle_each_equilibrium():
    robot, checks, _ = table4()
    spec = figure_spec(robot, checks, numbers=ROWS)
    owners = [t.get("meta") for t in spec["data"]]
    buttons = spec["layout"]["updatemenus"][0]["buttons"]
    assert len(buttons) == 1 + len(ROWS)
    assert all(v is True for v in buttons[0]["args"][0]["visible"])
    for number, button in zip(ROWS, buttons[1:], strict=True):
        visible = button["args"][0]["visible"]
        assert [v is True for v in visible] == [who in (None, number) for who in owners]
        assert button["label"].startswith(f"#{number} ")
    # At first, the first equilibrium only; the others are one legend click away.
    first = [t["visible"] for t in spec["data"]]
    assert first == buttons[1]["args"][0]["visible"]
    assert {t["legendgroup"] for t in spec["data"] if t.get("meta")} == {f"eq{k}" for k in ROWS}
    low, high = spec["layout"]["scene"]["zaxis"]["range"]
    assert low > high  # z along the weight: reversed, growing down the page
    labels = [(a["text"], a["x"], a["y"], a["z"]) for a in spec["layout"]["scene"]["annotations"]]
    assert labels == [(f"A{k + 1}", *robot.anchors[k]) for k in range(4)]


def test_solve_result_is_numbered_as_the_solve_command():
    robot = cs.example("table3")
    result = cs.solve(robot)
    spec = figure_spec(robot, result)
    names = [t["name"] for t in spec["data"] if t.get("showlegend") and t.get("meta")]
    assert names == [f"#{k} H_r {eq.stability} {_verdict(eq)}" for k, eq in enumerate(result, 1)]


def _verdict(eq: cs.CheckResult) -> str:
    return "stable" if eq.stable else "feasible, unstable"


def test_html_page_opens_offline(tmp_path):
    import plotly

    robot, checks, _ = table4()
    path = write_html(robot, checks, tmp_path / "view.html", numbers=ROWS)
    text = path.read_text(encoding="utf-8")
    # The page loads plotly.js from the file beside it, written once for the folder.
    sources = re.findall(r"<script[^>]*\bsrc\s*=\s*[\"']([^\"']+)", text, flags=re.IGNORECASE)
    assert sources == [f"plotly-{plotly.__version__}.min.js"]
    library = tmp_path / sources[0]
    assert library.stat().st_size > 1_000_000 and "plotly" in library.read_text()[:2000].lower()
    assert not re.search(r"<link[^>]*\bhref\s*=\s*[\"']https?:", text, flags=re.IGNORECASE)
    assert "Plotly.newPlot" in text and len(text) < 100_000
    assert "#3 H_r \\u003e stable" in text  # the figure's data, JSON-escaped
    stamp = library.stat().st_mtime_ns
    write_html(robot, checks, tmp_path / "again.html", numbers=ROWS)
    assert library.stat().st_mtime_ns == stamp  # not written twice
    # standalone: one file that holds the library.
    (tmp_path / "alone").mkdir()
    alone = write_html(robot, checks, tmp_path / "alone" / "view.html", standalone=True)
    text = alone.read_text(encoding="utf-8")
    assert not re.search(r"<script[^>]*\bsrc\s*=", text, flags=re.IGNORECASE)
    assert len(text) > 1_000_000 and list((tmp_path / "alone").iterdir()) == [alone]


@pytest.mark.parametrize("name", cs.examples())
def test_html_page_of_every_built_in_robot_is_under_1_mb(tmp_path, name):
    robot = cs.example(name)
    path = write_html(robot, cs.solve(robot, progress=False), tmp_path / f"{name}.html")
    assert path.stat().st_size < 1_000_000


def drawn_points(spec: dict) -> np.ndarray:
    points = []
    for trace in spec["data"]:
        if trace.get("name") == "tension scale":
            continue
        xyz = [[v for v in trace.get(k, []) if v is not None] for k in "xyz"]
        points += list(zip(*xyz, strict=True))
    return np.array(points, dtype=float)


@pytest.mark.parametrize("name", ["table4", "skycam4", "fig4", "cogiro8"])
def test_html_axes_hold_every_drawn_point_with_a_margin(name):
    robot = cs.example(name)
    result = cs.solve(robot, all=name != "cogiro8", progress=False)
    spec = figure_spec(robot, result)
    scene = spec["layout"]["scene"]
    ranges = np.array([sorted(scene[f"{a}axis"]["range"]) for a in "xyz"])
    assert all(scene[f"{a}axis"]["autorange"] is False for a in "xyz")
    points = drawn_points(spec)
    extent = np.ptp(points, axis=0).max()
    assert np.all(points >= ranges[:, 0] + 0.05 * extent)
    assert np.all(points <= ranges[:, 1] - 0.05 * extent)
    # Equal scales, and a camera far enough out to see the whole box.
    sides = ranges[:, 1] - ranges[:, 0]
    ratio = np.array([scene["aspectratio"][a] for a in "xyz"])
    np.testing.assert_allclose(ratio, sides / sides.max())
    eye = np.array([scene["camera"]["eye"][a] for a in "xyz"])
    assert np.linalg.norm(eye) >= 1.3 * np.linalg.norm(ratio)
    # The platform's axes are drawn, long enough to be seen.
    axes = [t for t in spec["data"] if t.get("meta") == 1 and " platform " in t["name"]]
    tips = {t["name"][-2]: np.array([t[k][1] for k in "xyz"]) for t in axes if "'" in t["name"]}
    centre = np.array([spec["data"][2][k][0] for k in "xyz"])
    assert sorted(tips) == ["x", "y", "z"]
    assert all(np.linalg.norm(tip - centre) > 0.03 * extent for tip in tips.values())


def test_html_errors(tmp_path, monkeypatch):
    robot, checks, _ = table4()
    with pytest.raises(cs.InputError, match="does not exist"):
        write_html(robot, checks, tmp_path / "missing" / "view.html")
    with pytest.raises(cs.InputError, match="no equilibrium to show"):
        figure_spec(robot, [])
    with pytest.raises(cs.InputError, match="numbers has 1 entries, equilibria 3"):
        figure_spec(robot, checks, numbers=[1])
    with pytest.raises(cs.InputError, match="SolveResult, an Equilibrium or a sequence"):
        figure_spec(robot, 3)
    with pytest.raises(cs.InputError, match="equilibrium has 3 cables, the robot 4"):
        figure_spec(robot, cs.solve(cs.example("table3")))
    monkeypatch.setitem(sys.modules, "plotly.graph_objects", None)
    with pytest.raises(cs.InputError, match=r"needs plotly: pip install 'cablestatics\[html\]'"):
        html_figure(robot, checks)


def test_view_command_writes_the_html(tmp_path):
    out = tmp_path / "table3.html"
    code, stdout, stderr = run_runner(["view", "table3", "--html", str(out)])
    assert code == 0, stderr
    assert stdout.strip() == f"wrote {out}"
    assert "Table III 3-3 robot" in out.read_text(encoding="utf-8")


# --- Rendering in a headless browser --------------------------------------------------------


def screenshot(page: Path, png: Path, *flags: str) -> np.ndarray:
    """The page as Chromium renders it (RGB in 0..255), 1200 x 900 pixels."""
    browser = shutil.which("chromium") or shutil.which("chromium-browser")
    if browser is None:
        pytest.fail(
            "chromium is not installed: the HTML view is tested in a headless Chromium; "
            "install it (apt-get install -y chromium), as scripts/test_all.sh does"
        )
    command = [
        browser,
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--hide-scrollbars",
        f"--user-data-dir={png.parent / ('profile-' + png.stem)}",
        f"--screenshot={png}",
        "--window-size=1200,900",
        "--virtual-time-budget=8000",
        *flags,
        page.as_uri(),
    ]
    proc = subprocess.run(command, capture_output=True, text=True, timeout=180, check=False)
    assert png.exists(), f"chromium wrote no screenshot (exit {proc.returncode}): {proc.stderr}"
    return np.round(matplotlib.image.imread(png)[..., :3] * 255).astype(int)


def near(img: np.ndarray, colour: str, tol: int = 24) -> np.ndarray:
    return np.abs(img - rgb(colour)).max(axis=-1) <= tol


def test_chromium_renders_the_scene(tmp_path):
    robot, checks, rows = table4()
    page = write_html(robot, checks, tmp_path / "view.html", numbers=ROWS)
    img = screenshot(page, tmp_path / "view.png")
    assert img.shape[:2] == (900, 1200)
    background = np.all(img >= 245, axis=-1)
    assert 0.03 < 1.0 - background.mean() < 0.9
    assert len(np.unique(img.reshape(-1, 3), axis=0)) > 300
    # The taut cables of the equilibrium shown first (row 3: cables 1 and 3), in their tension
    # colours, inside the 3D scene (left of the colour bar, which shows every colour anyway).
    high = max(float(t) for row in rows for t in row.tensions)
    scene = img[:, :1000]
    for i in rows[0].taut:
        colour = tension_color(float(rows[0].tensions[i]), 0.0, high)
        assert near(scene, colour).sum() > 150, f"cable {i + 1} ({colour}) not drawn"
    # The weight arrow is there too (partly behind the platform's z' axis, along the weight).
    assert near(scene, cs_html._WEIGHT_COLOR).sum() > 15


@pytest.mark.parametrize("name", ["fig4", "table4"])
def test_chromium_shows_the_whole_scene(tmp_path, name):
    # Every equilibrium shown: the drawing (anything darker than the panes) stays inside the
    # scene's part of the page, clear of its edges: nothing is cut off.
    robot = cs.example(name)
    result = cs.solve(robot, all=True, progress=False)
    spec = figure_spec(robot, result)
    for trace in spec["data"]:
        trace["visible"] = True
    spec["layout"]["updatemenus"][0]["active"] = 0
    page = tmp_path / "all.html"
    html_figure(robot, result).update(spec).write_html(page, include_plotlyjs=True)
    img = screenshot(page, tmp_path / "all.png")
    domain = spec["layout"]["scene"]["domain"]["x"]
    left, right = int(domain[0] * 1200), int(domain[1] * 1200)
    top = spec["layout"]["margin"]["t"]
    part = img[top:, left:right]
    ink = np.argwhere(part.max(axis=-1) < 150)
    assert len(ink) > 2000
    (y0, x0), (y1, x1) = ink.min(axis=0), ink.max(axis=0)
    height, width = part.shape[:2]
    assert x0 > 12 and y0 > 12 and x1 < width - 12 and y1 < height - 12, (x0, y0, x1, y1)
