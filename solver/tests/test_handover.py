"""The hand-over of a slump's late flow to the depth-averaged sheet (solver.sheet.handover).

Setup: the averaging on a lattice of known depth; the film a slump scene makes; a Mix 1 slump at 1,000 particles
(no aggregates, no packing, the cone lifted at 1 m/s and gone by 0.3 s) run to 0.5 s, with and without
``run.handover_time = 0.5`` and ``run.until_stopped``. Reference: the lattice's depth and volume; the run without
the hand-over. Verdict: the volume carried over to round-off, the 3D part of the run unchanged by the hand-over,
the sheet spreading on from where the 3D run left it, and a checkpoint later than the hand-over refused.
"""
import json
import math
from pathlib import Path

import numpy as np
import pytest

from solver import scene
from solver.core.errors import SceneError
from solver.run.runner import SUMMARY, Runner
from solver.sheet import handover, lubrication

MIX1 = Path(__file__).resolve().parents[2] / "validation" / "scenes" / "mix1.toml"
SMALL = ["resolution.particles=1000", "resolution.packing=0", 'effects=["gravity", "viscosity"]', "cone.lift_speed=1.0",
         "run.end_time=0.5", "output.every=0.25"]
HANDED = ["run.handover_time=0.5", "run.until_stopped=true", "run.end_time=300"]


def test_averaging_gives_the_lattice_depth_and_carries_the_volume():
    """Particles on a 2 mm lattice filling a disc of radius 0.2 m and depth 20 mm, each of volume s^3, averaged onto
    5 mm cells. Verdict: the volume to 1e-12 (every particle lies inside the grid), and the depth 20 mm within 1 %
    on 30 mm < r < 190 mm: the lattice's staircase at the rim is a spacing wide, and an annulus holds a whole number
    of columns only on average (at 30 mm about 240 columns of 4 mm^2: their count within 1 % of its area; nearer the
    axis, fewer, and the depth there is off by up to 3 %)."""
    s, radius, depth = 2e-3, 0.2, 0.02
    g = np.arange(-radius, radius + s / 2, s)
    xx, yy, zz = np.meshgrid(g, g, np.arange(s / 2, depth, s), indexing="ij")
    keep = np.hypot(xx, yy) <= radius
    x = np.stack([xx[keep], yy[keep], zz[keep]], axis=1)
    vol = np.full(len(x), s**3)
    grid = lubrication.Grid(0.3, 60)
    h = handover.thickness(x, vol, grid, s)
    assert lubrication.volume(h, grid) / vol.sum() - 1 == pytest.approx(0.0, abs=1e-12)
    inner = (grid.centres > 0.03) & (grid.centres < radius - 2 * s)
    assert np.abs(h[inner] / depth - 1).max() < 0.01


@pytest.mark.parametrize("base, friction", [("friction", 14518.9), ("no-slip", math.inf)])
def test_the_film_takes_the_scene_material_and_plate(base, friction):
    sc = scene.load(MIX1, ["run.handover_time=3", f"walls.base={base!r}".replace("'", '"')])
    film = handover.film_of(sc)
    assert (film.density, film.plastic_viscosity, film.yield_stress) == (2454.0, 9.77, 200.0)
    assert film.friction == friction


def test_a_herschel_bulkley_scene_gives_its_film_the_flow_index():
    sc = scene.load(MIX1, ["run.handover_time=3", 'viscosity.model="herschel-bulkley"', "material.flow_index=1.4"])
    assert handover.film_of(sc).flow_index == 1.4


@pytest.mark.parametrize("overrides, fragments", [
    (["run.handover_time=1"], ["run.handover_time = 1", "cone", "2 s"]),
    (["run.handover_time=3", "run.handover_depth=2"], ["run.handover_time = 3", "run.handover_depth = 2", "one criterion"]),
    (["run.handover_time=3", 'walls.base="free-slip"'], ["run.handover_time", '"free-slip"', "extensional"]),
])
def test_a_hand_over_the_sheet_cannot_take_is_refused_at_load(overrides, fragments):
    with pytest.raises(SceneError) as err:
        scene.load(MIX1, overrides)
    for fragment in fragments:
        assert fragment in str(err.value)


def test_hand_over_keys_without_a_hand_over_are_reported_unused():
    from solver.scene.schema import unused_keys

    found = unused_keys(scene.load(MIX1, ["run.handover_cell=0.002"]))
    assert any(line.startswith("run.handover_cell = 0.002 has no effect") for line in found)


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """The small slump to 0.5 s, and the same handed over at 0.5 s and run to the stop."""
    base = tmp_path_factory.mktemp("handover")
    out = {}
    for name, extra in (("pure", []), ("handed", HANDED)):
        Runner(scene.load(MIX1, SMALL + extra), base / name, stream=open("/dev/null", "w")).run()
        out[name] = json.loads((base / name / SUMMARY).read_text()) | {"folder": base / name}
    return out


def test_the_3d_part_is_the_run_without_a_hand_over(runs):
    """Verdict: the same spread samples to 0.5 s, the same steps and t500; the run without one records none."""
    pure, handed = runs["pure"], runs["handed"]
    assert "handover" not in pure
    assert handed["spread"]["t"] == pure["spread"]["t"]
    assert handed["spread"]["diameter_m"] == pure["spread"]["diameter_m"]
    assert handed["steps"] == pure["steps"] and handed["t500_s"] == pure["t500_s"]


def test_the_sheet_spreads_on_from_the_3d_run(runs):
    """Verdict: the volume carried over to round-off; the sheet's series starts at the 3D run's last diameter (the
    3D run's own sample), and the film spreads on; a run to the stop ends the sheet once its front is below the stop
    speed, and the final spread is the sheet's."""
    h, pure = runs["handed"]["handover"], runs["pure"]
    assert abs(h["volume_error_start"]) < 1e-12 and abs(h["volume_error"]) < 1e-9
    assert h["time_s"] == pytest.approx(0.5)
    assert h["sheet"]["diameter_m"][0] == pytest.approx(pure["spread"]["diameter_m"][-1], abs=1e-12)
    assert h["sheet"]["diameter_m"][-1] > h["sheet"]["diameter_m"][0]
    assert runs["handed"]["stopped"] and runs["handed"]["final_spread_m"] == h["sheet"]["diameter_m"][-1]
    assert "handed over at t = 0.5 s" in runs["handed"]["diagnosis"]


def test_a_checkpoint_later_than_the_hand_over_time_is_refused(runs, tmp_path):
    """The run without a hand-over, checkpointed at 0.5 s, resumed as one that hands over at 0.4 s: SceneError, and
    its folder untouched."""
    import shutil

    folder = tmp_path / "pure"
    shutil.copytree(runs["pure"]["folder"], folder)
    before = {f.name: f.stat().st_mtime_ns for f in folder.iterdir()}
    with pytest.raises(SceneError, match="run.handover_time = 0.4"):
        Runner(scene.load(MIX1, SMALL + ["run.handover_time=0.4", "run.end_time=300"]), folder, resume=True)
    assert {f.name: f.stat().st_mtime_ns for f in folder.iterdir()} == before


def test_a_run_resumed_at_its_hand_over_time_hands_over_at_once(runs, tmp_path):
    """The run without a hand-over, checkpointed at 0.5 s, resumed as one that hands over at 0.5 s (what cases/sweep.py
    does to extend a run): no step is taken, and the sheet is the one of the run that handed over itself."""
    import shutil

    folder = tmp_path / "extended"
    shutil.copytree(runs["pure"]["folder"], folder)
    Runner(scene.load(MIX1, SMALL + HANDED), folder, resume=True, stream=open("/dev/null", "w")).run()
    extended = json.loads((folder / SUMMARY).read_text())
    assert extended["steps"] == runs["pure"]["steps"]
    assert extended["handover"]["sheet"] == runs["handed"]["handover"]["sheet"]
    assert extended["final_spread_m"] == runs["handed"]["final_spread_m"]
