"""An effect a scene does not declare costs nothing: the step with and without them.

The column collapse at r0 = 1 cm (2,000 fluid particles) is stepped with the
scene's effects (gravity, viscosity, shifting) and with gravity alone. The
effects are objects built once from the scene's list; the step loops over the
ones that exist, and no hot loop tests a flag. So with gravity alone the
step's split (``StepInfo.timings``: a part per declared effect) holds the
gravity update and nothing for the others, and the rest of the step is the
same work as with all three effects. Compare ``extra_info['split_mean_s']``
of the two entries.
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
    names = [e.name for e in sim.effects]
    assert names == effects  # only the declared effects exist
    benchmark.extra_info["effects"] = names
    benchmark.extra_info["split_mean_s"] = {k: float(np.mean([i.timings[k] for i in infos])) for k in infos[0].timings}
    benchmark.extra_info["particles"] = len(sim.state)
