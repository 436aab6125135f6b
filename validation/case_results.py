"""# Results: t500, the spread at 17 s, the final spread and the stop time of Mixes 1-4, both lift speeds

**What it checks.** The slump-flow model's headline numbers against the
paper's and Table 1's, for all four mixes at both lift speeds at once: t500,
Mix 1's spread at 17 s, a final spread where a run stopped, and one fact of
the physics (the more viscous Mix 4 spreads less than Mix 1). It reads the
eight runs of the figure cases (`case_mix1_flow.py` and its siblings) and,
at the full level, Mix 1's run to stop; it sets the cost of each run next to
the paper's.

**Problem** (sections 9.1-9.2). The EN 12350-8 slump-flow test of Table 1's
Mixes 1-4, the cone lifted at 0.15 and 1 m/s. The paper simulated Mixes 1,
2 and 4 at 23,581 particles and both lift speeds, and stopped every run at
17 s. Mix 3, the fibre-free counterpart of Mix 4, it did not simulate.

**Reference** (Table 1 and sections 9.1-9.2). There is no closed-form
solution: Table 1's laboratory readings and the paper's printed numbers
stand in for one.

| mix | Table 1 t500 (s) | Table 1 final spread (mm) | the paper's simulated t500 |
|---|---|---|---|
| 1 | 2.2 | 805 | 2.2 s (section 9.1) |
| 2 | 3 | 760 | 3 s (section 9.2) |
| 3 | 3 | 910 | not simulated |
| 4 | 3 | 850 | 3 s (section 9.2) |

- The simulated t500 "matches exactly" the laboratory's.
- At 17 s Mix 1 had "only spread to a diameter of just over 600 mm" and was
  still flowing. The paper gives no final spread and no stop time of a
  simulation.
- The paper words its t500 as "the time for the SCC mix to spread to a
  diameter of 500 mm" (section 1; "the flow spread to a diameter of 500 mm
  in 2.2 s", section 9.1).
- Cost: 40 h for 2.2 s of Mix 1 (65,455 s per simulated s) and 65 h for 3 s
  with fibres (78,000 s), on a 2 GHz PC of 2014 (section 9.2).

**Setup.** The eight runs of the figure cases: each mix's scene in
`validation/scenes/`, `cone.lift_speed` 0.15 and 1 m/s, to 17 s;
`case_mix1_flow.py` and its siblings draw them, and the sweep runs each
once.

- Full level: those eight runs, and Mix 1's run to stop (slumpcase.TO_STOP:
  the 0.15 m/s figure run continued with run.until_stopped, the headline
  benchmark's; set against a plug sliding on the friction plate in
  `case_final_spread.py`), which gives Mix 1's final spread and stop time;
  and the same run handed over to the depth-averaged sheet at 2, 5 and 10 s
  (`case_sheet_handover.py`), whose final spreads and stop times are the
  film's.
- Quick level: 1,000 particles, 0.25 s (validation/slumpcase.py). It
  reaches none of the paper's numbers; it reports the table.

Each row says whether the run smoothed the velocity with Eq. (21): the
paper's runs did, the scenes here do not unless they declare it
(`case_smoothing.py` shows what it changes).

**Comparison.** The measurements are EN 12350-8's as
`solver/measure/slump.py` takes them:

- the spread is the mean of the largest diameter and the one at 90 degrees
  to it;
- t500 is the time from the start of the lift to the first touch of the
  500 mm circle.

The paper words its t500 otherwise (Reference): the table gives that time as
well, when the diameter reading first reaches 500 mm
(`slumpcase.diameter_time`). The check stays on
EN 12350-8's t500, the observable declared before the runs. A run that has
not stopped by 17 s has no final spread or stop time here, as in the paper.
The cost, wall time per simulated second of each run, is next to the
paper's; ours are on this machine with the runs sharing it through the
sweep (benchmarks/journal/2026-12-15-headline-runs.md has the timed runs).

**Tolerances.**

| quantity | tolerance | why |
|---|---|---|
| t500 against Table 1 | within 0.5 s | Table 1 prints the t500 of Mixes 2-4 to the second ("3"), a reading good to half a second |
| Mix 1's spread at 17 s against the paper's "just over 600 mm" | within 50 mm | the difference of two diameters for which EN 12350-8 repeats a test |
| a final spread (only where the run stopped) against Table 1's | within 50 mm | the same |
| Mix 4's spread against Mix 1's at 2.2 s (or at the end of a shorter run), either lift speed, every level | less | a fact of the physics: the same yield stress and 5.6 times its plastic viscosity (54.3 against 9.77 Pa s) |

**Result.** At 0.15 m/s the t500 of the two fibre mixes is within Table 1's
half second; no other run's is. Mix 1's spread at 17 s is outside the
50 mm at both lift speeds. From the paragraphs below:

| run | t500 (s) | Table 1 t500 (s) | spread at 17 s (mm) |
|---|---|---|---|
| Mix 1, 0.15 m/s | 0.64 | 2.2 | 671 |
| Mix 1, 1 m/s | 0.26 | 2.2 | 738 |
| Mix 2, 0.15 m/s | 2.60 | 3 | 652 |
| Mix 2, 1 m/s | 1.44 | 3 | 658 |
| Mix 3, 0.15 m/s | 0.52 | 3 | 682 |
| Mix 3, 1 m/s | 0.24 | 3 | 751 |
| Mix 4, 0.15 m/s | 2.89 | 3 | 647 |
| Mix 4, 1 m/s | 2.02 | 3 | 648 |

**Why Mix 1's t500 is not the paper's.** At the paper's resolution and lift
speed the run reaches 500 mm at 0.64 s against the paper's 2.2 s (model
revision 2026-12-18, all walls impermeable). It was 0.66 s on the revision
before it, and 0.63 s with the plain Picard iteration the mix scenes used
before: the spread passes 500 mm at about 44 mm/s, so the 1.1 mm between
those two runs there moves t500 by 0.027 s
(benchmarks/journal/2026-12-17-anderson-creeping-flow.md).

- *What sets the early flow is not the rheology.* The concrete's weight,
  rho g H = 7.2 kPa for the cone's 0.3 m, is 36 times the yield stress, and
  the viscous time eta / (rho g H) is 1.4 ms. So the collapse is gravity
  against inertia, whose time is the free fall of the cone's height,
  sqrt(2 H / g) = 0.25 s; our t500 is 2.7 such times, the paper's 9.
- *What can hold the concrete back that long is the cone,* and how it holds
  the concrete is the wall condition and the friction, the one constant the
  paper fitted ("the only free variable that we altered ... to get this
  exact fit" of t500, section 9.1). With the earlier wall of this solver,
  which pulled the concrete after the receding cone (the bilateral contact,
  and friction across pairs it had released), the cone carried 12 % of the
  concrete up to 0.58 m and t500 was 1.40 to 1.46 s (the fifth headline
  attempt and the record, benchmarks/journal/2026-12-15-headline-runs.md).
  With the wall that pushes but does not pull (solver/step/projection.py)
  and a released pair exerting no friction, the cone carries none and t500
  is 0.64 s.
- *The paper's cone* is a Dirichlet wall with friction per particle in
  N s/m (Fig. 3), whose reading as a traction is ours
  (reports/verification/wall_friction.md); its t500 is a property of that
  implementation, which the paper does not give in enough detail to repeat.
- *Between the two limits of the friction the t500 of the paper lies.* With
  both walls no-slip (the limit of infinite friction) the run at the
  paper's resolution stopped at 487 mm by 0.8 s and never reached 500 mm
  (Roussel & Coussot's pancake on a no-slip plate: 461 mm); with the
  paper's friction read as a traction it reached 500 mm at 0.64 s.
- *But t500 does not grow steadily with the friction.* Ten times the
  paper's friction gives 0.58 s (`case_sensitivity.py`): the fast spread
  ends near 500 mm at both frictions, and which side of the circle it ends
  on decides t500.

**The paper's smoothing.** The paper's runs also smoothed the velocity,
Eq. (21), which ours do not. With it, and the paper's friction, resolution
and lift speed (`case_smoothing.py`), the first touch of the circle comes at
1.55 s, and the diameter reaches 500 mm at **2.04 s**. The paper's own
wording is "the flow spread to a diameter of 500 mm in 2.2 s", so by that
wording this run is within 0.16 s of the paper's. The smoothing is a
numerical viscosity of about the plastic viscosity at that run's mean step,
and it slows the thin layer that leaves the cone. So the paper's
configuration, friction and smoothing together, comes close to its t500,
and without the smoothing the same model reaches 500 mm 2.7 times sooner.
The paper fitted its friction with the smoothing on: the fit is of the two
together. `case_sensitivity.py` measures t500 against the friction and the
wall condition at the paper's resolution. After 500 mm the flow is a plug
sliding on the friction plate (`case_final_spread.py`: 649 mm at 17 s for a
plug on the paper's friction, against the paper's "just over 600 mm").

**Mix 1 at 17 s** (the 0.15 m/s run): 671 mm, 71 mm past the paper's
600 mm, outside the 50 mm. It is ahead of that plug by 80 mm at 2.2 s,
34 mm at 10 s and 22 mm at 17 s: the fast start, fading, on top of a plug
that is itself 49 mm past the paper's number at 17 s. So the run's excess is
a start too fast (t500 above) and a friction, read as a traction, that lets
the plug slide further in 17 s than the paper's did; `case_mix1_flow.py`
has the run's numbers. With the paper's velocity smoothing on
(`case_smoothing.py`, to 17 s) the EN reading is 738 mm at 17 s, but that
front has grown lobes: by the plate area it covers the smoothed spread is a
disc of 652 mm, 52 mm past the paper's 600 mm.

**Mix 1 at 1 m/s**: **738 mm at 17 s**, 138 mm past the paper's 600 mm,
and no final spread.

- t500 0.26 s, the fast lift letting the column fall free
  (`case_mix1_flow.py`): the same inertial collapse as at 0.15 m/s, with the
  cone no longer holding it. An earlier run, stored to 1.4 s, gave it; that
  store is gone. The run here, afresh to 17 s (3,086 steps in 5,611 s on
  two threads, 89 % of it in the viscous solve), repeats it (407 mm at
  0.2 s, t500 0.26 s, 621 mm at 1 s).
- Its lead over the slow lift shrinks for ten seconds and then holds:
  108 mm at 1 s, 83 at 3 s, 75 at 5 s, 72 at 7 s, 69 at 10 s, 67 at 12 s
  and 68 mm at 17 s (738 against 671 mm), the two diameters growing at 5.3
  and 5.2 mm/s over the last second, where the paper saw the lift speed's
  effect diminish "after a few seconds".
- Its front paused once: from 14.3 to 14.8 s the mean front radius grew
  0.3 mm, below the stop rule's 1 mm/s over 0.5 s, and from 15.2 s it moved
  on at about 2 mm/s. The stop rule of the run latched that pause as a stop
  at 14.55 s; the rule now revokes a stop that the front moves on from
  (solver/measure/slump.py), and the record's stop fields were re-derived by
  it from the run's own spread series: no stop, one pause (14.55 to
  15.16 s). So it has no final spread either.

**Mix 2** (both lifts to 17 s; `case_mix2_flow.py`). Lifted at 0.15 m/s it
first touches the circle at 2.60 s and its diameter reaches 500 mm at
2.89 s: within Table 1's half second of 3 s, with nothing fitted to Mix 2.
At 1 m/s it touches at 1.44 s, outside it. At 17 s the two lifts are at 652
and 658 mm, the fronts still moving at 2.8 and 2.4 mm/s, towards Table 1's
final 760 mm: no final spread, the runs ending at the paper's 17 s.

**Mix 3**, which the paper did not simulate (`case_mix3_flow.py`; both
lifts to 17 s): t500 0.52 and 0.24 s against Table 1's 3 s, both outside
the half second. With Mix 1's yield stress, a plastic viscosity 3.2 times
lower (3.1 against 9.77 Pa s) and a density 9 % lower, it runs a little
ahead of Mix 1 (578 against 554 mm at 3 s and 682 against 671 mm at 17 s
at 0.15 m/s), where the laboratory has it behind (t500 3 s against 2.2 s).
At 17 s the two lifts are at 682 and 751 mm, the fronts still moving at
2.4 and 1.5 mm/s, towards Table 1's final 910 mm: no final spread.

**Across the mixes.** At 0.15 m/s the t500 of the two fibre mixes agrees
with Table 1 (2.60 and 2.89 s) and that of the two mixes with the lowest
plastic viscosity does not (Mix 1 0.64 s, Mix 3 0.52 s). The runs order
the mixes by their plastic viscosity (3.1, 9.77, 42.1 and 54.3 Pa s for
Mixes 3, 1, 2 and 4): at 1 s, 545, 513, 428 and 418 mm. Table 1 orders
them otherwise (Mix 1 fastest, the other three alike at 3 s). With one
yield stress for every mix (the paper's 200 Pa, which it takes to be
"nearly constant over a wide range of plastic viscosities") and Table 1's
plastic viscosities, this model does not give Table 1's t500 across the
mixes. The paper, which simulated Mixes 1, 2 and 4, does not say which of
its parameters made its t500 "match exactly" for each: for Mix 1 it names
the friction, fitted with its velocity smoothing on (above).

**Mix 4 at 1 m/s**: t500 2.02 s against 3 s, outside the half second, where
the same mix at 0.15 m/s gives 2.89 s.

- Runs: the 1 m/s run to 17 s repeats an earlier run, kept without a
  record, to the millimetre (648 mm at 17 s), and a second earlier run step
  for step (1,900 steps to 10.2 s in both). The 0.15 m/s run repeats an
  earlier one step for step; 2.90 s in a second earlier run.
- The spread diameters of the two lift speeds differ by 112 mm at 0.2 s,
  41 mm at 1 s, 26 mm at 2.2 s, 24 mm at 3 s and 17 mm at 5 s, and by 0.8
  to 1.6 mm from 10 s on (648 against 647 mm at 17 s).
- When the fast lift's concrete first touches the circle, the slow lift's
  diameter is about 30 mm behind and grows by about 30 mm/s: 0.9 s later it
  touches too. t500 reads a slowly moving front and magnifies a difference
  in diameter that the paper calls negligible ("the difference in the flow
  diameters at the two rates is negligible", section 9.2).
- The paper states t500 = 3 s for Mixes 2 and 4 and, in the next
  paragraph, that both rates were run, with no t500 for each. Table 1's 3 s
  is a laboratory reading, whose cone is lifted in 1 to 3 s (EN 12350-8),
  about the slow lift's 2 s rather than the fast one's 0.3 s. The check
  compares both speeds with Table 1, as declared before the runs, and the
  1 m/s run misses it.

**Cost.** The two Mix 4 rows cost 192 and 163 s per simulated second (1 and
0.15 m/s; 3,265 and 2,778 s of wall time, 75 and 74 % of it in the viscous
solve). They ran one after the other, each alone on the two vCPUs with two
threads, and the fast lift took its first 1,900 steps to 10.2 s in 1,455 s,
where the second earlier run took 5,782 s for the same steps, 4.0 times as
long. That run's record does not say on how many threads it ran or beside
what (the sweep runs two at a time on one thread each), nor do the records
of the other rows but one: Mix 1 at 1 m/s (330 s per simulated second) ran
alone on two threads of the same machine in both its parts, to 10 s and on
to 17 s, as its record's segments say. Across the other rows the cost
column compares machines and their sharing as much as runs.
"""
import math

from cases import sweep
from . import case_mix1_flow, case_mix2_flow, case_mix3_flow, case_mix4_flow, case_sheet_handover, mixes, slumpcase

FIGURE_CASES = (case_mix1_flow, case_mix2_flow, case_mix3_flow, case_mix4_flow)
T500_READING = 0.5  # s: Table 1 prints t500 of Mixes 2-4 to the second
EN_DIAMETERS = slumpcase.EN_DIAMETERS  # m
PAPER_17S = {"mix1": 0.6}  # m: "just over 600 mm after 17 s" (section 9.1)
PAPER_T500 = {"mix1": 2.2, "mix2": 3.0, "mix4": 3.0}  # s: the paper's simulations, "exactly" Table 1's
PAPER_COST = {"plain": 40 * 3600 / 2.2, "fibres": 65 * 3600 / 3.0}  # s of wall time per simulated s (section 9.2)


def RUNS(level):
    """The figure runs, and at the full level Mix 1's run to stop in 3D and the runs to stop handed over to the
    depth-averaged sheet (case_sheet_handover.py)."""
    return ([r for case in FIGURE_CASES for r in case.RUNS(level)] + ([slumpcase.TO_STOP] if level == "full" else [])
            + case_sheet_handover.RUNS(level))


def _cost(mix):
    """The paper's wall time per simulated second (section 9.2: 40 h for 2.2 s without fibres, 65 h for 3 s with)."""
    return "—" if mix == "mix3" else (f"{PAPER_COST['fibres']:.0f} s" if mix in ("mix2", "mix4") else f"{PAPER_COST['plain']:.0f} s")


def _mm(x):
    return "—" if x is None or not math.isfinite(x) else f"{1000 * x:.0f}"


def run(level):
    from cases.framework import Result

    res = Result("results", level)
    table1 = mixes.load()
    summaries = slumpcase.stored_results(res, RUNS(level), level, frames=False)
    lines = ["| run | particles | velocity smoothing, Eq. (21) | simulated to (s) | t500 (s) | 500 mm diameter at (s) | Table 1 t500 (s) | paper's simulated t500 (s) | spread at 17 s (mm) | "
             "paper at 17 s (mm) | final spread (mm) | Table 1 spread (mm) | stopped at (s) | wall time per simulated s | the paper's |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    to_stop = summaries.pop(slumpcase.TO_STOP.label, None)
    handed = {r.label: summaries.pop(r.label) for r in case_sheet_handover.RUNS(level) if r.label in summaries}
    for label, s in summaries.items():
        mix = label.split("-")[0]
        m = table1[mix]
        t5, done = s.get("t500_s"), s["time_s"] >= 17.0 - 1e-9
        at17 = sweep.spread_at(s, 17.0)
        final = s["final_spread_m"] if s.get("stopped") else None
        smoothing = f"yes, s = {s['scene']['smoothing']['strength']:g}" if "smoothing" in s["effects"] else "no (the paper's runs: yes)"
        lines.append(f"| {label} | {s['particles']['fluid']} | {smoothing} | {s['time_s']:.2f} | {slumpcase.seconds(t5)} | {slumpcase.seconds(slumpcase.diameter_time(s))} | {m.t500_s:g} | {slumpcase.seconds(PAPER_T500.get(mix))} | "
                     f"{_mm(at17)} | {_mm(PAPER_17S.get(mix))} | {_mm(final)} | {m.spread_mm:g} | {slumpcase.seconds(s.get('stop_time_s'))} | "
                     f"{s['wall_time_s'] / s['time_s']:.0f} s | {_cost(mix)} |")
        res.check(f"{label}: wall time per simulated second (s)", s["wall_time_s"] / s["time_s"])
        res.check(f"{label}: simulated to (s)", s["time_s"])
        if done or t5 is not None:  # t500 is fixed once reached, whether or not the run has reached 17 s
            res.check(f"{label}: abs(t500 minus Table 1's {m.t500_s:g} s) (s)", abs(t5 - m.t500_s) if t5 is not None else math.inf,
                      T500_READING)
        if done and mix in PAPER_17S:
            res.check(f"{label}: abs(spread at 17 s minus the paper's {1000 * PAPER_17S[mix]:.0f} mm) (m)",
                      abs(at17 - PAPER_17S[mix]), EN_DIAMETERS)
        if final is not None:
            res.check(f"{label}: abs(final spread minus Table 1's {m.spread_mm:g} mm) (m)", abs(final - m.spread), EN_DIAMETERS)
    for speed in slumpcase.SPEEDS:  # the same tau0, 5.6 times the plastic viscosity: Mix 4 must spread later than Mix 1
        thin, thick = summaries.get(f"mix1-lift{speed:g}"), summaries.get(f"mix4-lift{speed:g}")
        if thin is None or thick is None:
            continue  # one of them not run yet (--stored)
        t = min(2.2, thin["time_s"], thick["time_s"])
        res.check(f"lift {speed:g} m/s: spread of Mix 1 minus Mix 4 at {t:g} s (m)", sweep.spread_at(thin, t) - sweep.spread_at(thick, t),
                  0.0, op=">=")
    res.markdown("## The table\n\n" + "\n".join(lines))
    if to_stop is not None:
        res.markdown(_to_stop(res, to_stop, table1["mix1"]))
    if handed:
        res.markdown(_handed_over(res, handed, table1["mix1"]))
    return res


def _handed_over(res, runs, m):
    """Mix 1's runs to stop handed over to the depth-averaged sheet (label -> summary; ``m`` Table 1's Mix 1): their rows
    on ``res``, and the paragraph with their table."""
    lines = ["**Mix 1 to the stop, handed over to the depth-averaged sheet** (`run.handover_time`; each run is the "
             "figure run to its hand-over, then the film of solver/sheet/lubrication.py to the stop rule; "
             "[sheet_handover](sheet_handover.md) validates it against the 3D run):", "",
             "| run | hand-over (s) | t500 (s) | final spread (mm) | Table 1 (mm) | stopped at (s) | wall time: 3D, sheet |",
             "|---|---|---|---|---|---|---|"]
    for label, s in runs.items():
        h = s.get("handover") or {}
        if h.get("time_s") is None:
            continue  # not handed over yet (--stored)
        lines.append(f"| {label} | {h['time_s']:g} | {slumpcase.seconds(s.get('t500_s'))} | {1000 * s['final_spread_m']:.0f} | "
                     f"{m.spread_mm:g} | {slumpcase.seconds(s.get('stop_time_s'))} | {s['wall_time_s'] / 60:.0f} min, {h['wall_time_s']:.0f} s |")
        if s["stopped"]:
            res.check(f"{label}: abs(final spread minus Table 1's {m.spread_mm:g} mm) (m)", abs(s["final_spread_m"] - m.spread),
                      EN_DIAMETERS)
            res.check(f"{label}: stop time (s)", s["stop_time_s"])
    lines += ["", "Their final spread is the sliding plug's where the stop rule's 1 mm/s stops it, whatever the hand-over "
              "time (on the friction plate the film forgets its start), and it moves with the rule's speed: 721, 830 and "
              "952 mm at 2, 1 and 0.5 mm/s from 9 s ([sheet_handover](sheet_handover.md)). Its nearness to Table 1 rests "
              "on that speed, and the film spreads faster than the 3D run (the same page: its diameter grows 1.2-1.5 "
              "times as much after the hand-over, the more the later), whose own stop lies lower (final_spread.md's forecast)."]
    return "\n".join(lines)


def _to_stop(res, s, m):
    """Mix 1's run to stop (summary ``s``; ``m`` Table 1's Mix 1): its rows on ``res``, and its paragraph."""
    label = slumpcase.TO_STOP.label
    res.check(f"{label}: simulated to (s)", s["time_s"])
    res.check(f"{label}: wall time per simulated second (s)", s["wall_time_s"] / s["time_s"])
    head = (f"**Mix 1 to the stop** (`{label}`, {s['particles']['fluid']:,} particles, 0.15 m/s: the figure run "
            f"continued): {s['wall_time_s'] / 3600:.1f} h of wall time for {s['time_s']:.2f} s of flow, ")
    if not s["stopped"]:
        return head + (f"not stopped yet, at {1000 * s['final_spread_m']:.0f} mm (the spread at its last sample; Table 1's "
                       f"final spread is {m.spread_mm:g} mm). `case_final_spread.py` forecasts where it stops.")
    res.check(f"{label}: stop time (s)", s["stop_time_s"])
    res.check(f"{label}: abs(final spread minus Table 1's {m.spread_mm:g} mm) (m)", abs(s["final_spread_m"] - m.spread), EN_DIAMETERS)
    return head + (f"stopped (front below {1000 * s['stop_threshold_m_s']:g} mm/s) at {s['stop_time_s']:.2f} s with a final "
                   f"spread of {1000 * s['final_spread_m']:.0f} mm against Table 1's {m.spread_mm:g} mm.")
