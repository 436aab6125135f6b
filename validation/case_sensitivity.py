"""# Sensitivity: t500, the spread and the concrete the cone carries up, against the wall friction and the wall condition

**Why.** The paper fitted one parameter: "the only free variable that we
altered in the simulation to get this exact fit" of Mix 1's t500 was the
dynamic coefficient of friction of the cone and the plate, c_f = 0.55 N s/m
per particle (section 9.1). Read as a traction per unit slip velocity
(`walls.friction_coefficient`, reports/verification/wall_friction.md) it is
1.45e4 Pa s/m, a traction of 14.5 kPa at a slip of 1 m/s, against the 7.2 kPa
that the concrete's whole height (rho g H) weighs. So the question this page
asks is how much of what the runs show is the wall: how t500 and the spread
move with c_f and with the wall condition, and how much concrete the lifted
cone carries up with it.

**Runs.** Mix 1 (`validation/scenes/mix1.toml`) with the paper's c_f times
0.1, 1 (the figure cases' run, shared) and 10 on both walls, and with both
walls no-slip and both free-slip (on a 1.5 m plate: without friction the
concrete runs further than the 1 m plate). Full level: the paper's
resolution, the slow lift (0.15 m/s), to 17 s. Quick level (make test): the
paper's friction and free-slip only, 1,000 particles, the fast lift (1 m/s),
0.25 s, where the cone's pull shows within the time a test can run
(validation/slumpcase.py for the rest of the quick set-up; the free-slip run
on a 1 m plate).

**What exploratory quick runs showed** (all five variants at the quick size,
before this page's full run): the concrete above the cone's initial top at
0.25 s is 37.5 % of it with the paper's friction (the highest particle at
0.52 m), 16 % with a tenth of it, 50 % with ten times it, 20 % with no-slip
walls and none with free-slip walls; the spread 303, 401, 218, 411 mm, and
545 mm at 0.19 s with free-slip. Friction at the paper's coefficient pulls
more concrete up than no-slip, which a slip law cannot do in the continuum:
there the traction c_f times the slip equals the fluid's own shear stress at
the wall, and no-slip is its limit c_f -> infinity. In the discrete model
the friction traction acts on the particles next to the wall besides their
viscous exchange with the dummy layers, and at this resolution it is much
larger than what the viscous stress of a no-slip wall carries (14.5 kPa at a
slip of 1 m/s against eta U / (r0 / 2) = 1.1 kPa at r0 = 17.6 mm; 3.2 kPa at
the paper's 6.15 mm). Whether the excess is the discretisation's is the open
question this page's full level, and the resolution study, must answer.

**And at 5,000 particles, the slow lift** (exploratory, the coarse Mix 1 run
of make test, `slumpcase.COARSE_MIX1`, with the cone's condition changed; the
plate keeps the paper's friction): the concrete above 0.1 m at 0.4, 0.6 and
1 s is 36, 37 and 31 % of it with the friction cone, 27, 21 and 20 % with a
no-slip cone, and none with a free-slip cone; the spread at 1 s is 352, 392
and 448 mm, and the runs take 709, 764 and 388 steps (the drops from the
sleeve shorten the CFL step: mean 1.41, 1.31 and 2.58 ms). With the no-slip
cone the Picard iteration of the viscous solve stopped at its cap of 30
iterations in many steps without reaching its tolerance (changes of up to 2e-2
against 1e-3), which made that run 5.6 times slower. From 5,000 to 23,581
particles (spacings 10.3 and 6.15 mm) the friction cone's share at 0.6 s
falls from 37 to 23 %, the ratio of the spacings (1.68 against 1.6): what the
cone carries scales with the depth over which the friction acts.

**What a run at the paper's resolution showed** (the second headline
attempt, benchmarks/README.md: Mix 1, 23,581 particles, 0.15 m/s, stopped at
0.6 s). At 0.6 s, with the cone 0.09 m up, 5,502 of the 23,581 particles (23 %)
are above 0.1 m, all at r = 0.041-0.098 m: a sleeve of concrete 4 cm thick
on the inside of the cone, rising with it at 0.06 m/s on average, with an
empty core (r < 0.04 m) down which drops fall at up to 1.7 m/s; those drops set
the CFL time step (0.36 ms, three times the early one). How much a wall can
hold: with the friction traction spread over the kernel support next to the
wall (solver/friction.py: about 2h = 16 mm at this resolution, with a drag
rate of 1e3 /s, so that layer moves with the cone) and the yield stress
holding a further tau0 / (rho g) = 8.3 mm, a sleeve of about 2.5 cm hangs on;
the slip length of the paper's coefficient read as a traction, eta / c =
0.67 mm, is a tenth of a spacing, so the friction wall acts as a no-slip wall
whose grip is spread over a kernel's depth. So the paper's friction, mapped to
a traction at its resolution, makes the lifted cone carry a fifth of the
concrete: not what the paper's figures show (Figs. 6-8: the concrete leaves
the cone) and not what a real, wet, steel cone does. This page's full level
measures how t500 and the spread follow c_f; the friction law's depth of
action and the coefficient's mapping (issue 4's) are the open questions it
raises.

**Measurements.** From the summary: t500 and the spread at the end. From the
last frame: the fraction of the concrete above the cone's initial top (z > H =
0.3 m, where no concrete was at the start) and the highest concrete particle.

**Checks.** With both walls free-slip nothing but the pressure acts on the
concrete from the cone, and a cone lifted from a conical wall that widens
downwards moves away from the concrete: no concrete may rise above its
initial top by more than a spacing (the fill's own noise). The rest is
reported: which way, and how far, the wall moves the results.
"""
import numpy as np

from solver.particles import FLUID

from . import slumpcase, sweep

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
    runs = [base, free, sweep.Run(f"{base.label}-no-slip", base.scene, base.overrides + ("walls.base=no-slip", "walls.cone=no-slip"))]
    for f in FACTORS:
        runs.append(sweep.Run(f"{base.label}-friction{f:g}x", base.scene, base.overrides + (f"walls.friction_coefficient={f * paper:.6g}",)))
    return runs


def lifted(summary):
    """Fraction of the concrete above the cone's initial top, and the highest concrete particle (m), at the last frame."""
    _, x, a = slumpcase.frame_near(summary, summary["time_s"])
    z = x[a["kind"] == FLUID, 2]
    return float(np.mean(z > HEIGHT)), float(z.max())


def run(level):
    from verification.framework import Result

    res = Result("sensitivity", level)
    summaries = sweep.results(RUNS(level), level)
    lines = ["| run | walls | c_f (Pa s/m) | t500 (s) | spread at the end (mm) | concrete above 0.3 m | highest concrete (m) |",
             "|---|---|---|---|---|---|---|"]
    for label, s in summaries.items():
        frac, top = lifted(s)
        w = s["scene"]["wall"]
        t5 = s.get("t500_s")
        lines.append(f"| {label} | base {w[0]['condition']}, cone {w[1]['condition']} | {w[0]['friction_coefficient']:.4g} | "
                     f"{'—' if t5 is None else f'{t5:.2f}'} | {1000 * s['final_spread_m']:.0f} | {frac:.3f} | {top:.3f} |")
        res.check(f"{label}: fraction of the concrete above the cone's initial top at t = {s['time_s']:g} s", frac)
        if t5 is not None:
            res.check(f"{label}: t500 (s)", t5)
        if w[1]["condition"] == "free-slip":
            res.check(f"{label}: highest concrete particle above the cone's initial top (spacings)", (top - HEIGHT) / s["spacing_m"], 1.0)
    res.markdown("## Runs\n\n" + "\n".join(lines))
    return res
