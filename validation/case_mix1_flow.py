"""# Figs. 6-8: the slump flow of Mix 1 at 0.2 s, at 500 mm and at 17 s, both lift speeds

**What it checks.** The slump-flow model at the paper's resolution against
the paper's Figs. 6-8 and what its section 9.1 says of them: Mix 1 flowing
out of the lifted Abrams cone, on the paper's friction of cone and plate,
with Table 2's coarse aggregates as particles of their own. With it, what
holds of every slump run (no blow-up, a front that never recedes, two
diameters that agree) and the effect of the lift speed.

**Problem** (section 9.1). Mix 1 (Table 1: tau0 = 200 Pa, eta = 9.77 Pa s,
rho = 2454 kg/m^3) in the Abrams cone at 23,581 particles, its coarse
aggregates of 10 and 8 mm as particles of their own (Table 2), the cone
lifted at 0.15 and at 1 m/s. Figs. 6, 7 and 8 show the flow from above and
from the side, the aggregates coloured by size:

- Fig. 6: after 0.2 s;
- Fig. 7: when the spread reaches 500 mm;
- Fig. 8: after 17 s.

**Reference** (the paper's text, section 9.1, and Table 1). There is no
closed-form solution: the paper's printed statements and Table 1's
laboratory readings stand in for one.

- The spread reached 500 mm in 2.2 s, "exactly as in the slump cone test in
  the laboratory" (Table 1: t500 = 2.2 s, final spread 805 mm).
- The faster lift gives a slightly larger diameter at 0.2 s, an effect that
  fades after a few seconds.
- After 17 s the spread is "just over 600 mm" and still moving.
- The aggregates stay homogeneously distributed at all times.

**Setup.** `validation/scenes/mix1.toml` as it ships: the paper's particle
count, drawn at random and packed, Table 2's aggregates, friction on cone
and plate, no velocity smoothing (the paper's runs used Eq. (21);
`reports/verification/velocity_smoothing.md` says what it changes). Two
runs, `cone.lift_speed` = 0.15 and 1 m/s.

- Full level: the scene as it is, to 17 s.
- Quick level: 1,000 particles, 0.25 s, no aggregates (validation/slumpcase.py).

No constant is tuned to these numbers: the friction coefficient is the
paper's (walls.friction_coefficient, reports/validation/ and
`reports/verification/wall_friction.md` for how 0.55 N s/m maps to it). The
runs are shared with the results table (`case_results.py`) through the
sweep (`cases/sweep.py`). The pictures are drawn by `validation/render.py`
(paste translucent grey, 10 mm red, 8 mm blue; the circle is the plate's
500 mm mark).

**Comparison.** The front is the mean front radius over 5-degree sectors,
read as a diameter. The EN 12350-8 reading is reported, not checked: its
second diameter is taken at 90 degrees to the largest, and when that
direction turns it can jump down with no concrete moving back (at the
paper's resolution, 0.15 m/s, 2.42 s: 1.4 mm; validation/slumpcase.py). The
two lifts are compared at 0.2 s and at 17 s. t500 and the spread at 17 s
against the paper and Table 1 are compared, for all four mixes at once, on
the results page (`case_results.py`), which uses these same runs.

**Tolerances.**

| quantity | tolerance | why |
|---|---|---|
| each run finishes | no blow-up | |
| the front never recedes (the mean front radius over 5-degree sectors, as a diameter) | by 1 mm | concrete that touched the plate stays; read to a tenth of EN 12350-8's 10 mm step (a front particle settles by a fraction of a millimetre: 0.30 mm, 0.02 spacing, in a 2,000-particle trial) |
| the two perpendicular diameters differ by | at most 50 mm | EN 12350-8 repeats a test whose two diameters differ by more |
| spread at 0.2 s, 1 m/s against 0.15 m/s | larger | the paper's text (section 9.1) |
| spread at 17 s, 1 m/s against 0.15 m/s | within 50 mm | "the effect diminishes after a few seconds"; the EN reading's bound |

**What the full level shows** (model revision 2026-12-18, the paper's
resolution). At 1 m/s the check of the two lifts within 50 mm at 17 s fails
(68 mm), and so does the check that the mean front never recedes by 1 mm
(1.24 mm, a measurement's artefact, below). At 0.15 m/s the spread is
**671 mm at 17 s**, against the paper's "just over 600 mm", the front still
moving at 2.7 mm/s.

Spread (mm) against time, with the closed-form plug sliding on the paper's
friction (`case_final_spread.py`, which has no inertial collapse):

| t (s) | 0.15 m/s | 1 m/s | 1 m/s ahead by | plug | 0.15 m/s ahead of the plug by |
|---|---|---|---|---|---|
| 0.2 | 251 | 407 | | | |
| 0.5 | | 615 | | | |
| 1 | 512 | 621 | 108 | | |
| 2.2 | 541 | | | 461 | 80 |
| 3 | 554 | | 83 | | |
| 5 | 582 | | | | |
| 10 | 628 | | 69 | 594 | 34 |
| 17 | **671** | **738** | **68** | 649 | 22 |

- *t500 at 0.15 m/s.* The concrete first touches the 500 mm circle at
  0.64 s and the diameter reading reaches 500 mm at 0.69 s, against the
  paper's 2.2 s. The results page says why: the collapse is gravity against
  inertia, and the paper's smoothing, Eq. (21), which this scene leaves out,
  slows it.
- *17 s at 0.15 m/s.* The excess is what is left of the fast start. The run
  leads the plug by 80, 34 and 22 mm at 2.2, 10 and 17 s, a lead that
  shrinks as the sliding plug forgets its start; and that plug is itself
  49 mm past the paper's 600 mm at 17 s.
- *1 m/s.* The column collapsed much faster: 407 mm at 0.2 s against
  251 mm, the circle touched at 0.26 s, 615 mm at 0.5 s, 621 mm at 1 s
  against 512 mm (the paper: "a slightly larger flow diameter" at 0.2 s). At
  1 m/s the cone clears the concrete's 0.3 m in 0.3 s, about the free-fall
  time of the column (0.25 s), so the column falls free; at 0.15 m/s the
  cone takes 2 s and lets it out from below.
- *The lead of the fast lift does not fade* as the paper says it does: 108,
  83, 69 and 68 mm at 1, 3, 10 and 17 s (738 against 671 mm). From 10 s on
  it holds, both diameters growing at 5.2-5.3 mm/s over the last second,
  though the fast lift's layer is the thinner (at 17 s 19.9 mm deep at most
  and 17.3 mm at half the front radius, against 23.2 and 20.5 mm). A free
  fall in the first second puts the concrete 100 mm further out, and the
  creep that follows on the paper's friction does not give it back in 16 s.
- *The fast lift's front* is the more lobed (perpendicular diameters 758 and
  718 mm at 17 s). It paused once, from 14.3 to 14.8 s, before moving on at
  2 mm/s: a pause, not a stop (solver/measure/slump.py; the results page).
- *The recession of 1.24 mm* (between 14.74 and 14.76 s), in the same
  event, is the measurement's. The tip of a lobe, one particle 384 mm from
  the axis and 34 mm ahead of the mean front, lay at 154.99 degrees at
  14.7 s and at 155.01 degrees at 14.8 s, 0.5 mm further out, on the edge
  between two of the 72 five-degree sectors. It crossed into the sector
  whose front was already as far out, and the one it left fell back 47 mm
  to its next particle, 0.66 mm on the mean radius of the 72. A front read
  as a per-sector maximum jumps so whenever a lobe's tip crosses a sector
  edge; the check is kept as declared, and fails on it.

Runs and cost:

- 0.15 m/s, the run drawn here, recorded in `reports/validation/runs/full/`:
  3,213 steps in 3,914 s on two threads, beside the test suite at the lowest
  priority; 81 % of it in the viscous solve (10.1 million viscous PCG
  iterations, 3,130 a step on average). It repeats an earlier run step for step (3,213
  steps) and another to within 1.2 mm at every figure time.
- 0.15 m/s, that earlier run: 7,388 s of wall time to 17 s (3,213 steps;
  80 % of it in the viscous solve), 657 s of them to the paper's 2.2 s with
  nothing else on the machine (the paper: 40 h).
- 1 m/s, run afresh to 17 s: 3,086 steps in 5,611 s alone on two threads,
  89 % of it in the viscous solve (6,760 viscous PCG iterations a step). Its
  earlier run was stored to 1.4 s only and kept no record.

**The layer against the spacing.** The cone's 5.5 litres spread to 600 mm
make a layer 19 mm thick on average, three of the paper's 6.15 mm spacings;
the table below the spread gives its largest height and its height towards
the front. The thin outer part is where the discretisation shows. In an
earlier paper-resolution run at 0.15 m/s (plain Picard), at 7.0 s:

- the layer was 4.1 to 4.6 spacings thick from the axis to half the front
  radius, 2.1 at 0.9 of it;
- of the 5,590 particles on the plate (z < r0) more than three spacings
  inside the front, 423 were free-surface particles (p = 0), at 0.258 m from
  the axis on average, half of them with no concrete above them within 1.6
  spacings;
- the bottom layers chatter: vertical speeds of up to 44 mm/s alternating
  in sign from step to step, where the front moved at 4.9 mm/s.

The chatter moves no concrete outwards. But vertical motion is half of the
kinetic energy of that flow (the bottom layer's alone a fifth), whose motion
should be nearly horizontal, and it is the largest speed in the run's log.

**What drives the chatter.** Not mainly the free-surface particles: from
the checkpoint at 10.1 s, of the 81 to 120 particles within 1.5 spacings of
the plate moving vertically faster than 10 mm/s in four steps, 17 to 20 had
p = 0. It goes with the density relaxation of the pressure equation
(solver/step/projection.py, "Density invariance"). In the 5,000-particle run
(`slumpcase.COARSE_MIX1`) at 1.4 s:

| variant | particles near the plate faster than 5 mm/s vertically | spread at 1.5 s |
|---|---|---|
| the model (with the relaxation) | 320 to 552 | 495 mm |
| without the relaxation | 1 to 5 | 490 mm, the layer packed closer to the plate (1,294 particles below 0.75 spacings against 1,086) |

How it drives it is not settled. In the creeping flow the force criterion
sets both the step and the relaxation time (0.25 sqrt(h / g)), so each step
asks the pressure to undo the whole kernel-sum error. But:

- relaxing over at least 4 steps did not calm it (613 to 704 particles);
- over 10 steps halved it;
- a weaker relaxation (gamma = 0.3) made it worse (648 to 807);
- stopping free-surface particles that move into a wall within a spacing of
  it also halved it, but moved the spread at 1.5 s to 514 mm.

None of these is in the model: each changes it, and the run without the
chatter (no relaxation) spread 5 mm less at the coarse resolution, little
beside what the choice among them moves.
"""

from . import slumpcase

SCENE = "mix1.toml"
TIMES = (0.2, "t500", 17.0)  # Figs. 6, 7 and 8
PAPER = [(2.2, 500.0, "paper and Table 1: 500 mm at 2.2 s"), (17.0, 600.0, "paper: just over 600 mm")]


def RUNS(level):
    return slumpcase.runs(SCENE, level)


def run(level):
    return slumpcase.figure_case("mix1_flow", SCENE, TIMES, level, paper=PAPER)
