"""Hydrostatic tank: water at rest in a 3D tank of dummy-particle walls, free surface on top.

Setup: 0.1 m of water (rho = 1000 kg/m^3) in a 0.1 x 0.1 m tank, r0 = 1 cm
(1,000 fluid particles), gravity only, 1 s of simulated time (about 110 steps).
Reference: P = rho g (H - z). P = 0 is imposed on the free-surface particles
(paper section 6), so H is the height of the free-surface particles.
Verdict, as the issue states it: below the surface layer P is within 2 % of the
reference; the peak speed stays below 1 % of sqrt(g H); the free surface does
not drift (here: by less than a tenth of a particle spacing).
"""
import math

import numpy as np
import pytest

from solver import scene
from solver.core.particles import FLUID
from solver.step.simulation import Simulation

TANK = """
effects = ["gravity"]
[domain]
lo = [-0.05, -0.05, -0.05]
hi = [0.15, 0.15, 0.2]
[resolution]
spacing = 0.01
[material]
density = 1000.0
[run]
end_time = 1.0
[[fluid]]
shape = "box"
lo = [0.0, 0.0, 0.0]
hi = [0.1, 0.1, 0.1]
[[wall]]
shape = "box"
lo = [0.0, 0.0, 0.0]
hi = [0.1, 0.1, 0.15]
mode = "container"
open = ["top"]
"""


def _surface_height(sim):
    sim.prepare()
    surface = sim.projection.free_surface(sim.state, sim.ctx.nb, sim.ctx.fv, sim.ctx.shepard, sim.dx)
    return float(sim.state.x[surface, 2].mean()), surface


@pytest.fixture(scope="module")
def tank(tmp_path_factory):
    path = tmp_path_factory.mktemp("tank") / "tank.toml"
    path.write_text(TANK)
    sim = Simulation(scene.load(path))
    h0, _ = _surface_height(sim)
    peak = 0.0
    while sim.t < 1.0 - 1e-12:
        sim.step(dt_cap=1.0 - sim.t)
        fluid = sim.state.kind == FLUID
        peak = max(peak, float(np.linalg.norm(sim.state.v[fluid], axis=1).max()))
    return sim, h0, peak


def test_pressure_is_hydrostatic(tank):
    sim, _, _ = tank
    height, surface = _surface_height(sim)
    st = sim.state
    below = (st.kind == FLUID) & ~surface
    reference = 1000.0 * 9.81 * (height - st.x[below, 2])
    error = np.abs(st.p[below] - reference) / reference
    assert error.max() < 0.02  # measured 0.9 %


def test_peak_speed_small(tank):
    _, h0, peak = tank
    assert peak < 0.01 * math.sqrt(9.81 * 0.1)  # measured 0.3 %


def test_surface_does_not_drift(tank):
    sim, h0, _ = tank
    height, surface = _surface_height(sim)
    assert surface.sum() == 100  # the top layer, edges and corners included
    assert abs(height - h0) < 0.1 * sim.dx  # measured 0.04 r0
