"""# Figs. 11-13: the slump flow of Mix 2 (0.5 % steel fibres) at 0.2 s, 3 s and 17 s, both lift speeds

**What it checks.** The slump-flow model with fibres at the paper's
resolution against the paper's Figs. 11-13 and what its section 9.2 says of
them: Mix 2 flowing out of the lifted Abrams cone, its fibres carried by the
flow as pairs of end particles held at their length. With it, what holds of
every slump run, the effect of the lift speed, and the fibres' homogeneity.

**Problem** (section 9.2). Mix 2 (Table 1: tau0 = 200 Pa, eta = 42.1 Pa s,
rho = 2480.7 kg/m^3, 0.5 % of Dramix fibres 30 mm long) at 23,581
particles, 118 fibres as pairs of end particles held at their length (Table
3, section 8), the cone lifted at 0.15 and 1 m/s. Figs. 11, 12 and 13 show
the flow from above and from the side after 0.2 s, 3 s and 17 s, the fibres
drawn as segments.

**Reference** (the paper's text, section 9.2, and Table 1). There is no
closed-form solution: the paper's printed statements and Table 1's
laboratory reading stand in for one.

- t500 = 3 s "matches exactly" the laboratory's (Table 1).
- The fibres "stay homogeneously distributed at all times".
- The lift speed changes the shape at 0.2 s, but the difference in the flow
  diameters at the two rates is negligible.

**Setup.** `validation/scenes/mix2.toml` as it ships: random fill, packed;
the fibres placed at random with both ends inside the cone,
`fibres.constraint = "projection"` (the ends keep the flow's velocity and
the length is restored on positions after every step,
reports/verification/fibre_shear.md). Two runs, `cone.lift_speed` 0.15 and
1 m/s.

- Full level: the scene as it is, to 17 s.
- Quick level: 1,000 particles, 0.25 s, 5 fibres (validation/slumpcase.py).

The runs are shared with `case_results.py`. Pictures by
`validation/render.py` (fibres black).

**Comparison.** What holds of every slump run and the lift-speed effect, as
for Mix 1 (`case_mix1_flow.py`). Homogeneity of the fibres: the distances of
the fibre ends from the axis against the matrix particles', two-sample
Kolmogorov-Smirnov. The placement already thins the ends next to the cone's
wall (both ends must be inside), so what is checked is that the flow does
not segregate them further. The orientation tensor over time and the
out-of-plane angles are reported. t500 against Table 1 is on the results
page.

**Tolerances.**

- As for Mix 1 (`case_mix1_flow.py`): no blow-up; the front never recedes
  by more than 1 mm; the two diameters within EN 12350-8's 50 mm; the faster
  lift ahead at 0.2 s; the two lifts within 50 mm at 17 s.
- The fibres: the KS distance grows from the first frame to the last by at
  most the critical value at the 1 % level (validation/slumpcase.py,
  fibre_checks).

**What the runs show** (model revision 2026-12-18; both lifts to the
paper's 17 s). Lifted at 0.15 m/s, the front first touches the 500 mm
circle at 2.60 s and the diameter reading reaches 500 mm at 2.90 s, where
the paper and the laboratory have t500 = 3 s, with nothing fitted to Mix 2 (the paper's friction and yield stress, Table 1's density
and plastic viscosity). The fibre ends are no more segregated at the end
than at the start, at either lift.

Spread (mm) against time:

| t (s) | 0.15 m/s | 1 m/s | 1 m/s ahead by |
|---|---|---|---|
| 0.2 | 226 | 344 | |
| 3 | 503 | 532 | 29 |
| 5 | 543 | | |
| 7 | | | 21 |
| 10 | 600 | | 16 |
| 12 | | | 12 |
| 15 | | | 7 |
| 17 | 652 | 658 | 6 |

*Lifted at 0.15 m/s:*

- t500. The front first touches the 500 mm circle (EN 12350-8's t500) at
  2.60 s, and the diameter reading reaches 500 mm at 2.90 s: within a tenth
  to four tenths of a second of the paper's 3 s. As for Mix 4
  (`case_mix4_flow.py`), the same model spreads Mix 1 to 500 mm in 0.64 s
  against the paper's 2.2 s, so this is not a model that matches the
  paper's timing across the mixes.
- The spread goes on to 652 mm at 17 s (Fig. 13a; the paper gives no number
  for it), the front still moving at 2.8 mm/s then, towards Table 1's final
  760 mm.
- Against Mix 4, with the same yield stress and a plastic viscosity 1.3
  times as high (54.3 against 42.1 Pa s): Mix 4 is at 540, 600 and 647 mm
  at 5, 10 and 17 s. The two fibre mixes spread alike here, where in the
  laboratory Mix 4 spread 90 mm further (850 against 760 mm).
- At 17 s the layer is 4.1 spacings deep at most, 3.5 at half the front
  radius and 1.8 at 0.9 of it.
- The fibre ends: the KS distance against the matrix fell by 0.10 from
  t = 0 to 3 s (the cone's wall thins them at the start) and by 0.11 to
  17 s.
- The fibres lie flat, A_zz = 0.034 at 3 s and 0.014 at 17 s against the
  isotropic 1/3. In the plane they lean circumferential: A_rr = 0.41 at
  17 s against the 0.49 of fibres isotropic in the plane, the hoop direction
  being the one the spreading stretches (the paper does not quantify the
  orientation).

*Lifted at 1 m/s:*

- The concrete is at 344 mm by 0.2 s against 226 mm, and first touches
  500 mm at 1.44 s, outside Table 1's half second (Mix 4 at 1 m/s: 2.02 s).
- Its lead closes from 29 mm at 3 s (532 against 503 mm) to 6 mm at 17 s
  (658 against 652 mm): the paper's "the effect diminishes after a few
  seconds", here over the whole 17 s rather than a few, where Mix 4's two
  lifts were within a millimetre from 10 s on.
- Its front moves at 2.4 mm/s at 17 s, and its layer is as thick as the
  slower lift's (4.2, 3.5 and 1.8 spacings).
- Its fibres too end flat (A_zz = 0.0062 at 17 s) and no more segregated:
  the KS distance fell by 0.052 from t = 0, the p-value still 0.0006 at
  17 s against 0.15 at the slower lift (its ends started as thin by the
  cone's wall and were not mixed as far).
- In the plane its fibres are isotropic: A_rr = 0.48 at 17 s against 0.50,
  within the standard error of 0.03 of 118 fibres, where the slower lift's
  0.41 is 2.7 of them below.

Cost:

- 0.15 m/s: 1,429 s of wall time to 3 s (1,101 steps, one thread beside
  the 1 m/s run), against the paper's 65 h for 3 s with fibres. To 17 s
  8,842 s (3,202 steps; from 11.0 s on alone on two threads, continued from
  its checkpoint), 79 % of it in the viscous solve, the fibres' projection
  0.65 s.
- 1 m/s: 12,314 s to 17 s (2,941 steps; 86 % in the viscous solve, 3,970
  viscous PCG iterations per step), on one thread beside another run but
  from 9.4 to 10 s and from 14.9 s on, alone on two threads; continued from
  its checkpoint at 8.7, 9.4, 10.0 and 14.9 s.
"""

from . import slumpcase

SCENE = "mix2.toml"
TIMES = (0.2, 3.0, 17.0)  # Figs. 11, 12 and 13
PAPER = [(3.0, 500.0, "paper and Table 1: 500 mm at 3 s")]


def RUNS(level):
    return slumpcase.runs(SCENE, level)


def run(level):
    return slumpcase.figure_case("mix2_flow", SCENE, TIMES, level, paper=PAPER, fibre_set=True)
