"""# Fibre length in the slump: the paper's penalty iteration against a direct projection

**What it checks.** That the fibre ends of Mix 4 (2.5 % of steel fibres, the
mix with the most) stay at the fibre length through a slump run, by both
methods of `solver/effects/fibres.py`, what each costs, and that the hard case stays
stable: at both lift speeds the constraint holds at every step, no fibre end
leaves the concrete, and nothing becomes NaN.

**Problem.** Each fibre's ends must stay at the fibre length L0 while the
concrete slumps. The two methods (`fibres.constraint`):

- `"penalty"`, the paper's Steps 1-4 (section 8): after Eq. (12) every fibre's
  length error |L - L0| / L0 is checked against 1e-5. Where it is larger,
  equal and opposite forces along the link enter the predictor, Eq. (6), and
  the whole step (projection and implicit viscous solve) is solved again, until
  every fibre is within 1e-5. The force per fibre is the secant root of its
  length error (solver/effects/fibres.py).
- `"projection"` (the default): after Eq. (12) both ends move along their link
  to L0, midpoint kept, velocities left to the flow; one pass, no re-solve.
  (`"rigid"` also removes the stretching velocity; reports/verification/fibre_shear.md
  shows that this makes the fibres act on the flow.)

**Reference.** No exact solution; the paper's criterion and cost stand in:

- |L - L0| / L0 <= 1e-5 for every fibre at the end of every step;
- the fibre runs took 15-20 % longer than the fibre-free ones (section 9.2:
  65 h for 3 s against 40 h for 2.2 s).

**Setup.** `validation/scenes/mix4.toml` (eta = 54.3 Pa s, tau0 = 200 Pa, the
paper's friction, a random fill packed for 100 iterations), at a coarse
resolution, run from the lift's start.

- Quick level: 1,000 particles for 0.05 s. Full level: 3,000 particles for
  0.3 s.
- Three runs: projection and penalty at the paper's slow lift (0.15 m/s),
  projection at the fast one (1 m/s). At the full level the penalty at 1 m/s
  too.

**Comparison.** Over all fibres and all steps:

- the largest length error after the constraint;
- the largest error that one step of the flow makes before it;
- the attempts per step (penalty);
- the wall time per step of each run;
- the fraction of fibre ends with fewer than three fluid neighbours within
  2 r0 at the end (`solver.measure.slump.coherent`: an end that left the
  concrete).

Between the two methods at 0.15 m/s: the spread at the end and the fluid
velocities (largest difference over the fluid, relative to the largest speed),
which say how much the penalty's forces disturb the flow that the fibres only
mark.

**Tolerances.**

- Length error: the paper's 1e-5 for both methods. The projection is exact,
  so its error is round-off (the check keeps the paper's tolerance).
- No end may leave the concrete.
- No value may be NaN.
- The cost ratio and the flow difference are reported, not checked.

**What the full level showed** (3,000 particles, 0.3 s; the table below).

- At 0.15 m/s both methods hold the length, with every particle in the
  concrete: the projection to round-off, the penalty to 9.9e-6 in 6.5
  attempts per step on average.
- At 1 m/s, fibre ends stray where the lifted cone's wall was:

  | method | stray fibre ends (of 150) | stray other particles (of 2,850) |
  |---|---|---|
  | projection | 6 | 6 |
  | penalty | 3 | 7 |

- The cause is the wall, not the constraint. The paper's friction, read as a
  traction, carries concrete up with the cone
  (reports/verification/wall_friction.md: the lifted cone pulls 312 N against
  the concrete's 132 N). What it held is left as drops when the cone is taken
  away after its lift.
- The sensitivity case (validation/case_sensitivity.py) shows the mechanism
  on Mix 1 at 1 m/s (1,000 particles, 0.25 s, exploratory quick runs). Share
  of the concrete above the cone's initial top:

  | cone wall | share above the initial top |
  |---|---|
  | the paper's friction | 37.5 % |
  | a tenth of it | 16 % |
  | ten times it | 50 % |
  | no-slip | 20 % |
  | free-slip | none |

- The same Mix 4 run at 1 m/s with a free-slip cone
  (`walls.cone = "free-slip"`, projection; run once by hand, not by this
  case) ends with 0 of the 150 ends and 0 of the 2,850 other particles stray,
  the highest concrete at 0.063 m.
- So the check fails on the wall condition, which the validation issue has
  to settle, not on the fibre constraint. The ends are over-represented in
  the drops (4 % against 0.2 % with the projection), which two runs cannot
  separate from chance.
- With the stretching rate removed from the ends (`"rigid"`), 3 ends were
  stray in both runs.
- These runs used an older friction law, a traction spread over the kernel
  support alone. The law now acts in series with the no-slip viscous stress
  (solver/effects/friction.py), which lowers the quick share above the cone's
  top to 18.6 %, the no-slip wall's. This page has not been re-run with it,
  nor with the unilateral wall contact (solver/step/projection.py), with which
  that quick run carries none: most of what the cone held was its suction.
"""
import math
import time

import numpy as np

from solver.core import species

from solver import scene
from solver.measure import slump
from solver.core.particles import FLUID
from solver.step.simulation import Simulation
from cases.framework import Result

SCENE = "validation/scenes/mix4.toml"
LEVEL = {"quick": (1000, 0.05), "full": (3000, 0.3)}
TOLERANCE = 1e-5  # paper section 8, Step 2


def simulate(particles, end_time, constraint, lift_speed):
    """Run Mix 4 to ``end_time`` (s); per-step records and the final state."""
    sim = Simulation(scene.load(SCENE, [f"resolution.particles={particles}", f"fibres.constraint={constraint}",
                                        f"cone.lift_speed={lift_speed}"]))
    rec = {"before": [], "after": [], "attempts": [], "wall": []}
    while sim.t < end_time * (1 - 1e-9):
        t0 = time.perf_counter()
        info = sim.step(end_time - sim.t)
        rec["wall"].append(time.perf_counter() - t0)
        e = info.effects
        rec["before"].append(e["fibres.length_error_before"])
        rec["after"].append(e["fibres.length_error_after"])
        rec["attempts"].append(e.get("fibres.iterations", 1))
    st = sim.state
    fluid = st.kind == FLUID
    order = np.argsort(st.pid)
    stuck = slump.coherent(st.x[fluid], sim.dx, 3)
    ends = species.is_fibre_end(st.tag)[fluid]
    spread = slump.measure_spread(st.x[fluid], sim.dx)[0]
    return {
        "sim": sim, "rec": rec, "v": st.v[order][fluid[order]], "spread": spread,
        "loose_ends": int((ends & ~stuck).sum()), "ends": int(ends.sum()),
        "loose_bulk": int((~ends & ~stuck).sum()), "bulk": int((~ends).sum()),
        "finite": bool(np.isfinite(st.x).all() and np.isfinite(st.v).all() and np.isfinite(st.p).all()),
    }


def run(level):
    res = Result("fibre_constraint", level)
    n, end = LEVEL[level]
    cases = [("projection", 0.15), ("penalty", 0.15), ("projection", 1.0)] + ([("penalty", 1.0)] if level == "full" else [])
    runs = {c: simulate(n, end, *c) for c in cases}
    sim0 = runs["projection", 0.15]["sim"]
    lines = [f"Mix 4 at {int((sim0.state.kind == FLUID).sum())} particles (r0 = {1e3 * sim0.dx:.2f} mm), "
             f"{runs['projection', 0.15]['ends'] // 2} fibres of 30 mm, {end:g} s from the lift's start.", "",
             "| constraint | lift (m/s) | steps | largest error before the constraint | largest error after | attempts per step (mean / max) | wall per step (s) | loose ends | loose other particles |",
             "|---|---|---|---|---|---|---|---|---|"]
    for (c, speed), r in runs.items():
        rec = r["rec"]
        lines.append(f"| {c} | {speed:g} | {len(rec['wall'])} | {max(rec['before']):.3g} | {max(rec['after']):.3g} | "
                     f"{np.mean(rec['attempts']):.2f} / {max(rec['attempts'])} | {np.mean(rec['wall']):.3f} | {r['loose_ends']} of {r['ends']} | "
                     f"{r['loose_bulk']} of {r['bulk']} |")
        res.check(f"{c}, lift {speed:g} m/s: largest |L - L0| / L0 after the constraint, all fibres and steps", max(rec["after"]), TOLERANCE)
        res.check(f"{c}, lift {speed:g} m/s: fibre ends that left the concrete", r["loose_ends"], 0)
        res.check(f"{c}, lift {speed:g} m/s: every position, velocity and pressure finite", 1.0 if r["finite"] else math.nan, 1.0)
    proj, pen = runs["projection", 0.15], runs["penalty", 0.15]
    ratio = np.mean(pen["rec"]["wall"]) / np.mean(proj["rec"]["wall"])
    vmax = float(np.linalg.norm(proj["v"], axis=1).max())
    dv = float(np.linalg.norm(pen["v"] - proj["v"], axis=1).max()) / vmax if len(pen["v"]) == len(proj["v"]) else math.nan
    res.check("penalty / projection: wall time per step at 0.15 m/s (the paper: 1.15-1.20 for the whole run)", ratio)
    res.check("penalty / projection: mean attempts per step at 0.15 m/s", float(np.mean(pen["rec"]["attempts"])))
    res.check("penalty against projection at 0.15 m/s: largest fluid velocity difference / largest speed", dv)
    res.check("penalty against projection at 0.15 m/s: spread difference (mm)", 1e3 * abs(pen["spread"] - proj["spread"]))
    lines += ["", f"The penalty took {ratio:.2f} times the projection's time per step and {np.mean(pen['rec']['attempts']):.2f} "
              f"attempts on average; at the end the fluid velocities of the two runs differ by up to {dv:.3g} of the largest "
              f"speed ({vmax:.3g} m/s) and their spreads by {1e3 * abs(pen['spread'] - proj['spread']):.3g} mm."]
    res.markdown("\n".join(lines))
    return res
