"""Viscous stresses of Eq. (6): (1/rho) div(2 mu d) with mu from solver.core.rheology.

Discretisation (Morris, Fox & Zhu 1997), renormalised on the lattice like the
pressure Laplacian (solver.step.projection), with the harmonic mean of the
particles' effective viscosities so that a yielded particle next to an
unyielded one sees the weaker of the two (the flux of momentum through the
interface is limited by the yielded side):

    rho V_a dv_a/dt = sum_b w_ab (v_b - v_a),   w_ab = 2 kappa V_a V_b mu_ab F_ab,
    mu_ab = 2 mu_a mu_b / (mu_a + mu_b).

For constant mu this is (mu/rho) nabla^2 v, the viscous term of an
incompressible fluid; for a varying mu it drops grad(mu) . (grad v)^T, which
vanishes in the channel flows of the verification layer.

Walls. A dummy particle w stands in for a ghost velocity. On a no-slip wall it
is the linear extrapolation through the wall velocity v_w at the wall surface
(Morris et al. 1997): v_a - v_ghost = beta (v_a - v_w), beta = 1 + d_w / d_a,
with d_w the depth of w below the surface and d_a the height of a above it,
d_a taken as at least r0 / 2 (the height of the first lattice layer) so that a
particle closing in on the wall does not get an unbounded beta. (Morris et al.
cap beta at 1.5 instead; with four dummy layers that cap removes most of the
wall's shear, beta being 2 to 8 for the layers a lattice particle sees, and
the channel flows slipped by about a spacing.) On a free-slip wall the ghost
carries v_a (no shear stress), and so does a pair out of contact in the
implicit solve (``Context.detached``, the projection's unilateral contact);
the explicit update runs in the predictor, before the step's contact is
known, and keeps every pair.

mu comes from the corrected velocity gradient of solver.sph.correction over fluid
neighbours and the shear rate of solver.core.rheology: from the velocity at the
start of the step in the explicit update, Newton-iterated within the step in
the implicit one (Viscosity.correct_velocity).

Solvers (``viscosity.solver``):
  explicit  v* += dt / (rho V_a) sum_b w_ab (v_b - v_a); stable for
            dt <= alpha_2 r0^2 rho / mu_max, the second criterion of Eq. (13).
            With a Bingham model in its unyielded limit mu = eta + m tau0 this is
            the 1e-9 s step that made the paper's runs take 40 h.
  implicit  (rho V_a) v_a - dt sum_b w_ab (v_b - v_a) = rho V_a v*_a, a symmetric
            positive-definite system (mass matrix plus a graph Laplacian) solved
            for the three components by PCG from v*: no viscous limit on dt,
            whatever mu. ``viscosity.preconditioner`` picks a smoothed-
            aggregation AMG V-cycle (pyamg, the default) or Jacobi, whose CG
            runs the three components in lockstep (solver.linalg.sparse.block_pcg:
            each product reads the matrix once for the three). Jacobi is the
            cheaper per step on two threads in every state measured (the Mix 1 and Mix 4
            slump steps, the Bingham column at dt = 1, 7 and 30 ms, where it
            took about 50, 80 and 100 iterations per solve against AMG's 8 to
            12; the creeping Mix 1 sheet at 19.5 s, 600 against 73 an
            iterate, Jacobi 1.3 times as fast, but AMG a sixth faster on one
            thread beside other work: pyamg's Gauss-Seidel is serial), but
            to the same residual tolerance (1e-5 in the mix scenes) the Mix 1
            headline run blew up with it at 0.57 s, twice, and went
            on with AMG from the same checkpoint (pressures of 1e8 Pa,
            hundreds of particles above 1 m/s near the lifting cone's rim:
            benchmarks/journal/2026-12-15-blas-lockstep-amg-stays.md). It happened where the bilateral wall
            condition sucked the concrete after the receding rim
            (solver/step/projection.py): under the unilateral
            contact Jacobi runs past it, matches AMG's spread to 0.2 mm and
            steps 1.6 times faster, and the mix scenes use it. AMG stays the
            default: its count does not grow with resolution, Jacobi's grows
            as 1/r0.
"""
import numpy as np
from numba import njit, prange
from scipy.sparse import csr_matrix

from solver.sph import correction
from solver.effects import Effect, register
from solver.core.errors import SolverDiverged
from solver.sph.ghost import MIN_HEIGHT, ghost_beta
from solver.linalg.sparse import block_pcg, converged, coupled_matmul, coupled_pcg, csr_pattern, matmul, shifted_block_pcg
from solver.core.rheology import MODELS, Rheology, shear_rate
from solver.core.keys import Key, Number, one_of, positive

# Picard: iterates without a new smallest change after which the step stops and keeps its best (by then the
# damping has halved the update as often, to a thirtieth of the Picard step: the iteration no longer moves)
STALLED = 5


@njit(cache=True, inline="always")
def _weight(k, a, b, kind, fv, vol, mu, kappa):
    mab = mu[a]
    if kind[b] == 0:
        mab = 2.0 * mu[a] * mu[b] / (mu[a] + mu[b]) if mu[a] + mu[b] > 0.0 else 0.0
    return 2.0 * kappa * vol[a] * vol[b] * mab * fv[k]


@njit(cache=True, parallel=True)
def explicit_increment(start, nbr, dx, fv, vol, kind, normal, depth, noslip, v, mu, kappa, scale, h_min, out):
    """out_a += scale / V_a * sum_b w_ab (v_b - v_a) with wall ghosts, for fluid a (scale = dt / rho)."""
    n = start.shape[0] - 1
    for a in prange(n):
        if kind[a] != 0:
            continue
        acc = np.zeros(3)
        for k in range(start[a], start[a + 1]):
            b = nbr[k]
            wk = _weight(k, a, b, kind, fv, vol, mu, kappa)
            if kind[b] == 0:
                for d in range(3):
                    acc[d] += wk * (v[b, d] - v[a, d])
            elif noslip[b] > 0.0:
                beta = ghost_beta(k, b, dx, normal, depth, h_min)
                for d in range(3):
                    acc[d] -= wk * noslip[b] * beta * (v[a, d] - v[b, d])
        for d in range(3):
            out[a, d] += scale / vol[a] * acc[d]


@njit(cache=True, parallel=True)
def assemble_implicit(start, nbr, dx, fv, vol, kind, normal, depth, noslip, v_wall, vstar, mu, kappa, rho, dt, h_min, row_of,
                      drag, drag_across, drag_normal, drag_velocity, detached):
    """CSR matrix (diagonal first in each row), the three right-hand sides and the rows' friction-wall weights.

    ``drag``, ``drag_across`` (1/s), ``drag_normal`` (unit) and ``drag_velocity`` (m/s) per particle add a friction
    wall, rho V dt (k (I - n n) + k_n n n)(u - v_w) (solver.effects.friction): its weights rho V k dt and rho V k_n dt per
    row are returned for the solver's wall block, its v_w part goes to the right-hand side. Wall pairs
    ``detached`` (out of contact, solver.step.projection) carry no ghost.
    """
    rows, indptr = csr_pattern(start, nbr, row_of)
    nrow = rows.shape[0]
    indices = np.empty(indptr[nrow], dtype=np.int32)
    data = np.empty(indptr[nrow])
    rhs = np.empty((3, nrow))
    weight = np.empty(nrow)
    normal_weight = np.empty(nrow)
    for i in prange(nrow):
        a = rows[i]
        p = indptr[i]
        diag = rho * vol[a]
        w, wn = rho * vol[a] * drag[a] * dt, rho * vol[a] * drag_across[a] * dt
        weight[i], normal_weight[i] = w, wn
        vn = 0.0
        for d in range(3):
            vn += drag_normal[a, d] * drag_velocity[a, d]
        b3 = np.empty(3)
        for d in range(3):
            b3[d] = rho * vol[a] * vstar[a, d] + w * drag_velocity[a, d] + (wn - w) * vn * drag_normal[a, d]
        indices[p] = i
        p += 1
        for k in range(start[a], start[a + 1]):
            b = nbr[k]
            wk = dt * _weight(k, a, b, kind, fv, vol, mu, kappa)
            if row_of[b] >= 0:
                diag += wk
                indices[p] = row_of[b]
                data[p] = -wk
                p += 1
            elif kind[b] != 0 and noslip[b] > 0.0 and not detached[k]:
                beta = ghost_beta(k, b, dx, normal, depth, h_min) * noslip[b]
                diag += wk * beta
                for d in range(3):
                    b3[d] += wk * beta * v_wall[b, d]
        data[indptr[i]] = diag
        for d in range(3):
            rhs[d, i] = b3[d]
    return rows, indptr, indices, data, rhs, weight, normal_weight


def axis_wall_shift(weight, normal_weight, normal):
    """The friction-wall blocks w (I - n n) + w_n n n of the rows as a diagonal per velocity component (n, 3), where
    every wall row's normal lies along an axis (one nonzero component: the plate, e_z, once the cone has gone), so
    that the three components do not couple; None where some normal is off the axes (the cone)."""
    walled = (weight != 0.0) | (normal_weight != 0.0)
    if np.any(np.count_nonzero(normal[walled], axis=1) != 1):
        return None
    n2 = normal * normal
    return weight[:, None] * (1.0 - n2) + normal_weight[:, None] * n2


COARSE_SOLVER = "pinv"  # pyamg's default: a dense pseudo-inverse of the coarsest level (a few rows)


def amg_hierarchy(a):
    """The smoothed-aggregation AMG hierarchy (pyamg) of the viscous matrix ``a`` (scipy CSR, SPD).

    One forward Gauss-Seidel sweep before the coarse correction and one
    backward after keep the V-cycle symmetric (CG needs that) at half the
    fine-level sweeps of pyamg's default symmetric pre- and post-smoothing: on
    Mix 1 at 23,581 particles 16 % more iterations, 11 % less time
    (benchmarks/journal/2026-12-15-viscous-tolerance-smoother.md).
    """
    import pyamg

    return pyamg.smoothed_aggregation_solver(
        a, symmetry="symmetric", presmoother=("gauss_seidel", {"sweep": "forward"}),
        postsmoother=("gauss_seidel", {"sweep": "backward"}), coarse_solver=COARSE_SOLVER)


def regalerkin(hierarchy, a):
    """Put the matrix ``a`` on the fine level of a pyamg hierarchy built for another matrix of the same rows and pattern.

    The aggregates and the smoothed prolongators P (R = P^T) are kept; the
    coarse operators are redone, A_l+1 = R_l A_l P_l, and with them the
    coarsest level's pseudo-inverse. The V-cycle stays symmetric positive
    definite for ``a``, so CG may use it. Within a step the Picard iterates
    change only the viscosities: a hierarchy reused whole preconditions the
    later iterates by the first iterate's matrix, and their solves took 2 to 3
    times the iterations of a fresh hierarchy (Mix 1, 23,581 particles, at
    0.6 s: 4-5, 8-11 and 12-15 per component); redone here they take what a
    fresh one takes, at a fifth of its setup cost.
    """
    import pyamg

    levels = hierarchy.levels
    levels[0].A = a
    for fine, coarse in zip(levels[:-1], levels[1:]):
        coarse.A = (fine.R @ fine.A @ fine.P).tocsr()
    hierarchy.coarse_solver = pyamg.coarse_grid_solver(COARSE_SOLVER)


def v_cycle(hierarchy, b, level=0):
    """One V-cycle of a pyamg hierarchy on A x = b from x = 0: the AMG preconditioner.

    pyamg's own preconditioner (``aspreconditioner``) runs its solve() with one
    cycle, which also forms the residual b - A x before and after the cycle for a
    stopping test that one cycle never uses: two fine-level products in a cycle
    of about five (the two smoothing sweeps, the residual, the transfers). This
    is the same cycle without them.
    """
    levels = hierarchy.levels
    if len(levels) == 1:
        return hierarchy.coarse_solver(levels[0].A, b)
    lv = levels[level]
    x = np.zeros_like(b)
    lv.presmoother(lv.A, x, b)
    coarse_b = lv.R @ (b - lv.A @ x)
    if level == len(levels) - 2:
        coarse_x = hierarchy.coarse_solver(levels[-1].A, coarse_b)
    else:
        coarse_x = v_cycle(hierarchy, coarse_b, level + 1)
    x += lv.P @ coarse_x
    lv.postsmoother(lv.A, x, b)
    return x


def _max_change(new, old, floor):
    """max |new - old| over components and particles, against max(max |new|, floor)."""
    scale = max(float(np.abs(new).max()) if len(new) else 0.0, floor)
    return float(np.abs(new - old).max()) / scale if len(new) else 0.0


def _rms_change(new, old, floor):
    """rms over particles of |new - old| (m/s), against max(rms |new|, floor)."""
    if not len(new):
        return 0.0
    scale = max(float(np.sqrt((new * new).sum(axis=1).mean())), floor)
    d = new - old
    return float(np.sqrt((d * d).sum(axis=1).mean())) / scale


class Anderson:
    """Anderson acceleration of a damped fixed-point iteration u = F(u) (Walker & Ni 2011), over ``depth`` earlier iterates.

    With the residual f_k = F(u_k) - u_k, the damping beta and the differences
    of the last ``depth`` iterates and residuals (du_i = u_i+1 - u_i,
    df_i = f_i+1 - f_i), the next iterate is

        u_k+1 = u_k + beta f_k - sum_i gamma_i (du_i + beta df_i),
        gamma = argmin | f_k - sum_i gamma_i df_i |_2,

    the combination of the recent iterates whose linearised residual is
    smallest. With no history (the first iterate) it is the damped step
    u_k+1 = u_k + beta f_k, and with beta = 1 that is u_k+1 = F(u_k).
    """

    def __init__(self, depth):
        self.depth = depth
        self.du, self.df, self.u, self.f = [], [], None, None

    def next(self, u, g, beta=1.0):
        """u_k+1 from u_k and g = F(u_k) (arrays of one shape), damped by ``beta``."""
        flat, f = u.ravel(), (g - u).ravel()
        if self.f is not None:
            self.du.append(flat - self.u)
            self.df.append(f - self.f)
            del self.du[:-self.depth], self.df[:-self.depth]
        self.u, self.f = flat.copy(), f
        step = beta * f
        if self.df:
            df = np.column_stack(self.df)
            gamma = np.linalg.lstsq(df, f, rcond=None)[0]
            step -= (np.column_stack(self.du) + beta * df) @ gamma
        return (flat + step).reshape(u.shape)


@register
class Viscosity(Effect):
    """Viscous stresses of the declared rheology, explicit or implicit."""

    name = "viscosity"
    keys = (
        Key("viscosity", "model", one_of(*MODELS), "newtonian", "-", "constitutive model (solver.core.rheology)"),
        Key("viscosity", "solver", one_of("explicit", "implicit"), "explicit", "-", "time integration of the viscous term"),
        Key("viscosity", "preconditioner", one_of("jacobi", "amg"), "amg", "-",
            "implicit PCG preconditioner: a smoothed-aggregation AMG V-cycle (pyamg), or Jacobi with the three components "
            "in lockstep (benchmarks/test_viscous_solve.py compares them)"),
        Key("viscosity", "tolerance", positive, 1e-8, "-", "residual of the implicit PCG, relative to the norm of the three components' right-hand side together"),
        Key("viscosity", "max_iterations", Number(1, integer=True), 5000, "-", "implicit PCG iteration limit; exceeding it stops the run"),
        Key("viscosity", "nonlinear", one_of("picard", "lagged"), "picard", "-",
            "implicit: mu Picard-iterated within the step, or lagged from the step's start (one solve)"),
        Key("viscosity", "nonlinear_tolerance", positive, 1e-3, "-", "Picard: stop when the velocity changes by less than this times its largest value"),
        Key("viscosity", "nonlinear_max_iterations", Number(1, integer=True), 30, "-", "Picard: iteration limit per step (the last iterate is kept)"),
        Key("viscosity", "nonlinear_damping", Number(0.0, 1.0, lo_open=True), 0.5, "-",
            "Picard: u_k+1 = u_k + omega (F(u_k) - u_k), omega from 1 times this each time the change grows (1: plain Picard)"),
        Key("viscosity", "nonlinear_start", one_of("projected", "previous"), "projected", "-",
            "Picard: the first iterate u_0, whose viscosity the first solve uses: the projected velocity v** or the "
            "velocity at the step's start (the previous step's answer; a flow that changes slowly then converges in one solve)"),
        Key("viscosity", "nonlinear_norm", one_of("max", "rms"), "max", "-",
            "Picard: the change that stops the iteration, over the fluid particles: the largest |F(u) - u| against the "
            "largest |F(u)|, or the root mean square of |F(u) - u| against that of |F(u)|"),
        Key("viscosity", "nonlinear_velocity_floor", positive, 1e-6, "m/s",
            "Picard: the change is measured against the largest speed or this, whichever is larger (a stopped flow converges too)"),
        Key("viscosity", "nonlinear_history", Number(0, integer=True), 0, "-",
            "Picard: Anderson acceleration over this many earlier iterates (0: the damped Picard iteration alone; "
            "from rest it can hold a Bingham flow still: verification/case_accuracy_cost.py)"),
        Key("viscosity", "nonlinear_forcing", Number(0.0, 1.0), 0.0, "-",
            "Picard: inexact iterates, each PCG to max(viscosity.tolerance, this times the previous iterate's change) "
            "(0: every iterate to viscosity.tolerance)"),
    )

    def __init__(self, scene, context):
        super().__init__(scene, context)
        mat, sec = scene["material"], scene["viscosity"]
        self.rheology = Rheology(sec["model"], mat["plastic_viscosity"], mat["yield_stress"], mat["papanastasiou_m"], mat["flow_index"])
        self.rho = mat["density"]
        self.alpha = scene["timestep"]["viscous"]
        self.implicit = sec["solver"] == "implicit"
        self._solve = self._solve_amg if sec["preconditioner"] == "amg" else self._solve_jacobi
        self.tolerance, self.max_iterations = sec["tolerance"], sec["max_iterations"]
        self.picard = sec["nonlinear"] == "picard"
        self.nonlinear_tolerance, self.nonlinear_max_iterations = sec["nonlinear_tolerance"], sec["nonlinear_max_iterations"]
        self.nonlinear_floor = sec["nonlinear_velocity_floor"]
        self.damping = sec["nonlinear_damping"]
        self.history = sec["nonlinear_history"]
        self.forcing = sec["nonlinear_forcing"]
        self.start_previous = sec["nonlinear_start"] == "previous"
        self._change = _rms_change if sec["nonlinear_norm"] == "rms" else _max_change
        self.max_condition = scene["kernel"]["max_condition"]
        self.kappa = context.kappa
        self.r0 = context.dx
        self.mu_max = self.rheology.eta

    def _corrector(self, ctx):
        """The fluid-only gradient correction of this configuration (solver.sph.correction.fluid_corrector)."""
        st = ctx.state
        return correction.fluid_corrector(ctx.nb.start, ctx.nb.nbr, ctx.nb.dx, ctx.gs, st.vol, st.kind, self.max_condition)

    def _rates(self, ctx, v, corrector):
        """Shear rate sqrt(2 d:d) per particle (1/s) of the velocity field v, with the gradient correction ``corrector``."""
        st = ctx.state
        grad = correction.fluid_gradient(ctx.nb.start, ctx.nb.nbr, ctx.gs, st.vol, st.kind, v, *corrector)
        return shear_rate(grad, ctx.fluid)

    def _viscosity(self, ctx, v, corrector=None):
        """Effective (secant) viscosity mu = tau / gamma_dot of v (Pa s), and its shear rate. ``corrector``: the
        configuration's gradient correction where the caller keeps it (the Picard iterates of one step share it:
        the gradient of an iterate then costs 57 % of a gradient that builds it, benchmarks/journal/2026-12-18-lockstep-product-registers.md)."""
        if self.rheology.name == "newtonian":
            return np.full(len(ctx.state), self.rheology.eta), None
        gd = self._rates(ctx, v, self._corrector(ctx) if corrector is None else corrector)
        mu = self.rheology.viscosity(gd)
        fl = ctx.fluid
        self.last_info["yielded_fraction"] = float(self.rheology.yielded(gd[fl], mu[fl]).mean()) if fl.any() else 0.0
        self.mu_max = float(mu[fl].max()) if fl.any() else self.rheology.eta
        return mu, gd

    def accelerate(self, ctx, vstar, dt):
        """Explicit: the viscous increment in the predictor, Eq. (6), mu from the velocity at the start of the step."""
        if self.implicit:
            return
        st, nb = ctx.state, ctx.nb
        mu, _ = self._viscosity(ctx, st.v)
        self._explicit_mu = mu  # the wall slip's decay after the projection uses it (correct_velocity)
        explicit_increment(nb.start, nb.nbr, nb.dx, ctx.fv, st.vol, st.kind, st.normal, st.depth, st.noslip, st.v, mu,
                           self.kappa, dt / self.rho, MIN_HEIGHT * self.r0, vstar)

    def correct_velocity(self, ctx, vstar, dt):
        """Implicit: the backward-Euler viscous solve on the projected velocity, with this step's wall condition
        (``ctx.viscous_wall``, wall friction) coupled into it. Explicit: that condition's exact decay alone.

        After the projection, not in the predictor: loaded in the predictor with
        gravity, a material of 2e7 Pa s on a no-slip bed carries its own weight
        by viscous normal stresses (a sag that the projection then removes,
        leaving P = 0 instead of the hydrostatic pressure). Those count as
        deviatoric stress, lower mu and make an unyielded layer creep ever
        faster (verification/case_yield_holds.py). Projected first, the pressure
        holds the weight and the viscous solve sees only what it does not hold.

        Nonlinearity (``viscosity.nonlinear``). ``lagged``: mu from the velocity
        at the start of the step, one linear solve. A material at rest then has
        eta + m tau0 everywhere and the solve holds it rigid; its shear rate can
        grow only by about tau / tau0 per step, and a start-up from rest lags
        by some tens of steps (verification/case_bingham_startup.py).
        ``picard`` (default): iterate from u_0 = v**,

            rho V u_k+1 - dt L(mu(u_k)) u_k+1 = rho V v**,

        L(mu) the viscous operator with the secant viscosities mu = tau /
        gamma_dot at the shear rate of u_k: every iterate solves the same kind
        of SPD system, and at convergence u solves the backward-Euler step with
        the viscosity of its own velocity. It stops when the fixed-point
        residual max |F(u_k) - u_k| (F the solve above) falls below
        ``nonlinear_tolerance`` times max |F(u_k)| or times
        ``nonlinear_velocity_floor``, whichever is larger, keeping F(u_k). If it
        does not, it stops after ``nonlinear_max_iterations``, or once
        ``STALLED`` (5) iterates in a row have not lowered the smallest change
        so far, and keeps the F(u_k) of that smallest change (the step records
        the iterations and that change). Keeping the last iterate instead, a
        slow-flow step of the paper-resolution Mix 1 run whose change grew
        after 8 iterates ran on to the limit of 30 and kept a velocity 2.7
        times as far from the fixed point as its best (commit 85f36d3).
        Start (``nonlinear_start``): "previous" starts from u_0 = v_n, the
        velocity at the step's start (the previous step's answer), so that the
        first solve takes its viscosity and the first change is the step's own. Norm (``nonlinear_norm``): "rms"
        measures the change as the rms of |F(u_k) - u_k| over the fluid
        against the rms speed. On the creeping sheet (benchmarks/journal/2026-12-25-creeping-sheet.md,
        "The creeping sheet") the start saves an iterate and a quarter of the
        PCG work; the rms rule saves an iterate and lands 2.6 times further
        from a converged step. Damping
        (``nonlinear_damping``, d): the next iterate is u_k + omega (F(u_k) -
        u_k), omega = 1 until the residual grows and times d each time it
        does. Acceleration (``nonlinear_history``, n > 0): the next iterate
        is the Anderson combination of the last n iterates (:class:`Anderson`,
        damped by the same omega). From the headline run's state at 3.0 s
        (Mix 1, 23,581 particles, dt = 7.1 ms, the force criterion) plain
        Picard took 15-20 iterates a step, Anderson over 3 iterates 9-12, and
        against a run to a 1e-5 change both were off by 0.6-0.7 % of the
        largest speed on average. But in the Bingham channel start-up from
        rest (verification/case_accuracy_cost.py, N = 15) it took 3,480
        iterates against 456, the limit of 30 at every step (measured before
        the stall rule above), and the flow
        never started (L2 error 100 % against 13 %): from rest, where
        mu = eta + m tau0 everywhere and the shear rate can grow only by
        about tau / tau0 per iterate, the combination of iterates held it
        near the rigid start. Since the stall rule it starts the flow (the
        same channel: 397 iterates against plain Picard's 416, L2 error
        12.4 % against 12.8 %, 3.7 % off the reference solve's where Picard
        is 0.2 %), and in the creeping Mix 1 flow at 7.0 s it took 15
        iterates a step against 30 and came closer to a reference step
        (benchmarks/journal/2026-12-17-anderson-creeping-flow.md). It is off by default, so the verification
        references keep plain Picard; the mix scenes declare it
        (validation/scenes/mix1.toml). Inexact iterates
        (``nonlinear_forcing``, f > 0): iterate k's PCG stops at a relative
        residual of max(``tolerance``, f times the change of iterate k-1), the
        first at f; a change below ``nonlinear_tolerance`` after a looser solve is
        confirmed by one solve at ``tolerance`` before it is accepted (a loose
        solve stops early from its start u_k and looks converged), and a stalled
        step's best iterate, if loosely solved, is solved from once more at
        ``tolerance`` (the PCG's residual is the whole system's: what a loose
        solve leaves may sit at a few particles, and in a 1,000-particle slump it
        shot one ahead of the front). In the creeping flow of the
        paper-resolution Mix 1 run at 9.5 s, f = 0.05 took 43 % fewer viscous PCG
        iterations with as many iterates and as close to a tight step
        (benchmarks/journal/2026-12-18-inexact-picard.md, "Inexact Picard iterates"). A slump next to no-slip walls, or friction walls whose slip
        length is below a spacing, flips particles between yielded and
        unyielded from one iterate to the next: undamped, 7 of 12 logged steps of
        a 1,000-particle Mix 1 run (0.25 s) stopped at 30 iterates without
        converging (mean 19), damped by 0.5 none (mean 8; the same spread to
        0.01 mm, 1.6 times faster). A start-up from rest, whose residual falls
        monotonically, is not damped at all (case_bingham_startup's error
        unchanged). Close to yield the shear rate grows
        by about tau / tau0 per iterate, so a start from rest takes tens of
        iterates in its first steps and a few once flowing. Measured against
        the largest speed alone, a flow that had stopped (1e-7 m/s) ran to the
        iteration limit at every step (verification/case_hard_cases.py); the
        floor, 1e-6 m/s by default, stops it at changes of 1e-9 m/s, under a
        hundredth of the slowest creep the verification resolves
        (1.5e-7 m/s, verification/case_yield_holds.py). A Newton iteration
        with the tangent viscosity d tau / d gamma_dot (isotropic, the secant
        remainder explicit) diverged on the channel start-up, undamped and with
        the tangent floored at 0.2 or 0.5 of the secant: the pair operator's
        differences and the kernel gradient's shear rate do not linearise
        together.
        """
        if not self.implicit:
            if ctx.viscous_wall is not None:  # wall friction: the slip's exact decay, with the explicit update's mu
                ctx.viscous_wall.decay(vstar, self._explicit_mu, dt)
            return
        st, nb = ctx.state, ctx.nb
        row_of = np.full(len(st), -1, dtype=np.int64)
        row_of[ctx.fluid] = np.arange(int(ctx.fluid.sum()))
        load = vstar.copy()
        wall_slip = ctx.viscous_wall  # wall friction, coupled here with each iterate's mu (solver.effects.friction)
        none = (np.zeros(len(st)), np.zeros(len(st)), np.zeros((len(st), 3)), np.zeros((len(st), 3)))

        def drag(mu):
            return wall_slip.rates(mu) if wall_slip is not None else none

        if self.rheology.name == "newtonian" or not self.picard:
            mu, _ = self._viscosity(ctx, st.v)
            iterations = self._linear_solve(ctx, vstar, mu, vstar, dt, row_of, drag(mu), {}, self.tolerance)
            self.last_info["viscous_iterations"] = iterations
            return
        iterations, change, last, omega = 0, np.inf, np.inf, 1.0
        best, best_change, stalled = None, np.inf, 0  # the F(u_k) of smallest change, kept if the step does not converge
        reuse = {}  # the first iterate's AMG aggregation serves the step's others (same rows, same pattern)
        anderson = Anderson(self.history)
        corrector = self._corrector(ctx)
        if self.start_previous:  # u_0 = v_n: the first solve takes the viscosity of the step's start, and starts there
            vstar[ctx.fluid] = st.v[ctx.fluid]
        for k in range(self.nonlinear_max_iterations):
            mu, _ = self._viscosity(ctx, vstar, corrector)
            previous = vstar[ctx.fluid].copy()
            # inexact Picard: an iterate still far from the fixed point needs no tighter solve than its distance; one
            # that looked converged after a loose solve (we are still here) is confirmed by an exact one
            converged_looking = change <= self.nonlinear_tolerance
            tolerance = self.tolerance if converged_looking else max(self.tolerance, self.forcing * min(change, 1.0))
            iterations += self._linear_solve(ctx, load, mu, vstar, dt, row_of, drag(mu), reuse, tolerance)
            change = self._change(vstar[ctx.fluid], previous, self.nonlinear_floor)  # the fixed-point residual |F(u_k) - u_k|
            if change <= self.nonlinear_tolerance and tolerance == self.tolerance:
                break  # keeping F(u_k), the newer iterate
            if change < best_change:
                best, best_change, best_loose, stalled = vstar[ctx.fluid].copy(), change, tolerance > self.tolerance, 0
            else:
                stalled += 1
                if stalled == STALLED:
                    break
            if change > last:  # oscillating: damp the update from here on
                omega *= self.damping
            last = change
            if self.history:
                vstar[ctx.fluid] = anderson.next(previous, vstar[ctx.fluid], omega)
            elif omega < 1.0:
                vstar[ctx.fluid] = previous + omega * (vstar[ctx.fluid] - previous)
        if change > self.nonlinear_tolerance or tolerance > self.tolerance:  # not converged, or not confirmed: the best iterate
            vstar[ctx.fluid], change = best, best_change
            if best_loose:  # solved from, exactly: a loose solve's error may sit at a few particles (a global residual)
                mu, _ = self._viscosity(ctx, vstar, corrector)
                iterations += self._linear_solve(ctx, load, mu, vstar, dt, row_of, drag(mu), reuse, self.tolerance)
        self.last_info["viscous_iterations"] = iterations
        self.last_info["nonlinear_iterations"] = k + 1
        self.last_info["nonlinear_change"] = change

    def _linear_solve(self, ctx, load, mu, out, dt, row_of, drag, reuse, tolerance):
        """Solve rho V u - dt L(mu) u + rho V dt (k (I - n n) + k_n n n)(u - v_w) = rho V load for the fluid rows
        into ``out`` (from its values), to the relative residual ``tolerance``.

        ``drag`` = (k, k_n, n, v_w) per particle (a friction wall, solver.effects.friction): the drag along the wall and
        the ghost across it, which couple the three components where n is off an axis: the components are solved
        as one system where some wall row's n is off the axes, and apart where every one lies along an axis
        (:meth:`_solve_coupled`).
        ``reuse`` holds a preconditioner's setup from an earlier solve on the same rows (filled when empty).
        Returns the PCG iterations (the three components' sum).
        """
        st, nb = ctx.state, ctx.nb
        rows, indptr, indices, data, rhs, weight, normal_weight = assemble_implicit(
            nb.start, nb.nbr, nb.dx, ctx.fv, st.vol, st.kind, st.normal, st.depth, st.noslip, st.v, load, mu,
            self.kappa, self.rho, dt, MIN_HEIGHT * self.r0, row_of, *drag, ctx.detached)
        # residuals against the whole vector right-hand side: a component that
        # is round-off (no flow across a channel) cannot be solved relative to itself
        norm_ref = float(np.linalg.norm(rhs))
        b = np.ascontiguousarray(rhs.T)
        x0 = out[rows]
        a = (indptr, indices, data)
        ax = np.empty_like(x0)
        if weight.any() or normal_weight.any():
            wall = (weight, normal_weight, np.ascontiguousarray(drag[2][rows]))
            x, iterations = self._solve_coupled(a, wall, b, x0, tolerance * norm_ref, reuse)
            coupled_matmul(*a, *wall, x, ax)
        else:
            x0[:, ~b.any(axis=0)] = 0.0  # a component with no load is zero, at no iteration
            x, iterations = self._solve(a, b, x0, tolerance * norm_ref, reuse)
            matmul(*a, x, ax)
        residual = np.sqrt(((b - ax) ** 2).sum(axis=0)) / norm_ref
        for d in range(3):
            if not converged(iterations[d], residual[d], tolerance, self.max_iterations):
                raise SolverDiverged(f"implicit viscous PCG ({'xyz'[d]}) did not reach its tolerance {tolerance:g} "
                                     f"(limit {self.max_iterations} iterations): relative residual {residual[d]:.2e} after {iterations[d]}")
        out[rows] = x
        return int(iterations.sum())

    def _solve_coupled(self, a, wall, b, x0, atol, reuse):
        """The three components with the rows' friction-wall blocks ``wall`` = (w_t, w_n, n). Jacobi: where every
        wall normal lies along an axis, the components apart, in lockstep, each with its wall diagonal
        (solver.linalg.sparse.shifted_block_pcg; :func:`axis_wall_shift`), else as one system
        (solver.linalg.sparse.coupled_pcg); AMG: CG preconditioned by an AMG V-cycle per component on the matrix with
        the blocks' mean diagonal (2 w_t + w_n) / 3. Returns (x, iterations per component)."""
        if self._solve == self._solve_jacobi:
            shift = axis_wall_shift(*wall)
            if shift is not None:
                return shifted_block_pcg(*a, shift, b, x0, atol, self.max_iterations)
            return coupled_pcg(*a, *wall, b, x0, atol, self.max_iterations)
        weight, normal_weight, normal = wall
        import scipy.sparse as sp
        import scipy.sparse.linalg as spla

        indptr, indices, data = a
        n = len(indptr) - 1
        matrix = csr_matrix((data, indices, indptr), shape=(n, n)) + sp.diags((2.0 * weight + normal_weight) / 3.0)
        if "amg" not in reuse:
            reuse["amg"] = amg_hierarchy(matrix.tocsr())
        else:
            regalerkin(reuse["amg"], matrix.tocsr())
        hierarchy = reuse["amg"]

        def operator(x):
            out = np.empty((n, 3))
            coupled_matmul(*a, *wall, np.ascontiguousarray(x.reshape(n, 3)), out)
            return out.ravel()

        def precondition(r):
            r = r.reshape(n, 3)
            return np.column_stack([v_cycle(hierarchy, np.ascontiguousarray(r[:, c])) for c in range(3)]).ravel()

        big = spla.LinearOperator((3 * n, 3 * n), operator, dtype=float)
        m = spla.LinearOperator((3 * n, 3 * n), precondition, dtype=float)
        count = [0]
        x, info = spla.cg(big, b.ravel(), x0=x0.ravel().copy(), rtol=0.0, atol=atol, maxiter=self.max_iterations, M=m,
                          callback=lambda _: count.__setitem__(0, count[0] + 1))
        it = self.max_iterations if info > 0 else count[0]
        return x.reshape(n, 3), np.full(3, it, dtype=np.int64)

    def _solve_jacobi(self, a, b, x0, atol, reuse):
        """The three components by Jacobi-PCG in lockstep (solver.linalg.sparse.block_pcg): (x, iterations per component)."""
        return block_pcg(*a, b, x0, atol, self.max_iterations)

    def _solve_amg(self, a, b, x0, atol, reuse):
        """The three components by CG preconditioned with one smoothed-aggregation AMG V-cycle (pyamg, scipy's cg), one after the other.

        The aggregation is built once per step, on its first Picard iterate, and
        serves the three components and the step's other iterates, each with the
        Galerkin operators of its own matrix (:func:`regalerkin`). Not in
        lockstep: a V-cycle on three columns at once in Numba (its Gauss-Seidel
        sweeps serial) took twice pyamg's time per column, and the step 1.3 times
        as long (benchmarks/journal/2026-12-15-blas-lockstep-amg-stays.md). Returns (x, iterations per component).
        """
        import scipy.sparse.linalg as spla

        indptr, indices, data = a
        n = len(indptr) - 1
        matrix = csr_matrix((data, indices, indptr), shape=(n, n))
        if "amg" not in reuse:
            reuse["amg"] = amg_hierarchy(matrix)
        else:
            regalerkin(reuse["amg"], matrix)
        hierarchy = reuse["amg"]
        m = spla.LinearOperator(matrix.shape, lambda r: v_cycle(hierarchy, r), dtype=matrix.dtype)
        x, iterations = x0.copy(), np.zeros(3, dtype=np.int64)
        for d in range(3):
            if not b[:, d].any():
                continue  # zero from _linear_solve, at no iteration
            count = [0]
            x[:, d], info = spla.cg(matrix, b[:, d], x0=x0[:, d].copy(), rtol=0.0, atol=atol, maxiter=self.max_iterations, M=m,
                                    callback=lambda _: count.__setitem__(0, count[0] + 1))
            # info > 0: the iteration limit, reported as such to sparse.converged
            iterations[d] = self.max_iterations if info > 0 else count[0]
        return x, iterations

    def dt_limit(self, ctx):
        # Eq. (13), second criterion: only the explicit update needs it
        if self.implicit or self.mu_max == 0.0:
            return np.inf
        return self.alpha * self.r0 * self.r0 * self.rho / self.mu_max
