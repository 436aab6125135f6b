"""# Resolution: Mix 1 at four particle counts, one finer than the paper's, and the extrapolated t500 and spread

**What it checks.** How far the slump test's observables, t500 and the spread
at the runs' end, are from converged in the particle count, and what they
extrapolate to at zero spacing. The paper ran one resolution, 23,581
particles, "chosen to obtain the results with adequate accuracy in a
reasonable time" (section 9.2), without a convergence study.

**Problem.** Mix 1 at 5,895, 11,790, 23,581 and 47,162 particles (each count
twice the last: the spacing shrinks by 2^(1/3) = 1.26), extrapolated to zero
spacing.

**Reference.** There is no exact answer: the extrapolation of the three
finest runs to zero spacing stands in for it, with its uncertainty (Roache's
grid convergence index, below).

**Setup.** `validation/scenes/mix1.toml`, lift 0.15 m/s, to 3 s
(`slumpcase.STUDY_END`, where it says why not 17 s; at 47,162 particles a
second of creeping flow would cost an hour). Homogeneous
(`effects = ["gravity", "viscosity"]`): Table 2's aggregates need 20,508
particles to be resolved, so the two coarser counts could not carry them, and
a study whose finer runs alone had aggregates would mix two models. The
observables: t500 and the spread at the runs' end. Quick level: 500, 1,000
and 2,000 particles, the quick set-up of the figure cases
(validation/slumpcase.py: 1 m/s, 0.25 s), where the observable is the spread
at 0.25 s.

**Comparison** (Roache's grid convergence index, the usual procedure for
three or more solutions at a constant refinement ratio r = 1.26). With f1,
f2, f3 the results on the three finest (f3 finest):

- the convergence ratio R = (f3 - f2) / (f2 - f1) classifies the behaviour:
  0 < R < 1 monotone convergence, R < 0 oscillation, R > 1 divergence;
- for monotone convergence, the observed order p = ln(1 / R) / ln r, the
  extrapolated value f_ext = f3 + (f3 - f2) / (r^p - 1), and its uncertainty
  GCI = 1.25 |f3 - f2| / (r^p - 1) (the band in which f_ext lies with about
  95 % confidence);
- otherwise the page reports R and no extrapolation.

An observed order above 2, the order the verification cases observe for this
discretisation (Poiseuille 1.95 and 2.12, the Bingham channel 1.99:
reports/verification/), says the differences are not yet those of the
asymptotic range, where the leading error term alone is left. The
extrapolation then takes p = 2 (Roache's practice of bounding p by the formal
order), which gives the larger, more conservative GCI; the page shows both.

**Tolerances.** None on the observables: the convergence ratio of each is
reported with its class. The one fact checked is of the runs themselves, that
each finished. Whether the paper's resolution is converged is what R and the
GCI say: the paper's result is within its own GCI of f_ext only if
|f3(23,581) - f_ext| is small against it, which the table shows.

**What the runs show** (model revision of 2026-12-18, the four runs to 3 s,
each on one thread beside another run). Resolution does not explain the
distance to the paper's t500 of 2.2 s: at zero spacing this model's Mix 1
reaches 500 mm in about 0.8 s.

| particles | 5,895 | 11,790 | 23,581 | 47,162 |
|---|---|---|---|---|
| spread at 3 s (mm) | 562 | 557 | 542 | 540 |
| t500 (s) | 0.66 | 0.64 | 0.79 | 0.81 |
| wall time to 3 s (s) | 248 | 560 | 1,611 | 4,245 |
| steps | 826 | 986 | 1,114 | 1,403 |

- The spread moves by 2 mm from the paper's 23,581 particles to twice as
  many.
- t500 jumps by 0.16 s between 11,790 and 23,581 particles and then by
  0.015 s, less than the 0.02 s between the spread's samples (it is
  interpolated between them).
- Over the three finest runs both converge monotonically, with observed
  orders of 8.7 and 10.3, far above the 2 of the verification cases: the
  differences are not those of one leading error term (between the three
  coarsest the spread diverges, R = 3, and t500 oscillates), so the page
  bounds the order at 2.
- With it the extrapolated spread at 3 s is 536 mm with a GCI of 4 mm, and
  the paper's resolution is 5.5 mm (1 %) above it; the extrapolated t500 is
  0.83 s with a GCI of 0.03 s, and the paper's resolution is 0.04 s (5 %)
  below it.
- These runs are homogeneous. The Mix 1 figure run at 23,581 particles, which
  carries Table 2's aggregates, touches the circle at 0.64 s and is at 554 mm
  at 3 s (against 0.79 s and 542 mm here), a difference of the same size as
  the jump in t500 between the two middle resolutions.
- Each doubling of the count costs 2.3 to 2.9 times more, the particles times
  a shorter step.
"""
import math

from cases import sweep
from . import slumpcase

FULL = (5895, 11790, 23581, 47162)
QUICK = (500, 1000, 2000)
RATIO = 2 ** (1 / 3)  # spacing ratio between successive runs
SAFETY = 1.25  # Roache's factor of safety for three or more solutions
ORDER_BOUND = 2.0  # the largest order trusted: what the verification cases observe (Poiseuille 1.95-2.12, Bingham channel 1.99)


def RUNS(level):
    if level == "quick":
        base = slumpcase.runs("mix1.toml", level)[1]  # the 1 m/s quick run, whose count is 1,000
        return [sweep.Run(f"mix1-lift1-n{n}", base.scene, base.overrides + (f"resolution.particles={n}",)) for n in QUICK]
    return [slumpcase.study(sweep.Run(f"mix1-lift0.15-n{n}", "mix1.toml", ('effects=["gravity", "viscosity"]', "cone.lift_speed=0.15",
                                                                           f"resolution.particles={n}")), level) for n in FULL]


def extrapolate(f1, f2, f3):
    """Convergence ratio R, and for 0 < R < 1 the observed order p, the order used (p bounded by ORDER_BOUND), f_ext
    and the GCI with the order used; else (R, nan, nan, nan, nan)."""
    if not all(map(math.isfinite, (f1, f2, f3))) or f2 == f1:
        return (math.nan,) * 5
    R = (f3 - f2) / (f2 - f1)
    if not 0.0 < R < 1.0:
        return (R,) + (math.nan,) * 4
    p = math.log(1.0 / R) / math.log(RATIO)
    used = min(p, ORDER_BOUND)
    step = (f3 - f2) / (RATIO ** used - 1.0)
    return R, p, used, f3 + step, SAFETY * abs(step)


def _class(R):
    if not math.isfinite(R):
        return "undefined"
    return "monotone convergence" if 0 < R < 1 else ("oscillation" if R < 0 else "divergence")


def run(level):
    from cases.framework import Result

    res = Result("resolution", level)
    summaries = sweep.results(RUNS(level), level, frames=False)
    slumpcase.note_records(res, summaries)
    t_obs = slumpcase.study_end(level)
    observables = {f"spread at {t_obs:g} s (m)": lambda s: sweep.spread_at(s, t_obs)}
    if level == "full":
        observables["t500 (s)"] = lambda s: s["t500_s"] if s.get("t500_s") is not None else math.nan
    lines = ["| run | particles | spacing (mm) | " + " | ".join(observables) + " | wall time (s) |",
             "|---|---|---|" + "---|" * (len(observables) + 1)]
    for label, s in summaries.items():
        slumpcase.check_finished(res, label, s)
        lines.append(f"| {label} | {s['particles']['fluid']} | {1000 * s['spacing_m']:.2f} | " +
                     " | ".join(f"{f(s):.4g}" for f in observables.values()) + f" | {s['wall_time_s']:.0f} |")
    lines += ["", "| observable | R | behaviour | observed order | order used | extrapolated | GCI |", "|---|---|---|---|---|---|---|"]
    for name, f in observables.items():
        values = [f(s) for s in summaries.values()][-3:]
        R, p, used, ext, gci = extrapolate(*values)
        lines.append(f"| {name} | {R:.3g} | {_class(R)} | {p:.3g} | {used:.3g} | {ext:.4g} | {gci:.2g} |")
        res.check(f"{name}: convergence ratio R of the three finest runs", R)
        res.check(f"{name}: observed order of the three finest runs", p)
        if math.isfinite(ext):
            res.check(f"{name}: extrapolated to zero spacing", ext)
            res.check(f"{name}: grid convergence index (uncertainty of the extrapolation)", gci)
    res.markdown("## Runs and extrapolation\n\n" + "\n".join(lines))
    return res
