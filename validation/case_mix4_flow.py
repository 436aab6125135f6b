"""# Figs. 14-16: the slump flow of Mix 4 (2.5 % steel fibres) at 0.2 s, 3 s and 17 s, both lift speeds

**What it checks.** As Mix 2's page (`case_mix2_flow.py`), on the mix with
the most fibres: the slump-flow model with fibres at the paper's resolution
against the paper's Figs. 14-16 and what its section 9.2 says of them; what
holds of every slump run, the effect of the lift speed, and the fibres'
homogeneity.

**Problem** (section 9.2). Mix 4 (Table 1: tau0 = 200 Pa, eta = 54.3 Pa s,
rho = 2381.4 kg/m^3, 2.5 % of Dramix fibres 30 mm long), the mix with the
most fibres: 590 at 23,581 particles, 1,180 end particles (Table 3). Figs.
14, 15 and 16 show it after 0.2 s, 3 s and 17 s at both lift speeds.

**Reference** (the paper's text, section 9.2, and Table 1). There is no
closed-form solution: the paper's statements stand in, the same as for
Mix 2:

- t500 = 3 s, as in the laboratory;
- the fibres homogeneous at all times;
- the lift speed visible at 0.2 s only.

**Setup.** As Mix 2's page (`case_mix2_flow.py`), with
`validation/scenes/mix4.toml`; the quick level has 25 fibres.

**Comparison.** As Mix 2's page (`case_mix2_flow.py`).

**Tolerances.** As Mix 2's page (`case_mix2_flow.py`). With five times
Mix 2's fibres the homogeneity check has five times the ends, and so a KS
critical value sqrt(5) smaller.

**What the runs show** (model revision 2026-12-18; both lift speeds to the
paper's 17 s). Lifted at 0.15 m/s, the front first touches the 500 mm
circle (EN 12350-8's t500) at 2.89 s, and the diameter reading is 497 mm at
3 s, where the paper and the laboratory have t500 = 3 s. Nothing is fitted
to Mix 4. From 10 s on the two lift speeds are within 2 mm. The fibre ends
are no more segregated than at the start, at either lift.

Spread (mm) against time:

| t (s) | 0.15 m/s | 1 m/s |
|---|---|---|
| 0.2 | 220 | 332 |
| 3 | 497 | 522 |
| 5 | 540 | 557 |
| 10 | 600 | 601 |
| 17 | 647 | 648 |

*Lifted at 0.15 m/s:*

- Nothing fitted: the walls have the friction the paper gives for every mix
  (0.55 N s/m per particle, mapped to a traction as in
  solver/effects/friction.py), and the yield stress is the paper's 200 Pa.
- The same model spreads Mix 1 (the same yield stress, a plastic viscosity
  5.6 times lower) to 500 mm in 0.64 s against its 2.2 s (results.md), so
  the agreement here is not a model that matches the paper's timing across
  the mixes.
- The spread goes on to 647 mm at 17 s (Fig. 16a; the paper gives no number
  for it), the front still moving at 2.7 mm/s then, towards Table 1's final
  850 mm.
- At 17 s the layer is 4.4 spacings (27 mm) deep at most, 3.6 at half the
  front radius and 1.8 at 0.9 of it: the outer tenth of the spread is one or
  two particles deep, where a spacing is a third of the layer. The plate's
  bottom particles move vertically at up to 25 mm/s (99th percentile
  5.9 mm/s; 15 and 4.3 mm/s in the second earlier run, below), faster than
  the front (the chatter of reports/validation/mix1_flow.md).
- The fibre ends: the KS distance against the matrix fell by 0.077 from
  t = 0 to 3 s (the cone's wall thins them at the start) and by 0.076 to
  17 s. The fibres lie flat, A_zz = 0.022 at 3 s and 0.0098 at 17 s against
  the isotropic 1/3 (the paper does not quantify it).

*Lifted at 1 m/s:*

- The concrete is at 332 mm by 0.2 s against 220 mm, first touches 500 mm
  at 2.02 s, and spreads 522 mm by 3 s against 497 mm and 557 against
  540 mm at 5 s.
- From 10 s on the two lift speeds are within 2 mm (601 against 600 mm at
  10 s, 648 against 647 mm at 17 s). The paper sees the lift speed at 0.2 s
  only; here it is gone by 10 s.
- At 17 s the fast lift's layer is 4.0 spacings deep at most, 3.6 at half
  the front radius and 1.8 at 0.9 of it, its front moving at 2.6 mm/s, as
  the slow lift's.
- Its fibres lie flatter (A_zz = 0.0094 at 3 s, 0.0050 at 17 s) and are no
  more segregated (the KS distance fell by 0.014 from t = 0 to 3 s and by
  0.020 to 17 s).

**Runs and cost.** Both lift speeds were run again to 17 s and are drawn
here; each repeats two earlier runs.

- 0.15 m/s, drawn here: it repeats the first earlier run step for step
  (3,098 steps, t500 2.89 s, the same bottom-layer speeds) and the second
  (3,108 steps) to within 3.3 mm at every figure time. It took the 3,098
  steps in 2,778 s (341 s to 3 s; 74 % in the viscous solve), alone on the
  two vCPUs with two threads.
- 0.15 m/s, the first earlier run: 1,189 s of wall time to 3 s (998 steps),
  against the paper's 65 h (234,000 s) on one core of 2 GHz, 197 times
  less; the fibres' projection took 1.2 s of it (0.1 %), the viscous solve
  720 s (61 %), the pressure 248 s. To 17 s, 5,895 s (3,098 steps; from
  3.6 s on with the faster viscous PCG of
  benchmarks/journal/2026-12-18-lockstep-product-registers.md, "The lockstep
  product in registers", the same bits), 77 % of it in the viscous solve:
  11.6 Picard iterates and 1,960 PCG iterations a step on average, rising
  from 4 and 110-160 in the first second to 17 and 4,200 after 13 s as the
  flow slows.
- 1 m/s, drawn here: it repeats the first earlier run to the millimetre
  (648 mm at 17 s) and the second, stored to 10.2 s, step for step. Wall
  time: 3,265 s to 17 s (2,920 steps, 75 % in the viscous solve), alone on
  two threads; 6,012 s in the first earlier run. On the same machine as the
  0.15 m/s run drawn here it took its first 1,900 steps in 1,455 s, against
  5,782 s for the same steps in the second earlier run (on how many threads
  and beside what, that record does not say).
"""

from . import slumpcase

SCENE = "mix4.toml"
TIMES = (0.2, 3.0, 17.0)  # Figs. 14, 15 and 16
PAPER = [(3.0, 500.0, "paper and Table 1: 500 mm at 3 s")]


def RUNS(level):
    return slumpcase.runs(SCENE, level)


def run(level):
    return slumpcase.figure_case("mix4_flow", SCENE, TIMES, level, paper=PAPER, fibre_set=True)
