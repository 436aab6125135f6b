"""Steel fibres (solver/effects/fibres.py): Table 3's counts, random placement, the rigid link.

Setup: Table 3's rule on the Abrams cone at the paper's 23,581 particles; random
fibres in a cone and in a cube; pairs of end particles perturbed at random or
advected by a linear flow with explicit (Euler) steps and the projection after
each; a small fluid box (4,096 lattice particles) populated with fibres.
Reference: Table 3 as printed (validation/mixes.toml); geometry (inside, the
length L0); the statistics of directions uniform on the sphere; the momentum
and midpoint of two equal masses; the material line of a linear flow (Jeffery's
orbit of a slender fibre). Verdict: counts exact, volumes within 0.02 % (why:
test_table3), everything geometric to round-off, statistics within 4 standard
errors, scene errors name the key.
"""
import math
import tomllib
from types import SimpleNamespace

import numpy as np
import pytest
from scipy.spatial import cKDTree

from solver.core import species

from solver.scene.templates import abrams
from solver import effects
from solver.effects import fibres
from solver.core import geometry
from solver import scene
from solver.core.particles import FLUID, Particles
from solver.step.simulation import Simulation
from validation import mixes

EPS = np.finfo(float).eps


# --- Table 3 -----------------------------------------------------------------------

# Measured (percent of the printed value): exact cone volume, then the paper's rounded 5.498e-3 m^3.
STATED = {"mix2": (0.0110, 0.0149), "mix4": (-0.0021, 0.0018)}


@pytest.mark.parametrize("key", ["mix2", "mix4"])
def test_table3(key):
    """Table 3: 118 and 590 fibres, 236 and 1,180 ends exactly; 366.20 and 381.52 mm^3 within 0.02 %.

    The counts do not depend on the cone volume (round(phi_f N)). The assigned
    volume rho_s phi_f V / (2 n rho) does: with the exact cone volume
    pi H (R^2 + R r + r^2) / 3 = 5.49779e-3 m^3 it is 366.240 and 381.512 mm^3
    (+0.0110 % and -0.0021 % of the printed values), with the paper's rounded
    5.498e-3 m^3 366.255 and 381.527 mm^3 (+0.0149 %, +0.0018 %). No single rule
    with Table 1's densities gives both printed values: the steel per end is the
    same in both mixes (0.005 / 118 = 0.025 / 590), so the printed ratio
    381.52 / 366.20 = 1.04184 is a density ratio, against Table 1's
    2480.7 / 2381.4 = 1.04170, a 0.013 % discrepancy in the table itself. The
    tolerance 0.02 % covers it (and the printed rounding, 0.0014 %) and nothing
    is tuned; the measured differences are pinned to the figures above.
    """
    with open(mixes.DEFAULT_PATH, "rb") as fh:
        table3 = tomllib.load(fh)[key]["table3"]
    mix = mixes.load()[key]
    cone = abrams.cone_volume({})
    assert cone == pytest.approx(math.pi * 0.3 * (0.1**2 + 0.1 * 0.05 + 0.05**2) / 3, rel=1e-15)

    for volume, stated in zip((cone, 5.498e-3), STATED[key]):
        n, ends, v_end = fibres.counts(volume, table3["total_particles"], mix.fibre_volume_fraction, mix.fibre.density, mix.density)

        assert (n, ends) == (table3["fibres"], table3["fibre_end_particles"])
        deviation = (v_end * 1e9 / table3["assigned_volume_mm3"] - 1.0) * 100.0
        assert abs(deviation) < 0.02, (key, volume, v_end * 1e9)
        assert deviation == pytest.approx(stated, abs=1e-4)
        # the steel is conserved whatever the rounding of n: 2 n ends x V_e x rho = rho_s phi_f V
        assert ends * v_end * mix.density == pytest.approx(mix.fibre.density * mix.fibre_volume_fraction * volume, rel=1e-14)


def test_counts_round_to_nearest():
    """n = round(phi_f N): 0.005 x 23,581 = 117.9 -> 118, 0.025 x 23,581 = 589.5 -> 590 (up, not to even), 0.4 -> none."""
    assert fibres.counts(1.0, 23581, 0.005, 7800.0, 2400.0)[0] == 118
    assert fibres.counts(1.0, 23581, 0.025, 7800.0, 2400.0)[0] == 590
    assert fibres.counts(1.0, 1000, 0.0004, 7800.0, 2400.0) == (0, 0, 0.0)


# --- placement ----------------------------------------------------------------------

def _cone():
    shape = geometry.Frustum(np.zeros(3), 0.1, 0.05, 0.3)
    return shape, np.array([-0.1, -0.1, 0.0]), np.array([0.1, 0.1, 0.3])


def test_placement_inside_and_reproducible():
    """500 fibres of 30 mm in the Abrams cone: both ends 3 mm inside, length L0 to round-off, ends 3 mm apart, same seed same fibres.

    Round-off: end coordinates are ~0.3 m, so |L - L0| / L0 ~ eps x 0.3 / 0.03 = 2e-15; asserted below 1e-14.
    """
    shape, lo, hi = _cone()
    margin, L0, sep = 3e-3, 0.03, 3e-3

    def inside(p):
        return shape.sdf(p) < -margin

    ends = fibres.place(500, L0, inside, lo, hi, np.random.default_rng(7), separation=sep)

    assert ends.shape == (500, 2, 3)
    assert (shape.sdf(ends.reshape(-1, 3)) < -margin).all()
    lengths = np.linalg.norm(ends[:, 1] - ends[:, 0], axis=1)
    assert np.abs(lengths / L0 - 1.0).max() < 1e-14
    # ends of different fibres at least the separation apart
    d, _ = cKDTree(ends.reshape(-1, 3)).query(ends.reshape(-1, 3), k=2)
    others = d[:, 1] >= sep
    own = np.isclose(d[:, 1], L0)
    assert (others | own).all()
    assert np.array_equal(ends, fibres.place(500, L0, inside, lo, hi, np.random.default_rng(7), separation=sep))
    assert not np.allclose(ends, fibres.place(500, L0, inside, lo, hi, np.random.default_rng(8), separation=sep))


def test_placement_fails_cleanly():
    """A fibre longer than the region's diagonal cannot be placed: ValueError, not an endless loop."""
    box = geometry.Box(np.zeros(3), np.full(3, 0.01))
    with pytest.raises(ValueError, match="placed 0 of 3"):
        fibres.place(3, 0.03, lambda p: box.sdf(p) < 0.0, box.lo, box.hi, np.random.default_rng(0))


def test_orientations_isotropic():
    """20,000 unconstrained fibres: <p p^T> = I / 3 and <|p_z|> = 1/2 within 4 standard errors.

    For directions uniform on the sphere |p_z| is uniform on [0, 1] (sd 1/sqrt(12)),
    sd(p_z^2) = sqrt(1/5 - 1/9) = sqrt(4/45), sd(p_x p_y) = sqrt(1/15); the
    standard error is sd / sqrt(n). (No region: a boundary biases orientations,
    see the module docstring.)
    """
    n = 20000
    ends = fibres.place(n, 1.0, lambda p: np.ones(len(p), dtype=bool), np.zeros(3), np.ones(3), np.random.default_rng(3))
    p = ends[:, 1] - ends[:, 0]
    se = 4.0 / math.sqrt(n)

    assert abs(np.abs(p[:, 2]).mean() - 0.5) < se / math.sqrt(12.0)
    m = p.T @ p / n
    for i in range(3):
        assert abs(m[i, i] - 1.0 / 3.0) < se * math.sqrt(4.0 / 45.0)
        for j in range(i):
            assert abs(m[i, j]) < se * math.sqrt(1.0 / 15.0)
    assert np.abs(p.mean(axis=0)).max() < se / math.sqrt(3.0)  # sd(p_i) = 1/sqrt(3)


# --- the rigid link ------------------------------------------------------------------

def _raw(**fibre_keys):
    raw = {
        "effects": ["fibres"],
        "domain": {"lo": [-0.05, -0.05, -0.05], "hi": [0.21, 0.21, 0.21]},
        "resolution": {"spacing": 0.01},
        "material": {"density": 2381.4},
        "run": {"end_time": 1.0},
        "fluid": [{"shape": "box", "lo": [0.0, 0.0, 0.0], "hi": [0.16, 0.16, 0.16]}],
    }
    if fibre_keys:
        raw["fibres"] = fibre_keys
    return raw


def _effect(raw):
    sc = scene.resolve(raw)
    return fibres.Fibres(sc, SimpleNamespace(dx=sc["resolution"]["spacing"]))


def _state(x, v, tag):
    n = len(x)
    return Particles(x=x, v=v, p=np.zeros(n), vol=np.ones(n), kind=np.zeros(n, dtype=np.int8), tag=tag, pid=np.arange(n),
                     normal=np.zeros((n, 3)), depth=np.zeros(n), noslip=np.zeros(n), gradp=np.zeros((n, 3)),
                     wall=np.full(n, -1, dtype=np.int32))


def _pairs_state(rng, n_fibres=50, n_bulk=150, L0=0.03, jitter=0.1):
    """Bulk particles and perturbed fibre ends in random order; returns the state and the ends' (n, 2) indices."""
    ends = fibres.place(n_fibres, L0, lambda p: np.ones(len(p), dtype=bool), np.zeros(3), np.ones(3), rng)
    ends += rng.uniform(-jitter * L0, jitter * L0, ends.shape)
    x = np.concatenate([ends.reshape(-1, 3), rng.random((n_bulk, 3))])
    tag = np.concatenate([species.FIBRE_TAG0 + np.repeat(np.arange(n_fibres), 2), np.zeros(n_bulk)]).astype(np.int32)
    order = rng.permutation(len(x))
    v = rng.standard_normal((len(x), 3))
    where = np.argsort(order)[: 2 * n_fibres].reshape(n_fibres, 2)  # new index of each end
    return _state(x[order], v[order], tag[order]), where


@pytest.mark.parametrize("constraint", ["projection", "rigid"])
def test_projection_exact_and_conservative(constraint):
    """After a random 10 % perturbation: L = L0 to round-off, midpoint, momentum and the rotation rate kept;
    "projection" leaves the velocities alone, "rigid" removes the stretching rate and nothing else.

    Round-off: coordinates ~1 m, so |L - L0| / L0 and the direction carry ~eps / 0.03 = 7e-15 (asserted < 1e-12
    and 1e-13, the velocity along and across it 1e-13 of the relative speed); midpoints and momenta, sums
    of O(1) numbers, a few eps.
    """
    rng = np.random.default_rng(11)
    st, where = _pairs_state(rng)
    x0, v0, tag0 = st.x.copy(), st.v.copy(), st.tag.copy()
    d0 = x0[where[:, 1]] - x0[where[:, 0]]
    error0 = np.abs(np.linalg.norm(d0, axis=1) / 0.03 - 1.0)
    effect = _effect(_raw(constraint=constraint))

    effect.correct_positions(SimpleNamespace(state=st), 1e-3)

    a, b = where[:, 0], where[:, 1]
    d = st.x[b] - st.x[a]
    L = np.linalg.norm(d, axis=1)
    e = d / L[:, None]
    assert np.abs(L / 0.03 - 1.0).max() < 1e-12
    assert np.abs(e - d0 / np.linalg.norm(d0, axis=1)[:, None]).max() < 1e-13  # direction kept
    assert np.abs((st.x[a] + st.x[b]) - (x0[a] + x0[b])).max() < 10 * EPS
    assert np.abs((st.v[a] + st.v[b]) - (v0[a] + v0[b])).max() < 10 * EPS
    if constraint == "projection":
        assert np.array_equal(st.v, v0)
    else:
        dv, dv0 = st.v[b] - st.v[a], v0[b] - v0[a]
        scale = np.abs(dv0).max()  # the direction's round-off (above) times the relative speed
        assert np.abs(np.einsum("ij,ij->i", dv, e)).max() < 1e-13 * scale
        perp = dv0 - np.einsum("ij,ij->i", dv0, e)[:, None] * e
        assert np.abs(dv - perp).max() < 1e-13 * scale
    bulk = tag0 == 0
    assert np.array_equal(st.x[bulk], x0[bulk]) and np.array_equal(st.v[bulk], v0[bulk]) and np.array_equal(st.tag, tag0)
    info = effect.last_info
    assert info["fibres"] == 50 and info["over_tolerance"] == int((error0 > 1e-5).sum())
    assert info["length_error_before"] == pytest.approx(error0.max(), rel=1e-12)
    assert info["length_error_after"] < 1e-12


def test_projection_periodic_minimum_image():
    """A fibre across a periodic face (x = 0.005 and 0.995 of a 1 m period: 10 mm apart) is stretched to 30 mm across it."""
    raw = _raw()
    raw["domain"] = {"lo": [0.0, 0.0, 0.0], "hi": [1.0, 1.0, 1.0], "periodic": [True, False, False]}
    raw["fluid"] = [{"shape": "box", "lo": [0.0, 0.0, 0.0], "hi": [1.0, 1.0, 0.5]}]
    st = _state(np.array([[0.005, 0.5, 0.2], [0.995, 0.5, 0.2]]), np.zeros((2, 3)), np.full(2, species.FIBRE_TAG0, np.int32))

    _effect(raw).correct_positions(SimpleNamespace(state=st), 1e-3)

    assert st.x[:, 0] == pytest.approx([0.015, 0.985], abs=1e-15)


def test_unpaired_end_is_refused():
    st = _state(np.zeros((3, 3)), np.zeros((3, 3)), np.array([species.FIBRE_TAG0, species.FIBRE_TAG0, species.FIBRE_TAG0 + 1], np.int32))
    with pytest.raises(RuntimeError, match="tag 1000001 has 1 particles"):
        _effect(_raw()).correct_positions(SimpleNamespace(state=st), 1e-3)


def _advect(grad_v, p0, t_end, dt, L0=0.03, centre=(0.3, 0.2, 0.1)):
    """Two ends advected by v = grad_v x with explicit Euler steps, the projection after each; returns the direction."""
    c, p0 = np.asarray(centre), np.asarray(p0) / np.linalg.norm(p0)
    st = _state(np.array([c - 0.5 * L0 * p0, c + 0.5 * L0 * p0]), np.zeros((2, 3)), np.full(2, species.FIBRE_TAG0, np.int32))
    effect = _effect(_raw())
    ctx = SimpleNamespace(state=st)
    steps = round(t_end / dt)
    worst = 0.0
    for _ in range(steps):
        st.v = st.x @ grad_v.T
        st.x += st.v * dt  # Eq. (12)
        effect.correct_positions(ctx, dt)
        worst = max(worst, effect.last_info["length_error_after"])
    d = st.x[1] - st.x[0]
    return d / np.linalg.norm(d), 0.5 * (st.x[0] + st.x[1]), worst


@pytest.mark.parametrize("p0", [(1.0, 0.0, 1.0), (-1.0, 0.0, 2.0), (0.3, -0.5, 0.8)])
def test_jeffery_orbit_simple_shear(p0):
    """Simple shear v = (g z, 0, 0), g = 1/s, to g t = 5: the fibre turns as the material line, for every dt.

    Reference: a slender fibre (Jeffery's orbit, aspect ratio -> infinity) turns as
    a material line, p(t) ~ (I + g t S) p0 with S = e_x e_z^T, i.e. in the x-z plane
    tan(theta) = tan(theta0) / (1 + g t tan(theta0)). The Euler step maps the link
    d -> (I + g dt S) d and the projection only rescales it; since S^2 = 0,
    (I + a S)(I + b S) = I + (a + b) S, so n steps give exactly (I + g t S) d0: the
    scheme has no time-step error here (an O(dt) error would have been the
    generic expectation), and the midpoint, moved by the linear field at its own
    height, is exact too. The verdict is round-off, accumulated over up to 1,000
    steps: 1e-12, at dt = 0.01 s and 0.005 s alike.
    """
    g = 1.0
    grad_v = np.zeros((3, 3))
    grad_v[0, 2] = g
    t = 5.0
    s = np.zeros((3, 3))
    s[0, 2] = 1.0
    p0n = np.asarray(p0) / np.linalg.norm(p0)
    ref = (np.eye(3) + g * t * s) @ p0n
    ref /= np.linalg.norm(ref)
    centre = np.array([0.3, 0.2, 0.1])

    for dt in (0.01, 0.005):
        p, mid, worst = _advect(grad_v, p0, t, dt, centre=centre)

        assert np.abs(p - ref).max() < 1e-12, dt
        assert np.abs(mid - (centre + t * grad_v @ centre)).max() < 1e-12
        assert worst < 1e-12
    if p0[1] == 0.0:
        theta0 = math.atan2(p0[2], p0[0])
        assert math.atan2(p[2], p[0]) % math.pi == pytest.approx(math.atan(math.tan(theta0) / (1 + g * t * math.tan(theta0))) % math.pi,
                                                                   abs=1e-12)


def test_rotation_time_step_error():
    """Rigid rotation v = w x (x - c) (the vorticity half of a shear), w = 1/s, to w t = 2: the Euler error, second order.

    Jeffery: in pure rotation a fibre turns at w. The Euler step turns the link by
    atan(w dt) instead of w dt (and stretches it by sqrt(1 + w^2 dt^2), which the
    projection removes), so after n = t / dt steps the angle lags by
    n (w dt - atan(w dt)) = w t (w dt)^2 / 3 + O(dt^4): 6.67e-5 rad at dt = 0.01 s. The
    measured lag must equal that prediction to round-off (1e-12 rad) and fall by 4
    when dt is halved (within 0.1 %, the O(dt^4) term); without the projection the
    length would grow by (1 + w^2 dt^2)^(n / 2), 1 % here.
    """
    w, t = 1.0, 2.0
    grad_v = np.array([[0.0, -w, 0.0], [w, 0.0, 0.0], [0.0, 0.0, 0.0]])  # rotation about z through the origin
    lags = []
    for dt in (0.01, 0.005):
        p, _, worst = _advect(grad_v, (1.0, 0.0, 0.0), t, dt)
        n = round(t / dt)
        lag = w * t - math.atan2(p[1], p[0])
        predicted = n * (w * dt - math.atan(w * dt))

        assert lag == pytest.approx(predicted, abs=1e-12)
        assert worst < 1e-12
        lags.append(lag)
    assert lags[0] / lags[1] == pytest.approx(4.0, rel=1e-3)


# --- populate: a fluid box -----------------------------------------------------------

PHI = 0.025


@pytest.fixture(scope="module")
def boxes():
    """The 0.16 m box at r0 = 10 mm (4,096 particles) with and without 2.5 % of fibres (102 fibres of 30 mm)."""
    plain = _raw()
    plain["effects"] = []
    with_fibres = _raw(volume_fraction=PHI)
    return Simulation(scene.resolve(plain)).state, Simulation(scene.resolve(with_fibres)), with_fibres


def test_populate_counts_and_volumes(boxes):
    """Particle count unchanged; 2 round(phi N) ends, pairs by tag; each end V_e of Table 3's rule; the ends hold rho_s phi V / rho.

    The bulk carries the rest: its volumes (r0^3 on the lattice) scaled so that the fluid's volumes still add up to V,
    (V - 2 n V_e) / (N - 2 n) each, 0.966 r0^3 here (volume sums of 4,096 terms: 1e-12 relative).
    """
    plain, sim, _ = boxes
    st = sim.state
    n_fluid = int((plain.kind == FLUID).sum())
    volume = float(plain.vol[plain.kind == FLUID].sum())
    n = round(PHI * n_fluid)

    ends = species.is_fibre_end(st.tag)
    assert (len(st), int((st.kind == FLUID).sum())) == (len(plain), n_fluid) == (4096, 4096)
    assert n == 102 and int(ends.sum()) == 2 * n
    assert np.array_equal(np.bincount(st.tag[ends] - species.FIBRE_TAG0), np.full(n, 2))
    assert np.array_equal(np.sort(st.pid), np.sort(plain.pid))
    v_end = fibres.counts(volume, n_fluid, PHI, 7800.0, 2381.4)[2]
    assert np.all(st.vol[ends] == v_end)
    assert st.vol[ends].sum() == pytest.approx(7800.0 * PHI * volume / 2381.4, rel=1e-12)
    assert st.vol[st.kind == FLUID].sum() == pytest.approx(volume, rel=1e-12)
    assert np.allclose(st.vol[~ends], (volume - 2 * n * v_end) / (n_fluid - 2 * n), rtol=1e-12, atol=0.0)
    assert np.all(st.v[ends] == 0.0)
    assert sim.effects[0].placed["fibres"] == n


def test_populate_positions(boxes):
    """Ends r0/2 inside the box at length L0; only the replaced particles moved; no two particles closer than r0/2."""
    plain, sim, _ = boxes
    st = sim.state
    ends = species.is_fibre_end(st.tag)
    first, second = fibres.pairs(st.tag)
    box = geometry.Box(np.zeros(3), np.full(3, 0.16))

    assert (box.sdf(st.x[ends]) < -0.005).all()
    assert fibres.link_errors(st.x, first, second, 0.03, np.zeros(3)).max() < 1e-14
    by_pid = np.argsort(plain.pid)
    moved = np.linalg.norm(st.x - plain.x[by_pid][st.pid], axis=1) > 0.0
    assert np.array_equal(moved, ends)
    assert not cKDTree(st.x).query_pairs(0.5 * 0.01 * (1 - 1e-12))


def test_populate_reproducible(boxes):
    """The same resolution.seed gives the same fibres, another seed other fibres."""
    _, sim, raw = boxes
    again = Simulation(scene.resolve(raw)).state
    raw = dict(raw, resolution={"spacing": 0.01, "seed": 1})
    other = Simulation(scene.resolve(raw)).state

    assert np.array_equal(again.x, sim.state.x) and np.array_equal(again.tag, sim.state.tag)
    assert not np.array_equal(other.x, sim.state.x)


def test_step_holds_the_length(boxes):
    """One step of the box spinning about its vertical axis (gravity, no walls): the flow stretches the links, the projection restores them.

    Setup: v = w e_z x (x - c), w = 10/s; dt = 9.43e-4 s (the CFL criterion). A rigid
    rotation is divergence-free and the Euler update x += v dt stretches every link by
    sqrt(1 + (w dt)^2) - 1 = (w dt)^2 / 2 = 4.44e-5 relative. Verdict: the step's record
    shows that stretch (within 5 %: the projection of Eq. (10)-(11) barely changes a
    rigid rotation) and a length kept to round-off (1e-12).
    ``projection.density_relaxation = 0``: with the default 1 the uneven assigned volumes
    (ends 1.70 times the bulk's, kernel sums 1.13 against 0.99) are evened out by the
    relaxation in the first steps, ~0.05 m/s here, which stretches the links by 6e-3
    in this step (see solver/effects/fibres.py; not what this test is about).
    """
    _, _, raw = boxes
    raw = dict(raw, effects=["gravity", "fibres"], projection={"density_relaxation": 0.0})
    sim = Simulation(scene.resolve(raw))
    st = sim.state
    rel = st.x - 0.08
    w = 10.0
    st.v[:] = w * np.column_stack([-rel[:, 1], rel[:, 0], np.zeros(len(st))])

    info = sim.step()

    assert info.effects["fibres.fibres"] == 102
    assert info.effects["fibres.length_error_before"] == pytest.approx(math.sqrt(1 + (w * info.dt) ** 2) - 1, rel=0.05)
    assert info.effects["fibres.length_error_after"] < 1e-12
    first, second = fibres.pairs(sim.state.tag)
    assert fibres.link_errors(sim.state.x, first, second, 0.03, np.zeros(3)).max() < 1e-12


def _spinning(raw, **fibre_keys):
    raw = dict(raw, effects=["gravity", "fibres"], projection={"density_relaxation": 0.0})
    raw["fibres"] = dict(raw["fibres"], **fibre_keys)
    sim = Simulation(scene.resolve(raw))
    rel = sim.state.x - 0.08
    sim.state.v[:] = 10.0 * np.column_stack([-rel[:, 1], rel[:, 0], np.zeros(len(sim.state))])
    return sim


def test_penalty_holds_the_length(boxes):
    """The same spinning box with the paper's penalty iteration (fibres.constraint = "penalty").

    Reference: the paper's Step 4 criterion, |L - L0| / L0 <= 1e-5 for every fibre at the end of
    the step. Verdict: met after the secant iteration's attempts (more than one: the first attempt
    is the unconstrained step, which stretches the links by 4.4e-5), the first attempt's error
    recorded as in the projection, and a step limit that stops the run with the key named.
    """
    _, _, raw = boxes
    sim = _spinning(raw, constraint="penalty")
    info = sim.step()
    e = info.effects
    assert e["fibres.length_error_before"] == pytest.approx(math.sqrt(1 + (10.0 * info.dt) ** 2) - 1, rel=0.05)
    assert e["fibres.length_error_after"] <= 1e-5 and e["fibres.iterations"] >= 2
    first, second = fibres.pairs(sim.state.tag)
    assert fibres.link_errors(sim.state.x, first, second, 0.03, np.zeros(3)).max() <= 1e-5
    from solver.core.errors import BlowUp

    with pytest.raises(BlowUp, match=r"fibres\.max_iterations = 1 attempts"):
        _spinning(raw, constraint="penalty", max_iterations=1).step()


# --- scene errors -------------------------------------------------------------------

@pytest.mark.parametrize("key, value", [
    ("volume_fraction", 0.0), ("volume_fraction", -0.01), ("volume_fraction", 0.2), ("length", 0.0), ("density", -7800.0),
    ("constraint", "shake"), ("tolerance", 0.0), ("margin", -0.001), ("max_iterations", 0),
])
def test_bad_keys(key, value):
    with pytest.raises(scene.SceneError, match=rf"^fibres\.{key} = "):
        scene.resolve(_raw(**{key: value}))


def test_unplaceable_and_empty_scenes():
    """Fibres longer than the box fits, or a fraction that rounds to no fibre, stop with the key named."""
    with pytest.raises(scene.SceneError, match=r"^fibres\.length = 0\.5"):
        Simulation(scene.resolve(_raw(volume_fraction=0.001, length=0.5)))
    with pytest.raises(scene.SceneError, match=r"^fibres\.volume_fraction = 0\.0001: gives no fibre"):
        Simulation(scene.resolve(_raw(volume_fraction=1e-4)))
    with pytest.raises(scene.SceneError, match=r"^fibres\.volume_fraction = 0\.1, fibres\.density = 30000\.0: .* leaves no mass"):
        Simulation(scene.resolve(_raw(volume_fraction=0.1, density=30000.0)))


def test_with_aggregates():
    """Declared after "aggregates", the fibres take bulk (paste) particles only: the aggregate classes keep their
    particles and volumes, and the fluid's volumes still add up to the filled volume (1e-12)."""
    raw = _raw(volume_fraction=PHI)
    raw["effects"] = ["aggregates", "fibres"]
    raw["aggregates"] = {"diameters": [0.02], "densities": [2800.0], "volume_fractions": [0.1]}
    alone = _raw()
    alone["effects"] = ["aggregates"]
    alone["aggregates"] = raw["aggregates"]
    before = Simulation(scene.resolve(alone)).state
    st = Simulation(scene.resolve(raw)).state

    stones = before.tag == 1
    assert stones.sum() == 98  # round(0.1 x 0.16^3 / (pi 0.02^3 / 6))
    by_pid = np.argsort(st.pid)
    assert np.array_equal(st.tag[by_pid][before.pid[stones]], before.tag[stones])
    assert np.array_equal(st.vol[by_pid][before.pid[stones]], before.vol[stones])
    assert int(species.is_fibre_end(st.tag).sum()) == 2 * round(PHI * 4096)
    assert st.vol[st.kind == FLUID].sum() == pytest.approx(before.vol[before.kind == FLUID].sum(), rel=1e-12)


def test_position_effects_come_first():
    """Shifting after "fibres" would undo the length: refused; before it, accepted."""
    raw = _raw()
    raw["effects"] = ["fibres", "shifting"]
    with pytest.raises(scene.SceneError, match='"fibres" must come after "shifting"'):
        _effect(raw)
    raw["effects"] = ["shifting", "fibres"]
    _effect(raw)


def test_effect_registered():
    assert effects.registry()["fibres"] is fibres.Fibres
    assert {k.path for k in fibres.Fibres.keys} <= {k.path for k in scene.all_keys()}
