"""Pressure projection, paper Eqs. (7)-(11): free surface, Poisson equation, corrector.

Poisson equation (Eq. (10)), nabla^2 P = rho / dt  div v*, discretised so that
the matrix is symmetric positive definite:

  Laplacian (Morris et al. 1997, Cummins & Rudman 1999), for fluid particle a,
      V_a nabla^2 P_a ~ sum_b w_ab (P_b - P_a),   w_ab = 2 kappa V_a V_b F_ab,
  with F_ab = -W'(r_ab) / r_ab and kappa = 3 / sum_lattice V r^2 F, the lattice
  renormalisation that makes the operator exact for quadratic fields on the
  initial lattice (kappa - 1 is about 1e-3 for h = 1.3 dx);
  divergence: the corrected divergence of Eq. (18) over fluid neighbours.

Free surface (paper section 6, P = 0): a fluid particle is on the free surface
when the divergence of position, div r_a = sum_b o_b V_b r_ab^2 F_ab (plain
kernel, fluid and wall neighbours), falls below ``surface_threshold`` times its
value in a full lattice support (3 in the continuum). The default 0.8 is the 3D
criterion div r < 2.4 of Lee et al. (2008). A wall particle stands for the
mirror image of the fluid, so it only fills a support where the fluid it mirrors
is there: its wetness o_w measures how much of the empty half-space in front of
it is filled, from the deficit of its own kernel sum (1 when its support is
full of fluid and wall, 0 when the fluid side is empty, also in corners; o = 1
for fluid). Without it, the top edge of a tank whose walls rise above the
fluid is never seen as free surface.
Surface particles are Dirichlet nodes with P = 0; all other fluid particles are
unknowns.

Deficient supports. Next to the free surface the Laplacian's support is cut
off, and the plain graph Laplacian of a linear field is then not zero: it is
m_a . grad P with the first moment m_a = sum_b w_ab (x_b - x_a). The row of
particle a therefore carries - m_a . grad P_a, with grad P_a the corrected
gradient of the previous step (a deferred correction: it keeps the matrix
symmetric, and a steady or slowly varying pressure satisfies the consistent
equation). In a full support or next to a wall, whose ghosts complete the
support, m_a vanishes and so does the correction.

Walls (paper Fig. 3: zero normal pressure gradient, needed only in this
equation). Dummy particles are not unknowns. A fluid-wall pair (a, w) enters the
Laplacian with the ghost pressure P_w = P_a + G_aw, where

  G_aw = rho [ g_e . (x_w - x_a) + (n . ((v*_a - v_w) / dt - g_e)) (n . (x_w - x_a)) ],

g_e is the body acceleration minus the wall's acceleration and n the wall
normal. The first term is the pressure gradient that holds the fluid at rest
against g_e (a tank is hydrostatic to round-off); the second is the Neumann
condition dP/dn = rho / dt (v* - v_w) . n of the projection, which makes the
corrected normal velocity match the wall's. With no motion relative to the wall
beyond g_e it reduces to the paper's zero normal gradient of the dynamic
pressure. Because G_aw does not depend on P_a the pair adds nothing to the
matrix, only to the right-hand side, and the matrix stays the symmetric fluid
graph Laplacian, positive definite once one Dirichlet node is connected.

Corrector (Eq. (11)): v = v* - dt / rho grad P, with the corrected gradient of
Eq. (19) over fluid neighbours and the ghost pressures of the walls.

The system is solved with Jacobi-preconditioned conjugate gradients
(scipy.sparse.linalg.cg) started from the last step's pressure. A fluid with no
free surface (a closed or periodic channel) has a pure Neumann problem: the
right-hand side is projected on the range (its mean removed) and the pressure is
fixed by a zero mean.
"""
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from numba import njit, prange

from . import kernels


@dataclass
class ProjectionInfo:
    iterations: int
    residual: float  # relative residual |b - A p| / |b|
    surface: int  # number of free-surface particles


@njit(cache=True, parallel=True)
def position_divergence(start, nbr, r, fv, vol, kind, shepard, full_sum, wet_sum):
    """div r_a = sum_b o_b V_b r_ab^2 F_ab (dimensionless; about 3 in a full support).

    The wetness o_w of a wall particle is 1 - (full_sum - S_w) / wet_sum: the
    deficit of its kernel sum S_w against a full lattice (``full_sum``), as a
    fraction of what a dry wall at its depth lacks (``wet_sum``, per particle),
    clipped to [0, 1]; o = 1 for fluid.
    """
    n = start.shape[0] - 1
    out = np.zeros(n)
    for a in prange(n):
        acc = 0.0
        for k in range(start[a], start[a + 1]):
            b = nbr[k]
            o = 1.0
            if kind[b] != 0:
                o = 0.0
                if wet_sum[b] > 0.0:
                    o = min(1.0, max(0.0, 1.0 - (full_sum - shepard[b]) / wet_sum[b]))
            acc += o * vol[b] * r[k] * r[k] * fv[k]
        out[a] = acc
    return out


@njit(cache=True, inline="always")
def _ghost(k, a, b, dx, vstar, normal, acc, dt, rho):
    """G_aw = P_w - P_a for the fluid-wall pair k = (a, w), in Pa."""
    gx = 0.0  # acc . (x_w - x_a)
    nx = 0.0  # n . (x_w - x_a)
    nv = 0.0  # n . ((v*_a - v_w)/dt - acc)
    for d in range(3):
        gx -= acc[d] * dx[k, d]
        nx -= normal[b, d] * dx[k, d]
        nv += normal[b, d] * ((vstar[a, d] - vstar[b, d]) / dt - acc[d])
    return rho * (gx + nv * nx)


@njit(cache=True, parallel=True)
def _assemble(start, nbr, fv, vol, kind, row_of, kappa):
    """CSR rows of the Laplacian for the unknown particles (row_of >= 0)."""
    n = start.shape[0] - 1
    nrow = 0
    for a in range(n):
        if row_of[a] >= 0:
            nrow += 1
    rows = np.empty(nrow, dtype=np.int64)
    for a in range(n):
        if row_of[a] >= 0:
            rows[row_of[a]] = a
    indptr = np.zeros(nrow + 1, dtype=np.int64)
    for i in prange(nrow):
        a = rows[i]
        c = 1
        for k in range(start[a], start[a + 1]):
            if row_of[nbr[k]] >= 0:
                c += 1
        indptr[i + 1] = c
    for i in range(nrow):
        indptr[i + 1] += indptr[i]
    indices = np.empty(indptr[nrow], dtype=np.int32)
    data = np.empty(indptr[nrow])
    for i in prange(nrow):
        a = rows[i]
        p = indptr[i]
        diag = 0.0
        indices[p] = i
        p += 1
        for k in range(start[a], start[a + 1]):
            b = nbr[k]
            if kind[b] != 0:
                continue  # walls: ghost pairs add nothing to the matrix
            wab = 2.0 * kappa * vol[a] * vol[b] * fv[k]
            diag += wab  # Dirichlet neighbours (P = 0) also add to the diagonal
            if row_of[b] >= 0:
                indices[p] = row_of[b]
                data[p] = -wab
                p += 1
        data[indptr[i]] = diag
    return rows, indptr, indices, data


@njit(cache=True, parallel=True)
def _boundary_terms(rows, start, nbr, dx, fv, vol, kind, vstar, normal, acc, dt, rho, kappa, gradp):
    """Known part of each unknown row (Pa m^3): wall ghosts sum_w w_aw G_aw minus m_a . grad P_a."""
    out = np.zeros(rows.shape[0])
    for i in prange(rows.shape[0]):
        a = rows[i]
        acc_i = 0.0
        for k in range(start[a], start[a + 1]):
            b = nbr[k]
            wab = 2.0 * kappa * vol[a] * vol[b] * fv[k]
            if kind[b] != 0:
                acc_i += wab * _ghost(k, a, b, dx, vstar, normal, acc, dt, rho)
            # first moment: x_b - x_a = -dx
            acc_i += wab * (dx[k, 0] * gradp[a, 0] + dx[k, 1] * gradp[a, 1] + dx[k, 2] * gradp[a, 2])
        out[i] = acc_i
    return out


@njit(cache=True, parallel=True)
def _correct(start, nbr, dx, gw, vol, kind, p, vstar, normal, acc, dt, rho):
    """Eq. (11): v = v* - dt/rho grad P for fluid particles (walls keep v*)."""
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
            else:
                dp = _ghost(k, a, b, dx, vstar, normal, acc, dt, rho)
            for d in range(3):
                g[d] += vol[b] * dp * gw[k, d]
        for d in range(3):
            v[a, d] = vstar[a, d] - dt / rho * g[d]
    return v, grad


class Projection:
    """Eqs. (9)-(11) with the options of the scene's ``[projection]`` table."""

    def __init__(self, density, smoothing_ratio, tolerance, max_iterations, surface_threshold):
        self.rho = float(density)
        self.tolerance = float(tolerance)
        self.max_iterations = int(max_iterations)
        moment = kernels.lattice_moment(smoothing_ratio)
        self.kappa = 3.0 / moment
        self.surface_limit = surface_threshold * moment
        self._depths = np.linspace(0.0, kernels.SUPPORT * smoothing_ratio, 65)
        self._wet = kernels.half_space_sums(smoothing_ratio, self._depths)
        self._full = kernels.lattice_sum(smoothing_ratio)

    def free_surface(self, state, nb, fv, shepard, dx):
        """Boolean mask of free-surface fluid particles (dx: the initial spacing, m)."""
        wet = np.interp(state.depth / dx, self._depths, self._wet, right=0.0)
        divr = position_divergence(nb.start, nb.nbr, nb.r, fv, state.vol, state.kind, shepard, self._full, wet)
        return (divr < self.surface_limit) & (state.kind == 0)

    def solve(self, state, nb, fv, gw, div, vstar, dt, acc, surface):
        """Pressure (into state.p) and the corrected velocity for v*; returns (v, info)."""
        fluid = state.kind == 0
        unknown = fluid & ~surface
        row_of = np.full(len(state), -1, dtype=np.int64)
        row_of[unknown] = np.arange(int(unknown.sum()))
        rows, indptr, indices, data = _assemble(nb.start, nb.nbr, fv, state.vol, state.kind, row_of, self.kappa)
        rhs = -state.vol[rows] * self.rho / dt * div[rows]
        rhs += _boundary_terms(rows, nb.start, nb.nbr, nb.dx, fv, state.vol, state.kind, vstar, state.normal, acc, dt, self.rho, self.kappa, state.gradp)
        p = np.zeros(len(state))
        iterations, residual = 0, 0.0
        if len(rows):
            neumann = not surface.any()
            if neumann:
                rhs -= rhs.mean()
            a = sp.csr_matrix((data, indices, indptr), shape=(len(rows), len(rows)))
            x, iterations, residual = self._pcg(a, rhs, state.p[rows])
            if neumann:
                x -= x.mean()
            p[rows] = x
        state.p = p
        v, state.gradp = _correct(nb.start, nb.nbr, nb.dx, gw, state.vol, state.kind, p, vstar, state.normal, acc, dt, self.rho)
        return v, ProjectionInfo(iterations, residual, int(surface.sum()))

    def _pcg(self, a, b, x0):
        norm_b = np.linalg.norm(b)
        if norm_b == 0.0:
            return np.zeros_like(b), 0, 0.0
        jacobi = sp.diags(1.0 / a.diagonal())
        count = [0]

        def tick(_):
            count[0] += 1

        x, status = spla.cg(a, b, x0=x0, rtol=self.tolerance, atol=0.0, maxiter=self.max_iterations, M=jacobi, callback=tick)
        residual = float(np.linalg.norm(b - a @ x) / norm_b)
        if status > 0:
            raise SolverDiverged(
                f"pressure PCG did not reach tolerance {self.tolerance:g} in {self.max_iterations} iterations "
                f"(relative residual {residual:.2e})"
            )
        return x, count[0], residual


class SolverDiverged(RuntimeError):
    """A linear solve failed: the run stops with this diagnosis."""
