"""The peer case: a 3D Newtonian dam break, the same in scc-sph and in PySPH.

Setup (Martin & Moyce 1952, their n^2 = 2 column): a column of water ``a``
wide, ``2 a`` high and ``a`` deep stands at the closed end of a tank ``5 a``
long, ``a`` deep and ``2 a`` high, open at the top, walls all round; at t = 0
it collapses under gravity. ``a`` is their 2.25 inch column, so the Reynolds
number is theirs (surface tension, which neither code models, is small at this
size). The column is ``cells`` spacings wide: ``cells`` = 20 gives
20 x 40 x 20 = 16,000 fluid particles, the same lattice in both codes.

Reference: the surge front, Z = x_front / a against T = t sqrt(2 g / a),
measured by Martin & Moyce (1952, Phil. Trans. R. Soc. A 244, 312-324,
Fig. 3, n^2 = 2, a = 2.25 in), as digitised in PySPH's examples
(db_exp_data.py). The front here is the largest x of the fluid particles.

Comparison: ``front_error`` is the root mean square of Z_code(T_i) - Z_i over
the measured points up to the end of the run (in units of a).

This module holds the case and the scc-sph side; ``pysph_dambreak`` holds
PySPH's, imported only where PySPH is installed (``make bench-peer``).
"""
import time

import numpy as np

from solver import scene
from solver.core.particles import FLUID
from solver.step.simulation import Simulation

A = 0.05715  # column width a, m (2.25 in)
PROGRESS_EVERY = 10.0  # s of wall time between run_scc's progress lines
DENSITY = 1000.0  # water, kg/m^3
VISCOSITY = 1.0e-3  # water, Pa s
GRAVITY = 9.81  # m/s^2
TANK = 5.0  # tank length over a
T_END = 3.4  # end of the run in T = t sqrt(2 g / a): the front near Z = 4.1, short of the far wall at 5
SAMPLE = 0.05  # front samples every this much T

# Martin & Moyce (1952), Fig. 3, n^2 = 2, a = 2.25 in: T, Z (the points up to Z = 5)
MARTIN_MOYCE = np.array([
    [0.832, 1.217], [1.219, 1.474], [1.997, 2.292], [2.547, 2.995],
    [3.345, 4.134], [4.034, 4.944],
])


def time_scale():
    """Seconds per unit of T: t = T sqrt(a / (2 g)) (s)."""
    return float(np.sqrt(A / (2.0 * GRAVITY)))


def spacing(cells):
    """Particle spacing r0 (m) for ``cells`` particles across the column."""
    return A / cells


def fluid_box():
    """The column, (lo, hi) in m."""
    return (0.0, 0.0, 0.0), (A, A, 2.0 * A)


def tank_box():
    """The inside of the tank, (lo, hi) in m."""
    return (0.0, 0.0, 0.0), (TANK * A, A, 2.0 * A)


def scc_scene(cells, t_end=T_END):
    """The scc-sph scene: water in a no-slip tank of dummy layers, gravity, implicit viscosity and shifting."""
    dx = spacing(cells)
    (flo, fhi), (tlo, thi) = fluid_box(), tank_box()
    margin = 8 * dx  # the four dummy layers and room outside them
    return scene.resolve({
        "effects": ["gravity", "viscosity", "shifting"],
        "scene": {"name": "dam break (Martin & Moyce 1952, n^2 = 2)", "description": "peer benchmark: the same case in PySPH"},
        "domain": {"lo": [-margin] * 3, "hi": [thi[0] + margin, thi[1] + margin, thi[2] + margin]},
        "resolution": {"spacing": dx},
        "material": {"density": DENSITY, "plastic_viscosity": VISCOSITY},
        "run": {"end_time": t_end * time_scale()},
        "fluid": [{"shape": "box", "lo": list(flo), "hi": list(fhi)}],
        "wall": [{"shape": "box", "lo": list(tlo), "hi": list(thi), "mode": "container", "open": ["top"], "condition": "no-slip"}],
    })


def run_scc(cells, t_end=T_END, max_steps=None, progress=False):
    """Run the case in scc-sph; returns the record (front series, wall time of the steps, counts).

    The wall time is that of the time steps only (the set-up and Numba's compilation are not in it).
    ``progress``: a line on stdout every PROGRESS_EVERY seconds of wall time (simulated T, step, dt, PCG, front, ETA).
    """
    sim = Simulation(scc_scene(cells, t_end))
    tau, end = time_scale(), t_end * time_scale()
    times, fronts = [0.0], [_front(sim.state)]
    steps = pcg = 0
    start = last = time.perf_counter()
    while sim.t < end * (1 - 1e-12) and (max_steps is None or steps < max_steps):
        next_sample = SAMPLE * tau * (np.floor(sim.t / (SAMPLE * tau) * (1 + 1e-9)) + 1)
        info = sim.step(dt_cap=min(next_sample, end) - sim.t)
        steps += 1
        pcg += info.pcg_iterations
        times.append(sim.t / tau)
        fronts.append(_front(sim.state))
        now = time.perf_counter()
        if progress and now - last >= PROGRESS_EVERY:
            last, wall = now, now - start
            eta = wall * (end - sim.t) / sim.t
            print(f"scc-sph dam break, {cells} across: T = {sim.t / tau:.3f}/{t_end:g}  step {steps}  dt = {info.dt:.2e} s  "
                  f"PCG {info.pcg_iterations} it  front Z = {fronts[-1]:.3f}  wall {wall:.0f} s  ETA {eta:.0f} s", flush=True)
    wall = time.perf_counter() - start
    fluid = int(np.count_nonzero(sim.state.kind == FLUID))
    return record("scc-sph", cells, times, fronts, wall, steps, fluid, len(sim.state) - fluid,
                  {"pcg_iterations_mean": pcg / max(steps, 1)})


def _front(state):
    """Z: the largest x of the fluid particles over a."""
    return float(state.x[state.kind == FLUID, 0].max()) / A


def record(code, cells, times, fronts, wall, steps, fluid, wall_particles, extra=None):
    """A run's record: the front sampled every SAMPLE of T, its error against Martin & Moyce, the cost."""
    times, fronts = np.asarray(times), np.asarray(fronts)
    grid = np.arange(0.0, times[-1] + 1e-9, SAMPLE)
    return {
        "code": code, "cells": cells, "spacing_m": spacing(cells),
        "fluid_particles": fluid, "wall_particles": wall_particles,
        "simulated_T": float(times[-1]), "simulated_s": float(times[-1] * time_scale()),
        "steps": steps, "wall_time_s": wall, "wall_per_step_s": wall / max(steps, 1),
        "front": {"T": grid.tolist(), "Z": np.interp(grid, times, fronts).tolist()},
        "front_error": front_error(times, fronts),
        **(extra or {}),
    }


def front_error(times, fronts):
    """RMS of Z(T_i) - Z_i over Martin & Moyce's points with T_i inside the run (units of a); None if none."""
    times, fronts = np.asarray(times), np.asarray(fronts)
    inside = MARTIN_MOYCE[MARTIN_MOYCE[:, 0] <= times[-1]]
    if len(inside) == 0:
        return None
    return float(np.sqrt(np.mean((np.interp(inside[:, 0], times, fronts) - inside[:, 1]) ** 2)))
