"""The effect registry and the hooks the step composes.

Setup: a periodic layer on a friction plate (a few hundred particles), and effects registered for the test alone
(``monkeypatch`` on the registry: no other test sees them). Verdict: a wall condition of the viscous operator comes
from one effect at most, and the refusal names the effects that offer one.
"""
import pytest

from solver import effects, scene
from solver.core.errors import SceneError
from solver.step.simulation import Simulation

R0 = 0.01


def _raw(names):
    return {
        "effects": names,
        "domain": {"lo": [0.0, 0.0, -4 * R0], "hi": [8 * R0, 8 * R0, 0.1], "periodic": [True, True, False]},
        "resolution": {"spacing": R0},
        "material": {"density": 1000.0, "plastic_viscosity": 1.0},
        "run": {"end_time": 1.0},
        "fluid": [{"shape": "box", "lo": [-1.0, -1.0, 0.0], "hi": [1.0, 1.0, 0.04]}],
        "wall": [{"shape": "box", "lo": [-1.0, -1.0, -1.0], "hi": [1.0, 1.0, 0.0], "mode": "solid",
                  "condition": "friction", "friction_coefficient": 1000.0}],
    }


class SecondWall(effects.Effect):
    """A second wall condition of the viscous operator (the test's own)."""

    name = "second_wall"

    def viscous_wall(self, ctx):
        return None


def test_two_wall_conditions_of_the_viscous_operator_are_refused(monkeypatch):
    monkeypatch.setitem(effects.REGISTRY, SecondWall.name, SecondWall)
    sc = scene.resolve(_raw(["gravity", "viscosity", "friction", "second_wall"]))
    with pytest.raises(SceneError, match='"friction" and "second_wall" each set a wall condition of the viscous operator'):
        Simulation(sc)


def test_the_friction_wall_reaches_the_viscous_solve_each_step():
    """The step hands the friction effect's wall condition to the viscous effect after the projection: the plate's
    wetted area is reported from the solve's first use of it (8 x 8 lattice cells of R0^2, to 0.1 %)."""
    sim = Simulation(scene.resolve(_raw(["gravity", "viscosity", "friction"])))
    info = sim.step(dt_cap=1e-4)
    assert sim.ctx.viscous_wall is not None
    assert info.effects["friction.friction_area_m2"] == pytest.approx(64 * R0 * R0, rel=1e-3)
