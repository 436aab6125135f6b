"""The case matrix (cases/sweep.py): one run per resolved scene, reused while its inputs hold, resumed when cut.

Setup: the shipped column collapse (validation/scenes/column_collapse.toml) at a
spacing of 0.025 m (a few hundred particles), to 0.05 s, in a temporary store.
"""
import json
from pathlib import Path

import pytest

from solver import scene as scenes
from solver.run.runner import SUMMARY, _jsonable
from cases import sweep

MIX1 = Path(__file__).resolve().parents[1] / "validation" / "scenes" / "mix1.toml"
TINY = ("resolution.spacing=0.025", "run.end_time=0.05", "output.every=0.025")


def tiny(label="column", *more):
    return sweep.Run(label, "column_collapse.toml", TINY + more)


def cut(store, monkeypatch):
    """Run tiny() into ``store`` and stop it as Ctrl-C would in its 12th step, after its first frame (0.025 s)."""
    from solver.step.simulation import Simulation

    step, calls = Simulation.step, []

    def interrupted(self, *args, **kwargs):
        calls.append(1)
        if len(calls) == 12:
            raise KeyboardInterrupt
        return step(self, *args, **kwargs)

    monkeypatch.setattr(Simulation, "step", interrupted)
    with pytest.raises(KeyboardInterrupt):
        sweep.results([tiny()], "quick", store=store)
    monkeypatch.setattr(Simulation, "step", step)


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


def test_each_frame_records_the_cost_to_it(tmp_path):
    """The steps and wall time to a frame (what a study reads of a run that goes on past its time): none at the start,
    all the run's steps at its last frame, between them at the middle one; no record between frames."""
    s = sweep.results([tiny()], "quick", store=tmp_path)["column"]
    assert sweep.cost_to(s, 0.0) == (0, 0.0)
    middle, last = sweep.cost_to(s, 0.025), sweep.cost_to(s, 0.05)
    assert 0 < middle[0] < last[0] == s["steps"] and 0.0 < middle[1] < last[1] <= s["wall_time_s"]
    assert sweep.cost_to(s, 0.03) is None


def test_a_key_added_with_the_old_behaviour_keeps_the_stored_run(tmp_path, monkeypatch):
    """A key that newer code adds, whose default is the old behaviour, changes the hash of every resolved scene but
    not what a run computes. Verdict: the stored run is found under its old key and reused, not run again; the same
    key set to another value is a new run."""

    from solver.scene import schema

    first = sweep.results([tiny()], "quick", store=tmp_path)["column"]
    stamp = (Path(first["folder"]) / SUMMARY).stat().st_mtime_ns
    before = tiny().key()
    monkeypatch.setattr(schema, "CORE_KEYS", schema.CORE_KEYS + (schema.Key("scene", "added", schema.text, "", "-", "a key of newer code"),))

    again = sweep.results([tiny()], "quick", store=tmp_path)["column"]

    assert tiny().key() != before
    assert again["folder"] == first["folder"] and (Path(first["folder"]) / SUMMARY).stat().st_mtime_ns == stamp
    assert tiny("set", 'scene.added="on"').folder("quick", tmp_path) != Path(first["folder"])


def test_a_longer_run_of_the_same_physics_goes_on_from_the_shorter_one(tmp_path):
    """A run to 0.075 s of the tiny column, with the one to 0.05 s finished in the store: it starts from that run's
    last frame. Verdict: its first three frames are the shorter run's (the same steps to each), it ends at 0.075 s
    with the steps of an uninterrupted 0.075-s run, and the shorter run is untouched; another physics (a viscosity)
    does not go on from it."""
    short = sweep.results([tiny("short")], "quick", store=tmp_path)["short"]
    stamp = (Path(short["folder"]) / SUMMARY).stat().st_mtime_ns
    longer = tiny("longer", "run.end_time=0.075")
    assert sweep._earlier(longer.folder("quick", tmp_path), longer.resolved()) == Path(short["folder"])
    assert sweep._earlier(tiny("other", "run.end_time=0.075", "material.plastic_viscosity=50").folder("quick", tmp_path),
                          tiny("other", "run.end_time=0.075", "material.plastic_viscosity=50").resolved()) is None

    extended = sweep.results([longer], "quick", store=tmp_path)["longer"]
    whole = sweep.results([longer], "quick", store=tmp_path / "whole")["longer"]

    assert [d["step"] for d in extended["diagnostics"][:3]] == [d["step"] for d in short["diagnostics"]]
    assert extended["time_s"] == pytest.approx(0.075) and extended["steps"] == whole["steps"]
    assert "extends" in (Path(extended["folder"]) / sweep.LOG).read_text()
    assert (Path(short["folder"]) / SUMMARY).stat().st_mtime_ns == stamp


def test_an_interrupted_run_resumes_from_its_checkpoint(tmp_path, monkeypatch):
    """A run killed after its first frame (Ctrl-C in the 12th step) is resumed from that frame, not restarted.

    Verdict: "resumable" after the interruption; then finished at 0.05 s, and its
    step count and wall time are those of both segments (the first segment's
    steps are not run again: the total equals an uninterrupted run's).
    """
    whole = sweep.results([tiny("whole")], "quick", store=tmp_path / "a")["whole"]
    cut(tmp_path / "b", monkeypatch)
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


def test_execute_starts_a_run_once_the_run_it_goes_on_from_has_finished(tmp_path):
    """The tiny column to 0.05 s and to 0.075 s in one matrix, on two workers: the longer waits for the shorter and
    goes on from it. Verdict: its log says it extends the shorter run, and its steps are those of a whole 0.075-s run."""
    short, longer = tiny("short"), tiny("longer", "run.end_time=0.075")
    states = sweep.execute([longer, short], "quick", workers=2, store=tmp_path, say=lambda text: None)
    assert sorted(states.values()) == ["finished", "finished"]
    assert f"extends {short.folder('quick', tmp_path).name}" in (longer.folder("quick", tmp_path) / sweep.LOG).read_text()
    whole = sweep.results([longer], "quick", store=tmp_path / "whole")["longer"]
    assert json.loads((longer.folder("quick", tmp_path) / SUMMARY).read_text())["steps"] == whole["steps"]


def test_stored_only_runs_nothing_and_reads_what_is_stored(tmp_path, monkeypatch):
    """``python -m validation --stored``: an unfinished run is read to its last checkpoint, a missing one is left out.

    Setup: a run cut after its first frame (0.025 s of 0.05 s) and one never started. Verdict: a case that takes
    partial runs gets the cut one (status "running", 0.025 s) and not the other, whose folder is not even made;
    a case that needs its runs finished is told which are not stored (NotStored); nothing is run.
    """
    from solver.step.simulation import Simulation

    cut(tmp_path, monkeypatch)
    never = tiny("never", "material.plastic_viscosity=50")

    def no_step(self, *args, **kwargs):
        raise AssertionError("a step was run under stored_only")

    monkeypatch.setattr(Simulation, "step", no_step)

    with sweep.configured(stored_only=True):
        got = sweep.results([tiny(), never], "quick", store=tmp_path, partial=True)
        assert list(got) == ["column"] and got["column"]["status"] == sweep.UNFINISHED
        assert got["column"]["time_s"] == pytest.approx(0.025)
        assert not never.folder("quick", tmp_path).exists()
        with pytest.raises(sweep.NotStored, match="column, never"):
            sweep.results([tiny(), never], "quick", store=tmp_path)
        with pytest.raises(sweep.NotStored, match="never"):
            sweep.results([never], "quick", store=tmp_path, partial=True)
    assert not sweep.stored_only()  # the setting ends with its block
    assert sweep.status(tiny().folder("quick", tmp_path)) == "resumable"


def test_a_record_stands_in_for_a_run_the_store_lacks(tmp_path, monkeypatch):
    """A new checkout: the store is gone, the records (reports/validation/runs) are in git.

    Setup: tiny() run into one store at a level made a recorded one, its record kept in a temporary archive; then,
    under ``--stored``, another store that lacks it. Verdict: the record is the summary as the run wrote it; a case
    that reads only summaries gets it (``folder`` None, ``record`` its path), one that reads frames is told the run
    is not stored; where the store holds the run as far as its record, the store's is read; a record is not
    replaced by a summary that goes less far (a run started again in a new checkout).
    """
    monkeypatch.setattr(sweep, "RECORDED", ("quick",))
    archive = tmp_path / "records"
    ran = sweep.results([tiny()], "quick", store=tmp_path / "a", archive=archive)["column"]
    record = tiny().record("quick", archive)
    assert record == archive / "quick" / f"{Path(ran['folder']).name}.json"
    assert json.loads(record.read_text()) == json.loads((Path(ran["folder"]) / SUMMARY).read_text())

    with sweep.configured(stored_only=True):
        got = sweep.results([tiny()], "quick", store=tmp_path / "b", frames=False, archive=archive)["column"]
        assert got["folder"] is None and got["record"] == str(record) and got["time_s"] == ran["time_s"]
        with pytest.raises(sweep.NotStored, match="column"):
            sweep.results([tiny()], "quick", store=tmp_path / "b", archive=archive)
        assert sweep.results([tiny()], "quick", store=tmp_path / "a", frames=False, archive=archive)["column"]["folder"] == ran["folder"]

    shorter = dict(json.loads(record.read_text()), status=sweep.UNFINISHED, time_s=0.025)
    sweep.keep(shorter, Path(ran["folder"]).name, "quick", archive)
    assert json.loads(record.read_text())["status"] == "finished"


def test_a_hand_over_run_goes_on_only_from_a_run_that_ended_before_it():
    """cases/sweep.py's choice of the run to go on from: of a pure 3D run to 17 s and one to 2.5 s, a run handing over
    at 3 s goes on from the 2.5-s one, and from neither where only the 17-s run is stored; at a depth, from none."""
    sc = scenes.load(MIX1, ["run.handover_time=3", "run.end_time=300"])
    stored = _jsonable(scenes.load(MIX1))
    assert sweep._longest_before(sc, [("17 s", stored, 17.0), ("2.5 s", stored, 2.5)]) == "2.5 s"
    assert sweep._longest_before(sc, [("17 s", stored, 17.0)]) is None
    deep = scenes.load(MIX1, ["run.handover_depth=3", "run.end_time=300"])
    assert sweep._longest_before(deep, [("2.5 s", stored, 2.5)]) is None
