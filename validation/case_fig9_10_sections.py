"""# Figs. 9 and 10: Mix 1's coarse aggregates in three diametrical sections after 17 s, with Weibull fits

**What it checks.** That Mix 1's coarse aggregates come out of the flow
unsorted and unsettled, as the paper's Figs. 9 and 10 show, read with the
section statistics of `solver/measure/statistics.py`.

**Problem** (paper section 9.1). "By cutting the simulated slump flow by
diametrical planes (A, B and C ...) after 17 s flow time, the statistics of
the large aggregates (>= 8 mm) along these sections can be investigated".
Fig. 9 shows them in the sections, "with no visible settlement of the larger
aggregates". Fig. 10 shows their histograms along each section, fitted best
by a Weibull distribution and "almost identical along the three
cross-sections".

**Reference.** The paper prints no numbers for these figures; the paste of
the same slab stands in. The aggregates are a random subset of the particles
at the start, so if the flow does not sort them their positions are
distributed as the paste's.

**Setup.** The last frame of Mix 1's slow-lift run (`case_mix1_flow.py`'s,
shared): 17 s at the paper's resolution, Table 2's aggregates of 10 and 8 mm
pooled, as the paper pools those >= 8 mm. It is cut by
`solver/measure/statistics.py`: planes A, B, C through the axis at 0, 60 and
120 degrees from x, slabs 20 mm thick. Quick level: no aggregates (they need
20,508 particles), so the paste alone, in the three sections of the
axisymmetric flow.

**Comparison.** Along each section:

- the distance from the axis r_s = |s| of every aggregate, its histogram and
  a two-parameter Weibull fit (maximum likelihood, loc 0; goodness of fit by
  a KS test with a parametric bootstrap), with the paste of the same slab
  beside it;
- two-sample Kolmogorov-Smirnov of the aggregates against the paste, on r_s
  and on the height above the plate (the "settlement"). Against the paste a
  two-sample test is a permutation test, valid for correlated particle
  positions.

Reported: the Weibull shapes and scales with their goodness of fit, and the
sections against each other (aggregates and paste: the spread's own
asymmetry). The module docstring of `solver/measure/statistics.py` says why
these choices, which the paper does not give.

**Tolerances.** Full level: the smallest of the six p-values (three sections,
r_s and height), Holm-adjusted, at least 0.01: no test rejects at the 1 %
family-wise level. Quick level: the paste's r_s in the three sections must
agree, at the same Holm-adjusted 1 % level.

**What the full level shows** (the first Mix 1 run to 17 s of model revision
2026-12-18; redrawn from its rerun, which repeats it step for step and gives
the same numbers and figure). No settlement and no sorting:

- 162 to 178 aggregates per section;
- none of the six tests against the paste of the same slab rejects (the
  smallest Holm-adjusted p-value 0.99; unadjusted, 0.17 to 0.70);
- the three sections agree with each other (aggregates: p = 1.0 for every
  pair).

The Weibull fits are not good: shape 1.57 to 1.73, and the KS test of the fit
gives p = 0.006 to 0.027, so it rejects at 5 % in all three sections. That is
what a homogeneous layer makes: along a diametrical slab through a layer of
nearly even depth the count per unit r_s is nearly flat out to the front and
falls there, which no Weibull density does. The paper calls the Weibull the
best fit among those it tried and does not say which or how well; here the
histograms are the paste's own, the finding the paper draws from them.
"""
import numpy as np

from solver.measure import statistics
from solver.core.particles import FLUID

from cases import sweep
from . import slumpcase

P_MIN = 0.01  # family-wise level of the homogeneity tests


def RUNS(level):
    return slumpcase.runs("mix1.toml", level)[:1]  # the slow lift, the figure case's run


def run(level):
    import matplotlib.pyplot as plt

    from cases.framework import Result

    res = Result("fig9_10_sections", level)
    (label, summary), = sweep.results(RUNS(level), level).items()
    t, x, a = slumpcase.frame_near(summary, summary["time_s"])
    fluid = a["kind"] == FLUID
    xf, tag = x[fluid], a["tag"][fluid]
    classes = statistics.aggregate_tags(tag)
    lines = [f"{label}, frame at t = {t:.2f} s, {len(classes)} aggregate classes.", ""]
    if len(classes):
        cut = statistics.aggregate_sections(xf, tag)
        p = np.array([[s.vs_paste_radial.ks_pvalue, s.vs_paste_height.ks_pvalue] for s in cut.sections]).ravel()
        res.check("smallest Holm-adjusted KS p-value, aggregates against the paste of the same section (r_s and height, 3 sections)",
                  float(np.min(statistics.holm(p))), P_MIN, op=">=")
        lines += ["| section | aggregates | Weibull shape k | scale (m) | KS p of the fit | KS p vs paste, r_s | KS p vs paste, height |",
                  "|---|---|---|---|---|---|---|"]
        for s in cut.sections:
            f = s.fit
            lines.append(f"| {s.name} | {len(s.radial)} | {f.shape:.3g} +- {f.se_shape:.2g} | {f.scale:.3g} | {f.ks_pvalue:.3g} | "
                         f"{s.vs_paste_radial.ks_pvalue:.3g} | {s.vs_paste_height.ks_pvalue:.3g} |")
            res.check(f"section {s.name}: Weibull shape of the aggregates' r_s", f.shape)
        lines += ["", "Between sections (Holm-adjusted KS p, pairs " + ", ".join("-".join(pr) for pr in cut.between.pairs) + "): "
                  f"aggregates {np.round(cut.between.ks_pvalue_holm, 3).tolist()}, paste {np.round(cut.paste_between.ks_pvalue_holm, 3).tolist()}."]
        panels = cut.sections
    else:  # quick: the paste alone, sections against each other
        cuts = statistics.sections(xf)
        radial = [np.abs(c.s) for c in cuts]
        between = statistics.between_sections(radial)
        res.check("smallest Holm-adjusted KS p-value, the paste's r_s between sections", float(np.nanmin(between.ks_pvalue_holm)), P_MIN,
                  op=">=")
        lines.append("No aggregate classes at this level: the paste's sections, " +
                     ", ".join(f"{n}: {len(r)} particles" for n, r in zip(statistics.SECTION_NAMES, radial)) + ".")
        panels = None
    quick_cuts = None if panels is not None else cuts
    res.markdown("## The sections\n\n" + "\n".join(lines))

    fig, axes = plt.subplots(2, 3, figsize=(12, 6), squeeze=False)
    for k, name in enumerate(statistics.SECTION_NAMES):
        if panels is not None:
            s = panels[k]
            axes[0, k].scatter(s.s, s.height, s=4, c="tab:red")
            axes[1, k].bar(0.5 * (s.edges[1:] + s.edges[:-1]), s.density, width=np.diff(s.edges), color="0.7", label="aggregates")
            rr = np.linspace(1e-4, s.edges[-1], 200)
            axes[1, k].plot(rr, s.fit.pdf(rr), "k-", label=f"Weibull k = {s.fit.shape:.2f}")
            axes[1, k].legend(fontsize=7)
        else:
            c = quick_cuts[k]
            axes[0, k].scatter(c.s, c.height, s=4, c="0.5")
            axes[1, k].hist(np.abs(c.s), bins=statistics.SECTION_BINS, density=True, color="0.7")
        axes[0, k].set_title(f"section {name} ({'aggregates' if panels is not None else 'paste'})", fontsize=9)
        axes[0, k].set_xlabel("s along the section (m)")
        axes[0, k].set_ylabel("height (m)")
        axes[1, k].set_xlabel("distance from the axis r_s (m)")
        axes[1, k].set_ylabel("density (1/m)")
    fig.tight_layout()
    res.figure("fig9_10_sections.png", fig)
    return res
