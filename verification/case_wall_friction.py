"""# Wall friction: a slip law that does not change with resolution

**What it checks.** The `friction` wall condition of
`solver/effects/friction.py`, a Navier slip law whose traction does not
change with the spacing, in two flows with exact solutions: a plug sliding on
a friction plate (Part 1) and a Couette flow over a friction plate (Part 2).
The paper's per-particle law runs next to it in Part 1.

**Problem.** The wall condition is a traction on the fluid proportional to its
slip against the wall,

    t = -c (v - v_w)_t,        c = wall.friction_coefficient (Pa s/m),

a Navier slip condition, mu du/dn = c u_slip at the wall, with the slip
length b = mu / c. Discretised, the traction (spread over the particles next
to the wall by the one-sided kernel surface delta) acts in series with the
no-slip ghost of the viscous term: where b is far above a spacing it is the
traction, where b is below a spacing it is the no-slip wall, which a slip law
never exceeds.

The paper (section 6) instead gives a dynamic coefficient per particle,
c_f = 0.55 N s/m, a force -c_f (v - v_w) on each particle in contact with a
wall. Per unit wall area that is c_f times the contact particles per m^2,
about c_f / r0^2: a per-particle law changes its traction with the spacing,
and a run at half the spacing has four times the friction. The traction law
maps the paper's value once, at the paper's spacing
r0 = (5.498e-3 m^3 / 23,581)^(1/3) = 6.155 mm:

    c = c_f / r0^2 = 0.55 / 6.155e-3^2 = 14,519 Pa s/m   (walls.friction_coefficient's default).

The two flows:

- Part 1, a sliding plug. A layer of depth H, periodic along a friction
  plate, held on it by gravity, sliding at u0, with a viscosity whose slip
  length mu / c is far beyond H, so that it moves as a rigid plug. The
  traction decelerates it as rho H du/dt = -c u. (Without gravity nothing
  presses the layer on the plate: the density relaxation's round-off push
  lifts it off, the pressure's unilateral contact lets it go, and a wall out
  of contact has no friction, solver/step/projection.py.)
- Part 2, Navier-slip Couette flow. Fluid between a friction plate at z = 0
  and a no-slip plate at z = L moving at U, steady.

**Reference.** The exact solutions:

    Part 1:   u(t) = u0 exp(-c t / (rho H)),
    Part 2:   u(z) = U (z + b) / (L + b),      b = mu / c.

**Setup.**

- Part 1: H = 50 mm, rho = 1000 kg/m^3, u0 = 0.1 m/s, a viscosity of
  1e4 Pa s (slip length mu / c = 10 m), c = 1000 Pa s/m. Run to two e-folds
  (t = 2 rho H / c) at r0 = H/5, H/10, H/20 (quick: H/5, H/10) with two laws:
  the traction law at fixed c, and the paper's per-particle law, which here is
  c = c_f / r0^2 with c_f chosen so that both agree at r0 = H/10.
- Part 2: L = 1 m, rho = 1 kg/m^3, mu = 1 Pa s, U = 1 m/s, implicit
  viscosity, run to t = 3 L^2 / nu (the slowest transient, tan(lambda L) =
  -b lambda, lambda L = 2.03 for b = L, has decayed to 4e-6). Three lower
  walls:
  - a soft one, c = 1 Pa s/m (b = L, a slip velocity U/2), at N = 10, 20, 40
    particles across (quick: 10, 20);
  - a stiff one, c = 1000 Pa s/m (b = L/1000, a tenth to a fortieth of a
    spacing: the regime of the paper's coefficient for flowing concrete,
    below), at N = 10, 20, 40 (quick: 10);
  - next to it the same channel with a no-slip lower plate, whose error is the
    channel's own floor.

**Comparison.** Part 1: the decay rate is the least-squares slope of log u
over the run, read as c_eff = -rho H d(log u)/dt. Part 2: the L2 relative
error of the profile against the exact one, and against the no-slip
channel's error at the same N. The slip velocity is the intercept of the
least-squares line through the particle velocities.

**Tolerances** (the 3 % and 2 % bounds set before the first runs, the floor
criterion when the stiff wall was added):

- Part 1: the traction law's c_eff within 3 % of c at every resolution (the
  friction acts over the kernel support next to the wall, so the plug is not
  exactly rigid there).
- Part 2: the L2 relative error of the profile at most 2 % at the finest N
  for b = L and at every N for b = L/1000; and at most twice the no-slip
  channel's error at each N where both ran: the slip law may not add an error
  of its own larger than the channel's. (An observed order of at least 1 was
  the criterion while the law's error was 1 %; at the floor it is reported,
  not checked.)
- The per-particle law is reported, not checked: it is expected to change by
  the square of the spacing ratio.

**Observed.**

- The plug decays at 0.986 c at every spacing. The deficit does not shrink
  with r0: it is the shear the friction leaves within the kernel support next
  to the plate.
- The per-particle law's rate grows as 1/r0^2, by 14.9 from H/5 to H/20
  against 16 for an exactly rigid plug.
- Both Couette flows sit at the no-slip floor (L2 errors of 5e-4 to 8e-4 at
  every N), where an order of convergence is not defined.
- The traction alone, spread over the kernel support without the series
  no-slip limit (the earlier form of this law), had an L2 error of 1.0 %
  (b = L, N = 10) converging at order 1.4. On the stiff wall it had 14 % at
  N = 10 and 6.5 % at N = 20, a dead layer 1.2 spacings deep held at the
  wall's velocity (a slip velocity of -0.12 U): it pulled harder than no-slip.
"""
import math

import numpy as np

from solver.scene.templates import abrams
from solver import scene
from solver.core.particles import FLUID
from solver.step.simulation import Simulation
from verification import channel
from cases.framework import Result

# Part 1: the sliding plug
RHO, DEPTH, C, U0, ETA = 1000.0, 0.05, 1000.0, 0.1, 1e4
LEVEL_PLUG = {"quick": [5, 10], "full": [5, 10, 20]}  # layers across the depth
CF = C * (DEPTH / 10) ** 2  # the per-particle coefficient that equals C at r0 = H/10, N s/m

# Part 2: Navier-slip Couette flow
L, NU, U = 1.0, 1.0, 1.0
C_SLIP = {"b = L": 1.0, "b = L/1000": 1000.0}  # friction coefficients (Pa s/m), slip lengths b = nu / c (rho = 1)
T_END = 3.0  # in L^2 / nu
LEVEL_N = {"quick": [10, 20], "full": [10, 20, 40]}
LEVEL_N_STIFF = {"quick": [10], "full": [10, 20, 40]}  # the stiff wall and the no-slip floor

PAPER_CF = 0.55  # N s/m per particle (paper section 6), mapped once at the paper's spacing abrams.PAPER_SPACING


def plug(layers, coefficient):
    """The plug's mean velocity against time (s, m/s) on a plate of friction ``coefficient``."""
    r0 = DEPTH / layers
    raw = {
        "effects": ["gravity", "viscosity", "friction"],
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


def exact_slip(z, b):
    """Steady Couette profile over a wall of slip length b (m/s); b = 0 is no-slip."""
    return U * (z + b) / (L + b)


def couette(n, c):
    """Steady Couette flow over a friction plate of coefficient c (Pa s/m), or a no-slip plate for c = None."""
    lower = {"condition": "no-slip"} if c is None else {"condition": "friction", "friction_coefficient": c}
    sim = channel.build(n, NU, length=L, viscosity={"solver": "implicit"}, lower=lower)
    st = sim.state
    st.v[(st.kind != FLUID) & (st.x[:, 2] > L)] = (U, 0.0, 0.0)
    samples, wall = channel.sample(sim, [T_END * L**2 / NU])
    s = samples[-1]
    s["b"] = 0.0 if c is None else NU / c
    s["l2"], s["max"] = channel.errors(s["u"], exact_slip(s["z"], s["b"]), U)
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

    # Part 2: Navier-slip Couette, a soft wall (b = L), a stiff one (b = L/1000) and the no-slip floor
    ns, ns_stiff = LEVEL_N[level], LEVEL_N_STIFF[level]
    walls = {"b = L": ns, "b = L/1000": ns_stiff, "no-slip": ns_stiff}
    runs = {(w, n): couette(n, C_SLIP.get(w)) for w, nn in walls.items() for n in nn}
    soft = [runs["b = L", n][0]["l2"] for n in ns]
    lines += ["", "## Part 2: Navier-slip Couette flow", "",
              f"Exact slip velocity U b / (L + b): {U / 2:.4g} m/s for b = L, {U * 1e-3 / (L + 1e-3):.4g} m/s for b = L/1000.", "",
              "| wall | N | steps | wall time (s) | L2 relative | max error / U | slip velocity (m/s) | slip error / U |",
              "|---|---|---|---|---|---|---|---|"]
    for (w, n), (s, wall) in runs.items():
        exact = U * s["b"] / (L + s["b"])
        lines.append(f"| {w} | {n} | {s['steps']} | {wall:.1f} | {s['l2']:.4g} | {s['max']:.4g} | {s['slip']:.4g} | {(s['slip'] - exact) / U:.3g} |")
    lines += ["", "The no-slip rows are the same channel with a no-slip lower plate: its error is the floor of the",
              "channel's discretisation, which the slip law should not raise."]
    res.check(f"Navier-slip Couette b = L, L2 relative error, N = {ns[-1]}", soft[-1], 0.02)
    for n in ns_stiff:
        res.check(f"Navier-slip Couette b = L/1000, L2 relative error, N = {n}", runs["b = L/1000", n][0]["l2"], 0.02)
        for w in ("b = L", "b = L/1000"):
            if (w, n) in runs:
                res.check(f"Navier-slip Couette {w}, L2 error over the no-slip floor's, N = {n}",
                          runs[w, n][0]["l2"] / runs["no-slip", n][0]["l2"], 2.0)
    res.check(f"Navier-slip Couette b = L, observed order, N = {ns[0]}-{ns[-1]}", channel.order(ns, soft))
    for n in ns[:-1]:
        res.check(f"Navier-slip Couette b = L, L2 relative error, N = {n}", runs["b = L", n][0]["l2"])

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
    _figures(res, layers, curves, rates, runs)
    return res


def _figures(res, layers, curves, rates, runs):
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
    for w, b, style in (("b = L", L, "k-"), ("b = L/1000", 1e-3 * L, "k--")):
        ax[1].plot(exact_slip(zz, b), zz, style, lw=1, label=f"exact, {w}")
    for i, ((w, n), (s, _)) in enumerate((key, val) for key, val in runs.items() if key[0] != "no-slip"):
        zc, uc = channel.bin_profile(s["z"], s["u"], L, n)
        ax[1].plot(uc, zc, "o", color=f"C{i}", ms=3, label=f"{w}, N = {n}")
    ax[1].set_xlabel("u_x (m/s)")
    ax[1].set_ylabel("z (m)")
    ax[1].set_title("Navier-slip Couette, steady")
    ax[1].legend(fontsize=7)
    res.figure("wall_friction.png", fig)
