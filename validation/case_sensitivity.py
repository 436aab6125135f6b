"""# Sensitivity: t500, the spread and the concrete the cone carries up, against the wall friction and the wall condition

**What it checks.** How much of what the slump runs show is the wall. Mix 1's
t500, its spread and the concrete the lifted cone carries up are measured
against the wall friction coefficient (the friction walls,
solver/effects/friction.py) and against the wall condition (no-slip and
free-slip walls; the wall contact of solver/step/boundaries.py and
solver/step/projection.py).

**Problem.** The paper fitted one parameter. "The only free variable that we
altered in the simulation to get this exact fit" of Mix 1's t500 was the
dynamic coefficient of friction of the cone and the plate, c_f = 0.55 N s/m
per particle (section 9.1). Read as a traction per unit slip velocity
(`walls.friction_coefficient`, reports/verification/wall_friction.md) it is
1.45e4 Pa s/m: a traction of 14.5 kPa at a slip of 1 m/s, against the 7.2 kPa
that the concrete's whole height weighs (rho g H). In the continuum a slip
law sets the traction, c times the slip, equal to the fluid's own shear
stress at the wall; no-slip is its limit c -> infinity. The solver's law puts
the traction in series with the no-slip viscous stress per pair of particles,
the Robin ghost of the Navier condition:

- where the slip length mu / c is below a spacing (yielded concrete: eta / c =
  0.67 mm, a tenth of the paper's spacing) the wall is the no-slip wall;
- where it is far above (an unyielded plug, mu = eta + m tau0) it is the
  traction.

**Reference.** No closed form gives t500 or the spread against the friction.
Two limits stand in:

- free-slip walls: nothing but the pressure acts on the concrete from the
  cone, and a cone lifted from a conical wall that widens downwards moves
  away from the concrete, so it carries none up (a bound);
- no-slip walls: nothing slides, and the yield stress alone must stop the
  spread where Roussel & Coussot's pancake on a no-slip plate ends (461 mm
  for Mix 1, `case_final_spread.py`; the closed form is thin-layer and
  neglects inertia and the front's rim).

**Setup.** Mix 1 (`validation/scenes/mix1.toml`), with on both walls:

- the paper's c_f (the figure cases' run, shared);
- the paper's c_f times 0.1 and times 10;
- no-slip;
- free-slip, on a 1.5 m plate (without friction the concrete runs further
  than the 1 m plate).

Full level: the paper's resolution, the slow lift (0.15 m/s), to 3 s
(`slumpcase.STUDY_END`: why not 17 s is said there). The run with the
paper's friction is the figure case's, to 17 s, read at 3 s. Quick level
(make test): the paper's friction and free-slip only; 1,000 particles, the
fast lift (1 m/s), 0.25 s, where the cone's pull shows within the time a test
can run (validation/slumpcase.py for the rest of the quick set-up); the
free-slip run on a 1 m plate.

**Comparison.** From the summary:

- t500 (EN 12350-8's first touch);
- the time at which the diameter reading reaches 500 mm (the paper's
  wording, `slumpcase.diameter_time`);
- the spread at the study's end (3 s; the quick runs' 0.25 s).

From the frame then: the fraction of the concrete above the cone's initial
top (z > H = 0.3 m, where no concrete was at the start) and the highest
concrete particle. The rest is reported: which way, and how far, the wall
moves the results.

**Tolerances.**

- Free-slip walls: no concrete rises above the cone's initial top by more
  than a spacing (the fill's own noise). It is read at the study's end or,
  for a run whose concrete left the plate before it, at its last frame. At
  the full level this check fails (below: a defect of the wall contact, not
  concrete that the cone lifted).
- No-slip walls: the spread at 3 s within EN 12350-8's 50 mm of the pancake's
  461 mm (the margin for a closed form that is thin-layer and neglects
  inertia and the front's rim).

**What the full level shows.** The friction sets where the fast phase ends
and how fast the spread goes on from there, and t500 little. The runs: the
paper's resolution and lift speed, to 3 s; a tenth and ten times the
paper's friction and both walls no-slip beside the figure run, read at 3 s
of its 17; all on the wall revision (solver/step/boundaries.py: the
kinematic condition moved out of the friction effect, after all the step's
velocity corrections, and onto every wall), two at a time on one thread
each. Free-slip walls run until the concrete leaves the plate (below). In
brackets the earlier runs, which came before that revision and before the
two Picard commits just before it. Each of the four was run once more, in a
store that had lost them, and repeated every number of the page (t500, the
500 mm times, the spreads to the millimetre, the free-slip run's end at
0.468626 s on the same particle).

| walls | EN t500 (s) | 500 mm diameter at (s) | spread at 0.8 s | at 2 s | at 3 s (mm) |
|---|---|---|---|---|---|
| a tenth of the paper's friction | 0.51 (0.51) | 0.52 (0.52) | 611 (586) | 737 (743) | 777 (845) |
| the paper's friction (the figure run) | 0.64 (0.66) | 0.69 (0.75) | 505 (502) | 537 (536) | 554 (552) |
| ten times it | 0.62 (0.58) | 0.92 (0.87) | 497 (497) | 513 (514) | 525 (524) |
| both no-slip | 0.70 (never) | never (never) | 494 (486) | 494 (486) | 494 (487) |

- Across two decades of the friction EN's t500 moves between 0.51 and
  0.64 s, not in order, while the spread at 3 s moves from 777 to 525 mm.
- Ten times the friction does not delay t500. The front is rougher in the
  fast spread (a mean roughness of 4.5 against 3.5 mm from 0.4 to 0.8 s; 4.4
  against 3.8 in the earlier runs) and a tongue of it reaches the circle
  first, while the diameter reading reaches 500 mm at 0.92 s against 0.69 s.
- At the paper's friction and at ten times it the fast spread ends near
  500 mm (505 and 497 mm at 0.8 s). The spread then creeps, to 554 and
  525 mm by 3 s.
- At a tenth of it there is no such end. The slip length eta / c is then
  6.7 mm, about a spacing, and the yielded concrete slides on the plate. At
  3 s it is at 777 mm and still spreading (Table 1's final spread of the
  laboratory test is 805 mm).
- With both walls no-slip, the limit of infinite friction, the spread stops
  by 0.8 s, at 494 mm (487 mm before the wall revision), and the diameter
  reading never reaches 500 mm. A tongue of its front touches the circle at
  0.70 s, EN's t500 (Roussel & Coussot's pancake on a no-slip plate:
  461 mm).

A t500 of 2.2 s would need the fast phase to end just short of 500 mm, with
the creep then taking 1.5 s to close the gap: a friction fitted to the end
of the fast phase, not a property the flow shows over a range of frictions.

In the four runs with friction or no-slip walls no concrete is above 0.3 m
in any frame to 2 s, when the cone is taken away (frames 0.1 s apart). On
the wall revision the no-slip run has no concrete particle below the plate's
surface at 3 s (117 before, 23 of them deeper than 1 mm), its lowest
particle 2.9 mm above it (2.7 mm in the figure run), and it stops 7 mm
wider, at 494 mm.

**The wall revision against the earlier runs.** Where the wall holds the
concrete (the paper's friction and more, no-slip) the rerun moves the spread
by 1 to 8 mm and the times by up to 0.06 s; the no-slip front, which stopped
short of the circle before, now touches it with a tongue. At a tenth of the
friction it moves the late spread: 777 mm at 3 s against 845, the diameter
growing by 34 mm/s then against 100. There the slip length is about a
spacing and the bottom layer slides, and it is that layer the kinematic
condition acts on. It is the revision that moves it, not the Picard commits
before it. The code just before the revision (007f0d7, the Picard commits
in), run again to 2.1 s:

- gives the earlier run's 586 and 743 mm at 0.8 and 2 s, and 646 mm at
  1.5 s (611, 737 and 686 on the revision), t500 0.51 s as both;
- from 1.5 to 2 s surges by 97 mm (51 on the revision), and at 2.1 s still
  grows by 150 mm/s (30).

Neither run holds a particle below the plate (the lowest 1.9 mm above it at
0.8 s). Beyond r = 0.15 m the sheet's radial speed is the same in both
(0.04 m/s in its bottom 12 mm at 0.8 s, 0.02 m/s at 1.5 s). But before the
revision its bottom 12 mm rose at 0.8 s (mean vertical velocity +1 to
+2 mm/s) and its bottom 50 mm at 1.5 s (+3 mm/s), where on the revision every
layer settles (-2 to -8 mm/s at 0.8 s, -2 to -4 at 1.5 s) as a spreading
sheet thins. What in the move of the condition to the end of the step turns
the one into the other is not pinned down.

**Free-slip walls at the full level.** Every wall now holds the fluid out
whatever its condition (solver/step/boundaries.py). The free-slip run, with
the values before the wall revision in brackets:

- no particle below the plate's surface at 0.1, 0.2 and 0.3 s (652 at 0.3 s);
- its fastest particle at 2.3 m/s (7.8; the free fall from the cone's top
  gives 2.4);
- the CFL step at 0.3 s 0.27 ms (0.14);
- it first touches 500 mm at 0.21 s (0.19) and spreads 627 mm by 0.3 s.

At 0.27 ms a step it would take about 2.5 h to 3 s, and it is stopped at
0.3 s again. Run on (one thread, 1,597 s; 754 s on an AMD EPYC host) it
spreads 850 mm by 0.4 s. At 0.469 s (step 1,523) concrete first lies beyond
the 1.5 m plate's edge, a particle ahead of the front at (x, y) =
(-0.750, 0.564) m: the run ends there, the slump-flow test over
(solver/run/runner.py: EN 12350-8's plate must hold the spread). Before that
rule, the run went on to 1,072 mm at 0.5 s and stopped at 0.507 s as blown
up, when that particle left the domain. The plate is too small for a spread
that grows at about 2 m/s in diameter; a plate that held it to 3 s would be
some metres wide, with millions of dummy particles at this spacing, so the
free-slip limit is read here to 0.47 s.

Before the wall revision free-slip walls let the concrete into the plate. By
0.3 s the fastest particle moved at 7.8 m/s (the free fall from the cone's
top gives 2.4 m/s), and the CFL step was 0.14 ms, some 20,000 steps to 3 s.
The fast particles were inside the plate: at 0.3 s, 652 concrete particles
were below its surface, 62 of them deeper than 3 mm (the first dummy layer,
half a spacing down), the four fastest at 2.4 to 7.8 m/s. The friction walls'
impermeability then belonged to the friction effect, so a free-slip or
no-slip wall had the projection's contact alone: the no-slip run at 3 s had
117 particles below the surface, 23 deeper than 1 mm, at rest; the run at a
tenth of the friction none.

**Why the free-slip check fails.** At the run's last frame (0.4 s) one
concrete particle is 64 mm (10.4 spacings) above the cone's initial top. It
is not concrete that the cone lifted. That particle (pid 2896):

- started at the bottom of the cone next to its wall;
- was squeezed out under the lifting cone's lower edge by 0.1 s (r =
  0.11 m, 3 mm above the plate);
- by 0.2 s was inside the cone's dummy layers (r = 0.083 m, where at its
  height they span 0.077 to 0.097 m);
- rose through them at 0.9-1.0 m/s, unslowed by gravity, with no fluid
  neighbour from 0.3 s on, out over the cone's top at 0.4 s.

What carries its weight was measured by stepping on from the run's last
checkpoint (0.4 s; three steps of 0.27 ms, a one-off script, not
committed). It is a free-surface particle at P = 0, its 23 or 24 neighbours
all the cone's dummies. Their weight takes 2.645e-3 m/s off its vertical
velocity a step, while the projection gives 2.653e-3 m/s back. Split into
the two terms of the ghost pressure (solver/step/projection.py, `_ghost`):

- the tangential continuation gives 2.595e-3 m/s of it, within 1 % of
  gravity's component along the cone's wall there;
- the normal term gives 5.8e-5 m/s, holding its normal velocity to the
  wall's (-0.025 m/s, both).

For a row next to a free surface the continued gradient is the hydrostatic
rho g, the pressure gradient of concrete resting against a wall. A lone
particle at P = 0 has no concrete above it, yet inside a full support of
dummies the corrected gradient of that continuation is rho g along the wall
exactly. So gravity along the wall is cancelled and the particle keeps the
0.9 m/s it had, while the cone rises at 0.15 m/s. A fluid particle that
enters a moving wall's dummy layers through their open end is not pushed
back out: a defect of the wall contact (solver/step/boundaries.py,
solver/step/projection.py's ghost continuation), found here and not fixed (a
fix changes the model revision, and so every stored run).

**The exploratory runs, and what changed the friction law.** With the
friction as a traction alone, spread over the kernel support next to the
wall (the earlier solver/effects/friction.py), the paper's coefficient pulled
more concrete up than a no-slip cone, which a slip law cannot do in the
continuum (see Problem). The discrete traction acted on a kernel-deep layer
besides its viscous exchange with the dummy layers, so that layer moved with
the cone:

- at the quick size 37.5 % of the concrete ended above the cone's initial
  top (20 % with no-slip walls);
- at 5,000 particles and 0.15 m/s, 36 % of it was above 0.1 m at 0.4 s (27 %
  no-slip);
- at the paper's resolution 23 % at 0.6 s, a sleeve 4 cm thick inside the
  cone from which drops fell at 1.7 m/s and set the CFL step (0.36 ms; the
  second headline attempt, benchmarks/journal/2026-12-15-headline-runs.md).

The share fell with the spacing (37 to 23 % from 5,000 to 23,581 particles,
the spacings' ratio). The same defect showed in a Couette flow over a stiff
friction plate, a dead layer 1.2 spacings deep
(reports/verification/wall_friction.md). The law given under Problem replaced it.

With that law (exploratory runs, Mix 1; the quick ones before friction walls
were made impermeable, now solver/step/boundaries.py):

| run | walls | concrete above the cone's top at 0.25 s | spread at 0.25 s |
|---|---|---|---|
| quick, 1,000 particles, 1 m/s | the paper's friction | 18.6 % | 419 mm |
| | a tenth of it | 0.3 % | 459 mm |
| | ten times it | 19.8 % | 417 mm |
| | no-slip | 20 % | 411 mm |
| | free-slip | 0 | 545 mm at 0.19 s |

At 5,000 particles, 0.15 m/s (`slumpcase.COARSE_MIX1`, the plate and the
cone with the paper's friction, impermeable), the concrete above 0.1 m at
0.4, 0.6 and 1 s is 26.7, 17.1 and 16.2 % of it (with the old law's no-slip
cone: 27, 21, 20 %; free-slip cone: none). The spread at 1 s is 434 mm
(no-slip cone 392, free-slip cone 448), in 602 steps. The CFL step still
falls to 0.4 ms once: drops fall from the concrete the cone holds; mean
1.66 ms. Before the impermeability a ring of the bottom layer of that run
sank 12 mm into the plate by 1 s. At this mapping the paper's coefficient
sits at the knee between the two regimes: ten times it changes almost
nothing (the wall is then no-slip for the yielded concrete), a tenth of it
lets nearly all the concrete leave the cone. The full level measures the
same at the paper's resolution and lift speed, to 3 s (above).

Those runs had the bilateral wall contact, whose receding walls pull
(solver/step/projection.py): most of the concrete they carried was held by
suction, not by friction. With the unilateral contact the quick run with the
paper's friction carries none above the cone's top at 0.25 s (against
18.6 %; spread 366 mm), and the 5,000-particle run spreads to 499 mm at 1 s
(t500 0.72 s) against 441 mm with the bilateral contact on the same code.
What was left of the cone's hold was friction across the pairs the contact
had released: a wall out of contact now exerts none
(solver/step/simulation.py, `Context.detached`). The quick run then spreads
to 463 mm at 0.25 s, its highest concrete 0.049 m above the plate against
0.187 m, and free-slip walls give 503 mm; the 5,000-particle run reaches
496 mm at 1 s, with t500 0.88 s, in 479 steps against 558.
"""
import numpy as np

from solver.core.particles import FLUID

from cases import sweep
from . import slumpcase
from .case_final_spread import cone_volume, yield_radius

FACTORS = (0.1, 10.0)  # times the paper's coefficient (1 is the figure case's run)
CONDITIONS = ("no-slip", "free-slip")
HEIGHT = 0.3  # m, the cone's height
FREE_SLIP_PLATE = {"quick": 1.0, "full": 1.5}  # m: the quick run left the quick set's 0.5 m plate at 0.19 s


def _base(level):
    """The paper's-friction run this page varies: Mix 1 at the level's lift speed (a figure case's run)."""
    slow, fast = slumpcase.runs("mix1.toml", level)
    return fast if level == "quick" else slow


def RUNS(level):
    from solver import scene as scenes

    base = _base(level)
    paper = scenes.load(sweep.SCENES / base.scene, list(base.overrides))["wall"][0]["friction_coefficient"]
    # Free-slip walls let the concrete run fast and far: a plate large enough that it stays on it.
    free = sweep.Run(f"{base.label}-free-slip", base.scene, base.overrides + (
        "walls.base=free-slip", "walls.cone=free-slip", f"plate.size={FREE_SLIP_PLATE[level]:g}"))
    if level == "quick":  # the check, and its reference; the other variants cost a make test too much
        return [base, free]
    runs = [free, sweep.Run(f"{base.label}-no-slip", base.scene, base.overrides + ("walls.base=no-slip", "walls.cone=no-slip"))]
    for f in FACTORS:
        runs.append(sweep.Run(f"{base.label}-friction{f:g}x", base.scene, base.overrides + (f"walls.friction_coefficient={f * paper:.6g}",)))
    return [base] + [slumpcase.study(r, level) for r in runs]


def lifted(summary, t):
    """Fraction of the concrete above the cone's initial top, and the highest concrete particle (m), at the frame nearest t (s)."""
    _, x, a = slumpcase.frame_near(summary, t)
    z = x[a["kind"] == FLUID, 2]
    return float(np.mean(z > HEIGHT)), float(z.max())


def cone_let_go(res, label, summary, top, when=""):
    """A free-slip cone holds no concrete: none rises with it by more than a spacing above its initial top (``top``,
    the highest concrete particle, m)."""
    res.check(f"{label}: highest concrete particle above the cone's initial top{when} (spacings)",
              (top - HEIGHT) / summary["spacing_m"], 1.0)


def run(level):
    from cases.framework import Result

    res = Result("sensitivity", level)
    summaries = slumpcase.stored_results(res, RUNS(level), level)
    end = slumpcase.study_end(level)
    lines = [f"| run | walls | c_f (Pa s/m) | simulated to (s) | t500 (s) | 500 mm diameter at (s) | spread at {end:g} s (mm) | concrete above 0.3 m | "
             "highest concrete (m) |",
             "|---|---|---|---|---|---|---|---|---|"]
    for label, s in summaries.items():
        w = s["scene"]["wall"]
        t5 = s.get("t500_s")
        slumpcase.check_finished(res, label, s)  # one that blew up before the study's end shows no values there
        cells = "— | — | —"
        if s["time_s"] >= end - 1e-9:  # short of it: stopped early, or unfinished (--stored); its t500 holds once reached
            frac, top = lifted(s, end)
            cells = f"{1000 * sweep.spread_at(s, end):.0f} | {frac:.3f} | {top:.3f}"
            res.check(f"{label}: fraction of the concrete above the cone's initial top at t = {end:g} s", frac)
            if w[1]["condition"] == "free-slip":
                cone_let_go(res, label, s, top)
            if w[0]["condition"] == w[1]["condition"] == "no-slip":
                m = s["scene"]["material"]
                held = 2.0 * yield_radius(m["yield_stress"], m["density"], cone_volume(s["scene"]))
                res.check(f"{label}: abs(spread at {end:g} s minus the yield pancake's on a no-slip plate, {1000 * held:.0f} mm) (m)",
                          abs(sweep.spread_at(s, end) - held), slumpcase.EN_DIAMETERS)
        elif s.get("left_plate") and w[1]["condition"] == "free-slip":
            # ended when its concrete ran off the plate (solver/run/runner.py): what the cone did to it is read at its last frame
            last = s["diagnostics"][-1]["time_s"]
            cone_let_go(res, label, s, lifted(s, last)[1], f" at its last frame, t = {last:.2f} s")
        friction = w[0]["condition"] == "friction"  # the coefficient acts on friction walls only
        lines.append(f"| {label} | base {w[0]['condition']}, cone {w[1]['condition']} | "
                     f"{format(w[0]['friction_coefficient'], '.4g') if friction else '—'} | "
                     f"{s['time_s']:.2f} | {slumpcase.seconds(t5)} | {slumpcase.seconds(slumpcase.diameter_time(s))} | {cells} |")
        if t5 is not None:
            res.check(f"{label}: t500 (s)", t5)
    res.markdown("## Runs\n\n" + "\n".join(lines))
    return res
