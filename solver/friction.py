"""Wall friction: a traction proportional to the slip velocity (paper section 6, Fig. 3d).

The paper resists the sliding of the concrete along the cone and the base plate
by "a dynamic coefficient of friction between the SCC mix and steel equal to
0.55 N s/m", a force per particle per unit slip velocity. A force per particle
changes with resolution (a finer wall has more particles touching it). The law
here is the physical one, a traction per unit wall area,

    t = -c (v - v_w)_t,        c = wall.friction_coefficient (Pa s/m),

(v - v_w)_t the tangential slip against the wall's velocity v_w: a Navier slip
condition with slip length mu / c. The paper's per-particle coefficient maps to
c = c_f / r0^2 at its own resolution, r0 = (5.498e-3 m^3 / 23,581)^(1/3) =
6.154 mm: c = 0.55 / 3.787e-5 = 1.45e4 Pa s/m.

Discretisation. The traction acts on the fluid particles whose support reaches
a friction wall, as the force -c A_a (v_a - v_w)_t with the wall area A_a =
V_a delta_a attributed to a, and

    delta_a = 2 sum_w V_w F_aw (x_a - x_w) . n_w      (1/m, dummy particles w of friction walls),

a one-sided surface delta: the sum is the gradient of the kernel integrated over
the wall half-space, that is the kernel integrated over the wall plane at the
particle's distance d, whose integral over d > 0 is one half; twice it
integrates to one over the fluid side, and sum_a V_a delta_a is the wetted wall
area wherever the fluid fills the wall's support (0.9935 of it under a lattice
layer on a plate, solver/tests/test_friction.py). n and v_w are the delta-weighted means over the particle's wall
neighbours.

Time integration. The drag rate k_a = c delta_a / rho is about 1e3 /s at the
paper's resolution, above 1 / dt: it is implicit. With an implicit viscous
solve (solver.viscosity) the drag enters its matrix, rho V_a k_a dt on the
diagonal, pulling towards the target velocity v_w + n n.(v** - v_w): the wall's
velocity tangentially, the projected velocity's own normal component (a wall
moving away from the fluid, the lifted cone, does not pull it along). Coupled
there, a sliding plug loses c A u dt of momentum per step, as it must; applied
after a viscous solve instead, the drag would act on the wall layer alone and
saturate (1 - exp(-k dt) < k dt), and a plug slid 14 % too far in one e-fold
(solver/tests/test_friction.py). Without an implicit solve the slip decays
exactly over the step, (v - target) exp(-k dt), in ``correct_velocity``.
"""
import numpy as np
from numba import njit, prange

from .effects import Effect, register


@njit(cache=True, parallel=True)
def wall_drag(start, nbr, dx, fv, vol, kind, wall, normal, v, coefficient, rho):
    """Per fluid particle: drag rate k_a = sum_w c_w w_aw / rho (1/s), the wall normal and velocity (delta-weighted), delta_a (1/m)."""
    n = start.shape[0] - 1
    k_out = np.zeros(n)
    delta = np.zeros(n)
    nrm = np.zeros((n, 3))
    vw = np.zeros((n, 3))
    for a in prange(n):
        if kind[a] != 0:
            continue
        for k in range(start[a], start[a + 1]):
            b = nbr[k]
            if kind[b] == 0 or wall[b] < 0 or coefficient[wall[b]] == 0.0:
                continue
            proj = dx[k, 0] * normal[b, 0] + dx[k, 1] * normal[b, 1] + dx[k, 2] * normal[b, 2]
            wgt = 2.0 * vol[b] * fv[k] * max(proj, 0.0)
            delta[a] += wgt
            k_out[a] += coefficient[wall[b]] * wgt / rho
            for d in range(3):
                nrm[a, d] += wgt * normal[b, d]
                vw[a, d] += wgt * v[b, d]
        if delta[a] > 0.0:
            norm = np.sqrt(nrm[a, 0] ** 2 + nrm[a, 1] ** 2 + nrm[a, 2] ** 2)
            for d in range(3):
                vw[a, d] /= delta[a]
                nrm[a, d] = nrm[a, d] / norm if norm > 0.0 else 0.0
    return k_out, nrm, vw, delta


def drag_target(normal, wall_velocity, v):
    """The velocity the drag pulls towards: the wall's tangentially, v's own normal component (m/s)."""
    rn = np.einsum("ij,ij->i", v - wall_velocity, normal)
    return wall_velocity + rn[:, None] * normal


@register
class Friction(Effect):
    """Slip traction -c (v - v_w)_t on the walls whose condition is "friction"."""

    name = "friction"
    keys = ()  # the coefficient is per wall: wall.friction_coefficient

    def __init__(self, scene, context):
        super().__init__(scene, context)
        self.rho = scene["material"]["density"]
        self.coefficient = np.array([w["friction_coefficient"] if w["condition"] == "friction" else 0.0 for w in scene["wall"]])
        self.active = bool((self.coefficient > 0.0).any())

    def accelerate(self, ctx, vstar, dt):
        """Measure the drag of this step and offer it to an implicit viscous solve (ctx.drag)."""
        if not self.active:
            return
        st, nb = ctx.state, ctx.nb
        k, normal, vw, delta = wall_drag(nb.start, nb.nbr, nb.dx, ctx.fv, st.vol, st.kind, st.wall, st.normal, st.v, self.coefficient, self.rho)
        ctx.drag = (k, normal, vw)
        ctx.drag_applied = False
        # the wetted friction area (m^2): sum_a V_a delta_a
        self.last_info["friction_area_m2"] = float((st.vol * delta).sum())

    def correct_velocity(self, ctx, v, dt):
        """Without an implicit viscous solve that took it: the exact decay of the slip over the step."""
        if not self.active:
            return
        if not ctx.drag_applied:
            k, normal, vw = ctx.drag
            target = drag_target(normal, vw, v)
            v -= (1.0 - np.exp(-k * dt))[:, None] * (v - target)
        ctx.drag, ctx.drag_applied = None, False
