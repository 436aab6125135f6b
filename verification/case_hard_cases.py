"""# Hard cases stay stable: stiff Bingham flows with a free surface, run long

**What it checks.** That the solver survives the parameters the slump test
needs and worse: yield stresses up to tau0 = 1000 Pa (five times the paper's),
plastic viscosities from 1 to 100 Pa s, the paper's m = 1e5 s (an unyielded
viscosity eta + m tau0 up to 1e8 Pa s, a contrast of 1e8 with the yielded
one), a free surface, and runs long enough for the flow to stop.

**Problem.** Four hard cases, each a part of this file and its own pytest
test (`PARTS`):

- `collapse_*`: a free-standing 0.1 x 0.1 x 0.2 m column of a Bingham
  material (rho = 2300 kg/m^3) in the middle of a 0.4 x 0.4 m open tank with
  no-slip walls collapses under gravity. With free sides the stress at its
  base is uniaxial, sqrt(J2) = rho g H / sqrt(3) = 2.6 kPa, above tau0 in all
  three, so it slumps, then stops where the yield stress holds it. Three
  materials:
  - tau0 = 1000 Pa with eta = 100 Pa s (the stiffest);
  - tau0 = 1000 Pa with eta = 1 Pa s (the largest viscosity contrast);
  - tau0 = 200 Pa with eta = 100 Pa s (the paper's yield stress, twice
    Mix 4's viscosity: it flows the furthest).
- `decay_unforced`: a free 0.1 m cube of the same material (tau0 = 1000 Pa,
  eta = 100 Pa s), no gravity and no wall, set in shear u_x = U cos(pi z / a)
  with U = 1 m/s (zero net momentum).

**Reference.** A stability case has no exact solution; physical laws and the
solver's limits stand in:

- Gravity is conservative and the walls do no work, so in a collapse the
  mechanical energy E = KE + PE can only fall.
- Nothing forces the unforced cube: its kinetic energy may only fall, and a
  Bingham material stops in a finite time (the yield stress dissipates at
  least tau0 gamma_dot per unit volume, which a shear of 1 m/s over 0.1 m
  exhausts in about 0.04 s).
- For the solver's cost: the first half of the same run (the iteration
  counts may not grow) and the viscous solve's limit,
  `viscosity.max_iterations`.

**Setup.** Quick (the pytest tests): r0 = 2 cm (225 fluid particles in the
column), 1 s of collapse, 0.3 s of decay. Full (the page): r0 = 1 cm, 3 s of
collapse, 0.5 s of decay.

**Comparison.** The table below gives, per run, the step the implicit solve
took next to the explicit viscous limit of Eq. (13) at the largest effective
viscosity of the run: the factor is what the implicit solve buys. The Picard
iterates per step are reported, not bounded. They do grow as a collapse
decelerates towards its stop, where the shear rate hovers near yield and the
iteration converges slowly: up to its limit of 30 per step
(`viscosity.nonlinear_max_iterations`), or until it stalls, five iterates
without a smaller change (solver/effects/viscosity.py). That is what the
viscous cost per step in the table and the figure shows.

**Tolerances**, each with its reason:

- No NaN and no blow-up: the run reaches its end time (the solver stops a run
  with a diagnosis otherwise, and the test then fails).
- No particle lost: every fluid particle stays inside the tank (within r0/2 of
  its walls) or, for the free cube, within one cube size of where it started.
- No energy growth. In a collapse, the largest rise of E above its running
  minimum must stay below 1e-3 of the energy the collapse releases (numerical
  creep of the projection and the relaxation of the density source are the
  only sources). In the unforced cube the kinetic energy may not rise by more
  than 1e-6 of its initial value between any two steps.
- It stops: at the end the kinetic energy is below 1e-4 of its peak for the
  collapses (1e-6 of the initial value for the cube).
- Solver iterations bounded: the pressure PCG count, and the viscous PCG
  count per linear solve (per Picard iterate), of the second half of the run
  are at most 1.5 times those of the first half. There is no growth as the
  material stiffens into its plug: the viscosity contrast does not degrade the
  viscous CG. One viscous solve stays far below its limit
  (`viscosity.max_iterations` = 5000).
"""
import math

import numpy as np

from solver import scene
from solver.core.particles import FLUID
from solver.step.simulation import Simulation
from cases.framework import Result

RHO, G, M = 2300.0, 9.81, 1e5
ALPHA_VISCOUS = 0.1  # timestep.viscous default, alpha_2 of Eq. (13)
TANK, COLUMN_HEIGHT, CUBE, U0 = 0.4, 0.2, 0.1, 1.0
HARD = {  # part -> (kind, tau0 in Pa, eta in Pa s)
    "collapse_tau1000_eta100": ("collapse", 1000.0, 100.0),
    "collapse_tau1000_eta1": ("collapse", 1000.0, 1.0),
    "collapse_tau200_eta100": ("collapse", 200.0, 100.0),
    "decay_unforced": ("decay", 1000.0, 100.0),
}
PARTS = tuple(HARD)
LEVELS = {"quick": {"r0": 0.02, "collapse": 1.0, "decay": 0.3}, "full": {"r0": 0.01, "collapse": 3.0, "decay": 0.5}}


def build(kind, tau0, eta, r0, t_end):
    material = {"density": RHO, "plastic_viscosity": eta, "yield_stress": tau0, "papanastasiou_m": M}
    raw = {"resolution": {"spacing": r0}, "material": material, "run": {"end_time": t_end},
           "viscosity": {"model": "bingham", "solver": "implicit"}}
    if kind == "collapse":
        raw.update({
            "effects": ["gravity", "viscosity"],
            "domain": {"lo": [-0.05, -0.05, -0.05], "hi": [TANK + 0.05, TANK + 0.05, 0.3]},
            "fluid": [{"shape": "box", "lo": [0.15, 0.15, 0.0], "hi": [0.25, 0.25, COLUMN_HEIGHT]}],
            "wall": [{"shape": "box", "lo": [0.0, 0.0, 0.0], "hi": [TANK, TANK, 0.25], "mode": "container", "open": ["top"], "condition": "no-slip"}],
        })
    else:
        raw.update({
            "effects": ["viscosity"],
            "domain": {"lo": [-CUBE] * 3, "hi": [2 * CUBE] * 3},
            "fluid": [{"shape": "box", "lo": [0.0, 0.0, 0.0], "hi": [CUBE] * 3}],
            "wall": [],
        })
    sim = Simulation(scene.resolve(raw))
    if kind == "decay":
        st = sim.state
        fl = st.kind == FLUID
        st.v[fl, 0] = U0 * np.cos(math.pi * st.x[fl, 2] / CUBE)
    return sim


def energies(sim, gravity):
    st = sim.state
    fl = st.kind == FLUID
    m = RHO * st.vol[fl]
    return 0.5 * float((m * (st.v[fl] ** 2).sum(axis=1)).sum()), float(-(m * (st.x[fl] @ gravity)).sum())


def simulate(part, level):
    kind, tau0, eta = HARD[part]
    lv = LEVELS[level]
    r0, t_end = lv["r0"], lv[kind]
    sim = build(kind, tau0, eta, r0, t_end)
    viscosity = next(e for e in sim.effects if e.name == "viscosity")
    gravity = np.array([0.0, 0.0, -G]) if kind == "collapse" else np.zeros(3)
    start = sim.state.x[sim.state.kind == FLUID].copy()
    rec = {k: [] for k in ("t", "ke", "pe", "dt", "pcg", "visc", "picard")}
    ke, pe = energies(sim, gravity)
    rec["t"].append(0.0), rec["ke"].append(ke), rec["pe"].append(pe)
    mu_max = 0.0
    while sim.t < t_end * (1 - 1e-12):
        info = sim.step(dt_cap=t_end - sim.t)
        ke, pe = energies(sim, gravity)
        for k, v in (("t", sim.t), ("ke", ke), ("pe", pe), ("dt", info.dt), ("pcg", info.pcg_iterations),
                     ("visc", info.effects["viscosity.viscous_iterations"]), ("picard", info.effects["viscosity.nonlinear_iterations"])):
            rec[k].append(v)
        mu_max = max(mu_max, viscosity.mu_max)
    rec = {k: np.array(v, dtype=float) for k, v in rec.items()}
    st = sim.state
    x = st.x[st.kind == FLUID]
    if kind == "collapse":
        lost = int((np.any(x[:, :2] < -r0 / 2, axis=1) | np.any(x[:, :2] > TANK + r0 / 2, axis=1) | (x[:, 2] < -r0 / 2)).sum())
    else:
        lost = int((np.abs(x - x.mean(axis=0)) > CUBE).any(axis=1).sum())
    return {"kind": kind, "tau0": tau0, "eta": eta, "r0": r0, "t_end": t_end, "t": sim.t, "steps": sim.steps, "rec": rec,
            "lost": lost, "n": len(start), "dt_explicit": ALPHA_VISCOUS * r0 * r0 * RHO / mu_max}


def verdict(res, part, s):
    rec = s["rec"]
    res.check(f"{part}: simulated time reached / end time", s["t"] / s["t_end"], 1.0 - 1e-9, op=">=")
    res.check(f"{part}: fluid particles lost", s["lost"], 0)
    half = len(rec["pcg"]) // 2
    per_solve = rec["visc"] / rec["picard"]  # PCG iterations per linear viscous solve (three components)
    for values, label in ((rec["pcg"], "pressure PCG iterations"), (per_solve, "viscous PCG iterations per Picard iterate")):
        first, second = values[:half].max(), values[half:].max()
        res.check(f"{part}: {label}, second half / first half of the run (max)", second / max(first, 1.0), 1.5)
    res.check(f"{part}: largest viscous PCG iterations of one solve", per_solve.max(), 5000)
    res.check(f"{part}: Picard iterates per step, mean", rec["picard"].mean())
    if s["kind"] == "collapse":
        e = rec["ke"] + rec["pe"]
        released = e[0] - e.min()
        res.check(f"{part}: largest rise of KE + PE above its running minimum / energy released",
                  float((e - np.minimum.accumulate(e)).max() / released), 1e-3)
        res.check(f"{part}: final KE / peak KE", rec["ke"][-1] / rec["ke"].max(), 1e-4)
    else:
        ke0 = rec["ke"][0]
        res.check(f"{part}: largest step-to-step rise of KE / initial KE", float(max(np.diff(rec["ke"]).max(), 0.0) / ke0), 1e-6)
        res.check(f"{part}: final KE / initial KE", rec["ke"][-1] / ke0, 1e-6)


def run(level, part=None):
    res = Result("hard_cases", level)
    parts = PARTS if part is None else (part,)
    runs = {p: simulate(p, level) for p in parts}
    lines = ["## Runs", "", "| case | tau0 (Pa) | eta (Pa s) | fluid particles | simulated (s) | steps | median dt (s) | "
             "explicit dt limit (s) | pressure PCG iterations (mean, max) | viscous PCG iterations (mean, max) | final KE (J) |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    for p, s in runs.items():
        r = s["rec"]
        lines.append(f"| {p} | {s['tau0']:g} | {s['eta']:g} | {s['n']} | {s['t']:g} | {s['steps']} | {np.median(r['dt']):.2e} | "
                     f"{s['dt_explicit']:.1e} | {r['pcg'].mean():.1f}, {r['pcg'].max():.0f} | {r['visc'].mean():.1f}, {r['visc'].max():.0f} | "
                     f"{r['ke'][-1]:.2e} |")
    res.markdown("\n".join(lines))
    for p, s in runs.items():
        verdict(res, p, s)
    _figure(res, runs)
    return res


def _figure(res, runs):
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    for i, (p, s) in enumerate(runs.items()):
        r = s["rec"]
        scale = r["ke"].max() if s["kind"] == "collapse" else r["ke"][0]
        axes[0].semilogy(r["t"], np.maximum(r["ke"] / scale, 1e-16), color=f"C{i}", label=p)
        axes[1].plot(r["t"][1:], r["visc"], color=f"C{i}", lw=0.8, label=f"{p}, viscous")
        axes[1].plot(r["t"][1:], r["pcg"], color=f"C{i}", lw=0.8, ls="--")
    axes[0].set_xlabel("t (s)")
    axes[0].set_ylabel("KE / peak KE")
    axes[0].legend(fontsize=7)
    axes[1].set_xlabel("t (s)")
    axes[1].set_ylabel("PCG iterations per step (solid: viscous, dashed: pressure)")
    axes[1].legend(fontsize=7)
    res.figure("hard_cases_history.png", fig)
