"""What the slump-flow figure cases share: their runs, the paper's comparisons, the figures.

A figure case (``case_mix1_flow.py`` and its siblings) names a mix scene of
``validation/scenes/`` and the flow times of the paper's figures; this module
gives it the two runs (lift at 0.15 and 1 m/s, paper section 9) at either level,
the checks that hold of every slump run and the lift-speed effect the paper
describes, and the figures: top and side views at the figure times
(validation/render.py) and the spread against time for both lift speeds.

Levels. ``full``: the scene as it is (the paper's 23,581 particles, to 17 s).
``quick`` (pytest, ``make validate-quick``): 1,000 particles on a 0.5 m plate,
to 0.25 s, without the aggregates, which need 20,508 particles to be resolved
(solver/effects/aggregates.py); the fibre mixes keep their fibres (5 and 25). The
quick runs check the machinery and what holds of any run; they cannot reach
500 mm, and the comparison with the paper is the full level's.
"""
import math
from pathlib import Path

import numpy as np

from solver.measure import slump
from solver.run.io import VTKHDFSeries
from solver.core.particles import FLUID

from cases import sweep

SPEEDS = (0.15, 1.0)  # m/s, the paper's two cone-lift rates
QUICK = ("resolution.particles=1000", "plate.size=0.5", "output.every=0.05")
QUICK_END = 0.25  # s, run.end_time of the quick runs
EN_DIAMETERS = 0.05  # m: EN 12350-8 repeats a test whose two diameters differ by more than 50 mm
PAPER_PARTICLES = 23581
STEADY_DECREASE = 1e-3  # m: the front "never recedes", read to a tenth of EN 12350-8's 10 mm reading step
# m, EN 12350-8's cone at the plate. Until the spread first exceeds it, the outermost concrete is the layer
# against the cone's wall, which the lifted cone drags up its 1:6 slope and so inwards: at 1 m/s and the quick
# level's 1,000 particles the bottom ring rose 5-9 mm in 0.05 s and came in by 1.5 mm. The spread is the flow's
# from then on.
CONE_BASE_DIAMETER = 0.2


# s: run.end_time of the full-level studies (sensitivity, resolution, accuracy cost; the smoothing study, the paper's
# configuration, goes on to 17 s); the figure runs go to the paper's 17 s. At the paper's resolution the Mix 1 run reached 3 s in 47 minutes of wall time and 7 s in 3
# hours, every later second of creeping flow costing 20-25 minutes (runs/sweep/full, 2026-12-17, plain Picard; Anderson
# saves a sixth to a third of the creeping flow's work after 8 s); with the viscous PCG of 2026-12-18 it reached 3 s in
# 14 minutes, 7 s in 37 and 17 s in 2.1 hours: sixteen study runs to 17 s would still take this machine 1.4 days. By 3 s
# t500 is long past (0.64 s) and the spread has done nine tenths of its growth to 7 s (554 mm against 603 mm; 200 mm at
# the start), so the studies compare the flow where their differences arise, and say so.
STUDY_END = 3.0


def study_end(level):
    """The time (s) at which a study case compares its runs: STUDY_END (full) or the quick runs' end."""
    return QUICK_END if level == "quick" else STUDY_END


def study(run, level):
    """``run`` ended at the level's study end (full: STUDY_END; a quick run ends there already)."""
    return run if level == "quick" else sweep.Run(run.label, run.scene, run.overrides + (f"run.end_time={STUDY_END:g}",))


# The coarse Mix 1 run of make test (validation/test_coarse_slump.py): 5,000 particles for 1 s, homogeneous (the
# aggregates need 20,508 particles) and in the ring fill its numbers were measured on. It runs in the quick matrix.
COARSE_MIX1 = sweep.Run("mix1-coarse", "mix1.toml", (
    "resolution.particles=5000", "run.end_time=1.0", "output.every=0.05", 'effects=["gravity", "viscosity"]',
    "cone.placement=conformal", "resolution.packing=0"))


# The run to stop (benchmarks/test_headline.py, case_final_spread.py): Mix 1 at the paper's resolution and lift speed
# until the flow stops (run.until_stopped), 120 s a cap, a frame every 0.5 s. In the store it goes on from the Mix 1
# figure run at 17 s (sweep.run_one: the longest finished run of the same physics).
TO_STOP = sweep.Run("mix1_to_stop", "mix1.toml", ("run.end_time=120", "run.until_stopped=true", "output.every=0.5"))


def runs(scene, level):
    """The two runs (0.15 and 1 m/s) of ``scene`` (a file of validation/scenes/) at ``level``."""
    from solver import scene as scenes

    mix = scene.removesuffix(".toml")
    extra = ()
    if level == "quick":
        effects = [e for e in scenes.load(sweep.SCENES / scene)["effects"] if e != "aggregates"]
        extra = QUICK + (f"run.end_time={QUICK_END:g}", "effects=[" + ", ".join(f'"{e}"' for e in effects) + "]")
    return [sweep.Run(f"{mix}-lift{speed:g}", scene, extra + (f"cone.lift_speed={speed:g}",)) for speed in SPEEDS]


def frame_near(summary, t):
    """(time, points, arrays) of the stored frame nearest ``t`` (s)."""
    series = VTKHDFSeries(f"{summary['folder']}/particles.vtkhdf")
    times = np.array(series.times())
    return series.read(int(np.argmin(np.abs(times - t))))


def seconds(x):
    """A time (s) in a table: two decimals, a dash where there is none."""
    return "—" if x is None else f"{x:.2f}"


def diameter_time(summary, diameter=0.5):
    """Time (s) from the start of the lift until the spread's diameter (EN 12350-8's reading, the mean of d1 and d2)
    first reaches ``diameter`` (m); None if it has not. The paper's wording of t500, "the time for the SCC mix to
    spread to a diameter of 500 mm" (its section 1), where EN 12350-8's t500 (``t500_s``) is the first touch of the
    circle by any of the front."""
    sp = summary["spread"]
    return slump.t500(sp["t"], 0.5 * np.asarray(sp["diameter_m"]), summary.get("lift_start_s", 0.0), radius=0.5 * diameter)


def moments(summary, times):
    """The figure times: a number is a flow time (s), "t500" the time the spread reached 500 mm (the last frame if never).
    A run that ended before a flow time shows its last frame for it; an unfinished one (``--stored``) leaves it out."""
    out = []
    for t in times:
        if t != "t500" and t > summary["time_s"] + 1e-9 and summary["status"] == sweep.UNFINISHED:
            continue
        if t == "t500":
            t5 = summary.get("t500_s")
            out.append(("at 500 mm" if t5 is not None else f"500 mm not reached, t = {summary['time_s']:.2f} s",
                        t5 if t5 is not None else summary["time_s"]))
        else:
            out.append((f"t = {min(t, summary['time_s']):g} s", min(t, summary["time_s"])))
    return out


def stored_results(res, wanted, level, frames=True):
    """The summaries of the runs ``wanted`` that are there (sweep.results with partial=True: under ``--stored``, an
    unfinished one to its last checkpoint), each one not there or not finished recorded on the page (Result.lacks).
    ``frames=False``: the case reads no frames, and a run's record may stand in for it (:func:`note_records`)."""
    summaries = sweep.results(wanted, level, partial=True, frames=frames)
    note_records(res, summaries)
    for r in wanted:
        s = summaries.get(r.label)
        if s is None:
            res.lacks(f"{r.label}: not run")
        elif s["status"] == sweep.UNFINISHED:
            res.lacks(f"{r.label}: unfinished, stored to t = {s['time_s']:.2f} s of {s['scene']['run']['end_time']:g} s "
                      f"(step {s['steps']}, {s['wall_time_s'] / 3600:.1f} h of wall time)")
    return summaries


def note_records(res, summaries):
    """Name on the page the runs read from their records (cases/sweep.py), not from this checkout's store."""
    kept = [f"{label} (`{Path(s['record']).name}`)" for label, s in summaries.items() if s.get("record")]
    if kept:
        res.markdown("**Runs read from their records** (`reports/validation/runs/`: each the summary of a run that this "
                     "checkout's store does not hold, or holds less far, as the checkout that ran it kept it): " + ", ".join(kept) + ".")


def check_finished(res, label, s):
    """The run finished (no blow-up); not checked of one still going (``--stored``), which Result.lacks lists."""
    if s["status"] != sweep.UNFINISHED:
        res.check(f"{label}: the run finished (no blow-up)", 0.0 if s["status"] == "finished" else 1.0, 0.0)


def _largest_decrease(x):
    """The largest fall of the series x below its running maximum (0 for an empty one)."""
    return float(np.max(np.maximum.accumulate(x) - x)) if len(x) else 0.0


def run_checks(res, summaries, monotone=True):
    """What holds of every slump run: it finished, its front never recedes once beyond the cone's base, its two
    diameters agree.

    The front is the mean over 5-degree sectors of the farthest particle's distance from the axis (solver.measure.slump),
    checked as a diameter. The EN reading, the mean of the largest diameter d1 and the one at 90 degrees to it, is
    reported, not checked: when the direction of d1 turns, d2 is taken along another direction and may jump down
    while no concrete moves back (Mix 1, 0.15 m/s, 23,581 particles, 2.42 s: d2 from 540.7 to 537.5 mm as d1 grew
    from 546.3 to 546.7 mm; the reading fell 1.4 mm, the mean front diameter did not fall).
    ``monotone=False`` reports the front's largest recession instead of checking it (a numerical variant whose
    effect on the front is what a page measures: the velocity smoothing).
    """
    for label, s in summaries.items():
        check_finished(res, label, s)
        d = np.asarray(s["spread"]["diameter_m"])
        inside = np.nonzero(d <= CONE_BASE_DIAMETER)[0]
        free = inside[-1] + 1 if len(inside) else 0  # the first sample beyond the cone's base
        if free:
            res.check(f"{label}: largest decrease of the spread within the cone's base (m)", _largest_decrease(d[:free]), None)
        front = 2.0 * np.asarray(s["spread"]["front_radius_m"])
        res.check(f"{label}: largest decrease of the mean front diameter beyond the cone's base (m)", _largest_decrease(front[free:]),
                  STEADY_DECREASE if monotone else None)
        res.check(f"{label}: largest decrease of the spread (EN reading) beyond the cone's base (m)", _largest_decrease(d[free:]))
        gap = np.abs(np.asarray(s["spread"]["d1_m"]) - np.asarray(s["spread"]["d2_m"]))
        res.check(f"{label}: largest difference of the two perpendicular diameters (m)", float(gap.max()), EN_DIAMETERS)


def checks(res, summaries):
    """What holds of every slump run, and the lift-speed effect the paper describes (section 9.1), where both ran."""
    run_checks(res, summaries)
    if len(summaries) < 2:
        return
    slow, fast = (summaries[k] for k in sorted(summaries, key=lambda k: float(k.split("lift")[1])))
    early = min(0.2, slow["time_s"], fast["time_s"])
    # Paper: "a slightly larger flow diameter associated with the higher speed of lift ... at 0.2 s". Checked at
    # the paper's resolution only: at the quick level's 1,000 particles the cone's upper radius is 3 spacings, and
    # the layer sheared against the lifted cone is not resolved (the cone carries concrete up: see the page).
    full = slow["particles"]["fluid"] >= PAPER_PARTICLES
    res.check(f"spread at {early:g} s, lift 1 m/s minus 0.15 m/s (m): the faster lift spreads first",
              sweep.spread_at(fast, early) - sweep.spread_at(slow, early), 0.0 if full else None, op=">=")
    late = min(17.0, slow["time_s"], fast["time_s"])
    if late >= 3.0:  # "the effect of the lifting rate on the flow diameter diminishes after a few seconds"
        res.check(f"spread at {late:g} s, abs(1 m/s minus 0.15 m/s) (m)",
                  abs(sweep.spread_at(fast, late) - sweep.spread_at(slow, late)), EN_DIAMETERS)


def spread_table(summaries, times=(0.2, 1.0, 2.2, 3.0, 5.0, 10.0, 17.0)):
    lines = ["| run | particles | " + " | ".join(f"spread at {t:g} s (mm)" for t in times) + " | t500 (s) | stopped at (s) | wall time (s) |",
             "|---|---|" + "---|" * (len(times) + 3)]
    for label, s in summaries.items():
        spreads = (sweep.spread_at(s, t) for t in times)
        cells = [f"{1000 * d:.0f}" if math.isfinite(d) else "—" for d in spreads]
        t5 = s.get("t500_s")
        lines.append(f"| {label} | {s['particles']['fluid']} | " + " | ".join(cells) +
                     f" | {seconds(t5)} | {seconds(s.get('stop_time_s'))} | {s['wall_time_s']:.0f} |")
    return "\n".join(lines)


def layer_table(summaries):
    """The layer against the spacing at each run's last frame: how many particles thick it is, and how still its
    bottom layer sits on the plate against the speed of the front."""
    lines = ["| run | t (s) | spacing r0 (mm) | largest thickness (r0) | at half the front radius (r0) | at 0.9 of it (r0) | "
             "front speed (mm/s) | bottom layer (z < r0): vertical speed, 99th percentile and largest (mm/s) |",
             "|---|---|---|---|---|---|---|---|"]
    for label, s in summaries.items():
        r, h = (np.asarray(s["height_profile"][k]) for k in ("r_m", "h_m"))
        if not len(r):
            continue
        r0, front = s["spacing_m"], s["final_front_radius_m"]
        at = [h.max() / r0] + [np.interp(f * front, r, h) / r0 for f in (0.5, 0.9)]
        t, radius = np.asarray(s["spread"]["t"]), np.asarray(s["spread"]["front_radius_m"])
        late = t >= t[-1] - 0.5  # the mean front radius over the last half second
        speed = (radius[late][-1] - radius[late][0]) / (t[late][-1] - t[late][0]) if late.sum() > 1 else math.nan
        _, x, a = frame_near(s, s["time_s"])
        vz = np.abs(a["velocity"][(a["kind"] == FLUID) & (x[:, 2] < r0), 2])
        lines.append(f"| {label} | {s['time_s']:.2f} | {1000 * r0:.2f} | " + " | ".join(f"{v:.1f}" for v in at) +
                     f" | {1000 * speed:.1f} | {1000 * np.percentile(vz, 99):.1f}, {1000 * vz.max():.1f} |")
    return "\n".join(lines)


def snapshots(res, name, summaries, times, extent=0.45):
    """One figure: a row per run and figure time, top and side views (the paper's Figs. 6-8, 11-16)."""
    import matplotlib.pyplot as plt

    from . import render

    rows = [(label, what, t) for label, s in summaries.items() for what, t in moments(s, times)]
    fig, axes = plt.subplots(len(rows), 2, figsize=(6.4, 3.0 * len(rows)), squeeze=False)
    for (label, what, t), ax in zip(rows, axes):
        t_frame, x, a = frame_near(summaries[label], t)
        for k, view in enumerate(render.VIEWS):
            ax[k].imshow(render.picture(x, a["kind"], a["tag"], view, extent, size=(400, 400)))
            ax[k].set_axis_off()
            ax[k].set_title(f"{label}: {what} ({view}, frame {t_frame:.2f} s)", fontsize=6)
    fig.tight_layout()
    res.figure(name, fig)


def spread_plot(res, name, summaries, paper=None):
    """Spread against time for both lift speeds (the lift-speed effect), with the paper's points."""
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 3.6))
    for label, s in summaries.items():
        ax.plot(s["spread"]["t"], 1000 * np.asarray(s["spread"]["diameter_m"]), label=label)
    for t, d, text in paper or []:
        ax.plot([t], [d], "k*", ms=9)
        ax.annotate(text, (t, d), fontsize=7, xytext=(4, -10), textcoords="offset points")
    ax.axhline(500, color="0.6", lw=0.8, ls=":")
    ax.set_xlabel("time from the start of the lift (s)")
    ax.set_ylabel("spread diameter (mm)")
    ax.legend(fontsize=7)
    res.figure(name, fig)


KS_CRITICAL = 1.628  # two-sample Kolmogorov-Smirnov critical value c(alpha) at alpha = 1 %


def fibre_checks(res, summaries):
    """Fibres (Figs. 11-16): do they stay homogeneously distributed, and how do they orient over time?

    Homogeneity, the paper's claim ("the fibres stay homogeneously distributed at
    all times"): the distances r of the fibre ends from the axis against those
    of the matrix particles (tag 0), two-sample Kolmogorov-Smirnov at the first
    and the last frame. The placement is not homogeneous to start with: both
    ends must lie inside the cone, so an end next to its wall needs a fibre
    pointing inwards, and the ends are thinner there than the matrix (at the
    quick level's 50 ends of Mix 4, p = 0.0098 at t = 0). What the flow must not
    do is segregate them further: the KS distance may grow from the first frame
    to the last by at most the two-sample critical value at the 1 % level,
    1.628 sqrt((n + m) / (n m)). Orientation: the components of the orientation tensor <p p> in the
    local frame (e_r, e_phi, e_z) at each fibre's centre (solver/measure/statistics.py),
    at every frame; isotropic is 1/3 each.
    """
    import matplotlib.pyplot as plt

    from solver.effects import fibres
    from solver.measure import statistics

    fig, axes = plt.subplots(1, 2, figsize=(10, 3.6))
    for label, s in summaries.items():
        series = VTKHDFSeries(f"{s['folder']}/particles.vtkhdf")
        times, a_rr, a_zz, tests = [], [], [], []
        for k in range(series.n_steps):
            t, x, arr = series.read(k)
            fluid = arr["kind"] == FLUID
            first, second = fibres.pairs(arr["tag"])
            g = statistics.fibre_geometry(x, first, second)
            local = statistics.cylindrical_directions(g.directions, g.centres)
            A = statistics.orientation_tensor(local).tensor
            times.append(t), a_rr.append(A[0, 0]), a_zz.append(A[2, 2])
            if k in (0, series.n_steps - 1):
                ends = statistics.radial_distance(x[np.concatenate([first, second])])
                matrix = statistics.radial_distance(x[fluid & (arr["tag"] == 0)])
                tests.append(statistics.compare(ends, matrix))
                res.check(f"{label}: KS p-value, fibre ends against the matrix, distance from the axis, t = {t:.2f} s",
                          tests[-1].ks_pvalue)
        n, m = tests[-1].n1, tests[-1].n2
        res.check(f"{label}: growth of the KS distance, fibre ends against the matrix, t = 0 to {t:.2f} s",
                  tests[-1].ks_statistic - tests[0].ks_statistic, KS_CRITICAL * math.sqrt((n + m) / (n * m)))
        res.check(f"{label}: A_zz of the fibres, t = {t:.2f} s (isotropic 1/3)", a_zz[-1])
        axes[0].plot(times, a_zz, label=f"{label}, A_zz")
        axes[0].plot(times, a_rr, ls="--", label=f"{label}, A_rr")
        axes[1].hist(np.degrees(np.arctan2(np.abs(local[:, 2]), np.hypot(local[:, 0], local[:, 1]))), bins=9, range=(0, 90),
                     histtype="step", density=True, label=f"{label}, t = {t:.2f} s")
    axes[0].axhline(1 / 3, color="0.6", lw=0.8, ls=":")
    axes[0].set_xlabel("time (s)")
    axes[0].set_ylabel("orientation tensor component")
    axes[0].legend(fontsize=7)
    axes[1].set_xlabel("out-of-plane angle of a fibre (deg)")
    axes[1].set_ylabel("density (1/deg)")
    th = np.linspace(0, 90, 91)
    axes[1].plot(th, np.cos(np.radians(th)) * np.pi / 180, "k:", lw=0.8, label="isotropic")
    axes[1].legend(fontsize=7)
    res.figure(f"{next(iter(summaries)).split('-')[0]}_flow_fibres.png", fig)


def figure_case(name, scene, times, level, paper=None, fibre_set=False):
    """The whole of a figure case: its two runs, the checks, the spread table and the figures, as a Result.

    ``paper``: (t, diameter in mm, text) points of the paper on the spread plot;
    ``fibre_set``: the fibres' homogeneity and orientation (Mixes 2 and 4).
    """
    from cases.framework import Result

    res = Result(name, level)
    summaries = stored_results(res, runs(scene, level), level)
    checks(res, summaries)
    if fibre_set:
        fibre_checks(res, summaries)
    res.markdown("## Spread against time\n\n" + spread_table(summaries))
    res.markdown("## The layer against the spacing\n\nAt each run's last frame: the height of the concrete (solver.measure.slump's "
                 "height profile, the tops of its columns) in spacings, its largest and at two fractions of the mean front "
                 "radius; the front's speed over the last half second; and the vertical speed of the particles on the plate, "
                 "which a layer at rest on it would not have.\n\n" + layer_table(summaries))
    snapshots(res, f"{name}_views.png", summaries, times)
    spread_plot(res, f"{name}_spread.png", summaries, paper=paper)
    return res
