"""# Yield stress holds: a Bingham layer below its yield stress stays put

**What it checks.** That a Papanastasiou-Bingham material (paper Eq. (5),
`solver/core/rheology.py`) whose stresses are below tau0 everywhere does not
flow. The path is the implicit viscous solve at the paper's m = 1e5 s, with a
free surface, a no-slip dummy-particle bed and the projection. The material
must creep no faster than the regularisation allows, at a time step that has
nothing to do with its effective viscosity (2e7 Pa s).

**Problem.** A layer of depth h on a bed inclined at an angle theta, periodic
along and across the slope (x, y), free surface on top: gravity g has the
components (g sin theta, 0, -g cos theta). The normal component is held by an
isotropic (hydrostatic) pressure and produces no deviatoric stress. The
along-slope component produces a shear stress that grows linearly with the
depth below the surface, s = h - z:

    tau_xz(z) = rho g sin(theta) (h - z),   largest at the bed: tau_b = rho g sin(theta) h.

We set tau_b = a tau0 with a < 1: the ideal Bingham material is rigid
everywhere and stays put.

**Reference** (the creep the regularisation implies). The regularised model
flows at any stress: tau = eta gamma + tau0 (1 - exp(-m gamma)). Its steady
creep has the shear rate gamma(z) solving that equation with tau = tau_xz(z).

- The profile: the exact regularised creep u(z) = integral_0^z gamma dz'
  (eta included, gamma by root finding) is the reference.
- The speed: without the plastic viscosity (eta >= 0 only slows it)
  gamma_c(tau) = -ln(1 - tau / tau0) / m, so that no point of the layer may
  be faster than

      U_c = integral_0^h gamma_c(tau_xz(z)) dz = (h / m) [1 + (1 - a) ln(1 - a) / a],

  1.53e-7 m/s for a = 1/2, h = 5 cm and m = 1e5 s (3.7e-7 m/s for a = 0.9).

The creep develops over the viscous time rho h^2 / (eta + m tau0), about
3e-7 s: the creep profile is steady from the first step.

**Setup.** rho = 2300 kg/m^3, eta = 10 Pa s, tau0 = 200 Pa (the paper's),
m = 1e5 s, h = 5 cm, g = 9.81 m/s^2, sin(theta) = a tau0 / (rho g h).
N particles across the layer in a periodic box of 8 r0 x 8 r0, four no-slip
dummy layers below z = 0, at rest at t = 0 with the hydrostatic pressure
gradient. A control with the same slope and tau0 = 50 Pa (a = 2: the lower
half of the layer yields) shows that the same set-up does flow when it should.

- Quick level: N = 10, a = 1/2, 0.2 s, and the control.
- Full level: N = 10 and 20, a = 1/2 and 0.9, 1 s, and the control.

**Comparison.** Per fluid particle at the end of the run:

- u_x against the exact regularised creep (L2 relative error);
- the largest u_x against U_c;
- the largest displacement over the run (pid-matched, periodic images
  removed) against r0.

The explicit viscous limit of Eq. (13), dt <= alpha_2 r0^2 rho / mu_max, is
reported next to the step the implicit solve took.

**Tolerances.**

- The creep profile within 5 % (N = 10) and 2 % (N = 20) of the exact
  regularised creep. The creep profile is a viscous shear flow resolved by N
  particles; the Newtonian channel cases show an L2 error of 2.2 % at N = 10
  and 0.6 % at N = 20 for the same discretisation.
- The largest creep speed below U_c times the same 1 + tolerance (the bound
  is exact up to the discretisation).
- No particle displaced by more than 1e-3 r0 over the run.
- The control faster than 1e3 U_c.

**What the runs show** (full level). The issue's criterion holds everywhere:
no particle creeps faster than U_c (largest creep speed 0.959-1.000 U_c), and
no particle moves by more than 1.5e-4 r0 in 1 s.

- The implicit solve holds the layer at dt = 4.5-6.4 ms (the force
  criterion), 6e7 to 8e8 times the explicit viscous limit of Eq. (13). That
  takes 140-250 PCG iterations per step for the three components and the 5-9
  Picard iterations of the viscosity together (30-35 with the viscosity
  lagged, one solve per step).
- At a = 1/2 the creep profile follows the exact regularised one within
  0.28 % (N = 10) and 0.06 % (N = 20).
- Close to yield, at a = 0.9, it misses our own tolerance at N = 10 narrowly
  (5.2 % against 5 %) and meets it at N = 20 (1.8 % against 2 %; order 1.5).
  There the creep rate at the bed, ln(10) / m, is 3.3 times that at a = 1/2
  and halves within the fifth of the depth next to the bed (ln 10 to ln 3.6),
  about one kernel support at N = 10. The bend of the profile there is
  resolved as coarsely as the Bingham channel's sheared layer, and the SPH
  creep comes out slightly slow (0.96 and 0.99 U_c), on the safe side of the
  bound.
- The vertical creep is a fifteenth to a thirtieth of U_c.
- The control flows at 5.2 cm/s after 0.5 s, 3.4e5 U_c.

**What this case found.** Until the implicit viscous solve moved after the
projection (`solver/effects/viscosity.py`, `correct_velocity`), the predictor
loaded it with gravity. The layer then hung on its viscous normal stresses,
the pressure came out 0 instead of hydrostatic, the sag counted as shear rate
and the creep accelerated without bound (its L2 error grew from 2 % at 0.2 s
to 10-19 % at 1 s).
"""
import numpy as np
from scipy.integrate import cumulative_trapezoid
from scipy.optimize import brentq

from solver import scene
from solver.core.particles import FLUID
from solver.step.simulation import Simulation
from cases.framework import Result

RHO, ETA, TAU0, M, H, G = 2300.0, 10.0, 200.0, 1e5, 0.05, 9.81
PERIOD = 8  # periodic box in spacings (>= 3 kernel supports)
ALPHA_VISCOUS = 0.1  # timestep.viscous default, alpha_2 of Eq. (13)
# (N, a = tau_b / tau0, end time in s)
LEVELS = {"quick": [(10, 0.5, 0.2)], "full": [(10, 0.5, 1.0), (20, 0.5, 1.0), (10, 0.9, 1.0), (20, 0.9, 1.0)]}
CONTROL = {"quick": (10, 0.2), "full": (10, 0.5)}  # (N, end time): tau0 = 50 Pa on the a = 1/2 slope
PROFILE_TOL = {10: 0.05, 20: 0.02}


def sin_theta(a):
    return a * TAU0 / (RHO * G * H)


def creep_bound(a):
    """U_c (m/s): the fastest creep of the regularised model with eta = 0, tau_b = a tau0."""
    return H / M * (1.0 + (1.0 - a) * np.log1p(-a) / a)


def exact_creep(z, a, tau0=TAU0):
    """Steady regularised profile u(z) (m/s) with eta, under tau_xz = rho g sin(theta) (h - z)."""
    g_slope = G * sin_theta(a)

    def rate(tau):
        if tau <= 0.0:
            return 0.0
        return brentq(lambda x: ETA * x - tau0 * np.expm1(-M * x) - tau, 0.0, tau / ETA, xtol=1e-30, rtol=1e-14)

    zz = np.linspace(0.0, H, 2001)
    gamma = np.array([rate(RHO * g_slope * (H - q)) for q in zz])
    return np.interp(z, zz, cumulative_trapezoid(gamma, zz, initial=0.0))


def build(n, a, tau0=TAU0):
    r0, big = H / n, 10.0
    s = sin_theta(a)
    raw = {
        "effects": ["gravity", "viscosity"],
        "domain": {"lo": [0.0, 0.0, -4 * r0], "hi": [PERIOD * r0, PERIOD * r0, 2 * H], "periodic": [True, True, False]},
        "resolution": {"spacing": r0},
        "material": {"density": RHO, "plastic_viscosity": ETA, "yield_stress": tau0, "papanastasiou_m": M},
        "run": {"end_time": 1.0},
        "gravity": {"acceleration": [G * s, 0.0, -G * np.sqrt(1.0 - s * s)]},
        "viscosity": {"model": "bingham", "solver": "implicit"},
        "fluid": [{"shape": "box", "lo": [-big, -big, 0.0], "hi": [big, big, H]}],
        # a bed much thicker than four layers, so every dummy particle refers to the wetted face
        "wall": [{"shape": "box", "lo": [-big, -big, -big], "hi": [big, big, 0.0], "mode": "solid", "condition": "no-slip"}],
    }
    return Simulation(scene.resolve(raw))


def _displacement(x0, sim):
    """Fluid displacements since the positions ``x0`` (pid -> x), periodic images removed (m)."""
    st = sim.state
    fl = st.kind == FLUID
    disp = st.x[fl] - np.array([x0[p] for p in st.pid[fl].tolist()])
    box = sim.hi - sim.lo
    for d in (0, 1):  # a creeping particle may cross the periodic box edge
        disp[:, d] -= box[d] * np.round(disp[:, d] / box[d])
    return disp


def simulate(n, a, t_end, tau0=TAU0):
    """Run the layer; its creep over the second half of the run, displacement and solver record."""
    sim = build(n, a, tau0)
    viscosity = next(e for e in sim.effects if e.name == "viscosity")

    def positions():
        st = sim.state
        fl = st.kind == FLUID
        return dict(zip(st.pid[fl].tolist(), st.x[fl].copy()))

    x_start = positions()
    iters, dts, mu_max = [], [], 0.0
    for target in (t_end / 2, t_end):
        if target == t_end:
            x_half, t_half = positions(), sim.t
        while sim.t < target * (1 - 1e-12):
            info = sim.step(dt_cap=target - sim.t)
            iters.append(info.effects["viscosity.viscous_iterations"])
            dts.append(info.dt)
            mu_max = max(mu_max, viscosity.mu_max)
    st = sim.state
    fl = st.kind == FLUID
    # the creep speed is a displacement over time: an instantaneous velocity
    # carries the projection's step-to-step noise (see the page)
    creep = _displacement(x_half, sim) / (sim.t - t_half)
    return {
        "n": n, "a": a, "t": sim.t, "steps": sim.steps, "z": st.x[fl, 2], "u": creep[:, 0],
        "w": float(np.abs(creep[:, 2]).max()), "v_inst": float(np.abs(st.v[fl]).max()),
        "disp": float(np.linalg.norm(_displacement(x_start, sim), axis=1).max()) / (H / n),
        "iters": np.array(iters), "dt": np.array(dts),
        "dt_explicit": ALPHA_VISCOUS * (H / n) ** 2 * RHO / mu_max,
    }


def run(level):
    res = Result("yield_holds", level)
    runs = [simulate(*spec) for spec in LEVELS[level]]
    n_c, t_c = CONTROL[level]
    control = simulate(n_c, 0.5, t_c, tau0=50.0)

    lines = ["## Creep below the yield stress", "",
             "| N | a = tau_b / tau0 | t (s) | steps | U_c (m/s) | max u_x / U_c | L2 error against exact creep | max u_z / U_c | "
             "max instantaneous speed / U_c | max displacement / r0 | dt (s) | explicit dt limit (s) | viscous PCG iterations (mean, max) |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for s in runs:
        uc = creep_bound(s["a"])
        ue = exact_creep(s["z"], s["a"])
        s["l2"] = float(np.sqrt(np.sum((s["u"] - ue) ** 2) / np.sum(ue**2)))
        s["ratio"] = float(s["u"].max() / uc)
        lines.append(f"| {s['n']} | {s['a']:g} | {s['t']:g} | {s['steps']} | {uc:.3g} | {s['ratio']:.4f} | {s['l2']:.4f} | "
                     f"{s['w'] / uc:.3g} | {s['v_inst'] / uc:.3g} | {s['disp']:.2e} | {np.median(s['dt']):.2e} | {s['dt_explicit']:.1e} | "
                     f"{s['iters'].mean():.1f}, {s['iters'].max()} |")
    lines += ["", "## Control: the same slope with tau0 = 50 Pa (a = 2)", "",
              "| N | t (s) | max u_x (m/s) | max u_x / U_c of the a = 1/2 layer |", "|---|---|---|---|",
              f"| {control['n']} | {control['t']:g} | {control['u'].max():.4g} | {control['u'].max() / creep_bound(0.5):.3g} |"]
    res.markdown("\n".join(lines))

    for s in runs:
        tol = PROFILE_TOL[s["n"]]
        tag = f"N = {s['n']}, a = {s['a']:g}"
        res.check(f"creep profile L2 error against the exact regularised creep, {tag}", s["l2"], tol)
        res.check(f"largest creep speed / U_c, {tag}", s["ratio"], 1.0 + tol)
        res.check(f"largest displacement over the run / r0, {tag}", s["disp"], 1e-3)
    res.check("control (a = 2) largest speed / U_c", control["u"].max() / creep_bound(0.5), 1e3, op=">=")
    _figure(res, runs)
    return res


def _figure(res, runs):
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 4))
    zz = np.linspace(0.0, H, 201)
    for i, a in enumerate(sorted({s["a"] for s in runs})):
        ax.plot(exact_creep(zz, a) * 1e6, zz * 100, "-", color=f"C{i}", lw=1, label=f"exact regularised creep, a = {a:g}")
        ax.axvline(creep_bound(a) * 1e6, color=f"C{i}", ls=":", lw=0.8)
        for s, marker in zip([s for s in runs if s["a"] == a], "os^"):
            ax.plot(s["u"] * 1e6, s["z"] * 100, marker, ms=2.5, mfc="none", color=f"C{i}", alpha=0.6, label=f"SPH, N = {s['n']}")
    ax.set_xlabel("u_x (micrometres per second)")
    ax.set_ylabel("z (cm)")
    ax.set_title("Bingham layer below yield: creep (dotted: bound U_c)")
    ax.legend(fontsize=7)
    res.figure("yield_holds_creep.png", fig)
