"""Free-surface detection: the div r criterion, then the scan region (solver.step.projection).

Setup: a sheet of n lattice layers (positions jittered by up to 0.2 r0) at rest
on a plate of dummy particles, periodic in x and y (r0 = 1 cm, h = 1.3 r0): the
slump's situation from the front inwards, where the concrete is two to five
spacings deep. Once with equal particle volumes, once with Mix 1's three
assigned volumes (paste 0.84, aggregates 1.31 and 2.56 times the mean) drawn at
random in Table 2's proportions; once with half the middle layer removed (the
gaps a flow opens); a cube of 125 particles in the air; and a spray, a fifth of a jittered
lattice kept at random.
Reference: the free surface of a sheet is its top layer and nothing else; fluid
with fluid above it is not free surface; a drop's free surface is its outer
shell; a spray is all surface.
Verdict: the two stages find the top layer of every sheet exactly and the
drop's shell exactly. Over the gaps the criterion alone flags 20 of the 64
bottom particles, the scan none; it keeps 57 of the 64 top particles (a top
particle right over a gap sees the gap as its outside). Of the spray's 202
particles 198 are surface.

The outward normal of the surface particles (solver.step.projection.outward_normals,
the scan's direction and what a surface stress condition needs): exact on a
lattice sheet; on a disordered one it tilts with the jitter (a mean of 3.1 and
6.1 degrees at 0.1 and 0.2 r0); on a lattice ball of radius 5 r0 it is off the
radial direction by 6.6 degrees on average (the staircase of a lattice ball),
10.7 jittered.
"""
import numpy as np
import pytest

from solver import scene
from solver.step.projection import position_divergence, wetness
from solver.step.simulation import Simulation

R0 = 0.01
PERIOD = 8


def sheet(layers, mixed_volumes=False, jitter=0.0):
    big = 10.0
    raw = {
        "effects": ["gravity"],
        "domain": {"lo": [0.0, 0.0, -4 * R0], "hi": [PERIOD * R0, PERIOD * R0, (layers + 4) * R0], "periodic": [True, True, False]},
        "resolution": {"spacing": R0},
        "material": {"density": 2454.0},
        "run": {"end_time": 1.0},
        "fluid": [{"shape": "box", "lo": [-big, -big, 0.0], "hi": [big, big, layers * R0]}],
        "wall": [{"shape": "box", "lo": [-big, -big, -big], "hi": [big, big, 0.0], "mode": "solid", "condition": "no-slip"}],
    }
    sim = Simulation(scene.resolve(raw))
    st = sim.state
    fluid = st.kind == 0
    rng = np.random.default_rng(7)
    st.x[fluid] += rng.uniform(-jitter, jitter, size=(int(fluid.sum()), 3)) * R0
    if mixed_volumes:
        # Mix 1 (Table 2): 19,750 paste, 2,256 of 8 mm and 1,575 of 10 mm aggregates among 23,581
        ratios = rng.choice([0.841, 1.313, 2.562], size=int(fluid.sum()), p=[19750 / 23581, 2256 / 23581, 1575 / 23581])
        st.vol[fluid] = R0**3 * ratios
    sim.prepare()
    return sim


def layer_of(sim):
    return np.rint(sim.state.x[:, 2] / R0 - 0.5).astype(int)


def candidates(sim):
    """The div r criterion alone."""
    p, st, ctx = sim.projection, sim.state, sim.ctx
    wet = np.interp(st.depth / sim.dx, p._depths, p._wet, right=0.0)
    o = wetness(st.kind, ctx.shepard, p._full, wet)
    return (position_divergence(ctx.nb.start, ctx.nb.nbr, ctx.nb.r, ctx.fv, o, sim.dx**3) < p.surface_limit) & (st.kind == 0)


def surface_by_layer(sim, layers):
    st = sim.state
    surface = _surface(sim)
    layer = np.where(st.kind == 0, layer_of(sim), -1)
    return [int(surface[layer == i].sum()) for i in range(layers)], [int(candidates(sim)[layer == i].sum()) for i in range(layers)], [int((layer == i).sum()) for i in range(layers)]


@pytest.mark.parametrize("mixed", [False, True], ids=["equal-volumes", "mix1-volumes"])
@pytest.mark.parametrize("layers", [2, 3, 5])
def test_the_free_surface_of_a_sheet_is_its_top_layer(layers, mixed):
    sim = sheet(layers, mixed, jitter=0.2)
    surface, _, count = surface_by_layer(sim, layers)
    assert surface == [0] * (layers - 1) + [count[-1]]


def test_fluid_over_a_void_is_not_free_surface():
    """Half the middle layer of a sheet three deep removed: the criterion flags the bottom layer under the voids."""
    sim = sheet(3, jitter=0.2)
    st = sim.state
    draw = np.random.default_rng(3).random(int(st.pid.max()) + 1)[st.pid]  # by particle, whatever the memory order
    gone = (st.kind == 0) & (layer_of(sim) == 1) & (draw < 0.5)
    st.keep(~gone)
    sim.prepare()
    surface, criterion, count = surface_by_layer(sim, 3)
    assert criterion[0] >= 0.25 * count[0]  # measured 18 of 64 bottom, 24 of 27 middle
    assert surface[:2] == [0, 0]
    # Measured 57 of 64: a top particle right over a void sees the void as its outside.
    assert surface[2] >= 0.85 * count[2]


def cube_in_air(n):
    """A lattice cube of n^3 particles in the air, a plate far below it (the scene needs a wall)."""
    far = (n + 9) * R0
    raw = {
        "effects": ["gravity"],
        "domain": {"lo": [-0.1, -0.1, -0.1], "hi": [far, far, far]},
        "resolution": {"spacing": R0},
        "material": {"density": 2454.0},
        "run": {"end_time": 1.0},
        "fluid": [{"shape": "box", "lo": [0.0, 0.0, 0.0], "hi": [n * R0, n * R0, n * R0]}],
        "wall": [{"shape": "box", "lo": [-0.09, -0.09, -0.09], "hi": [far - R0, far - R0, -0.08], "mode": "solid", "condition": "no-slip"}],
    }
    return Simulation(scene.resolve(raw))


def test_a_drop_is_all_surface():
    sim = cube_in_air(5)
    sim.prepare()
    st = sim.state
    surface = _surface(sim)
    # 125 particles: the 98 of the cube's outer shell, none inside it
    fluid = st.kind == 0
    inner = fluid & np.all(np.abs(st.x - 2.5 * R0) < 1.5 * R0, axis=1)
    assert np.array_equal(surface, fluid & ~inner) and (fluid & ~inner).sum() == 98


def test_a_spray_is_free_surface():
    """A fifth of a jittered 10 x 10 x 10 lattice kept at random: every support is four fifths empty."""
    sim = cube_in_air(10)
    st = sim.state
    fluid = st.kind == 0
    rng = np.random.default_rng(11)
    st.x[fluid] += rng.uniform(-0.2, 0.2, size=(int(fluid.sum()), 3)) * R0
    st.keep(~fluid | (rng.random(len(st)) < 0.2))
    sim.prepare()
    st = sim.state
    surface = _surface(sim)
    # Measured 198 of 202; without the eigenvalue stage the scan finds a neighbour in front of a third (135 of 202).
    assert surface.sum() >= 0.95 * (st.kind == 0).sum()


def _normals(sim, which):
    st, ctx = sim.state, sim.ctx
    return sim.projection.surface_normals(st, ctx.nb, ctx.fv, ctx.shepard, sim.dx, which)


def _surface(sim):
    st, ctx = sim.state, sim.ctx
    return sim.projection.free_surface(st, ctx.nb, ctx.fv, ctx.shepard, sim.dx)


def _degrees(cosines):
    return np.degrees(np.arccos(np.clip(cosines, -1.0, 1.0)))


def test_the_surface_normal_of_a_lattice_sheet_is_exact():
    """The top layer of a lattice sheet three deep: the outward normal is the plate's, to round-off."""
    sim = sheet(3)
    s = _surface(sim)
    n = _normals(sim, s)
    assert s.sum() == PERIOD**2
    assert np.abs(n[s] - [0.0, 0.0, 1.0]).max() < 1e-12
    assert not n[~s].any()  # only the particles asked for


def test_the_surface_normal_on_a_disordered_sheet_tilts_with_the_disorder():
    """Positions jittered by up to 0.1 and 0.2 r0: the top layer's normal tilts by the local slope of the surface
    its particles make, which grows with the jitter. Measured: a mean angle from the vertical of 3.1 and 6.1
    degrees (largest 5.9 and 12.2); asserted within 1.6 times that, and growing in proportion to the jitter
    (a ratio of 1.5 to 2.5 for twice the jitter)."""
    means = []
    for jitter, bound in ((0.1, 5.0), (0.2, 10.0)):
        sim = sheet(3, jitter=jitter)
        s = _surface(sim)
        angle = _degrees(_normals(sim, s)[s, 2])
        assert angle.mean() < bound
        means.append(angle.mean())
    assert 1.5 < means[1] / means[0] < 2.5


@pytest.mark.parametrize("jitter, bound", [(0.0, 10.0), (0.2, 15.0)])
def test_the_surface_normal_of_a_drop_is_radial(jitter, bound):
    """A ball of radius 5 r0 cut from a lattice (jittered by up to 0.2 r0 once): its surface particles' normals
    against the radial direction. A lattice ball's surface is a staircase, whose local normal is not radial:
    measured a mean angle of 6.6 degrees on the lattice (largest 10.1), 10.7 jittered (largest 32, at the
    staircase's edges); asserted within 1.5 times that."""
    sim = cube_in_air(12)
    st = sim.state
    fluid = st.kind == 0
    centre = 6 * R0
    rng = np.random.default_rng(5)
    st.x[fluid] += rng.uniform(-jitter, jitter, size=(int(fluid.sum()), 3)) * R0
    st.keep(~fluid | (np.linalg.norm(st.x - centre, axis=1) < 5.0 * R0))
    sim.prepare()
    st = sim.state
    s = _surface(sim)
    radial = (st.x - centre) / np.linalg.norm(st.x - centre, axis=1)[:, None]
    angle = _degrees((_normals(sim, s) * radial).sum(axis=1)[s])
    assert s.sum() > 200 and angle.mean() < bound
