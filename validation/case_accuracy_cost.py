"""# What accuracy costs in the slump test: t500 and the spread against wall time, one curve per knob

**What it checks.** What each knob of the solve (the Picard and viscous PCG
tolerances, the Papanastasiou regularisation, the kernel correction, the
inexact Picard iterates) adds to or saves from the error of the observables
a user of the slump test reads: the spread at the end of the run and, at the
full level, t500. It is the slump-test counterpart of
`reports/verification/accuracy_cost.md`, which puts the error of the Bingham
channel against wall time for each knob.

**Problem.** Mix 1 (`validation/scenes/mix1.toml`), homogeneous, as in
`case_resolution.py`. Each knob is turned away from its default, one at a
time; a knob's curve shows what turning it adds or saves.

**Reference.** There is no exact answer. The finest resolution of
`case_resolution.py` stands in for it (the nearest thing to the exact answer
that there is). A knob's error is its run's value minus that run's value; the
default's own error is the discretisation's.

**Setup.**

- Full level: lift 0.15 m/s to 3 s (`slumpcase.STUDY_END`); the solver knobs
  at 5,895 particles (the coarsest count of the resolution study); the finest
  value at 47,162.
- Quick level: the quick set-up of the figure cases (1,000 particles, 1 m/s,
  0.25 s: validation/slumpcase.py); the finest at 2,000 particles.
- The runs of `case_resolution.py` make the resolution curve.

| knob | key | full level | quick level (the test) | default |
|---|---|---|---|---|
| Picard tolerance | `viscosity.nonlinear_tolerance` | 1e-2, 1e-4 | 1e-2, 1e-4 | 1e-3 |
| viscous PCG tolerance | `viscosity.tolerance` | 1e-3, 1e-4, 1e-6 | 1e-3 | 1e-5 (the mix scenes') |
| regularisation m (s) | `material.papanastasiou_m` | 1e3, 1e4 | 1e3 | 1e5 (the paper's) |
| kernel correction | `kernel.correction` | false | false | true |
| inexact Picard iterates | `viscosity.nonlinear_forcing` | 0.05, 0.1 | 0.1 | 0 |

A knob is one line of `KNOBS`; its runs join the case matrix (cases/sweep.py).

**Comparison.** Each setting's error is set against its wall time, in a table
and a figure: which setting is cheapest for a given error is what they show.
The wall time is the run's own. The runs share the machine through the sweep
(one run per core), so times move by 15 % or so from run to run.

**Tolerances.** One check: the default settings solve the discrete model to
within the reading of the test. Their spread at the end lies within 10 mm
(EN 12350-8 reads the spread to 10 mm) of the spread with the Picard
iteration ten times tighter. Every other value is reported, not judged.

**What the quick level showed** (this machine, with the unilateral wall
contact of solver/step/projection.py and no friction across the wall pairs it
releases). The default's error, the discretisation's, is 7 mm; against it
the solver knobs move the spread by at most 1.4 mm. Without the kernel
correction the error is 28 mm.

| run | spread at 0.25 s | wall time |
|---|---|---|
| 2,000 particles (the finest) | 470 mm | |
| 1,000 particles, default | 463 mm (7 mm short) | 8 s |
| 500 particles | 20 mm short | |
| Picard 1e-2 | 464 mm | 6 s |
| Picard 1e-4 | 463 mm | 8 s |
| PCG 1e-3 | 465 mm | |
| m = 1e3 s | the default's, to 0.1 mm | |
| no kernel correction | 442 mm (28 mm short: four times the default's error) | the same cost |

At this size the default's tolerances cost nothing that the resolution would
not dwarf; the full level says whether that holds at 5,895 particles. Under
the earlier wall contacts the same runs spread to 366 mm at the default with
friction across released pairs (the lifted cone dragged the concrete that had
left its wall), and to 441 mm in 20 s with the bilateral contact (its suction
threw the concrete out faster, in more and shorter steps).
"""
import math

from cases import sweep
from . import case_resolution, slumpcase

KNOBS = {  # name: (scene key, {level: values}, the default as the scenes have it)
    "Picard tolerance": ("viscosity.nonlinear_tolerance", {"full": [1e-2, 1e-4], "quick": [1e-2, 1e-4]}, 1e-3),
    "viscous PCG tolerance": ("viscosity.tolerance", {"full": [1e-3, 1e-4, 1e-6], "quick": [1e-3]}, 1e-5),
    "regularisation m (s)": ("material.papanastasiou_m", {"full": [1e3, 1e4], "quick": [1e3]}, 1e5),
    "kernel correction": ("kernel.correction", {"full": [False], "quick": [False]}, True),
    "inexact Picard iterates": ("viscosity.nonlinear_forcing", {"full": [0.05, 0.1], "quick": [0.1]}, 0.0),
}
REFERENCE = ("Picard tolerance", 1e-4)  # the default's solve, ten times tighter
READING = 0.01  # m: EN 12350-8 reads the spread to 10 mm


def _value(v):
    return str(v).lower() if isinstance(v, bool) else f"{v:g}"


def _base(level):
    """The default run: the resolution study's coarsest (full) or the figure cases' 1,000-particle fast lift (quick)."""
    return case_resolution.RUNS(level)[0 if level == "full" else 1]


def _knob_runs(level):
    """{(knob, value): Run} for every knob setting but the default."""
    base = _base(level)
    return {(name, v): sweep.Run(f"{base.label}-{key.split('.')[1]}-{_value(v)}", base.scene, base.overrides + (f"{key}={_value(v)}",))
            for name, (key, values, _) in KNOBS.items() for v in values[level]}


def RUNS(level):
    return case_resolution.RUNS(level) + list(_knob_runs(level).values())


def _observables(level):
    end = slumpcase.study_end(level)
    out = {f"spread at {end:g} s (m)": lambda s: sweep.spread_at(s, end)}
    if level == "full":
        out["t500 (s)"] = lambda s: s["t500_s"] if s.get("t500_s") is not None else math.nan
    return out


def run(level):
    from cases.framework import Result

    res = Result("accuracy_cost", level)
    knob_runs = _knob_runs(level)
    summaries = sweep.results(RUNS(level), level)
    resolution = [summaries[r.label] for r in case_resolution.RUNS(level)]
    base, finest = summaries[_base(level).label], resolution[-1]
    observables = _observables(level)
    curves = {"resolution": [(f"{s['particles']['fluid']} particles", s) for s in resolution]}
    for name, (_, values, default) in KNOBS.items():
        points = [(_value(v), summaries[knob_runs[(name, v)].label]) for v in values[level]] + [(f"{_value(default)} (default)", base)]
        curves[name] = sorted(points, key=lambda p: p[1]["wall_time_s"])
    for s in summaries.values():
        slumpcase.check_finished(res, s["folder"].rsplit("/", 1)[-1], s)
    first = next(iter(observables))
    reference = summaries[knob_runs[REFERENCE].label]
    res.check(f"{first}: default minus Picard tolerance {REFERENCE[1]:g}, abs (m)",
              abs(observables[first](base) - observables[first](reference)), READING)
    head = " | ".join(f"{o} | error" for o in observables)
    lines = [f"The error: the value minus the finest run's ({finest['particles']['fluid']} particles).", "",
             f"| knob | setting | {head} | steps | wall time (s) |", "|---|---|" + "---|---|" * len(observables) + "---|---|"]
    for knob, points in curves.items():
        for setting, s in points:
            cells = " | ".join(f"{f(s):.4g} | {f(s) - f(finest):+.3g}" for f in observables.values())
            lines.append(f"| {knob} | {setting} | {cells} | {s['steps']} | {s['wall_time_s']:.0f} |")
    for o, f in observables.items():
        res.check(f"{o}: default minus the finest run", f(base) - f(finest))
    res.markdown("## Error against wall time\n\n" + "\n".join(lines))
    _figure(res, curves, observables, finest)
    return res


def _figure(res, curves, observables, finest):
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, len(observables), figsize=(5.2 * len(observables), 3.8), squeeze=False)
    for ax, (o, f) in zip(axes[0], observables.items()):
        for knob, points in curves.items():
            pts = [(s["wall_time_s"], abs(f(s) - f(finest))) for _, s in points if s is not finest]
            ax.plot(*zip(*pts), "o-", label=knob)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("wall time of the run (s)")
        ax.set_ylabel(f"|{o} - finest run's|")
        ax.legend(fontsize=7)
    fig.tight_layout()
    res.figure("accuracy_cost.png", fig)
