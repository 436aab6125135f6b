"""# Wall friction: a traction law that does not change with resolution

**What it checks.** The `friction` wall condition of `solver/friction.py`: a
traction on the fluid proportional to its slip against the wall,

    t = -c (v - v_w)_t,        c = wall.friction_coefficient (Pa s/m),

spread over the particles next to the wall by the one-sided kernel surface
delta. It is a Navier slip condition, mu du/dn = c u_slip at the wall, with
the slip length b = mu / c. The paper (section 6) instead gives a dynamic
coefficient per particle, c_f = 0.55 N s/m, a force -c_f (v - v_w) on each
particle in contact with a wall. Per unit wall area that is c_f times the
contact particles per m^2, about c_f / r0^2: a per-particle law changes its
traction with the spacing, and a run at half the spacing has four times the
friction. The traction law maps the paper's value once, at the paper's
spacing r0 = (5.498e-3 m^3 / 23,581)^(1/3) = 6.155 mm:

    c = c_f / r0^2 = 0.55 / 6.155e-3^2 = 14,519 Pa s/m   (walls.friction_coefficient's default).

**Part 1: a sliding plug.** A layer of depth H = 50 mm (rho = 1000 kg/m^3),
periodic along a friction plate, no gravity, sliding at u0 = 0.1 m/s, with a
viscosity (1e4 Pa s) whose slip length mu / c = 10 m is far beyond H, so that
it moves as a rigid plug. The traction decelerates it as rho H du/dt = -c u:

    u(t) = u0 exp(-c t / (rho H)).

Run to two e-folds (t = 2 rho H / c, c = 1000 Pa s/m) at r0 = H/5, H/10,
H/20 (quick: H/5, H/10) with two laws: the traction law at fixed c, and the
paper's per-particle law, which here is c = c_f / r0^2 with c_f chosen so
that both agree at r0 = H/10. The decay rate is the least-squares slope of
log u over the run, read as c_eff = -rho H d(log u)/dt.

**Part 2: Navier-slip Couette flow.** Fluid between a friction plate at z = 0
and a no-slip plate at z = L moving at U, steady:

    u(z) = U (z + b) / (L + b),      b = mu / c,

here L = 1 m, rho = 1 kg/m^3, mu = 1 Pa s, c = 1 Pa s/m (b = L, a slip
velocity U/2), U = 1 m/s, implicit viscosity, run to t = 3 L^2 / nu (the
slowest transient, tan(lambda L) = -b lambda, lambda L = 2.03, has decayed to
4e-6). N = 10, 20, 40 particles across (quick: 10, 20); the slip velocity is
the intercept of the least-squares line through the particle velocities.

**Observed.** The traction law's plug decays at 0.979-0.980 c at all three
spacings: the deficit does not shrink with r0 (0.65 % of it is the kernel's
wetted-area sum under a lattice layer, solver/tests/test_friction.py; the rest
is the shear the friction leaves within the kernel support next to the
plate). The per-particle law's rate grows as 1/r0^2, by 14.9 from H/5 to H/20
against 16 for an exactly rigid plug. The Navier-slip profile converges at
order 1.4, the slip velocity to 0.17 % of U at N = 40.

**Tolerances** (set before the runs). Part 1: the traction law's c_eff within
3 % of c at every resolution (the friction acts over the kernel support next
to the wall, so the plug is not exactly rigid there). Part 2: the L2 relative
error of the profile at most 2 % at the finest N, and decreasing with N at an
observed order of at least 1. The per-particle law is reported, not checked:
it is expected to change by the square of the spacing ratio.
"""
import math

import numpy as np

from solver import abrams, scene
from solver.particles import FLUID
from solver.simulation import Simulation
from verification import channel
from verification.framework import Result

# Part 1: the sliding plug
RHO, DEPTH, C, U0, ETA = 1000.0, 0.05, 1000.0, 0.1, 1e4
LEVEL_PLUG = {"quick": [5, 10], "full": [5, 10, 20]}  # layers across the depth
CF = C * (DEPTH / 10) ** 2  # the per-particle coefficient that equals C at r0 = H/10, N s/m

# Part 2: Navier-slip Couette flow
L, NU, U, C_SLIP = 1.0, 1.0, 1.0, 1.0
B = NU / C_SLIP  # slip length (rho = 1), m
T_END = 3.0  # in L^2 / nu
LEVEL_N = {"quick": [10, 20], "full": [10, 20, 40]}

PAPER_CF = 0.55  # N s/m per particle (paper section 6), mapped once at the paper's spacing abrams.PAPER_SPACING


def plug(layers, coefficient):
    """The plug's mean velocity against time (s, m/s) on a plate of friction ``coefficient``."""
    r0 = DEPTH / layers
    raw = {
        "effects": ["viscosity", "friction"],
        "domain": {"lo": [0.0, 0.0, -4 * r0], "hi": [8 * r0, 8 * r0, 2 * DEPTH], "periodic": [True, True, False]},
        "resolution": {"spacing": r0},
        "material": {"density": RHO, "plastic_viscosity": ETA},
        "run": {"end_time": 1.0},
        "viscosity": {"solver": "implicit"},
        "fluid": [{"shape": "box", "lo": [-1.0, -1.0, 0.0], "hi": [1.0, 1.0, DEPTH]}],
        "wall": [{"shape": "box", "lo": [-1.0, -1.0, -1.0], "hi": [1.0, 1.0, 0.0], "mode": "solid",
                  "condition": "friction", "friction_coefficient": coefficient}],
    }
    sim = Simulation(scene.resolve(raw))
    fl = sim.state.kind == FLUID
    sim.state.v[fl, 0] = U0
    t_end = 2 * RHO * DEPTH / C
    t, u = [0.0], [U0]
    while sim.t < t_end * (1 - 1e-12):
        sim.step(dt_cap=min(t_end - sim.t, t_end / 50))
        t.append(sim.t)
        u.append(float(sim.state.v[sim.state.kind == FLUID, 0].mean()))
    return np.array(t), np.array(u)


def decay_coefficient(t, u):
    """c_eff = -rho H d(log u)/dt, the least-squares slope over the run (Pa s/m)."""
    return float(-RHO * DEPTH * np.polyfit(t, np.log(u), 1)[0])


def exact_slip(z):
    return U * (z + B) / (L + B)


def couette(n):
    sim = channel.build(n, NU, length=L, viscosity={"solver": "implicit"},
                        lower={"condition": "friction", "friction_coefficient": C_SLIP})
    st = sim.state
    st.v[(st.kind != FLUID) & (st.x[:, 2] > L)] = (U, 0.0, 0.0)
    samples, wall = channel.sample(sim, [T_END * L**2 / NU])
    s = samples[-1]
    s["l2"], s["max"] = channel.errors(s["u"], exact_slip(s["z"]), U)
    s["slip"] = float(np.polyfit(s["z"], s["u"], 1)[1])
    return s, wall


def run(level):
    res = Result("wall_friction", level)
    layers = LEVEL_PLUG[level]

    # Part 1: the plug, both laws
    curves, rates = {}, {}
    for n in layers:
        r0 = DEPTH / n
        for law, c in (("traction", C), ("per particle", CF / r0**2)):
            t, u = plug(n, c)
            curves[law, n] = (t, u)
            rates[law, n] = decay_coefficient(t, u)
    lines = ["## Part 1: the sliding plug", "",
             "| layers across H | r0 (mm) | law | c set (Pa s/m) | c_eff measured (Pa s/m) | c_eff / c |", "|---|---|---|---|---|---|"]
    for n in layers:
        r0 = DEPTH / n
        for law, c in (("traction", C), ("per particle", CF / r0**2)):
            lines.append(f"| {n} | {1e3 * r0:g} | {law} | {c:.4g} | {rates[law, n]:.4g} | {rates[law, n] / C:.4g} |")
    lines += ["", "c_eff / c is against the traction law's c = 1000 Pa s/m in both rows: the traction law keeps it,",
              "the per-particle law scales it by (H/10 / r0)^2."]
    for n in layers:
        res.check(f"plug decay, traction law, r0 = H/{n}: abs(c_eff / c - 1)", abs(rates["traction", n] / C - 1), 0.03)
    span = rates["per particle", layers[-1]] / rates["per particle", layers[0]]
    res.check(f"plug decay, per-particle law: c_eff(H/{layers[-1]}) / c_eff(H/{layers[0]})", span)

    # Part 2: Navier-slip Couette
    ns = LEVEL_N[level]
    runs = {n: couette(n) for n in ns}
    errs = [runs[n][0]["l2"] for n in ns]
    p = channel.order(ns, errs)
    lines += ["", "## Part 2: Navier-slip Couette flow", "",
              f"Exact slip velocity U b / (L + b) = {U * B / (L + B):.4g} m/s.", "",
              "| N | steps | wall time (s) | L2 relative | max error / U | slip velocity (m/s) | slip error / U |", "|---|---|---|---|---|---|---|"]
    for n in ns:
        s, wall = runs[n]
        lines.append(f"| {n} | {s['steps']} | {wall:.1f} | {s['l2']:.4g} | {s['max']:.4g} | {s['slip']:.4g} | {(s['slip'] - U * B / (L + B)) / U:.3g} |")
    res.check(f"Navier-slip Couette, L2 relative error, N = {ns[-1]}", errs[-1], 0.02)
    res.check(f"Navier-slip Couette, observed order, N = {ns[0]}-{ns[-1]}", p, 1.0, op=">=")
    for n in ns[:-1]:
        res.check(f"Navier-slip Couette, L2 relative error, N = {n}", runs[n][0]["l2"])

    # the paper's value in the slump
    c_paper, r0_paper = abrams.PAPER_FRICTION, abrams.PAPER_SPACING
    cone_area = math.pi * (0.1 + 0.05) * math.hypot(0.3, 0.05)
    weight = 5.498e-3 * 2454.0 * 9.81
    lines += ["", "## The paper's coefficient in the slump test", "",
              "| quantity | value |", "|---|---|",
              f"| the paper's spacing r0 | {1e3 * r0_paper:.4g} mm |",
              f"| c = c_f / r0^2 | {c_paper:.5g} Pa s/m |",
              f"| the per-particle law at the 5,000-particle spacing ({1e3 * (5.498e-3 / 5000) ** (1 / 3):.3g} mm) | {PAPER_CF / (5.498e-3 / 5000) ** (2 / 3):.4g} Pa s/m |",
              f"| slip length of yielded Mix 1, eta / c (eta = 9.77 Pa s) | {1e3 * 9.77 / c_paper:.3g} mm = {9.77 / c_paper / r0_paper:.2g} r0 |",
              f"| traction of the cone lifted at 0.15 m/s past concrete at rest, c v | {c_paper * 0.15:.4g} Pa |",
              f"| the same over the cone's inner surface ({cone_area:.4g} m^2) | {c_paper * 0.15 * cone_area:.4g} N |",
              f"| the weight of the concrete in the cone (Mix 1, 2454 kg/m^3) | {weight:.4g} N |",
              "",
              "Read as a traction, the paper's coefficient makes the friction walls nearly no-slip for flowing",
              "concrete (a slip length of a tenth of a spacing), and the cone, lifted past concrete at rest,",
              "could pull more than twice the concrete's weight upwards. The validation pages compare the wall",
              "conditions in the slump itself."]
    res.markdown("\n".join(lines))
    _figures(res, layers, curves, rates, ns, runs)
    return res


def _figures(res, layers, curves, rates, ns, runs):
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(1, 2, figsize=(10, 4))
    tt = np.linspace(0.0, 2 * RHO * DEPTH / C, 100)
    ax[0].semilogy(tt, np.exp(-C * tt / (RHO * DEPTH)), "k-", lw=1, label="exact, c = 1000 Pa s/m")
    for i, n in enumerate(layers):
        t, u = curves["traction", n]
        ax[0].semilogy(t, u / U0, "o", color=f"C{i}", ms=3, label=f"traction, r0 = H/{n}")
        t, u = curves["per particle", n]
        ax[0].semilogy(t, u / U0, "--", color=f"C{i}", lw=1, label=f"per particle, r0 = H/{n}")
    ax[0].set_xlabel("t (s)")
    ax[0].set_ylabel("u / u0")
    ax[0].set_title("sliding plug")
    ax[0].legend(fontsize=7)
    zz = np.linspace(0, L, 50)
    ax[1].plot(exact_slip(zz), zz, "k-", lw=1, label="exact, b = L")
    for i, n in enumerate(ns):
        s = runs[n][0]
        zc, uc = channel.bin_profile(s["z"], s["u"], L, n)
        ax[1].plot(uc, zc, "o", color=f"C{i}", ms=3, label=f"N = {n}")
    ax[1].set_xlabel("u_x (m/s)")
    ax[1].set_ylabel("z (m)")
    ax[1].set_title("Navier-slip Couette, steady")
    ax[1].legend(fontsize=7)
    res.figure("wall_friction.png", fig)
