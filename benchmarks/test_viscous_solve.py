"""The implicit viscous solve of a Bingham mix: Jacobi against smoothed-aggregation AMG.

The column collapse at the paper's count (about 23,600 fluid particles) with
Mix 1's rheology (eta = 9.77 Pa s, tau0 = 200 Pa, m = 1e5 s), after 20 steps of
collapse, so that the effective viscosity spans eta to eta + m tau0 = 2e7 Pa s.
Each round times one implicit solve of the three components at dt = 1 ms
(the step of the force criterion; the explicit limit at this mu would be 1e-9 s),
from the same v*. extra_info holds the iterations, the yielded fraction and the
viscosity range. Jacobi solves the three components in lockstep
(solver.linalg.sparse.block_pcg), AMG one after the other. Jacobi is the faster here, but AMG is the default
of ``viscosity.preconditioner`` (why: solver/effects/viscosity.py, benchmarks/journal/2026-12-15-blas-lockstep-amg-stays.md).
"""
import tomllib
from pathlib import Path

import numpy as np
import pytest

from solver import scene
from solver.step.simulation import Simulation

ROOT = Path(__file__).resolve().parents[1]
SCENE = ROOT / "validation" / "scenes" / "column_collapse.toml"


@pytest.fixture(scope="module")
def collapsed():
    with open(SCENE, "rb") as fh:
        raw = tomllib.load(fh)
    del raw["resolution"]["spacing"]
    raw["resolution"]["particles"] = 23600
    raw["material"].update({"density": 2454.0, "plastic_viscosity": 9.77, "yield_stress": 200.0})
    raw["viscosity"] = {"model": "bingham", "solver": "implicit"}
    sim = Simulation(scene.resolve(raw))
    for _ in range(20):
        sim.step(dt_cap=1e-3)
    sim.prepare()
    return sim


@pytest.mark.parametrize("preconditioner", ["jacobi", "amg"])
def test_implicit_bingham_solve(benchmark, collapsed, preconditioner):
    sim = collapsed
    visc = next(e for e in sim.effects if e.name == "viscosity")
    visc._solve = visc._solve_amg if preconditioner == "amg" else visc._solve_jacobi
    v0 = sim.state.v.copy()
    out = {}

    def solve():
        vstar = v0.copy()
        visc.correct_velocity(sim.ctx, vstar, 1e-3)
        out["v"] = vstar

    benchmark.pedantic(solve, rounds=5, iterations=1, warmup_rounds=1)
    mu = visc._viscosity(sim.ctx, sim.state.v)[0][sim.ctx.fluid]
    benchmark.extra_info.update({
        "preconditioner": preconditioner,
        "viscous_iterations_3_components": visc.last_info["viscous_iterations"],
        "yielded_fraction": visc.last_info["yielded_fraction"],
        "mu_min_Pa_s": float(mu.min()),
        "mu_max_Pa_s": float(mu.max()),
        "fluid_particles": int(sim.ctx.fluid.sum()),
    })
    assert np.isfinite(out["v"]).all()
