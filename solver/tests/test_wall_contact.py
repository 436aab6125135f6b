"""Unilateral wall contact (solver/projection.py, ``projection.wall_contact``): a wall pushes but does not pull.

Setup: a periodic layer of water 5 cm deep (r0 = 1 cm) on a plate that moves
down at W = 1 m/s from t = 0, gravity only, to T = 0.03 s. Faster than the
water can fall (g T = 0.29 m/s), the plate leaves it.
Reference: air gets under the water, which falls freely: a uniform velocity
-g t, and P = 0 throughout.
Verdict: unilateral, every particle's vertical velocity is -g T to 1e-6 (the
free fall is uniform and so divergence-free, and with every plate pair released
nothing else acts: measured exact); bilateral
(every wall pair holding the fluid's normal velocity to the wall's), the plate
sucks the water down with it, faster than the free fall, with a pressure below
zero: the behaviour that held concrete in the lifted Abrams cone (measured:
3.4 times the free fall, P down to -4,050 Pa against the layer's hydrostatic
490 Pa).
"""
import numpy as np

from solver import scene
from solver.particles import FLUID
from solver.simulation import Simulation

RHO, DEPTH, R0, W, T, G = 1000.0, 0.05, 0.01, 1.0, 0.03, 9.81


def _fall(contact):
    raw = {
        "effects": ["gravity"],
        "domain": {"lo": [0.0, 0.0, -0.5], "hi": [8 * R0, 8 * R0, 2 * DEPTH], "periodic": [True, True, False]},
        "resolution": {"spacing": R0},
        "material": {"density": RHO},
        "projection": {"wall_contact": contact},
        "run": {"end_time": T},
        "fluid": [{"shape": "box", "lo": [-1.0, -1.0, 0.0], "hi": [1.0, 1.0, DEPTH]}],
        "wall": [{"shape": "box", "lo": [-1.0, -1.0, -1.0], "hi": [1.0, 1.0, 0.0], "mode": "solid",
                  "velocity": [0.0, 0.0, -W]}],
    }
    sim = Simulation(scene.resolve(raw))
    lowest = 0.0
    while sim.t < T * (1 - 1e-12):
        sim.step(dt_cap=T - sim.t)
        fl = sim.state.kind == FLUID
        lowest = min(lowest, float(sim.state.p[fl].min()))
    fl = sim.state.kind == FLUID
    return sim.state.v[fl, 2], lowest


def test_a_plate_pulled_away_leaves_the_water_falling_freely():
    vz, _ = _fall("unilateral")
    assert np.abs(vz / (-G * T) - 1.0).max() < 1e-6


def test_bilateral_contact_sucks_the_water_after_the_plate():
    vz, lowest = _fall("bilateral")
    assert vz.mean() < -1.5 * G * T
    assert lowest < -RHO * G * DEPTH  # tension beyond the layer's hydrostatic pressure
