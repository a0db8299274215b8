"""The Fig. 4 robot changes operation mode while cable 2 is taken in (docs/tracking.md).

The platform hangs from cable 1 alone, facing mode II; cable 2 is taken in from 14 to 6.5 in
10 s (the built-in trajectory ``fig4-mode-switch``). The figure compares the quasi-static track
(``cablestatics.track``) with MuJoCo running the same trajectory from the same pose, pushed out
of its plane by 0, 1e-6 and 1e-3: the tension of cable 2, the orientation (the platform's y axis
along the base's y axis: +1 in mode I, -1 in mode II) and G's x coordinate.

Run: ``python examples/mode_switch.py [OUTPUT.png]`` (needs ``cablestatics[mujoco]``).
"""

from __future__ import annotations

import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import cablestatics as cs
from cablestatics.sim.mujoco import perturb
from cablestatics.sim.track import simulate_trajectory
from cablestatics.track import resting_places


def y_alignment(quaternions: np.ndarray) -> np.ndarray:
    """The base-frame y component of the platform's y axis, per quaternion row."""
    w, x, y, z = np.atleast_2d(quaternions).T
    return w * w - x * x + y * y - z * z


def main(output: str) -> None:
    robot, times, lengths = cs.example_trajectory("fig4-mode-switch")
    start = resting_places(cs.solve(robot.with_lengths(lengths[0]), progress=False))[1]
    tracked = cs.track(
        robot, lengths, times, start=start, fall_delay=2.0, substeps=True, progress=False
    )
    t_taut = tracked.events[0].time
    fig, axes = plt.subplots(3, 1, sharex=True, figsize=(8, 7.5), constrained_layout=True)
    fall = tracked.events[-1].row + 1
    for part in (slice(0, fall), slice(fall, len(tracked))):
        kw = {"color": "k", "lw": 2.5, "alpha": 0.35}
        axes[0].plot(tracked.times[part], tracked.tensions[part, 1], **kw)
        axes[1].plot(tracked.times[part], y_alignment(tracked.quaternions[part]), **kw)
        axes[2].plot(tracked.times[part], tracked.positions[part, 0], **kw)
    axes[0].plot([], [], color="k", lw=2.5, alpha=0.35, label="track (quasi-static)")
    for k, shake in enumerate((0.0, 1e-6, 1e-3)):
        first = robot.with_lengths(lengths[0])
        pose = start.pose if shake == 0 else perturb(first, start.pose, shake * 6.5, shake, 0)
        sim = simulate_trajectory(robot, pose, lengths, times, record_every=0.02)
        keep = sim.times <= 25.0
        label = "MuJoCo, in the plane" if shake == 0 else f"MuJoCo, pushed by {shake:g}"
        axes[0].plot(sim.times[keep], sim.tensions[keep, 1], color=f"C{k}", label=label)
        axes[1].plot(sim.times[keep], y_alignment(sim.quaternions[keep]), color=f"C{k}")
        axes[2].plot(sim.times[keep], sim.positions[keep, 0], color=f"C{k}")
    for ax in axes:
        ax.axvline(t_taut, color="tab:red", ls="--", lw=1.0)
        ax.axvline(times[-1], color="0.5", ls=":", lw=1.0)
    axes[0].annotate(
        "cable 2 taut: unstable",
        (t_taut, 0.97),
        xycoords=("data", "axes fraction"),
        ha="right",
        va="top",
        rotation=90,
        fontsize="small",
        color="tab:red",
    )
    axes[0].set_ylabel("tension of cable 2 (N)")
    axes[0].legend(fontsize="small", loc="center right")
    axes[1].set_ylabel("y' . y  (I: +1, II: -1)")
    axes[2].set_ylabel("x of G")
    axes[2].set_xlabel("t (s); lengths held after t = 10")
    fig.suptitle("Fig. 4 robot: cable 2 taken in from 14 to 6.5, started facing mode II")
    fig.savefig(output, dpi=120)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "mode_switch.png")
