"""Pressure Laplacian: a manufactured Poisson problem converges at second order.

Setup: P = sin(pi x) sin(pi y) sin(pi z) on the unit cube, nabla^2 P = -3 pi^2 P.
The unknowns are the lattice particles inside the cube; the particles of a shell
one kernel support thick outside it carry the exact P (Dirichlet). The matrix is
the one the projection assembles (solver.step.projection._assemble): the renormalised
Morris Laplacian, symmetric positive definite.
Reference: the exact P. Verdict: the relative L2 error falls at least at order
1.8 from r0 = 1/8 to 1/20 at fixed h / r0 = 1.3 (second order expected: the
kappa renormalisation makes the operator exact for quadratics on the lattice).
"""
import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from solver.sph import kernels, neighbours
from solver.sph.correction import kernel_values
from solver.step.projection import _assemble

H_RATIO = 1.3


def _solve(n):
    dx = 1.0 / n
    h = H_RATIO * dx
    m = int(np.ceil(2 * h / dx))
    ax = (np.arange(-m, n + m) + 0.5) * dx
    x = np.array(np.meshgrid(ax, ax, ax, indexing="ij")).reshape(3, -1).T
    inside = np.all((x > 0) & (x < 1), axis=1)
    exact = np.prod(np.sin(np.pi * x), axis=1)
    nb = neighbours.find_pairs(x, h, x.min(0), x.max(0), (False,) * 3)
    _, fv = kernel_values(nb.r, h)
    vol = np.full(len(x), dx**3)
    row_of = np.full(len(x), -1, dtype=np.int64)
    row_of[inside] = np.arange(inside.sum())
    kappa = 3.0 / kernels.lattice_moment(H_RATIO)
    kind = np.zeros(len(x), dtype=np.int8)
    rows, indptr, indices, data = _assemble(nb.start, nb.nbr, fv, vol, kind, row_of, kappa, np.zeros(len(x), bool), 0.0, np.zeros(len(nb.nbr), bool))
    a = sp.csr_matrix((data, indices, indptr), shape=(len(rows), len(rows)))
    # rows: -L P = -V f, plus the Dirichlet neighbours' known values
    rhs = vol[rows] * 3 * np.pi**2 * exact[rows]
    owner = np.repeat(np.arange(len(x)), nb.counts)
    dirichlet = inside[owner] & ~inside[nb.nbr]
    w = 2 * kappa * vol[owner[dirichlet]] * vol[nb.nbr[dirichlet]] * fv[dirichlet]
    np.add.at(rhs, row_of[owner[dirichlet]], w * exact[nb.nbr[dirichlet]])
    p = spla.spsolve(a.tocsc(), rhs)
    assert np.allclose((a - a.T).data, 0.0)  # symmetric
    err = p - exact[rows]
    return np.sqrt(np.mean(err**2) / np.mean(exact[rows] ** 2)), np.abs(err).max()


def test_manufactured_poisson_second_order():
    ns = [8, 12, 20]
    errors = [_solve(n)[0] for n in ns]
    order = np.polyfit(np.log(1.0 / np.array(ns)), np.log(errors), 1)[0]
    assert errors[0] > errors[1] > errors[2]
    assert order >= 1.8, (errors, order)  # measured: 7.5e-2, 3.1e-2, 1.0e-2, order 2.15
