"""The Mix 1-4 slump scenes agree with the mix data (validation/mixes.toml) and resolve.

Each validation/scenes/mixN.toml restates its mix's density, plastic viscosity
and yield stress so that a researcher reads one file; this keeps them equal to
Table 1 as stored in mixes.toml, and to the paper's set-up (23,581 particles,
lift at 0.15 m/s, friction on both walls, m = 1e5 s).
"""
from pathlib import Path

import pytest

from solver.core import species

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
    # aggregates: Mix 1's classes are Table 2's (the others have none in Table 2)
    assert ("aggregates" in sc["effects"]) == bool(mix.aggregates)
    if mix.aggregates:
        got = list(zip(sc["aggregates"]["diameters"], sc["aggregates"]["densities"], sc["aggregates"]["volume_fractions"]))
        assert got == [(a.diameter, a.density, a.volume_fraction) for a in mix.aggregates]
    # fibres: the fibre mixes follow theirs as the paper did (Table 3), the others have none
    assert ("fibres" in sc["effects"]) == (mix.fibre_volume_fraction > 0)
    if mix.fibre_volume_fraction:
        assert sc["fibres"]["volume_fraction"] == mix.fibre_volume_fraction
        assert sc["fibres"]["length"] == mix.fibre.length and sc["fibres"]["density"] == mix.fibre.density


def test_mix4_scene_holds_table_3():
    # The random fill holds the paper's 23,581 particles exactly, and so Table 3's
    # fibres: 590 of them, 1,180 ends of 381.51 mm^3 (printed 381.52: solver/effects/fibres.py).
    # Built without its packing, which moves no fibre end (solver/tests/test_packing.py).
    from solver.step.simulation import Simulation

    st = Simulation(scene.load(SCENES / "mix4.toml", ["resolution.packing=0"])).state
    ends = species.is_fibre_end(st.tag)
    assert int((st.kind == 0).sum()) == 23581
    assert int(ends.sum()) == 1180 and len(set(st.tag[ends])) == 590
    assert round(float(st.vol[ends][0]) * 1e9, 2) == 381.51
