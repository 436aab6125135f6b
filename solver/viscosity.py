"""Newtonian viscosity, explicit: the viscous term of Eq. (6) with constant eta.

(1/rho) div(tau) with tau = 2 eta d and div v = 0 is (eta/rho) nabla^2 v, written
with the Laplacian of Morris, Fox & Zhu (1997), renormalised on the lattice like
the pressure Laplacian (solver.projection):

    (eta/rho) nabla^2 v_a ~ (2 kappa eta / rho) sum_b V_b F_ab (v_b - v_a).

Walls. A dummy particle w stands in for a ghost velocity. On a no-slip wall it
is the linear extrapolation through the wall velocity v_w at the wall surface
(Morris et al. 1997): v_a - v_ghost = beta (v_a - v_w), beta = 1 + d_w / d_a,
capped at 1.5, with d_w the depth of w below the surface and d_a the height of
a above it. On a free-slip wall the ghost carries v_a (no shear stress).

Stability of the explicit update is the second criterion of Eq. (13),
dt <= alpha_2 r0^2 rho / eta. The implicit solve of the Bingham model (next
issue) replaces this effect for large effective viscosities.
"""
import numpy as np
from numba import njit, prange

from .effects import Effect, register
from .scene import Key, one_of

BETA_MAX = 1.5  # Morris et al. (1997): cap of the ghost extrapolation factor


@njit(cache=True, parallel=True)
def laplacian_increment(start, nbr, dx, fv, vol, kind, normal, depth, noslip, v, coef, out):
    """out_a += coef * sum_b V_b F_ab (v_b - v_a) with wall ghosts, for fluid a."""
    n = start.shape[0] - 1
    for a in prange(n):
        if kind[a] != 0:
            continue
        acc = np.zeros(3)
        for k in range(start[a], start[a + 1]):
            b = nbr[k]
            wk = vol[b] * fv[k]
            if kind[b] == 0:
                for d in range(3):
                    acc[d] += wk * (v[b, d] - v[a, d])
            elif noslip[b] > 0.0:
                h_a = normal[b, 0] * dx[k, 0] + normal[b, 1] * dx[k, 1] + normal[b, 2] * dx[k, 2] - depth[b]
                beta = BETA_MAX
                if h_a > 0.0:
                    beta = min(BETA_MAX, 1.0 + depth[b] / h_a)
                for d in range(3):
                    acc[d] -= wk * noslip[b] * beta * (v[a, d] - v[b, d])
        for d in range(3):
            out[a, d] += coef * acc[d]


@register
class Viscosity(Effect):
    """v* += dt (eta/rho) nabla^2 v, explicit, with wall ghost velocities."""

    name = "viscosity"
    keys = (Key("viscosity", "model", one_of("newtonian"), "newtonian", "-", "constitutive model"),)

    def __init__(self, scene, context):
        super().__init__(scene, context)
        self.eta = scene["material"]["plastic_viscosity"]
        self.rho = scene["material"]["density"]
        self.alpha = scene["timestep"]["viscous"]
        self.kappa = context.kappa
        self.r0 = context.dx

    def accelerate(self, ctx, vstar, dt):
        st = ctx.state
        coef = dt * 2.0 * self.kappa * self.eta / self.rho
        laplacian_increment(ctx.nb.start, ctx.nb.nbr, ctx.nb.dx, ctx.fv, st.vol, st.kind, st.normal, st.depth, st.noslip, st.v, coef, vstar)

    def dt_limit(self, ctx):
        # Eq. (13), second criterion
        if self.eta == 0.0:
            return np.inf
        return self.alpha * self.r0 * self.r0 * self.rho / self.eta
