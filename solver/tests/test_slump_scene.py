"""The slump-flow scene (solver/scene/templates/abrams.py, template = "slump"): geometry, the cone holding the concrete, the measurements.

Setup: the EN 12350-8 cone (R = 100 mm, r = 50 mm, H = 300 mm) on a friction
plate, Mix 1's density, viscosity and yield stress, coarse (about 1,500
particles). References: the filled volume pi H (R^2 + R r + r^2) / 3 =
5.498e-3 m^3; at rest in a cone that does not move (a lift speed of 1e-9 m/s)
the concrete stays inside its walls and comes to rest; leaving out the dummy
particles out of reach changes nothing; concrete that runs off the plate ends
the run, whose test is then over, before it leaves the domain. (The spread and the volume through a
run: validation/test_coarse_slump.py.)
"""
import io
import json
import re

import numpy as np
import pytest

from solver.scene.templates import abrams
from solver import scene
from solver.run.io import VTKHDFSeries
from solver.core.particles import FLUID
from solver.run.runner import Runner
from solver.core.errors import SceneError
from solver.step.simulation import Simulation

MIX1 = {"template": "slump", "effects": ["gravity", "viscosity"],
        "material": {"density": 2454.0, "plastic_viscosity": 9.77, "yield_stress": 200.0},
        "viscosity": {"model": "bingham", "solver": "implicit"}, "resolution": {"particles": 1500},
        "plate": {"size": 0.4}, "run": {"end_time": 0.2}}


def _scene(**tables):
    raw = {k: (dict(v) if isinstance(v, dict) else v) for k, v in MIX1.items()}
    for name, table in tables.items():
        raw.setdefault(name, {}).update(table)
    return scene.resolve(raw)


def test_cone_volume_and_walls():
    sc = _scene()
    assert abrams.cone_volume(MIX1) == pytest.approx(5.498e-3, rel=1e-3)
    sim = Simulation(sc)
    st = sim.state
    fluid = st.kind == FLUID
    # the ring fill carries the cone's volume (each particle its ring cell; a layer is the
    # cylinder of its mid-height radius, the midpoint rule on R(z)^2: 1e-4 here)
    assert st.vol[fluid].sum() == pytest.approx(abrams.cone_volume(MIX1), rel=1e-3)
    assert abs(fluid.sum() - 1500) / 1500 < 0.05
    assert "friction" in sc["effects"]  # walls.* default to the paper's friction
    assert sc["wall"][1]["velocity"] == [0.0, 0.0, 0.15]


def test_template_errors_name_the_key():
    with pytest.raises(SceneError, match="cone.top_radius"):
        _scene(cone={"top_radius": 0.2})
    with pytest.raises(SceneError, match="walls.base"):
        _scene(walls={"base": "sticky"})
    with pytest.raises(SceneError, match=r"\[\[fluid\]\]"):
        scene.resolve(dict(MIX1, fluid=[{"shape": "box", "lo": [0, 0, 0], "hi": [1, 1, 1]}]))


def test_particles_out_of_reach_change_nothing():
    # The step leaves out the dummy particles that are neither the fluid's neighbours nor
    # theirs (solver.step.simulation); taking every particle instead must give the same flow,
    # to the solvers' tolerances (relative residuals 1e-8 on speeds of 0.1-1 m/s).
    reach, every = (Simulation(_scene(plate={"size": 0.9})) for _ in range(2))
    every.in_reach = lambda: np.arange(len(every.state))
    for _ in range(3):
        reach.step()
        every.step()
    assert len(reach.ctx.state) < 0.5 * len(every.ctx.state)  # most of the plate is out of reach
    a, b = (np.argsort(s.state.pid) for s in (reach, every))
    assert np.abs(reach.state.x[a] - every.state.x[b]).max() < 1e-8
    assert np.abs(reach.state.v[a] - every.state.v[b]).max() < 1e-6


def test_cone_is_taken_away_after_its_lift_height():
    # lifted 20 mm at 1 m/s, the cone still touches the concrete, and leaves all the same
    sim = Simulation(_scene(cone={"lift_speed": 1.0, "lift_height": 0.02}))
    cone = sim.state.wall == 1
    assert cone.any() and sim.scene["wall"][1]["travel"] == 0.02
    while sim.t < 0.02 * (1 - 1e-12):
        sim.step(dt_cap=0.02 - sim.t)
    assert not (sim.state.wall == 1).any()
    assert _scene()["wall"][1]["travel"] == 0.3  # by default the cone's height


def test_concrete_running_off_the_plate_ends_the_run(tmp_path):
    # lifted at 1 m/s from a 0.4 m plate with frictionless walls, the concrete crosses the 100 mm between the
    # cone's base and the plate's edge in a few tenths of a second; the run ends there, before its end time, as a
    # finished test whose diagnosis says why, not as a blow-up when the particle leaves the domain 20 mm further
    # out (5 % of the plate beyond its edge, solver/scene/templates/abrams.py). 700 particles: the event, not the flow, is tested
    sc = _scene(walls={"base": "free-slip", "cone": "free-slip"}, cone={"lift_speed": 1.0},
                run={"end_time": 0.5}, resolution={"particles": 700}, output={"progress_every": 1e-9})
    log = io.StringIO()
    Runner(sc, tmp_path, stream=log).run()
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["status"] == "finished" and "left the plate" in summary["diagnosis"]
    # the progress line (one a step here) shows the spread the recorder measured, EN's diameter in mm
    shown = [float(v) for v in re.findall(r"spread ([0-9.]+) mm", log.getvalue())]
    assert len(shown) >= summary["steps"] - 1
    assert set(shown) <= {round(1000 * d, 1) for d in summary["spread"]["diameter_m"]}
    # the plate is written once (walls.vtkhdf), the lifted cone in the frames with the concrete (it has left the
    # scene by the end, clear of the concrete: the walls left then are the plate's)
    _, _, first = VTKHDFSeries(tmp_path / "particles.vtkhdf").read(0)
    _, plate_x, plate = VTKHDFSeries(tmp_path / "walls.vtkhdf").read(0)
    assert np.count_nonzero(first["kind"] != FLUID) > 0 and np.count_nonzero(first["kind"] == FLUID) == summary["particles"]["fluid"]
    assert (plate["kind"] != FLUID).all() and len(plate_x) == summary["particles"]["wall"]
    assert (plate_x[:, 2] < 0).all()  # the plate's dummies, below its surface
    # and the run's page its test's readings
    page = (tmp_path / "report.md").read_text()
    assert summary["t500_s"] is None and "500 mm circle) | never |" in page  # a 0.4 m plate holds no 500 mm spread
    assert f"| {1000 * summary['final_spread_m']:.0f} mm (" in page and "`walls.vtkhdf`" in page
    edge = summary["left_plate"]
    assert edge["t_s"] == summary["time_s"] < 0.5
    assert 0.2 < np.abs(edge["xy_m"]).max() < sc["domain"]["hi"][0]


@pytest.mark.slow
def test_cone_at_rest_holds_the_concrete():
    sim = Simulation(_scene(cone={"lift_speed": 1e-9}))
    while sim.t < 0.2:
        sim.step()
    st = sim.state
    x = st.x[st.kind == FLUID]
    r = np.hypot(x[:, 0], x[:, 1])
    radius = 0.1 - 0.05 * np.clip(x[:, 2], 0.0, 0.3) / 0.3
    assert (r <= radius + 0.5 * sim.dx).all(), "a particle leaked through the cone"
    assert (x[:, 2] >= -0.5 * sim.dx).all(), "a particle leaked through the plate"
    assert np.abs(st.v[st.kind == FLUID]).max() < 1e-3  # at rest: below a thousandth of the 0.15 m/s lift
