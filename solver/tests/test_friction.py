"""Wall friction (solver/effects/friction.py): the traction -c (v - v_w)_t, independent of resolution.

Setup: a layer of depth h on a friction plate, periodic along the plate, held
on it by gravity, sliding at u0. (Without gravity nothing presses it on the
plate: the density relaxation's round-off push lifted it off at 0.5 mm/s, the
unilateral contact let it go, and a wall out of contact has no friction.) With a viscosity whose slip length mu / c is far larger
than h the layer moves as a rigid plug, and the traction c u over the plate's
area decelerates it as rho h du/dt = -c u:

    u(t) = u0 exp(-c t / (rho h)).

Verdict: the mean velocity follows it within 3 % at t = rho h / c (one e-fold)
at two resolutions (the friction acts over the kernel support next to the
wall, so the plug is not exactly rigid there); the wetted area that the
discretisation attributes to the fluid is the plate's to 1e-3 while the layer
sits on the wall's lattice (the surface delta is renormalised by the
Laplacian's kappa, the same lattice moment), and within 1.5 % once it has slid
(the sum changes with the offset over the dummies: +0.4, +1.0, +1.3 % at
0.2, 0.35 and 0.5 spacings, measured at r0 = 5 mm).
"""
import math

import pytest

from solver import scene
from solver.core.particles import FLUID
from solver.step.simulation import Simulation

RHO, DEPTH, C, U0, ETA = 1000.0, 0.05, 1000.0, 0.1, 1e4


def _layer(r0):
    raw = {
        "effects": ["gravity", "viscosity", "friction"],
        "domain": {"lo": [0.0, 0.0, -4 * r0], "hi": [8 * r0, 8 * r0, 2 * DEPTH], "periodic": [True, True, False]},
        "resolution": {"spacing": r0},
        "material": {"density": RHO, "plastic_viscosity": ETA},
        "run": {"end_time": 1.0},
        "viscosity": {"solver": "implicit"},
        "fluid": [{"shape": "box", "lo": [-1.0, -1.0, 0.0], "hi": [1.0, 1.0, DEPTH]}],
        "wall": [{"shape": "box", "lo": [-1.0, -1.0, -1.0], "hi": [1.0, 1.0, 0.0], "mode": "solid",
                  "condition": "friction", "friction_coefficient": C}],
    }
    sim = Simulation(scene.resolve(raw))
    sim.state.v[sim.state.kind == FLUID, 0] = U0
    return sim


@pytest.mark.parametrize("r0", [0.01, 0.005])
def test_sliding_plug_decays_at_the_friction_rate(r0):
    sim = _layer(r0)
    t_end = RHO * DEPTH / C
    area = 64 * r0 * r0
    info = sim.step(dt_cap=1e-4)  # slid 1e-5 m: on the lattice
    assert info.effects["friction.friction_area_m2"] == pytest.approx(area, rel=1e-3)
    while sim.t < t_end * (1 - 1e-12):
        info = sim.step(dt_cap=min(t_end - sim.t, 0.002))
    fl = sim.state.kind == FLUID
    assert info.effects["friction.friction_area_m2"] == pytest.approx(area, rel=0.015)
    assert sim.state.v[fl, 0].mean() / U0 == pytest.approx(math.exp(-1.0), rel=0.03)
