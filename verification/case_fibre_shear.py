"""# Fibres in plane Couette flow: the rigid length, Jeffery's orbit, the flow around them

**What it checks.** The `fibres` effect (`solver/effects/fibres.py`, paper section 8)
inside the real SPH step. A fibre is two fluid particles, its ends, carried by
the flow like any other; after the position update, Eq. (12), every link is
projected back to its length L0 (midpoint kept; `fibres.constraint =
"projection"`, the default, leaves the ends' velocities to the flow, "rigid"
also removes their relative velocity along the link). Three questions: (1) is the length held to the
paper's 1e-5, and what does one step of the flow do to it; (2) do the fibres
turn as Jeffery's orbit of a slender fibre, that is as material lines of the
flow; (3) do they leave the flow alone, as the paper's "passive markers"
(section 8: their effect is already in the plastic viscosity, Eq. (1))?

**Problem.** Plane Couette flow of a Newtonian fluid between a plate at rest
(z = 0) and one moving at U along x (z = L), periodic in x and y, at its steady
profile u = U z / L: a uniform shear gamma = U / L, grad v = gamma e_x e_z^T.

**Reference.** A slender rigid fibre of direction p (|p| = 1) in a linear flow
turns as (Jeffery 1922, aspect ratio to infinity)

    dp/dt = (grad v) p - (p . (grad v) p) p,

whose solution here is the direction of the material line,

    p(t) = (p0x + gamma t p0z, p0y, p0z) / |...|,     in the x-z plane tan(theta) = tan(theta0) / (1 + gamma t tan(theta0)),

theta measured from x. The flow itself stays u = U z / L. In one step dt the
linear flow stretches a link by |p + gamma dt p_z e_x| - 1 = gamma dt p_x p_z + O(dt^2),
at most gamma dt / 2.

**Setup.** The plates, dummy layers, units and material of `channel.py`
(channel.build takes no `fibres` table, so the scene is written out here): L =
1 m, U = 1 m/s, gamma = 1/s, rho = 1 kg/m^3, nu = 0.05 m^2/s (Re = 20; the
steady profile is exact at any nu, which sets only the viscous step limit
0.1 r0^2 / nu and how fast disturbances are damped: at 0.05 the viscous and the
CFL limit 0.1 r0 / U meet near N = 24, which keeps the finest run to 1,156
steps). The periodic box is 2/3 L x 2/3 L (8, 12, 16 spacings at N = 12, 18,
24 particles across the gap), more than twice the fibre length, so that a link's
minimum image holds even for a fibre along x. The fluid starts on the steady
profile (the ends too) with the upper plate's dummy particles at U: the
Couette case verifies the start-up, and only from the steady profile on is the
shear uniform, as the reference needs (from rest it would take t ~ L^2 / nu =
20 s). `projection.density_relaxation = 0`, chosen after exploratory runs: the ends
sit off the lattice, and the default relaxation kicks the flow in the first
steps (measured in a variant).

Fibres: 24 of length L0 = L / 4 (3, 4.5, 6 spacings), n L0^3 / V = 0.84. The
same 24 fibres at every resolution: the case draws them once in units of L by
`fibres.place`'s rule (centres uniform, directions uniform on the sphere,
ends of different fibres at least r0 / 2 of N = 12 apart, crossing the
periodic sides freely), with both ends at least `fibres.margin` = 0.2 L from
the plates (2.4 to 4.8 r0; with w = 0 they stay there: the least gap over the
runs is 0.21 L with 24 fibres, 0.18 L with 48), and hands them to `populate` in place of its own draw;
`populate` then replaces the nearest bulk particle by each end as always (ends
up to 0.84 r0 off the lattice). `fibres.volume_fraction` = 24 / (fluid
particles) (Table 3's rule n = round(phi_f N)) and `fibres.density` = 2
`material.density`, so that an end's assigned volume rho_s phi_f V / (2 n rho)
is V / N, the bulk's: the ends carry no mass excess into the kernel sums (the
steel's, 1.6 times the bulk's at Mix 4, is a different question: it adds a
density-relaxation transient, solver/effects/fibres.py). `fibres.constraint =
"projection"` (the default). Run to gamma t = 4 (a fibre at 45 degrees turns to 11), sampled
every 0.25. Full level: N = 12, 18, 24; quick: N = 12 to gamma t = 2.

Variants at N = 12 (full level): dt / 2 (`timestep.cfl` and `timestep.viscous`
halved); 12 and 48 fibres (the first 12, and 48, of the same draw); the
default density relaxation 1; no fibres (control); `fibres.constraint =
"rigid"` (the stretching rate removed from the ends' velocities too); and a
diagnostic that replaces the link correction inside this case only,
"tracers" (no correction: the ends are fluid particles like the rest, also at
N = 24).

**Comparison.** (1) The largest |L - L0| / L0 of the step before the projection
(`last_info["length_error_before"]`: what the flow did) and after it, over all
fibres and steps; the first step, taken from the exact linear field, against
the linear field's stretch max_k (|p0k + gamma dt p0kz e_x| - 1); the
steady per-step stretch (the second half of the run) over gamma dt. (2) The
angle between each fibre and p(t) from its own p0 (sign-free), mean and worst
over the 24; the observed order of the mean at gamma t = 4 over N = 12-24
(least-squares slope); and two diagnostics of a material line: gamma_eff =
(p_x / p_z - p0x / p0z) / (gamma t), which is 1, and p_y / p_z, which keeps its
initial value (fibres with |p0z| > 0.3). (3) u against U z / L: L2 relative and
largest error of the bulk (tag 0) and of all fluid, the largest cross-stream
speed |v_y|, |v_z|, and the largest error of the layer means (N layers).

**Tolerances** (the 1 degree and the order were set from the estimate below
after exploratory runs, with other fibres, had given 2-3 degrees at N = 12 and
24; they were not changed after the runs of this page):

| quantity | tolerance | why |
|---|---|---|
| abs(L - L0) / L0 after the projection | <= 1e-5 | the paper's (section 8); the projection is exact, round-off expected |
| first-step stretch / the linear field's | within 5 % | at an end off the lattice the SPH velocity of a linear field is off by the viscous Laplacian's error there, O(nu dt gamma / r0), estimated at 2-3 % of the stretch rate at N = 12 |
| mean angle error at gamma t = 4, N = 24 | <= 1 degree | ends that saw the flow to the Couette case's accuracy (1e-3 U) would turn at a rate wrong by about 2e-3 U / (gamma L0) = 1 %, 0.4 degrees of the ~40 a fibre at 45 degrees turns; 1 degree allows 2.5 times that |
| observed order of the mean angle error | >= 1 | the ends sit off the lattice, where the SPH velocity is at best first order |
| bulk L2 relative error of u, N = 24 | <= 1 % | the Couette case's tolerance (issue 3) |
| bulk cross-stream speed, N = 24 | <= 5e-3 U | the Couette case's |
| quick level | measured plus a third | regression bounds: 1.65 degrees (1.24), L2 0.0072 (0.00543), cross 0.0054 U (0.00403) |

**Results** (full level; the tables below give every run). The shipped
constraint is `"projection"`, which leaves the ends' velocities to the flow.
An earlier version of this page ran what is now `"rigid"` as the default and
failed two tolerances (1.46 degrees, 0.89 % of U across the flow at N = 24);
the cause it found, below, is why the default changed.

| N | length error after | first-step stretch / linear | steady stretch / (gamma dt) | mean / worst angle error at gamma t = 4 (deg) | bulk L2 | bulk cross-stream / U | layer means / U |
|---|---|---|---|---|---|---|---|
| 12 | 6.7e-16 | 0.9953 | 0.478 | 1.92 / 4.4 | 0.0065 | 0.0058 | 0.0033 |
| 18 | 6.7e-16 | 0.9974 | 0.475 | 0.70 / 2.3 | 0.0034 | 0.0036 | 0.0014 |
| 24 | 6.7e-16 | 0.9994 | 0.476 | 0.66 / 2.2 | 0.0020 | 0.0023 | 0.00048 |
| 24, tracers | — | — | — | 0.46 / 2.1 | 0.0013 | 0.0014 | 0.00036 |
| 12, rigid | 6.7e-16 | 0.9953 | 0.097 | 2.98 / 10.3 | 0.0095 | 0.0094 | 0.0099 |

(1) The length holds to round-off, 7.8e-16 at worst, at every step of every
run: the paper's 1e-5 is met by ten orders of magnitude. The first step
stretches the links as the linear field does, to 0.5 % at N = 12 and 0.06 % at
N = 24 (1 - ratio: 4.7e-3, 2.6e-3, 5.9e-4), and half as much at dt / 2
(0.00216 against 0.00431): one step of the flow is gamma dt p_x p_z, first
order in dt. Every later step stretches them as much again, 0.475-0.478
gamma dt (max p_x p_z = 0.5; first order in dt: 1.02), since the ends keep
the flow's velocity and the projection only undoes each step's stretch; 97 to
100 % of the fibre-steps exceed 1e-5 before it. With the stretching rate
removed ("rigid") the per-step stretch is only 0.097 gamma dt: within one
step the fluid gives back a fraction of the removed velocity proportional to
dt (second order: 1.97 on the earlier page).

(2) The fibres turn with their material lines: the mean angle error at
gamma t = 4 is 1.92, 0.70 and 0.66 degrees at N = 12, 18, 24 (observed order
1.59), the worst 4.4, 2.3, 2.2; within the 1 degree at N = 24. It is noise,
not a slower or faster turn: gamma_eff is 0.969, 0.983, 0.987 on average, with
a spread of 0.17, 0.062, 0.053, and not the time step (1.84 degrees at
dt / 2). The same ends as plain tracers, without any correction, are off by
1.08 and 0.46 degrees at N = 12 and 24: the projection adds little to the
error of an SPH particle off the lattice at N = 24 (0.66 against 0.46). The
error grows with the number of fibres (1.46, 1.92, 2.73 degrees with 12, 24,
48 at N = 12); with "rigid" it is 2.98 degrees at N = 12, 1.5 times more.

(3) The fibres nearly leave the flow alone, as the paper's passive markers
should (their effect is in the plastic viscosity, Eq. (1)): at N = 24 the
bulk's L2 error is 0.20 % and its largest cross-stream speed 0.23 % of U,
within the Couette case's 1 % and 0.5 %, and close to the tracers' 0.13 % and
0.14 %; the layer means are off by 0.048 % of U (tracers 0.036 %, the
Couette page's steady profile 0.1 %). What is left shrinks with resolution
(cross-stream 0.58, 0.36, 0.23 % of U at N = 12, 18, 24) and grows with the
number of fibres (0.35, 0.58, 0.90 % with 12, 24, 48 at N = 12): each
projection moves two particles by a fraction of the step's stretch, a small
position noise that the pressure equation then evens out. "Rigid" is what
disturbs the flow: removing the stretching rate makes each fibre a rigid body
that the fluid must drag along, so each fibre puts a force dipole (a
stresslet) into the flow, as a real rigid fibre does. At N = 12 its ends move
at up to 4.9 % of U across the flow (the velocity taken out of the
stretching, w e, has y and z parts), the bulk at 0.94 % and its layer means
bend by 0.99 % of U (the default: 0.58 % and 0.33 %): the flow is faster than
U z / L in the lower half of the fibre layer and slower in the upper, a
smaller shear rate in the middle of the gap, where the fibres are. The
default density relaxation (1) also disturbs it: its first step stretches the
links 3.55 times more than the flow (it moves the ends off their kernel-sum
error), and the bulk's cross-stream speed is 1.5 % of U at N = 12.

**Verdict: PASS.** Every tolerance holds with the shipped constraint: the
length to round-off, the first step as the linear field's, the fibres on
Jeffery's orbit to 0.66 degrees at N = 24 and converging, the flow within the
Couette case's accuracy. The modelling choice this page settled: the paper's
fibres are passive markers whose effect on the flow is already in the plastic
viscosity, so the default projection leaves the ends' velocities to the flow;
`fibres.constraint = "rigid"` (and the paper's `"penalty"`, whose forces act
on the flow too) makes them act on it, which would count the fibres twice.
"""
import contextlib
import math
import time

import numpy as np

from solver.effects import fibres
from solver import scene
from solver.core.particles import FLUID
from solver.step.simulation import Simulation
from verification import channel
from cases.framework import Result

L, U, NU = 1.0, 1.0, 0.05  # gap (m), plate speed (m/s), kinematic viscosity (m^2/s): Re = U L / nu = 20
GAMMA = U / L  # shear rate (1/s)
L0 = L / 4  # fibre length (m): 3, 4.5, 6 spacings at N = 12, 18, 24
MARGIN = 0.2 * L  # both ends at least this far from the plates at placement (they stay there: w = 0)
BOX = 2.0 / 3.0 * L  # periodic x and y length (m): > 2 L0, so that minimum images hold a fibre aligned with x
FIBRES = 24  # fibres in the box (n L0^3 / V = 0.84)
STEEL_RATIO = 2.0  # fibres.density / material.density: an end's volume rho_s phi_f V / (2 n rho) = V / N, the bulk's
SAMPLE = 0.25  # gamma t between samples
LEVELS = {"quick": {"ns": [12], "end": 2.0, "variants": False}, "full": {"ns": [12, 18, 24], "end": 4.0, "variants": True}}
LOOSE = 1e-5  # paper section 8: |L - L0| <= 1e-5 (fibres.tolerance)
SEED = 1  # of the case's own draw of the fibres
QUICK = {"angle": 1.65, "l2_bulk": 0.0072, "cross_bulk": 0.0054}  # the quick level's measured 1.24 deg, 0.00543, 0.00403 plus a third


def fibre_set(count, separation=0.5 * L / 12):
    """(count, 2, 3) end positions (m): one draw, in units of L, shared by every resolution.

    fibres.place's rule (centres uniform in the box, directions uniform on the
    sphere, both ends at least MARGIN from each plate, ends of different fibres
    at least half the coarsest spacing apart; a fibre may cross the periodic
    sides), then folded into the periodic box.
    """
    inside = lambda p: (p[:, 2] > MARGIN) & (p[:, 2] < L - MARGIN)
    ends = fibres.place(count, L0, inside, [0.0, 0.0, 0.0], [BOX, BOX, L], np.random.default_rng(SEED), separation)
    ends[..., :2] %= BOX
    return ends


ENDS = fibre_set(2 * FIBRES)


# --- the scene -----------------------------------------------------------------
def build(n, n_fibres=FIBRES, relaxation=0.0, dt_factor=1.0, method="projection"):
    """The Couette channel of verification/channel.py (box BOX x BOX x L, n across) with ``n_fibres`` fibres.

    channel.build takes no fibres table, so the scene is written out here with
    the same plates, domain and material; the viscous step and the CFL number
    are scaled by ``dt_factor``; ``method`` is ``fibres.constraint``. The fluid starts on the steady profile
    u = U z / L (the fibre ends too), the upper plate's dummy particles at U.
    """
    r0 = L / n
    period = round(BOX / r0)
    big = 10.0 * L
    raw = {
        "effects": ["viscosity"] + (["fibres"] if n_fibres else []),
        "domain": {"lo": [0.0, 0.0, -4 * r0], "hi": [period * r0, period * r0, L + 4 * r0], "periodic": [True, True, False]},
        "resolution": {"spacing": r0},
        "material": {"density": 1.0, "plastic_viscosity": NU},
        "timestep": {"cfl": 0.1 * dt_factor, "viscous": 0.1 * dt_factor},
        "projection": {"density_relaxation": relaxation},
        "run": {"end_time": 1.0},
        "fluid": [{"shape": "box", "lo": [-big, -big, 0.0], "hi": [big, big, L]}],
        "wall": [
            {"shape": "box", "lo": [-big, -big, -big], "hi": [big, big, 0.0], "mode": "solid", "condition": "no-slip"},
            {"shape": "box", "lo": [-big, -big, L], "hi": [big, big, big], "mode": "solid", "condition": "no-slip"},
        ],
    }
    if n_fibres:
        n_fluid = period * period * n
        raw["fibres"] = {"volume_fraction": n_fibres / n_fluid, "length": L0, "density": STEEL_RATIO * 1.0,
                         "margin": MARGIN, "constraint": method}
    shipped = fibres.place
    fibres.place = lambda n, *args: ENDS[:n].copy()  # populate replaces bulk particles by these ends, as by its own draw
    try:
        sim = Simulation(scene.resolve(raw))
    finally:
        fibres.place = shipped
    assert len(fibres.pairs(sim.state.tag)[0]) == n_fibres
    st = sim.state
    top = (st.kind != FLUID) & (st.x[:, 2] > L)
    st.v[top] = (U, 0.0, 0.0)
    fl = st.kind == FLUID
    st.v[fl] = 0.0
    st.v[fl, 0] = U * st.x[fl, 2] / L
    return sim, period * r0


@contextlib.contextmanager
def tracers(on):
    """The diagnostic "tracers": no link correction at all, the ends are fluid particles like the rest
    (the link errors are still measured and recorded)."""
    if not on:
        yield
        return
    shipped = fibres.project

    def project(x, v, first, second, length, period, tol, rigid):
        x0 = x.copy()
        before, _, over = shipped(x, v, first, second, length, period, tol, False)
        x[:] = x0
        return before, 0.0, over

    fibres.project = project
    try:
        yield
    finally:
        fibres.project = shipped


# --- measurements --------------------------------------------------------------
def links(st, box):
    """Tags and link vectors (second minus first end, minimum image in x and y) of every fibre, by tag."""
    a, b = fibres.pairs(st.tag)
    d = st.x[b] - st.x[a]
    d[:, :2] -= box * np.round(d[:, :2] / box)
    order = np.argsort(st.tag[a])
    return st.tag[a][order], d[order], np.minimum(st.x[a, 2], st.x[b, 2])[order], np.maximum(st.x[a, 2], st.x[b, 2])[order]


def material_line(p0, t):
    """Jeffery's orbit in the slender limit: the direction of the material line p0 after a shear gamma t."""
    q = p0.copy()
    q[:, 0] += GAMMA * t * p0[:, 2]
    return q / np.linalg.norm(q, axis=1)[:, None]


def angle_errors(d, q, box):
    """Angle (degrees) between each link and the exact direction q, sign-free, and the link's unit vector.

    A link is shorter than box / 2 and is its minimum image; a stretched tracer
    pair (the "none" variant) need not be, and the x image nearest q is taken.
    """
    best = np.full(len(d), np.inf)
    unit = np.empty_like(d)
    for k in (0, -1, 1, -2, 2):
        e = d.copy()
        e[:, 0] += k * box
        p = e / np.linalg.norm(e, axis=1)[:, None]
        a = np.degrees(np.arccos(np.clip(np.abs(np.sum(p * q, axis=1)), 0.0, 1.0)))
        better = a < best
        best[better], unit[better] = a[better], p[better]
    return best, unit


def profile(st, n):
    """Errors of the fluid against u = U z / L: all fluid, bulk (tag 0) and layer means."""
    fl = st.kind == FLUID
    z, u = st.x[fl, 2], st.v[fl, 0]
    bulk = st.tag[fl] == 0
    exact = U * z / L
    l2_all, max_all = channel.errors(u, exact, U)
    l2_bulk, max_bulk = channel.errors(u[bulk], exact[bulk], U)
    zc, uc = channel.bin_profile(z, u, L, n)
    _, zm = channel.bin_profile(z, z, L, n)
    cross = np.abs(st.v[fl, 1:]).max(axis=1)
    return {"l2_all": l2_all, "max_all": max_all, "l2_bulk": l2_bulk, "max_bulk": max_bulk,
            "cross_all": float(cross.max()) / U, "cross_bulk": float(cross[bulk].max()) / U,
            "layer": (zc, uc - U * zm / L), "layer_max": float(np.abs(uc - U * zm / L).max()) / U}


def simulate(n, end, n_fibres=FIBRES, relaxation=0.0, dt_factor=1.0, mode="projection"):
    """One run to gamma t = ``end``; returns per-step length errors and per-sample orientation and profile.

    ``mode`` is a ``fibres.constraint`` ("projection", "rigid") or "none" (the tracers diagnostic).
    """
    t0 = time.perf_counter()
    with tracers(mode == "none"):
        sim, box = build(n, n_fibres, relaxation, dt_factor, "projection" if mode == "none" else mode)
        effect = next((e for e in sim.effects if e.name == "fibres"), None)
        out = {"n": n, "fibres": n_fibres, "relaxation": relaxation, "dt_factor": dt_factor, "mode": mode, "box": box,
               "steps": [], "samples": [], "placed": dict(effect.placed) if effect else {}}
        if effect:
            tags, d0, _, _ = links(sim.state, box)
            p0 = d0 / np.linalg.norm(d0, axis=1)[:, None]
            out["p0"] = p0
            out["length0"] = float(np.abs(np.linalg.norm(d0, axis=1) / L0 - 1).max())
            zmin, zmax = np.inf, -np.inf
        times = np.arange(1, int(round(end / SAMPLE)) + 1) * SAMPLE / GAMMA
        for t in times:
            while sim.t < t * (1 - 1e-12):
                info = sim.step(dt_cap=t - sim.t)
                li = effect.last_info if effect else {}
                out["steps"].append((sim.t, info.dt, li.get("length_error_before", 0.0), li.get("length_error_after", 0.0),
                                     li.get("over_tolerance", 0)))
            st = sim.state
            s = {"t": sim.t, **profile(st, n)}
            if effect:
                tg, d, lo, hi = links(st, box)
                assert np.array_equal(tg, tags)
                zmin, zmax = min(zmin, float(lo.min())), max(zmax, float(hi.max()))
                q = material_line(p0, sim.t)
                s["angle"], p = angle_errors(d, q, box)
                ok = np.abs(p0[:, 2]) > 0.3  # the ratio p_x / p_z is well conditioned
                s["gamma_eff"] = (p[ok, 0] / p[ok, 2] - p0[ok, 0] / p0[ok, 2]) / (GAMMA * sim.t)
                s["drift"] = float(np.abs(p[ok, 1] / p[ok, 2] - p0[ok, 1] / p0[ok, 2]).max())
                s["theta"] = np.degrees(np.arctan2(p[:, 2] * np.sign(p[:, 0] + 1e-300), np.abs(p[:, 0])))
            out["samples"].append(s)
        if effect:
            out["wall_gap"] = min(zmin, L - zmax)
    out["steps"] = np.array(out["steps"], float).reshape(-1, 5)
    out["wall_s"] = time.perf_counter() - t0
    return out


def length_stats(run):
    """First-step stretch against the linear field's, steady per-step stretch over gamma dt, error after."""
    steps = run["steps"]
    p0 = run["p0"]
    dt1 = steps[0, 1]
    stretched = np.sqrt((p0[:, 0] + GAMMA * dt1 * p0[:, 2]) ** 2 + p0[:, 1] ** 2 + p0[:, 2] ** 2)
    exact1 = float(np.abs(stretched - 1.0).max())
    half = steps[len(steps) // 2:]
    return {"first": steps[0, 2], "exact_first": exact1, "first_ratio": steps[0, 2] / exact1,
            "first_per_gdt": steps[0, 2] / (GAMMA * dt1), "steady_per_gdt": float(np.max(half[:, 2] / (GAMMA * half[:, 1]))),
            "steady_max": float(half[:, 2].max()), "before_max": float(steps[:, 2].max()), "after_max": float(steps[:, 3].max()),
            "over_fraction": float(steps[:, 4].sum() / (len(steps) * run["fibres"])), "dt_median": float(np.median(steps[:, 1])),
            "nsteps": len(steps)}


def worst_over_time(run, key):
    return max(s[key] for s in run["samples"])


def at_time(run, gt):
    return min(run["samples"], key=lambda s: abs(s["t"] * GAMMA - gt))


# --- the case ----------------------------------------------------------------------
def run(level):
    cfg = LEVELS[level]
    ns, end = cfg["ns"], cfg["end"]
    res = Result("fibre_shear", level)
    series = {n: simulate(n, end) for n in ns}
    variants = {}
    if cfg["variants"]:
        n = ns[0]
        variants["dt / 2"] = simulate(n, end, dt_factor=0.5)
        variants["12 fibres"] = simulate(n, end, n_fibres=FIBRES // 2)
        variants["48 fibres"] = simulate(n, end, n_fibres=2 * FIBRES)
        variants["density relaxation 1 (default)"] = simulate(n, end, relaxation=1.0)
        variants["rigid (stretching rate removed)"] = simulate(n, end, mode="rigid")
        variants["no correction: tracers (diagnostic)"] = simulate(n, end, mode="none")
        variants["no fibres (control)"] = simulate(n, end, n_fibres=0)
        finest_tracers = simulate(ns[-1], end, mode="none")
    runs = [(f"N = {n}", r) for n, r in series.items()] + [(f"N = {ns[0]}, {k}", r) for k, r in variants.items()]
    if cfg["variants"]:
        runs.append((f"N = {ns[-1]}, no correction: tracers (diagnostic)", finest_tracers))
    fibre_runs = [(k, r) for k, r in runs if r["fibres"]]
    stats = {k: length_stats(r) for k, r in fibre_runs if r["mode"] != "none"}
    fin = ns[-1]

    # --- tables
    lines = ["## Runs", "", "| run | fibres | L0 / r0 | steps | median gamma dt | ends moved off the lattice (max, r0) | least end-wall gap / L | wall time (s) |",
             "|---|---|---|---|---|---|---|---|"]
    for k, r in runs:
        dtm = float(np.median(r["steps"][:, 1]))
        moved = r["placed"].get("moved_max_m", float("nan")) * r["n"] / L
        gap = r.get("wall_gap", float("nan"))
        lines.append(f"| {k} | {r['fibres']} | {L0 * r['n'] / L:g} | {len(r['steps'])} | {GAMMA * dtm:.3g} | {moved:.3g} | {gap:.3g} | {r['wall_s']:.1f} |")
    lines += ["", "## Fibre length", "",
              "| run | first step: largest stretch before | the linear field's | ratio | steady (second half): largest stretch before / (gamma dt) | largest error after | fibre-steps over 1e-5 before |",
              "|---|---|---|---|---|---|---|"]
    for k, s in stats.items():
        lines.append(f"| {k} | {s['first']:.4g} | {s['exact_first']:.4g} | {s['first_ratio']:.4f} | {s['steady_per_gdt']:.3g} | {s['after_max']:.2g} | {s['over_fraction']:.3f} |")
    lines += ["", "## Orientation", "",
              "| run | mean angle error, gamma t = 1 / 2 / end (deg) | worst at end (deg) | gamma_eff / gamma at end: mean, std | largest out-of-plane drift of p_y / p_z |",
              "|---|---|---|---|---|"]
    for k, r in fibre_runs:
        a = [at_time(r, g)["angle"].mean() for g in (1.0, 2.0, end)]
        last = r["samples"][-1]
        lines.append(f"| {k} | {a[0]:.3g} / {a[1]:.3g} / {a[2]:.3g} | {last['angle'].max():.3g} | {last['gamma_eff'].mean():.4f}, {last['gamma_eff'].std():.4f} | {last['drift']:.3g} |")
    lines += ["", "## Flow (worst over the sampled times)", "",
              "| run | L2 relative, all fluid | L2 relative, bulk | max error / U, bulk | cross-stream / U, all | cross-stream / U, bulk | layer means, max / U |",
              "|---|---|---|---|---|---|---|"]
    for k, r in runs:
        w = {key: worst_over_time(r, key) for key in ("l2_all", "l2_bulk", "max_bulk", "cross_all", "cross_bulk", "layer_max")}
        lines.append(f"| {k} | {w['l2_all']:.3g} | {w['l2_bulk']:.3g} | {w['max_bulk']:.3g} | {w['cross_all']:.3g} | {w['cross_bulk']:.3g} | {w['layer_max']:.3g} |")
    mean_end = {n: series[n]["samples"][-1]["angle"].mean() for n in ns}
    if len(ns) > 1:
        p = channel.order(ns, [mean_end[n] for n in ns])
        lines += ["", f"Observed order of the mean angle error at gamma t = {end:g}, N = {ns[0]}-{fin}: {p:.3g}."]
    res.markdown("\n".join(lines))

    # --- verdict
    for k, s in stats.items():
        res.check(f"{k}: largest abs(L - L0) / L0 after the projection, every fibre and step", s["after_max"], LOOSE)
    for n in ns:
        s = stats[f"N = {n}"]
        res.check(f"N = {n}: first-step stretch / the linear field's, abs(ratio - 1)", abs(s["first_ratio"] - 1.0), 0.05)
        res.check(f"N = {n}: steady per-step stretch / (gamma dt)", s["steady_per_gdt"])
    if cfg["variants"]:
        s = stats[f"N = {ns[0]}, dt / 2"]
        res.check(f"N = {ns[0]}, dt / 2: first-step stretch / the linear field's, abs(ratio - 1)", abs(s["first_ratio"] - 1.0), 0.05)
        s1 = stats[f"N = {ns[0]}"]
        res.check(f"N = {ns[0]}: order in dt of the steady per-step stretch (dt, dt / 2)",
                  math.log(s1["steady_max"] / s["steady_max"]) / math.log(s1["dt_median"] / s["dt_median"]))
    for n in ns:
        res.check(f"N = {n}: worst angle error at gamma t = {end:g} (deg)", series[n]["samples"][-1]["angle"].max())
    if level == "full":
        res.check(f"N = {fin}: mean angle error at gamma t = {end:g} (deg)", mean_end[fin], 1.0)
        res.check(f"observed order of the mean angle error, N = {ns[0]}-{fin}", p, 1.0, op=">=")
        rf = series[fin]
        res.check(f"N = {fin}: L2 relative error of the bulk's u (worst over times)", worst_over_time(rf, "l2_bulk"), 0.01)
        res.check(f"N = {fin}: largest cross-stream speed of the bulk / U", worst_over_time(rf, "cross_bulk"), 5e-3)
        res.check(f"N = {fin}: L2 relative error of all fluid's u, ends included", worst_over_time(rf, "l2_all"))
        res.check(f"N = {fin}: largest layer-mean error / U", worst_over_time(rf, "layer_max"))
        rc = variants["no fibres (control)"]
        res.check(f"N = {ns[0]}, no fibres (control): L2 relative error (worst over times)", worst_over_time(rc, "l2_all"), 0.01)
        res.check(f"N = {ns[0]}: layer-mean error, 48 / 24 fibres", worst_over_time(variants["48 fibres"], "layer_max") / worst_over_time(series[ns[0]], "layer_max"))
    else:
        r = series[ns[0]]
        res.check(f"N = {ns[0]}: mean angle error at gamma t = {end:g} (deg)", mean_end[ns[0]], QUICK["angle"])
        res.check(f"N = {ns[0]}: L2 relative error of the bulk's u (worst over times)", worst_over_time(r, "l2_bulk"), QUICK["l2_bulk"])
        res.check(f"N = {ns[0]}: largest cross-stream speed of the bulk / U", worst_over_time(r, "cross_bulk"), QUICK["cross_bulk"])

    figures(res, series, variants, ns, end)
    return res


def figures(res, series, variants, ns, end):
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    ax = axes[0]
    for i, n in enumerate(ns):
        r = series[n]
        t = [s["t"] * GAMMA for s in r["samples"]]
        ax.plot(t, [s["angle"].mean() for s in r["samples"]], "-o", color=f"C{i}", ms=3, label=f"N = {n}, mean")
        ax.plot(t, [s["angle"].max() for s in r["samples"]], ":", color=f"C{i}", label=f"N = {n}, worst")
    for j, (k, r) in enumerate(variants.items()):
        if r["fibres"] and k != "dt / 2":
            t = [s["t"] * GAMMA for s in r["samples"]]
            ax.plot(t, [s["angle"].mean() for s in r["samples"]], "--", color=f"C{len(ns) + j}", lw=1, label=f"N = {ns[0]}, {k}, mean")
    ax.set_xlabel("gamma t")
    ax.set_ylabel("angle to the material line (deg)")
    ax.set_title("Fibre direction against Jeffery's orbit (slender limit)")
    ax.legend(fontsize=6)
    ax = axes[1]
    r = series[ns[-1]]
    t = np.array([0.0] + [s["t"] * GAMMA for s in r["samples"]])
    p0 = r["p0"]
    tt = np.linspace(0, end, 200)
    for k in range(min(8, len(p0))):
        q = np.array([material_line(p0[k:k + 1], x / GAMMA)[0] for x in tt])
        th = np.degrees(np.arctan2(q[:, 2] * np.sign(q[:, 0] + 1e-300), np.abs(q[:, 0])))
        th[1:][np.abs(np.diff(th)) > 90.0] = np.nan  # no line across the wrap at +-90 degrees
        ax.plot(tt, th, "-", color=f"C{k}", lw=1)
        th0 = np.degrees(np.arctan2(p0[k, 2] * np.sign(p0[k, 0] + 1e-300), abs(p0[k, 0])))
        ax.plot(t, [th0] + [s["theta"][k] for s in r["samples"]], "o", color=f"C{k}", ms=3)
    ax.set_xlabel("gamma t")
    ax.set_ylabel("angle of p from the x axis, in the x-z plane (deg)")
    ax.set_title(f"N = {ns[-1]}: eight fibres, SPH (dots) and the material line")
    res.figure("fibre_shear_orientation.png", fig)

    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    ax = axes[0]
    for i, n in enumerate(ns):
        zc, du = series[n]["samples"][-1]["layer"]
        ax.plot(du / U, zc, "-o", color=f"C{i}", ms=3, label=f"N = {n}, {FIBRES} fibres")
    for j, (k, r) in enumerate(variants.items()):
        if k in ("12 fibres", "48 fibres", "rigid (stretching rate removed)", "no fibres (control)"):
            zc, du = r["samples"][-1]["layer"]
            ax.plot(du / U, zc, "--", color=f"C{len(ns) + j}", lw=1, label=f"N = {ns[0]}, {k}")
    ax.axhspan(0, MARGIN, color="0.9")
    ax.axhspan(L - MARGIN, L, color="0.9")
    ax.axvline(0, color="k", lw=0.5)
    ax.set_xlabel("layer mean of u - U z / L, over U")
    ax.set_ylabel("z / L (grey: no fibre end)")
    ax.set_title(f"The flow around the fibres at gamma t = {end:g}")
    ax.legend(fontsize=6)
    ax = axes[1]
    for i, n in enumerate(ns):
        st = series[n]["steps"]
        ax.semilogy(st[:, 0] * GAMMA, st[:, 2], "-", color=f"C{i}", lw=1, label=f"N = {n}, before the projection")
        ax.semilogy(st[:, 0] * GAMMA, np.maximum(st[:, 3], 1e-17), ":", color=f"C{i}", lw=1, label=f"N = {n}, after")
    if "dt / 2" in variants:
        st = variants["dt / 2"]["steps"]
        ax.semilogy(st[:, 0] * GAMMA, st[:, 2], "-", color="k", lw=0.8, label=f"N = {ns[0]}, dt / 2, before")
    ax.axhline(LOOSE, color="r", lw=0.8, ls="--", label="paper's tolerance 1e-5")
    ax.set_xlabel("gamma t")
    ax.set_ylabel("largest |L - L0| / L0 in the step")
    ax.legend(fontsize=6)
    res.figure("fibre_shear_flow.png", fig)
