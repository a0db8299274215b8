"""The coupler curves of eqs. 27-28, the paper's frames, and the 2-D figures
(``cablestatics.viz.plot2d``).

The curves are checked against the cable lengths directly, and eq. (26) evaluated along them
(numpy, here) changes sign exactly at the closed-form equilibria: an independent check that the
native solver finds all of them.
"""

from __future__ import annotations

import doctest
import importlib
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")

import matplotlib.image
import matplotlib.pyplot as plt
import numpy as np
import paper
import pytest
from matplotlib.patches import FancyArrowPatch

import cablestatics as cs
import cablestatics.viz.plot2d

MODE_MATRIX = {"I": paper.rotation_mode_i, "II": paper.rotation_mode_ii}


def perturbed_fig5(eps: float = 0.002) -> cs.Robot:
    return cs.Robot(
        [[0, 0, 0], [5, 0, eps]],
        [[-1, 0, 0], [1 + eps, 0, eps]],
        weight=10,
        gravity=(0, 0, 1),
        lengths=[6.5, 6.5],
        name="perturbed Fig. 5",
    )


def tilted_robot() -> cs.Robot:
    """A 2-cable robot in general position: z up, tilted gravity, a centre of mass offset,
    attach points out of the platform's x'z' plane."""
    return cs.Robot(
        [[1.0, -2.0, 8.0], [4.0, 3.0, 7.5]],
        [[-0.6, 0.3, 0.2], [0.5, -0.4, 0.1]],
        weight=7.0,
        gravity=(0.1, -0.2, -1.0),
        center_of_mass=(0.05, 0.1, -0.2),
        lengths=[5.5, 6.0],
        name="tilted",
    )


ROBOTS = {
    "fig4": lambda: cs.example("fig4"),
    "fig5": lambda: cs.example("fig5"),
    "perturbed": perturbed_fig5,
    "tilted": tilted_robot,
}


def user_rotation(frame: cs.TwoCableFrame, mode: str, theta: float) -> np.ndarray:
    """Rotation in the robot's own frames of the paper's R_I / R_II (eqs. 21-22)."""
    return frame.base_rotation @ MODE_MATRIX[mode](theta) @ frame.platform_rotation.T


def user_position(frame: cs.TwoCableFrame, xz: np.ndarray) -> np.ndarray:
    return frame.origin + frame.base_rotation @ np.array([xz[0], 0.0, xz[1]])


# --- Frames ---------------------------------------------------------------------------------


@pytest.mark.parametrize("name", ROBOTS)
def test_frames_are_the_papers(name):
    robot = ROBOTS[name]()
    frame = cs.two_cable_frame(robot)
    for rot in (frame.base_rotation, frame.platform_rotation):
        np.testing.assert_allclose(rot.T @ rot, np.eye(3), atol=1e-12)
        assert np.linalg.det(rot) == pytest.approx(1.0)
    np.testing.assert_allclose(frame.origin, robot.anchors[0])
    # z_c along the weight, A2 in the x_c z_c plane.
    np.testing.assert_allclose(frame.base_rotation[:, 2], robot.gravity, atol=1e-12)
    a2 = frame.base_rotation.T @ (robot.anchors[1] - robot.anchors[0])
    np.testing.assert_allclose(a2, [frame.a2[0], 0.0, frame.a2[1]], atol=1e-12)
    assert frame.a2[0] > 0
    # B1, B2 and G in the x'z' plane of the platform frame (origin G).
    b = (robot.attach - robot.center_of_mass) @ frame.platform_rotation
    np.testing.assert_allclose(b[:, 1], 0.0, atol=1e-12)
    np.testing.assert_allclose(b[:, [0, 2]], frame.b, atol=1e-12)
    np.testing.assert_allclose(frame.rho, robot.lengths)
    assert frame.collinear == (name == "fig5")
    if name in ("fig4", "fig5", "perturbed"):
        np.testing.assert_allclose(frame.base_rotation, np.eye(3), atol=1e-15)
        np.testing.assert_allclose(frame.platform_rotation, np.eye(3), atol=1e-15)


def test_equilibria_use_the_frames():
    robot = tilted_robot()
    frame = cs.two_cable_frame(robot)
    res = cs.solve(robot, all=True)
    assert len(res) > 0
    for eq in res:
        np.testing.assert_allclose(user_position(frame, eq.plane_position), eq.position, atol=1e-9)
        np.testing.assert_allclose(
            user_rotation(frame, eq.mode, eq.theta), eq.pose.rotation_matrix, atol=1e-9
        )


# --- Coupler curves -------------------------------------------------------------------------


@pytest.mark.parametrize("name", ROBOTS)
def test_coupler_curves_keep_both_cables_at_their_lengths(name):
    robot = ROBOTS[name]()
    frame = cs.two_cable_frame(robot)
    branches = cs.coupler_curves(robot, samples=1500)
    modes = [branch.mode for branch in branches]
    assert set(modes) == ({"I"} if name == "fig5" else {"I", "II"})
    b = robot.attach - robot.center_of_mass
    for branch in branches:
        assert len(branch.theta) == len(branch.position) > 100
        np.testing.assert_allclose(branch.position[0], branch.position[-1], atol=1e-12)
        steps = np.linalg.norm(np.diff(branch.position, axis=0), axis=1)
        assert steps.max() < 0.05 * np.max(robot.lengths)  # a continuous circuit
        for theta, xz in zip(branch.theta[::7], branch.position[::7], strict=True):
            rotation = user_rotation(frame, branch.mode, theta)
            attach = user_position(frame, xz) + b @ rotation.T
            distances = np.linalg.norm(attach - robot.anchors, axis=1)
            np.testing.assert_allclose(distances, robot.lengths, rtol=1e-9)


def test_paper_coupler_curves_are_bicursal():
    # Fig. 4 (a)-(b): two circuits per mode; Fig. 5: two circuits, mirror images in z.
    fig4 = cs.coupler_curves(cs.example("fig4"))
    assert [branch.mode for branch in fig4] == ["I", "I", "II", "II"]
    fig5 = cs.coupler_curves(cs.example("fig5"))
    assert len(fig5) == 2
    upper, lower = sorted(fig5, key=lambda branch: -branch.position[:, 1].mean())
    assert upper.position[:, 1].min() > 0 > lower.position[:, 1].max()
    mirrored = lower.position * [1.0, -1.0]
    gaps = np.min(np.linalg.norm(upper.position[:, None, :] - mirrored[None], axis=2), axis=1)
    assert gaps.max() < 0.01


def eq26(frame: cs.TwoCableFrame, mode: str, theta: np.ndarray, xz: np.ndarray) -> np.ndarray:
    """p1 of the paper's eq. (26) in the plane (numpy)."""
    rotation = np.array([MODE_MATRIX[mode](t)[np.ix_([0, 2], [0, 2])] for t in theta])
    r1 = rotation @ frame.b[0]
    r2 = rotation @ frame.b[1]
    r21 = r2 - r1
    a2x, a2z = frame.a2
    x, z = xz[:, 0], xz[:, 1]
    return (
        (r21[:, 0] * x + a2x * r1[:, 0]) * z
        - r21[:, 1] * x**2
        + (r1[:, 1] * r2[:, 0] - r1[:, 0] * r2[:, 1] + a2x * r21[:, 1] - a2z * r2[:, 0]) * x
        + r1[:, 0] * (a2x * r2[:, 1] - a2z * r2[:, 0])
    )


@pytest.mark.parametrize(("name", "per_mode"), [("fig4", 6), ("perturbed", 12), ("tilted", None)])
def test_equilibria_are_where_eq26_changes_sign_along_the_curves(name, per_mode):
    robot = ROBOTS[name]()
    frame = cs.two_cable_frame(robot)
    res = cs.solve(robot, all=True)
    for mode in ("I", "II"):
        found = [eq for eq in res if eq.mode == mode and eq.taut == [0, 1]]
        crossings = []
        for branch in cs.coupler_curves(robot, modes=(mode,), samples=6000):
            p1 = eq26(frame, mode, branch.theta, branch.position)
            change = np.flatnonzero(np.sign(p1[:-1]) != np.sign(p1[1:]))
            crossings += [0.5 * (branch.position[k] + branch.position[k + 1]) for k in change]
        assert len(crossings) == len(found), mode
        if per_mode is not None:
            assert len(found) == per_mode
        for point in crossings:
            gaps = [np.linalg.norm(eq.plane_position - point) for eq in found]
            assert min(gaps) < 0.01, (mode, point)


def test_coupler_curve_errors():
    with pytest.raises(cs.MethodError):
        cs.coupler_curves(cs.example("table3"))
    fig4 = cs.example("fig4")
    bare = cs.Robot(fig4.anchors, fig4.attach, weight=10.0, gravity=(0, 0, 1))
    with pytest.raises(cs.RobotError, match="no cable lengths"):
        cs.coupler_curves(bare)
    with pytest.raises(cs.InputError, match="samples"):
        cs.coupler_curves(fig4, samples=3)
    with pytest.raises(cs.InputError, match="mode"):
        cs.coupler_curves(fig4, modes=("III",))
    # Cables too short to reach each other's circles: no curve.
    assert cs.coupler_curves(fig4.with_lengths([1.0, 1.0])) == []


# --- Figures --------------------------------------------------------------------------------


def image(fig, path) -> np.ndarray:
    fig.savefig(path, dpi=80)
    plt.close(fig)
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    return matplotlib.image.imread(path)


def pixels_like(img: np.ndarray, hex_color: str, tol: float = 0.08) -> int:
    rgb = np.array(matplotlib.colors.to_rgb(hex_color))
    return int(np.sum(np.all(np.abs(img[..., :3] - rgb) < tol, axis=-1)))


def equilibrium_markers(ax) -> list:
    return [
        line
        for line in ax.lines
        if line.get_marker() in ("o", "s") and line.get_markersize() == 8 and line.get_label()
    ]


def test_coupler_figure_of_fig4(tmp_path):
    robot = cs.example("fig4")
    res = cs.solve(robot, all=True)
    fig = cs.plot_coupler_curves(robot, res)
    axes = fig.axes
    assert [ax.get_title() for ax in axes] == ["Operation mode I", "Operation mode II"]
    labels = {}
    for ax, mode in zip(axes, ("I", "II"), strict=True):
        assert ax.get_xlabel() == "x [m]"
        assert ax.get_ylabel().startswith("z [m]")
        assert ax.yaxis_inverted()  # z along the weight points down the page
        markers = equilibrium_markers(ax)
        in_mode = [eq for eq in res if eq.mode == mode]
        assert len(markers) == len(in_mode)
        for text in ax.texts:
            if text.get_text().isdigit():
                labels[int(text.get_text())] = (mode, np.array(text.xy))
    assert sorted(labels) == list(range(1, 14))
    for number, (mode, xy) in labels.items():
        eq = res[number - 1]
        assert eq.mode == mode
        np.testing.assert_allclose(xy, eq.plane_position)
    assert "Fig. 4 2-2 robot" in fig.get_suptitle()
    img = image(fig, tmp_path / "coupler.png")
    assert img.shape[0] > 500 and img.shape[1] > 700
    white = np.all(img[..., :3] > 0.97, axis=-1).mean()
    assert 0.5 < white < 0.97
    assert pixels_like(img, "#1f5fa8") > 300  # mode I curve
    assert pixels_like(img, "#c0392b") > 300  # mode II curve
    assert pixels_like(img, "#1e9e4a") > 30  # the stable equilibrium's ring


def test_coupler_figure_of_fig5_has_one_panel(tmp_path):
    robot = cs.example("fig5")
    res = cs.solve(robot, all=True)
    fig = cs.plot_coupler_curves(robot, res)
    (ax,) = fig.axes
    assert ax.get_title() == (
        "Operation modes I and II (coincident)\n(every equilibrium has multiplicity 2)"
    )
    assert len(equilibrium_markers(ax)) == 12
    numbers = sorted(int(t.get_text()) for t in ax.texts if t.get_text().isdigit())
    assert numbers == list(range(1, 13))
    img = image(fig, tmp_path / "fig5.png")
    assert pixels_like(img, "#1f5fa8") > 300


def test_coupler_figure_on_given_axes():
    robot = cs.example("fig4")
    fig, ax = plt.subplots()
    assert cs.plot_coupler_curves(robot, cs.solve(robot), ax=ax) is fig
    assert ax.get_title() == "Operation modes I (blue) and II (red)"
    assert len(equilibrium_markers(ax)) == 6
    _, axes = plt.subplots(1, 2)
    cs.plot_coupler_curves(robot, ax=axes, show_configurations=False)
    assert [len(equilibrium_markers(a)) for a in axes] == [0, 0]
    with pytest.raises(cs.InputError, match="one Axes or 2"):
        cs.plot_coupler_curves(robot, ax=[ax, ax, ax])
    plt.close("all")


def test_coupler_figure_errors():
    robot = cs.example("fig4")
    with pytest.raises(cs.InputError, match="other cable lengths"):
        cs.plot_coupler_curves(robot, cs.solve(robot, [6.5, 7.0]))
    with pytest.raises(cs.MethodError):
        cs.plot_coupler_curves(cs.example("table3"))
    plt.close("all")


def cable_lines(ax, robot: cs.Robot, frame: cs.TwoCableFrame) -> dict[int, str]:
    anchors = frame.to_plane(robot.anchors)
    styles = {}
    for line in ax.lines:
        x, y = line.get_xdata(), line.get_ydata()
        if len(x) != 2 or line.get_marker() not in ("None", "", None):
            continue
        for i, a in enumerate(anchors):
            if np.allclose([x[0], y[0]], a):
                styles[i] = line.get_linestyle()
    return styles


def test_configuration_figure_of_table1_row13(tmp_path):
    robot = cs.example("fig4")
    res = cs.solve(robot, all=True)
    number, eq = next((k, eq) for k, eq in enumerate(res, start=1) if eq.taut == [1])
    fig = cs.plot_configuration(robot, eq, number=number)
    ax = fig.axes[0]
    title = ax.get_title()
    assert title.startswith(f"#{number} mode II, $\\theta$ = 1.5708")
    assert "spatial $H_r$ <>, planar $H_r$ <>: feasible, unstable" in title
    assert cable_lines(ax, robot, cs.two_cable_frame(robot)) == {0: "--", 1: "-"}
    assert any(isinstance(p, FancyArrowPatch) for p in ax.patches)  # the weight
    texts = [t.get_text() for t in ax.texts]
    assert "1: slack" in texts and "2: $\\tau$ = 10.00 N" in texts
    assert {"A1", "A2", "B1", "B2", "G", "Q = 10 N"} <= set(texts)
    assert ax.yaxis_inverted()
    img = image(fig, tmp_path / "row13.png")
    assert 0.5 < np.all(img[..., :3] > 0.97, axis=-1).mean() < 0.99


def test_configuration_figure_of_the_stable_equilibrium():
    robot = cs.example("fig4")
    (eq,) = cs.solve(robot).stable()
    fig = cs.plot_configuration(robot, eq)
    ax = fig.axes[0]
    assert ax.get_title() == "mode I, $\\theta$ = 0.4401\nspatial $H_r$ >, planar $H_r$ >: stable"
    assert cable_lines(ax, robot, cs.two_cable_frame(robot)) == {0: "-", 1: "-"}
    assert "1: $\\tau$ = 4.40 N" in [t.get_text() for t in ax.texts]
    plt.close(fig)


def test_configuration_figure_in_3d(tmp_path):
    robot = cs.example("table3")
    pose = cs.Pose.from_euler_parameters(
        [2.931333, 4.076890, 6.045191], [1, -3.355398, 0.542536, 1.711023]
    )
    fig = cs.plot_configuration(robot, cs.check(robot, pose))
    ax = fig.axes[0]
    assert ax.name == "3d"
    assert ax.get_title() == "spatial $H_r$ >, planar $H_r$ n/a: stable"
    assert ax.zaxis_inverted()  # the paper's z points along the weight
    assert np.all(image(fig, tmp_path / "table3.png").shape[:2] > np.array([300, 300]))


def test_configuration_figure_errors():
    robot = cs.example("fig4")
    eq = cs.solve(robot)[0]
    with pytest.raises(cs.InputError, match="Equilibrium or a CheckResult"):
        cs.plot_configuration(robot, "first")  # type: ignore[arg-type]
    with pytest.raises(cs.InputError, match="equilibrium has 2 cables, the robot 3"):
        cs.plot_configuration(cs.example("table3"), eq)


def test_plots_are_imported_on_first_use():
    assert cs.plot_coupler_curves is cablestatics.viz.plot2d.plot_coupler_curves
    assert "plot_configuration" in dir(cs)
    with pytest.raises(AttributeError):
        cs.plot_nothing  # noqa: B018
    code = "import sys, cablestatics; print('matplotlib' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


@pytest.mark.parametrize("name", ["viz.plot2d", "twocable.coupler"])
def test_docstring_examples(name):
    module = importlib.import_module(f"cablestatics.{name}")
    failures, tried = doctest.testmod(module, optionflags=doctest.NORMALIZE_WHITESPACE)
    assert tried > 0 and failures == 0
    plt.close("all")


# --- Labels that do not collide, cables drawn by state --------------------------------------


def _overlap(a, b) -> float:
    width = min(a.x1, b.x1) - max(a.x0, b.x0)
    height = min(a.y1, b.y1) - max(a.y0, b.y0)
    return max(width, 0.0) * max(height, 0.0)


@pytest.mark.parametrize("name", ["fig4", "fig5"])
def test_configuration_labels_cover_neither_each_other_nor_ticks_nor_legend(name):
    robot = cs.example(name)
    for number, eq in enumerate(cs.solve(robot, all=True), start=1):
        fig = cs.plot_configuration(robot, eq, number=number)
        fig.canvas.draw()
        renderer = fig.canvas.get_renderer()
        ax = fig.axes[0]
        texts = [(t.get_text(), t.get_window_extent(renderer)) for t in ax.texts if t.get_text()]
        others = [
            t.get_window_extent(renderer) for t in ax.get_xticklabels() + ax.get_yticklabels()
        ]
        others.append(ax.get_legend().get_window_extent(renderer))
        for k, (text, box) in enumerate(texts):
            assert all(_overlap(box, o) < 1.0 for o in others), (number, text)
            for other, second in texts[k + 1 :]:
                assert _overlap(box, second) < 1.0, (number, text, other)
        plt.close(fig)


@pytest.mark.parametrize("name", ["fig4", "fig5"])
def test_coupler_curve_numbers_cover_neither_each_other_nor_ticks(name):
    robot = cs.example(name)
    fig = cs.plot_coupler_curves(robot, cs.solve(robot, all=True))
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    for ax in fig.axes:
        numbers = [t.get_window_extent(renderer) for t in ax.texts if t.get_text()[:1].isdigit()]
        ticks = [t.get_window_extent(renderer) for t in ax.get_xticklabels() + ax.get_yticklabels()]
        assert numbers
        for k, box in enumerate(numbers):
            assert all(_overlap(box, t) < 1.0 for t in ticks)
            assert all(_overlap(box, other) < 1.0 for other in numbers[k + 1 :])
    plt.close(fig)


def test_configuration_draws_pushing_cables_dash_dotted():
    robot = cs.example("fig4")
    eq = next(e for e in cs.solve(robot, all=True) if e.pushing)
    fig = cs.plot_configuration(robot, eq)
    styles = {line.get_gid(): line.get_linestyle() for line in fig.axes[0].lines}
    for i in range(2):
        expected = "-." if i in eq.pushing else "-" if i in eq.taut else "--"
        assert styles[f"cable {i}"] == expected
    assert "pushing cable" in [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    plt.close(fig)


def test_plane_axes_are_labelled_in_the_robots_unit():
    data = cs.example("fig4").to_dict()
    data["units"] = "mm"
    robot = cs.Robot.from_dict(data)
    fig = cs.plot_coupler_curves(robot, cs.solve(robot))
    assert fig.axes[0].get_xlabel() == "x [mm]"
    assert fig.axes[0].get_ylabel().startswith("z [mm]")
    plt.close(fig)
