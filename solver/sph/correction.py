"""Corrected kernel and corrected gradient: the mixed correction of Bonet & Lok (1999).

Paper Eqs. (17)-(19). For particle a with neighbours b (volumes V_b, m^3):

  kernel correction (Shepard):  S_a = sum_b V_b W_ab (self included),
                                W~_ab = W_ab / S_a, so that sum_b V_b W~_ab = 1;
  its gradient:                 grad W~_ab = (grad W_ab - W~_ab G_a) / S_a,
                                G_a = sum_b V_b grad W_ab;
  gradient correction:          M_a = sum_b V_b grad W~_ab (x) (x_b - x_a),
                                grad~ W~_ab = M_a^-1 grad W~_ab.

With these, the difference form grad(phi)_a = sum_b V_b (phi_b - phi_a) grad~ W~_ab
reproduces constant and linear fields exactly; because sum_b V_b grad W~_ab = 0 it
equals the paper's form sum_b V_b phi_b grad~ W~_ab.

Fallback. Where M_a is ill-conditioned (a splashed particle with few, nearly
coplanar neighbours), its inverse amplifies noise instead of removing the
truncation error. If the Frobenius condition number |M| |M^-1| / 3 exceeds
``max_condition`` (or M is singular) the gradient correction is dropped for that
particle (M_a^-1 := I) and only the kernel correction is kept: constants are
still differentiated to zero, linear fields are then reproduced only to first
order. In a tank at rest the condition number is at most 1.3, free-surface
edges and corners included; in thin sheets of a collapsing column it reaches
10^3 and more, and accepting such inverses (a threshold of 100) let pressure
spikes grow there. The default threshold is 10.
"""
import numpy as np
from numba import njit, prange

from solver.sph import kernels


@njit(cache=True, parallel=True)
def kernel_values(r, h):
    """W_ab (1/m^3) and F_ab = -W'(r)/r (1/m^5) for every pair."""
    m = r.shape[0]
    wv = np.empty(m)
    fv = np.empty(m)
    for k in prange(m):
        wv[k] = kernels.w(r[k], h)
        fv[k] = kernels.f(r[k], h)
    return wv, fv


@njit(cache=True, inline="always")
def _inverse3(a, out):
    """Inverse of a 3x3 matrix into ``out``; returns the determinant."""
    c00 = a[1, 1] * a[2, 2] - a[1, 2] * a[2, 1]
    c01 = a[1, 2] * a[2, 0] - a[1, 0] * a[2, 2]
    c02 = a[1, 0] * a[2, 1] - a[1, 1] * a[2, 0]
    det = a[0, 0] * c00 + a[0, 1] * c01 + a[0, 2] * c02
    if det == 0.0:
        return 0.0
    inv = 1.0 / det
    out[0, 0] = c00 * inv
    out[0, 1] = (a[0, 2] * a[2, 1] - a[0, 1] * a[2, 2]) * inv
    out[0, 2] = (a[0, 1] * a[1, 2] - a[0, 2] * a[1, 1]) * inv
    out[1, 0] = c01 * inv
    out[1, 1] = (a[0, 0] * a[2, 2] - a[0, 2] * a[2, 0]) * inv
    out[1, 2] = (a[0, 2] * a[1, 0] - a[0, 0] * a[1, 2]) * inv
    out[2, 0] = c02 * inv
    out[2, 1] = (a[0, 1] * a[2, 0] - a[0, 0] * a[2, 1]) * inv
    out[2, 2] = (a[0, 0] * a[1, 1] - a[0, 1] * a[1, 0]) * inv
    return det


@njit(cache=True, inline="always")
def _corrector(mat, inv, max_condition):
    """M^-1 into ``inv``; False (fallback) when M is singular or too ill-conditioned."""
    det = _inverse3(mat, inv)
    na = 0.0
    ni = 0.0
    for i in range(3):
        for j in range(3):
            na += mat[i, j] * mat[i, j]
            ni += inv[i, j] * inv[i, j]
    return det != 0.0 and np.sqrt(na * ni) / 3.0 <= max_condition


@njit(cache=True, parallel=True)
def corrected_gradients(start, nbr, dx, wv, fv, vol, w0, max_condition, correct):
    """Corrected gradient of the corrected kernel for every pair.

    Returns ``shepard`` (N,) the kernel sum S_a (dimensionless, 1 in a full
    support), ``wt`` (M,) the corrected kernel W~_ab (1/m^3), ``gs`` (M, 3) the
    kernel-corrected gradient grad W~_ab and ``gw`` (M, 3) the fully corrected
    grad~ W~_ab (1/m^4), and ``fallback`` (N,) True where the gradient
    correction was dropped. ``w0`` is W(0); ``correct`` False skips the gradient
    correction everywhere (plain Shepard-corrected gradient).
    """
    n = start.shape[0] - 1
    m = nbr.shape[0]
    shepard = np.empty(n)
    wt = np.empty(m)
    gw = np.empty((m, 3))
    gs = np.empty((m, 3))
    fallback = np.zeros(n, dtype=np.bool_)
    for a in prange(n):
        s = vol[a] * w0
        g = np.zeros(3)
        for k in range(start[a], start[a + 1]):
            b = nbr[k]
            s += vol[b] * wv[k]
            for d in range(3):
                g[d] -= vol[b] * fv[k] * dx[k, d]
        shepard[a] = s
        mat = np.zeros((3, 3))
        for k in range(start[a], start[a + 1]):
            b = nbr[k]
            wt[k] = wv[k] / s
            for d in range(3):
                gs[k, d] = (-fv[k] * dx[k, d] - wt[k] * g[d]) / s
                gw[k, d] = gs[k, d]
            for i in range(3):
                for j in range(3):
                    # x_b - x_a = -dx
                    mat[i, j] -= vol[b] * gw[k, i] * dx[k, j]
        if not correct:
            continue
        inv = np.zeros((3, 3))
        if not _corrector(mat, inv, max_condition):
            fallback[a] = True
            continue
        tmp = np.empty(3)
        for k in range(start[a], start[a + 1]):
            for i in range(3):
                tmp[i] = inv[i, 0] * gw[k, 0] + inv[i, 1] * gw[k, 1] + inv[i, 2] * gw[k, 2]
            for i in range(3):
                gw[k, i] = tmp[i]
    return shepard, wt, gs, gw, fallback


@njit(cache=True, parallel=True)
def gradient(start, nbr, gw, vol, phi):
    """Corrected gradient of a scalar, Eq. (19) in difference form (units of phi / m)."""
    n = start.shape[0] - 1
    out = np.zeros((n, 3))
    for a in prange(n):
        for k in range(start[a], start[a + 1]):
            b = nbr[k]
            dphi = vol[b] * (phi[b] - phi[a])
            for d in range(3):
                out[a, d] += dphi * gw[k, d]
    return out


@njit(cache=True, parallel=True)
def fluid_corrector(start, nbr, dx, gs, vol, kind, max_condition):
    """The gradient correction M^-1 of :func:`fluid_velocity_gradient`, rebuilt from fluid neighbours alone.

    Returns (inv, ok): M^-1 per particle (n, 3, 3) and whether it is used (n,),
    False where M is too ill-conditioned (M^-1 := I there) and on wall rows.
    It depends on the positions alone: a step that takes several gradients of
    one configuration (the viscous Picard iterates) builds it once.
    """
    n = start.shape[0] - 1
    inv = np.zeros((n, 3, 3))
    ok = np.zeros(n, dtype=np.bool_)
    for a in prange(n):
        if kind[a] != 0:
            continue
        mat = np.zeros((3, 3))
        for k in range(start[a], start[a + 1]):
            b = nbr[k]
            if kind[b] != 0:
                continue
            for i in range(3):
                for j in range(3):
                    mat[i, j] -= vol[b] * gs[k, i] * dx[k, j]
        ok[a] = _corrector(mat, inv[a], max_condition)
    return inv, ok


@njit(cache=True, parallel=True)
def fluid_gradient(start, nbr, gs, vol, kind, v, inv, ok):
    """G_ij = dv_i/dx_j over fluid neighbours (1/s), with the correction (inv, ok) of :func:`fluid_corrector`."""
    n = start.shape[0] - 1
    out = np.zeros((n, 3, 3))
    for a in prange(n):
        if kind[a] != 0:
            continue
        t = np.zeros((3, 3))
        for k in range(start[a], start[a + 1]):
            b = nbr[k]
            if kind[b] != 0:
                continue
            for i in range(3):
                dv = vol[b] * (v[b, i] - v[a, i])
                for j in range(3):
                    t[i, j] += dv * gs[k, j]
        if not ok[a]:
            out[a] = t
            continue
        # dv_i/dx_j = sum_b V_b (v_b - v_a)_i (M^-1 grad W~_ab)_j = sum_k t_ik M^-1_jk
        for i in range(3):
            for j in range(3):
                acc = 0.0
                for k in range(3):
                    acc += t[i, k] * inv[a, j, k]
                out[a, i, j] = acc
    return out


def fluid_velocity_gradient(start, nbr, dx, gs, vol, kind, v, max_condition):
    """Corrected velocity gradient G_ij = dv_i/dx_j over fluid neighbours only (1/s).

    Eq. (17) in difference form, with the gradient correction M^-1 rebuilt from
    the fluid neighbours alone (:func:`fluid_corrector`), so that linear fields
    are reproduced next to walls and the free surface as well. Walls do not
    enter: their effect on the normal velocity reaches the pressure equation as
    a boundary flux. (Letting wall neighbours carry v_a instead underestimates
    tangential derivatives next to a wall, and fluid sliding along it
    compresses unseen.) Where the fluid-only matrix is ill-conditioned,
    M^-1 := I as in :func:`corrected_gradients`. Rows of wall particles are zero.
    """
    inv, ok = fluid_corrector(start, nbr, dx, gs, vol, kind, max_condition)
    return fluid_gradient(start, nbr, gs, vol, kind, v, inv, ok)


def fluid_divergence(start, nbr, dx, gs, vol, kind, v, max_condition):
    """Corrected divergence, Eq. (18): the trace of :func:`fluid_velocity_gradient` (1/s)."""
    g = fluid_velocity_gradient(start, nbr, dx, gs, vol, kind, v, max_condition)
    return g[:, 0, 0] + g[:, 1, 1] + g[:, 2, 2]


@njit(cache=True, parallel=True)
def shepard_interpolate(start, nbr, wt, vol, w0, shepard, phi):
    """Corrected-kernel interpolation sum_b V_b phi_b W~_ab, Eq. (14) with W~ (self included)."""
    n = start.shape[0] - 1
    out = np.empty(n)
    for a in prange(n):
        acc = vol[a] * phi[a] * w0 / shepard[a]
        for k in range(start[a], start[a + 1]):
            acc += vol[nbr[k]] * phi[nbr[k]] * wt[k]
        out[a] = acc
    return out
