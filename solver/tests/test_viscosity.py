"""Rheology and the viscous solve: the models, the shear-rate invariant, explicit and implicit decay.

Setup: a periodic cube (L = 16 r0, no walls, no gravity) with the shear wave
u_x = A sin(2 pi z / L), Newtonian eta. Reference: the wave decays as
exp(-nu k^2 t), k = 2 pi / L; backward Euler (the implicit solve) decays it by
(1 + nu k^2 dt)^-1 per step. Verdict: explicit at its stable step and implicit
at the same step follow exp(-nu k^2 t) within 3 % (the SPH Laplacian's
truncation error at 16 particles per wavelength); implicit at 20 times the
explicit limit stays stable and follows backward Euler's own factor within 3 %.
A Bingham block in its unyielded limit (mu = eta + m tau0 = 2e7 Pa s) is solved
implicitly at dt = 1 ms.
"""
import math

import numpy as np
import pytest

from solver import rheology, scene
from solver.particles import FLUID
from solver.simulation import Simulation

R0 = 0.01
L = 16 * R0
WAVE = f"""
effects = ["viscosity"]
[domain]
lo = [0.0, 0.0, 0.0]
hi = [{L}, {L}, {L}]
periodic = [true, true, true]
[resolution]
spacing = {R0}
[material]
density = 1000.0
plastic_viscosity = 1.0
[run]
end_time = 1.0
[[fluid]]
shape = "box"
lo = [0.0, 0.0, 0.0]
hi = [{L}, {L}, {L}]
"""


def test_shear_rate_invariant_is_the_simple_shear_rate():
    grad = np.zeros((1, 3, 3))
    grad[0, 0, 1] = 7.0  # u_x = 7 y
    assert rheology.shear_rate(grad, np.array([True]))[0] == pytest.approx(7.0)


def test_bingham_viscosity_limits():
    model = rheology.Rheology("bingham", eta=9.77, tau0=200.0, m=1e5, flow_index=1.0)
    mu = model.viscosity(np.array([0.0, 1e-9, 10.0]))
    assert mu[0] == pytest.approx(9.77 + 200.0 * 1e5)  # unyielded limit eta + m tau0
    assert mu[1] == pytest.approx(9.77 + 200.0 * 1e5, rel=1e-3)
    assert mu[2] == pytest.approx(9.77 + 200.0 / 10.0, rel=1e-12)  # Eq. (2): tau = eta g + tau0
    hb = rheology.Rheology("herschel-bulkley", eta=2.0, tau0=0.0, m=1e5, flow_index=0.5)
    assert hb.viscosity(np.array([4.0]))[0] == pytest.approx(2.0 * 4.0**-0.5)


def _amplitude(sim):
    st = sim.state
    fluid = st.kind == FLUID
    s = np.sin(2 * np.pi * st.x[fluid, 2] / L)
    return float((st.v[fluid, 0] * s).sum() / (s * s).sum())


def _decay(tmp_path, overrides, steps, dt):
    path = tmp_path / "wave.toml"
    path.write_text(WAVE)
    sim = Simulation(scene.load(path, overrides))
    fluid = sim.state.kind == FLUID
    sim.state.v[fluid, 0] = 0.01 * np.sin(2 * np.pi * sim.state.x[fluid, 2] / L)
    a0 = _amplitude(sim)
    for _ in range(steps):
        sim.step(dt_cap=dt)
    return _amplitude(sim) / a0, sim


def test_explicit_and_implicit_follow_the_analytic_decay(tmp_path):
    nu, k = 1.0 / 1000.0, 2 * np.pi / L
    dt = 0.1 * R0**2 / nu  # the explicit limit, Eq. (13)
    steps = 40
    exact = math.exp(-nu * k * k * dt * steps)  # about 0.54
    explicit, _ = _decay(tmp_path, [], steps, dt)
    implicit, _ = _decay(tmp_path, ["viscosity.solver=implicit"], steps, dt)
    assert explicit == pytest.approx(exact, rel=0.03)
    assert implicit == pytest.approx(exact, rel=0.03)


def test_implicit_is_stable_far_beyond_the_explicit_limit(tmp_path):
    nu, k = 1.0 / 1000.0, 2 * np.pi / L
    dt = 20 * 0.1 * R0**2 / nu
    ratio, sim = _decay(tmp_path, ["viscosity.solver=implicit", "timestep.max=1.0", "timestep.cfl=100"], 4, dt)
    backward_euler = (1 + nu * k * k * dt) ** -4
    assert ratio == pytest.approx(backward_euler, rel=0.03)


def test_implicit_solve_converges_for_an_unyielded_bingham_block(tmp_path):
    path = tmp_path / "wave.toml"
    path.write_text(WAVE)
    overrides = ["viscosity.model=bingham", "viscosity.solver=implicit", "material.yield_stress=200",
                 "material.plastic_viscosity=9.77", "material.density=2454"]
    sim = Simulation(scene.load(path, overrides))
    fluid = sim.state.kind == FLUID
    sim.state.v[fluid, 0] = 1e-6 * np.sin(2 * np.pi * sim.state.x[fluid, 2] / L)  # far below yield
    info = sim.step(dt_cap=1e-3)
    assert info.effects["viscosity.yielded_fraction"] == 0.0
    assert 0 < info.effects["viscosity.viscous_iterations"] < 3 * 5000
    # a block of viscosity 2e7 Pa s stops a 1e-6 m/s shear within one 1 ms step
    assert np.abs(sim.state.v[fluid, 0]).max() < 1e-8


def test_amg_preconditioner_gives_the_jacobi_solution(tmp_path):
    ratios = [_decay(tmp_path, ["viscosity.solver=implicit", f"viscosity.preconditioner={p}"], 3, 0.05)[0] for p in ("jacobi", "amg")]
    assert ratios[0] == pytest.approx(ratios[1], rel=1e-6)
