"""# The late Mix 1 sheet handed over to the depth-averaged model

**What it checks.** Whether a slump run handed over to the depth-averaged
sheet (`run.handover_time`, solver/sheet/handover.py; the film of
solver/sheet/lubrication.py, verified on reports/verification/thin_sheet.md)
carries the 3D run's late flow on: the Mix 1 figure run's state at a
hand-over time averaged onto a thickness h(r) and spread by the film to the
stop rule, against the same 3D run continued (issue 51).

**Problem.** The slump of Mix 1 at the paper's resolution (validation/scenes/mix1.toml,
23,581 particles, lift 0.15 m/s, the paper's friction plate c = 1.45e4 Pa s/m,
tau0 = 200 Pa, eta = 9.77 Pa s). By 9 s the concrete is a sheet about 600 mm
across and 23 mm deep on average, a plug sliding on the plate
(reports/validation/final_spread.md).

**Reference.** The 3D run itself: its record
`reports/validation/runs/full/mix1-3039d4df6586.json` (the figure run under
the current model revision, recorded to 15.46 s). Its state at 9.007 s is the
fixture `benchmarks/creep-run-23581.npz` (its fluid one step after its
checkpoint at 9.0 s, benchmarks/creep.py). No closed form stands in: the
sliding plug's Barenblatt spread is the film's own limit.

**Setup.** Two parts. (1) The fixture, at both levels (seconds): the slump
recorder holds the record's series to 9.0 s and the fixture's sample; the
hand-over recorder, made from mix1.toml with `run.handover_time = 9`, spreads
it on. (2) At the full level, three runs of mix1.toml from t = 0 with
`run.handover_time` = 2, 5 and 10 s, `run.until_stopped = true` (600 s a cap),
each a full run of the solver that hands over as a user's would; a later one
goes on from the earlier's checkpoint at its hand-over (cases/sweep.py). The
hand-over averages the fluid particles (each with its volume) onto cells of
1 mm on 0 < r < 0.5 m (the plate's half-width): the volume within radius r,
smoothed over one particle spacing (6.15 mm), differenced over each cell's
annulus. The film takes the scene's density, plastic viscosity, yield stress
(exact Bingham, no regularisation) and the plate's friction coefficient.

**Comparison.** The 3D run's diameter is EN 12350-8's (the mean of two
perpendicular diameters of the outermost particles); the film's is twice
its front (where its thickness falls to 1e-3 of its largest, between cells),
less its excess at the hand-over (the smoothed film ends about half a spacing
beyond the outermost particles' centres), so that both are measured alike.
Compared at the record's samples 10, 12 and 15.46 s: the diameters, and the
growth since the hand-over, whose ratio is the film's speed against the
run's; then each hand-over's final spread and stop time under the stop rule
(the mean front's speed below 1 mm/s over 0.5 s).

**Tolerances.** The volume carried over to 1e-9 (it is exact but for
round-off). The issue's bar, the film's diameter within 2 % of the 3D run's
at the latest time both reach (15.46 s here, not the issue's 17 s: the
record ends there), is not met, and is recorded with its value (below: why).
What is asserted of the film against the run is what its equation implies:
it carries no stress in the plane of the sheet, which the 3D plug does, so
its diameter grows at least as fast as the run's (the ratio of the growths
since the hand-over at least 1). The 3D part of each hand-over run against the record at its
hand-over time within 0.5 %: the same scene and model, but the record was
taken before the plate's viscous system was solved component by component,
which moved a 3,000-particle spread by 0.11 mm at 1.5 s
(benchmarks/journal/2026-12-25-plate-components-apart.md); a creeping flow
of 23,581 particles may carry such a difference further.

**What the runs show.** The hand-over carries the run's state over (the
volume to 1e-12, the 3D part of each run within 0.05 % of the record at its
hand-over), but the film spreads faster than the 3D run, and none of the
hand-overs meets the issue's 2 % bar at 15.46 s: +4.0 % handed over at 2 s,
+3.4 % at 5 s, +2.9 % at 9 s (the fixture), +2.6 % at 10 s. From the
hand-over to 15.46 s the film's diameter grows 1.23, 1.30 and 1.53 times as
much as the run's handed over at 2, 5 and 10 s (1.47 from the fixture at
9 s: 28.5 mm from 9.1 to 15.46 s against the run's 18.8 mm): the later the
hand-over, the thinner the sheet and the larger the ratio. The run itself is
slower than the sliding plug's closed form, and ever more so as it thins
(its front at 1.00 of that speed at 5 s, 0.85 at 17 s, 0.73 at 40 s:
reports/validation/final_spread.md), and the film is that closed form's
equation: its pressure is hydrostatic and it carries no stress in the
plane of the sheet. The 3D sheet's stress is not: in the fixture the
pressure's vertical gradient is 0.81-0.91 of rho g (the table below), so
the pressure carries that share of the weight, and the plug's viscous
stress, at yield throughout (tau = mu gamma_dot = 201 Pa, tau0 + eta
gamma_dot), the rest. The one-sided viscous sum at the sheet's faces is a
traction mu |dw/dz| (verification/journal/2026-12-25-free-surface-traction.md,
measured on a lattice sheet), of order tau0 for a plug at yield. Stresses
of order tau0 over the depth, against the weight's thrust G h over the
depth, are in a ratio tau0 / (G h) of 0.38 at the 22 mm of 5 s, 0.43 at
19.4 mm (9 s) and 0.65 at the 12.8 mm of 40 s: the size and the trend of
the gap, and the likely reason. It is not yet shown that they account for
it: the sheet with the plug's membrane stresses (solver/sheet/membrane.py,
the shallow-shelf equations under a traction-free surface) meets its
Newtonian closed forms, but its Bingham iteration does not yet converge,
and the 3D plug's normal stress at its surface is the free-surface
condition of issue 50.

What the hand-over time does not change is the final spread: 831, 829 and
831 mm handed over at 2, 5 and 10 s, 831 mm from the fixture at 9 s,
each stopped by the rule at 67.5-68.9 s, where the sliding plug's closed form
stops at 818 mm (final_spread.md). On the friction plate the film forgets its
start: the sliding plug's spread tends to Barenblatt's, set by the volume,
the weight and c alone, and the rule stops it where that spread's speed,
R / (6 t), falls to 1 mm/s. So the hybrid's final spread is the sliding
plug's at the stop speed, and the stop speed decides it (the table above:
721, 830 and 952 mm at 2, 1 and 0.5 mm/s): on the paper's plate there is no
final spread without a rule that says when to stop looking. The 3D run's
own, slower front (its forecast: a stop near 54 s at about 770 mm,
final_spread.md) lies below all of them, by the gap above. Nor does the
mix change it much: Mixes 2, 3 and 4 handed over at 2 s the same way
(benchmarks/test_headline.py, their records under reports/validation/runs/full/)
stop at 824, 809 and 816 mm, within 22 mm of one another and of Mix 1's
831 mm, where Table 1's spreads are 760, 910, 850 and 805 mm: on the
paper's plate, under this stop rule, the final spread hardly sees the
rheology.

The cost: the 3D part to 2 s took 1,069 s of wall time, to 5 s 2,070 s
(34 minutes; the record's figure run, alone on the machine, 31 minutes),
to 10 s 6,138 s (run beside the test suite, which slowed it about two-fold),
and the sheet 1.2-1.6 s each, against a forecast of about 5 hours for the 3D
run to its stop (benchmarks/creeping_flow.md).
"""
import json
from pathlib import Path

import numpy as np

from cases import sweep
from cases.framework import Result
from solver import scene as scenes
from solver.measure.slump import STOP_WINDOW, SlumpRecorder, detect_stop
from solver.scene.templates.abrams import plate_half_width
from solver.sheet import handover
from validation import slumpcase

ROOT = Path(__file__).resolve().parents[1]
FIXTURE = ROOT / "benchmarks" / "fixtures" / "creep-run-23581.npz"
RECORD = ROOT / "reports" / "validation" / "runs" / "full" / "mix1-3039d4df6586.json"
COMPARE = (10.0, 12.0, 15.47)  # s: samples of the record after the hand-over
HANDOVER_TIMES = (2.0, 5.0, 10.0)  # s: the hand-overs, each run on to the stop by the sheet
BAR = 0.02  # the issue's: the handed-over spread within 2 % of the 3D run's
REPRODUCED = 0.005  # the 3D part of a hand-over run against the record at the hand-over (see Tolerances)


SHEET_CAP = 600.0  # s: run.end_time of the hand-over runs; the sheet costs seconds, and on the friction plate it
# reaches the stop rule's 1 mm/s after 90-150 s (a 120-s cap, the 3D run to stop's, ended the 2-s hand-over at 900 mm)


def handover_run(t, scene="mix1.toml"):
    """A mix as its figure run (``scene``, Mix 1's by default), handed over at ``t`` s and run to the stop (SHEET_CAP a
    cap); a frame every 0.5 s, so that its checkpoint lies on the hand-over and a later hand-over goes on from it
    (cases/sweep.py)."""
    return sweep.Run(f"{Path(scene).stem}_handover_{t:g}s", scene, (f"run.handover_time={t:g}", "run.until_stopped=true",
                                                                    f"run.end_time={SHEET_CAP:g}", "output.every=0.5"))


def RUNS(level):
    """The hand-overs at 2, 5 and 10 s at the full level; none at the quick level (its page is the fixture's)."""
    return [handover_run(t) for t in HANDOVER_TIMES] if level == "full" else []


def _sample(record, t):
    """(time, EN diameter in m) of the record's spread sample nearest ``t`` (s)."""
    times = np.asarray(record["spread"]["t"])
    k = int(np.argmin(np.abs(times - t)))
    return float(times[k]), float(record["spread"]["diameter_m"][k])


def _at(series, t):
    """The diameter (m) of a sheet series at its sample nearest ``t`` (s)."""
    k = int(np.argmin(np.abs(np.asarray(series["t"]) - t)))
    return float(series["diameter_m"][k])


THRESHOLDS = (2e-3, 1e-3, 0.5e-3)  # m/s: the stop rule's speeds read off the sheet (slump.stop_speed = 1 mm/s)


def fixture_handover(record, until_stopped=True):
    """The hand-over of the fixture's state (the figure run's fluid at 9.007 s) as a run at that time would make it:
    the slump recorder's sample of the state, then the hand-over recorder run to the stop. Returns its entry."""
    sc = scenes.load(ROOT / "validation" / "scenes" / "mix1.toml", ["run.handover_time=9.0", "run.until_stopped=true",
                                                                     f"run.end_time={SHEET_CAP:g}"])
    data = np.load(FIXTURE)
    x, vol, t0 = np.asarray(data["x"], float), np.asarray(data["vol"], float), float(data["t"])
    slump = SlumpRecorder(threshold=sc["slump"]["stop_speed"], plate_half_width=plate_half_width(sc))
    sp, k = record["spread"], int(np.searchsorted(record["spread"]["t"], t0 - 1e-9))
    # the record's series before the fixture (the stop rule reads it on), then the fixture's own sample
    slump.restore({"t": sp["t"][:k], "front": sp["front_radius_m"][:k], "stop_time": None, "detected_at": None,
                   "started": True, "samples": [[sp["diameter_m"][i], sp["d1_m"][i], sp["d2_m"][i], 0.0, sp["front_radius_m"][i],
                                                 sp["front_max_m"][i], sp["front_roughness_m"][i], 0] for i in range(k)]},
                  x, record["spacing_m"])
    slump.record(t0, x, record["spacing_m"])
    h = handover.HandOver(slump, handover.film_of(sc), plate_half_width(sc), sc["run"]["handover_cell"],
                          sc["run"]["handover_sample_every"], sc["run"]["end_time"], until_stopped, at_time=t0)
    return h.hand_over(t0, x, vol, record["spacing_m"])


ANNULUS = 0.02  # m: the annuli of the fixture's vertical balance (load_share), out to LOAD_SHARE_R
LOAD_SHARE_R = 0.26  # m: inside the front (about 300 mm at 9 s), where the sheet is three spacings deep or more


def load_share():
    """The vertical balance of the fixture's sheet (the figure run at 9.007 s): per annulus of ``ANNULUS`` out to
    ``LOAD_SHARE_R``, (inner radius m, the pressure's vertical gradient over rho g, the stress scale mu gamma_dot
    (Pa) median). The gradient is a least-squares line through the pressures of the particles below the free
    surface; 1 where the pressure alone carries the weight, as in the film."""
    from benchmarks import creep  # the fixture's loader: the scene and the fill it was made with

    sim = creep.load_run()
    sim.prepare()
    st, ctx = sim.state, sim.ctx
    surface = sim.projection.free_surface(st, ctx.nb, ctx.fv, ctx.shepard, sim.dx)
    viscosity = next(e for e in sim.effects if e.name == "viscosity")
    mu, rate = viscosity._viscosity(ctx, st.v)
    fluid = st.kind == 0
    r = np.hypot(st.x[:, 0], st.x[:, 1])
    weight = sim.rho * float(np.linalg.norm(sim.body_acceleration))
    rows = []
    for lo in np.arange(0.0, LOAD_SHARE_R - 1e-9, ANNULUS):
        ring = fluid & (r >= lo) & (r < lo + ANNULUS)
        below = ring & ~surface
        slope = np.polyfit(st.x[below, 2], st.p[below], 1)[0]
        rows.append((float(lo), float(-slope / weight), float(np.median(mu[ring] * rate[ring]))))
    return rows


def run(level):
    res = Result("sheet_handover", level)
    record = json.loads(RECORD.read_text())
    h = fixture_handover(record)
    t0, d0 = h["time_s"], h["sheet"]["diameter_m"][0]
    res.check("volume carried over at 9.0 s: abs(sheet / particles - 1)", abs(h["volume_error_start"]), 1e-9)
    res.check("volume at the sheet's end: abs(sheet / particles - 1)", abs(h["volume_error"]), 1e-9)
    lines = [f"**The fixture's hand-over** at t = {t0:.3f} s: mean depth {1e3 * h['mean_depth_m']:.1f} mm "
             f"({h['mean_depth_spacings']:.2f} spacings), aspect ratio {h['aspect_ratio']:.3f}, Reynolds number "
             f"{h['reynolds']:.2g}; the film ends {1e3 * h['front_offset_m']:.1f} mm beyond the 3D run's mean front "
             f"(taken off its series); the EN diameter there {1e3 * d0:.1f} mm.", "",
             "| t (s) | sheet D (mm) | 3D run D (mm) | sheet / run - 1 | growth since the hand-over, sheet / run |",
             "|---|---|---|---|---|"]
    for t in COMPARE:
        t3, d3 = _sample(record, t)
        d = _at(h["sheet"], t3)
        lines.append(f"| {t3:g} | {1e3 * d:.1f} | {1e3 * d3:.1f} | {d / d3 - 1:+.2%} | {(d - d0) / (d3 - d0):.2f} |")
    share = load_share()
    slopes = [row[1] for row in share]
    lines += ["", "**Who carries the weight in the 3D sheet** at 9.007 s (the fixture): per annulus, the pressure's "
              "vertical gradient against rho g (a line through the pressures below the free surface) and the "
              "median viscous stress tau = mu gamma_dot, which is the yield stress's plus eta gamma_dot: the sheet "
              "is at yield throughout. The film's pressure is hydrostatic, a gradient of 1.", "",
              "| r (mm) | dp/dz / (rho g) | tau = mu gamma_dot (Pa) |", "|---|---|---|"]
    lines += [f"| {1e3 * lo:.0f}-{1e3 * (lo + ANNULUS):.0f} | {k:.3f} | {tau:.0f} |" for lo, k, tau in share]
    res.check(f"fixture at 9.0 s: the pressure's vertical gradient / (rho g), median over the annuli to {1e3 * LOAD_SHARE_R:.0f} mm",
              float(np.median(slopes)))
    last_t, last_d = _sample(record, COMPARE[-1])
    d_last = _at(h["sheet"], last_t)
    res.check(f"hand-over at 9.0 s: sheet diameter / 3D run's - 1 at {last_t:.2f} s (the issue's bar, {BAR:.0%}: see the text)",
              d_last / last_d - 1)
    res.check(f"hand-over at 9.0 s: growth of the diameter, {t0:.1f}-{last_t:.2f} s, sheet / 3D run (the film lacks the "
              "plug's in-plane stress: not slower)", (d_last - d0) / (last_d - d0), 1.0, op=">=")
    stop = h["stop_time_s"]
    lines += ["", f"On alone to the stop rule's 1 mm/s: {1e3 * h['sheet']['diameter_m'][-1]:.0f} mm, "
              + (f"the front below 1 mm/s from {stop:.1f} s" if stop is not None else f"still moving at {h['end_s']:.0f} s")
              + f" ({h['wall_time_s']:.1f} s of wall for the sheet)."]
    res.check("hand-over at 9.0 s: final spread, the sheet to the stop rule (m)", h["sheet"]["diameter_m"][-1])
    res.check("hand-over at 9.0 s: stop time (s)", stop)
    res.markdown("\n".join(lines))
    res.markdown(_stop_rule(res, fixture_handover(record, until_stopped=False), record))
    if level == "full":
        _runs(res, record, level)
    return res


def _stop_rule(res, h, record):
    """What the stop rule decides on the paper's friction plate: the fixture's sheet run to SHEET_CAP (or the plate's
    edge), its stop read at each of THRESHOLDS (markdown)."""
    sp = record["spread"]
    k = int(np.searchsorted(sp["t"], h["time_s"] - 1e-9))
    t = sp["t"][:k] + h["sheet"]["t"]
    r = sp["front_radius_m"][:k] + h["sheet"]["front_radius_m"]
    lines = ["**What the stop rule decides.** On the friction plate a sliding plug has no static hold: its front only "
             f"slows. The same sheet run on to {h['end_s']:.0f} s"
             + (f" (it reached the plate's edge at {h['left_plate_s']:.0f} s)" if h["left_plate_s"] is not None else "")
             + ", its stop read at three speeds of the rule (the mean front's speed over 0.5 s):", "",
             "| stop speed (mm/s) | stop time (s) | final spread (mm) |", "|---|---|---|"]
    for speed in THRESHOLDS:
        stop, _ = detect_stop(t, r, speed, STOP_WINDOW, 0.0)
        d = None if stop is None else _at(h["sheet"], stop)
        lines.append(f"| {1e3 * speed:g} | {'—' if stop is None else f'{stop:.0f}'} | {'—' if d is None else f'{1e3 * d:.0f}'} |")
        res.check(f"stop rule at {1e3 * speed:g} mm/s, the sheet from 9.0 s: final spread (m)", d)
    return "\n".join(lines)


def _runs(res, record, level):
    """The hand-over runs from t = 0 (RUNS) against the record: the table of the page's second part."""
    runs = slumpcase.stored_results(res, RUNS(level), level, frames=False)
    lines = ["**The hand-over runs** (Mix 1 from t = 0, mix1.toml, handed over at the time in the first column and "
             "run to the stop rule):", "",
             "| hand-over (s) | mean depth (mm, spacings) | h / R | Re | 3D D there, run / record - 1 | "
             "D at 15.47 s (mm): sheet, 3D record | sheet / 3D - 1 | final spread (mm) | stop (s) | wall: 3D, sheet (s) |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    last_t, last_d = _sample(record, COMPARE[-1])
    for t in HANDOVER_TIMES:
        s = runs.get(handover_run(t).label)
        if s is None or s.get("handover", {}).get("time_s") is None:
            continue
        h = s["handover"]
        _, d_rec = _sample(record, h["time_s"])
        d_run = s["spread"]["diameter_m"][-1]
        d = _at(h["sheet"], last_t)
        res.check(f"hand-over at {t:g} s: the 3D part's diameter there / the record's - 1", abs(d_run / d_rec - 1), REPRODUCED)
        res.check(f"hand-over at {t:g} s: sheet diameter / 3D run's - 1 at {last_t:.2f} s (the issue's bar, {BAR:.0%}: see the text)",
                  d / last_d - 1)
        res.check(f"hand-over at {t:g} s: growth of the diameter to {last_t:.2f} s, sheet / 3D run (not slower)",
                  (d - d_run) / (last_d - d_rec), 1.0, op=">=")
        res.check(f"hand-over at {t:g} s: final spread (m)", s["final_spread_m"])
        res.check(f"hand-over at {t:g} s: stop time (s)", s["stop_time_s"])
        stop = "—" if s["stop_time_s"] is None else f"{s['stop_time_s']:.1f}"
        lines.append(f"| {h['time_s']:g} | {1e3 * h['mean_depth_m']:.1f}, {h['mean_depth_spacings']:.2f} | {h['aspect_ratio']:.3f} | "
                     f"{h['reynolds']:.2g} | {d_run / d_rec - 1:+.2%} | {1e3 * d:.1f}, {1e3 * last_d:.1f} | {d / last_d - 1:+.2%} | "
                     f"{1e3 * s['final_spread_m']:.0f} | {stop} | "
                     f"{s['wall_time_s']:.0f}, {h['wall_time_s']:.1f} |")
    res.markdown("\n".join(lines))
