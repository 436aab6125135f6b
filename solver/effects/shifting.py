"""Particle shifting (Lind et al. 2012): a small Fickian position correction.

The corrected gradient of Eq. (19) is written in difference form, so particles
with equal pressures exert no force on each other however close they are: the
projection alone does not keep them apart, and a strongly compressed flow (a
surge hitting a wall) packs them into clusters at a fraction of the spacing.
Shifting moves each fluid particle down the gradient of the particle
concentration C_a = sum_b V_b W_ab (fluid and wall neighbours), after the
position update of Eq. (12):

    dr_a = -A h |v_a| dt grad C_a,     grad C_a = sum_b V_b grad_a W_ab,

with A = ``shifting.coefficient`` (Lind et al. use 2), capped at 0.1 r0 per step.
The displacement scales with the distance travelled in the step, so a fluid at
rest is not moved (a hydrostatic tank stays exact). At the free surface, where
grad C points out of the fluid for geometric reasons, only the component
tangent to the surface is kept: particles whose support holds free-surface
particles drop the part of dr along grad C of the fluid alone. Velocities are
not re-interpolated (the shift is a fraction of the step's displacement).

This is not part of the paper's method (it smooths velocities instead, Eq. (21),
its own effect); a scene declares it with ``effects = [..., "shifting"]``.
"""
import numpy as np
from numba import njit, prange

from solver.effects import Effect, register
from solver.core.keys import Key, Number

MAX_SHIFT = 0.1  # largest shift per step, in units of r0


@njit(cache=True, parallel=True)
def shift(start, nbr, dx, fv, vol, kind, v, near_surface, coef, cap, x):
    """x_a += dr_a for fluid particles; returns the largest |dr| (m)."""
    n = start.shape[0] - 1
    moved = np.zeros(n)
    dr = np.zeros((n, 3))
    for a in prange(n):
        if kind[a] != 0:
            continue
        g = np.zeros(3)
        gf = np.zeros(3)
        for k in range(start[a], start[a + 1]):
            b = nbr[k]
            for d in range(3):
                term = -vol[b] * fv[k] * dx[k, d]
                g[d] += term
                if kind[b] == 0:
                    gf[d] += term
        speed = np.sqrt(v[a, 0] ** 2 + v[a, 1] ** 2 + v[a, 2] ** 2)
        s = np.empty(3)
        for d in range(3):
            s[d] = -coef * speed * g[d]
        if near_surface[a]:
            norm = np.sqrt(gf[0] ** 2 + gf[1] ** 2 + gf[2] ** 2)
            if norm > 0.0:
                sn = (s[0] * gf[0] + s[1] * gf[1] + s[2] * gf[2]) / (norm * norm)
                for d in range(3):
                    s[d] -= sn * gf[d]
        length = np.sqrt(s[0] ** 2 + s[1] ** 2 + s[2] ** 2)
        if length > cap:
            for d in range(3):
                s[d] *= cap / length
            length = cap
        moved[a] = length
        for d in range(3):
            dr[a, d] = s[d]
    for a in prange(n):
        for d in range(3):
            x[a, d] += dr[a, d]
    return moved.max() if n else 0.0


@register
class Shifting(Effect):
    """x += -A h |v| dt grad C after the position update."""

    name = "shifting"
    keys = (Key("shifting", "coefficient", Number(0.0), 2.0, "-", "A of the shift -A h |v| dt grad C (Lind et al. 2012: 2)"),)

    def __init__(self, scene, context):
        super().__init__(scene, context)
        self.coefficient = scene["shifting"]["coefficient"]
        self.h = context.h
        self.cap = MAX_SHIFT * context.dx

    def correct_positions(self, ctx, dt):
        st = ctx.state
        shift(ctx.nb.start, ctx.nb.nbr, ctx.nb.dx, ctx.fv, st.vol, st.kind, st.v, ctx.near_surface,
              self.coefficient * self.h * dt, self.cap, st.x)
