"""The time step and the density relaxation time: which criterion bounds the step, and what tau the projection gets.

Setup: a fluid box at rest on a free-slip floor under gravity (r0 = 1 cm, h = 1.3 r0).
Reference: the force criterion dt = timestep.force sqrt(h / g) (0.25 sqrt(0.013 / 9.81) =
9.10 ms) and, with the fluid at rest, no CFL limit. Verdict: by default the step is the force
criterion's and so is the relaxation time; with ``timestep.force_limits_step = false`` the step
is timestep.max while the relaxation time stays the force criterion's; ``projection.relaxation_time``
replaces the latter and leaves the step alone.
"""
import math

import pytest

from solver import scene
from solver.step.simulation import Simulation

R0 = 0.01
BOX = f"""
effects = ["gravity"]
[domain]
lo = [-0.05, -0.05, -0.05]
hi = [0.15, 0.15, 0.15]
[resolution]
spacing = {R0}
[material]
density = 1000.0
[timestep]
max = 0.05
[run]
end_time = 1.0
[[fluid]]
shape = "box"
lo = [0.0, 0.0, 0.0]
hi = [0.1, 0.1, 0.06]
[[wall]]
shape = "box"
lo = [-0.05, -0.05, -0.05]
hi = [0.15, 0.15, 0.0]
mode = "solid"
condition = "free-slip"
"""
FORCE_TIME = 0.25 * math.sqrt(1.3 * R0 / 9.81)


def _step(tmp_path, *overrides):
    """(dt, relaxation time handed to the projection) of one step from rest."""
    path = tmp_path / "box.toml"
    path.write_text(BOX)
    sim = Simulation(scene.load(path, list(overrides)))
    seen = {}
    solve = sim.projection.solve

    def spy(*args, **kwargs):
        seen["relax_time"] = args[11]  # solve(state, nb, fv, gw, shepard, div, vstar, dt, surface, dx, body, relax_time)
        return solve(*args, **kwargs)

    sim.projection.solve = spy
    info = sim.step()
    return info.dt, seen["relax_time"]


def test_by_default_the_force_criterion_sets_the_step_and_the_relaxation_time(tmp_path):
    dt, tau = _step(tmp_path)
    assert dt == pytest.approx(FORCE_TIME, rel=1e-9)
    assert tau == pytest.approx(FORCE_TIME, rel=1e-9)


def test_a_step_freed_of_the_force_criterion_keeps_its_relaxation_time(tmp_path):
    dt, tau = _step(tmp_path, "timestep.force_limits_step=false")
    assert dt == pytest.approx(0.05)  # timestep.max: at rest no CFL limit, gravity taken by the pressure
    assert tau == pytest.approx(FORCE_TIME, rel=1e-9)


def test_the_relaxation_time_key_replaces_only_the_relaxation_time(tmp_path):
    dt, tau = _step(tmp_path, "projection.relaxation_time=0.02")
    assert dt == pytest.approx(FORCE_TIME, rel=1e-9)
    assert tau == 0.02


def test_a_bad_relaxation_time_is_refused_with_the_key_and_value(tmp_path):
    path = tmp_path / "box.toml"
    path.write_text(BOX)
    with pytest.raises(scene.SceneError, match="projection.relaxation_time"):
        scene.load(path, ["projection.relaxation_time=-1"])
