"""# The paper's velocity smoothing, Eq. (21): what it does to the slump of Mix 1

**Why.** The paper smooths every particle velocity with the kernel before the
position update, "to ensure that the front of the SCC flow has a smooth
profile" (section 9.2, last paragraph), and notes that it adds to the
computing time. Our runs do not smooth unless a scene declares it
(`effects = [..., "smoothing"]`, solver/smoothing.py); the paper's did. The
verification page (reports/verification/velocity_smoothing.md) shows what it
is: a numerical diffusion of diffusivity

    D_s = s sigma^2 / (2 dt),      sigma^2 = 0.502 r0^2 (the corrected kernel's second moment, h = 1.3 r0),

which raised the Poiseuille and Bingham channel errors by the predicted
amount. This page asks what that does to the slump: the spread against time,
t500, the final spread, the roughness of the front, and the cost per step.

**Prediction.** As a viscosity, D_s is rho s sigma^2 / (2 dt): with Mix 1
(rho = 2454 kg/m^3, eta = 9.77 Pa s) at the paper's spacing (6.15 mm) and a
step of 1.2 ms, 19.5 Pa s, twice the plastic viscosity, added to the flow
wherever the velocity is not linear (the yielded layer, the front); at the
quick level's spacing (17.6 mm) 160 Pa s. The table gives it at each run's
mean step. So the smoothed flow is expected to spread more slowly, and its
front to be smoother, the more so the coarser the run.

**Runs.** Mix 1 (`validation/scenes/mix1.toml`) with and without
`"smoothing"` at strength 1 (Eq. (21) as written). Full level: the paper's
resolution (23,581 particles), lift 0.15 m/s, both to 3 s
(`slumpcase.STUDY_END`, where it says why not 17 s), so that their costs per
step are of the same flow. Quick level (make test): 1,000
particles, lift 1 m/s, 0.25 s (validation/slumpcase.py).

**Measurements.** From the summaries (solver.slump): the spread and the front
roughness (the standard deviation of the front radius over 72 sectors of 5
degrees, m) against time, t500, the spread at the end; the steps and the wall
time per step (both runs ran in the same sweep: at the quick level on a
machine shared with the rest of make test, so the cost per step is indicative;
the per-step benchmarks are benchmarks/'s).

**Checks.** What holds of every slump run, for both (it finishes, the two
diameters agree within EN 12350-8's 50 mm), and for the run without smoothing
that the front never recedes (the mean front radius over 72 sectors, as a
diameter, to a tenth of EN 12350-8's 10 mm reading step). For the smoothed run that last one is reported, not checked: the
smoothing averages a front particle's velocity with its slower neighbours'
behind it, so it can pull the front back, and whether it does is part of what
this page measures (at the quick level it did not; with the bilateral wall
contact its EN reading had, by 1.5 mm, 0.08 r0). The
effect of the smoothing is reported, not checked.

**What the quick level showed** (1,000 particles, 1 m/s, 0.25 s, with the
unilateral wall contact of solver/projection.py and no friction across the
wall pairs it releases): smoothed, the spread at 0.25 s is 325 mm against
463 mm; the smoothing adds 89 Pa s at the run's mean step (2.16 ms: the
slower flow takes larger CFL steps, 116 against 152), nine times the plastic
viscosity; the front's roughness is about the same over the run (11.1
against 11.8 mm mean, 0.65 r0) and half at the end (5.7 against 11.2 mm).
The cost per step, smoothed over not, read 0.53, 0.83 and 1.25 in three
measurements on this shared machine: at 0.25 s of flow it is noise. That is the coarse end of the prediction; the full
level measures it where the paper ran.
"""
import math

import numpy as np

from . import slumpcase, sweep

SCENE = "mix1.toml"
SIGMA2 = 0.502  # the corrected kernel's second moment over r0^2 at h = 1.3 r0 (solver/smoothing.py)


def _base(level):
    """The run without smoothing: the figure case's slow lift (full) or fast lift (quick)."""
    slow, fast = slumpcase.runs(SCENE, level)
    return fast if level == "quick" else slow


def RUNS(level):
    from solver import scene as scenes

    base = _base(level)
    effects = scenes.load(sweep.SCENES / base.scene, list(base.overrides))["effects"]
    smoothed = "effects=[" + ", ".join(f'"{e}"' for e in [*effects, "smoothing"]) + "]"
    return [slumpcase.study(r, level) for r in (base, sweep.Run(f"{base.label}-smoothed", base.scene, base.overrides + (smoothed,)))]


def _row(label, s, rho):
    sp = s["spread"]
    r0, dt = s["spacing_m"], s["dt_s"]["mean"]
    t5 = s.get("t500_s")
    rough = np.asarray(sp["front_roughness_m"])
    smoothed = "smoothing" in s["effects"]
    added = rho * SIGMA2 * r0**2 / (2 * dt) if smoothed else 0.0
    return (f"| {label} | {'yes' if smoothed else 'no'} | {s['steps']} | {1e3 * dt:.3g} | {added:.3g} | "
            f"{'—' if t5 is None else f'{t5:.2f}'} | {1000 * s['final_spread_m']:.0f} | "
            f"{1000 * rough[-1]:.1f} ({rough[-1] / r0:.2f} r0) | {1000 * float(np.mean(rough)):.1f} | "
            f"{1000 * s['wall_time_s'] / s['steps']:.0f} |")


def run(level):
    from verification.framework import Result

    res = Result("smoothing", level)
    runs = RUNS(level)
    summaries = sweep.results(runs, level)
    plain_label, smoothed_label = (r.label for r in runs)
    slumpcase.run_checks(res, {plain_label: summaries[plain_label]})
    slumpcase.run_checks(res, {smoothed_label: summaries[smoothed_label]}, monotone=False)
    rho = summaries[runs[0].label]["scene"]["material"]["density"]
    lines = ["## Runs", "",
             "| run | smoothing | steps | mean dt (ms) | added viscosity at the mean dt (Pa s) | t500 (s) | spread at the end (mm) | "
             "front roughness at the end (mm) | mean front roughness (mm) | wall time per step (ms) |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    lines += [_row(label, s, rho) for label, s in summaries.items()]
    plain, smoothed = (summaries[r.label] for r in runs)
    end = min(plain["time_s"], smoothed["time_s"])
    change = sweep.spread_at(smoothed, end) - sweep.spread_at(plain, end)
    res.check(f"spread at {end:g} s, smoothed minus not (m)", change)
    rp, rs = (float(np.mean(s["spread"]["front_roughness_m"])) for s in (plain, smoothed))
    res.check("mean front roughness, smoothed over not", rs / rp if rp > 0 else math.nan)
    res.check("wall time per step, smoothed over not", (smoothed["wall_time_s"] / smoothed["steps"]) / (plain["wall_time_s"] / plain["steps"]))
    res.markdown("\n".join(lines) + "\n\n## Spread against time\n\n" + slumpcase.spread_table(summaries))
    _figure(res, summaries)
    return res


def _figure(res, summaries):
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(1, 2, figsize=(10, 3.6))
    for label, s in summaries.items():
        sp = s["spread"]
        ax[0].plot(sp["t"], 1000 * np.asarray(sp["diameter_m"]), label=label)
        ax[1].plot(sp["t"], 1000 * np.asarray(sp["front_roughness_m"]), label=label)
    ax[0].axhline(500, color="0.6", lw=0.8, ls=":")
    ax[0].set_ylabel("spread diameter (mm)")
    ax[1].set_ylabel("front roughness: std of the front radius over 72 sectors (mm)")
    for a in ax:
        a.set_xlabel("time from the start of the lift (s)")
        a.legend(fontsize=7)
    fig.tight_layout()
    res.figure("smoothing_spread.png", fig)
