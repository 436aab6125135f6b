"""The creeping Mix 1 sheet at the paper's resolution: one full step, timed (pytest-benchmark).

The fixtures are benchmarks/fixtures/creep-23581.npz, a constructed sheet held
but at its rim (``test_creep_step_23581``), and creep-run-23581.npz, the Mix 1
figure run's own stretching sheet (``test_creep_run_step_23581``);
benchmarks/creep.py says how each was made. Each case loads one with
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
  forcing      inexact iterates, each PCG to 0.05 of the last change (viscosity.nonlinear_forcing)
  lagged       one solve with the viscosity of the step's start (viscosity.nonlinear = lagged)
  amg          the scene with the smoothed-aggregation AMG preconditioner
  m1e3, m1e7   the scene at papanastasiou_m = 1e3 and 1e7 (the scene's is 1e5): how the
               solve's cost grows with the viscosity contrast eta + m tau0

``test_creep_time_step_23581`` takes 0.3 s of the sheet at 0.25, 0.5, 1 and 2 times the
force criterion's step (the density relaxation time held at the force
criterion's) and records the rim's mean radial and vertical displacement per
0.1 s: where the sheet should hold (13.1 mm deep, under the yield-stress
depth sqrt(3) tau0 / (rho g) = 14.4 mm), what creeps is the step's error.

``make bench`` runs them with the rest; alone:
``.venv/bin/python -m pytest benchmarks/test_creep.py --benchmark-only``.
"""
import os

import numpy as np
import pytest

from benchmarks import creep
from solver.core.particles import FLUID, Particles

ROUNDS = int(os.environ.get("SCC_BENCH_ROUNDS", "3"))
REFERENCE = ["viscosity.nonlinear_tolerance=1e-6", "viscosity.tolerance=1e-8", "viscosity.nonlinear_max_iterations=300"]
CASES = {
    "scene": [],
    "previous": ["viscosity.nonlinear_start=previous"],
    "rms": ["viscosity.nonlinear_norm=rms"],
    "forcing": ["viscosity.nonlinear_forcing=0.05"],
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


def _first_step(overrides, load=creep.load):
    """The fixture's first step under ``overrides``: (simulation after it, its fluid velocity by pid, StepInfo)."""
    sim = load(overrides)
    info = sim.step()
    return sim, _fluid_velocity(sim), info


@pytest.fixture(scope="module")
def reference():
    return _first_step(REFERENCE)[1]


@pytest.fixture(scope="module")
def run_reference():
    return _first_step(REFERENCE, creep.load_run)[1]


@pytest.mark.parametrize("case", CHOSEN)
def test_creep_step_23581(benchmark, reference, case):
    """One step of the constructed sheet (creep.FIXTURE: held but at its rim)."""
    _time_steps(benchmark, reference, case, creep.load)


@pytest.mark.parametrize("case", CHOSEN)
def test_creep_run_step_23581(benchmark, run_reference, case):
    """One step of the figure run's own late sheet (creep.RUN_FIXTURE: stretching throughout)."""
    _time_steps(benchmark, run_reference, case, creep.load_run)


def _time_steps(benchmark, reference, case, load):
    sim, v1, first = _first_step(CASES[case], load)
    d = v1 - reference
    error = float(np.sqrt((d * d).sum(axis=1).mean() / (reference * reference).sum(axis=1).mean()))
    snapshot = {k: v.copy() for k, v in sim.state.arrays().items()}
    clock = (sim.t, sim.steps, sim.max_acceleration)
    infos = []

    def restore():
        sim.state = Particles.from_arrays(snapshot)
        sim.t, sim.steps, sim.max_acceleration = clock

    def step():
        infos.append(sim.step())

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


STEP_FACTORS = (0.25, 0.5, 1.0, 2.0)  # times the force criterion's step of the scene (0.25 sqrt(h / g) = 7.05 ms here)
WINDOWS = (0.1, 0.2, 0.3)  # s after the fixture: the rim's motion is read per window
RIM = 0.33  # m: the sheet's rim, r > RIM at the fixture (its radius is creep.RADIUS = 0.365 m)


def _step_overrides(factor):
    """Overrides that take steps of ``factor`` times the force criterion's, with the density relaxation time held at
    the force criterion's (projection.relaxation_time), so that only the step changes."""
    sim = creep.load()
    force_time = sim.force_time()
    keep = [f"projection.relaxation_time={force_time!r}"]
    if factor <= 1.0:  # the force criterion bounds the step, whatever the scene says of it
        return keep + ["timestep.force_limits_step=true", f"timestep.force={0.25 * factor!r}"], force_time
    return keep + ["timestep.force_limits_step=false", f"timestep.max={factor * force_time!r}"], force_time


@pytest.mark.parametrize("factor", STEP_FACTORS)
def test_creep_time_step_23581(benchmark, factor):
    """0.3 s of the creeping sheet at STEP_FACTORS times the force criterion's step: what the step costs and how far
    the rim creeps (timed: one round, the whole 0.3 s)."""
    overrides, force_time = _step_overrides(factor)
    sim = creep.load(overrides)
    out = {}

    def run():
        out["snaps"], out["counts"] = creep.advance(sim, WINDOWS)

    benchmark.pedantic(run, rounds=1, iterations=1, warmup_rounds=0)
    snaps, counts = out["snaps"], out["counts"]
    radius = np.hypot(snaps[0][:, 0], snaps[0][:, 1])
    rim = radius > RIM
    dr, dz = [], []
    for a, b in zip(snaps[:-1], snaps[1:]):
        dr.append(float((np.hypot(b[rim, 0], b[rim, 1]) - np.hypot(a[rim, 0], a[rim, 1])).mean()))
        dz.append(float((b[rim, 2] - a[rim, 2]).mean()))
    benchmark.extra_info.update({
        "step_factor": factor, "force_time_s": force_time, "overrides": overrides, "fluid_particles": len(snaps[0]),
        "rim_particles": int(rim.sum()), "windows_s": list(WINDOWS),
        "rim_mean_dr_m": dr, "rim_mean_dz_m": dz, **counts,
    })
    assert counts["steps"] >= round(WINDOWS[-1] / (factor * force_time))  # the step asked for, not a longer one
    assert all(np.isfinite(dr)) and all(np.isfinite(dz))
