"""Per-step benchmarks: the column collapse at the paper's particle count, and the slump-flow scene of Mixes 1 and 4 at three sizes.

Run with ``make bench`` (pytest-benchmark; results saved as JSON under
benchmarks/results/). Not part of ``make test``: pytest's testpaths do not
include benchmarks/, so it is only collected when named explicitly.

Cases (``SCC_BENCH_CASES``, comma-separated ids, picks some; default all):

  column-23600     the viscous column collapse (validation/scenes/column_collapse.toml)
                   with resolution.spacing replaced by resolution.particles = 23600
  mix1-N, mix4-N   the slump-flow test of validation/scenes/mix1.toml and mix4.toml
                   (Bingham, implicit viscosity, friction walls; Mix 4 with its fibres)
                   at resolution.particles = N for N = 5,000, 23,581 (the paper's) and
                   100,000, in the ring fill without packing (the random fill's packing
                   takes minutes, and the step's work is the same); Mix 1 without its
                   aggregate particles, which cost nothing per step (they only set
                   masses at the start) and need 20,508 particles to be resolved

Each case is advanced WARMUP_STEPS steps (which also compiles every Numba
function) so that the state is moving, not at rest: the column collapsing, the
cone lifting. That state is snapshotted; every round of every benchmark starts
from the snapshot, so each round times the same, comparable work (same pairs,
same PCG start).

  test_step          one full Simulation.step(); the split of StepInfo.timings (a part
                     per effect), counts, pairs, PCG and viscous iterations, threads and
                     microseconds per particle-step go into extra_info
  test_neighbours    the neighbour search of prepare(): sort_order, permute, find_pairs
  test_kernels       the rest of prepare(): kernel_values, corrected_gradients
  test_pressure      the pressure part of the step: free surface, divergence,
                     Projection.solve (assembly, PCG, corrector)
  test_output        one frame written to a VTKHDF series (solver.run.io), as a run writes it
"""
import ctypes
import glob
import os
import resource
import time
import tomllib
from pathlib import Path

import numba
import numpy as np
import pytest

from solver.sph import correction, neighbours
from solver.run import io
from solver.core import particles
from solver import scene
from solver.core.particles import Particles
from solver.step.simulation import Simulation

ROOT = Path(__file__).resolve().parents[1]
SCENES = ROOT / "validation" / "scenes"
SCENE = SCENES / "column_collapse.toml"
PARTICLES = 23_600  # the paper's count of fluid particles
SLUMP_SIZES = (5_000, 23_581, 100_000)
WARMUP_STEPS = 5
ROUNDS = int(os.environ.get("SCC_BENCH_ROUNDS", "10"))
ENV_KEYS = ("NUMBA_NUM_THREADS", "NUMBA_THREADING_LAYER", "OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS")  # recorded: they change the numbers


def _cpu_times():
    """The aggregate 'cpu' line of /proc/stat (user .. steal, in ticks), or None."""
    try:
        with open("/proc/stat") as fh:
            fields = fh.readline().split()
        return [int(v) for v in fields[1:9]]
    except (OSError, ValueError):
        return None


def _steal_fraction(before, after):
    """Fraction of CPU time the hypervisor took away between two _cpu_times()."""
    if before is None or after is None:
        return None
    delta = [b - a for a, b in zip(before, after)]
    total = sum(delta)
    return round(delta[7] / total, 4) if total > 0 else None


def _blas_threads():
    """Threads of the OpenBLAS that numpy (and so scipy's cg) uses, or None if unknown."""
    libs = glob.glob(os.path.join(os.path.dirname(np.__file__), os.pardir, "numpy.libs", "libscipy_openblas*.so*"))
    for path in libs:
        try:
            lib = ctypes.CDLL(path)
        except OSError:
            continue
        for name in ("scipy_openblas_get_num_threads64_", "openblas_get_num_threads64_", "openblas_get_num_threads"):
            fn = getattr(lib, name, None)
            if fn is not None:
                return int(fn())
    return None


@numba.njit(parallel=True, cache=True)
def _busy(n):
    s = 0.0
    for i in numba.prange(n):
        x = float(i)
        for _ in range(50):
            x = x * 0.999 + 1.0
        s += x
    return s


def _machine():
    """What the machine delivers, measured: the benchmarks' numbers depend on it.

    parallel_speedup: a compute-bound Numba prange loop on all Numba threads
    against one thread (about the thread count on dedicated cores).
    blas_ddot_us: one numpy dot of two vectors of 20,000 (the size of the PCG
    vectors here), as scipy's cg calls it several times per iteration.
    """
    n = 2_000_000
    _busy(1000)
    threads = numba.get_num_threads()

    def best(fn, repeat):
        out = []
        for _ in range(repeat):
            t = time.perf_counter()
            fn()
            out.append(time.perf_counter() - t)
        return min(out)

    t_all = best(lambda: _busy(n), 3)
    numba.set_num_threads(1)
    try:
        t_one = best(lambda: _busy(n), 3)
    finally:
        numba.set_num_threads(threads)
    v = np.random.default_rng(0).random(20_000)
    ddot = best(lambda: [np.dot(v, v) for _ in range(20)], 3) / 20
    return {"parallel_speedup": round(t_one / t_all, 2), "blas_ddot_us": round(ddot * 1e6, 1)}


def _peak_rss_mib():
    return round(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0, 1)  # ru_maxrss is KiB on Linux


def _column():
    with open(SCENE, "rb") as fh:
        raw = tomllib.load(fh)
    # As `--set resolution.particles=23600` with resolution.spacing cleared.
    del raw["resolution"]["spacing"]
    raw["resolution"]["particles"] = PARTICLES
    return scene.resolve(raw), f"{SCENE.relative_to(ROOT)} with resolution.particles = {PARTICLES}", PARTICLES


def _slump(mix, n):
    overrides = [f"resolution.particles={n}", "resolution.packing=0", "cone.placement=conformal"]
    if mix == "mix1":
        overrides.append('effects=["gravity", "viscosity"]')  # without the aggregate particles (module docstring)
    path = SCENES / f"{mix}.toml"
    return scene.load(path, overrides), f"{path.relative_to(ROOT)} with " + ", ".join(overrides), n


CASES = {"column-23600": _column, **{f"{mix}-{n}": (lambda mix=mix, n=n: _slump(mix, n)) for mix in ("mix1", "mix4") for n in SLUMP_SIZES}}
CHOSEN = [c for c in os.environ.get("SCC_BENCH_CASES", ",".join(CASES)).split(",") if c]
if unknown := [c for c in CHOSEN if c not in CASES]:
    raise pytest.UsageError(f"SCC_BENCH_CASES: {', '.join(unknown)} unknown; the cases are {', '.join(CASES)}")


class Case:
    """The warmed-up simulation and a snapshot to restore before every round."""

    def __init__(self, name):
        resolved, self.description, self.target = CASES[name]()
        self.name = name
        self.sim = sim = Simulation(resolved)
        t0 = time.perf_counter()
        self.warmup = [sim.step() for _ in range(WARMUP_STEPS)]
        self.warmup_s = time.perf_counter() - t0
        self.snapshot = {k: v.copy() for k, v in sim.state.arrays().items()}
        self.clock = (sim.t, sim.steps, sim.max_acceleration)
        self.reference = sim.step()  # the step every round repeats (for the part benchmarks to check against)
        self.machine = _machine()

    def restore(self):
        sim = self.sim
        sim.state = Particles.from_arrays(self.snapshot)  # copies
        sim.t, sim.steps, sim.max_acceleration = self.clock

    def info(self):
        """What every benchmark records: sizes, threads, memory."""
        sim, st = self.sim, self.sim.state
        kind = st.kind
        nb = sim.ctx.nb
        stepped = sim.ctx.state  # the particles in the step: the dummies out of the fluid's reach are left out
        rows_fluid = np.repeat(stepped.kind == particles.FLUID, np.diff(nb.start))
        pair_arrays = [nb.start, nb.nbr, nb.dx, nb.r, sim.ctx.wv, sim.ctx.fv, sim.ctx.wt, sim.ctx.gs, sim.ctx.gw, sim.ctx.shepard]
        return {
            "case": self.name,
            "scene": self.description,
            "effects": list(sim.scene["effects"]),
            "density_kg_m3": sim.scene["material"]["density"],
            "plastic_viscosity_Pa_s": sim.scene["material"]["plastic_viscosity"],
            "spacing_m": sim.dx,
            "fluid_particles": int(np.count_nonzero(kind == particles.FLUID)),
            "wall_particles": int(np.count_nonzero(kind == particles.WALL)),
            "particles": len(st),
            "particles_in_step": len(stepped),
            "pairs": int(len(nb.nbr)),
            "pairs_of_fluid_rows": int(np.count_nonzero(rows_fluid)),
            "pairs_of_wall_rows": int(np.count_nonzero(~rows_fluid)),
            "pair_arrays_MiB": round(sum(a.nbytes for a in pair_arrays) / 2**20, 1),
            "warmup_steps": WARMUP_STEPS,
            "warmup_s": round(self.warmup_s, 2),
            "state_time_s": self.clock[0],
            "max_speed_m_s": float(np.sqrt((st.v[kind == particles.FLUID] ** 2).sum(axis=1).max())),
            "numba_threads": numba.get_num_threads(),
            "numba_threading_layer": numba.threading_layer(),
            "blas_threads": _blas_threads(),
            "machine": self.machine,
            "cpu_count": os.cpu_count(),
            "affinity_cpus": len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else None,
            "env": {k: os.environ.get(k) for k in ENV_KEYS},
        }


@pytest.fixture(scope="module", params=CHOSEN)
def case(request):
    c = Case(request.param)
    c.restore()
    c.sim.prepare()  # so info() sees the pairs of the snapshot
    return c


def _pedantic(benchmark, case, target, setup):
    before, usage = _cpu_times(), resource.getrusage(resource.RUSAGE_SELF)
    result = benchmark.pedantic(target, setup=setup, rounds=ROUNDS, iterations=1, warmup_rounds=0)
    after, usage_after = _cpu_times(), resource.getrusage(resource.RUSAGE_SELF)
    benchmark.extra_info.update(case.info())
    benchmark.extra_info["rounds"] = ROUNDS
    # Per round, setup included (a restore copies about 20 MB): CPU seconds of all
    # threads in user and kernel mode, and minor page faults (first touch of new memory).
    benchmark.extra_info["user_s_per_round"] = round((usage_after.ru_utime - usage.ru_utime) / ROUNDS, 4)
    benchmark.extra_info["sys_s_per_round"] = round((usage_after.ru_stime - usage.ru_stime) / ROUNDS, 4)
    benchmark.extra_info["minor_faults_per_round"] = round((usage_after.ru_minflt - usage.ru_minflt) / ROUNDS)
    benchmark.extra_info["cpu_steal_fraction"] = _steal_fraction(before, after)
    benchmark.extra_info["peak_rss_MiB"] = _peak_rss_mib()
    return result


def _mean_s(benchmark, fallback):
    stats = getattr(getattr(benchmark, "stats", None), "stats", None)
    return float(stats.mean) if stats is not None else float(np.mean(fallback))


def test_step(benchmark, case):
    """One full step: neighbours + kernel corrections, effects, pressure, update."""
    infos, walls = [], []

    def step():
        t = time.perf_counter()
        infos.append(case.sim.step())
        walls.append(time.perf_counter() - t)

    _pedantic(benchmark, case, step, case.restore)
    parts = {k: float(np.mean([i.timings[k] for i in infos])) for k in infos[0].timings}
    mean = _mean_s(benchmark, walls)
    ex = benchmark.extra_info
    ex["split_mean_s"] = {k: round(v, 4) for k, v in parts.items()}
    ex["split_median_s"] = {k: round(float(np.median([i.timings[k] for i in infos])), 4) for k in parts}
    ex["split_fraction"] = {k: round(v / mean, 3) for k, v in parts.items()}
    ex["outside_split_s"] = round(mean - sum(parts.values()), 4)  # time_step() and _check() are outside the split
    ex["pcg_iterations"] = [i.pcg_iterations for i in infos]
    ex["pcg_residual_max"] = max(i.pcg_residual for i in infos)
    ex["surface_particles"] = infos[-1].surface
    ex["gradient_fallbacks"] = infos[-1].fallback
    ex["dt_s"] = infos[-1].dt
    ex["us_per_fluid_particle_step"] = round(mean / ex["fluid_particles"] * 1e6, 2)
    ex["us_per_particle_step"] = round(mean / ex["particles_in_step"] * 1e6, 2)  # fluid and the wall particles in the step
    ex["effects_reported"] = {k: [i.effects.get(k) for i in infos] for k in infos[0].effects}  # viscous and Picard iterations
    assert abs(ex["fluid_particles"] - case.target) < 0.02 * case.target
    assert ex["max_speed_m_s"] > 0.0  # not the lattice at rest
    assert all(i.pcg_iterations > 0 for i in infos)
    assert {i.pcg_iterations for i in infos} == {case.reference.pcg_iterations}  # every round did the same work


def test_neighbours(benchmark, case):
    """Neighbour search as prepare() does it: sort_order, permute the state, find_pairs."""
    sim = case.sim
    case.restore()
    sim.prepare()  # the pairs of every particle, which this search finds (a step's are of the particles in reach)

    def search():
        st = sim.state
        st.permute(neighbours.sort_order(st.x, sim.h, sim.lo, sim.hi, sim.periodic))
        return neighbours.find_pairs(st.x, sim.h, sim.lo, sim.hi, sim.periodic)

    nb = _pedantic(benchmark, case, search, case.restore)
    assert len(nb.nbr) == benchmark.extra_info["pairs"]


def test_kernels(benchmark, case):
    """The rest of prepare(): kernel values and the Bonet-Lok corrected gradients."""
    sim = case.sim
    case.restore()
    sim.prepare()
    st, nb = sim.state, sim.ctx.nb

    def kernels_():
        wv, fv = correction.kernel_values(nb.r, sim.h)
        return correction.corrected_gradients(nb.start, nb.nbr, nb.dx, wv, fv, st.vol, sim.w0, sim.max_condition, sim.correct)

    _pedantic(benchmark, case, kernels_, None)


def test_pressure(benchmark, case):
    """Free surface, divergence of v* and Projection.solve, as in step()."""
    sim = case.sim
    case.restore()
    sim.prepare()
    st, ctx = sim.state, sim.ctx
    dt = sim.time_step()
    vstar = st.v.copy()
    for e in sim.effects:
        e.accelerate(ctx, vstar, dt)
    p0, gradp0 = st.p.copy(), st.gradp.copy()
    infos = []

    def setup():
        st.p, st.gradp = p0.copy(), gradp0.copy()  # solve() starts PCG from state.p and lags gradp

    def pressure():
        surface = sim.projection.free_surface(st, ctx.nb, ctx.fv, ctx.shepard, sim.dx)
        div = correction.fluid_divergence(ctx.nb.start, ctx.nb.nbr, ctx.nb.dx, ctx.gs, st.vol, st.kind, vstar, sim.max_condition)
        # Mirrors the pressure block of Simulation.step(): keep the two in step.
        v, info = sim.projection.solve(st, ctx.nb, ctx.fv, ctx.gw, ctx.shepard, div, vstar, dt, surface, sim.dx, sim.body_acceleration, sim.force_time())
        infos.append(info)
        return v

    pcg_s = []
    solve_pcg = sim.projection._pcg

    def timed_pcg(*args):
        t = time.perf_counter()
        out = solve_pcg(*args)
        pcg_s.append(time.perf_counter() - t)
        return out

    sim.projection._pcg = timed_pcg  # instance attribute: only this benchmark's Projection
    try:
        _pedantic(benchmark, case, pressure, setup)
    finally:
        del sim.projection._pcg
    ex = benchmark.extra_info
    ex["pcg_iterations"] = infos[-1].iterations
    ex["pcg_unknowns"] = int(np.count_nonzero(st.kind == particles.FLUID)) - infos[-1].surface
    ex["pcg_mean_s"] = round(float(np.mean(pcg_s)), 4)
    ex["pcg_ms_per_iteration"] = round(float(np.mean(pcg_s)) / max(infos[-1].iterations, 1) * 1e3, 3)
    ex["surface_particles"] = infos[-1].surface
    assert infos[-1].iterations > 0
    # The same work as the pressure part of test_step (else this no longer mirrors step()).
    assert (infos[-1].iterations, infos[-1].surface) == (case.reference.pcg_iterations, case.reference.surface)


def test_output(benchmark, case, tmp_path):
    """One frame written to a VTKHDF series, as solver.run.runner writes it (the fluid and the moving walls; the still walls
    go once to a file of their own): the series' first frame.

    (An append rewrites the file so far, solver/run/io.py, so a run's later frames cost more: this is the least.)
    """
    from solver.run.runner import _frame

    case.restore()
    points, data = _frame(case.sim)
    files = iter(range(10**6))
    series = []

    def fresh():
        series[:] = [io.VTKHDFSeries(tmp_path / f"frames{next(files)}.vtkhdf")]

    _pedantic(benchmark, case, lambda: series[0].append(0.0, points, data), fresh)
    benchmark.extra_info["frame_MiB"] = round((points.nbytes + sum(a.nbytes for a in data.values())) / 2**20, 2)
    assert series[0].times() == [0.0]
