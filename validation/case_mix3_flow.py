"""# Mix 3, which the paper does not simulate: its slump flow at 0.2 s, at 500 mm and at 17 s, both lift speeds

**What it checks.** The slump-flow model on the one mix of Table 1 that the
paper measured but did not simulate. Mix 3 is the fibre-free counterpart of
Mix 4: Eq. (1) gives Mix 4's plastic viscosity from it (`case_table1.py`).
This page is the figure set the paper would have printed for it, and the
worked example of `validation/README.md` (how to add a case). With it, what
holds of every slump run and the effect of the lift speed.

**Problem.** Mix 3 (Table 1: tau0 = 200 Pa, eta = 3.1 Pa s,
rho = 2242.4 kg/m^3, no fibres) in the Abrams cone, the cone lifted at 0.15
and 1 m/s, drawn at Figs. 6-8's times: 0.2 s, the moment the spread reaches
500 mm, and 17 s.

**Reference** (Table 1). The paper has no simulation of Mix 3 and there is
no closed-form solution: Table 1's laboratory readings stand in, t500 =
3 s and a final spread of 910 mm.

**Setup.** `validation/scenes/mix3.toml`: random fill, packed, the paper's
friction, no aggregate particles (the paper resolved Table 2's classes for
Mix 1 only). Two runs, `cone.lift_speed` 0.15 and 1 m/s.

- Full level: to 17 s.
- Quick level: 1,000 particles, 0.25 s.

The runs are shared with `case_results.py`. Until the wall contact was made
unilateral (solver/step/projection.py, `projection.wall_contact`) the quick
runs stopped at 0.2 s: the 1 m/s cone held a lump of this mix by suction,
and after 0.2 s it could blow up.

**Comparison.** What holds of every slump run and the lift-speed effect, as
for Mix 1 (`case_mix1_flow.py`). t500 and the final spread against Table 1
are on the results page.

**Tolerances.** As for Mix 1 (`case_mix1_flow.py`).

**What the runs show** (model revision 2026-12-18; both lifts to 17 s). The
check of the two lifts within 50 mm fails: they are 69 mm apart at 17 s.
t500 is 0.52 s at 0.15 m/s against Table 1's 3 s. The runs repeat earlier
ones, stored to 16.5 and 12.3 s, to the tenth of a millimetre where they
overlap.

Spread (mm) against time:

| t (s) | 0.15 m/s | 1 m/s | apart |
|---|---|---|---|
| 0.2 | 264 | 429 | |
| 0.5 | | 674 | |
| 1 | 545 | 679 | |
| 2.2 | 568 | | |
| 3 | 578 | 691 | 113 |
| 5 | 596 | 705 | |
| 7 | 616 | | 100 |
| 10 | 638 | 729 | 92 |
| 12 | | 737 | 86 |
| 15 | 670 | | |
| 17 | 682 | 751 | 69 |

*Lifted at 0.15 m/s:*

- The front first touches the 500 mm circle at 0.52 s, against Table 1's
  3 s; the spread grows towards Table 1's final 910 mm.
- The front slows as about t^-1/2: 5.3 mm/s radially over 3-4 s, 3.3 over
  9-10 s, 2.4 over 16-17 s (a power of 0.53 between the first and the last;
  0.53 at 1 m/s, 3.4 to 1.5 mm/s).
- Continued so, it would fall below the 1 mm/s of the stop rule
  (`slump.stop_speed`) near 84 s, 5 times the paper's 17 s, at about 872 mm
  (the 1 m/s front near 35 s, at about 794 mm). This is an extrapolation,
  not a result: a yield stress stops a layer at a finite depth, and the
  layer at the front is under two spacings deep.
- Against Mix 1 at the same lift (results.md), which touches the circle at
  0.64 s and is at 554 mm at 3 s and 671 mm at 17 s: Mix 3, with a plastic
  viscosity 3.2 times lower (3.1 against 9.77 Pa s), the same yield stress
  and a density 9 % lower, runs a little ahead of it. In the laboratory the
  order is the other way round (t500 3 s against 2.2 s, Table 1). So with
  one yield stress for every mix (the paper's 200 Pa) Table 1's plastic
  viscosities do not give Table 1's order of t500 here; the paper, which did
  not simulate Mix 3, does not say which of its parameters would.

*Lifted at 1 m/s:*

- The cone clears the 0.3 m column in 0.3 s, about its free-fall time
  (0.25 s), and the column falls free: 429 mm at 0.2 s against 264 mm, the
  circle touched at 0.24 s, 674 mm by 0.5 s, and then little more growth.
- The two lifts are 113 mm apart at 3 s, outside the 50 mm that the
  lift-speed check allows (EN 12350-8 repeats a test whose two diameters
  differ by more; Mix 4's two lifts are about 25 mm apart then; Mix 1's were
  109 mm apart at 1 s, 621 against 512 mm). The gap closes to 69 mm at 17 s,
  at 3.4 mm/s over the last five seconds, which would bring it under 50 mm
  near 22 s (Mix 1's gap stopped closing at about 68 mm). The check fails.
- The fast lift's layer is thin against the spacing: at 3 s 3.0 spacings
  (18 mm) deep at most and 2.2 at 0.9 of the front radius, where the slow
  lift's is 5.5 and 2.5. So from 0.5 s on the 1 m/s spread moves as a layer
  two or three particles deep (2.7 and 1.5 at 17 s; the slow lift's 3.9 and
  1.7).

Cost:

| | 0.15 m/s | 1 m/s |
|---|---|---|
| wall time to 17 s | 7,748 s (3,229 steps) | 8,733 s (3,121 steps) |
| in the viscous solve | 86 % | 88 % |
| wall time to 3 s | 2,024 s (1,116 steps) | 845 s (1,019 steps) |

The viscous PCG took about 10,000 iterations a step near 17 s, 19,300 at
most, against 1,600-1,800 at 2 s. The 0.15 m/s run ran on two threads to
2.1 s, beside a clean-clone CI for most of that, and on one thread beside
the 1 m/s run from there. The 1 m/s run ran on one thread, beside the other
run, then Mix 1's run to stop and a clean-clone CI for its first 115
minutes, and alone for the rest.
"""

from . import slumpcase

SCENE = "mix3.toml"
TIMES = (0.2, "t500", 17.0)  # the times of Figs. 6-8
PAPER = [(3.0, 500.0, "Table 1: 500 mm at 3 s")]


def RUNS(level):
    return slumpcase.runs(SCENE, level)


def run(level):
    return slumpcase.figure_case("mix3_flow", SCENE, TIMES, level, paper=PAPER)
