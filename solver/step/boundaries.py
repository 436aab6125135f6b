"""The kinematic condition of every wall: fluid does not move into it, whatever its slip.

A wall's velocity condition (scene key wall.condition) says what the wall does
to the tangential velocity: no-slip holds it at the wall's, free-slip leaves it,
friction drags it (solver.effects.friction). None of them alone keeps the normal
velocity out of the wall. The pressure's wall contact (solver.step.projection) only
pushes once the fluid is inside the dummy layers' support, and the viscous
solve treats free-slip walls as free in every component (no-slip and friction
walls hold the normal velocity by their ghosts only as far as the lattice's
extrapolation does). Without a kinematic condition the concrete went through
the plate:
- friction (without this condition): in the 5,000-particle Mix 1
  slump a ring of the bottom layer of the unyielded plug (mu = eta + m tau0 =
  2e7 Pa s) sank through the plate's dummy layers at 1-5 cm/s from 0.55 s,
  12 mm deep by 1 s (validation/test_coarse_slump.py);
- free-slip (the sensitivity study at the paper's resolution): at
  0.3 s 652 particles were below the plate's surface, 62 of them deeper than
  3 mm, the fastest at 7.8 m/s, which set the CFL step to 0.14 ms;
- no-slip: the ghost holds the normal velocity in the viscous solve, but the
  projection acts after it; at 3 s of the same study 117 particles were below
  the surface, 23 deeper than 1 mm.

The condition. After the velocity corrections of the step, a fluid particle a
less than r0 / 2 (the first lattice layer's height) above a wall's surface
loses the part of its velocity that moves into the wall,

    v_a -= n_a min(n_a . (v_a - v_w,a), 0),

with the wall's normal n_a and velocity v_w,a the means over a's wall
neighbours w weighted by the kernel's share of the wall surface,
V_w F_aw max((x_a - x_w) . n_w, 0) (the weight of solver.effects.friction's delta_a),
and a's height above the surface the least (x_a - x_w) . n_w - d_w over them
(d_w the dummy particle's depth below the surface). Wall pairs out of contact
(the projection's unilateral release, Context.detached) do not count: that
fluid has left the wall. A particle moving away from the wall, or along it,
is untouched.
"""
import numpy as np
from numba import njit, prange

from solver.core.particles import FLUID

FIRST_LAYER = 0.5  # in r0: a particle closer than this to a wall's surface is held out of it


@njit(cache=True, parallel=True)
def wall_frame(start, nbr, dx, fv, vol, kind, wall, normal, depth, v, detached):
    """Per particle: the mean wall normal and wall velocity (m/s) over its wall neighbours in contact, weighted by
    V_w F_aw max(x_aw . n_w, 0), and its height above the nearest wall surface (m; inf with no wall neighbour)."""
    n = start.shape[0] - 1
    nrm = np.zeros((n, 3))
    vw = np.zeros((n, 3))
    height = np.full(n, np.inf)
    for a in prange(n):
        if kind[a] != FLUID:
            continue
        weight = 0.0
        for k in range(start[a], start[a + 1]):
            b = nbr[k]
            if kind[b] == FLUID or wall[b] < 0 or detached[k]:
                continue
            proj = max(dx[k, 0] * normal[b, 0] + dx[k, 1] * normal[b, 1] + dx[k, 2] * normal[b, 2], 0.0)
            g = vol[b] * fv[k] * proj
            height[a] = min(height[a], proj - depth[b])
            weight += g
            for d in range(3):
                nrm[a, d] += g * normal[b, d]
                vw[a, d] += g * v[b, d]
        norm = np.sqrt(nrm[a, 0] ** 2 + nrm[a, 1] ** 2 + nrm[a, 2] ** 2)
        for d in range(3):
            nrm[a, d] = nrm[a, d] / norm if norm > 0.0 else 0.0
            vw[a, d] = vw[a, d] / weight if weight > 0.0 else 0.0
    return nrm, vw, height


def impermeable(ctx, v):
    """Remove, in place, the velocity into the wall of the fluid within r0 / 2 of a wall's surface; returns how many
    particles it held (``v``: this step's corrected velocities, m/s)."""
    st, nb = ctx.state, ctx.nb
    normal, vw, height = wall_frame(nb.start, nb.nbr, nb.dx, ctx.fv, st.vol, st.kind, st.wall, st.normal, st.depth, st.v,
                                    ctx.detached)
    rn = np.einsum("ij,ij->i", v - vw, normal)
    into = (height < FIRST_LAYER * ctx.dx) & (rn < 0.0)
    v[into] -= rn[into, None] * normal[into]
    return int(into.sum())
