"""Sparse symmetric positive-definite systems over particles: CSR pattern, Jacobi-PCG, and PCG on blocks.

Both the pressure equation (solver.step.projection) and the implicit viscous solve
(solver.effects.viscosity) have one row per unknown particle and one column per unknown
neighbour, with the diagonal stored first in each row. The viscous solve has
three right-hand sides (the velocity components) for one matrix:
:func:`block_pcg` runs their Jacobi-PCG recurrences in lockstep, so that each
product A [x y z] reads the matrix once for the three, all within Numba. A
friction wall adds a 3 x 3 block per row: :func:`coupled_pcg` solves the
components as one system where it couples them (a normal off the axes), and
:func:`shifted_block_pcg` in lockstep with a diagonal per component where it
does not (the plate: 28 % fewer iterations on the late Mix 1 sheet,
benchmarks/journal/2026-12-25-plate-components-apart.md).
"""
import numpy as np
from numba import njit, prange


@njit(cache=True, parallel=True)
def csr_pattern(start, nbr, row_of):
    """Rows (the particle of each row) and indptr of the CSR matrix over the unknowns.

    ``row_of[a]`` is the row of particle a, or -1 if it is not an unknown. Row i
    holds its diagonal and one entry per unknown neighbour.
    """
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
    return rows, indptr


@njit(cache=True, parallel=True)
def _matvec(indptr, indices, data, x, out):
    for i in prange(indptr.shape[0] - 1):
        acc = 0.0
        for k in range(indptr[i], indptr[i + 1]):
            acc += data[k] * x[indices[k]]
        out[i] = acc


@njit(cache=True)
def _dot(a, b):
    # Serial on purpose: a parallel region per dot product costs more than the
    # arithmetic at these sizes, and far more when the cores are oversubscribed.
    acc = 0.0
    for i in range(a.shape[0]):
        acc += a[i] * b[i]
    return acc


@njit(cache=True)
def pcg(indptr, indices, data, b, x, tol, max_iterations, norm_ref=0.0):
    """Jacobi-preconditioned conjugate gradients for the SPD CSR matrix A, from x.

    Stops when |b - A x| <= tol norm_ref, norm_ref being |b| unless given (a
    system that is one component of a vector problem measures its residual
    against the norm of the whole vector: a component whose right-hand side is
    round-off cannot reach a residual relative to itself). Returns (x,
    iterations, residual / norm_ref), the residual being recomputed from x at
    the end (x = 0 when b = 0). Written in Numba rather than
    calling scipy.sparse.linalg.cg: the vectors here are short (tens of
    thousands), and the BLAS threading behind numpy's dot products cost more than
    the arithmetic (10x on the 2-core machine; see benchmarks/journal/2026-12-14-where-the-time-goes.md).
    """
    n = b.shape[0]
    norm_b = np.sqrt(_dot(b, b))
    if norm_b == 0.0:
        x[:] = 0.0
        return x, 0, 0.0
    if norm_ref > 0.0:
        norm_b = norm_ref
    inv_diag = np.empty(n)
    for i in range(n):
        inv_diag[i] = 1.0 / data[indptr[i]]  # the diagonal is stored first in each row
    r = np.empty(n)
    _matvec(indptr, indices, data, x, r)
    for i in range(n):
        r[i] = b[i] - r[i]
    z = r * inv_diag
    p = z.copy()
    q = np.empty(n)
    rz = _dot(r, z)
    it = 0
    while np.sqrt(_dot(r, r)) > tol * norm_b and it < max_iterations:
        _matvec(indptr, indices, data, p, q)
        alpha = rz / _dot(p, q)
        for i in range(n):
            x[i] += alpha * p[i]
            r[i] -= alpha * q[i]
            z[i] = r[i] * inv_diag[i]
        rz_new = _dot(r, z)
        beta = rz_new / rz
        rz = rz_new
        for i in range(n):
            p[i] = z[i] + beta * p[i]
        it += 1
    _matvec(indptr, indices, data, x, q)
    res = 0.0
    for i in range(n):
        res += (b[i] - q[i]) ** 2
    return x, it, np.sqrt(res) / norm_b


@njit(cache=True, inline="always")
def _row_product(indptr, indices, data, x, i):
    """Row i of A x for the CSR matrix A and a block x of shape (n, 3): its three sums.

    Summed in three local scalars, which stay in registers; summed into out[i, c]
    instead, each entry stored and reloaded the three sums (Numba cannot rule out
    that out and x overlap), and the product took twice the time for the same
    bits (benchmarks/journal/2026-12-18-lockstep-product-registers.md, "The lockstep product in registers").
    """
    s0 = s1 = s2 = 0.0
    for e in range(indptr[i], indptr[i + 1]):
        j, v = indices[e], data[e]
        s0 += v * x[j, 0]
        s1 += v * x[j, 1]
        s2 += v * x[j, 2]
    return s0, s1, s2


@njit(cache=True, parallel=True)
def matmul(indptr, indices, data, x, out):
    """out = A x for the CSR matrix A and a block x of shape (n, 3)."""
    for i in prange(indptr.shape[0] - 1):
        out[i, 0], out[i, 1], out[i, 2] = _row_product(indptr, indices, data, x, i)


CHUNKS = 64  # row blocks of the lockstep PCG's reductions: fixed, so that its sums do not depend on the thread count


@njit(cache=True)
def block_pcg(indptr, indices, data, b, x, atol, max_iterations):
    """Jacobi-preconditioned CG on A x_c = b_c for the three columns c of the blocks b, x (n, 3), in lockstep, from x.

    A is the SPD CSR matrix (indptr, indices, data) with the diagonal first in
    each row. Column c stops when |b_c - A x_c| <= atol (the recursive
    residual, as scipy's cg tests it) or after ``max_iterations``; a stopped
    column is no longer updated, so that each column's iterates are those of CG
    on that column alone: :func:`shifted_block_pcg` with no shift. The whole recurrence runs in Numba, not Python: on
    the viscous system of the paper-resolution Mix 1 run (about 1,000 lockstep
    iterations a step in its slow flow) a Python loop around the product left
    1.0 ms an iteration above the product's 2.3 ms on an idle machine, this
    0.55 ms (benchmarks/journal/2026-12-17-lockstep-pcg-numba.md). Returns (x, iterations per column).
    """
    if b.shape[1] != 3:
        raise ValueError("block_pcg solves three columns (the velocity components)")
    return shifted_block_pcg(indptr, indices, data, np.zeros_like(b), b, x, atol, max_iterations)


def converged(iterations, residual, tol, max_iterations):
    """Whether a PCG solve met tol: its true (recomputed) residual did, or it stopped
    on its recursive residual before max_iterations and the true one lies within
    ten times tol (the two drift apart by round-off in stiff systems: a solve that
    converged must not stop a run for a residual of 1.0000001 tol)."""
    return residual <= tol or (iterations < max_iterations and residual <= 10.0 * tol)


@njit(cache=True, parallel=True)
def _coupled_product(indptr, indices, data, weight, normal_weight, normal, p, q, bounds):
    """q = A p + (W_t (I - n n) + W_n n n) p per row for the block p (n, 3); returns p . q summed over rows and columns,
    block by block.

    ``weight``, ``normal_weight`` (n,) and ``normal`` (n, 3): the block w_i (I - n_i n_i) + w_n,i n_i n_i added to row
    i's diagonal."""
    part = np.zeros(bounds.shape[0] - 1)
    for c in prange(bounds.shape[0] - 1):
        acc = 0.0
        for i in range(bounds[c], bounds[c + 1]):
            q0, q1, q2 = _row_product(indptr, indices, data, p, i)
            w = weight[i]
            if w != 0.0 or normal_weight[i] != 0.0:
                n0, n1, n2 = normal[i, 0], normal[i, 1], normal[i, 2]
                pn = (normal_weight[i] - w) * (n0 * p[i, 0] + n1 * p[i, 1] + n2 * p[i, 2])
                q0 += w * p[i, 0] + n0 * pn
                q1 += w * p[i, 1] + n1 * pn
                q2 += w * p[i, 2] + n2 * pn
            q[i, 0], q[i, 1], q[i, 2] = q0, q1, q2
            acc += p[i, 0] * q0 + p[i, 1] * q1 + p[i, 2] * q2
        part[c] = acc
    return part.sum()


@njit(cache=True, parallel=True)
def _coupled_advance(x, r, p, q, inverse, alpha, bounds):
    """x += alpha p, r -= alpha q (one alpha for the three columns); returns (|r|^2, r . M^-1 r) over the whole block."""
    rr, rz = np.zeros(bounds.shape[0] - 1), np.zeros(bounds.shape[0] - 1)
    for b in prange(bounds.shape[0] - 1):
        s_rr = s_rz = 0.0
        for i in range(bounds[b], bounds[b + 1]):
            for c in range(3):
                x[i, c] += alpha * p[i, c]
                rc = r[i, c] - alpha * q[i, c]
                r[i, c] = rc
                s_rr += rc * rc
                s_rz += rc * rc * inverse[i, c]
        rr[b], rz[b] = s_rr, s_rz
    return rr.sum(), rz.sum()


@njit(cache=True, parallel=True)
def _coupled_direction(p, r, inverse, beta):
    """p = M^-1 r + beta p (one beta for the three columns)."""
    for i in prange(p.shape[0]):
        for c in range(3):
            p[i, c] = r[i, c] * inverse[i, c] + beta * p[i, c]


@njit(cache=True)
def coupled_pcg(indptr, indices, data, weight, normal_weight, normal, b, x, atol, max_iterations):
    """Jacobi-PCG on (A + W_t (I - n n) + W_n n n) x = b, the three columns of the blocks b, x (n, 3) one coupled
    system, from x.

    A is the SPD CSR matrix (diagonal first in each row) acting on each column
    alike; row i also carries the block w_i (I - n_i n_i) + w_n,i n_i n_i, n_i a
    unit vector and w_i, w_n,i >= 0 (``weight``, ``normal_weight``, ``normal``):
    a friction wall (solver.effects.friction), which resists the slip along it by its
    traction and the motion across it as an impermeable wall, and so couples
    the columns wherever n is not along an axis. The preconditioner is the
    diagonal of the whole operator, A_ii + w_i (1 - n_ic^2) + w_n,i n_ic^2.
    Stops when the whole residual |b - (A + W) x| <= atol or after
    ``max_iterations``. Returns (x, iterations per column): the one count, three
    times, so that the sum is the column products done as in :func:`block_pcg`.
    """
    n = b.shape[0]
    inverse = np.empty((n, 3))
    for i in range(n):
        for c in range(3):
            nc2 = normal[i, c] * normal[i, c]
            inverse[i, c] = 1.0 / (data[indptr[i]] + weight[i] * (1.0 - nc2) + normal_weight[i] * nc2)
    bounds = np.linspace(0, n, min(CHUNKS, n) + 1).astype(np.int64)
    r = np.empty_like(b)
    _coupled_product(indptr, indices, data, weight, normal_weight, normal, x, r, bounds)
    rr, rz = 0.0, 0.0
    for i in range(n):
        for c in range(3):
            r[i, c] = b[i, c] - r[i, c]
            rr += r[i, c] * r[i, c]
            rz += r[i, c] * r[i, c] * inverse[i, c]
    iterations = np.zeros(3, dtype=np.int64)
    if np.sqrt(rr) <= atol:
        return x, iterations
    p = np.empty_like(b)
    for i in range(n):
        for c in range(3):
            p[i, c] = r[i, c] * inverse[i, c]
    q = np.empty_like(b)
    it = 0
    while True:
        pq = _coupled_product(indptr, indices, data, weight, normal_weight, normal, p, q, bounds)
        rr, rz_new = _coupled_advance(x, r, p, q, inverse, rz / pq, bounds)
        it += 1
        if np.sqrt(rr) <= atol or it >= max_iterations:
            break
        beta = rz_new / rz
        rz = rz_new
        _coupled_direction(p, r, inverse, beta)
    iterations[:] = it
    return x, iterations


@njit(cache=True)
def coupled_matmul(indptr, indices, data, weight, normal_weight, normal, x, out):
    """out = A x + (W_t (I - n n) + W_n n n) x for the block x (n, 3) (the operator of :func:`coupled_pcg`)."""
    bounds = np.linspace(0, x.shape[0], min(CHUNKS, x.shape[0]) + 1).astype(np.int64)
    _coupled_product(indptr, indices, data, weight, normal_weight, normal, x, out, bounds)


@njit(cache=True, parallel=True)
def _product_dots(indptr, indices, data, shift, p, q, bounds):
    """q = (A + S) p for the block p (n, 3), S the per-column diagonal ``shift`` (n, 3); returns p . q per column."""
    part = np.zeros((bounds.shape[0] - 1, 3))
    for c in prange(bounds.shape[0] - 1):
        d0 = d1 = d2 = 0.0
        for i in range(bounds[c], bounds[c + 1]):
            q0, q1, q2 = _row_product(indptr, indices, data, p, i)
            q0 += shift[i, 0] * p[i, 0]
            q1 += shift[i, 1] * p[i, 1]
            q2 += shift[i, 2] * p[i, 2]
            q[i, 0], q[i, 1], q[i, 2] = q0, q1, q2
            d0 += p[i, 0] * q0
            d1 += p[i, 1] * q1
            d2 += p[i, 2] * q2
        part[c, 0], part[c, 1], part[c, 2] = d0, d1, d2
    return part.sum(axis=0)


@njit(cache=True, parallel=True)
def _advance(x, r, p, q, inverse, alpha, bounds):
    """x += alpha p, r -= alpha q column by column (n, 3); returns (|r|^2, r . M^-1 r) per column, M the diagonal of
    each column's operator (``inverse`` (n, 3)), summed block by block over ``bounds`` (in local scalars, as in
    _row_product)."""
    rr, rz = np.zeros((bounds.shape[0] - 1, 3)), np.zeros((bounds.shape[0] - 1, 3))
    for b in prange(bounds.shape[0] - 1):
        rr0 = rr1 = rr2 = rz0 = rz1 = rz2 = 0.0
        for i in range(bounds[b], bounds[b + 1]):
            x[i, 0] += alpha[0] * p[i, 0]
            x[i, 1] += alpha[1] * p[i, 1]
            x[i, 2] += alpha[2] * p[i, 2]
            r0 = r[i, 0] - alpha[0] * q[i, 0]
            r1 = r[i, 1] - alpha[1] * q[i, 1]
            r2 = r[i, 2] - alpha[2] * q[i, 2]
            r[i, 0], r[i, 1], r[i, 2] = r0, r1, r2
            rr0 += r0 * r0
            rr1 += r1 * r1
            rr2 += r2 * r2
            rz0 += r0 * r0 * inverse[i, 0]
            rz1 += r1 * r1 * inverse[i, 1]
            rz2 += r2 * r2 * inverse[i, 2]
        rr[b, 0], rr[b, 1], rr[b, 2] = rr0, rr1, rr2
        rz[b, 0], rz[b, 1], rz[b, 2] = rz0, rz1, rz2
    return rr.sum(axis=0), rz.sum(axis=0)


@njit(cache=True, parallel=True)
def _direction(p, r, inverse, beta):
    """p = M^-1 r + beta p column by column, M's diagonal per column."""
    for i in prange(p.shape[0]):
        for c in range(3):
            p[i, c] = r[i, c] * inverse[i, c] + beta[c] * p[i, c]


@njit(cache=True)
def shifted_block_pcg(indptr, indices, data, shift, b, x, atol, max_iterations):
    """Jacobi-PCG on (A + S_c) x_c = b_c for the three columns c of the blocks b, x (n, 3), in lockstep, from x.

    As :func:`block_pcg`, with a diagonal S_c of its own for each column (``shift`` (n, 3), >= 0): a friction wall's
    block w (I - n n) + w_n n n where every normal n lies along an axis, so that the columns do not couple
    (the plate once the cone has gone). Each column stops on its own residual, |b_c - (A + S_c) x_c| <= atol, or
    after ``max_iterations``. Returns (x, iterations per column).
    """
    n = b.shape[0]
    inverse = np.empty((n, 3))
    for i in range(n):
        for c in range(3):
            inverse[i, c] = 1.0 / (data[indptr[i]] + shift[i, c])
    bounds = np.linspace(0, n, min(CHUNKS, n) + 1).astype(np.int64)
    r = np.empty_like(b)
    q = np.empty_like(b)
    p = np.zeros_like(b)
    _product_dots(indptr, indices, data, shift, x, r, bounds)
    iterations = np.zeros(3, dtype=np.int64)
    active = np.zeros(3, dtype=np.bool_)
    rz = np.zeros(3)
    for c in range(3):
        norm = 0.0
        for i in range(n):
            r[i, c] = b[i, c] - r[i, c]
            norm += r[i, c] * r[i, c]
            rz[c] += r[i, c] * r[i, c] * inverse[i, c]
        active[c] = np.sqrt(norm) > atol
    if not active.any():
        return x, iterations
    _direction(p, r, inverse, np.zeros(3))
    alpha, beta = np.zeros(3), np.zeros(3)
    while True:
        pq = _product_dots(indptr, indices, data, shift, p, q, bounds)
        for c in range(3):
            alpha[c] = rz[c] / pq[c] if active[c] else 0.0
        rr, rz_new = _advance(x, r, p, q, inverse, alpha, bounds)
        for c in range(3):
            if active[c]:
                iterations[c] += 1
                active[c] = np.sqrt(rr[c]) > atol and iterations[c] < max_iterations
        if not active.any():
            return x, iterations
        for c in range(3):
            beta[c] = rz_new[c] / rz[c] if active[c] else 0.0
            if active[c]:
                rz[c] = rz_new[c]
        _direction(p, r, inverse, beta)
