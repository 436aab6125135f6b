"""What a run records besides its frames: the recorders a scene's template declares (solver.measure.recorder).

Setup: the shipped column collapse at a spacing of 0.025 m (a few hundred particles), with a recorder of the test's
own handed to the run in place of the template's: a sample every 0.01 s, a count of the steps, its samples in the
summary and the checkpoint, and an end after four samples. Verdict: the run lands its steps on the samples' times,
calls the recorder after every step, adds its summary entries, keeps its state in the checkpoint and ends,
finished, where it says the run is over; a scene without a template records nothing.
"""
import json
import math

import pytest

from solver import scene
from solver.measure.recorder import Recorder
from solver.run import io, runner
from solver.run.runner import CHECKPOINT, SUMMARY, Runner

SCENE = "validation/scenes/column_collapse.toml"
TINY = ["resolution.spacing=0.025", "run.end_time=0.05", "output.every=0.025"]


class Probe(Recorder):
    name = "probe"

    def __init__(self):
        self.t, self.steps = [], 0

    def next_due(self):
        return (self.t[-1] if self.t else -math.inf) + 0.01

    def measure(self, t, particles, dx):
        self.t.append(t)

    def after_step(self, t, particles):
        self.steps += 1

    def ended(self):
        return "the probe has its four samples" if len(self.t) >= 4 else None

    def state(self):
        return {"t": self.t}

    def summary(self):
        return {"probe_t": self.t, "probe_steps": self.steps}


def test_the_run_records_what_the_template_declares(tmp_path, monkeypatch):
    probe = Probe()
    monkeypatch.setattr(runner, "recorders", lambda sc: [probe])
    run = Runner(scene.load(SCENE, TINY), tmp_path / "run", stream=open(tmp_path / "log", "w"))
    run.run()
    summary = json.loads((tmp_path / "run" / SUMMARY).read_text())

    assert summary["status"] == "finished" and summary["diagnosis"] == "the probe has its four samples"
    assert summary["probe_t"] == pytest.approx([0.0, 0.01, 0.02, 0.03], abs=1e-12)  # the steps land on them
    assert summary["time_s"] == pytest.approx(0.03, abs=1e-12)
    assert summary["probe_steps"] == summary["steps"]
    _, meta = io.load_checkpoint(tmp_path / "run" / CHECKPOINT)
    assert meta["probe"]["t"] == pytest.approx([0.0, 0.01, 0.02])  # the state at the frame of 0.025 s


def test_a_scene_without_a_template_records_nothing():
    sc = scene.load(SCENE, TINY)
    assert sc["template"] == "" and scene.recorders(sc) == []
