"""# Couette start-up between two plates

**What it checks.** The explicit Newtonian viscous term with no-slip dummy
walls, one of them moving (the wall velocity enters the ghost extrapolation of
`solver/effects/viscosity.py` and the Neumann condition of the projection), in a
periodic shear flow without body force.

**Problem.** Fluid of kinematic viscosity nu at rest between plates z = 0 and
z = L; from t = 0 the upper plate moves at U along x:

    du/dt = nu d2u/dz2,   u(0, t) = 0,   u(L, t) = U,   u(z, 0) = 0.

**Reference** (Morris, Fox & Zhu 1997, eq. (23)):

    u(z, t) = U z / L + sum_{n>=1} 2 U (-1)^n / (n pi) sin(n pi z / L) exp(-n^2 pi^2 nu t / L^2)

(400 terms), tending to the linear profile U z / L.

**Setup.** L = 1 m, rho = 1 kg/m^3, nu = 1 m^2/s, U = 1 m/s; the dummy
particles of the upper plate get velocity (U, 0, 0) after the Simulation is
built (they move with it; x is periodic). Otherwise as the Poiseuille case:
N particles across, periodic 8 r0 x 8 r0, dt = 0.1 r0^2 / nu, sampling times
t nu / L^2 = 0.05, 0.1, 0.2, 1. Full level: N = 10, 15, 20; quick: N = 6, 10.

**Comparison.** As the Poiseuille case: per-particle L2 relative error E and
max error / U at each time, E_N the worst over the times, observed order p the
least-squares slope of log E_N against log N.

**Tolerances** (issue 3, full level, not relaxed): E_20 <= 1 %; p >= 1.5.
Quick level: E_10 <= 0.011 (the N = 10 run is the same at both levels;
its measured error 0.0083 plus a third), order from N = 6 (measured 0.0252)
to 10 at least 1.5 (measured 2.2),
cross-stream speeds below 5e-3 U (measured 1.2e-3 U: the upper plate's dummy
lattice slides over the fluid lattice, which puts a small pressure noise into
the flow; the Poiseuille case, with fixed plates, stays below 1e-3).

**Diagnostic.** At the steady time a slip at the walls shows as a linear
profile of slope U / (L + 2 delta): delta / r0 is reported from the fitted slope.
"""
import math

import numpy as np

from solver.core.particles import FLUID
from verification import channel
from cases.framework import Result

L, NU, U = 1.0, 1.0, 1.0
U_MAX = U
TIMES = [0.05, 0.1, 0.2, 1.0]  # t nu / L^2
LEVEL_N = {"quick": [6, 10], "full": [10, 15, 20]}


def exact(z, t, terms=400):
    u = U * z / L
    for n in range(1, terms + 1):
        u += 2 * U * (-1) ** n / (n * math.pi) * np.sin(n * math.pi * z / L) * math.exp(-(n * math.pi) ** 2 * NU * t / L**2)
    return u


def simulate(n):
    sim = channel.build(n, NU, length=L)
    st = sim.state
    top = (st.kind != FLUID) & (st.x[:, 2] > L)
    st.v[top] = (U, 0.0, 0.0)
    samples, wall = channel.sample(sim, [t * L**2 / NU for t in TIMES])
    for s in samples:
        ue = exact(s["z"], s["t"])
        s["l2"], s["max"] = channel.errors(s["u"], ue, U_MAX)
        s["slope"] = float(np.polyfit(s["z"], s["u"], 1)[0])
    return samples, wall


def run(level):
    ns = LEVEL_N[level]
    res = Result("couette", level)
    runs = {n: simulate(n) for n in ns}
    worst, cross, p = channel.convergence(runs, ns, U_MAX)

    # numbers table
    lines = channel.error_table(ns, runs, TIMES, NU, L)
    lines += ["", "| N | run wall time (s) | steady slope L / U | slip delta / r0 |", "|---|---|---|---|"]
    for n in ns:
        a = runs[n][0][-1]["slope"]
        delta = 0.5 * (U / a - L)
        lines.append(f"| {n} | {runs[n][1]:.1f} | {a * L / U:.4g} | {delta * n / L:.3g} |")
    res.markdown("\n".join(lines))

    # verdict
    channel.verdict(res, level, worst, p)
    if level == "quick":
        res.check("L2 relative error, N = 10 (worst over times)", worst[10], 0.011)
        res.check("observed order of the L2 error, N = 6-10", p, 1.5, op=">=")
        res.check("L2 relative error, N = 6 (worst over times)", worst[6])
    res.check("max cross-stream speed / U", cross, 5e-3)

    channel.figures(res, "couette", "Couette start-up", ns, runs, worst, p, exact, TIMES, L)
    return res
