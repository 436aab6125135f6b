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

Discretisation. The wall is a slip layer in series with the fluid's own
shear next to it. Per pair of a fluid particle a and a dummy particle w of a
friction wall, two conductances (force per unit slip velocity, N s/m):

    g_t = c V_a V_w 2 kappa F_aw (x_a - x_w) . n_w        the traction,
    g_v = 2 kappa V_a V_w mu_a F_aw beta_aw               the no-slip ghost of solver.effects.viscosity,

(beta = 1 + d_w / h_a, the linear extrapolation through the wall surface) act
in series, g = g_t g_v / (g_t + g_v), and the wall pulls a with
sum_w g_aw (v_w - v_a)_t. Summed over w, g_t alone is the traction c A_a u
on the wall area A_a = V_a delta_a attributed to a, with the one-sided surface delta

    delta_a = 2 kappa sum_w V_w F_aw (x_a - x_w) . n_w    (1/m),

the kernel integrated over the wall plane at the particle's distance d, whose
integral over d > 0 is one half: twice it integrates to one over the fluid
side, and sum_a V_a delta_a is the wetted wall area wherever the fluid fills
the wall's support. On the lattice the sum falls short by the moment that the
Laplacian's kappa renormalises (kappa - 1 = 6.6e-3), so kappa restores it
(solver/tests/test_friction.py). The ratio g_t / g_v is h_a / b for h_a above
the floor of beta, b = mu_a / c the slip length, so the pair is the Robin
ghost of the Navier condition, u_ghost = u_a (b - d_w) / (b + h_a):
- b far above a spacing (a stiff or unyielded material): g = g_t, the
  traction over the wetted area, and a sliding plug decelerates at c;
- b below a spacing (a yielded, runny material or a large c): g = g_v, the
  no-slip wall. A friction wall never pulls harder than a no-slip one, as a
  slip law cannot (no-slip is its limit c -> infinity). The traction alone,
  spread over the kernel support (about 2h deep), did: it dragged that whole
  layer with the wall where the fluid would have sheared, a Couette flow
  against a friction plate of b = L/1000 kept a dead layer 1.2 spacings deep
  (L2 error 14 % at N = 10 against 0.08 % no-slip), and the lifted cone
  carried a kernel-deep sleeve of concrete (verification/case_wall_friction.py).
n and v_w are the g-weighted means over the particle's wall neighbours. The
law needs the viscosity effect (mu_a): a scene with friction walls declares it.
A pair out of contact (``Context.detached``, released by the pressure's
unilateral contact: the fluid leaves the wall, air between) carries no
traction: a lifted cone does not drag the concrete that has left its wall.

Impermeability. Across the wall the pair is the no-slip ghost g_v alone:
the concrete does not pass through the wall, u . n = v_w . n at its surface,
and the wall resists the slip along it only through the traction. So the
wall's pull is the block

    rho V_a dt (k_a (I - n n) + k_n,a n n) (v_a - v_w),
    k_a = sum_w g_aw / (rho V_a),   k_n,a = sum_w g_v,aw / (rho V_a),

tangential drag plus impermeability, rank two plus rank one: the friction
law -c (v - v_w)_t acts along the wall only, as it is written. A drag of
rate k_a in every component, its normal part pulled towards the projected
velocity's normal component (the simpler discretisation), pinned the plate
layer's vertical velocity at the projection's leftover (6 cm/s downwards
in a settled sheet, removed afterwards by the kinematic condition) and made
a held sheet's rim creep by the time step's error: 17, 44 and 165 um per
0.1 s at 3.5, 7.1 and 14.1 ms. With this block it is 0.2-0.4 um at each of
them where the Picard iteration resolves the held sheet's velocities against
the slump's stop speed (viscosity.nonlinear_velocity_floor = 1e-3 m/s), and
0.7, 21 and 11 um where it measures them against the default floor of
1e-6 m/s and stalls (benchmarks/journal/2026-12-25-creeping-sheet.md, "The creeping sheet"). The kinematic condition every
wall has (solver.step.boundaries) still follows this effect's correction.

Time integration. k_a is about 1e3 /s at the paper's resolution, above 1 /
dt, and k_n,a far above it: both are implicit. With an implicit viscous
solve (solver.effects.viscosity) the block enters its system, which couples the
three velocity components wherever n is not along an axis (the cone): they
are solved as one (solver.linalg.sparse.coupled_pcg). It is re-evaluated with each
Picard iterate's mu. Coupled there, a sliding plug loses c A u dt of
momentum per step, as it must; applied after a viscous solve instead, the
drag would act on the wall layer alone and saturate (1 - exp(-k dt) < k
dt), and a plug slid 14 % too far in one e-fold
(solver/tests/test_friction.py). Without an implicit solve the tangential
slip decays exactly over the step, (I - n n)(v - v_w) exp(-k dt)
(:meth:`WallSlip.decay`, which the explicit viscous update applies after the
projection with its own mu: its viscous term treats the wall as free-slip
and the kinematic condition keeps the concrete out).

Coupling. This effect computes nothing in the step itself: it is the wall
condition of the viscous operator (``Effect.viscous_wall``), which the step
hands to the viscous effect each step (``ctx.viscous_wall``), so the two
need no order in ``effects``.
"""
import numpy as np
from numba import njit, prange

from solver.effects import Effect, register
from solver.sph.ghost import MIN_HEIGHT, ghost_beta


@njit(cache=True, parallel=True)
def wall_pairs(start, nbr, dx, fv, vol, kind, wall, normal, depth, coefficient, kappa, h_min, detached):
    """The friction-wall pairs of one step's neighbour lists, in the particle order of ``start``: (offsets (n + 1),
    the dummy particle b of each pair, its traction conductance g_t (N s/m), its ghost conductance per unit viscosity
    g_v / mu_a (N s/m per Pa s), and delta_a (1/m) per particle).

    The geometry is the step's: only g_v changes with a Picard iterate's mu, so :func:`pair_rates` evaluates the
    drag over these pairs alone. ``h_min`` (m) floors a's height above the wall in beta; pairs ``detached`` (out of
    contact, solver.step.projection) are left out.
    """
    n = start.shape[0] - 1
    count = np.zeros(n + 1, dtype=np.int64)
    for a in prange(n):
        if kind[a] != 0:
            continue
        for k in range(start[a], start[a + 1]):
            b = nbr[k]
            if kind[b] != 0 and wall[b] >= 0 and coefficient[wall[b]] != 0.0 and not detached[k]:
                count[a + 1] += 1
    offsets = np.cumsum(count)
    m = offsets[n]
    partner = np.empty(m, dtype=np.int64)
    g_t = np.empty(m)
    g_v = np.empty(m)
    delta = np.zeros(n)
    for a in prange(n):
        if offsets[a + 1] == offsets[a]:
            continue
        j = offsets[a]
        for k in range(start[a], start[a + 1]):
            b = nbr[k]
            if kind[b] == 0 or wall[b] < 0 or coefficient[wall[b]] == 0.0 or detached[k]:
                continue
            proj = max(dx[k, 0] * normal[b, 0] + dx[k, 1] * normal[b, 1] + dx[k, 2] * normal[b, 2], 0.0)
            area = 2.0 * kappa * vol[b] * fv[k] * proj  # this pair's share of delta_a
            partner[j] = b
            g_t[j] = coefficient[wall[b]] * vol[a] * area
            g_v[j] = 2.0 * kappa * vol[a] * vol[b] * fv[k] * ghost_beta(k, b, dx, normal, depth, h_min)
            delta[a] += area
            j += 1
    return offsets, partner, g_t, g_v, delta


@njit(cache=True, parallel=True)
def pair_rates(offsets, partner, g_t, g_v, normal, v, mu, vol, rho):
    """Per fluid particle: drag rate k_a = sum_w g_aw / (rho V_a) along the wall and k_n,a = sum_w g_v,aw / (rho V_a)
    across it (1/s), and the wall normal and velocity (g-weighted), over the pairs of :func:`wall_pairs` with the
    effective viscosity ``mu`` (Pa s) per particle: g = g_t g_v / (g_t + g_v), the traction in series with the ghost."""
    n = offsets.shape[0] - 1
    k_out = np.zeros(n)
    kn_out = np.zeros(n)
    nrm = np.zeros((n, 3))
    vw = np.zeros((n, 3))
    for a in prange(n):
        g_sum = gv_sum = 0.0
        for j in range(offsets[a], offsets[a + 1]):
            b = partner[j]
            gv = g_v[j] * mu[a]
            g = g_t[j] * gv / (g_t[j] + gv) if g_t[j] + gv > 0.0 else 0.0
            g_sum += g
            gv_sum += gv
            for d in range(3):
                nrm[a, d] += g * normal[b, d]
                vw[a, d] += g * v[b, d]
        if g_sum > 0.0:
            k_out[a] = g_sum / (rho * vol[a])
            kn_out[a] = gv_sum / (rho * vol[a])
            norm = np.sqrt(nrm[a, 0] ** 2 + nrm[a, 1] ** 2 + nrm[a, 2] ** 2)
            for d in range(3):
                vw[a, d] /= g_sum
                nrm[a, d] = nrm[a, d] / norm if norm > 0.0 else 0.0
    return k_out, kn_out, nrm, vw


def tangential(normal, u):
    """The part of u (n, 3) along the wall, (I - n n) u per particle."""
    return u - np.einsum("ij,ij->i", u, normal)[:, None] * normal


class WallSlip:
    """The friction walls' drag over one step's neighbours, evaluated for a given viscosity. The pairs and their
    geometry are found once (:func:`wall_pairs`); each evaluation is a pass over them alone."""

    def __init__(self, effect, ctx):
        self.effect, self.ctx = effect, ctx
        self._pairs = None

    def rates(self, mu):
        """(k, k_n (1/s), n, v_w (m/s)) per particle for the viscosities ``mu`` (Pa s): the drag
        rho V (k (I - n n) + k_n n n)(v_w - v), n the wall's unit normal and v_w its velocity: the traction in series
        with the shear along the wall, the no-slip ghost across it (an impermeable wall)."""
        st, nb, e = self.ctx.state, self.ctx.nb, self.effect
        if self._pairs is None:
            offsets, partner, g_t, g_v, delta = wall_pairs(nb.start, nb.nbr, nb.dx, self.ctx.fv, st.vol, st.kind, st.wall,
                                                           st.normal, st.depth, e.coefficient, self.ctx.kappa,
                                                           MIN_HEIGHT * self.ctx.dx, self.ctx.detached)
            self._pairs = offsets, partner, g_t, g_v
            # the wetted friction area (m^2): sum_a V_a delta_a
            e.last_info["friction_area_m2"] = float((st.vol * delta).sum())
        return pair_rates(*self._pairs, st.normal, st.v, mu, st.vol, e.rho)

    def decay(self, v, mu, dt):
        """The exact decay of the slip along the wall over ``dt`` (s), (I - n n)(v - v_w) exp(-k dt), in place on ``v``
        (m/s), for the viscosities ``mu`` (Pa s): the wall's pull where no implicit viscous solve couples it."""
        k, _, normal, vw = self.rates(mu)
        v -= (1.0 - np.exp(-k * dt))[:, None] * tangential(normal, v - vw)


@register
class Friction(Effect):
    """Slip traction -c (v - v_w)_t on the walls whose condition is "friction", in series with the fluid's shear."""

    name = "friction"
    keys = ()  # the coefficient is per wall: wall.friction_coefficient

    def __init__(self, scene, context):
        super().__init__(scene, context)
        self.rho = scene["material"]["density"]
        self.coefficient = np.array([w["friction_coefficient"] if w["condition"] == "friction" else 0.0 for w in scene["wall"]])
        self.active = bool((self.coefficient > 0.0).any())

    def viscous_wall(self, ctx):
        """This step's friction walls as a wall condition of the viscous operator (None where no wall has friction)."""
        return WallSlip(self, ctx) if self.active else None
