"""What the declared effects cost: the step of the column collapse with gravity alone and with three effects.

The column collapse at r0 = 1 cm (2,000 fluid particles) is stepped with the
scene's effects (gravity, viscosity, shifting) and with gravity alone. The
step's split (``StepInfo.timings``: a part per declared effect) is recorded
in ``extra_info['split_mean_s']``: compare the two entries' parts outside the
effects (neighbours, pressure, update), the same work in both. That an
undeclared effect costs nothing is a fact about calls, not times, and is
tested as one: a step never calls into the module of an effect the scene
does not declare (solver/tests/test_effect_registry.py).
"""
import tomllib
from pathlib import Path

import numpy as np
import pytest

from solver import scene
from solver.core.particles import Particles
from solver.step.simulation import Simulation

ROOT = Path(__file__).resolve().parents[1]
SCENE = ROOT / "validation" / "scenes" / "column_collapse.toml"


@pytest.mark.parametrize("effects", [["gravity"], ["gravity", "viscosity", "shifting"]], ids=["gravity-only", "all-three"])
def test_step_with_effects(benchmark, effects):
    with open(SCENE, "rb") as fh:
        raw = tomllib.load(fh)
    raw["effects"] = effects
    sim = Simulation(scene.resolve(raw))
    for _ in range(5):  # compile and leave the lattice at rest
        sim.step()
    snapshot = {k: v.copy() for k, v in sim.state.arrays().items()}
    clock = (sim.t, sim.steps, sim.max_acceleration)
    infos = []

    def restore():
        sim.state = Particles.from_arrays(snapshot)
        sim.t, sim.steps, sim.max_acceleration = clock

    def step():
        infos.append(sim.step())

    benchmark.pedantic(step, setup=restore, rounds=20, iterations=1, warmup_rounds=1)
    benchmark.extra_info["effects"] = [e.name for e in sim.effects]
    benchmark.extra_info["split_mean_s"] = {k: float(np.mean([i.timings[k] for i in infos])) for k in infos[0].timings}
    benchmark.extra_info["particles"] = len(sim.state)
