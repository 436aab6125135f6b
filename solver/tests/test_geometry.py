"""Particle generation (regions fill their volume, walls have four layers with unit normals),
and the composition of a scene's effects."""
import numpy as np
import pytest

from solver.core import geometry

DX = 0.01
LO, HI = [-0.1, -0.1, -0.1], [0.2, 0.2, 0.4]


@pytest.mark.parametrize(
    "spec",
    [
        {"shape": "box", "lo": [0.0, 0.0, 0.0], "hi": [0.1, 0.08, 0.05]},
        {"shape": "cylinder", "base": [0.05, 0.05, 0.0], "radius": 0.06, "height": 0.1},
        # the Abrams cone of EN 12350-8 at half scale
        {"shape": "cone", "base": [0.05, 0.05, 0.0], "radius_bottom": 0.05, "radius_top": 0.025, "height": 0.15},
    ],
)
def test_fluid_fills_the_region_volume(spec):
    gen = geometry.generate([spec], [], LO, HI, DX)
    volume = geometry.make_shape(spec).volume()
    # one lattice cell per particle: the count matches the volume to the surface layer (< 6 %)
    assert len(gen.fluid) * DX**3 == pytest.approx(volume, rel=0.06)


def test_container_walls_have_four_layers_and_unit_normals():
    tank = {"shape": "box", "lo": [0.0, 0.0, 0.0], "hi": [0.1, 0.1, 0.2], "mode": "container", "open": ["top"], "layers": 4}
    fluid = {"shape": "box", "lo": [0.0, 0.0, 0.0], "hi": [0.1, 0.1, 0.1]}
    gen = geometry.generate([fluid], [tank], LO, HI, DX)
    assert len(gen.fluid) == 1000
    below = gen.wall[(gen.wall[:, 0] > 0) & (gen.wall[:, 0] < 0.1) & (gen.wall[:, 1] > 0) & (gen.wall[:, 1] < 0.1)]
    assert np.allclose(np.unique(np.round(below[:, 2], 6)), [-0.035, -0.025, -0.015, -0.005])
    assert np.allclose(np.linalg.norm(gen.wall_normal, axis=1), 1.0)
    floor = gen.wall[:, 2] < 0
    flat = floor & (np.abs(gen.wall[:, 0] - 0.05) < 0.04) & (np.abs(gen.wall[:, 1] - 0.05) < 0.04)
    assert np.allclose(gen.wall_normal[flat], [0, 0, 1])  # into the fluid
    assert gen.wall[:, 2].max() < 0.2  # open top: nothing above the rim


def test_cone_on_plate_shares_no_particle():
    cone = {"shape": "cone", "base": [0.05, 0.05, 0.0], "radius_bottom": 0.05, "radius_top": 0.025, "height": 0.15,
            "mode": "container", "open": ["top", "bottom"], "layers": 4}
    plate = {"shape": "box", "lo": [-0.1, -0.1, -0.04], "hi": [0.2, 0.2, 0.0], "mode": "solid", "open": [], "layers": 4}
    gen = geometry.generate([{k: cone[k] for k in ("shape", "base", "radius_bottom", "radius_top", "height")}], [plate, cone], LO, HI, DX)
    keys = np.round(gen.wall / DX, 3)
    assert len(np.unique(keys, axis=0)) == len(keys)
    assert (gen.fluid[:, 2] > 0).all()
    # fluid keeps clear of the cone wall: every fluid particle is inside the cone
    shape = geometry.make_shape(cone)
    assert (shape.sdf(gen.fluid) < -0.25 * DX + 1e-12).all()


def test_only_declared_effects_are_built(tmp_path):
    from solver import scene
    from solver.step.simulation import Simulation

    path = tmp_path / "s.toml"
    path.write_text(
        'effects = ["gravity"]\n[domain]\nlo = [-0.05, -0.05, -0.05]\nhi = [0.15, 0.15, 0.2]\n'
        "[resolution]\nspacing = 0.02\n[material]\ndensity = 1000.0\n[run]\nend_time = 0.1\n"
        '[[fluid]]\nshape = "box"\nlo = [0.0, 0.0, 0.0]\nhi = [0.1, 0.1, 0.1]\n'
    )
    sim = Simulation(scene.load(path))
    assert [e.name for e in sim.effects] == ["gravity"]
