"""Steel fibres: pairs of end particles held at the fibre length (paper section 8, Table 3).

Model (paper section 8, after Kulasegaram & Karihaloo). A fibre is two fluid
particles, its ends, joined by a virtual rigid link of length L0
(``fibres.length``); both are tagged for the whole run, ``tag = FIBRE_TAG0 + j``
for fibre j (FIBRE_TAG0 = 1,000,000; the bulk is 0, aggregate classes use small
tags). The fibres are passive markers: their effect on the flow is already in
the plastic viscosity of the mix, Eq. (1) (``material.plastic_viscosity``), so
the ends move with the flow like any fluid particle and only their distance is
constrained. Everything is in SI units.

Counts (:func:`counts`, paper Table 3). With N fluid particles filling the
volume V (the cone, V = pi H (R^2 + R r + r^2) / 3), a volume fraction phi_f of
fibres, steel density rho_s and mix density rho:

    resolution      V_r = V / N                               (m^3, 233.15 mm^3 in the paper)
    fibres          n   = round(phi_f V / V_r) = round(phi_f N)
    end particles   2 n
    mass per end    m_e = rho_s phi_f V / (2 n)               (half a fibre's steel, kg)
    assigned volume V_e = m_e / rho                           (m^3; section 5: mass / density of the continuum)

The total steel mass is exactly rho_s phi_f V; the rounding of n changes the
mass per fibre, not the fibre content. For the paper's Mixes 2 and 4
(N = 23,581, phi_f = 0.5 % and 2.5 %, rho_s = 7800 kg/m^3, Table 1's rho =
2480.7 and 2381.4 kg/m^3) this gives 118 and 590 fibres and 236 and 1,180 ends,
as printed, and assigned volumes of

    V = 5.49779e-3 m^3 (exact cone):    366.240 and 381.512 mm^3  (+0.0110 %, -0.0021 %)
    V = 5.498e-3   m^3 (paper, rounded): 366.255 and 381.527 mm^3  (+0.0149 %, +0.0018 %)

against the printed 366.20 and 381.52 mm^3. No single rule with Table 1's
densities gives both printed values: m_e is the same in both mixes (0.005 / 118
= 0.025 / 590), so their ratio is a density ratio, 381.52 / 366.20 = 1.04184
printed against 2480.7 / 2381.4 = 1.04170 (Mix 2's printed value implies
rho = 2481.0 kg/m^3 with the exact cone, Mix 4's 2381.35). Nothing is tuned:
the counts match exactly, the volumes within 0.015 %
(solver/tests/test_fibres.py).

The other particles carry the rest, the fibre-free matrix, by the same rule
(its mass over rho): the bulk (tag 0) volumes are scaled by one factor so that
the fluid's assigned volumes still add up to V and the concrete's mass rho V
is kept (as solver.effects.aggregates does for the paste; Table 3 prints only the
ends):

    bulk volume     V_b -> V_b (V - sum of the other fluid volumes) / (sum of the bulk V_b)
                    = V (1 - phi_f rho_s / rho) / (N - 2 n) on a uniform fill

(231.80 and 225.33 mm^3 for Mixes 2 and 4, 0.994 and 0.966 of V / N).

Placement (:func:`place`, ``populate``). "Fibres are generated randomly": centres
uniform in the fluid region, orientations uniform on the sphere, and a fibre
is kept (rejection sampling) when both ends lie at least ``fibres.margin`` (m,
default r0/2, where the outermost lattice particles sit) inside the surface of
the ``[[fluid]]`` regions, within the box of the fluid particles, and, so that
no two particles nearly coincide, at least r0/2 from the ends of the fibres
already placed. In a convex region (a box, the cone) the whole fibre is then
inside. Near a surface the kept orientations are tangential by necessity (a
fibre cannot stand across it). Each end then replaces the nearest bulk fluid
particle (tag 0) not already replaced: it is moved to the end, tagged, given
V_e and zero velocity, so the particle count is unchanged (the paper's 23,581
include the ends); the remaining bulk is scaled as above. On a lattice every
other particle is then at least r0/2 from an end (a point is at least half a spacing from every lattice site but
its nearest).

Constraint (``correct_positions``, after the position update x += v dt, Eq. (12);
the paper's Steps 1-4). The paper checks |L_{n+1} - L0| after the update (Step 1)
and, where it exceeds 1e-5 (Step 2), adds equal and opposite penalty forces
along the link to the predictor, Eq. (6), and re-solves Eqs. (6, 7, 10, 11, 12)
(Step 3) until every fibre satisfies it (Step 4): ``fibres.constraint =
"penalty"`` (:class:`_Penalty`, through Effect.accept; every attempt costs a
whole step, projection and viscous solve included). The default,
``"projection"``, enforces the same condition directly, for every fibre, in
one pass after Eq. (12): with d = x2 - x1, L = |d|, e = d / L,

    x1 -= (L0 - L) / 2 e,    x2 += (L0 - L) / 2 e          (midpoint kept)

and leaves the ends' velocities as the flow made them: the fibres are passive
markers (section 8: their effect on the flow is already in the plastic
viscosity, Eq. (1)), so they must not act on the flow a second time.
``"rigid"`` also removes the link's stretching rate,

    w   = (v2 - v1) . e / 2,  v1 += w e,  v2 -= w e

which makes each fibre a rigid body that the fluid drags along: it puts a
force dipole (a stresslet) into the flow, as a real rigid fibre does, and the
penalty's forces do too. verification/case_fibre_shear.py measures the
difference in Couette flow (why "projection" is the default). Either way the
two ends carry equal masses, so the pair's momentum and centre of mass are
unchanged; the direction of the link, which the flow chose in the step, is
kept, and so is the relative velocity across it (the fibre's rotation). Each
particle belongs to one fibre at most, so one pass is exact to round-off.
Distances are minimum images along periodic directions. ``last_info`` records
the number of fibres, the largest |L - L0| / L0 before the correction (what the
flow did in the step) and after (what is left), and how many fibres exceeded
``fibres.tolerance`` before it; a fibre still above the tolerance after it (a
degenerate link of zero length) stops the run. Effects that move positions
(shifting) must be declared before "fibres".

The assigned volumes in the solver. V_e is the end's V_b in every kernel sum,
as the paper's m_b / rho: 1.58 (Mix 2) and 1.70 (Mix 4) times the bulk's. In a
4,096-particle box at Mix 4's ratios an end starts with a kernel sum of 1.13,
the bulk (which sees the ends' excess) with a median of 0.99, the mean being
the full sum since the volumes add up to V. The pressure equation's density
relaxation (``projection.density_relaxation``, default 1) evens this out in the
first steps, opening room around the ends and closing up the bulk: ~0.05 m/s
of velocity in that box's first step, which stretches the links by 6e-3 (the
flow alone: 4e-5). With the relaxation at 0 the ends follow the flow like their
neighbours from the start.

Cost: a scene without the effect constructs nothing. With it, every step finds
the pairs from the tags (the state is a re-sorted subset each step, so indices
are never kept) and corrects them in one compiled pass over the ends.
"""
import math

import numpy as np
from numba import njit
from scipy.spatial import cKDTree

from solver.core import geometry
from solver.effects import Effect, register
from solver.core.particles import FLUID
from solver.core import species
from solver.core.keys import Key, Number, show, nonnegative, one_of, positive
from solver.core.errors import SceneError
from solver.effects import require_last

SEPARATION = 0.5  # least distance between ends of different fibres at placement, in r0
DEFAULT_MARGIN = 0.5  # default fibres.margin, in r0


def counts(volume, particles, volume_fraction, steel_density, mix_density):
    """Fibres, end particles and assigned volume per end (m^3) of Table 3's rule.

    ``volume`` (m^3) filled by ``particles`` fluid particles; ``volume_fraction``
    phi_f (-), ``steel_density`` rho_s and ``mix_density`` rho (kg/m^3).
    n = round(phi_f V / (V / N)), 2 n ends, each carrying half of a fibre's steel,
    rho_s phi_f V / (2 n), as the volume mass / rho. With no fibre the volume is 0.
    """
    resolution = volume / particles
    fibres = int(math.floor(volume_fraction * volume / resolution + 0.5))
    if fibres == 0:
        return 0, 0, 0.0
    mass_per_end = steel_density * volume_fraction * volume / (2 * fibres)
    return fibres, 2 * fibres, mass_per_end / mix_density


def place(n, length, inside, lo, hi, rng, separation=0.0):
    """(n, 2, 3) end positions (m) of n random fibres of ``length`` (m).

    Centres uniform in the box [lo, hi], directions uniform on the sphere; a
    fibre is kept when ``inside(points) -> bool mask`` holds at both ends and
    its ends are at least ``separation`` (m) from the ends of the fibres kept
    before it. The same ``rng`` state gives the same fibres. Raises ValueError
    when fewer than n fit after many tries.
    """
    lo, hi = np.asarray(lo, float), np.asarray(hi, float)
    ends = np.empty((n, 2, 3))
    kept, tried = 0, 0
    limit = 1000 * n + 100_000
    while kept < n:
        if tried >= limit:
            raise ValueError(f"placed {kept} of {n} fibres of length {length:g} m after {tried} tries")
        batch = int(min(max(64, 4 * (n - kept)), limit - tried))
        tried += batch
        centre = lo + (hi - lo) * rng.random((batch, 3))
        direction = rng.standard_normal((batch, 3))
        direction /= np.linalg.norm(direction, axis=1)[:, None]
        a = centre - 0.5 * length * direction
        b = centre + 0.5 * length * direction
        ok = np.nonzero(inside(a) & inside(b))[0]
        for i in ok:
            if kept == n:
                break
            if separation > 0.0 and kept:
                placed = ends[:kept].reshape(-1, 3)
                near = min(np.min(np.sum((placed - a[i]) ** 2, axis=1)), np.min(np.sum((placed - b[i]) ** 2, axis=1)))
                if near < separation * separation:
                    continue
            ends[kept, 0], ends[kept, 1] = a[i], b[i]
            kept += 1
    return ends


def pairs(tag):
    """Indices (first, second) of the two ends of every fibre in a state's ``tag`` array."""
    idx = np.nonzero(species.is_fibre_end(tag))[0]
    idx = idx[np.argsort(tag[idx], kind="stable")]
    t = tag[idx]
    if len(idx) % 2 or np.any(t[0::2] != t[1::2]):
        per_tag = np.bincount(species.fibre_index(t))
        bad = int(np.nonzero((per_tag != 0) & (per_tag != 2))[0][0])
        raise RuntimeError(f"fibre ends do not come in pairs: tag {species.fibre_tag(bad)} has {per_tag[bad]} particles in the state")
    return idx[0::2].copy(), idx[1::2].copy()


@njit(cache=True)
def project(x, v, first, second, length, period, tol, rigid):
    """Set every link first[k]-second[k] to ``length`` (m), midpoint kept; with ``rigid`` the stretching rate removed too.

    In place on x (m) and, with ``rigid``, v (m/s); ``period`` (m) is the domain length along
    periodic directions and 0 elsewhere (minimum-image links). Returns the
    largest |L - L0| / L0 before and after the correction and the number of
    links above ``tol`` before it.
    """
    before = 0.0
    after = 0.0
    over = 0
    d = np.empty(3)
    for k in range(first.shape[0]):
        i, j = first[k], second[k]
        for c in range(3):
            d[c] = x[j, c] - x[i, c]
            if period[c] > 0.0:
                d[c] -= period[c] * np.round(d[c] / period[c])
        L = np.sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2])
        err = abs(L - length) / length
        if err > before:
            before = err
        if err > tol:
            over += 1
        if L == 0.0:  # no direction to keep: left for the caller to report
            after = max(after, 1.0)
            continue
        half = 0.5 * (length - L) / L
        for c in range(3):
            x[i, c] -= half * d[c]
            x[j, c] += half * d[c]
        if rigid:
            w = 0.0
            for c in range(3):
                w += (v[j, c] - v[i, c]) * d[c]
            w *= 0.5 / (L * L)
            for c in range(3):
                v[i, c] += w * d[c]
                v[j, c] -= w * d[c]
        L2 = 0.0
        for c in range(3):
            e = x[j, c] - x[i, c]
            if period[c] > 0.0:
                e -= period[c] * np.round(e / period[c])
            L2 += e * e
        err = abs(np.sqrt(L2) - length) / length
        if err > after:
            after = err
    return before, after, over


@njit(cache=True)
def link_errors(x, first, second, length, period):
    """|L - L0| / L0 of every link (-)."""
    out = np.empty(first.shape[0])
    for k in range(first.shape[0]):
        L2 = 0.0
        for c in range(3):
            e = x[second[k], c] - x[first[k], c]
            if period[c] > 0.0:
                e -= period[c] * np.round(e / period[c])
            L2 += e * e
        out[k] = abs(np.sqrt(L2) - length) / length
    return out


@register
class Fibres(Effect):
    """Fibre ends: tagged pairs of fluid particles kept at the fibre length (paper section 8)."""

    name = "fibres"
    keys = (
        Key("fibres", "volume_fraction", Number(0.0, 0.1, lo_open=True), 0.005, "-",
            "fibre volume fraction phi_f (Mix 2: 0.005, Mix 4: 0.025); fibres = round(phi_f x fluid particles), Table 3"),
        Key("fibres", "length", positive, 0.03, "m", "fibre length L0, kept between the two end particles (paper: 30 mm)"),
        Key("fibres", "density", positive, 7800.0, "kg/m^3",
            "steel density rho_s; an end's assigned volume is half a fibre's steel mass over material.density"),
        Key("fibres", "constraint", one_of("projection", "rigid", "penalty"), "projection", "-",
            'how the length is held: "projection" moves both ends along the link after Eq. (12), midpoint and momentum kept, '
            'velocities left to the flow (passive fibres); "rigid" also removes the stretching rate (the fibres act on the flow); '
            '"penalty" is the paper\'s Steps 1-4, forces along the links in Eq. (6) and the step solved again until the tolerance holds'),
        Key("fibres", "max_iterations", Number(1, integer=True), 30, "-",
            'penalty: attempts at a step before the run stops (the paper\'s Step 4 has no limit)'),
        Key("fibres", "tolerance", positive, 1e-5, "-",
            "largest |L - L0| / L0 after the correction (paper section 8: 1e-5); above it the run stops"),
        Key("fibres", "margin", nonnegative, None, "m",
            "placement: ends at least this far inside the [[fluid]] regions' surface (default r0 / 2)"),
    )

    def __init__(self, scene, context):
        super().__init__(scene, context)
        require_last(list(scene["effects"]), "fibres", "correct_positions",
                     "moves the particles after Eq. (12) (the fibre length is enforced last)")
        f = scene["fibres"]
        self.volume_fraction, self.length, self.density = f["volume_fraction"], f["length"], f["density"]
        self.tolerance = f["tolerance"]
        methods = {"projection": lambda: _Projection(self, rigid=False), "rigid": lambda: _Projection(self, rigid=True),
                   "penalty": lambda: _Penalty(self, f["max_iterations"])}
        self.method = methods[f["constraint"]]()
        self.dx = context.dx
        self.margin = DEFAULT_MARGIN * self.dx if f["margin"] is None else f["margin"]
        dom = scene["domain"]
        self.period = np.where(dom["periodic"], np.asarray(dom["hi"], float) - np.asarray(dom["lo"], float), 0.0)
        self.placed = {}

    def populate(self, state, rng):
        """Replace bulk fluid particles by the ends of round(phi_f N) random fibres (Table 3's counts)."""
        fluid = state.kind == FLUID
        n_fluid = int(fluid.sum())
        volume = float(state.vol[fluid].sum())
        rho = self.scene["material"]["density"]
        n, n_ends, v_end = counts(volume, n_fluid, self.volume_fraction, self.density, rho)
        if n == 0:
            raise SceneError(f"fibres.volume_fraction = {show(self.volume_fraction)}: gives no fibre with {n_fluid} fluid particles "
                             f"(round(phi_f N) = 0); raise it or the resolution")
        others = float(state.vol[fluid & (state.tag != 0)].sum())
        if others + n_ends * v_end >= volume:
            raise SceneError(f"fibres.volume_fraction = {show(self.volume_fraction)}, fibres.density = {show(self.density)}: "
                             f"the fibres' steel, {n_ends * v_end / volume:.3g} of the volume at material.density = {rho:g}, "
                             f"leaves no mass for the rest of the concrete")
        bulk = np.nonzero(fluid & species.is_paste(state.tag))[0]
        if len(bulk) < n_ends:
            raise SceneError(f"fibres.volume_fraction = {show(self.volume_fraction)}: needs {n_ends} fibre ends, "
                             f"only {len(bulk)} bulk fluid particles to make them of")
        shapes = [geometry.make_shape(spec) for spec in self.scene["fluid"]]
        xf = state.x[fluid]
        lo, hi = xf.min(axis=0), xf.max(axis=0)
        margin = self.margin

        def inside(p):
            sdf = np.min([s.sdf(p) for s in shapes], axis=0)
            return (sdf < -margin) & np.all((p >= lo) & (p <= hi), axis=1)

        try:
            ends = place(n, self.length, inside, lo, hi, rng, SEPARATION * self.dx)
        except ValueError as err:
            raise SceneError(f"fibres.length = {show(self.length)}, fibres.margin = {margin:g}: {err} inside the [[fluid]] "
                             f"regions (both ends at least the margin inside): shorten the fibres or the margin") from None
        points = ends.reshape(-1, 3)
        tree = cKDTree(state.x[bulk])
        taken = np.zeros(len(bulk), dtype=bool)
        chosen = np.empty(len(points), dtype=np.int64)
        k = min(16, len(bulk))
        _, near = tree.query(points, k=k)
        near = near.reshape(len(points), k)
        for e, p in enumerate(points):
            row = near[e]
            free = row[~taken[row]]
            if len(free) == 0:  # crowded: ask for every bulk particle in order of distance
                row = tree.query(p, k=len(bulk))[1].reshape(-1)
                free = row[~taken[row]]
            taken[free[0]] = True
            chosen[e] = bulk[free[0]]
        state.x[chosen] = points
        state.v[chosen] = 0.0
        state.vol[chosen] = v_end
        rest = fluid & species.is_paste(state.tag)
        rest[chosen] = False
        if rest.any():  # the matrix takes the rest of the volume (mass rho V kept)
            state.vol[rest] *= (volume - state.vol[fluid & ~rest].sum()) / state.vol[rest].sum()
        state.tag[chosen] = species.fibre_tag(np.repeat(np.arange(n, dtype=np.int32), 2))
        self.placed = {"fibres": n, "ends": n_ends, "assigned_volume_m3": v_end,
                       "moved_max_m": float(np.max(np.linalg.norm(points - tree.data[np.searchsorted(bulk, chosen)], axis=1)))}
        self.last_info["fibres"] = n

    def accelerate(self, ctx, vstar, dt):
        self.method.accelerate(ctx, vstar, dt)

    def correct_positions(self, ctx, dt):
        self.method.correct_positions(ctx, dt)

    def accept(self, ctx, dt):
        return self.method.accept(ctx, dt)


def _link_vectors(x, first, second, period):
    d = x[second] - x[first]
    return d - period * np.round(d / np.where(period > 0.0, period, 1.0))


class _Projection:
    """fibres.constraint = "projection" or "rigid": every link set to L0 after Eq. (12), in one pass."""

    def __init__(self, fibres, rigid):
        self.f, self.rigid = fibres, rigid

    def accelerate(self, ctx, vstar, dt):
        pass

    def accept(self, ctx, dt):
        return True

    def correct_positions(self, ctx, dt):
        f, st = self.f, ctx.state
        first, second = pairs(st.tag)
        if len(first) == 0:
            f.last_info.update({"fibres": 0, "length_error_before": 0.0, "length_error_after": 0.0, "over_tolerance": 0})
            return
        before, after, over = project(st.x, st.v, first, second, f.length, f.period, f.tolerance, self.rigid)
        f.last_info.update({"fibres": len(first), "length_error_before": float(before), "length_error_after": float(after),
                            "over_tolerance": int(over)})
        if after > f.tolerance:
            from solver.core.errors import BlowUp

            raise BlowUp(f"fibre length error {after:.3g} > fibres.tolerance = {f.tolerance:g} after the projection "
                         f"(a fibre whose ends coincide has no direction to keep)")


class _Penalty:
    """fibres.constraint = "penalty": the paper's Steps 1-4 (section 8).

    Step 1: after Eq. (12), the length error D_k = L_k - L0 of every fibre k.
    Step 2: where |D_k| / L0 exceeds the tolerance, equal and opposite
    accelerations g_k e_k and -g_k e_k on the two ends along the link (e_k its
    direction at the step's start, from the first end to the second) enter the
    predictor, Eq. (6). Step 3: the step is solved again from its start
    (Effect.accept; projection and viscous solve included). Step 4: until every
    fibre is within the tolerance. The paper says only that the forces are
    proportional to |L - L0|; here each g_k is the secant root of D_k(g_k),
    which the whole linear step makes nearly linear: the first guess is
    D_k / (2 dt^2), what would close the gap of two free particles, the next
    ones from the slope that the last two attempts measured.
    """

    def __init__(self, fibres, max_iterations):
        self.f, self.max_iterations = fibres, max_iterations
        self.attempt = 0

    def accelerate(self, ctx, vstar, dt):
        st = ctx.state
        first, second = pairs(st.tag)
        if self.attempt == 0:  # a new step: no force yet, the links as the step found them
            self.direction = _link_vectors(st.x, first, second, self.f.period)
            self.direction /= np.linalg.norm(self.direction, axis=1)[:, None]
            self.g = np.zeros(len(first))
            self.slope = np.full(len(first), -2.0 * dt * dt)
            self.previous = None
            self.first_errors = None
        push = (self.g * dt)[:, None] * self.direction
        vstar[first] += push
        vstar[second] -= push

    def correct_positions(self, ctx, dt):
        pass

    def accept(self, ctx, dt):
        f, st = self.f, ctx.state
        first, second = pairs(st.tag)
        gap = np.linalg.norm(_link_vectors(st.x, first, second, f.period), axis=1) - f.length
        worst = float(np.abs(gap).max()) / f.length if len(gap) else 0.0
        if self.first_errors is None:
            self.first_errors = (worst, int((np.abs(gap) > f.tolerance * f.length).sum()))
        if worst <= f.tolerance:
            f.last_info.update({"fibres": len(first), "length_error_before": self.first_errors[0], "length_error_after": worst,
                                "over_tolerance": self.first_errors[1], "iterations": self.attempt + 1})
            self.attempt = 0
            return True
        self.attempt += 1
        if self.attempt >= self.max_iterations:
            from solver.core.errors import BlowUp

            self.attempt = 0
            raise BlowUp(f"fibre penalty: length error {worst:.3g} > fibres.tolerance = {f.tolerance:g} after "
                         f"fibres.max_iterations = {self.max_iterations} attempts at the step")
        if self.previous is not None:
            g0, gap0 = self.previous
            dg = self.g - g0
            measured = np.divide(gap - gap0, dg, out=np.zeros_like(dg), where=dg != 0.0)
            ok = (dg != 0.0) & (measured < 0.0)  # closing force, closing gap: a usable slope
            self.slope[ok] = measured[ok]
        self.previous = (self.g.copy(), gap)
        self.g = self.g - gap / self.slope
        return False
