"""The kinematic condition of every wall (solver/step/boundaries.py): nothing moves into a wall, whatever its slip.

Setup: a periodic layer of water 5 cm deep (r0 = 1 cm) on a plate, for each
wall condition (no-slip, free-slip, friction), the plate at rest or moving
down at W = 0.3 m/s (a wall moving away from the fluid, as the lifted cone
does). The bottom layer is put at 0.4 r0 above the plate's surface, inside
the r0 / 2 within which the condition holds; the particles are given
velocities (U, 0, w) with w from -1 to 1 m/s at random.
Reference: v -= n min(n . (v - v_w), 0) with n = +z: in the bottom layer
w becomes max(w, -W) and U is untouched; above it (1.5 r0 and higher)
nothing changes.
Verdict: to round-off (the normal of a flat plate's dummy particles is z
exactly; the weighted mean is normalised, 1e-15), for every condition.
"""
import numpy as np
import pytest

from solver.step import boundaries
from solver import scene
from solver.core.particles import FLUID
from solver.step.simulation import Simulation

R0, DEPTH, U = 0.01, 0.05, 0.2


def _layer(condition, w_wall):
    raw = {
        "effects": ["gravity", "viscosity", "friction"] if condition == "friction" else ["gravity"],
        "domain": {"lo": [0.0, 0.0, -0.5], "hi": [8 * R0, 8 * R0, 2 * DEPTH], "periodic": [True, True, False]},
        "resolution": {"spacing": R0},
        "material": {"density": 1000.0, "plastic_viscosity": 1.0},
        "run": {"end_time": 1.0},
        "fluid": [{"shape": "box", "lo": [-1.0, -1.0, 0.0], "hi": [1.0, 1.0, DEPTH]}],
        "wall": [{"shape": "box", "lo": [-1.0, -1.0, -1.0], "hi": [1.0, 1.0, 0.0], "mode": "solid", "condition": condition,
                  "friction_coefficient": 1.452e4 if condition == "friction" else 0.0, "velocity": [0.0, 0.0, -w_wall]}],
    }
    sim = Simulation(scene.resolve(raw))
    st = sim.state
    bottom = (st.kind == FLUID) & (st.x[:, 2] < R0)
    st.x[bottom, 2] = 0.4 * R0
    sim.prepare()
    return sim


@pytest.mark.parametrize("w_wall", [0.0, 0.3])
@pytest.mark.parametrize("condition", ["no-slip", "free-slip", "friction"])
def test_no_fluid_moves_into_a_wall(condition, w_wall):
    sim = _layer(condition, w_wall)
    st = sim.state
    fluid = st.kind == FLUID
    v = np.zeros_like(st.v)
    v[fluid, 0] = U
    v[fluid, 2] = np.random.default_rng(1).uniform(-1.0, 1.0, fluid.sum())
    expected = v.copy()
    bottom = fluid & (st.x[:, 2] < R0)
    expected[bottom, 2] = np.maximum(v[bottom, 2], -w_wall)
    into = int((bottom & (v[:, 2] < -w_wall)).sum())
    assert boundaries.impermeable(sim.ctx, v) == into > 0
    assert np.abs(v[fluid] - expected[fluid]).max() < 1e-12
