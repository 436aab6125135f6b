"""The creeping Mix 1 sheet at the paper's resolution: one full step, timed (pytest-benchmark).

The fixture is benchmarks/fixtures/creep-23581.npz (benchmarks/creep.py says how
it was made and why it stands for the late flow). Each case loads it with
validation/scenes/mix1.toml's keys and the overrides below, takes one step to
compile and to leave the fixture's first step behind, snapshots, and times
``ROUNDS`` steps from that snapshot. extra_info holds, per round, the Picard
iterates, the viscous PCG iterations (the three components' sum), the pressure
PCG iterations and dt; the split of the step; and, for every case, the
velocity's distance from a reference step (Picard to 1e-6 with the PCG to
1e-8) as the rms over the fluid of |v - v_ref| against the rms speed.

Cases (``SCC_CREEP_CASES``, comma-separated, picks some; default all):

  scene        mix1.toml as it stands (Jacobi lockstep PCG, Anderson over 3, max-norm stop)
  previous     Picard from the step's start velocity (viscosity.nonlinear_start)
  rms          the rms stop (viscosity.nonlinear_norm)
  lagged       one solve with the viscosity of the step's start (viscosity.nonlinear = lagged)
  amg          the scene with the smoothed-aggregation AMG preconditioner
  m1e3, m1e7   the scene at papanastasiou_m = 1e3 and 1e7 (the scene's is 1e5): how the
               solve's cost grows with the viscosity contrast eta + m tau0

``make bench`` runs them with the rest; alone:
``.venv/bin/python -m pytest benchmarks/test_creep.py --benchmark-only``.
"""
import os
import time

import numpy as np
import pytest

from benchmarks import creep
from solver.particles import FLUID, Particles

ROUNDS = int(os.environ.get("SCC_BENCH_ROUNDS", "3"))
REFERENCE = ["viscosity.nonlinear_tolerance=1e-6", "viscosity.tolerance=1e-8", "viscosity.nonlinear_max_iterations=300"]
CASES = {
    "scene": [],
    "previous": ["viscosity.nonlinear_start=previous"],
    "rms": ["viscosity.nonlinear_norm=rms"],
    "lagged": ["viscosity.nonlinear=lagged"],
    "amg": ["viscosity.preconditioner=amg"],
    "m1e3": ["material.papanastasiou_m=1e3"],
    "m1e7": ["material.papanastasiou_m=1e7"],
}
CHOSEN = [c for c in os.environ.get("SCC_CREEP_CASES", ",".join(CASES)).split(",") if c]
if unknown := [c for c in CHOSEN if c not in CASES]:
    raise pytest.UsageError(f"SCC_CREEP_CASES: {', '.join(unknown)} unknown; the cases are {', '.join(CASES)}")


def _fluid_velocity(sim):
    st = sim.state
    fl = st.kind == FLUID
    return st.v[fl][np.argsort(st.pid[fl])]


def _first_step(overrides):
    """The fixture's first step under ``overrides``: (simulation after it, its fluid velocity by pid, StepInfo)."""
    sim = creep.load(overrides)
    info = sim.step()
    return sim, _fluid_velocity(sim), info


@pytest.fixture(scope="module")
def reference():
    return _first_step(REFERENCE)[1]


@pytest.mark.parametrize("case", CHOSEN)
def test_creep_step_23581(benchmark, reference, case):
    sim, v1, first = _first_step(CASES[case])
    d = v1 - reference
    error = float(np.sqrt((d * d).sum(axis=1).mean() / (reference * reference).sum(axis=1).mean()))
    snapshot = {k: v.copy() for k, v in sim.state.arrays().items()}
    clock = (sim.t, sim.steps, sim.max_acceleration)
    infos, walls = [], []

    def restore():
        sim.state = Particles.from_arrays(snapshot)
        sim.t, sim.steps, sim.max_acceleration = clock

    def step():
        t = time.perf_counter()
        infos.append(sim.step())
        walls.append(time.perf_counter() - t)

    benchmark.pedantic(step, setup=restore, rounds=ROUNDS, iterations=1, warmup_rounds=0)
    effects = [i.effects for i in infos]
    benchmark.extra_info.update({
        "case": case,
        "overrides": creep.overrides(CASES[case]),
        "fluid_particles": int(np.count_nonzero(sim.state.kind == FLUID)),
        "picard_iterates": [e.get("viscosity.nonlinear_iterations", 1) for e in effects],
        "viscous_pcg_iterations": [e.get("viscosity.viscous_iterations") for e in effects],
        "pressure_pcg_iterations": [i.pcg_iterations for i in infos],
        "dt_s": [i.dt for i in infos],
        "split_mean_s": {k: round(float(np.mean([i.timings[k] for i in infos])), 4) for k in infos[0].timings},
        "first_step_rms_error_vs_reference": round(error, 6),
        "first_step_picard_iterates": first.effects.get("viscosity.nonlinear_iterations", 1),
    })
    # every round repeats the same work from the same snapshot: the same Picard iterates, and the same PCG
    # iterations within 10 % (AMG's scipy CG is not bit-for-bit repeatable across rounds; Jacobi's lockstep is)
    assert len({e.get("viscosity.nonlinear_iterations") for e in effects}) == 1
    pcg = [e.get("viscosity.viscous_iterations") for e in effects]
    assert max(pcg) <= 1.1 * min(pcg)
    assert all(i.pcg_iterations > 0 for i in infos)
