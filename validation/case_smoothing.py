"""# The paper's velocity smoothing, Eq. (21): what it does to the slump of Mix 1

**What it checks.** What the paper's velocity smoothing
(solver/effects/smoothing.py) does to the slump of Mix 1: the spread against
time, t500, the final spread, the roughness of the front, and the cost per
step. Our runs do not smooth unless a scene declares it
(`effects = [..., "smoothing"]`); the paper's did.

**Problem.** The paper smooths every particle velocity with the kernel before
the position update, "to ensure that the front of the SCC flow has a smooth
profile" (section 9.2, last paragraph), and notes that it adds to the
computing time. The verification page (reports/verification/velocity_smoothing.md)
shows what it is: a numerical diffusion of diffusivity

    D_s = s sigma^2 / (2 dt),      sigma^2 = 0.502 r0^2 (the corrected kernel's second moment, h = 1.3 r0),

which raised the Poiseuille and Bingham channel errors by the predicted
amount.

**Reference.** No closed form gives the smoothed slump. A prediction from the
smoothing's diffusivity stands in, against the run without smoothing (the
figure run) and the paper's printed t500 (Table 1: 2.2 s). As a viscosity,
D_s is rho s sigma^2 / (2 dt), added to the flow wherever the velocity is not
linear (the yielded layer, the front). With Mix 1 (rho = 2454 kg/m^3,
eta = 9.77 Pa s):

- at the paper's spacing (6.15 mm) and a step of 1.2 ms, 19.5 Pa s, twice the
  plastic viscosity;
- at the quick level's spacing (17.6 mm), 160 Pa s.

The table gives it at each run's mean step. So the smoothed flow is expected
to spread more slowly, and its front to be smoother, the more so the coarser
the run.

**Setup.** Mix 1 (`validation/scenes/mix1.toml`) with and without
`"smoothing"` at strength 1 (Eq. (21) as written).

- Full level: the paper's resolution (23,581 particles), lift 0.15 m/s, to the
  paper's 17 s; the run without smoothing is the figure case's (shared). The
  two are compared at 3 s (`slumpcase.STUDY_END`, as the other studies) and,
  once both are there, at 17 s. This study is the paper's configuration, its
  friction and its smoothing, so unlike the others it goes on to 17 s (the
  smoothed run to 3 s was extended: cases/sweep.py).
- Quick level (make test): 1,000 particles, lift 1 m/s, 0.25 s
  (validation/slumpcase.py).

**Comparison.** From the summaries (solver.measure.slump):

- the spread and the front roughness (the standard deviation of the front
  radius over 72 sectors of 5 degrees, m) against time;
- t500;
- the spread at 3 and 17 s.

The cost is the smoothed run's own: the wall time its step spent in the
smoothing effect (the run's time split per effect, solver/run/runner.py), per
step and as a share of the run. The steps and the mean step (3 s over the
steps) are those to 3 s, where the run recorded them (solver/run/runner.py
writes each frame's step; older runs did not). From the frames, where this
checkout stores them: the footprint diameter
(solver.measure.slump.footprint_diameter: the covered plate area as a disc)
next to the EN reading at 1, 3, 5, 7 and 9 s, for a front that fingers reads
wider by EN than by the area it covers.

**Tolerances.**

- Both runs: what holds of every slump run. It finishes, and the two
  diameters agree within EN 12350-8's 50 mm.
- The run without smoothing: the front never recedes (the mean front radius
  over 72 sectors, as a diameter, to a tenth of EN 12350-8's 10 mm reading
  step).
- The smoothed run: that last one is reported, not checked. The smoothing
  averages a front particle's velocity with its slower neighbours' behind
  it, so it can pull the front back, and whether it does is part of what this
  page measures (at the quick level it did not; with the bilateral wall
  contact its EN reading had, by 1.5 mm, 0.08 r0).

The effect of the smoothing is reported, not checked.

**What the quick level showed** (1,000 particles, 1 m/s, 0.25 s, with the
unilateral wall contact of solver/step/projection.py and no friction across
the wall pairs it releases). That is the coarse end of the prediction; the
full level measures it where the paper ran.

- Spread at 0.25 s: 325 mm smoothed, against 463 mm.
- Added viscosity: 89 Pa s at the run's mean step (2.16 ms: the slower flow
  takes larger CFL steps, 116 against 152), nine times the plastic viscosity.
- Front roughness: about the same over the run (11.1 against 11.8 mm mean,
  0.65 r0), and half at the end (5.7 against 11.2 mm).
- Cost: the smoothing itself took 0.84 ms a step, 0.2 % of the run's wall
  time (its time split; the whole step's wall time, smoothed over not, had
  read 0.53, 0.83 and 1.25 in three runs on this shared machine, noise at
  0.25 s of flow). What the paper's remark on the computing time comes to
  here is the steps, and there the smoothed run took fewer.

**What the full level shows.** With the smoothing the spread is slower to
3 s, and t500 is **1.42 s (1.55) against 0.64 s** (Table 1: 2.2 s). Then the
smoothed spread catches up and, by the EN reading, overtakes; by the area it
covers it catches up and no more (the paragraph "Why the smoothed run overtakes", below).
The runs: the paper's resolution and lift speed; the smoothed run on the same
model revision as the sensitivity runs (validation/case_sensitivity.py), to
the paper's 17 s, one thread, beside other runs for most of its 15,532 s and
continued from its checkpoint in three sessions. In brackets an earlier
smoothed run, to 3 s, alone on the machine, 983 s, which came before that
revision and before the two Picard commits just before it, as the
sensitivity runs' earlier ones did.

| t (s) | spread, smoothed (mm) | spread, the figure run (mm) |
|---|---|---|
| 0.5 | 358 (350) | 437 |
| 1 | 461 (453) | 513 |
| 1.5 | 487 (480) | 526 |
| 2.2 | 518 (505) | 542 |
| 3 | 540 (526) | 555 |
| 5 | 583 | 582 |
| 8 | 637 | 613 |
| 10 | 672 | 629 |
| 13.6 | 714 | 653 |
| 17 | 738 | 671 |

- Its front is the rougher from 3 to 17 s: a mean of 10.7 against 4.2 mm;
  18.0 against 4.9 mm at 17 s.
- At 3 s its sheet beyond r = 0.2 m slides faster, 9.7 against 6.3 mm/s, at
  the same speed in every layer in both runs (each slides as a block on the
  friction plate). What that and the overtake come from is said under "Why the
  smoothed run overtakes".
- The rerun is 7-14 mm wider than the earlier smoothed run at 0.5-3 s, where
  the figure run moved by 3-4 mm between the same two codes.
- Its diameter reading reaches 500 mm at 1.83 s (2.04 s before; 0.69 s
  without the smoothing). In the paper's own wording, "the flow spread to a
  diameter of 500 mm in 2.2 s". EN 12350-8's first touch of the circle comes
  at 1.42 s.

This run is the paper's configuration, its friction and its smoothing.

**The added viscosity is the predicted one.** It is 21 Pa s at the 1.1 ms
steps of the lift (predicted 19.5 Pa s at 1.2 ms), and 8.3 Pa s at the run's
mean step to 3 s (2.82 ms), about the plastic viscosity. It matters because
the concrete that leaves the cone is a thin layer from the start. At 0.3 and
0.5 s it stands 20-40 mm deep (3-7 spacings, the 95th percentile of the
height at r = 0.12-0.14 m and at 0.8-0.9 of the front radius; the earlier
runs), and its front moves at 0.35 and 0.28 m/s (0.20 and 0.19 m/s
smoothed). There the viscous stress eta U / h, about 10 Pa s x 0.3 m/s /
0.03 m = 100 Pa, is of the order of the yield stress (200 Pa), and 21 Pa s
more triples it. The collapse of the full-height column inside the cone is
gravity against inertia (viscous time 1.4 ms; validation/case_results.py)
and feels little of it.

**The front and the cost.** The smoothing does what the paper used it for
in the fast spread under the lifting cone, and later it does not:

- to 0.5 s the front's roughness peaks at 4.6 mm (0.75 r0) without it and at
  2.9 mm with it (5.5 and 1.3 mm in the earlier runs);
- from 1.5 to 3 s the smoothed front is the rougher, 4.6 against 3.6 mm on
  average (3.1 and 3.0 mm before), and over the 3 s its mean roughness is
  1.10 of the other's (0.82 before).

Its front never receded. It took 1,064 steps to 3 s (1,032) against the
figure run's 1,109. Its own cost is 10.0 ms a step, 0.2 % of the run's wall
time to 17 s, whose late steps' viscous solves cost the more (4.7 ms and
0.5 % to 3 s alone on the machine). What the paper found it added to its
computing time, this kernel, which reuses the step's neighbours and
corrected kernel, hardly adds.

**Why the smoothed run overtakes** (the figure run taken on from its 3 s
frame to 9 s beside the smoothed one, and reading 582 and 620 mm at 5 and
9 s, its record's 582 and 621). The overtake is carried by the state the
early smoothing left, and that state has a front that grows lobes. It is
not what the smoothing does in a step. A sheet that slides as a block is a
uniform field, which the smoothing keeps. Next to the friction plate (whose
dummies lend the fluid particle its own velocity, solver/effects/smoothing.py)
one pass over the figure run's 3 s state moves radial momentum from the
layers above into the bottom one (+0.06 mm/s, 1 % of its 6 mm/s, in the
bottom layer beyond r = 0.2 m; -0.01 to -0.05 mm/s in the four above) and
takes 0.08 % of the sheet's radial momentum in all.

Continued from one state with and without it (the checkpoint loaded into a
solver.step.simulation.Simulation of each scene, so the two differ by the
smoothing alone), the flows advance alike:

- from the figure run's 3 s state, 40 steps (0.29 s): the mean front radius
  7.39 against 7.32 mm/s and the sheet beyond 0.2 m 6.01 against 5.94 mm/s at
  the end (smoothed first);
- from the smoothed run's 9.8 s state, 30 steps (0.21 s): 4.03 against
  3.99 mm/s;
- from that state without the smoothing, 100 steps (0.71 s): the EN diameter
  reaches 677.8 mm and the front's roughness 11.79 mm at 10.51 s, where the
  smoothed run itself reads 678.3 and 11.8.

The lobed front's EN reading, which follows the farthest particle of each
direction, runs ahead of the area it covers (the table "Footprint against the
EN diameter", from the stored frames). The footprint diameter, that of the
disc with the covered plate area (solver.measure.slump.footprint_diameter):

- is 0.98 of the EN reading in the figure run at 1, 3, 5, 7 and 9 s
  (0.977-0.982);
- falls in the smoothed run from 0.98 at 1 s to 0.96 at 5 s and 0.91 at 9 s,
  as its roughness grows from 5.0 mm at 4 s to 10.6 mm at 9 s (the figure
  run's 3.6-4.1 mm).

| t (s) | footprint, smoothed (mm) | footprint, the figure run (mm) | EN reading, smoothed (mm) | EN reading, the figure run (mm) |
|---|---|---|---|---|
| 5 | 561 | 569 | 583 | 582 |
| 7 | 585 | 589 | 619 | 603 |
| 9 | 603 | 606 | 660 | 620 |

By the covered area the smoothed spread is behind the figure run's at 5 and
7 s, and within half a spacing of it at 9 s: what the EN reading shows as a
lead of 40 mm is, by area, a spread that has caught up and no more. The
smoothed front goes on growing lobes to 17 s: its footprint is 0.89 of its
EN reading at 13 s and 0.88 at 17 s, 652 mm where the EN reading is 738 mm.
The figure run's frames after 9 s are not stored (its record is a summary);
had its ratio stayed at 0.98, its footprint would be about 657 mm at 17 s,
and the two spreads would be within 5 mm by area where their EN readings
differ by 67 mm: an estimate, not a measurement.

Neither run stops by 17 s: over the last second the mean front radius grows
at 2.7 mm/s without the smoothing and 4.7 mm/s with it, above the stop
rule's 1 mm/s (`slump.stop_speed`), so there is no final spread to compare,
as in the paper, which stopped its runs there too.

At 3 s the smoothed sheet is also the thicker (its column tops over the
central 0.15 m 5.6 against 5.0 spacings; 540 against 554 mm spread), which
drives the faster slide on a plate whose friction is a Navier slip with no
static threshold. Why the smoothed front grows lobes and the other does not,
from the rougher front the smoothing left at 1.5-3 s (4.6 against 3.6 mm), is
not pinned down.
"""
import math

import numpy as np

from cases import sweep
from . import slumpcase

SCENE = "mix1.toml"
FOOTPRINT_TIMES = {"quick": (0.1, 0.25), "full": (1.0, 3.0, 5.0, 7.0, 9.0)}  # s: where the fronts are compared
SIGMA2 = 0.502  # the corrected kernel's second moment over r0^2 at h = 1.3 r0 (solver/effects/smoothing.py)


def _base(level):
    """The run without smoothing: the figure case's slow lift (full, to 17 s, read at the study's end) or its fast
    lift (quick)."""
    slow, fast = slumpcase.runs(SCENE, level)
    return fast if level == "quick" else slow


def RUNS(level):
    from solver import scene as scenes

    base = _base(level)
    effects = scenes.load(sweep.SCENES / base.scene, list(base.overrides))["effects"]
    smoothed = "effects=[" + ", ".join(f'"{e}"' for e in [*effects, "smoothing"]) + "]"
    return [base, sweep.Run(f"{base.label}-smoothed", base.scene, base.overrides + (smoothed,))]


def _upto(s, end):
    """The spread samples of summary ``s`` to time ``end`` (s): times and front roughness (m)."""
    t, rough = (np.asarray(s["spread"][k]) for k in ("t", "front_roughness_m"))
    keep = t <= end + 1e-9
    return t[keep], rough[keep]


def _row(label, s, end, rho):
    """One run's line of the table: the flow and the steps to ``end`` (s); the steps where the run recorded them there
    (its frame at ``end``, or its end)."""
    r0 = s["spacing_m"]
    t5 = s.get("t500_s")
    _, rough = _upto(s, end)
    smoothed = "smoothing" in s["effects"]
    cells = "— | — | —"
    cost = (s["steps"], s["wall_time_s"]) if abs(s["time_s"] - end) < 1e-9 else sweep.cost_to(s, end)
    if cost is not None:
        dt = end / cost[0]
        added = rho * SIGMA2 * r0**2 / (2 * dt) if smoothed else 0.0
        cells = f"{cost[0]} | {1e3 * dt:.3g} | {added:.3g}"
    return (f"| {label} | {'yes' if smoothed else 'no'} | {s['time_s']:.2f} | {cells} | "
            f"{slumpcase.seconds(t5)} | {slumpcase.seconds(slumpcase.diameter_time(s))} | {1000 * sweep.spread_at(s, end):.0f} | "
            f"{1000 * rough[-1]:.1f} ({rough[-1] / r0:.2f} r0) | {1000 * float(np.mean(rough)):.1f} |")


def _footprint_table(res, runs, level, times):
    """EN diameter against the footprint diameter (solver.measure.slump.footprint_diameter), both read from the stored frame
    nearest each of ``times`` (s) of each run of ``runs`` (plain, smoothed) whose frames this checkout stores (a run
    known from its record only has none: its rows are left out)."""
    from solver.measure import slump
    from solver.run.io import VTKHDFSeries
    from solver.step.simulation import spacing

    lines = ["| run | t (s) | diameter, EN reading (mm) | footprint diameter (mm) | footprint over EN diameter |", "|---|---|---|---|---|"]
    read = {}
    for run in runs:
        path = run.folder(level) / "particles.vtkhdf"
        if not path.exists():
            continue
        series = VTKHDFSeries(path)
        stored = np.array(series.times())
        r0 = spacing(run.resolved())
        for t in (t for t in times if t <= stored[-1] + 1e-9):
            tf, x, a = series.read(int(np.argmin(np.abs(stored - t))))
            fluid = x[a["kind"] == slumpcase.FLUID]
            en, foot = slump.measure_spread(fluid, r0).diameter, slump.footprint_diameter(fluid, r0)
            read[run.label, round(tf, 6)] = foot
            lines.append(f"| {run.label} | {tf:.2f} | {1000 * en:.0f} | {1000 * foot:.0f} | {foot / en:.3f} |")
    plain, smoothed = (r.label for r in runs)
    both = sorted({t for (_, t) in read if (plain, t) in read and (smoothed, t) in read})
    if both:
        res.check(f"footprint diameter at {both[-1]:g} s, smoothed minus not (m)", read[smoothed, both[-1]] - read[plain, both[-1]])
    return "\n".join(lines) if read else "No run of this study has its frames in this checkout's store."


def _cost(s):
    """Wall seconds per step of the smoothing effect, and its share of the run's wall time, over the run ``s``."""
    spent = s["time_split_s"]["smoothing"]
    return spent / s["steps"], spent / s["wall_time_s"]


def run(level):
    from cases.framework import Result

    res = Result("smoothing", level)
    runs = RUNS(level)
    summaries = slumpcase.stored_results(res, runs, level, frames=False)
    end = slumpcase.study_end(level)
    reached = {label: s for label, s in summaries.items() if s["time_s"] >= end - 1e-9}
    plain_label, smoothed_label = (r.label for r in runs)
    for label, monotone in ((plain_label, True), (smoothed_label, False)):
        if label in summaries:
            slumpcase.run_checks(res, {label: summaries[label]}, monotone=monotone)
    rho = next(iter(summaries.values()))["scene"]["material"]["density"]
    lines = ["## Runs", "",
             f"| run | smoothing | simulated to (s) | steps | mean dt (ms) | added viscosity at the mean dt (Pa s) | t500 (s) | 500 mm diameter at (s) | "
             f"spread at {end:g} s (mm) | front roughness at {end:g} s (mm) | mean front roughness to {end:g} s (mm) |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    lines += [_row(label, s, end, rho) for label, s in reached.items()]
    if plain_label in reached and smoothed_label in reached:
        plain, smoothed = reached[plain_label], reached[smoothed_label]
        res.check(f"spread at {end:g} s, smoothed minus not (m)", sweep.spread_at(smoothed, end) - sweep.spread_at(plain, end))
        rp, rs = (float(np.mean(_upto(s, end)[1])) for s in (plain, smoothed))
        res.check(f"mean front roughness to {end:g} s, smoothed over not", rs / rp if rp > 0 else math.nan)
    final = runs[0].resolved()["run"]["end_time"]  # the figure run's end: 17 s (full), the quick runs' end
    done = [s for s in summaries.values() if s["status"] == "finished"]
    if final > end and len(done) == 2:
        res.check(f"spread at {final:g} s, smoothed minus not (m)", sweep.spread_at(summaries[smoothed_label], final) - sweep.spread_at(summaries[plain_label], final))
    if smoothed_label in reached:
        per_step, share = _cost(reached[smoothed_label])
        res.check("wall time of the smoothing per step (s)", per_step)
        res.check("share of the run's wall time spent smoothing", share)
    times = tuple(t for t in (0.2, 0.5, 1.0, 2.2, 3.0, 5.0, 10.0, 17.0) if t <= final)
    res.markdown("\n".join(lines) + "\n\n## Spread against time\n\n" + slumpcase.spread_table(summaries, times)
                 + "\n\n## Footprint against the EN diameter\n\n" + _footprint_table(res, runs, level, FOOTPRINT_TIMES[level]))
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
