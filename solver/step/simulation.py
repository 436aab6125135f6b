"""One simulation: the particles of a scene and the projection step that advances them.

The step (paper section 4), with the effects composed once from the scene:
  1. sort particles by cell and find neighbours;
  2. kernel values, corrected kernel and corrected gradients (Eqs. (17)-(19));
  3. time step from Eq. (13), the force criterion (unless timestep.force_limits_step
     is false) and each effect's limit;
  4. predictor (Eq. (6)): v* = v + dt sum(effects);
  5. free surface, pressure Poisson equation (Eq. (10)) by PCG, corrector (Eq. (11)),
     the effects' velocity corrections, and every wall's kinematic condition
     (solver.step.boundaries: nothing moves into a wall);
  6. positions (Eq. (12)): x += v dt (walls move with their prescribed velocity);
  7. steps 4 to 6 again from the step's start while an effect does not accept
     the result (Effect.accept: the paper's fibre penalty iteration, section 8).

The step works on the fluid, its neighbours and their neighbours: the fluid's
wall neighbours need their own kernel sums complete (a wall particle's wetness,
in the free-surface test, is read from its sum). The other dummy particles enter no sum and only
move with their wall. (A 900 mm slump plate at 23,581 fluid particles has about
85,000 dummy particles, most of them far from the concrete for most of the run.)
"""
import math
import os
import time
from dataclasses import dataclass, field

import numpy as np

from solver.core import allocator, geometry, particles
from solver.linalg import blas
from solver.step import boundaries, packing
from solver.sph import correction, kernels, neighbours
from solver.step.projection import Projection
from solver.core.errors import BlowUp
from solver.core.errors import SceneError
from solver import effects
from solver.core.geometry import region_box


@dataclass
class Context:
    """What the effects see during one step (rebuilt every step)."""

    state: particles.Particles
    nb: neighbours.Pairs = None
    wv: np.ndarray = None  # W_ab per pair, 1/m^3
    fv: np.ndarray = None  # F_ab per pair, 1/m^5
    wt: np.ndarray = None  # corrected kernel per pair, 1/m^3
    gs: np.ndarray = None  # kernel-corrected gradient per pair, 1/m^4
    gw: np.ndarray = None  # fully corrected gradient per pair, 1/m^4
    shepard: np.ndarray = None  # kernel sum per particle
    fluid: np.ndarray = None  # mask of fluid particles
    near_surface: np.ndarray = None  # fluid whose support holds free-surface particles
    detached: np.ndarray = None  # per pair: wall pairs out of contact (solver.step.projection's unilateral contact); all in contact until the projection
    dx: float = 0.0  # initial spacing r0, m
    h: float = 0.0  # smoothing length, m
    kappa: float = 1.0  # lattice renormalisation of the Laplacian
    viscous_wall: object = None  # this step's wall condition of the viscous operator (Effect.viscous_wall), or None


def _timed(timings, name, call, *args):
    """call(*args), its wall seconds added to timings[name]."""
    t = time.perf_counter()
    call(*args)
    timings[name] = timings.get(name, 0.0) + time.perf_counter() - t


@dataclass
class StepInfo:
    dt: float
    pcg_iterations: int
    pcg_residual: float
    surface: int
    fallback: int  # particles whose gradient correction was dropped
    timings: dict = field(default_factory=dict)  # wall seconds per part of the step: neighbours+kernels, pressure, update, each effect by name
    effects: dict = field(default_factory=dict)  # what the effects report (solver iterations, yielded fraction)


def spacing(scene):
    """Initial particle spacing r0 (m) from resolution.spacing or resolution.particles."""
    res, dom = scene["resolution"], scene["domain"]
    if res["spacing"] is not None:
        return res["spacing"]
    return geometry.spacing_for_count(scene["fluid"], scene["wall"], dom["lo"], dom["hi"], res["particles"])


# Memory a run takes, measured (peak RSS over three steps less the interpreter's) on a tank of Bingham fluid with
# the implicit viscous solve, 1,000 to 22,000 fluid particles and about 1.2 wall particles each: about 20 kB per
# fluid particle with its walls (some 70 neighbour pairs each, a dozen float64 arrays per pair), and about 120 B
# per point of the domain's lattice, which the particle generation builds whole before it keeps the fluid's and
# the walls' (150 B here: a margin).
BYTES_PER_FLUID_PARTICLE = 20_000
BYTES_PER_LATTICE_POINT = 150


def machine_memory():
    """Bytes of memory this process may use: the machine's physical memory, or its cgroup's limit if lower."""
    total = os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
    try:
        limit = open("/sys/fs/cgroup/memory.max").read().strip()
        if limit.isdigit():
            total = min(total, int(limit))
    except OSError:
        pass
    return total


@dataclass
class MemoryEstimate:
    """The plausibility bound on a new run's memory, from the scene alone (nothing generated): its fluid particles
    (``resolution.particles``, or the fluid's volume over spacing^3), the points of the domain's lattice at that
    spacing, and the bytes they take by the measured costs above, against the machine's ``available`` bytes."""

    key: str  # the resolution key the scene gives: resolution.particles or resolution.spacing
    value: float
    fluid: float
    lattice: float
    available: int
    fluid_volume: float  # m^3
    domain_volume: float  # m^3

    @property
    def bytes(self):
        return self.fluid * BYTES_PER_FLUID_PARTICLE + self.lattice * BYTES_PER_LATTICE_POINT

    def text(self):
        return (f"{_gib(self.bytes)} for {self.fluid:.3g} fluid particles ({BYTES_PER_FLUID_PARTICLE / 1000:g} kB each with "
                f"their walls, {BYTES_PER_LATTICE_POINT} B per domain lattice point), of this machine's {_gib(self.available)}")

    def check(self):
        """Raise SceneError, naming the resolution key, its value and what fits, if the run cannot fit in memory."""
        if self.bytes <= self.available:
            return
        # both terms grow as spacing^-3, so the bytes are linear in the fluid count
        most = self.available / (BYTES_PER_FLUID_PARTICLE + BYTES_PER_LATTICE_POINT * self.domain_volume / self.fluid_volume)
        allowed = (f"at most about {most:.3g}" if self.key == "resolution.particles"
                   else f"at least about {(self.fluid_volume / most) ** (1 / 3):.3g} m (about {most:.3g} fluid particles)")
        raise SceneError(f"{self.key} = {self.value if self.key == 'resolution.particles' else format(self.value, 'g')}: the run would need about {self.text()}; allowed here: {allowed}")


def _gib(n):
    return f"{n / 2**30:.3g} GiB"


def memory_estimate(scene):
    """The :class:`MemoryEstimate` of a new run of the resolved ``scene``."""
    res, dom = scene["resolution"], scene["domain"]
    lo, hi = np.asarray(dom["lo"], float), np.asarray(dom["hi"], float)
    volume = 0.0
    for f in scene["fluid"]:  # the part inside the domain (a region may overfill a periodic direction): exact for a box
        box_lo, box_hi = (np.asarray(c, float) for c in region_box(f))
        inside = np.prod(np.clip(np.minimum(hi, box_hi) - np.maximum(lo, box_lo), 0.0, None)) / np.prod(box_hi - box_lo)
        volume += geometry.make_shape(f).volume() * inside
    extent = hi - lo
    if res["spacing"] is not None:
        key, value, dx = "resolution.spacing", res["spacing"], res["spacing"]
        fluid = volume / dx**3
    else:
        key, value, fluid = "resolution.particles", res["particles"], float(res["particles"])
        dx = (volume / fluid) ** (1 / 3)
    lattice = float(np.prod(np.floor(extent / dx) + 1))
    return MemoryEstimate(key, value, fluid, lattice, machine_memory(), volume, float(np.prod(extent)))


def minimum_fluid_particles(smoothing_ratio):
    """Lattice points in one kernel support: fewer fluid particles than this cannot form one."""
    n = math.ceil(kernels.SUPPORT * smoothing_ratio)
    idx = np.arange(-n, n + 1)
    X, Y, Z = np.meshgrid(idx, idx, idx, indexing="ij")
    return int(np.count_nonzero(X * X + Y * Y + Z * Z < (kernels.SUPPORT * smoothing_ratio) ** 2))


class Simulation:
    def __init__(self, scene, state=None, time_=0.0, step=0):
        allocator.keep_freed_pages()  # every step allocates its pair arrays afresh: keep their pages
        blas.single_threaded()  # BLAS threads spinning after a call take the core from the Numba loops
        self.scene = scene
        fresh = state is None
        if fresh:  # before anything is generated: the generation alone can take more than the machine has
            memory_estimate(scene).check()
        dom = scene["domain"]
        self.lo = np.asarray(dom["lo"], float)
        self.hi = np.asarray(dom["hi"], float)
        self.periodic = np.asarray(dom["periodic"], dtype=np.bool_)
        self.dx = spacing(scene)
        self.h = scene["resolution"]["smoothing_ratio"] * self.dx
        self._check_periodic_length()
        self.rho = scene["material"]["density"]
        rng = np.random.default_rng(scene["resolution"]["seed"])  # one stream: random fill, then what the effects draw
        if fresh:
            state = self._initial_state(rng)
        self.state = state
        self.t = time_
        self.steps = step
        proj = scene["projection"]
        self.projection = Projection(self.rho, scene["resolution"]["smoothing_ratio"], proj["tolerance"], proj["max_iterations"], proj["surface_threshold"], proj["density_relaxation"],
                                     proj["wall_contact"])
        self.ctx = Context(state=state, dx=self.dx, h=self.h, kappa=self.projection.kappa)
        registry = effects.registry()
        self.effects = [registry[name](scene, self.ctx) for name in scene["effects"]]
        walls = [e for e in self.effects if type(e).viscous_wall is not effects.Effect.viscous_wall]
        if len(walls) > 1:
            raise SceneError(f"effects = {scene['effects']}: " + " and ".join(f'"{e.name}"' for e in walls)
                             + " each set a wall condition of the viscous operator; declare one of them")
        self.viscous_wall = walls[0].viscous_wall if walls else None
        self.packing = []
        if fresh:  # aggregates, fibre ends: what the declared effects make of the generated fluid
            for e in self.effects:
                e.populate(state, rng)
        self.body_acceleration = sum((e.body_acceleration for e in self.effects), np.zeros(3))
        if not state.gradp.any():
            # The wall ghosts lag the tangential pressure gradient: start hydrostatic,
            # except along periodic directions, where no mean pressure gradient exists.
            start = self.rho * np.where(self.periodic, 0.0, self.body_acceleration)
            state.gradp[state.kind == particles.FLUID] = start
        self.moving_walls = [k for k, w in enumerate(scene["wall"]) if any(w["velocity"])]
        ts = scene["timestep"]
        self.alpha_cfl, self.alpha_force, self.dt_max, self.dt_min = ts["cfl"], ts["force"], ts["max"], ts["min"]
        self.force_limits_step = ts["force_limits_step"]
        self.relaxation_time = proj["relaxation_time"]
        self.max_acceleration = float(np.linalg.norm(self.body_acceleration))
        kc = scene["kernel"]
        self.correct, self.max_condition = kc["correction"], kc["max_condition"]
        self.w0 = kernels.w(0.0, self.h)
        if fresh and scene["resolution"]["packing"]:
            self.packing = packing.relax(self, scene["resolution"]["packing"])

    def _check_periodic_length(self):
        """A periodic direction must hold three cells of the neighbour search (three kernel supports): refuse a shorter
        one before anything is generated, naming the domain's keys (the search would fail at the first step)."""
        cell = kernels.SUPPORT * self.h / neighbours.REACH
        for d in np.nonzero(self.periodic)[0]:
            length = self.hi[d] - self.lo[d]
            if int(length // cell) < 3 * neighbours.REACH:
                raise SceneError(
                    f"domain.periodic[{d}] = true: the domain is {length:g} m long along {'xyz'[d]} (domain.hi[{d}] - "
                    f"domain.lo[{d}]); a periodic direction must be at least three kernel supports long, "
                    f"{3 * neighbours.REACH * cell:g} m at this resolution (h = {self.h:g} m): lengthen it or refine the "
                    "resolution")

    def _initial_state(self, rng):
        sc, dom = self.scene, self.scene["domain"]
        gen = geometry.generate(sc["fluid"], sc["wall"], dom["lo"], dom["hi"], self.dx, rng)
        need = minimum_fluid_particles(sc["resolution"]["smoothing_ratio"])
        if len(gen.fluid) < need:
            res = sc["resolution"]
            given = f"resolution.particles = {res['particles']}" if res["particles"] is not None else f"resolution.spacing = {res['spacing']:g}"
            raise SceneError(
                f"{given} gives {len(gen.fluid)} fluid particles: at least {need} are needed to fill one kernel support "
                f"(h = {sc['resolution']['smoothing_ratio']:g} r0)"
            )
        noslip = [1.0 if w["condition"] == "no-slip" else 0.0 for w in sc["wall"]]
        state = particles.build(gen, self.dx, noslip, [w["velocity"] for w in sc["wall"]])
        outside = np.any((state.x < self.lo) | (state.x > self.hi), axis=1)
        if outside.any():
            i = int(np.argmax(outside))
            raise SceneError(f"domain.lo = {self.lo.tolist()}, domain.hi = {self.hi.tolist()}: particle at {state.x[i].tolist()} lies outside; enlarge the domain")
        return state

    # --- the step -------------------------------------------------------------
    def prepare(self):
        """Sort, neighbours and corrected kernels of every particle at the current positions."""
        return self.prepare_part(self.state)[0]

    def prepare_part(self, st):
        """Sort ``st`` by cell, its neighbours and corrected kernels into the context; returns (fallbacks, permutation)."""
        ctx = self.ctx
        perm = neighbours.sort_order(st.x, self.h, self.lo, self.hi, self.periodic)
        st.permute(perm)
        ctx.nb = neighbours.find_pairs(st.x, self.h, self.lo, self.hi, self.periodic)
        ctx.wv, ctx.fv = correction.kernel_values(ctx.nb.r, self.h)
        ctx.shepard, ctx.wt, ctx.gs, ctx.gw, fallback = correction.corrected_gradients(
            ctx.nb.start, ctx.nb.nbr, ctx.nb.dx, ctx.wv, ctx.fv, st.vol, self.w0, self.max_condition, self.correct
        )
        ctx.fluid = st.kind == particles.FLUID
        ctx.detached = np.zeros(len(ctx.nb.nbr), dtype=bool)
        ctx.state = st
        return int(fallback.sum()), perm

    def in_reach(self):
        """Indices of the fluid, its neighbours, and their neighbours."""
        st = self.state
        reach = st.kind == particles.FLUID
        for _ in range(2):
            reach = neighbours.within(st.x, reach, kernels.SUPPORT * self.h, self.lo, self.hi, self.periodic)
        return np.nonzero(reach)[0]

    def force_time(self):
        """Force criterion force sqrt(h / a_max) (s); timestep.max when no force acts."""
        if self.max_acceleration > 0.0:
            return self.alpha_force * math.sqrt(self.h / self.max_acceleration)
        return self.dt_max

    def time_step(self):
        """Eq. (13) with a force criterion and the effects' limits (s)."""
        v = self.ctx.state.v[self.ctx.fluid]
        vmax = float(np.sqrt((v * v).sum(axis=1).max())) if len(v) else 0.0
        # The force criterion is an explicit scheme's; here the pressure is implicit and takes the body force (a
        # fluid at rest under gravity has v* = g dt, which the projection removes whatever dt), so a scene may let
        # the CFL criterion alone follow the flow (timestep.force_limits_step)
        limits = [self.dt_max, self.force_time()] if self.force_limits_step else [self.dt_max]
        if vmax > 0.0:
            limits.append(self.alpha_cfl * self.dx / vmax)  # Eq. (13), first criterion
        limits.extend(e.dt_limit(self.ctx) for e in self.effects)
        return min(limits)

    def step(self, dt_cap=np.inf):
        """Advance one step of at most ``dt_cap`` seconds; returns :class:`StepInfo`."""
        timings = {}
        t0 = time.perf_counter()
        index = self.in_reach()
        st = self.state.take(index)
        fallback, perm = self.prepare_part(st)
        index = index[perm]
        t1 = time.perf_counter()
        timings["neighbours+kernels"] = t1 - t0
        ctx = self.ctx
        dt_stable = self.time_step()
        if dt_stable < self.dt_min:
            raise BlowUp(
                f"time step collapsed to {dt_stable:.3g} s < timestep.min = {self.dt_min:g} s at t = {self.t:.6g} s, step {self.steps} "
                f"(max speed {float(np.linalg.norm(st.v[ctx.fluid], axis=1).max()):.3g} m/s)"
            )
        # Land on dt_cap (an output time) without a sliver of a step: when it is
        # less than two stable steps away, take it in two equal halves.
        dt = dt_cap / 2 if dt_stable < dt_cap < 2 * dt_stable else min(dt_stable, dt_cap)
        relax_time = self.relaxation_time if self.relaxation_time is not None else self.force_time()
        initial = {name: getattr(st, name).copy() for name in ("x", "v", "p", "gradp")}
        attempt = 0
        while True:  # once, unless an effect iterates a constraint through the step (Effect.accept)
            attempt += 1
            info = self._advance(st, dt, relax_time, timings, first=attempt == 1)
            if all([e.accept(ctx, dt) for e in self.effects]):
                break
            for name, value in initial.items():
                setattr(st, name, value.copy())
        t5 = time.perf_counter()
        self._store(st, index, dt)
        self.t += dt
        self.steps += 1
        self._drop_cleared_walls()
        timings["update"] += time.perf_counter() - t5
        self._check()
        reported = {f"{e.name}.{k}": v for e in self.effects for k, v in e.last_info.items()}
        reported["walls.held"] = self.held
        if self.projection.unilateral:
            reported["projection.contact_passes"] = info.contact_passes
            reported["projection.separated"] = info.separated
        return StepInfo(dt, info.iterations, info.residual, info.surface, fallback, timings, reported)

    def _advance(self, st, dt, relax_time, timings, first):
        """Predictor, projection, velocity corrections and positions of one attempt at the step (in place on ``st``).

        A later attempt (``first`` false) keeps the first one's wall contact: the effect that asked for it
        iterates on a response that the release of wall pairs would make jump.
        """
        ctx = self.ctx
        vstar = st.v.copy()
        for e in self.effects:
            _timed(timings, e.name, e.accelerate, ctx, vstar, dt)
        if first:
            # Force criterion from the physical forces of the predictor; the pressure
            # impulse is excluded, since it does not scale with dt near a wall.
            force = np.linalg.norm(vstar[ctx.fluid] - st.v[ctx.fluid], axis=1)
            self.max_acceleration = float(force.max()) / dt if len(force) else 0.0
        t2 = time.perf_counter()
        surface = self.projection.free_surface(st, ctx.nb, ctx.fv, ctx.shepard, self.dx)
        div = correction.fluid_divergence(ctx.nb.start, ctx.nb.nbr, ctx.nb.dx, ctx.gs, st.vol, st.kind, vstar, self.max_condition)
        v, info = self.projection.solve(st, ctx.nb, ctx.fv, ctx.gw, ctx.shepard, div, vstar, dt, surface, self.dx, self.body_acceleration, relax_time,
                                        contact=None if first else ctx.detached)
        ctx.detached = info.released  # a wall out of contact exerts no stress: the effects after the projection skip these pairs
        ctx.viscous_wall = self.viscous_wall(ctx) if self.viscous_wall is not None else None
        t3 = time.perf_counter()
        timings["pressure"] = timings.get("pressure", 0.0) + t3 - t2
        for e in self.effects:
            _timed(timings, e.name, e.correct_velocity, ctx, v, dt)
        t4 = time.perf_counter()
        self.held = boundaries.impermeable(ctx, v)  # the kinematic condition of every wall, after all that corrects v
        st.v = v
        st.x += v * dt  # Eq. (12)
        ctx.near_surface = info.near_surface
        timings["update"] = timings.get("update", 0.0) + time.perf_counter() - t4
        for e in self.effects:
            _timed(timings, e.name, e.correct_positions, ctx, dt)
        return info

    def _store(self, st, index, dt):
        """Write the stepped particles back; the ones out of reach move with their wall."""
        full = self.state
        away = np.ones(len(full), dtype=bool)
        away[index] = False
        full.x[away] += full.v[away] * dt
        for name in ("x", "v", "p", "gradp"):
            getattr(full, name)[index] = getattr(st, name)
        for d in np.nonzero(self.periodic)[0]:
            length = self.hi[d] - self.lo[d]
            full.x[:, d] = self.lo[d] + np.mod(full.x[:, d] - self.lo[d], length)

    def _drop_cleared_walls(self):
        """A moving wall (a lifted cone) leaves the scene once it is clear of the fluid, or has moved wall.travel.

        Clear: the bounding boxes of its particles and of the fluid are more than
        a kernel support (plus a spacing) apart along some axis; it then
        interacts with nothing and would only cost neighbour searches and
        domain extent. After its travel it leaves whatever still touches it
        (the operator takes the cone away).
        """
        st = self.state
        for k in self.moving_walls:
            mine = st.wall == k
            if not mine.any():
                continue
            travel = self.scene["wall"][k]["travel"]
            if travel is not None and self.t * np.linalg.norm(self.scene["wall"][k]["velocity"]) >= travel * (1 - 1e-12):
                st.keep(~mine)
                continue
            fl = st.kind == particles.FLUID
            gap = np.maximum(st.x[mine].min(axis=0) - st.x[fl].max(axis=0), st.x[fl].min(axis=0) - st.x[mine].max(axis=0))
            if gap.max() > kernels.SUPPORT * self.h + self.dx:
                st.keep(~mine)

    def _check(self):
        st = self.state
        fl = st.kind == particles.FLUID
        bad = ~np.isfinite(st.v).all(axis=1) | ~np.isfinite(st.x).all(axis=1) | ~np.isfinite(st.p)
        if bad.any():
            i = int(np.argmax(bad))
            raise BlowUp(f"non-finite state at t = {self.t:.6g} s, step {self.steps}: particle {st.pid[i]} has x = {st.x[i].tolist()}, v = {st.v[i].tolist()}, p = {st.p[i]:g}")
        free = ~self.periodic
        out = fl & np.any(((st.x < self.lo) | (st.x > self.hi)) & free, axis=1)
        if out.any():
            i = int(np.argmax(out))
            raise BlowUp(
                f"fluid particle {st.pid[i]} left the domain at t = {self.t:.6g} s, step {self.steps}: x = {st.x[i].tolist()}, "
                f"v = {st.v[i].tolist()} m/s (domain {self.lo.tolist()} to {self.hi.tolist()})"
            )

    # --- diagnostics ----------------------------------------------------------
    def diagnostics(self):
        """Scalar diagnostics of the current state (SI units)."""
        self.prepare()
        st = self.state
        fl = st.kind == particles.FLUID
        v2 = (st.v[fl] ** 2).sum(axis=1)
        surface = self.projection.free_surface(st, self.ctx.nb, self.ctx.fv, self.ctx.shepard, self.dx)
        # Interior: fluid whose whole support holds no free-surface particle.
        nb = self.ctx.nb
        rows = np.repeat(np.arange(len(st)), nb.counts)
        near_surface = np.zeros(len(st), dtype=bool)
        near_surface[rows[surface[nb.nbr]]] = True
        interior = fl & ~surface & ~near_surface
        full = kernels.lattice_sum(self.scene["resolution"]["smoothing_ratio"])
        ratio = self.ctx.shepard[interior] / full
        # Bulk: interior fluid whose support holds no dummy particle either. Next to a wall the
        # sum also reads the fluid's offset against the dummy lattice (a slump's bottom layers:
        # -0.4 % and -1.8 % in the first two at 1 s), not its density.
        near_wall = np.zeros(len(st), dtype=bool)
        near_wall[rows[st.kind[nb.nbr] != particles.FLUID]] = True
        bulk = interior & ~near_wall
        bulk_ratio = self.ctx.shepard[bulk] / full
        return {
            "time_s": self.t,
            "kinetic_energy_J": float(0.5 * self.rho * (st.vol[fl] * v2).sum()),
            "max_speed_m_s": float(np.sqrt(v2.max())) if len(v2) else 0.0,
            "density_error_mean": float(np.abs(ratio - 1.0).mean()) if len(ratio) else 0.0,
            "density_error_max": float(np.abs(ratio - 1.0).max()) if len(ratio) else 0.0,
            # signed, over the bulk: the volume change there is about minus this
            "density_change_mean": float((bulk_ratio - 1.0).mean()) if len(bulk_ratio) else 0.0,
            "bulk_particles": int(bulk.sum()),
            "max_pressure_Pa": float(st.p[fl].max()) if fl.any() else 0.0,
        }

    def estimate_dt(self):
        """Time step at the current state without stepping (s)."""
        self.prepare()
        return self.time_step()
