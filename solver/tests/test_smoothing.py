"""Velocity smoothing (paper Eq. (21), solver/effects/smoothing.py): what it keeps and what it diffuses.

Setup: a channel of N = 12 lattice layers between two solid plates (periodic
in x and y, four dummy layers each side), and a free cube of fluid (no walls,
free surface on every face). The smoothing is applied once to a prescribed
velocity field on the prepared state (neighbours, corrected kernel).
Reference: the corrected kernel sums to one with its self term, so a uniform
field is kept; its first moment vanishes on a symmetric lattice, so a linear
field is kept in the interior (and next to a no-slip wall, where the dummy
particles carry the linear ghost extrapolation); u = z^2 gains s sigma^2,
sigma^2 = sum_b W_ab dz^2 / sum_b W_ab the lattice second moment (0.502 r0^2
at h = 1.3 r0), computed here from solver.sph.kernels. Verdict: round-off
(1e-12 relative) for everything exact; scene errors name key, value and rule.
"""
import numpy as np
import pytest

from solver.sph import kernels
from solver import scene
from solver.effects import smoothing
from solver.core.particles import FLUID
from solver.step.simulation import Simulation

N = 12
R0 = 1.0 / N


def _channel(condition="no-slip", effects=("smoothing",), strength=None):
    big = 10.0
    raw = {
        "effects": list(effects),
        "domain": {"lo": [0.0, 0.0, -4 * R0], "hi": [8 * R0, 8 * R0, 1.0 + 4 * R0], "periodic": [True, True, False]},
        "resolution": {"spacing": R0},
        "material": {"density": 1.0, "plastic_viscosity": 1.0},
        "run": {"end_time": 1.0},
        "fluid": [{"shape": "box", "lo": [-big, -big, 0.0], "hi": [big, big, 1.0]}],
        "wall": [
            {"shape": "box", "lo": [-big, -big, -big], "hi": [big, big, 0.0], "mode": "solid", "condition": condition},
            {"shape": "box", "lo": [-big, -big, 1.0], "hi": [big, big, big], "mode": "solid", "condition": condition},
        ],
    }
    if strength is not None:
        raw["smoothing"] = {"strength": strength}
    return Simulation(scene.resolve(raw))


def _cube():
    raw = {
        "effects": ["smoothing"],
        "domain": {"lo": [-1.0, -1.0, -1.0], "hi": [2.0, 2.0, 2.0]},
        "resolution": {"spacing": 0.125},
        "material": {"density": 1.0},
        "run": {"end_time": 1.0},
        "fluid": [{"shape": "box", "lo": [0.0, 0.0, 0.0], "hi": [1.0, 1.0, 1.0]}],
    }
    return Simulation(scene.resolve(raw))


def _apply(sim, field):
    """Smooth the fluid velocity field(x) once; returns (fluid positions, before, after)."""
    sim.prepare()
    st, ctx = sim.state, sim.ctx
    fl = st.kind == FLUID
    st.v[fl] = field(st.x[fl])
    v = st.v.copy()
    effect = next(e for e in sim.effects if e.name == "smoothing")
    effect.correct_velocity(ctx, v, 1e-3)
    return st.x[fl], st.v[fl].copy(), v[fl]


def _uniform(x):
    return np.tile([0.3, -0.2, 0.1], (len(x), 1))


def _sigma2(ratio=1.3):
    """Lattice second moment sum W dz^2 / sum W per direction, in r0^2."""
    idx = np.arange(-4, 5, dtype=float)
    X, Y, Z = np.meshgrid(idx, idx, idx, indexing="ij")
    w = np.array([kernels.w(r, ratio) for r in np.sqrt(X**2 + Y**2 + Z**2).ravel()])
    return float((w * Z.ravel() ** 2).sum() / w.sum())


def test_uniform_field_is_kept_next_to_free_slip_walls_and_at_a_free_surface():
    _, before, after = _apply(_channel("free-slip"), _uniform)
    assert np.abs(after - before).max() < 1e-14
    _, before, after = _apply(_cube(), _uniform)
    assert np.abs(after - before).max() < 1e-14


def test_uniform_slip_over_a_no_slip_wall_is_pulled_toward_the_wall_only_there():
    x, before, after = _apply(_channel("no-slip"), _uniform)
    z = x[:, 2]
    interior = (z > 2.6 * R0) & (z < 1.0 - 2.6 * R0)
    assert np.abs(after[interior] - before[interior]).max() < 1e-14
    first = z < R0
    assert np.all(np.abs(after[first]) < np.abs(before[first]))  # toward the wall at rest


def test_linear_shear_is_kept_in_the_interior_and_next_to_a_no_slip_wall():
    g = 2.0
    x, before, after = _apply(_channel("no-slip"), lambda x: np.stack([g * x[:, 2], 0 * x[:, 0], 0 * x[:, 0]], axis=1))
    lower = x[:, 2] < 1.0 - 2.6 * R0  # the upper wall (at rest) is not where u = g z points
    assert np.abs(after[lower] - before[lower]).max() < 1e-13 * g


def test_linear_field_is_kept_in_the_interior_of_a_free_cube():
    x, before, after = _apply(_cube(), lambda x: x @ np.array([[1.0, 0.5, 0.0], [-2.0, 0.0, 1.0], [0.3, 0.7, -1.0]]))
    inside = np.all((x > 2.6 * 0.125) & (x < 1.0 - 2.6 * 0.125), axis=1)
    assert inside.sum() > 0
    assert np.abs(after[inside] - before[inside]).max() < 1e-13


@pytest.mark.parametrize("strength", [1.0, 0.4])
def test_a_parabola_gains_strength_times_the_lattice_second_moment(strength):
    x, before, after = _apply(_channel("no-slip", strength=strength), lambda x: np.stack([x[:, 2] ** 2, 0 * x[:, 0], 0 * x[:, 0]], axis=1))
    z = x[:, 2]
    interior = (z > 2.6 * R0) & (z < 1.0 - 2.6 * R0)
    expected = strength * _sigma2() * R0**2
    assert _sigma2() == pytest.approx(0.502, abs=1e-3)
    np.testing.assert_allclose(after[interior, 0] - before[interior, 0], expected, rtol=1e-10)


def test_strength_zero_changes_nothing():
    sim = _channel("no-slip")
    sim.prepare()
    st, ctx, nb = sim.state, sim.ctx, sim.ctx.nb
    rng = np.random.default_rng(1)
    v = rng.normal(size=st.v.shape)
    out = np.empty_like(v)
    change = smoothing.smooth(nb.start, nb.nbr, nb.dx, ctx.wt, st.vol, st.kind, st.normal, st.depth, st.noslip, ctx.shepard,
                              kernels.w(0.0, sim.h), v, st.v, 0.0, 0.5 * R0, out)
    assert change == 0.0
    assert np.array_equal(out, v)


def test_walls_keep_their_velocity_and_last_info_reports_the_change():
    sim = _channel("no-slip")
    x, before, after = _apply(sim, lambda x: np.stack([np.sin(6 * x[:, 2]), 0 * x[:, 0], 0 * x[:, 0]], axis=1))
    effect = sim.effects[0]
    assert effect.last_info["max_change_m_s"] == pytest.approx(np.linalg.norm(after - before, axis=1).max(), rel=1e-12)
    walls = sim.state.kind != FLUID
    v = sim.state.v.copy()
    effect.correct_velocity(sim.ctx, v, 1e-3)
    assert np.array_equal(v[walls], sim.state.v[walls])


def test_an_undeclared_scene_builds_no_smoothing(monkeypatch):
    def refuse(self, *args):
        raise AssertionError("Smoothing constructed for a scene that does not declare it")

    monkeypatch.setattr(smoothing.Smoothing, "__init__", refuse)
    sim = _channel("no-slip", effects=("viscosity",))
    assert [e.name for e in sim.effects] == ["viscosity"]


@pytest.mark.parametrize("value", [1.5, -1.0, 0.0])
def test_a_bad_strength_names_key_value_and_rule(value):
    with pytest.raises(scene.SceneError) as err:
        _channel("no-slip", strength=value)
    assert str(err.value) == f"smoothing.strength = {value:g}: must be a number > 0, <= 1".replace(f"= {value:g}", f"= {value}")


def test_smoothing_before_an_effect_acting_on_the_projected_velocity_is_refused():
    with pytest.raises(scene.SceneError, match='"smoothing" must come after "viscosity"'):
        _channel("no-slip", effects=("smoothing", "viscosity"))
    sim = _channel("no-slip", effects=("viscosity", "smoothing"))
    assert [e.name for e in sim.effects] == ["viscosity", "smoothing"]
