"""Random fill and packing (solver/geometry.random_fill, solver/step/packing.py).

Setup: the slump cone of Mix 1 at 2,000 particles, filled at random
(``cone.placement = "random"``), and a lattice cube with aggregates of four
times the paste's volume. Reference: a fill whose particles have the room their
volumes claim has even kernel sums, C_a / C_lattice = 1. Verdict: the random
fill is reproducible from its seed and lies inside the cone; packing brings its
mean |C / C_lattice - 1| down from 42 % to a tenth of that or less and its worst
below 10 %, moving only fluid positions and keeping them inside the region.
"""
import numpy as np
import pytest

from solver.core import species

from solver.effects import fibres
from solver.core import geometry
from solver import scene
from solver.core.particles import FLUID
from solver.step.simulation import Simulation

MIX1 = "validation/scenes/mix1.toml"


def _cone(seed=0, iterations=0, placement="random"):
    return Simulation(scene.load(MIX1, ["resolution.particles=2000", 'effects=["gravity", "viscosity"]', f"cone.placement={placement}",
                                         f"resolution.seed={seed}", f"resolution.packing={iterations}"]))


def test_random_fill_is_reproducible_and_inside():
    a, b, c = _cone(seed=3), _cone(seed=3), _cone(seed=4)
    fa = a.state.kind == FLUID
    assert np.array_equal(a.state.x, b.state.x) and not np.array_equal(a.state.x[fa], c.state.x[c.state.kind == FLUID])
    cone = geometry.make_shape(a.scene["fluid"][0])
    # round(V / r0^3) particles, each carrying V / count, at least r0 / 2 inside the cone's surface
    assert fa.sum() == round(cone.volume() / a.dx**3)
    assert a.state.vol[fa].sum() == pytest.approx(cone.volume(), rel=1e-12)
    assert cone.sdf(a.state.x[fa]).max() < -0.5 * a.dx


def test_packing_evens_the_kernel_sums():
    raw, packed = _cone(), _cone(iterations=30)
    before = raw.diagnostics()
    first, last = packed.packing[0], packed.packing[-1]
    assert len(packed.packing) == 4  # at iterations 0, 10, 20 and 30
    assert first[0] == pytest.approx(before["density_error_mean"], rel=1e-12)  # the same fill, before its first move
    assert first[0] > 0.3  # a random draw: clusters and holes
    assert last[0] < 0.1 * first[0] and last[1] < 0.1
    # Only fluid positions moved; the fluid stayed inside the cone by r0 / 2 (to 1e-3 r0: in the
    # corner of base and side the put-back along one face's normal settles to about 1e-4 r0).
    fr, fp = raw.state.kind == FLUID, packed.state.kind == FLUID
    o_raw, o_pk = np.argsort(raw.state.pid), np.argsort(packed.state.pid)
    assert np.array_equal(raw.state.x[o_raw][~fr[o_raw]], packed.state.x[o_pk][~fp[o_pk]])
    assert np.array_equal(raw.state.vol[o_raw], packed.state.vol[o_pk])
    cone = geometry.make_shape(packed.scene["fluid"][0])
    assert cone.sdf(packed.state.x[fp]).max() < -0.499 * packed.dx


def test_packing_makes_room_for_aggregates():
    # A lattice cube (r0 = 5 mm) with 10 mm aggregates, 4.8 times the paste's volume, drawn among its particles.
    raw = {
        "effects": ["aggregates"],
        "domain": {"lo": [-0.1, -0.1, -0.1], "hi": [0.2, 0.2, 0.2]},
        "resolution": {"spacing": 0.005, "packing": 20},
        "material": {"density": 2454.0},
        "run": {"end_time": 1.0},
        "fluid": [{"shape": "box", "lo": [0.0, 0.0, 0.0], "hi": [0.1, 0.1, 0.1]}],
        "aggregates": {"diameters": [0.010], "densities": [2800.0], "volume_fractions": [0.15]},
    }
    sim = Simulation(scene.resolve(raw))
    first, last = sim.packing[0], sim.packing[-1]
    # a small cube, free surface all round: 1,000 interior particles; 13 % -> 5 % in 20 iterations
    assert last[0] < 0.5 * first[0]
    st = sim.state
    # the aggregates end up with more room than the paste: a larger mean distance to their nearest neighbour
    from scipy.spatial import cKDTree

    fl = st.kind == FLUID
    d, _ = cKDTree(st.x[fl]).query(st.x[fl], k=2)
    tag = st.tag[fl]
    assert d[tag == 1, 1].mean() > d[tag == 0, 1].mean()


def test_packing_keeps_fibre_ends_and_their_length():
    over = ["resolution.particles=2000", "cone.placement=random", "resolution.packing=10",
            'effects=["gravity", "viscosity", "fibres"]', "fibres.volume_fraction=0.025"]
    raw, packed = (Simulation(scene.load(MIX1, over[:2] + over[3:])), Simulation(scene.load(MIX1, over)))
    ends = [species.is_fibre_end(s.state.tag) for s in (raw, packed)]
    assert ends[1].sum() == 2 * 50
    # the same fibres at the same places, at their exact length, while the rest moved
    key = [np.argsort(s.state.tag[e] * 2**20 + s.state.pid[e]) for s, e in zip((raw, packed), ends)]
    assert np.array_equal(raw.state.x[ends[0]][key[0]], packed.state.x[ends[1]][key[1]])
    first, second = fibres.pairs(packed.state.tag)
    L = np.linalg.norm(packed.state.x[second] - packed.state.x[first], axis=1)
    assert np.abs(L / 0.03 - 1).max() < 1e-12
    assert packed.packing[-1][0] < 0.5 * packed.packing[0][0]


def test_random_fill_needs_a_cylinder_or_cone():
    raw = {
        "domain": {"lo": [0.0, 0.0, 0.0], "hi": [1.0, 1.0, 1.0]}, "resolution": {"spacing": 0.1},
        "material": {"density": 1.0}, "run": {"end_time": 1.0},
        "fluid": [{"shape": "box", "lo": [0.0, 0.0, 0.0], "hi": [0.5, 0.5, 0.5], "placement": "random"}],
    }
    with pytest.raises(scene.SceneError, match=r'fluid\[0\]\.placement = "random": only for a cylinder or cone'):
        scene.resolve(raw)
