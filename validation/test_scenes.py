"""The Mix 1-4 slump scenes agree with the mix data (validation/mixes.toml) and resolve.

Each validation/scenes/mixN.toml restates its mix's density, plastic viscosity
and yield stress so that a researcher reads one file; this keeps them equal to
Table 1 as stored in mixes.toml, and to the paper's set-up (23,581 particles,
lift at 0.15 m/s, friction on both walls, m = 1e5 s).
"""
from pathlib import Path

import pytest

from solver import scene
from validation import mixes

SCENES = Path(__file__).parent / "scenes"


@pytest.mark.parametrize("n", [1, 2, 3, 4])
def test_mix_scene_matches_table_1(n):
    mix = mixes.load()[f"mix{n}"]
    sc = scene.load(SCENES / f"mix{n}.toml")
    assert sc["material"]["density"] == mix.density
    assert sc["material"]["plastic_viscosity"] == mix.plastic_viscosity
    assert sc["material"]["yield_stress"] == mix.yield_stress == 200.0
    assert sc["material"]["papanastasiou_m"] == 1e5
    assert sc["resolution"]["particles"] == 23581
    assert sc["cone"]["lift_speed"] == 0.15
    assert (sc["walls"]["base"], sc["walls"]["cone"]) == ("friction", "friction")
