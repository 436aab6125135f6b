"""Sparse symmetric positive-definite systems over particles: CSR pattern, Jacobi-PCG, and PCG on blocks.

Both the pressure equation (solver.projection) and the implicit viscous solve
(solver.viscosity) have one row per unknown particle and one column per unknown
neighbour, with the diagonal stored first in each row. The viscous solve has
three right-hand sides (the velocity components) for one matrix:
:func:`block_pcg` runs their Jacobi-PCG recurrences in lockstep, so that each
product A [x y z] reads the matrix once for the three, all within Numba.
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
    the arithmetic (10x on the 2-core machine; see benchmarks/README.md).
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
def _row_product(indptr, indices, data, x, out, i):
    """Row i of out = A x for the CSR matrix A and a block x of shape (n, k)."""
    k = x.shape[1]
    for c in range(k):
        out[i, c] = 0.0
    for e in range(indptr[i], indptr[i + 1]):
        j, v = indices[e], data[e]
        for c in range(k):
            out[i, c] += v * x[j, c]


@njit(cache=True, parallel=True)
def matmul(indptr, indices, data, x, out):
    """out = A x for the CSR matrix A and a block x of shape (n, k)."""
    for i in prange(indptr.shape[0] - 1):
        _row_product(indptr, indices, data, x, out, i)


CHUNKS = 64  # row blocks of the lockstep PCG's reductions: fixed, so that its sums do not depend on the thread count


@njit(cache=True, parallel=True)
def _product_dots(indptr, indices, data, p, q, bounds):
    """q = A p for the block p (n, k); returns p . q per column, summed block by block over ``bounds``."""
    k = p.shape[1]
    part = np.zeros((bounds.shape[0] - 1, k))
    for c in prange(bounds.shape[0] - 1):
        for i in range(bounds[c], bounds[c + 1]):
            _row_product(indptr, indices, data, p, q, i)
            for col in range(k):
                part[c, col] += p[i, col] * q[i, col]
    return part.sum(axis=0)


@njit(cache=True, parallel=True)
def _advance(x, r, p, q, inverse, alpha, bounds):
    """x += alpha p, r -= alpha q column by column; returns (|r|^2, r . M^-1 r) per column (M the diagonal),
    summed block by block over ``bounds``."""
    k = x.shape[1]
    rr, rz = np.zeros((bounds.shape[0] - 1, k)), np.zeros((bounds.shape[0] - 1, k))
    for b in prange(bounds.shape[0] - 1):
        for i in range(bounds[b], bounds[b + 1]):
            for c in range(k):
                x[i, c] += alpha[c] * p[i, c]
                r[i, c] -= alpha[c] * q[i, c]
                rr[b, c] += r[i, c] * r[i, c]
                rz[b, c] += r[i, c] * r[i, c] * inverse[i]
    return rr.sum(axis=0), rz.sum(axis=0)


@njit(cache=True, parallel=True)
def _direction(p, r, inverse, beta):
    """p = M^-1 r + beta p column by column."""
    for i in prange(p.shape[0]):
        for c in range(p.shape[1]):
            p[i, c] = r[i, c] * inverse[i] + beta[c] * p[i, c]


@njit(cache=True)
def block_pcg(indptr, indices, data, b, x, atol, max_iterations):
    """Jacobi-preconditioned CG on A x_c = b_c for the columns c of the blocks b, x (n, k), in lockstep, from x.

    A is the SPD CSR matrix (indptr, indices, data) with the diagonal first in
    each row. Column c stops when |b_c - A x_c| <= atol (the recursive
    residual, as scipy's cg tests it) or after ``max_iterations``; a stopped
    column is no longer updated, so that each column's iterates are those of CG
    on that column alone. The whole recurrence runs here, not from Python: on
    the viscous system of the paper-resolution Mix 1 run (about 1,000 lockstep
    iterations a step in its slow flow) a Python loop around the product left
    1.0 ms an iteration above the product's 2.3 ms on an idle machine, this
    0.55 ms (benchmarks/README.md). Returns (x, iterations per column).
    """
    n, k = b.shape
    inverse = np.empty(n)
    for i in range(n):
        inverse[i] = 1.0 / data[indptr[i]]
    bounds = np.linspace(0, n, min(CHUNKS, n) + 1).astype(np.int64)
    r = np.empty_like(b)
    matmul(indptr, indices, data, x, r)
    iterations = np.zeros(k, dtype=np.int64)
    active = np.zeros(k, dtype=np.bool_)
    rz = np.zeros(k)
    for c in range(k):
        norm = 0.0
        for i in range(n):
            r[i, c] = b[i, c] - r[i, c]
            norm += r[i, c] * r[i, c]
            rz[c] += r[i, c] * r[i, c] * inverse[i]
        active[c] = np.sqrt(norm) > atol
    if not active.any():
        return x, iterations
    p = np.zeros_like(b)
    _direction(p, r, inverse, np.zeros(k))
    q = np.empty_like(b)
    alpha, beta = np.zeros(k), np.zeros(k)
    while True:
        pq = _product_dots(indptr, indices, data, p, q, bounds)
        for c in range(k):
            alpha[c] = rz[c] / pq[c] if active[c] else 0.0
        rr, rz_new = _advance(x, r, p, q, inverse, alpha, bounds)
        for c in range(k):
            if active[c]:
                iterations[c] += 1
                active[c] = np.sqrt(rr[c]) > atol and iterations[c] < max_iterations
        if not active.any():
            return x, iterations
        for c in range(k):
            beta[c] = rz_new[c] / rz[c] if active[c] else 0.0
            if active[c]:
                rz[c] = rz_new[c]
        _direction(p, r, inverse, beta)


def converged(iterations, residual, tol, max_iterations):
    """Whether a PCG solve met tol: its true (recomputed) residual did, or it stopped
    on its recursive residual before max_iterations and the true one lies within
    ten times tol (the two drift apart by round-off in stiff systems: a solve that
    converged must not stop a run for a residual of 1.0000001 tol)."""
    return residual <= tol or (iterations < max_iterations and residual <= 10.0 * tol)
