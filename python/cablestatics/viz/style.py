"""What every figure shares: the matplotlib backend, the colours and the axis labels.

Without a display (and with no backend chosen) matplotlib's ``Agg`` backend is used, so the
figures can be saved from scripts and servers. Importing this module makes that choice, so
every plotting module imports ``plt`` from here.
"""

from __future__ import annotations

import os
import sys

__all__ = [
    "AXIS_COLORS",
    "CABLE_STYLES",
    "PLATFORM_COLOR",
    "WEIGHT_COLOR",
    "length_label",
    "plt",
]


def _has_display() -> bool:
    if not sys.platform.startswith("linux"):
        return True
    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


if "matplotlib.pyplot" not in sys.modules and not os.environ.get("MPLBACKEND"):
    import matplotlib

    if not _has_display():
        matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402

from .scene import STATE_COLORS  # noqa: E402

#: The colour of the platform, in every figure.
PLATFORM_COLOR = "#f2c14e"
#: The colour of the weight arrow at G.
WEIGHT_COLOR = "#00838f"


def length_label(axis: str, robot: object) -> str:
    """An axis label with the robot's length unit: ``x [m]``, ``z [mm]``."""
    return f"{axis} [{getattr(robot, 'units', 'm')}]"


#: The colours of the platform frame's axes x', y', z'.
AXIS_COLORS: tuple[str, str, str] = ("#c62828", "#2e7d32", "#1565c0")
#: Line styles of the cables that are not pulling (a pulling cable is solid, in its tension's
#: colour): zero tension dotted, pushing (infeasible) dash-dotted in a colour that is not on
#: the tension scale, slack dashed grey.
CABLE_STYLES: dict[str, dict[str, object]] = {
    "zero": {"color": STATE_COLORS["zero"], "linewidth": 2.0, "linestyle": ":"},
    "pushing": {"color": STATE_COLORS["pushing"], "linewidth": 2.4, "linestyle": "-."},
    "slack": {"color": STATE_COLORS["slack"], "linewidth": 1.4, "linestyle": "--"},
}
