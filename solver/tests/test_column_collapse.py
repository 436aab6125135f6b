"""Viscous column collapse: a 3D Newtonian column spreading under gravity in a tank.

Setup: the shipped scene validation/scenes/column_collapse.toml (rho and eta of
Mix 4, a 0.1 x 0.1 x 0.2 m column, a 0.4 m long no-slip tank) at r0 = 1.25 cm
(1,024 fluid particles), 0.4 s of simulated time: the front runs out to about
2.4 column widths.
Verdict, as the issue states it: the run is stable (no blow-up, no particle
lost, kinetic energy bounded by the released potential energy), and the
kernel-sum number density of interior particles (fluid whose support holds no
free-surface particle) stays within 1 % of its initial value on average.
"""
from pathlib import Path

import numpy as np
import pytest

from solver import scene
from solver.core.particles import FLUID
from solver.step.simulation import Simulation

SCENE = Path(__file__).resolve().parents[2] / "validation" / "scenes" / "column_collapse.toml"


@pytest.fixture(scope="module")
def collapse():
    sim = Simulation(scene.load(SCENE, ["resolution.spacing=0.0125", "run.end_time=0.4"]))
    fluid = sim.state.kind == FLUID
    n0 = int(fluid.sum())
    g = 9.81
    potential0 = float(sim.rho * g * (sim.state.vol[fluid] * sim.state.x[fluid, 2]).sum())
    history = [sim.diagnostics()]
    while sim.t < 0.4 - 1e-12:
        sim.step(dt_cap=0.4 - sim.t)
        if sim.steps % 25 == 0:
            history.append(sim.diagnostics())
    history.append(sim.diagnostics())
    return sim, n0, potential0, history


def test_runs_stably_and_spreads(collapse):
    sim, n0, potential0, history = collapse
    st = sim.state
    fluid = st.kind == FLUID
    assert int(fluid.sum()) == n0
    assert np.isfinite(st.x).all() and np.isfinite(st.v).all()
    # no particle through the walls of the 0.4 x 0.1 m tank (half a spacing of tolerance)
    x = st.x[fluid]
    tol = 0.5 * sim.dx
    assert (x[:, 0] > -tol).all() and (x[:, 0] < 0.4 + tol).all()
    assert (x[:, 1] > -tol).all() and (x[:, 1] < 0.1 + tol).all() and (x[:, 2] > -tol).all()
    assert x[:, 0].max() > 0.2  # the front has run out beyond two column widths (measured 0.24 m)
    # energy: the kinetic energy never exceeds the potential energy released so far
    potential = float(sim.rho * 9.81 * (st.vol[fluid] * st.x[fluid, 2]).sum())
    assert max(h["kinetic_energy_J"] for h in history) < potential0 - potential


def test_interior_number_density_within_one_percent(collapse):
    _, _, _, history = collapse
    errors = [h["density_error_mean"] for h in history]
    assert max(errors) < 0.01, errors
