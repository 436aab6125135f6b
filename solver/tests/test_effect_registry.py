"""The effect registry and the hooks the step composes.

Setup: a periodic layer on a plate (a few hundred particles), and effects registered for the test alone
(``monkeypatch`` on the registry: no other test sees them). Verdict: an effect is one file with one registered
class, found with nothing else edited; a step never calls into the module of an effect the scene does not declare
(its Python calls counted, not timed); a wall condition of the viscous operator comes from one effect at most.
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


PROBE = '''
"""An effect of the test: counts the calls of each hook."""
from solver.effects import Effect, register

CALLS = {}


@register
class Probe(Effect):
    name = "probe"

    def accelerate(self, ctx, vstar, dt):
        CALLS["accelerate"] = CALLS.get("accelerate", 0) + 1

    def correct_velocity(self, ctx, v, dt):
        CALLS["correct_velocity"] = CALLS.get("correct_velocity", 0) + 1
'''


def _calls_into(files, sim, steps=3):
    """Python calls into the modules of ``files`` (their paths) during ``steps`` steps of ``sim``, by module file.
    A profile hook sees every Python frame; the compiled loops of an effect are reached only through its class's
    methods (the step imports no effect module: solver/tests/test_layers.py), so a call there shows too."""
    counts = dict.fromkeys(files, 0)

    def hook(frame, event, arg):
        if event == "call" and frame.f_code.co_filename in counts:
            counts[frame.f_code.co_filename] += 1

    import sys

    sys.setprofile(hook)
    try:
        for _ in range(steps):
            sim.step(dt_cap=1e-4)
    finally:
        sys.setprofile(None)
    return counts


def _no_slip(names):
    raw = _raw(names)
    raw["wall"][0]["condition"] = "no-slip"
    return raw


def test_a_new_effect_file_is_found_and_composed_only_where_declared(tmp_path, monkeypatch):
    """Setup: one file, ``probe.py``, with one registered class, in a folder of the effects package's path (as a
    researcher adds a file to solver/effects/), nothing else edited. Verdict: the registry lists it, a scene may
    declare it and its hooks run once per step each; a scene that does not declare it never calls into it."""
    import importlib
    import sys

    (tmp_path / "probe.py").write_text(PROBE)
    monkeypatch.setattr(effects, "__path__", [*effects.__path__, str(tmp_path)])
    monkeypatch.setattr(effects, "REGISTRY", dict(effects.REGISTRY))
    monkeypatch.delitem(sys.modules, "solver.effects.probe", raising=False)
    try:
        assert "probe" in effects.registry()
        probe = importlib.import_module("solver.effects.probe")
        with_probe = Simulation(scene.resolve(_no_slip(["gravity", "probe"])))
        counted = _calls_into([probe.__file__], with_probe)
        assert probe.CALLS == {"accelerate": 3, "correct_velocity": 3}
        assert counted[probe.__file__] == 6
        without = Simulation(scene.resolve(_no_slip(["gravity"])))
        assert _calls_into([probe.__file__], without)[probe.__file__] == 0
        assert probe.CALLS == {"accelerate": 3, "correct_velocity": 3}
    finally:
        sys.modules.pop("solver.effects.probe", None)


def test_a_step_never_calls_into_an_undeclared_effect():
    """Setup: the layer with gravity alone, three steps, every effect module of the registry watched. Verdict: no
    Python call reaches a module whose effect the scene does not declare; the gravity module, declared, is called
    (the count works)."""
    import sys

    modules = {name: sys.modules[cls.__module__].__file__ for name, cls in effects.registry().items()}
    sim = Simulation(scene.resolve(_no_slip(["gravity"])))
    counts = _calls_into(list(modules.values()), sim)
    assert counts[modules["gravity"]] >= 3
    called = {name: counts[path] for name, path in modules.items() if name != "gravity" and counts[path]}
    assert not called, f"a step of a gravity-only scene called into {called}"
