"""# Bingham start-up between two plates

**What it checks.** The route to the plug flow of `case_bingham_channel.py`,
not only its end: the Papanastasiou-Bingham model (paper Eqs. (2) and (5))
through the implicit viscous solve, with the effective viscosity lagged (taken
from the velocity at the start of each step, `solver/effects/viscosity.py`), the body
force and the no-slip dummy-particle walls, from rest.

**Problem.** Between fixed plates z = 0 and z = L, periodic in x and y, a
fluid at rest is driven from t = 0 by a body force f per unit mass along x:

    rho du/dt = d/dz( mu(|du/dz|) du/dz ) + rho f,   u(0, t) = u(L, t) = 0,   u(z, 0) = 0,
    mu(g) = eta + tau0 (1 - exp(-m g)) / g        (limit eta + m tau0 at g = 0).

With a yield stress the transient has no closed form; its steady limit is the
ideal Bingham profile of `case_bingham_channel.py` (`exact`, imported from
there: plug half-width y0 = tau0 / (rho f), plug speed u_plug).

**Reference.** The same regularised 1D problem solved with py-pde: a
`PDEBase` subclass, not py-pde's expression class (`PDE`), which applies the
boundary condition to inner operators of `sign()` and nested derivatives and
gets this flux wrong without a warning. Finite volumes on a `CartesianGrid` of
n cells: u at the cell centres, the gradient g on the faces (on the walls
u = 0 half a cell from the first centre), the face flux
q = mu(|g|) g = eta g + tau0 sign(g) (-expm1(-m |g|)) (no division by g, exact
as g -> 0), du/dt = (q_{i+1/2} - q_{i-1/2}) / (rho dz) + f. The right-hand
side is compiled by numba (`make_evolution_rate`) and checked once against a
numpy twin (`check_rhs_consistency`). It is integrated with
`solver="scipy", method="BDF"` and the exact tridiagonal Jacobian (py-pde's
own implicit solver does not converge here): mu falls from eta + m tau0 =
2e5 Pa s to about 1 Pa s where the fluid yields, and at rtol 1e-5 BDF stalls on
that switch and comes out 2 % off, so rtol = 1e-8, atol = 1e-10 m/s.

**How the reference is verified**, each part within 1e-3 (a twentieth of the
2 % it is to judge): (a) at t = 3 s against the steady ideal profile on 100,
200 and 400 cells; second order is expected (at steady state the face fluxes
are exact and u is their midpoint quadrature) and the regularisation error
for m = 1e5 s is of order 1e-5 u_plug; u(6 s) - u(3 s) shows the state is
steady; (b) through the start-up, 200 against 400 cells at every sampled time;
(c) with tau0 = 0 against the Morris, Fox & Zhu series of
`case_poiseuille.py` (same L, nu and f), which checks the transient machinery
(initial condition, time integration, wall fluxes); (d) BDF at rtol 1e-8
against 1e-10 (100 cells). The SPH is compared with the 400-cell reference.

**Setup.** The SPH run is that of `case_bingham_channel.py` (`channel.build`,
the same arguments): L = 1 m, rho = 1 kg/m^3, eta = 1 Pa s, f = 8 m/s^2,
tau0 = 2 Pa (y0 = H/2, u_plug = 0.25 m/s), m = 1e5 s, N particles across the
gap, a periodic box of 8 r0 x 8 r0, the implicit viscous solve, the default
time step (here timestep.max = 10 ms sets it at every N), sampled exactly at
t = 0.05, 0.1, 0.2, 0.4 and 1 s (by 1 s the reference is within 1e-5 of steady).
Full level: N = 10, 15, 20, plus a diagnostic N = 20 run with
timestep.max = 1 ms (reported, not checked); quick level (the pytest test):
N = 10 against the 200-cell reference, the reference checked on 100 and 200
cells.

**Comparison.** Per fluid particle, u_x against the reference interpolated
linearly to the particle's z (with the wall values): the L2 relative error
sqrt(sum (u - u_ref)^2 / sum u_ref^2) and the largest |u - u_ref| over the
reference's largest speed at that time; the observed order at each time is
the least-squares slope of log error against log N.

**Tolerances** (issue 3, not relaxed): at N = 20 the L2 error within 2 % of
the reference at every sampled time (one check per time); the orders are
reported. Quick level: the N = 10 L2 errors at 0.05 s and 1 s, measured
0.527 and 0.348, plus a tenth (0.58 and 0.38), so that a regression of the
start-up or of the steady flow trips them. (With the viscosity lagged from
the start of the step, `viscosity.nonlinear = "lagged"`, the N = 10 error at
0.05 s is 0.9998: the fluid has not started.)

**What the runs show.** The reference passes all four checks by a wide
margin: 2.1e-5 against the steady profile at 400 cells (3.2e-4, 8.1e-5,
2.1e-5 on 100, 200, 400 cells: order 1.96), 200 against 400 cells within
3.9e-5 at every time, 1.0e-5 against the Newtonian series, BDF error
2.6e-8 u_max, u(6 s) - u(3 s) below 1e-9 u_plug.

The SPH FAILS at all five times at N = 20: L2 15.9 %, 11.1 %, 7.8 %, 7.2 % and
6.4 % at 0.05, 0.1, 0.2, 0.4 and 1 s (N = 10: 53 % to 35 %; N = 15: 25 % to
12 %), converging at order 1.7-2.5. From 0.2 s on the error is the spatial
error of the steady case (6.4 % at N = 20 in `case_bingham_channel.py`, where
the kernel support spans the sheared layer and the plug edge); the early
times add a start-up error that shrinks with the step: with timestep.max =
1 ms the N = 20 errors are 13 %, 9.1 %, 6.8 %, 6.9 % and 6.5 %. The 2 % is
out of reach at N = 20 at every time; the steady case reaches 2.1 % at N = 40.

**What this case found.** With the viscosity lagged from the start of the
step (the solver's first implicit scheme, kept as `viscosity.nonlinear =
"lagged"`), the SPH failed at 99.96 %, 99.7 %, 86 %, 22 % and 6.7 %: at 0.05 s
its largest speed was 4.6e-5 m/s against the reference's 0.12 m/s. A fluid at
rest has mu = eta + m tau0 = 2e5 Pa s everywhere and the implicit solve with
that viscosity holds it rigid; on every later step mu is about tau0 /
gamma_dot of the step before, and the shear rate can grow by a bounded factor
per step (at most rho f y / tau0 = 2 at the wall; measured 1.3 at N = 10 and
1.5 at N = 20), so leaving the unyielded branch took some tens of steps of
whatever length. The Picard iteration within the step (solver/effects/viscosity.py)
removed that delay.
"""
import numpy as np
import pde
import scipy.sparse as sp
from numba import njit

from verification import channel
from verification.case_bingham_channel import ETA, F, L, RHO, TAU0, exact
from verification.case_poiseuille import exact as newtonian_exact
from cases.framework import Result

M = 1e5  # Papanastasiou exponent (s), the paper's
TIMES = [0.05, 0.1, 0.2, 0.4, 1.0]  # sampled times (s); the steady state is reached near 1 s
T_STEADY = [3.0, 6.0]  # the reference is run on to these to compare with the steady profile
LEVEL_N = {"quick": [10], "full": [10, 15, 20]}  # SPH particles across the gap
REF_N = {"quick": [100, 200], "full": [100, 200, 400]}  # reference cells across the gap
RTOL = 1e-8  # BDF tolerance; at 1e-5 BDF stalls on the yield switch and is 2 % off
REF_TOL = 1e-3  # reference accuracy required: a twentieth of the 2 % it judges
DT_DIAG = 1e-3  # s, the diagnostic run's timestep.max
U_PLUG = float(exact(np.array([L / 2]))[0])  # steady plug speed, 0.25 m/s


@njit(cache=True)
def _rate(u, dz, rho, f, eta, tau0, m):
    """du/dt (m/s^2) in every cell: divergence of the face fluxes of the regularised stress."""
    n = u.shape[0]
    out = np.empty(n)
    q_lo = 0.0
    for i in range(n + 1):
        lo = u[i - 1] if i > 0 else 0.0  # the walls: u = 0 on the face, half a cell away
        hi = u[i] if i < n else 0.0
        g = (hi - lo) / (dz if 0 < i < n else 0.5 * dz)
        # mu(|g|) g written without the 1/g: -expm1 keeps it exact as g -> 0
        q = eta * g + tau0 * -np.expm1(-m * abs(g)) * np.sign(g)
        if i > 0:
            out[i - 1] = (q - q_lo) / (rho * dz) + f
        q_lo = q
    return out


class Startup(pde.PDEBase):
    """rho du/dt = d/dz(mu(|du/dz|) du/dz) + rho f, u = 0 at z = 0 and L (Papanastasiou mu)."""

    def __init__(self, tau0=TAU0, m=M):
        super().__init__()
        self.tau0, self.m = tau0, m

    def _faces(self, u, dz):
        """Face widths (m) and face gradients du/dz (1/s), walls included."""
        w = np.full(len(u) + 1, dz)
        w[[0, -1]] = dz / 2
        return w, np.diff(np.concatenate(([0.0], u, [0.0]))) / w

    def evolution_rate(self, state, t=0):
        # numpy twin of _rate, only to cross-check the compiled one
        dz = state.grid.discretization[0]
        _, g = self._faces(state.data, dz)
        q = ETA * g + self.tau0 * -np.expm1(-self.m * np.abs(g)) * np.sign(g)
        return pde.ScalarField(state.grid, np.diff(q) / (RHO * dz) + F)

    def make_evolution_rate(self, state, backend):
        dz, tau0, m = state.grid.discretization[0], self.tau0, self.m

        def rate(u, t):
            return _rate(u, dz, RHO, F, ETA, tau0, m)

        return rate

    def jacobian(self, dz):
        """Exact tridiagonal Jacobian for BDF (three times faster than finite differences at 400 cells)."""
        def jac(t, u):
            w, g = self._faces(u, dz)
            k = (ETA + self.tau0 * self.m * np.exp(-self.m * np.abs(g))) / (w * RHO * dz)
            n = len(u)
            return sp.diags([k[1:n], -(k[:-1] + k[1:]), k[1:n]], [-1, 0, 1], format="csc")
        return jac


def reference(n, times, tau0=TAU0, rtol=RTOL):
    """Cell centres z (m) and u (m/s, one row per time) of the 1D problem on n cells."""
    grid = pde.CartesianGrid([[0.0, L]], [n])
    eq, state, store = Startup(tau0), pde.ScalarField(grid, 0.0), pde.MemoryStorage()
    if n == REF_N["quick"][0] and tau0 == TAU0 and rtol == RTOL:  # once: compiled rhs = numpy rhs
        probe = pde.ScalarField.random_uniform(grid, 0.0, 0.3)
        eq.check_rhs_consistency(eq.make_pde_rhs(probe, backend="numba"), probe)
    eq.solve(state, t_range=times[-1], tracker=[store.tracker(list(times))], backend="numba",
             solver="scipy", method="BDF", rtol=rtol, atol=rtol * 1e-2, jac=eq.jacobian(grid.discretization[0]))
    assert np.allclose(store.times, times), store.times
    return grid.axes_coords[0], np.array(store.data)


def at(z, zc, u):
    """u of the cell centres zc interpolated to z, with the wall values u(0) = u(L) = 0."""
    return np.interp(z, np.r_[0.0, zc, L], np.r_[0.0, u, 0.0])


def rel(u, ue):
    return float(np.sqrt(np.sum((u - ue) ** 2) / np.sum(ue**2)))


def simulate(n, zf, uf, dt_max=None):
    """The SPH run of case_bingham_channel (same build), sampled at TIMES and compared with the reference."""
    sim = channel.build(n, ETA / RHO, accel=(F, 0.0, 0.0), length=L,
                        material={"yield_stress": TAU0, "papanastasiou_m": M},
                        viscosity={"model": "bingham", "solver": "implicit"})
    if dt_max:  # diagnostic only: a smaller timestep.max than the default 10 ms (channel.build sets none)
        sim.dt_max = dt_max
    samples, wall = channel.sample(sim, TIMES)
    for k, s in enumerate(samples):
        s["l2"], s["max"] = channel.errors(s["u"], at(s["z"], zf, uf[k]), uf[k].max())
    return samples, wall


def run(level):
    res = Result("bingham_startup", level)
    lines = []

    # --- the reference, verified first ---------------------------------------------
    ref_n = REF_N[level]
    refs = {n: reference(n, TIMES + T_STEADY) for n in ref_n}
    k3 = len(TIMES)  # row of t = 3 s
    steady = {n: (rel(u[k3], exact(z)), float(np.abs(u[k3] - exact(z)).max()) / U_PLUG) for n, (z, u) in refs.items()}
    p_ref = channel.order(ref_n, [steady[n][0] for n in ref_n])
    zf, uf = refs[ref_n[-1]]  # the finest reference: the one the SPH is compared with
    zc, uc = refs[ref_n[-2]]
    self_diff = [rel(at(zf, zc, uc[k]), uf[k]) for k in range(k3)]
    drift = float(np.abs(uf[k3 + 1] - uf[k3]).max()) / U_PLUG
    late = float(np.abs(uf[k3 - 1] - uf[k3]).max()) / U_PLUG
    zn, un = reference(ref_n[-1], TIMES, tau0=0.0)
    newton = [rel(un[k], newtonian_exact(zn, t)) for k, t in enumerate(TIMES)]
    _, u_t = reference(ref_n[0], TIMES, rtol=RTOL * 1e-2)
    time_err = max(float(np.abs(refs[ref_n[0]][1][k] - u_t[k]).max() / u_t[k].max()) for k in range(k3))

    lines += ["## The reference against the steady analytic profile (t = 3 s)", "",
              "| cells | L2 relative | max / u_plug |", "|---|---|---|"]
    lines += [f"| {n} | {steady[n][0]:.3g} | {steady[n][1]:.3g} |" for n in ref_n]
    lines += ["", f"Observed order {p_ref:.3g}. On the finest grid |u(6 s) - u(3 s)| is at most {drift:.2g} u_plug, "
              f"|u(1 s) - u(3 s)| at most {late:.2g} u_plug.", "",
              f"## The reference during the start-up ({ref_n[-1]} cells)", "",
              f"| t (s) | u_max (m/s) | L2 difference from {ref_n[-2]} cells | Newtonian (tau0 = 0) L2 error against the series |",
              "|---|---|---|---|"]
    lines += [f"| {t:g} | {uf[k].max():.4g} | {self_diff[k]:.3g} | {newton[k]:.3g} |" for k, t in enumerate(TIMES)]
    lines += ["", f"BDF at rtol {RTOL:g} against rtol {RTOL * 1e-2:g} ({ref_n[0]} cells): at most {time_err:.2g} u_max."]
    res.check(f"reference ({ref_n[-1]} cells) vs steady analytic, L2 relative", steady[ref_n[-1]][0], REF_TOL)
    res.check(f"reference, {ref_n[-2]} vs {ref_n[-1]} cells, L2 relative (worst over times)", max(self_diff), REF_TOL)
    res.check(f"reference with tau0 = 0 vs Newtonian series, L2 relative (worst over times)", max(newton), REF_TOL)
    res.check("reference, BDF time-integration error / u_max", time_err, REF_TOL)
    res.check("reference, observed order against the steady profile", p_ref)

    # --- SPH against the reference ------------------------------------------------
    ns = LEVEL_N[level]
    runs = {n: simulate(n, zf, uf) for n in ns}
    lines += ["", "## SPH against the reference", "",
              "| N | t (s) | steps | SPH u_max (m/s) | reference u_max (m/s) | L2 relative | max / reference u_max |",
              "|---|---|---|---|---|---|---|"]
    lines += [f"| {n} | {s['t']:g} | {s['steps']} | {s['u'].max():.4g} | {uf[k].max():.4g} | {s['l2']:.4g} | {s['max']:.4g} |"
              for n in ns for k, s in enumerate(runs[n][0])]
    worst = {n: max(s["l2"] for s in runs[n][0]) for n in ns}
    orders = [channel.order(ns, [runs[n][0][k]["l2"] for n in ns]) for k in range(len(TIMES))]
    if len(ns) > 1:
        lines += ["", "| t (s) | observed order of the L2 error | of the max error |", "|---|---|---|"]
        lines += [f"| {t:g} | {orders[k]:.3g} | {channel.order(ns, [runs[n][0][k]['max'] for n in ns]):.3g} |"
                  for k, t in enumerate(TIMES)]
    diag = None
    if level == "full":  # diagnostic: the same N = 20 run with a ten times smaller time step
        diag, diag_wall = simulate(20, zf, uf, dt_max=DT_DIAG)
        lines += ["", f"## Diagnostic: N = 20 with timestep.max = {DT_DIAG * 1e3:g} ms (not checked)", "",
                  "| t (s) | steps | SPH u_max (m/s) | L2 relative | max / reference u_max |", "|---|---|---|---|---|"]
        lines += [f"| {s['t']:g} | {s['steps']} | {s['u'].max():.4g} | {s['l2']:.4g} | {s['max']:.4g} |" for s in diag]
        lines += ["", f"(run wall time {diag_wall:.1f} s)"]
    lines += ["", "| N | run wall time (s) |", "|---|---|"] + [f"| {n} | {runs[n][1]:.1f} |" for n in ns]
    res.markdown("\n".join(lines))

    if level == "quick":
        # regression bounds: the measured N = 10 errors (0.527 at 0.05 s, 0.348 at 1 s) plus a tenth
        res.check("L2 relative error, N = 10, t = 0.05 s", runs[10][0][0]["l2"], 0.58)
        res.check("L2 relative error, N = 10, t = 1 s", runs[10][0][4]["l2"], 0.38)
        res.check("L2 relative error, N = 10 (worst over times)", worst[10])
    else:
        for k, t in enumerate(TIMES):
            res.check(f"L2 relative error, N = 20, t = {t:g} s", runs[20][0][k]["l2"], 0.02)
        for n in ns[:-1]:
            res.check(f"L2 relative error, N = {n} (worst over times)", worst[n])
        for k, t in enumerate(TIMES):
            res.check(f"observed order of the L2 error, N = 10-20, t = {t:g} s", orders[k])
    _figures(res, ns, runs, zf, uf, orders, diag)
    return res


def _figures(res, ns, runs, zf, uf, orders, diag):
    import matplotlib.pyplot as plt

    n = ns[-1]
    panels = [(f"N = {n}, default time step (10 ms)", runs[n][0])] + ([(f"N = 20, timestep.max = {DT_DIAG * 1e3:g} ms", diag)] if diag else [])
    fig, axes = plt.subplots(1, len(panels), figsize=(6 * len(panels), 4.5), sharey=True, squeeze=False)
    zz = np.linspace(0, L, 401)
    for ax, (title, samples) in zip(axes[0], panels):
        ax.plot(exact(zz), zz, "k--", lw=0.8, label="steady ideal Bingham")
        for k, s in enumerate(samples):
            ax.plot(at(zz, zf, uf[k]), zz, "-", color=f"C{k}", lw=1, label=f"reference, t = {TIMES[k]:g} s")
            zc, uc = channel.bin_profile(s["z"], s["u"], L, n)
            ax.plot(uc, zc, "o", color=f"C{k}", ms=4)
        ax.set_xlabel("u_x (m/s)")
        ax.set_title(f"SPH (dots, layer means), {title}", fontsize=9)
    axes[0, 0].set_ylabel("z (m)")
    axes[0, -1].legend(fontsize=7, loc="center left", bbox_to_anchor=(1.02, 0.5))
    res.figure("bingham_startup_profiles.png", fig)

    fig, ax = plt.subplots(figsize=(5, 4))
    for k, t in enumerate(TIMES):
        ax.loglog(ns, [runs[m][0][k]["l2"] for m in ns], "o-", color=f"C{k}", label=f"t = {t:g} s (order {orders[k]:.2f})")
    ax.axhline(0.02, color="r", lw=0.8, ls=":", label="2 % tolerance")
    ax.set_xlabel("N (particles across the gap)")
    ax.set_ylabel("L2 relative error against the reference")
    ax.legend(fontsize=7)
    res.figure("bingham_startup_convergence.png", fig)
