"""The 3D figures (``cablestatics.viz.plot3d``), the scene geometry they draw and the
``view`` command.

Configurations come from the paper's Tables III-IV (poses and classes as printed), so what a
figure must show is known without our solver; the convex hull is checked against scipy's.
"""

from __future__ import annotations

import itertools

import matplotlib

matplotlib.use("Agg")

import matplotlib.image
import matplotlib.pyplot as plt
import numpy as np
import paper
import pytest
from clirun import run_runner, run_subprocess
from matplotlib.colors import to_hex
from mpl_toolkits.mplot3d.art3d import Poly3DCollection

import cablestatics as cs
from cablestatics.viz import draw3d, plot3d
from cablestatics.viz.scene import TENSION_COLORS, convex_hull_faces, tension_color

SYMBOL = {">=": "\u2265", "<=": "\u2264"}


def paper_row(table: int, row: int) -> paper.PaperRow:
    rows = paper.table3_rows() if table == 3 else paper.table4_rows()
    return rows[row - 1]


def cable_lines(ax) -> dict[int, matplotlib.lines.Line2D]:
    lines = {}
    for line in ax.lines:
        gid = str(line.get_gid())
        if gid.startswith("cable "):
            lines[int(gid.split()[1])] = line
    return lines


def endpoints(line) -> np.ndarray:
    x, y, z = line.get_data_3d()
    return np.array([x, y, z]).T


def not_blank(path) -> tuple[float, int]:
    """Fraction of pixels that are not (near) white, and the number of distinct colours."""
    img = matplotlib.image.imread(path)[..., :3]
    ink = float(np.mean(np.any(img < 0.94, axis=-1)))
    colours = len(np.unique((img * 255).astype(np.uint8).reshape(-1, 3), axis=0))
    return ink, colours


def pixels_of(path, colour: str, tol: int = 20, outside=None) -> int:
    """Number of pixels within ``tol`` (0..255 per channel) of ``colour``, leaving out the
    display box ``outside`` (a matplotlib Bbox in pixels, y up) if given."""
    img = np.round(matplotlib.image.imread(path)[..., :3] * 255).astype(int)
    target = np.array([int(colour[k : k + 2], 16) for k in (1, 3, 5)])
    hits = np.abs(img - target).max(axis=-1) <= tol
    if outside is not None:
        height = img.shape[0]
        rows = slice(max(int(height - outside.y1) - 2, 0), int(height - outside.y0) + 2)
        hits[rows, max(int(outside.x0) - 2, 0) : int(outside.x1) + 2] = False
    return int(hits.sum())


# --- Convex hull of the platform ------------------------------------------------------------


def hull_volume(faces: list[np.ndarray]) -> float:
    """Volume enclosed by outward-ordered polygons (divergence theorem)."""
    total = 0.0
    for face in faces:
        for k in range(1, len(face) - 1):
            total += float(np.dot(face[0], np.cross(face[k], face[k + 1])))
    return total / 6.0


@pytest.mark.parametrize("seed", range(5))
def test_hull_of_random_points_matches_scipy(seed):
    spatial = pytest.importorskip("scipy.spatial")
    points = np.random.default_rng(seed).normal(size=(12, 3))
    faces = convex_hull_faces(points)
    reference = spatial.ConvexHull(points)
    assert hull_volume(faces) == pytest.approx(reference.volume, rel=1e-9)
    vertices = {tuple(p) for face in faces for p in face}
    assert vertices == {tuple(points[i]) for i in reference.vertices}
    for face in faces:  # every other point on the inner side of every face
        normal = np.cross(face[1] - face[0], face[2] - face[0])
        assert np.all((points - face[0]) @ normal <= 1e-9)


def test_hull_of_degenerate_point_sets():
    cube = np.array(list(itertools.product((0.0, 2.0), repeat=3)))
    faces = convex_hull_faces(np.vstack([cube, [[1.0, 1.0, 1.0]]]))  # an inner point too
    assert sorted(len(face) for face in faces) == [4] * 6
    assert hull_volume(faces) == pytest.approx(8.0)
    square = convex_hull_faces([[0, 0, 1], [1, 1, 1], [1, 0, 1], [0, 1, 1], [0.5, 0.5, 1]])
    assert len(square) == 1 and len(square[0]) == 4
    segment = convex_hull_faces([[0, 0, 0], [1, 1, 1], [3, 3, 3], [2, 2, 2]])
    assert [p.tolist() for p in segment[0]] == [[0, 0, 0], [3, 3, 3]]
    assert convex_hull_faces([[1, 2, 3], [1, 2, 3]])[0].tolist() == [[1, 2, 3]]
    with pytest.raises(cs.InputError):
        convex_hull_faces(np.zeros((0, 3)))


def test_tension_colours_run_from_low_to_high():
    assert tension_color(-1.0, 0.0, 5.0) == TENSION_COLORS[0]
    assert tension_color(7.0, 0.0, 5.0) == TENSION_COLORS[-1]
    assert tension_color(2.5, 0.0, 5.0) == TENSION_COLORS[2]
    assert to_hex(draw3d.TENSION_CMAP(1.0)) == TENSION_COLORS[-1]


# --- One configuration ----------------------------------------------------------------------


@pytest.mark.parametrize(("table", "row"), [(3, 1), (3, 6), (4, 1), (4, 3)])
def test_equilibrium_figure_of_the_papers_poses(tmp_path, table, row):
    data = paper_row(table, row)
    robot = data.robot()
    fig = cs.plot_equilibrium(robot, data.pose(), number=row)
    ax = fig.axes[0]
    assert ax.name == "3d"
    lines = cable_lines(ax)
    assert sorted(lines) == list(range(robot.n_cables))
    solid = {i for i, line in lines.items() if line.get_linestyle() == "-"}
    dashed = {i for i, line in lines.items() if line.get_linestyle() == "--"}
    assert solid == set(data.taut) and dashed == set(range(robot.n_cables)) - set(data.taut)
    # Each cable runs from its anchor to its attach point at the printed pose.
    attach = data.position + robot.attach @ data.rotation.T
    for i, line in lines.items():
        np.testing.assert_allclose(endpoints(line), [robot.anchors[i], attach[i]], atol=1e-5)
    # Taut cables coloured by tension: the most loaded one has the top colour of the scale.
    top = max(data.taut, key=lambda i: data.tensions[i])
    assert to_hex(lines[top].get_color()) == TENSION_COLORS[-1]
    title = ax.get_title()
    assert title.startswith(f"#{row}  $H_r$ {SYMBOL.get(data.spatial, data.spatial)}: ")
    assert ("stable" if data.spatial == ">" else "feasible, unstable") in title
    assert "taut " + ", ".join(str(i + 1) for i in data.taut) in title
    assert ax.zaxis_inverted()  # the paper's z points along the weight
    # Equal scales: the box's aspect follows the axis ranges.
    ranges = np.abs([np.diff(getattr(ax, f"get_{a}lim")())[0] for a in "xyz"])
    np.testing.assert_allclose(ax.get_box_aspect() / ax.get_box_aspect()[0], ranges / ranges[0])
    assert any(isinstance(c, Poly3DCollection) for c in ax.collections)  # the platform
    (bar_ax,) = [a for a in fig.axes if a.get_ylabel() == "tension of a pulling cable [N]"]
    texts = {t.get_text().strip() for t in ax.texts}
    assert {"G", f"Q = {robot.weight:g} N"} | {f"A{k}" for k in robot.names} <= texts
    path = tmp_path / "eq.png"
    fig.savefig(path, dpi=fig.dpi)
    bar = bar_ax.get_window_extent()  # in pixels of the saved image (y up)
    plt.close(fig)
    ink, colours = not_blank(path)
    assert ink > 0.02 and colours > 200
    # The most loaded cable's colour is in the picture outside the colour bar.
    assert pixels_of(path, TENSION_COLORS[-1], outside=bar) > 40


def test_equilibrium_figure_of_a_solved_robot_with_a_point_pair_of_anchors():
    robot = cs.example("cogiro8")
    pose = cs.Pose.from_euler_parameters(
        [0.8182, -0.6132, 2.1917], [1, -0.029045, -0.025401, 0.009510]
    )
    res = cs.check(robot, pose)
    fig = plot3d.plot_equilibrium(robot, res)
    ax = fig.axes[0]
    styles = [line.get_linestyle() for _, line in sorted(cable_lines(ax).items())]
    # Cable 7 is taut at 0.013 N (1.3e-5 Q): drawn dotted, as a cable at zero tension.
    assert res.tensions[6] < 1e-4 * robot.weight
    assert styles == [":" if i == 6 else "-" if i in res.taut else "--" for i in range(8)]
    # The exit points of each corner pair share one label.
    texts = {t.get_text().strip() for t in ax.texts}
    assert {"A1,2", "A3,4", "A5,6", "A7,8"} <= texts
    assert not ax.zaxis_inverted()  # z up
    plt.close(fig)


def test_two_cable_robot_and_a_platform_segment():
    robot = cs.example("fig5")  # B1, B2 and G collinear: the platform is a segment
    eq = cs.solve(robot)[0]
    fig = plot3d.plot_equilibrium(robot, eq)
    ax = fig.axes[0]
    assert "rotation family" in ax.get_title()
    (platform,) = [line for line in ax.lines if line.get_gid() == "platform"]
    assert len(endpoints(platform)) == 2
    plt.close(fig)


def test_plot_configuration_draws_3d_robots_with_plot3d():
    data = paper_row(4, 3)
    fig = cs.plot_configuration(data.robot(), cs.check(data.robot(), data.pose()))
    styles = {i: line.get_linestyle() for i, line in cable_lines(fig.axes[0]).items()}
    assert styles == {0: "-", 1: "--", 2: "-", 3: "--"}
    plt.close(fig)


def test_equilibrium_figure_errors():
    robot = cs.example("table3")
    with pytest.raises(cs.InputError, match="equilibrium must be"):
        plot3d.plot_equilibrium(robot, "first")
    with pytest.raises(cs.InputError, match="equilibrium has 2 cables, the robot 3"):
        plot3d.plot_equilibrium(robot, cs.solve(cs.example("fig4"))[0])
    with pytest.raises(cs.InputError, match="robot must be"):
        plot3d.plot_equilibrium("table3", cs.solve(robot)[0])
    fig, flat = plt.subplots()
    with pytest.raises(cs.InputError, match="3D Axes"):
        plot3d.plot_equilibrium(robot, cs.solve(robot)[0], ax=flat)
    plt.close(fig)


# --- The grid of equilibria -----------------------------------------------------------------


def test_grid_of_table3_matches_the_paper(tmp_path):
    result = cs.solve(cs.example("table3"))
    fig = cs.plot_equilibria(result, elev=25, azim=-50)
    panels = [ax for ax in fig.axes if ax.name == "3d"]
    assert len(panels) == 6 == len(paper.table3_rows())
    # Each panel's class is the paper's for the printed row at the same pose.
    for number, ax in enumerate(panels, start=1):
        eq = result[number - 1]
        (row,) = [r for r in paper.table3_rows() if np.allclose(r.position, eq.position, atol=1e-4)]
        title = ax.get_title()
        assert title.startswith(f"#{number}  $H_r$ {row.spatial}: ")
        assert "taut 1, 2, 3" in title
        for i in range(3):
            assert f"{row.tensions[i]:.2f}" in title.splitlines()[2]
        assert (ax.elev, ax.azim) == (25, -50)
        assert ax.get_xlim() == panels[0].get_xlim() and ax.get_zlim() == panels[0].get_zlim()
        assert sum(line.get_linestyle() == "-" for line in cable_lines(ax).values()) == 3
    assert {ax.get_subplotspec().get_gridspec().ncols for ax in panels} == {3}
    assert sum(ax.name != "3d" for ax in fig.axes) == 1  # one shared colour bar
    path = tmp_path / "grid.png"
    fig.savefig(path, dpi=50)
    plt.close(fig)
    ink, colours = not_blank(path)
    assert ink > 0.02 and colours > 200


def test_grid_selections_and_errors():
    every = cs.solve(cs.example("table4"), all=True)
    fig = plot3d.plot_equilibria(every, "stable")
    (panel,) = [ax for ax in fig.axes if ax.name == "3d"]
    number = 1 + [eq for eq in every.feasible()].index(every.stable()[0])
    assert panel.get_title().startswith(f"#{number}  $H_r$ >: stable")
    plt.close(fig)
    fig = plot3d.plot_equilibria(every, "all", ncols=10)
    panels = [ax for ax in fig.axes if ax.name == "3d"]
    assert len(panels) == len(every) and panels[0].get_subplotspec().get_gridspec().ncols == 10
    assert "infeasible" in " ".join(ax.get_title() for ax in panels)
    plt.close(fig)
    with pytest.raises(cs.InputError, match="which must be one of"):
        plot3d.plot_equilibria(every, "unstable")
    with pytest.raises(cs.InputError, match="all=True"):
        plot3d.plot_equilibria(cs.solve(cs.example("table3")), "all")
    with pytest.raises(cs.InputError, match="no stable equilibrium"):
        plot3d.plot_equilibria(cs.solve(cs.example("fig5")), "stable")
    with pytest.raises(cs.InputError, match="SolveResult"):
        plot3d.plot_equilibria([every[0]])
    with pytest.raises(cs.InputError, match="ncols"):
        plot3d.plot_equilibria(every, ncols=0)
    plt.close("all")


@pytest.mark.parametrize(("count", "columns"), [(1, 1), (3, 3), (4, 2), (6, 3), (10, 4), (40, 4)])
def test_grid_columns(count, columns):
    assert plot3d._columns(count, None) == columns


# --- The view command -----------------------------------------------------------------------

MAGIC = {".png": b"\x89PNG", ".pdf": b"%PDF", ".svg": b"<?xml"}


@pytest.mark.parametrize("suffix", list(MAGIC))
def test_view_writes_the_grid_in_the_format_of_the_extension(tmp_path, suffix):
    out = tmp_path / f"grid{suffix}"
    code, stdout, stderr = run_runner(["view", "table3", "--grid", "-o", str(out), "--dpi", "40"])
    assert code == 0, stderr
    assert stdout.strip() == f"wrote {out}"
    assert out.read_bytes().startswith(MAGIC[suffix])


def test_view_one_equilibrium_in_3d(tmp_path):
    out = tmp_path / "one.png"
    code, _, stderr = run_subprocess(["view", "table4", "--3d", "--index", "2", "-o", str(out)])
    assert code == 0, stderr
    ink, colours = not_blank(out)
    assert ink > 0.02 and colours > 200


ERRORS = [
    (["view", "table3"], "nothing to write"),
    (["view", "table3", "--3d", "--grid", "-o", "x.png"], "--3d and --grid exclude each other"),
    (["view", "table3", "--grid"], "--grid needs -o FILE"),
    (["view", "table3", "--index", "2", "-o", "x.png"], "--index applies to --3d"),
    (["view", "table3", "--3d", "--index", "7", "-o", "x.png"], "out of range (1 to 6)"),
    (["view", "table3", "-o", "x.docx"], 'unknown image format ".docx"'),
    (["view", "table3", "-o", "no/such/dir/x.png"], "directory no/such/dir does not exist"),
    (["view", "table3", "--html", "x.png"], "should end in .html"),
    (["view", "table3", "--lengths", "1,2", "-o", "x.png"], "expected 3 numbers"),
    (["view", "nosuch.toml", "-o", "x.png"], "nosuch.toml"),
]


@pytest.mark.parametrize(("args", "message"), ERRORS, ids=[m for _, m in ERRORS])
def test_view_bad_input(args, message):
    code, _, stderr = run_runner(args)
    assert code == 2
    lines = stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: ") and message in lines[0]


def test_view_bad_input_in_a_subprocess():
    code, _, stderr = run_subprocess(["view", "table3", "--grid"])
    assert code == 2 and stderr.strip() == "error: --grid needs -o FILE"


# --- A small platform, cable states, labels, pages ------------------------------------------


def small_platform_robot() -> cs.Robot:
    """Table III's robot with its attach points halved: a 0.5 m platform in a 12 m scene."""
    data = cs.example("table3").to_dict()
    for cable in data["cable"]:
        cable["attach"] = [0.5 * v for v in cable["attach"]]
    return cs.Robot.from_dict(data)


def pixel_span(ax, points: np.ndarray) -> float:
    """The largest side (pixels) of the box of 3D ``points`` as ``ax`` draws them."""
    from mpl_toolkits.mplot3d import proj3d

    x, y, _ = proj3d.proj_transform(*np.asarray(points).T, ax.get_proj())
    pixels = ax.transData.transform(np.column_stack([x, y]))
    return float(np.ptp(pixels, axis=0).max())


def zoom_axes(fig) -> list:
    found = [ax for ax in fig.axes if ax.get_gid() == "zoom"]
    found += [c for ax in fig.axes for c in ax.child_axes if c.get_gid() == "zoom"]
    return found


def test_a_small_platform_gets_a_zoom_panel_with_its_frame():
    robot = small_platform_robot()
    result = cs.solve(robot, all=True)
    upright = result[0]  # stable, hanging
    # Turned over: the platform's z' axis along the weight, not against it.
    flipped = max(result, key=lambda eq: eq.pose.rotation_matrix[:, 2] @ robot.gravity)
    spans = {}
    for name, eq in (("upright", upright), ("flipped", flipped)):
        fig = plot3d.plot_equilibrium(robot, eq, number=1)
        fig.canvas.draw()
        main = fig.axes[0]
        (zoom,) = zoom_axes(fig)
        platform = np.vstack([eq.position, eq.position + robot.attach @ eq.pose.rotation_matrix.T])
        # A speck in the scene, a shape in the zoom panel.
        assert pixel_span(main, platform) < 45
        assert pixel_span(zoom, platform) > 100
        assert "zoom" in zoom.get_title()
        # The platform frame's axes, in both panels, drawn from G along the rotation's columns.
        for ax in (main, zoom):
            axes = {line.get_gid(): endpoints(line) for line in ax.lines}
            for k, name_k in enumerate("xyz"):
                start, tip = axes[f"platform {name_k}'"]
                np.testing.assert_allclose(start, eq.position, atol=1e-9)
                direction = (tip - start) / np.linalg.norm(tip - start)
                np.testing.assert_allclose(direction, eq.pose.rotation_matrix[:, k], atol=1e-9)
        # In the main panel the platform's axes are long enough to see (6 % of the scene).
        start, tip = endpoints(next(line for line in main.lines if line.get_gid() == "platform z'"))
        assert np.linalg.norm(tip - start) > 0.06 * 12.0
        spans[name] = eq.pose.rotation_matrix[:, 2] @ robot.gravity
        plt.close(fig)
    # Upright and flipped: the drawn z' axes point opposite ways along the weight.
    assert spans["upright"] * spans["flipped"] < 0


def test_no_zoom_panel_for_a_platform_the_size_of_its_scene():
    robot = cs.example("table4")
    fig = plot3d.plot_equilibrium(robot, cs.solve(robot)[0])
    assert zoom_axes(fig) == []
    plt.close(fig)
    fig = plot3d.plot_equilibrium(robot, cs.solve(robot)[0], zoom=True)
    assert len(zoom_axes(fig)) == 1
    plt.close(fig)


def colour_distance_to_scale(colour) -> float:
    """Distance (0..255 per channel, max norm) from ``colour`` to the tension colour scale."""
    scale = draw3d.TENSION_CMAP(np.linspace(0.0, 1.0, 512))[:, :3] * 255
    rgb = np.array(matplotlib.colors.to_rgb(colour)) * 255
    return float(np.abs(scale - rgb).max(axis=1).min())


def test_pushing_zero_and_slack_cables_have_their_own_styles():
    robot = small_platform_robot()
    result = cs.solve(robot, all=True)
    pushing = next(eq for eq in result if len(eq.pushing) == 3)
    fig = plot3d.plot_equilibrium(robot, pushing)
    for line in cable_lines(fig.axes[0]).values():
        assert line.get_linestyle() == "-."
        assert colour_distance_to_scale(line.get_color()) > 60  # off the tension scale
    handles = {t.get_text() for t in fig.legends[0].get_texts()}
    assert "pushing cable (infeasible)" in handles
    plt.close(fig)
    # Cogiro at its paper pose: cable 7 taut at 1.3e-5 Q (zero), cables 2, 4, 6 slack.
    robot = cs.example("cogiro8")
    pose = cs.Pose.from_euler_parameters(
        [0.8182, -0.6132, 2.1917], [1, -0.029045, -0.025401, 0.009510]
    )
    fig = plot3d.plot_equilibrium(robot, cs.check(robot, pose))
    lines = cable_lines(fig.axes[0])
    assert lines[6].get_linestyle() == ":"
    assert {lines[i].get_linestyle() for i in (1, 3, 5)} == {"--"}
    assert {to_hex(lines[i].get_color()) for i in (1, 3, 5)} == {"#8c8c8c"}
    assert {lines[i].get_linestyle() for i in (0, 2, 4, 7)} == {"-"}
    for line in (lines[1], lines[6]):
        assert colour_distance_to_scale(line.get_color()) > 40
    assert "taut cable at zero tension" in {t.get_text() for t in fig.legends[0].get_texts()}
    plt.close(fig)


def text_boxes(fig, ax, which: str) -> list:
    """Pixel boxes of the anchor labels (``which="anchors"``) or the tick and axis labels."""
    renderer = fig.canvas.get_renderer()
    if which == "anchors":
        texts = [t for t in ax.texts if t.get_text().strip().startswith("A")]
    else:
        texts = [ax.xaxis.label, ax.yaxis.label, ax.zaxis.label]
        for axis in (ax.xaxis, ax.yaxis, ax.zaxis):
            texts += [t for t in axis.get_ticklabels() if t.get_text()]
    return [t.get_window_extent(renderer) for t in texts if t.get_visible()]


def overlap(a, b) -> float:
    width = min(a.x1, b.x1) - max(a.x0, b.x0)
    height = min(a.y1, b.y1) - max(a.y0, b.y0)
    return max(width, 0.0) * max(height, 0.0)


COGIRO_POSE = ([0.8182, -0.6132, 2.1917], [1, -0.029045, -0.025401, 0.009510])


@pytest.mark.parametrize("name", ["table3", "table4", "cogiro8", "small"])
def test_anchor_labels_cover_neither_ticks_nor_each_other(name):
    if name == "cogiro8":  # eight anchors in four close pairs, z up
        robot = cs.example(name)
        eq = cs.check(robot, cs.Pose.from_euler_parameters(*COGIRO_POSE))
    else:
        robot = small_platform_robot() if name == "small" else cs.example(name)
        eq = cs.solve(robot)[0]
    fig = plot3d.plot_equilibrium(robot, eq)
    fig.canvas.draw()
    ax = fig.axes[0]
    anchors = text_boxes(fig, ax, "anchors")
    ticks = text_boxes(fig, ax, "ticks")
    assert len(anchors) == len(cs.viz.scene.anchor_labels(robot.names, robot.anchors))
    for i, a in enumerate(anchors):
        # Next to the anchor it names (a few points away), within the figure.
        assert all(overlap(a, t) < 1.0 for t in ticks), (name, i)
        assert all(overlap(a, b) < 1.0 for b in anchors[i + 1 :]), (name, i)
    plt.close(fig)


def test_a_grid_of_many_equilibria_is_drawn_on_pages(tmp_path):
    every = cs.solve(cs.example("table4"), all=True)
    assert len(every) == 94
    assert plot3d.page_count(every, "all") == 8
    fig = plot3d.plot_equilibria(every, "all", page=8)
    titles = [ax.get_title().split()[0] for ax in fig.axes if ax.name == "3d"]
    assert titles == [f"#{k}" for k in range(85, 95)]
    assert "page 8 of 8 (#85 to #94)" in fig.get_suptitle()
    plt.close(fig)
    with pytest.raises(cs.InputError, match="page must be an integer from 1 to 8"):
        plot3d.plot_equilibria(every, "all", page=9)
    out = tmp_path / "all.png"
    code, stdout, stderr = run_runner(["view", "table4", "--all", "-o", str(out)])
    assert code == 0, stderr
    pages = [tmp_path / f"all-{k}.png" for k in range(1, 9)]
    assert stdout.split() == [w for p in pages for w in ("wrote", str(p))]
    assert not out.exists()
    for page in pages:
        height, width = matplotlib.image.imread(page).shape[:2]
        assert max(height, width) <= 4000
    pdf = tmp_path / "all.pdf"
    code, stdout, stderr = run_runner(["view", "table4", "--all", "-o", str(pdf), "--dpi", "300"])
    assert code == 0, stderr
    assert stdout.strip() == f"wrote {pdf}"
    assert pdf.read_bytes().count(b"/Type /Page\n") + pdf.read_bytes().count(b"/Type /Page ") == 8


def test_axes_are_labelled_in_the_robots_unit():
    data = cs.example("table3").to_dict()
    data["units"] = "mm"
    robot = cs.Robot.from_dict(data)
    eq = cs.solve(robot)[0]
    fig = plot3d.plot_equilibrium(robot, eq)
    ax = fig.axes[0]
    assert [ax.get_xlabel(), ax.get_ylabel(), ax.get_zlabel()] == ["x [mm]", "y [mm]", "z [mm]"]
    plt.close(fig)
    fig = cs.plot_equilibria(cs.solve(robot))
    assert fig.axes[0].get_xlabel() == "x [mm]"
    plt.close(fig)
    assert plot3d.plot_equilibrium(cs.example("table3"), eq).axes[0].get_xlabel() == "x [m]"
    plt.close("all")
    from cablestatics.viz.html import figure_spec

    scene = figure_spec(robot, [eq])["layout"]["scene"]
    assert [scene[f"{a}axis"]["title"]["text"] for a in "xyz"] == ["x [mm]", "y [mm]", "z [mm]"]
