"""Unilateral wall contact (solver/step/projection.py, ``projection.wall_contact``): a wall pushes but does not pull.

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

A wall out of contact exerts no stress of any kind: the same plate, now a
friction wall (the Mix scenes' 1.45e4 Pa s/m) sliding along x at U = 0.5 m/s
as it leaves, with an implicit viscous solve of a Newtonian 1 Pa s. Reference:
the falling water feels nothing of the plate, so its x velocity stays zero.
Verdict: to round-off (measured 0 exactly) with the released pairs skipped by
the friction (``Context.detached``). With friction across them the plate
dragged the water along until it was out of reach: x velocities up to
0.062 m/s at T (mean 0.016 m/s).
"""
import numpy as np

from solver import scene
from solver.core.particles import FLUID
from solver.step.simulation import Simulation

RHO, DEPTH, R0, W, T, G = 1000.0, 0.05, 0.01, 1.0, 0.03, 9.81
U, FRICTION = 0.5, 1.452e4  # m/s, Pa s/m


def _fall(contact, friction=False):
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
    if friction:
        raw["effects"] += ["viscosity", "friction"]
        raw["material"]["plastic_viscosity"] = 1.0
        raw["viscosity"] = {"solver": "implicit"}
        raw["wall"][0].update({"velocity": [U, 0.0, -W], "condition": "friction", "friction_coefficient": FRICTION})
    sim = Simulation(scene.resolve(raw))
    lowest = 0.0
    while sim.t < T * (1 - 1e-12):
        sim.step(dt_cap=T - sim.t)
        fl = sim.state.kind == FLUID
        lowest = min(lowest, float(sim.state.p[fl].min()))
    fl = sim.state.kind == FLUID
    return sim.state.v[fl], lowest


def test_a_plate_pulled_away_leaves_the_water_falling_freely():
    v, _ = _fall("unilateral")
    assert np.abs(v[:, 2] / (-G * T) - 1.0).max() < 1e-6


def test_bilateral_contact_sucks_the_water_after_the_plate():
    v, lowest = _fall("bilateral")
    assert v[:, 2].mean() < -1.5 * G * T
    assert lowest < -RHO * G * DEPTH  # tension beyond the layer's hydrostatic pressure


def test_a_sliding_friction_plate_out_of_contact_drags_nothing():
    v, _ = _fall("unilateral", friction=True)
    assert np.abs(v[:, 2] / (-G * T) - 1.0).max() < 1e-6
    assert np.abs(v[:, 0]).max() < 1e-9 * U
