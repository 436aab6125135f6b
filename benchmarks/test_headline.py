"""The headline runs: whole slump-flow runs at the paper's resolution, timed.

The paper (section 9) took 40 h for 2.2 s of Mix 1 on 23,581 particles and
stopped at 17 s, before the concrete stopped, and 65 h for 3 s of a mix with
fibres. These benchmarks time the same runs here, with validation/scenes/mix1.toml
and mix4.toml as they read when they run:

  test_mix1_paper_run   2.2 s, the paper's 40 h run (target: under 10 minutes on
                        the 2-core machine, issue 4)
  test_mix4_paper_run   3 s of Mix 4 (590 fibres, Table 3), the paper's 65 h run
  test_mix1_to_stop     until the flow stops (validation/slumpcase.TO_STOP:
                        run.until_stopped, run.end_time = 120 s a cap: a plug
                        sliding on the paper's friction plate slows to
                        slump.stop_speed after about 68 s, and reports/validation/
                        final_spread.md sets the run's front against it): what a
                        run to the end costs against its first seconds.
                        It is a run of the validation store (cases/sweep.py),
                        so it goes on from the longest finished run of the same
                        physics there, the Mix 1 figure run below at 17 s: a copy
                        of its folder resumed with its own run and output keys
                        (solver.run.runner). Its wall time is the figure run's plus the
                        rest to the stop, and an interrupted run resumes in the
                        store, which outlives a session where runs/ is kept.
  test_mix1_handover_*  Mix 1 from t = 0 handed over to the depth-averaged sheet at
                        2, 5 and 10 s and run to the stop (run.handover_time,
                        validation/case_sheet_handover.py, whose store runs they
                        are): the run to stop of the hybrid model; its wall time is
                        the 3D part's plus the sheet's.
  test_mix{2,3,4}_handover_2s  Mixes 2-4 (mix2-4.toml) handed over at 2 s and run to the
                        stop the same way.
  test_mix1_figure_run  the validation figure run of Mix 1 (validation/slumpcase.py:
                        0.15 m/s, to the paper's 17 s), shared with make validate:
                        read where stored, run or resumed here where not. Its cost
                        to 2.2 s is recorded where its frames hold it (solver/run/runner.py,
                        since 2026-12-18).

They take hours, so they are opt-in: ``make bench-headline`` (SCC_HEADLINE=1);
``make bench`` skips them. Each run is a normal run in runs/headline/<name>/: an
interrupted benchmark resumes from its checkpoint when started again (a run of
another model revision, solver.run.runner.MODEL_REVISION, starts afresh), and the
wall time recorded (``extra_info.wall_time_s``, from the run's summary.json) is
that of all its segments together; the benchmark's own timing is the last
segment only. ``extra_info`` also holds the steps, the time-step range, the PCG
totals, the slump measurements and the particle counts.
"""
import json
import os
import platform
import shutil
from pathlib import Path

import pytest

from benchmarks.page import PAPER_S
from solver import scene
from solver.run.runner import CHECKPOINT, MODEL_REVISION, SUMMARY, Runner
from cases import sweep
from validation import case_sheet_handover, slumpcase

ROOT = Path(__file__).resolve().parents[1]
SCENES = ROOT / "validation" / "scenes"
OUT = ROOT / "runs" / "headline"
RUNS = {  # name: (scene file, overrides)
    "mix1_paper_run": ("mix1.toml", ["run.end_time=2.2", "output.every=0.1"]),
    "mix4_paper_run": ("mix4.toml", ["run.end_time=3", "output.every=0.1"]),
}
STORE_RUNS = {  # name: sweep.Run of the validation store, which extends them (sweep.run_one)
    slumpcase.TO_STOP.label: slumpcase.TO_STOP,
    # the run to stop handed over to the depth-averaged sheet (validation/case_sheet_handover.py), at each time
    **{r.label: r for r in case_sheet_handover.RUNS("full")},
    # Mixes 2-4 the same way, handed over at 2 s (issue 51: the hybrid's cost for each mix)
    **{r.label: r for r in (case_sheet_handover.handover_run(2.0, f"mix{m}.toml") for m in (2, 3, 4))},
}
FIGURE_RUN = "mix1_figure_run"

pytestmark = pytest.mark.skipif(os.environ.get("SCC_HEADLINE") != "1", reason="hours: run with make bench-headline (SCC_HEADLINE=1)")


def _of_this_model(folder):
    """Keep ``folder`` if its run is of this solver's model revision (or it holds none yet); else delete it, so the run starts afresh."""
    if (folder / SUMMARY).exists() and json.loads((folder / SUMMARY).read_text()).get("model_revision") != MODEL_REVISION:
        shutil.rmtree(folder)


def _run(name):
    out = OUT / name
    _of_this_model(out)
    resume = (out / CHECKPOINT).exists()
    with open(OUT / f"{name}.log", "a") as log:
        file, overrides = RUNS[name]
        Runner(scene.load(SCENES / file, overrides), out, resume=resume, stream=log).run()
    return json.loads((out / SUMMARY).read_text())


def _store_run(r):
    """The summary of the sweep.Run ``r`` of the validation store (cases/sweep.py), run or resumed there if not
    finished; a new one goes on from the longest finished run of its physics stored there."""
    folder = r.folder("full")
    sweep.run_one(sweep.SCENES / r.scene, r.overrides, folder)
    return json.loads((folder / SUMMARY).read_text()) | {"overrides": list(r.overrides)}


def _figure_run():
    """The Mix 1 figure run (0.15 m/s, to 17 s), run first since the run to stop goes on from it."""
    return _store_run(slumpcase.runs("mix1.toml", "full")[0])


def _headline(name):
    if name == FIGURE_RUN:
        return _figure_run()
    if name == slumpcase.TO_STOP.label:
        _figure_run()
    if name in STORE_RUNS:
        return _store_run(STORE_RUNS[name])
    return _run(name)


@pytest.mark.parametrize("name", sorted(RUNS) + sorted(STORE_RUNS) + [FIGURE_RUN])
def test_headline(benchmark, name):
    OUT.mkdir(parents=True, exist_ok=True)
    summary = benchmark.pedantic(_headline, args=(name,), rounds=1, iterations=1)
    handed = (summary.get("handover") or {}).get("time_s") is not None
    sheet = summary["handover"] if handed else None
    wall = summary["wall_time_s"] + (sheet["wall_time_s"] if handed else 0.0)  # a hand-over run: the 3D part and the sheet
    benchmark.extra_info.update({
        "scene": RUNS[name][0] if name in RUNS else STORE_RUNS[name].scene if name in STORE_RUNS else "mix1.toml",
        "overrides": summary.get("overrides", RUNS[name][1] if name in RUNS else None),
        "cost_to_2.2_s": sweep.cost_to(summary, 2.2),  # (steps, wall s) at the paper's 2.2 s, where the frame holds it
        "model_revision": summary.get("model_revision"),  # the page marks a run of an earlier model
        "particles": summary["particles"],
        "simulated_s": summary["time_s"],
        "wall_time_s": wall,
        "wall_per_simulated_s": wall / summary["time_s"] if summary["time_s"] else None,
        "paper_wall_time_s": PAPER_S.get(name),
        "steps": summary["steps"],
        "dt_s": summary["dt_s"],
        "pcg_iterations": summary["pcg_iterations"],
        "effects_max": summary["effects_max"],
        "time_split_s": summary.get("time_split_s", {}),
        "t500_s": summary.get("t500_s"), "final_spread_m": summary.get("final_spread_m"),
        "stopped": summary.get("stopped"), "stop_time_s": summary.get("stop_time_s"),
        "handover": None if not handed else {"time_s": sheet["time_s"], "sheet_end_s": sheet["end_s"],
                                             "sheet_wall_time_s": sheet["wall_time_s"], "three_d_wall_time_s": summary["wall_time_s"]},
        "threads": {k: os.environ.get(k) for k in ("NUMBA_NUM_THREADS", "OMP_NUM_THREADS")},
        "machine": f"{platform.machine()}, {os.cpu_count()} CPUs",
    })
    assert summary["status"] == "finished"
