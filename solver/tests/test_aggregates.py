"""Aggregates as tagged particles (paper section 7, solver/effects/aggregates.py): counts, volumes, the draw.

Setup: a free cube of fluid 0.1 m on a side at r0 = 5 mm (8,000 particles,
125 mm^3 each), with one class of 10 mm spheres (524 mm^3, four times the
resolution) at 2800 kg/m^3 and 15 %, in a concrete of 2454 kg/m^3.
Reference: n = round(phi V / sphere), V_k = sphere rho_k / rho, the paste the
rest of the mass and volume. Verdict: counts exact, volume and mass to
round-off, the same seed the same particles; a class finer than the
resolution and inconsistent lists are refused with the key named.
"""
import math

import numpy as np
import pytest

from solver import scene
from solver.effects.aggregates import classes
from solver.core.particles import FLUID
from solver.core.errors import SceneError
from solver.step.simulation import Simulation

SIDE, R0, RHO = 0.1, 0.005, 2454.0
SPHERE = math.pi * 0.010**3 / 6


def _cube(seed=0, diameters=(0.010,), densities=(2800.0,), fractions=(0.15,), effects=("aggregates",)):
    raw = {
        "effects": list(effects),
        "domain": {"lo": [-0.1, -0.1, -0.1], "hi": [0.2, 0.2, 0.2]},
        "resolution": {"spacing": R0, "seed": seed},
        "material": {"density": RHO},
        "run": {"end_time": 1.0},
        "fluid": [{"shape": "box", "lo": [0.0, 0.0, 0.0], "hi": [SIDE, SIDE, SIDE]}],
        "aggregates": {"diameters": list(diameters), "densities": list(densities), "volume_fractions": list(fractions)},
    }
    return Simulation(scene.resolve(raw))


def test_counts_volumes_and_mass_add_up():
    sim = _cube()
    st = sim.state
    fluid = st.kind == FLUID
    n = int(fluid.sum())
    assert n == 8000
    big = fluid & (st.tag == 1)
    assert big.sum() == round(0.15 * SIDE**3 / SPHERE) == 286
    assert np.allclose(st.vol[big], SPHERE * 2800.0 / RHO, rtol=1e-14)
    # The concrete's volume and mass are kept: what the aggregates take, the paste gives up.
    assert st.vol[fluid].sum() == pytest.approx(SIDE**3, rel=1e-12)
    paste = fluid & (st.tag == 0)
    rho_paste = (RHO - 0.15 * 2800.0) / 0.85
    # The paste's share is its nominal one, 0.85 V rho_paste / rho, plus what the rounding
    # of 286.48 spheres to 286 left over.
    leftover = (0.15 * SIDE**3 / SPHERE - 286) * SPHERE * 2800.0 / RHO
    assert st.vol[paste].sum() == pytest.approx(0.85 * SIDE**3 * rho_paste / RHO + leftover, rel=1e-12)


def test_same_seed_same_particles():
    a, b, c = _cube(seed=1).state, _cube(seed=1).state, _cube(seed=2).state
    assert np.array_equal(a.tag, b.tag) and np.array_equal(a.vol, b.vol)
    assert not np.array_equal(a.tag, c.tag)
    # Drawn over the whole cube: the aggregates' mean height is the cube's, within
    # 4 standard errors of a uniform draw of 286 (sigma = SIDE / sqrt(12) / sqrt(286)).
    for st in (a, c):
        z = st.x[(st.kind == FLUID) & (st.tag == 1), 2]
        assert abs(z.mean() - SIDE / 2) < 4 * SIDE / math.sqrt(12 * len(z))


def test_without_the_effect_nothing_changes():
    st = _cube(effects=()).state
    assert not st.tag.any()
    assert np.allclose(st.vol[st.kind == FLUID], R0**3)


def test_class_finer_than_the_resolution_is_refused():
    # 4 mm: 33.5 mm^3 against 125 mm^3 per particle.
    with pytest.raises(SceneError, match=r"aggregates\.diameters\[0\] = 0\.004: .*at least 29842 particles"):
        _cube(diameters=(0.004,))
    with pytest.raises(SceneError, match=r"aggregates\.diameters, aggregates\.densities, aggregates\.volume_fractions: lists of 1, 2 and 1"):
        _cube(densities=(2800.0, 2800.0))
    with pytest.raises(SceneError, match=r"aggregates\.volume_fractions = \[0\.6, 0\.5\]: must add up to less than 1"):
        _cube(diameters=(0.010, 0.010), densities=(2800.0, 2800.0), fractions=(0.6, 0.5))
    with pytest.raises(SceneError, match=r"aggregates\.densities\[0\] = -1"):
        _cube(densities=(-1.0,))
    with pytest.raises(SceneError, match=r"aggregates\.diameters = \[\]: the \"aggregates\" effect needs at least one class"):
        _cube(diameters=(), densities=(), fractions=())


def test_heavier_classes_than_the_mix_are_refused():
    # Heavier spheres than the concrete at 90 % would leave the paste a negative density.
    with pytest.raises(SceneError, match="paste particles of density -"):
        classes(1e-3, 8000, RHO, [0.010], [2800.0], [0.9])
