"""The case matrix (validation/sweep.py): one run per resolved scene, reused while its inputs hold, resumed when cut.

Setup: the shipped column collapse (validation/scenes/column_collapse.toml) at a
spacing of 0.025 m (a few hundred particles), to 0.05 s, in a temporary store.
"""
import json

import pytest

from solver.run import CHECKPOINT, SUMMARY
from validation import sweep

TINY = ("resolution.spacing=0.025", "run.end_time=0.05", "output.every=0.025")


def tiny(label="column", *more):
    return sweep.Run(label, "column_collapse.toml", TINY + more)


def test_the_key_is_the_resolved_scene():
    """Same inputs, same run; an override equal to the default is the same input; any other change is a new run."""
    assert tiny().key() == tiny("other label").key()
    assert tiny("column", "run.max_steps=10000000").key() == tiny().key()  # solver default, spelled out
    assert tiny("column", "material.plastic_viscosity=50").key() != tiny().key()


def test_results_runs_once_then_reuses(tmp_path):
    """A finished run is read back, not run again (its summary is untouched); two labels of one scene share a run."""
    first = sweep.results([tiny()], "quick", store=tmp_path)["column"]
    assert first["status"] == "finished" and first["time_s"] == pytest.approx(0.05)
    summary = tmp_path / "quick" / f"column_collapse-{tiny().key()}" / SUMMARY
    stamp = summary.stat().st_mtime_ns
    again = sweep.results([tiny(), tiny("the same run, another label")], "quick", store=tmp_path)
    assert summary.stat().st_mtime_ns == stamp and list(again) == ["column", "the same run, another label"]
    assert again["column"]["folder"] == again["the same run, another label"]["folder"]
    assert sweep.status(summary.parent) == "finished"


def test_an_interrupted_run_resumes_from_its_checkpoint(tmp_path, monkeypatch):
    """A run killed after its first frame (Ctrl-C in the 12th step) is resumed from that frame, not restarted.

    Verdict: "resumable" after the interruption; then finished at 0.05 s, and its
    step count and wall time are those of both segments (the first segment's
    steps are not run again: the total equals an uninterrupted run's).
    """
    from solver.simulation import Simulation

    whole = sweep.results([tiny("whole")], "quick", store=tmp_path / "a")["whole"]
    step, calls = Simulation.step, []

    def interrupted(self, *args, **kwargs):
        calls.append(1)
        if len(calls) == 12:
            raise KeyboardInterrupt
        return step(self, *args, **kwargs)

    monkeypatch.setattr(Simulation, "step", interrupted)
    with pytest.raises(KeyboardInterrupt):
        sweep.results([tiny()], "quick", store=tmp_path / "b")
    monkeypatch.setattr(Simulation, "step", step)
    folder = tiny().folder("quick", tmp_path / "b")
    assert sweep.status(folder) == "resumable"
    assert json.loads((folder / SUMMARY).read_text())["time_s"] == pytest.approx(0.025)

    done = sweep.results([tiny()], "quick", store=tmp_path / "b")["column"]

    assert done["status"] == "finished" and done["time_s"] == pytest.approx(0.05)
    assert done["steps"] == whole["steps"]


def test_execute_runs_the_matrix_on_a_local_dask_cluster(tmp_path):
    """Two runs on two single-threaded worker processes, both finished; a second call runs nothing."""
    runs = [tiny("a"), tiny("b", "material.plastic_viscosity=50")]
    said = []
    states = sweep.execute(runs, "quick", workers=2, store=tmp_path, say=said.append)
    assert sorted(states.values()) == ["finished", "finished"]
    assert any("2 to run" in s for s in said)
    said.clear()
    sweep.execute(runs, "quick", workers=2, store=tmp_path, say=said.append)
    assert said == ["[sweep] 2 runs: 2 done and reused, 0 to run (quick)"]
