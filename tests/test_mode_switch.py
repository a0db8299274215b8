"""A 2-cable robot changes operation mode by leaving an unstable configuration (IV-A, IV-E).

The paper's Table I lists, for the Fig. 4 robot, mode II configurations (G7 and G9) whose planar
reduced Hessian is positive definite: a planar model calls them stable. In space they are not:
the platform tilts over the axis B1B2 (G7) or unfolds its crossed cables (G9), and the paper
says it moves away changing its operation mode. The fall simulation, started from each of them
with a small random push, must come to rest at the stable mode I equilibrium of Table I, row 1.
"""

from __future__ import annotations

import numpy as np
import pytest

import cablestatics as cs
from cablestatics.mujoco import perturb

ROBOT = cs.example("fig4")
RESULT = cs.solve(ROBOT, all=True, progress=False)
PLANAR_ONLY = [
    eq
    for eq in RESULT.equilibria
    if len(eq.taut) == 2 and eq.feasible and eq.planar_stability == ">" and not eq.stable
]
STABLE = RESULT.stable()


def test_the_planar_model_is_fooled_only_in_mode_two() -> None:
    # Two such configurations, both in mode II (G7 and G9), and one stable one, in mode I (G1).
    assert [eq.mode for eq in PLANAR_ONLY] == ["II", "II"]
    assert [eq.mode for eq in STABLE] == ["I"]
    assert all(eq.stability == "<>" for eq in PLANAR_ONLY)


@pytest.mark.parametrize("index", range(2))
@pytest.mark.parametrize("seed", range(3))
def test_released_from_a_planar_stable_mode_two_configuration_it_lands_in_mode_one(
    index: int, seed: int
) -> None:
    eq = PLANAR_ONLY[index]
    start = perturb(ROBOT, (eq.position, eq.quaternion), 1e-3 * 6.5, 1e-3, seed)
    out = cs.settle(ROBOT, start, nearest=True)
    assert out.at_rest
    assert out.nearest is not None and out.nearest.mode == "I"
    landed = out.nearest
    assert np.allclose(landed.position, STABLE[0].position, atol=1e-6)
    # It moved away: from the mode II pose to the mode I one, about 0.5 apart.
    assert np.linalg.norm(landed.position - eq.position) > 0.3
