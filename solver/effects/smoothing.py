"""Velocity smoothing, paper Eq. (21): the projected velocity averaged with the kernel.

The paper (section 9.2, last paragraph) smooths every velocity obtained from
the corrector, Eq. (11), before it moves the particles, Eq. (12), "to ensure
that the front of the SCC flow has a smooth profile":

    v_bar(x_a) = sum_b V_b v_b W_b(x_a).                               (21)

Form. With the corrected (Shepard) kernel the solver already has per pair,
W~_ab = W_ab / S_a (``ctx.wt``), the self term V_a W(0) / S_a included, and a
strength s = ``smoothing.strength`` (0 < s <= 1):

    v_bar_a = V_a W(0)/S_a v_a + sum_b V_b W~_ab v_b,
    v_a    <- (1 - s) v_a + s v_bar_a           (fluid rows; walls keep their velocity).

s = 1 is Eq. (21) as written (the velocity is replaced by its average); a
smaller s blends, so that the numerical diffusion below can be scaled down.
The corrected kernel is used because the plain one does not sum to one
(0.997 on a full lattice at h = 1.3 r0; 0.77 on a flat free surface, 0.59 on
an edge, 0.45 at a corner): the plain Eq. (21) would slow free-surface
particles by 23 % to 55 % of their speed every step, a uniform translation
included.

Walls. The sum runs over fluid and dummy neighbours, as S_a does, and a dummy
particle contributes the ghost velocity the viscous term gives it
(solver/effects/viscosity.py, same function): on a no-slip wall the linear
extrapolation through the wall velocity v_w at the wall surface,
v_ghost = v_a - beta (v_a - v_w), beta = 1 + d_w / max(d_a, r0/2); on a
free-slip (and friction) wall v_a itself. Three choices were weighed:

- the dummy's own velocity (its prescribed v_w): pulls fluid next to any
  wall, free-slip ones included, toward v_w by the wall's share of the kernel
  sum (0.23 for the first layer over a flat wall, 0.007 for the second), a
  no-slip drag applied once per step;
- fluid neighbours only, renormalised by the fluid kernel sum: keeps a
  uniform velocity next to every wall, but not a linear one: the first two
  fluid layers over a flat wall see a one-sided support whose mean offset is
  +0.31 r0 and +0.014 r0 (h = 1.3 r0), so a wall shear u = g z is raised by
  0.31 g r0 s in the first layer every step, a slip that the viscous term must
  remove again (verification/case_velocity_smoothing.py measures it);
- the ghosts (chosen): next to a no-slip wall the velocity the wall condition
  implies is what the smoothing sees, so a linear shear from the wall is kept
  exactly where the fluid and dummy lattices continue each other (the
  channel), and a uniform field is kept next to a free-slip wall. A uniform
  velocity that slips over a no-slip wall is pulled toward v_w: that is the
  no-slip condition, which the viscous term imposes there anyway.

Free surface. Nothing stands outside the fluid; the Shepard division makes
the missing neighbours drop out (the kernel sum is renormalised to one), so a
uniform velocity is kept at the surface to round-off. A linear field is not:
the one-sided support averages the surface particle with the slower or faster
interior, which is the smoothing of the front the paper wants.

Consistency. sum_b V_b W~_ab = 1 with the self term, so a uniform field is
kept everywhere (walls as above). In the interior of a symmetric lattice the
first moment sum_b V_b W~_ab (x_b - x_a) vanishes, so a linear field is kept
too; a quadratic one is not: the smoothing of u = z^2 adds s sigma^2, with
the lattice second moment sigma^2 = sum_b V_b W~_ab (z_b - z_a)^2 = 0.502 r0^2
at h = 1.3 r0 (0.297 h^2). For a smooth field the change per step is

    v_bar - v = s sigma^2 / 2 laplacian(v) + O(h^4),

so smoothing every step adds a diffusion of diffusivity D_s = s sigma^2 / (2 dt)
to the momentum equation. It depends on the time step as much as on h: with
dt set by the CFL or force criterion (dt ~ r0, or timestep.max) D_s falls as
r0 or r0^2, but with the explicit viscous step dt = alpha_2 r0^2 rho / mu it is
0.251 s / alpha_2 times the kinematic viscosity, 2.5 nu at alpha_2 = 0.1 and s = 1,
whatever the resolution: the smoothing then dominates the physical viscosity
and does not converge away (verification/case_velocity_smoothing.py).

Order. The implicit viscous solve (and the friction traction) also act on the
projected velocity; Eq. (21) smooths the velocity that moves the particles,
so ``smoothing`` must be declared after every effect that acts in
``correct_velocity``; a scene that lists one after it is refused.

Cost: one pass over the pairs (about 70 per particle), three components; not
built unless a scene declares ``effects = [..., "smoothing"]``.
"""
import numpy as np
from numba import njit, prange

from solver.sph import kernels
from solver.effects import Effect, register
from solver.core.keys import Key, Number
from solver.effects import require_last
from solver.sph.ghost import MIN_HEIGHT, ghost_beta


@njit(cache=True, parallel=True)
def smooth(start, nbr, dx, wt, vol, kind, normal, depth, noslip, shepard, w0, v, v_wall, strength, h_min, out):
    """out_a = (1 - s) v_a + s v_bar_a for fluid a (Eq. (21), corrected kernel, wall ghosts); walls copy v.

    ``v_wall`` holds the prescribed velocity of the dummy particles (its fluid
    rows are not read). Returns the largest |out_a - v_a| (m/s).
    """
    n = start.shape[0] - 1
    change = np.zeros(n)
    for a in prange(n):
        if kind[a] != 0:
            for d in range(3):
                out[a, d] = v[a, d]
            continue
        c = vol[a] * w0 / shepard[a]
        acc = np.empty(3)
        for d in range(3):
            acc[d] = c * v[a, d]
        for k in range(start[a], start[a + 1]):
            b = nbr[k]
            wk = vol[b] * wt[k]
            if kind[b] == 0:
                for d in range(3):
                    acc[d] += wk * v[b, d]
            elif noslip[b] > 0.0:
                beta = noslip[b] * ghost_beta(k, b, dx, normal, depth, h_min)
                for d in range(3):
                    acc[d] += wk * (v[a, d] - beta * (v[a, d] - v_wall[b, d]))
            else:
                for d in range(3):
                    acc[d] += wk * v[a, d]
        c2 = 0.0
        for d in range(3):
            new = (1.0 - strength) * v[a, d] + strength * acc[d]
            c2 += (new - v[a, d]) ** 2
            out[a, d] = new
        change[a] = np.sqrt(c2)
    return change.max() if n else 0.0


@register
class Smoothing(Effect):
    """v <- (1 - s) v + s sum_b V_b v_b W~_ab on the projected velocity (paper Eq. (21))."""

    name = "smoothing"
    keys = (
        Key("smoothing", "strength", Number(0.0, 1.0, lo_open=True), 1.0, "-",
            "s of v <- (1 - s) v + s v_bar, v_bar the corrected-kernel average of Eq. (21) (1: the paper's full replacement); "
            "declare after viscosity and friction"),
    )

    def __init__(self, scene, context):
        super().__init__(scene, context)
        require_last(list(scene["effects"]), "smoothing", "correct_velocity",
                     "acts on the projected velocity (Eq. (21) smooths the velocity that moves the particles)")
        self.strength = scene["smoothing"]["strength"]
        self.h_min = MIN_HEIGHT * context.dx
        self.w0 = kernels.w(0.0, context.h)
        self.out = np.empty((0, 3))

    def correct_velocity(self, ctx, v, dt):
        st, nb = ctx.state, ctx.nb
        if self.out.shape != v.shape:
            self.out = np.empty_like(v)
        change = smooth(nb.start, nb.nbr, nb.dx, ctx.wt, st.vol, st.kind, st.normal, st.depth, st.noslip, ctx.shepard,
                        self.w0, v, st.v, self.strength, self.h_min, self.out)
        v[ctx.fluid] = self.out[ctx.fluid]
        self.last_info["max_change_m_s"] = float(change)
