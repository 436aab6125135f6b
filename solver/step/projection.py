"""Pressure projection, paper Eqs. (7)-(11): free surface, Poisson equation, corrector.

Poisson equation (Eq. (10)), nabla^2 P = rho / dt  div v*, discretised so that
the matrix is symmetric positive definite:

  Laplacian (Morris et al. 1997, Cummins & Rudman 1999), for fluid particle a,
      V_a nabla^2 P_a ~ sum_b w_ab (P_b - P_a),   w_ab = 2 kappa V_a V_b F_ab,
  with F_ab = -W'(r_ab) / r_ab and kappa = 3 / sum_lattice V r^2 F, the lattice
  renormalisation that makes the operator exact for quadratic fields on the
  initial lattice (kappa - 1 = 6.6e-3 for h = 1.3 r0);
  divergence: the corrected divergence of Eq. (18) over fluid neighbours.

Free surface (paper section 6, P = 0), in two stages.
1. Candidates: the divergence of position, div r_a = r0^3 sum_b o_b r_ab^2 F_ab
   (plain kernel, fluid and wall neighbours), falls below ``surface_threshold``
   times its value in a full lattice support (3 in the continuum). The default
   0.8 is the 3D criterion div r < 2.4 of Lee et al. (2008). Every particle
   counts with the lattice volume r0^3, not its assigned volume: the test is
   geometric, and an aggregate particle (up to 2.6 times the mean volume in Mix
   1) does not hide the air beside it. A wall particle stands for the mirror
   image of the fluid, so it only fills a support where the fluid it mirrors is
   there: its wetness o_w measures how much of the empty half-space in front of
   it is filled, from the deficit of its own kernel sum (1 when its support is
   full of fluid and wall, 0 when the fluid side is empty, also in corners; o =
   1 for fluid). Without it, the top edge of a tank whose walls rise above the
   fluid is never seen as free surface.
2. Marrone et al. (2010). With M_a = r0^3 sum_b o_b F_ab x_ab x_ab^T (the
   identity in a full support; div r is its trace), a candidate whose smallest
   eigenvalue is at most 0.2 (``SURELY_SURFACE``, theirs) is free surface: a
   drop, a strand, a spray, where no outward direction is defined. Any other
   candidate is free surface only if its scan region holds no fluid particle:
   none with |x_ab| < sqrt(2) h within 45 degrees of its outward normal
   n_a = sum_b o_b F_ab (x_a - x_b) / |...|, nor with |x_ab| >= sqrt(2) h within
   h of the point x_a + h n_a.
Why the second stage. A support falls short wherever the flow has opened gaps,
not only under air. In the Mix 1 slump at the paper's resolution the criterion
alone flagged 66 % of the concrete from 1 s on (15,571 of 23,581 at 1.56 s),
3,421 of the 4,641 particles of the first layer on the plate among them, 3,200
of which had a fluid particle less than sqrt(2) h above. A flagged particle
there is a P = 0 node under fluid at hydrostatic pressure: the pressure gradient
drove the layer above into it, the plate's impermeability held it, and the
first layer packed to 1.5 times its kernel sum (median at 1.5 s; 1,669
particles above twice it), until a drop from the cone, landing on it, set off
the blow-up of the headline run at 1.6 s. On that state the geometric criterion
flags 14,880 (3,110 of the first layer), with the second stage 6,537 (421: the
front, where the sheet is one particle deep). The eigenvalue is needed as well:
with the scan alone, the strands hanging from the lifted cone (kernel sums
0.2-0.8, smallest eigenvalues 0.01-0.02) had a neighbour in front of the normal,
became unknowns, and their tension (P to -4e5 Pa at 0.488 s) threw them apart:
a run blew up at 0.49 s. In a sheet two to five layers deep at
rest, with or without Mix 1's volumes, both stages find the top layer exactly
(solver/tests/test_free_surface.py).
Surface particles are Dirichlet nodes with P = 0; all other fluid particles are
unknowns.

Walls (paper Fig. 3: zero normal pressure gradient, needed only in this
equation). Dummy particles are not unknowns. A fluid-wall pair (a, w) enters the
Laplacian with the ghost pressure P_w = P_a + G_aw, the fluid pressure
continued linearly into the wall:

  G_aw = (dP/dn) n.(x_w - x_a) + (grad_t P_a) . (x_w - x_a),
  dP/dn = rho / dt (v*_a - v_w) . n,

with n the wall normal. The normal derivative is the Neumann condition of the
projection: with it the corrected normal velocity matches the wall's. (Without
motion through the wall it is the hydrostatic rho g . n; the paper's "zero normal
pressure gradient" is this condition for the dynamic pressure.) The tangential
derivative grad_t P_a = (I - n n) grad P_a is taken from the previous step's
corrector (lagged; the first step starts from the hydrostatic rho g): a ghost
that ignored it, or assumed a hydrostatic one, gives particles sliding along a
wall a wrong pressure gradient, and they bunch up along it. In rows whose
support holds free-surface particles (a film running down a wall) the lag can
feed back on itself, since there the wall terms dominate the row; those take
the hydrostatic rho g_t instead (g the body acceleration of the effects). Because G_aw does
not depend on the unknowns the pair adds nothing to the matrix, only to the
right-hand side, and the matrix stays the symmetric fluid graph Laplacian,
positive definite once one Dirichlet node is connected.

Unilateral contact (``projection.wall_contact = "unilateral"``, the default).
The normal term holds the fluid's normal velocity to the wall's both ways
("bilateral"): into the wall, where the wall pushes, and away from it, where it
pulls, with a pressure down to about -rho / dt (v*_a - v_w) . n times a
spacing. A real wall pushes but does not pull: air at P = 0 gets into any gap
that opens between the concrete and the steel. So a pair is released while its
wall would pull, that is while a moves away from the wall,
(v*_a - v_w) . n > 0, and the contact pressure, the pressure continued along
the normal to the wall's surface, P_s = P_a - rho / dt (v*_a - v_w) . n h_a
(h_a the height of a above the surface), is below zero; P_s is the same for
every dummy of a wall that a sees, so a particle leaves a wall with all of them.
A released pair of an unknown particle is air: a P = 0 neighbour in the matrix
and in the corrector, and its row, like a row next to the free surface,
corrects only compression in the density relaxation (the gap is not an
expansion to undo). A free-surface particle (P = 0 already) keeps the
tangential continuation of a released pair, without its normal term: air there
would break the hydrostatic gradient along the top edge of a tank's wall, where
round-off motion releases pairs. Pairs are released after a solve and the
solve repeated (warm-started), until no new pair is in tension or after
``CONTACT_PASSES`` solves. Without a free surface (a closed or periodic
channel) the pressure level, and so its sign, is arbitrary, and every pair
stays in contact. The released pairs are the step's ``Context.detached``: a
wall out of contact exerts no stress either, so the effects after the
projection skip them (the friction's traction, the viscous no-slip ghost).
In a tank at rest the two conditions agree to the bit; a
layer on a plate pulled away at 1 m/s falls freely (exactly) when unilateral
and is sucked after the plate at 3.4 times the free fall, with P down to
-4 kPa, when bilateral (solver/tests/test_wall_contact.py).
Why. Bilateral, the Abrams cone lifted at 1 m/s held Mix 3 by suction: on the
1,000-particle quick run (0.25 s) the lowest pressure next to the cone's wall
was -1e4 to -1e5 Pa from 0.01 s on (the hydrostatic pressure at the plate is
+7 kPa), speeds reached 2.6 m/s within 0.02 s, a lump rode up inside the cone,
and from about 0.2 s it could run away (pressures of 1e7 Pa, particles out of
the domain at 60 m/s). Unilateral, the same run stays between -0.3 and
+11 kPa (the concrete landing on the plate), its largest speed follows the
concrete's fall out of the cone (1.7 m/s at 0.25 s), and it takes 106 steps
against 222. Two simpler releases failed on the 5,000-particle Mix 1 slump
(validation/test_coarse_slump.py): releasing a pair to air wherever the ghost
pressure P_w was below zero blew it up at 0.30 s, and keeping the tangential
continuation for every released pair let the loosened layer next to the cone
reach -2e5 Pa and 6-8 m/s by 0.43 s. With the form above it runs to 0.6 s
between -9 and +6 kPa, at most 1.8 m/s. Friction kept across released pairs
still let the cone drag the concrete that had left its wall: at 1 m/s the
quick Mix 1 run had 12 % of its concrete above 0.1 m at 0.25 s and spread to
366 mm; without it none, and 463 mm (the cone's pairs alone account for all
of that; the plate's, at the front, for 8 mm of the 0.15 m/s run's 115 mm
radius).

Deficient supports. Next to the free surface the Laplacian's support is cut
off: the fluid graph Laplacian then sees no neighbours on the air side, which
acts as a zero-flux condition there and raises the pressure below the surface
(a tank came out as if its surface stood 0.12 r0 higher, with 11 % error one
layer down). The missing neighbours are air at P = 0: each row whose support
holds free-surface particles gets the weight its support lacks against a full
lattice, 2 kappa V_a sum_lattice V F - sum_b w_ab (when positive), added to its
diagonal as a Dirichlet neighbour. The matrix stays symmetric and becomes more
diagonally dominant.

Density invariance. A divergence-free velocity alone lets the particle
number density drift: particles cluster and open voids, and the paper's
incompressibility (Eq. (3), constant density) is lost over many steps. Following
the density-invariant ISPH of Shao & Lo (2003) in the mixed form of Hu & Adams
(2007), the divergence in the source is replaced by

    div v*  -  gamma (S_a - S_0) / (S_a tau),

which asks the corrected velocity to undo the fraction gamma
(``density_relaxation``) of the kernel-sum error S_a / S_0 - 1 within the
time tau (S_a the kernel sum of fluid and wall particles, S_0 its full-lattice
value). tau is the force time scale of the step criteria, force sqrt(h / a_max)
(with no force acting, timestep.max), or dt if that is longer. It must not be dt
itself: the velocity that undoes an error e is then gamma e h / dt, and when the
step shrinks (a short step that lands on an output time, or the CFL limit
answering that very velocity) the kick grows without bound; a column collapse
blew up that way.
Where a particle's support holds free-surface particles its kernel sum is short
for geometric reasons, not expansion; those rows correct compression only.
Measured on the column collapse with Mix 1's viscosity (r0 = 1 cm, t = 0.25 s,
after the front has hit the far wall): the mean interior kernel-sum error is
2.3 % with gamma = 0.3 and 0.9 % with 1 (the default). Its cost: in the thin
layer of the slump's creeping flow the bottom layers oscillate vertically
from step to step (tens of mm/s against a front at a few), and without the
relaxation they do not (reports/validation/mix1_flow.md, "What drives it").
And the compression-only rows leave a thin layer free to dilate: in the
viscous gravity current, layers 2.6 and 3.8 spacings deep stood 1.53 and
1.14 times taller than their volume and ran 4.7 and 3.5 % ahead of
lubrication theory (reports/verification/gravity_current.md).

Corrector (Eq. (11)): v = v* - dt / rho grad P, with the corrected gradient of
Eq. (19) over fluid neighbours and the ghost pressures of the walls.

The system is solved with Jacobi-preconditioned conjugate gradients (solver.linalg.sparse.pcg)
started from the last step's pressure. A fluid with no
free surface (a closed or periodic channel) has a pure Neumann problem: the
right-hand side is projected on the range (its mean removed) and the pressure is
fixed by a zero mean.
"""
from dataclasses import dataclass

import numpy as np
from numba import njit, prange

from solver.sph import kernels
from solver.core.errors import SolverDiverged
from solver.linalg.sparse import converged, csr_pattern, pcg

# Marrone et al. (2010): a smallest eigenvalue of M_a at most this is free surface without a scan
SURELY_SURFACE = 0.2
# unilateral wall contact: at most this many pressure solves a step (the contact set is then kept as it stands)
CONTACT_PASSES = 4


@dataclass
class ProjectionInfo:
    iterations: int
    residual: float  # relative residual |b - A p| / |b|
    surface: int  # number of free-surface particles
    near_surface: np.ndarray  # mask: free-surface particles and those whose support holds one
    contact_passes: int = 1  # pressure solves of the step (unilateral wall contact: one more per change of the contact set)
    separated: int = 0  # fluid particles with at least one wall pair released (separated from the wall)
    released: np.ndarray = None  # per neighbour pair: the wall pairs released (unilateral contact)


def wetness(kind, shepard, full_sum, wet_sum):
    """o per particle: 1 for fluid; for a wall particle 1 - (full_sum - S_w) / wet_sum clipped to [0, 1].

    That is the deficit of its kernel sum S_w against a full lattice
    (``full_sum``), as a fraction of what a dry wall at its depth lacks
    (``wet_sum``, per particle); 0 where a dry wall lacks nothing.
    """
    safe = np.where(wet_sum > 0.0, wet_sum, 1.0)
    wall = np.where(wet_sum > 0.0, np.clip(1.0 - (full_sum - shepard) / safe, 0.0, 1.0), 0.0)
    return np.where(kind == 0, 1.0, wall)


@njit(cache=True, parallel=True)
def position_divergence(start, nbr, r, fv, o, vol):
    """div r_a = vol sum_b o_b r_ab^2 F_ab (dimensionless; about 3 in a full support), o the wetness, vol the lattice volume r0^3 (m^3)."""
    n = start.shape[0] - 1
    out = np.zeros(n)
    for a in prange(n):
        acc = 0.0
        for k in range(start[a], start[a + 1]):
            acc += o[nbr[k]] * r[k] * r[k] * fv[k]
        out[a] = vol * acc
    return out


@njit(cache=True, parallel=True)
def outward_normals(start, nbr, dx, fv, o, which):
    """Unit outward normal n_a = m_a / |m_a|, m_a = sum_b o_b F_ab (x_a - x_b), of the particles ``which``
    (zero elsewhere, and where m_a = 0: a full, symmetric support has no outward direction).

    m_a is the kernel-weighted mean of the directions to the neighbours, reversed: in a support cut by a plane
    it points away from the cut, along the plane's normal (exactly so on a lattice whose layers are parallel to
    it; solver/tests/test_free_surface.py measures it on disordered and curved surfaces). o is the wetness
    (1 for fluid): a dry wall does not count as fluid.
    """
    n = start.shape[0] - 1
    out = np.zeros((n, 3))
    for a in prange(n):
        if not which[a]:
            continue
        m0, m1, m2 = 0.0, 0.0, 0.0
        for k in range(start[a], start[a + 1]):
            w = o[nbr[k]] * fv[k]
            m0 += w * dx[k, 0]
            m1 += w * dx[k, 1]
            m2 += w * dx[k, 2]
        norm = np.sqrt(m0 * m0 + m1 * m1 + m2 * m2)
        if norm > 0.0:
            out[a, 0], out[a, 1], out[a, 2] = m0 / norm, m1 / norm, m2 / norm
    return out


@njit(cache=True, parallel=True)
def scan_covered(start, nbr, dx, fv, kind, o, candidate, normal, h, vol, sure):
    """True for the candidates that the scan region (Marrone et al. 2010) shows to be covered by fluid.

    M_a = vol sum_b o_b F_ab (x_a - x_b) (x_a - x_b)^T (``vol`` = r0^3, m^3) is
    the identity in a full support; a candidate whose smallest eigenvalue is at
    most ``sure`` is free surface without a scan (a drop, a strand: no outward
    direction is defined). For the others, the outward normal
    n_a (``normal``, :func:`outward_normals`), and the region is the cone of
    half-angle 45 degrees about n_a out to sqrt(2) h, and beyond that the ball of
    radius h about x_a + h n_a (h the smoothing length, m).
    """
    n = start.shape[0] - 1
    out = np.zeros(n, dtype=np.bool_)
    near = np.sqrt(2.0) * h
    cos45 = np.sqrt(0.5)
    for a in prange(n):
        if not candidate[a]:
            continue
        m = normal[a]
        if m[0] == 0.0 and m[1] == 0.0 and m[2] == 0.0:
            continue
        mat = np.zeros((3, 3))
        for k in range(start[a], start[a + 1]):
            w = vol * o[nbr[k]] * fv[k]
            for i in range(3):
                for j in range(3):
                    mat[i, j] += w * dx[k, i] * dx[k, j]
        if np.linalg.eigvalsh(mat)[0] <= sure:
            continue
        for k in range(start[a], start[a + 1]):
            if kind[nbr[k]] != 0:
                continue
            # x_b - x_a = -dx
            r2 = dx[k, 0] ** 2 + dx[k, 1] ** 2 + dx[k, 2] ** 2
            along = -(dx[k, 0] * m[0] + dx[k, 1] * m[1] + dx[k, 2] * m[2])
            if r2 < near * near:
                hit = along > cos45 * np.sqrt(r2)
            else:
                # |x_b - x_a - h n|^2 < h^2
                hit = r2 - 2.0 * h * along < 0.0
            if hit:
                out[a] = True
                break
    return out


@njit(cache=True, inline="always")
def _ghost(k, a, b, dx, vstar, normal, tangential, dt, rho, released):
    """G_aw = P_w - P_a for the fluid-wall pair k = (a, w), in Pa.

    ``tangential[a]`` is the pressure gradient whose tangential part is continued
    into the wall (Pa/m). ``released``: without the normal term (a free-surface
    particle leaving the wall), the tangential continuation alone.
    """
    nx = 0.0  # n . (x_w - x_a)
    nv = 0.0  # n . (v*_a - v_w)
    ng = 0.0  # n . grad P_a
    for d in range(3):
        nx -= normal[b, d] * dx[k, d]
        nv += normal[b, d] * (vstar[a, d] - vstar[b, d])
        ng += normal[b, d] * tangential[a, d]
    tx = 0.0  # grad_t P_a . (x_w - x_a)
    for d in range(3):
        tx -= (tangential[a, d] - ng * normal[b, d]) * dx[k, d]
    if released:
        return tx
    return rho / dt * nv * nx + tx


@njit(cache=True, parallel=True)
def _assemble(start, nbr, fv, vol, kind, row_of, kappa, air, full_f, released):
    """CSR rows of the Laplacian for the unknown particles (row_of >= 0).

    Rows with ``air[a]`` get the weight missing from their support against a
    full lattice (``full_f`` = sum_lattice V_b F_ab, 1/m^2) as P = 0 neighbours;
    so does each ``released`` wall pair (air in the gap at the wall).
    """
    rows, indptr = csr_pattern(start, nbr, row_of)
    nrow = rows.shape[0]
    indices = np.empty(indptr[nrow], dtype=np.int32)
    data = np.empty(indptr[nrow])
    for i in prange(nrow):
        a = rows[i]
        p = indptr[i]
        diag = 0.0
        present = 0.0
        indices[p] = i
        p += 1
        for k in range(start[a], start[a + 1]):
            b = nbr[k]
            if kind[b] != 0:
                wab = 2.0 * kappa * vol[a] * vol[b] * fv[k]
                present += wab
                if released[k]:
                    diag += wab  # the gap is air: a P = 0 neighbour
                continue  # walls: ghost pairs add nothing to the matrix
            wab = 2.0 * kappa * vol[a] * vol[b] * fv[k]
            present += wab
            diag += wab  # Dirichlet neighbours (P = 0) also add to the diagonal
            if row_of[b] >= 0:
                indices[p] = row_of[b]
                data[p] = -wab
                p += 1
        if air[a]:
            diag += max(0.0, 2.0 * kappa * vol[a] * full_f - present)
        data[indptr[i]] = diag
    return rows, indptr, indices, data


@njit(cache=True, parallel=True)
def _wall_flux(rows, start, nbr, dx, fv, vol, kind, vstar, normal, tangential, dt, rho, kappa, released):
    """sum over the wall neighbours w in contact (not ``released``) of w_aw G_aw, for every unknown row (Pa m^3)."""
    out = np.zeros(rows.shape[0])
    for i in prange(rows.shape[0]):
        a = rows[i]
        acc_i = 0.0
        for k in range(start[a], start[a + 1]):
            b = nbr[k]
            if kind[b] != 0 and not released[k]:
                wab = 2.0 * kappa * vol[a] * vol[b] * fv[k]
                acc_i += wab * _ghost(k, a, b, dx, vstar, normal, tangential, dt, rho, False)
        out[i] = acc_i
    return out


@njit(cache=True, parallel=True)
def _correct(start, nbr, dx, gw, vol, kind, p, vstar, normal, tangential, dt, rho, released, surface):
    """Eq. (11): v = v* - dt/rho grad P for fluid particles (walls keep v*); a ``released`` wall pair is air
    (P_w = 0) for an unknown particle and the tangential continuation for a ``surface`` one."""
    n = start.shape[0] - 1
    v = vstar.copy()
    grad = np.zeros((n, 3))
    for a in prange(n):
        if kind[a] != 0:
            continue
        g = grad[a]
        for k in range(start[a], start[a + 1]):
            b = nbr[k]
            if kind[b] == 0:
                dp = p[b] - p[a]
            elif released[k] and not surface[a]:
                dp = -p[a]  # the gap is air
            else:
                dp = _ghost(k, a, b, dx, vstar, normal, tangential, dt, rho, released[k])
            for d in range(3):
                g[d] += vol[b] * dp * gw[k, d]
        for d in range(3):
            v[a, d] = vstar[a, d] - dt / rho * g[d]
    return v, grad


@njit(cache=True, parallel=True)
def _in_tension(start, nbr, dx, kind, depth, p, vstar, normal, dt, rho, released):
    """Wall pairs k = (a, w) of fluid a, not yet released, whose wall would pull a: the contact pressure is below zero.

    The contact pressure is the pressure continued to the wall's surface along
    the normal, P_s = P_a - rho / dt (v*_a - v_w) . n  h_a, with h_a =
    -n . (x_w - x_a) - d_w the height of a above the surface (d_w the depth of
    w, m). It is the same for every dummy of one wall that a sees, so a
    particle leaves a wall with all of that wall's pairs, and only while it
    moves away from it, (v*_a - v_w) . n > 0.
    """
    n = start.shape[0] - 1
    out = np.zeros(nbr.shape[0], dtype=np.bool_)
    for a in prange(n):
        if kind[a] != 0:
            continue
        for k in range(start[a], start[a + 1]):
            b = nbr[k]
            if kind[b] == 0 or released[k]:
                continue
            height = -depth[b]  # h_a = n . (x_a - x_w) - d_w
            nv = 0.0  # n . (v*_a - v_w)
            for d in range(3):
                height += normal[b, d] * dx[k, d]
                nv += normal[b, d] * (vstar[a, d] - vstar[b, d])
            out[k] = nv > 0.0 and p[a] - rho / dt * nv * max(height, 0.0) < 0.0
    return out


class Projection:
    """Eqs. (9)-(11) with the options of the scene's ``[projection]`` table."""

    def __init__(self, density, smoothing_ratio, tolerance, max_iterations, surface_threshold, density_relaxation,
                 wall_contact):
        self.rho = float(density)
        self.unilateral = wall_contact == "unilateral"
        self.gamma = float(density_relaxation)
        self.tolerance = float(tolerance)
        self.max_iterations = int(max_iterations)
        moment = kernels.lattice_moment(smoothing_ratio)
        self.kappa = 3.0 / moment
        self.surface_limit = surface_threshold * moment
        self.smoothing_ratio = float(smoothing_ratio)
        self._depths = np.linspace(0.0, kernels.SUPPORT * smoothing_ratio, 65)
        self._wet = kernels.half_space_sums(smoothing_ratio, self._depths)
        self._full = kernels.lattice_sum(smoothing_ratio)
        self._full_f = kernels.lattice_f_sum(smoothing_ratio)

    def _wetness(self, state, shepard, dx):
        return wetness(state.kind, shepard, self._full, np.interp(state.depth / dx, self._depths, self._wet, right=0.0))

    def surface_normals(self, state, nb, fv, shepard, dx, which):
        """Unit outward normals (:func:`outward_normals`) of the particles ``which`` (a mask), zero elsewhere."""
        return outward_normals(nb.start, nb.nbr, nb.dx, fv, self._wetness(state, shepard, dx), which)

    def free_surface(self, state, nb, fv, shepard, dx):
        """Boolean mask of free-surface fluid particles: candidates of div r that are a drop or strand or whose scan region is empty (dx: the initial spacing, m)."""
        o = self._wetness(state, shepard, dx)
        divr = position_divergence(nb.start, nb.nbr, nb.r, fv, o, dx**3)
        candidate = (divr < self.surface_limit) & (state.kind == 0)
        normal = outward_normals(nb.start, nb.nbr, nb.dx, fv, o, candidate)
        return candidate & ~scan_covered(nb.start, nb.nbr, nb.dx, fv, state.kind, o, candidate, normal, self.smoothing_ratio * dx,
                                         dx**3, SURELY_SURFACE)

    def solve(self, state, nb, fv, gw, shepard, div, vstar, dt, surface, dx, body, relax_time, contact=None):
        """Pressure (into state.p) and the corrected velocity for v*; returns (v, info).

        ``contact``: the released wall pairs of an earlier attempt at the same step (same pairs), kept as they
        are in one solve, so that an effect that iterates the step (the fibre penalty) sees a smooth response.
        """
        fluid = state.kind == 0
        unknown = fluid & ~surface
        row_of = np.full(len(state), -1, dtype=np.int64)
        row_of[unknown] = np.arange(int(unknown.sum()))
        # Rows whose support holds a free-surface particle: air neighbours, compression only.
        touches_surface = np.zeros(len(state), dtype=bool)
        owner = np.repeat(np.arange(len(state)), nb.counts)  # the particle a of each pair (a, b)
        touches_surface[owner[surface[nb.nbr]]] = True
        touches_surface |= surface
        # Tangential pressure gradient for the wall ghosts: lagged, except in rows
        # cut by the free surface (thin films), where the lag fed back on itself.
        tangential = np.where(touches_surface[:, None], self.rho * np.asarray(body), state.gradp)
        p = np.zeros(len(state))
        iterations, residual = 0, 0.0
        neumann = not surface.any()
        # Unilateral contact: without a free surface the pressure level is arbitrary, and so is its sign.
        unilateral = self.unilateral and not neumann
        released = np.zeros(len(nb.nbr), dtype=bool) if contact is None else contact.copy()
        touches_surface[owner[released]] = True
        passes = 0
        x = state.p  # each solve starts from the latest pressure
        while True:
            passes += 1
            rows, indptr, indices, data = _assemble(nb.start, nb.nbr, fv, state.vol, state.kind, row_of, self.kappa, touches_surface, self._full_f / dx**2, released)
            excess = shepard[rows] - self._full
            excess = np.where(touches_surface[rows], np.maximum(excess, 0.0), excess)
            relax = self.gamma * excess / (shepard[rows] * max(dt, relax_time))
            source = -state.vol[rows] * self.rho / dt * (div[rows] - relax)
            rhs = source + _wall_flux(rows, nb.start, nb.nbr, nb.dx, fv, state.vol, state.kind, vstar, state.normal, tangential, dt, self.rho, self.kappa, released)
            if len(rows):
                if neumann:
                    rhs -= rhs.mean()
                # later passes measure their residual against the first one's right-hand side: a
                # re-solve whose released pairs leave almost nothing (a free fall) still stops
                sol, its, residual = self._pcg(indptr, indices, data, rhs, x[rows], 0.0 if passes == 1 else norm_ref)
                if passes == 1:
                    norm_ref = float(np.linalg.norm(rhs))
                iterations += its
                if neumann:
                    sol -= sol.mean()
                p[rows] = sol
            if not unilateral or contact is not None or passes == CONTACT_PASSES:
                break
            tension = _in_tension(nb.start, nb.nbr, nb.dx, state.kind, state.depth, p, vstar, state.normal, dt, self.rho, released)
            if not tension.any():
                break
            released |= tension
            # a particle that leaves a wall has air beside it: compression only, as next to the free surface
            touches_surface[owner[released]] = True
            x = p.copy()
        state.p = p
        v, state.gradp = _correct(nb.start, nb.nbr, nb.dx, gw, state.vol, state.kind, p, vstar, state.normal, tangential, dt, self.rho, released, surface)
        released_particles = np.unique(owner[released])
        return v, ProjectionInfo(iterations, residual, int(surface.sum()), touches_surface, passes, len(released_particles), released)

    def _pcg(self, indptr, indices, data, b, x0, norm_ref=0.0):
        x, iterations, residual = pcg(indptr, indices, data, b, x0.copy(), self.tolerance, self.max_iterations, norm_ref)
        if not converged(iterations, residual, self.tolerance, self.max_iterations):
            raise SolverDiverged(
                f"pressure PCG did not reach tolerance {self.tolerance:g} (limit {self.max_iterations} iterations): "
                f"relative residual {residual:.2e} after {iterations}"
            )
        return x, iterations, residual
