"""# Poiseuille start-up between two plates

**What it checks.** The explicit Newtonian viscous term (Morris, Fox & Zhu
1997 Laplacian, `solver/effects/viscosity.py`) with no-slip dummy-particle walls, the
body force of the `gravity` effect, and a pressure projection that must leave a
unidirectional shear flow alone (periodic in x and y, no free surface: the
pressure solve is a pure Neumann problem).

**Problem.** Fluid of kinematic viscosity nu at rest between two fixed plates
z = 0 and z = L is driven from t = 0 by a uniform body force f per unit mass
along x. The flow stays unidirectional, u = u(z, t) e_x, with

    du/dt = f + nu d2u/dz2,   u(0, t) = u(L, t) = 0,   u(z, 0) = 0.

**Reference** (Morris, Fox & Zhu 1997, J. Comput. Phys. 136, eq. (22), written
here with z measured from the lower plate so that u starts at 0 and tends to
the steady parabola):

    u(z, t) = f/(2 nu) z (L - z)
              - sum_{n>=0} 4 f L^2 / (nu pi^3 (2n+1)^3) sin((2n+1) pi z / L) exp(-(2n+1)^2 pi^2 nu t / L^2)

(200 terms; the steady centreline speed is u_max = f L^2 / (8 nu)).

**Setup.** L = 1 m, rho = 1 kg/m^3, nu = 1 m^2/s, f = 8 m/s^2 (u_max = 1 m/s).
N particles across the gap (r0 = L/N), a periodic box of 8 r0 x 8 r0, two
`solid` no-slip plates of four dummy layers. The time step is the viscous one,
dt = 0.1 r0^2 / nu; `step(dt_cap)` lands exactly on the sampling times
t nu / L^2 = 0.05, 0.1, 0.2 and 1 (steady). Full level: N = 10, 15, 20; quick
level (the pytest test): N = 6, 10.

**Comparison.** Per fluid particle, the computed u_x against the exact
u(z_particle, t): the L2 relative error
E = sqrt(sum (u - u_exact)^2 / sum u_exact^2) and the maximum error over u_max,
at each sampling time; E_N is the worst E over the sampling times. The observed
order p is the least-squares slope of log E_N against log N.

**Tolerances** (issue 3, full level, not relaxed): E_20 <= 1 %; p >= 1.5.
Quick level: E_10 <= 0.029 (the N = 10 run is the same run at both levels; the
bound is its measured error, 0.0215, plus a third, so a regression of the wall
or viscous term trips it), the error falls from N = 6 (measured 0.0564) to
N = 10 with an order of at least 1.5 (measured 1.89), and the cross-stream
velocities stay below 1e-3 u_max. (Until the no-slip ghosts stopped capping
their extrapolation factor at 1.5, the walls slipped by 0.2 r0 and E_10 was
0.112, first order.)

**Diagnostic.** At the steady time the computed profile is the exact parabola
shifted by a near-constant offset c (the curvature is right). An offset of a
parabola is a slip: walls seen at a distance delta outside the plates, with
c = f/(2 nu) delta (L + delta). delta / r0 is reported; delta of order r0 makes
the error first order in r0.
"""
import math

import numpy as np

from verification import channel
from cases.framework import Result

L, NU, F = 1.0, 1.0, 8.0
U_MAX = F * L**2 / (8 * NU)
TIMES = [0.05, 0.1, 0.2, 1.0]  # t nu / L^2
LEVEL_N = {"quick": [6, 10], "full": [10, 15, 20]}


def exact(z, t, terms=200):
    u = F / (2 * NU) * z * (L - z)
    for n in range(terms):
        k = 2 * n + 1
        u -= 4 * F * L**2 / (NU * math.pi**3 * k**3) * np.sin(k * math.pi * z / L) * math.exp(-(k * math.pi) ** 2 * NU * t / L**2)
    return u


def simulate(n):
    sim = channel.build(n, NU, accel=(F, 0.0, 0.0), length=L)
    samples, wall = channel.sample(sim, [t * L**2 / NU for t in TIMES])
    for s in samples:
        ue = exact(s["z"], s["t"])
        s["l2"], s["max"] = channel.errors(s["u"], ue, U_MAX)
        s["offset"] = float(np.mean(s["u"] - ue))
    return samples, wall


def run(level):
    ns = LEVEL_N[level]
    res = Result("poiseuille", level)
    runs = {n: simulate(n) for n in ns}
    worst, cross, p = channel.convergence(runs, ns, U_MAX)

    # numbers table
    lines = channel.error_table(ns, runs, TIMES, NU, L)
    lines += ["", "| N | run wall time (s) | steady offset c / u_max | slip delta / r0 |", "|---|---|---|---|"]
    for n in ns:
        c = runs[n][0][-1]["offset"]
        delta = -L / 2 + math.sqrt(L**2 / 4 + 2 * NU * c / F) if c > -F * L**2 / (8 * NU) else float("nan")
        lines.append(f"| {n} | {runs[n][1]:.1f} | {c / U_MAX:.4g} | {delta * n / L:.3g} |")
    res.markdown("\n".join(lines))

    # verdict
    channel.verdict(res, level, worst, p)
    if level == "quick":
        res.check("L2 relative error, N = 10 (worst over times)", worst[10], 0.029)
        res.check("observed order of the L2 error, N = 6-10", p, 1.5, op=">=")
        res.check("L2 relative error, N = 6 (worst over times)", worst[6])
    res.check("max cross-stream speed / u_max", cross, 1e-3)

    channel.figures(res, "poiseuille", "Poiseuille start-up", ns, runs, worst, p, exact, TIMES, L)
    return res
