"""A smoothed-aggregation AMG V-cycle on blocks of right-hand sides: the preconditioner of solver.sparse.block_pcg.

The hierarchy (aggregates, smoothed prolongators P, R = P^T, Galerkin
operators) is pyamg's; its application is here, in Numba, on blocks (n, k):
the implicit viscous solve (solver.viscosity) preconditions its three
velocity components together, each sparse product and each Gauss-Seidel
sweep reading a matrix entry once for the three columns.
"""
import numpy as np
import scipy.linalg
import scipy.sparse as sp
from numba import njit, prange

from .sparse import matmul

COARSE_SOLVER = "pinv"  # pyamg's default: a dense pseudo-inverse of the coarsest level (a few rows)


@njit(cache=True)
def gauss_seidel(indptr, indices, data, x, b, backward):
    """One Gauss-Seidel sweep on A x = b for a block (n, k), in place: x_i = (b_i - sum_j!=i a_ij x_j) / a_ii.

    Forward (rows in order) or backward; serial, as the sweep is. The same
    update as pyamg's gauss_seidel, column by column.
    """
    n, k = x.shape
    acc = np.empty(k)
    for step in range(n):
        i = n - 1 - step if backward else step
        diag = 0.0
        for c in range(k):
            acc[c] = b[i, c]
        for p in range(indptr[i], indptr[i + 1]):
            j = indices[p]
            if j == i:
                diag += data[p]
            else:
                for c in range(k):
                    acc[c] -= data[p] * x[j, c]
        if diag != 0.0:
            for c in range(k):
                x[i, c] = acc[c] / diag


@njit(cache=True, parallel=True)
def _residual(indptr, indices, data, x, b, out):
    """out = b - A x for blocks (n, k)."""
    k = x.shape[1]
    for i in prange(indptr.shape[0] - 1):
        for c in range(k):
            out[i, c] = b[i, c]
        for p in range(indptr[i], indptr[i + 1]):
            j, v = indices[p], data[p]
            for c in range(k):
                out[i, c] -= v * x[j, c]


def _csr(m):
    m = sp.csr_matrix(m)
    return m.indptr, m.indices, m.data


class Hierarchy:
    """pyamg's smoothed-aggregation hierarchy of an SPD CSR matrix, applied as a V-cycle on blocks.

    One forward Gauss-Seidel sweep before the coarse correction and one
    backward after keep the V-cycle symmetric (CG needs that) at half the
    fine-level sweeps of pyamg's default symmetric pre- and post-smoothing: on
    Mix 1 at 23,581 particles 16 % more iterations, 11 % less time
    (benchmarks/README.md). The coarsest level is solved by its dense
    pseudo-inverse, as pyamg's ``pinv`` coarse solver does.
    """

    def __init__(self, a):
        import pyamg

        self.pyamg = pyamg.smoothed_aggregation_solver(
            a, symmetry="symmetric", presmoother=("gauss_seidel", {"sweep": "forward"}),
            postsmoother=("gauss_seidel", {"sweep": "backward"}), coarse_solver=COARSE_SOLVER)
        levels = self.pyamg.levels
        self.transfers = [(_csr(lv.P), _csr(lv.R)) for lv in levels[:-1]]
        self._operators(a)

    def _operators(self, a):
        levels = self.pyamg.levels
        self.operators = [_csr(a)] + [_csr(lv.A) for lv in levels[1:]]
        self.coarse_inverse = scipy.linalg.pinv(levels[-1].A.toarray())

    def regalerkin(self, a):
        """Put the matrix ``a`` (same rows and pattern as the one built on) on the fine level.

        The aggregates and the smoothed prolongators P (R = P^T) are kept; the
        coarse operators are redone, A_l+1 = R_l A_l P_l, and with them the
        coarsest level's pseudo-inverse. The V-cycle stays symmetric positive
        definite for ``a``, so CG may use it. Within a step the Picard iterates
        change only the viscosities: a hierarchy reused whole preconditions the
        later iterates by the first iterate's matrix, and their solves took 2 to 3
        times the iterations of a fresh hierarchy (Mix 1, 23,581 particles, at
        0.6 s: 4-5, 8-11 and 12-15 per component); redone here they take what a
        fresh one takes, at a fifth of its setup cost.
        """
        levels = self.pyamg.levels
        levels[0].A = a
        for fine, coarse in zip(levels[:-1], levels[1:]):
            coarse.A = (fine.R @ fine.A @ fine.P).tocsr()
        self._operators(a)

    def v_cycle(self, b, level=0):
        """One V-cycle on A x = b from x = 0 for a block b (n, k): the preconditioner."""
        if level == len(self.operators) - 1:
            return self.coarse_inverse @ b
        a = self.operators[level]
        (p_indptr, p_indices, p_data), (r_indptr, r_indices, r_data) = self.transfers[level]
        x = np.zeros_like(b)
        gauss_seidel(*a, x, b, False)
        residual = np.empty_like(b)
        _residual(*a, x, b, residual)
        coarse_b = np.empty((len(r_indptr) - 1, b.shape[1]))
        matmul(r_indptr, r_indices, r_data, residual, coarse_b)
        correction = np.empty_like(b)
        matmul(p_indptr, p_indices, p_data, self.v_cycle(coarse_b, level + 1), correction)
        x += correction
        gauss_seidel(*a, x, b, True)
        return x
