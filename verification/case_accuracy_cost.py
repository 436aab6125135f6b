"""# What accuracy costs: error against wall time for each knob of the implicit Bingham solve

**What it checks.** The knobs a user turns when a run is too slow or not
accurate enough, each as one curve of error against wall time on one
reference problem. The error is the L2 relative error of u_x over the fluid
particles at 3 s; the cost is the run's wall time on this machine and the
Picard iterates it took.

**Problem.** The Bingham channel flow of `case_bingham_channel.py`: plates
z = 0 and L = 1 m, rho = 1 kg/m^3, eta = 1 Pa s, tau0 = 2 Pa, body force
8 m/s^2: a plug over half the gap.

**Reference.** A cost study has no closed-form reference. The error is taken
against the exact steady profile (Bird, Stewart & Lightfoot's, as in
`case_bingham_channel.py`); what stands in for the right answer of the solver
is a reference solve of the same discrete model at the same N (Picard to
1e-4, PCG to 1e-8), against which every setting's error is reported.

**Setup.** Run from rest to t = 3 s, the implicit viscous solve with its
Picard iteration at dt = 50 ms (`timestep.max`; the steady error does not
depend on it: 0.3279 at N = 10, 0.3282 at 10 ms).

| knob | key | full level | quick level (the test) |
|---|---|---|---|
| resolution | `resolution.spacing` (N across the gap) | 10, 15, 20, 30 | 10 |
| viscous PCG tolerance | `viscosity.tolerance` | 1e-4, 1e-6, 1e-8 (default) | 1e-8 |
| Picard tolerance | `viscosity.nonlinear_tolerance` | 1e-2, 1e-3 (default), 1e-4 | 1e-3, 1e-4 |
| Anderson acceleration | `viscosity.nonlinear_history` | 0 (default), 3 | 0, 3 |
| inexact Picard iterates (PCG to forcing times the last change) | `viscosity.nonlinear_forcing` | 0 (default), 0.05, 0.1 | 0, 0.1 |
| regularisation | `material.papanastasiou_m` | 1e3, 1e4, 1e5 s (default, the paper's) | 1e5 |

- All but resolution are swept at one N: full 15, quick 10. Below N = 10 the
  sheared layer, L/4, is narrower than the kernel support and the whole gap
  stays unyielded.
- Each knob is swept with the others at their defaults.
- A knob is registered once in `KNOBS`: a new one is a line.
- Not swept: the kernel correction (`kernel.correction`), because the
  channel's viscous operator does not use the corrected gradient
  (solver/effects/viscosity.py); and the fibre constraint method, whose length
  error against cost is on `fibre_constraint.md`.

**Comparison.** Every setting's error is reported against the reference
solve's, next to its wall time and Picard iterates. Wall times move by about
15 % from run to run on this machine: a setting that takes the same Picard
iterates as the default may come out cheaper or dearer by that much. So a
"cheapest" setting within that of the default is not cheaper.

**Tolerances.**

- Default settings: the error lies within 1 % (of itself) of the reference
  solve's error. The defaults then solve the discrete model, and what is left
  is the discretisation.
- Resolution (full level): the error falls with N, observed order at least
  1.5. `case_bingham_channel.py` measured 2.0 over N = 10-40.
"""
import time

import numpy as np

from verification import channel
from verification.case_bingham_channel import ETA, F, H, L, RHO, TAU0, exact
from cases.framework import Result

T_END = 3.0
DT_MAX = 0.05  # timestep.max (s): the run is to the steady state, whose error does not depend on it (N = 10: 0.3279, 0.3282 at 10 ms)
N = {"quick": 10, "full": 15}  # the N at which the solver knobs are swept
RESOLUTION = {"quick": [10], "full": [10, 15, 20, 30]}
KNOBS = {  # name: (scene key, {level: values}, default)
    "viscous PCG tolerance": ("viscosity.tolerance", {"full": [1e-4, 1e-6, 1e-8], "quick": [1e-8]}, 1e-8),
    "Picard tolerance": ("viscosity.nonlinear_tolerance", {"full": [1e-2, 1e-3, 1e-4], "quick": [1e-3, 1e-4]}, 1e-3),
    "Anderson acceleration": ("viscosity.nonlinear_history", {"full": [0, 3], "quick": [0]}, 0),
    "inexact Picard iterates": ("viscosity.nonlinear_forcing", {"full": [0.0, 0.05, 0.1], "quick": [0.1]}, 0.0),
    "regularisation m (s)": ("material.papanastasiou_m", {"full": [1e3, 1e4, 1e5], "quick": [1e5]}, 1e5),
}
REFERENCE = {"viscosity.nonlinear_tolerance": 1e-4}  # the most exact solve of the model: Picard to 1e-4, PCG to 1e-8
NEAR = 0.01  # "as accurate as the reference": an error within 1 % of the reference's
U_PLUG = float(exact(np.array([H]))[0])


def simulate(n, settings):
    """The channel at N = n with ``settings`` {key: value}: L2 error, wall time (s), Picard iterates, steps."""
    material = {"yield_stress": TAU0, "papanastasiou_m": 1e5}
    viscosity = {"model": "bingham", "solver": "implicit"}
    for key, value in settings.items():
        section, name = key.split(".")
        (material if section == "material" else viscosity)[name] = value
    sim = channel.build(n, ETA / RHO, accel=(F, 0.0, 0.0), length=L, material=material, viscosity=viscosity, timestep={"max": DT_MAX})
    picard = 0
    t0 = time.perf_counter()
    while sim.t < T_END * (1 - 1e-12):
        picard += sim.step(dt_cap=T_END - sim.t).effects["viscosity.nonlinear_iterations"]
    wall = time.perf_counter() - t0
    st = sim.state
    fl = st.kind == 0
    l2, _ = channel.errors(st.v[fl, 0], exact(st.x[fl, 2]), U_PLUG)
    return {"l2": l2, "wall": wall, "picard": picard, "steps": sim.steps}


def _warm_up():
    """One step of the smallest channel, so that no timed run pays Numba's compilation."""
    sim = channel.build(6, ETA / RHO, accel=(F, 0.0, 0.0), length=L, material={"yield_stress": TAU0},
                        viscosity={"model": "bingham", "solver": "implicit", "nonlinear_history": 3})
    sim.step()


def run(level):
    res = Result("accuracy_cost", level)
    cache = {}

    def get(n, settings):
        key = (n, tuple(sorted(settings.items())))
        if key not in cache:
            cache[key] = simulate(n, settings)
        return cache[key]

    _warm_up()
    n = N[level]
    reference, default = get(n, REFERENCE), get(n, {})
    curves = {"resolution (N)": [(m, get(m, {})) for m in RESOLUTION[level]]}
    for name, (key, values, base) in KNOBS.items():
        curves[name] = [(v, get(n, {key: v} if v != base else {})) for v in values[level]]

    res.check(f"N = {n}: abs(error with the default settings / error of the reference solve - 1)", abs(default["l2"] / reference["l2"] - 1), NEAR)
    ns = RESOLUTION[level]
    if len(ns) > 1:
        res.check(f"observed order of the L2 error, N = {ns[0]}-{ns[-1]}", channel.order(ns, [r["l2"] for _, r in curves["resolution (N)"]]), 1.5, op=">=")

    lines = [f"Reference solve at N = {n}: Picard to 1e-4, PCG to 1e-8; L2 error {reference['l2']:.4g} in {reference['wall']:.1f} s.", "",
             "| knob | setting | L2 relative error | against the reference | wall time (s) | Picard iterates | steps |",
             "|---|---|---|---|---|---|---|"]
    cheapest = []
    for name, points in curves.items():
        for value, r in points:
            off = r["l2"] / reference["l2"] - 1 if name != "resolution (N)" else float("nan")
            lines.append(f"| {name} | {value:g} | {r['l2']:.4g} | {off:+.2%} | {r['wall']:.1f} | {r['picard']} | {r['steps']} |".replace("+nan%", "—"))
        if name == "resolution (N)" or len(points) < 2:
            continue
        ok = [(r["wall"], value) for value, r in points if abs(r["l2"] / reference["l2"] - 1) <= NEAR]
        best = f"{min(ok)[1]:g} ({min(ok)[0]:.1f} s)" if ok else "none"
        cheapest.append(f"| {name} | {best} | {KNOBS[name][2]:g} ({dict(points)[KNOBS[name][2]]['wall']:.1f} s) |")
    tolerance = 0.02  # case_bingham_channel's L2 tolerance (issue 3)
    finest = curves["resolution (N)"][-1]
    meets = [m for m, r in curves["resolution (N)"] if r["l2"] <= tolerance]
    lines += ["", "## The cheapest setting of each solver knob", "",
              f"The cheapest setting whose error is within {NEAR:.0%} of the reference solve's (the other knobs at their defaults):", "",
              "| knob | cheapest such setting (its wall time) | default (its wall time) |", "|---|---|---|", *cheapest, "",
              f"Against the verification tolerance of the Bingham channel (L2 error at most {tolerance:g}): "
              + (f"met from N = {min(meets)} on." if meets else
                 f"met by none of these resolutions (the finest, N = {finest[0]}, gives {finest[1]['l2']:.3g}; "
                 "bingham_channel.md: 2.1 % at N = 40).")]
    worst = max(((abs(r["l2"] / reference["l2"] - 1), name, value) for name, pts in curves.items() if name != "resolution (N)"
                 for value, r in pts), default=None)
    if worst:
        off, name, value = worst
        lines += ["", f"Of the solver settings, the furthest from the reference is {name} = {value:g}, {off:.1%} off its error: "
                  + ("every solver setting here leaves the error to the discretisation, and resolution is the knob that moves it."
                     if off <= 0.05 else "a setting that changes the answer, not only its cost (solver/effects/viscosity.py says why it is off by default)." )]
    res.markdown("\n".join(lines))
    _figure(res, curves)
    return res


def _figure(res, curves):
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6.4, 4))
    for i, (name, points) in enumerate(curves.items()):
        walls = [r["wall"] for _, r in points]
        errs = [r["l2"] for _, r in points]
        ax.plot(walls, errs, "o-", color=f"C{i}", label=name)
        for (value, r) in points:
            ax.annotate(f"{value:g}", (r["wall"], r["l2"]), fontsize=6, xytext=(3, 3), textcoords="offset points")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("wall time of the run (s)")
    ax.set_ylabel("L2 relative error at t = 3 s")
    ax.set_title("Bingham channel: error against cost, one curve per knob")
    ax.legend(fontsize=7)
    fig.tight_layout()
    res.figure("accuracy_cost.png", fig)
