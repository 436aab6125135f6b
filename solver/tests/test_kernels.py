"""Kernel, Eq. (16), and the corrected kernel and gradient, Eqs. (17)-(19).

Facts checked: the cubic spline integrates to one in 3D; the corrected kernel is
a partition of unity; the corrected gradient reproduces a linear field to
round-off on disordered particles, in the bulk, at a free surface and next to a
wall; without the gradient correction it does not (the correction is doing the
work); the ill-conditioned fallback triggers only on degenerate supports.
"""
import numpy as np
import pytest
from scipy import integrate

from solver.sph import correction, kernels, neighbours

H_RATIO = 1.3


def test_kernel_integrates_to_one():
    h = 0.7
    total, _ = integrate.quad(lambda r: 4 * np.pi * r * r * kernels.w(r, h), 0, 2 * h, points=[h])
    assert total == pytest.approx(1.0, abs=1e-12)


def test_kernel_support_and_derivative():
    h = 0.5
    assert kernels.w(2 * h * (1 + 1e-12), h) == 0.0 and kernels.f(2 * h * (1 + 1e-12), h) == 0.0
    # F = -W'/r: compare with a centred difference of W
    for r in (0.1, 0.3, 0.6, 0.9):
        dw = (kernels.w(r + 1e-7, h) - kernels.w(r - 1e-7, h)) / 2e-7
        assert kernels.f(r, h) == pytest.approx(-dw / r, rel=1e-6)


def test_lattice_sums_close_to_continuum():
    # A lattice with h = 1.3 r0 is a quadrature of the kernel integrals: 0.27 % low for
    # the kernel sum, 0.65 % for the moment that kappa renormalises; both within 1 %.
    assert kernels.lattice_sum(H_RATIO) == pytest.approx(1.0, rel=1e-2)
    assert kernels.lattice_moment(H_RATIO) == pytest.approx(3.0, rel=1e-2)


def _particle_set(seed, jitter):
    """Fluid block [0,1]^2 x [0, 0.6] with a free surface on top, a wall below z = 0."""
    dx = 0.1
    rng = np.random.default_rng(seed)
    ax = (np.arange(10) + 0.5) * dx
    fluid = np.array(np.meshgrid(ax, ax, (np.arange(6) + 0.5) * dx, indexing="ij")).reshape(3, -1).T
    fluid += rng.uniform(-jitter, jitter, fluid.shape) * dx
    wall = np.array(np.meshgrid(ax, ax, -(np.arange(4) + 0.5) * dx, indexing="ij")).reshape(3, -1).T
    x = np.vstack([fluid, wall])
    kind = np.r_[np.zeros(len(fluid), np.int8), np.ones(len(wall), np.int8)]
    return x, kind, dx


def _corrected(x, dx, correct=True):
    h = H_RATIO * dx
    nb = neighbours.find_pairs(x, h, x.min(0), x.max(0), (False, False, False))
    vol = np.full(len(x), dx**3)
    wv, fv = correction.kernel_values(nb.r, h)
    shepard, wt, gs, gw, fallback = correction.corrected_gradients(nb.start, nb.nbr, nb.dx, wv, fv, vol, kernels.w(0.0, h), 10.0, correct)
    return nb, vol, wt, gw, shepard, fallback, kernels.w(0.0, h)


@pytest.mark.parametrize("jitter", [0.0, 0.2])
def test_corrected_kernel_is_partition_of_unity(jitter):
    x, kind, dx = _particle_set(1, jitter)
    nb, vol, wt, gw, shepard, fallback, w0 = _corrected(x, dx)
    ones = correction.shepard_interpolate(nb.start, nb.nbr, wt, vol, w0, shepard, np.ones(len(x)))
    assert np.abs(ones - 1).max() < 1e-13


@pytest.mark.parametrize("jitter", [0.0, 0.2])
def test_corrected_gradient_reproduces_linear_field(jitter):
    x, kind, dx = _particle_set(2, jitter)
    c = np.array([0.7, -1.3, 2.1])
    phi = x @ c + 0.4
    nb, vol, wt, gw, shepard, fallback, w0 = _corrected(x, dx)
    grad = correction.gradient(nb.start, nb.nbr, gw, vol, phi)
    assert not fallback.any()
    fluid = kind == 0
    top = fluid & (x[:, 2] > 0.5 * dx * 10)  # free-surface layers
    near_wall = fluid & (x[:, 2] < 2 * dx)
    for mask in (fluid, top, near_wall):
        assert np.abs(grad[mask] - c).max() < 1e-10 * np.abs(c).max()


def test_uncorrected_gradient_fails_at_the_surface():
    # the reason for the correction: the plain (Shepard-only) gradient is wrong where the support is cut
    x, kind, dx = _particle_set(3, 0.2)
    c = np.array([0.0, 0.0, 1.0])
    nb, vol, wt, gw, shepard, fallback, w0 = _corrected(x, dx, correct=False)
    grad = correction.gradient(nb.start, nb.nbr, gw, vol, x @ c)
    top = (kind == 0) & (x[:, 2] > 0.55)
    assert np.abs(grad[top, 2] - 1.0).max() > 0.1


def test_fallback_on_degenerate_support():
    # particles on a line: the correction matrix is singular, the fallback keeps the Shepard gradient
    x = np.zeros((12, 3))
    x[:, 0] = np.arange(12) * 0.1
    nb, vol, wt, gw, shepard, fallback, w0 = _corrected(x, 0.1)
    assert fallback.all()
    grad = correction.gradient(nb.start, nb.nbr, gw, vol, np.ones(12))
    assert np.abs(grad).max() < 1e-12  # constants still have zero gradient


def test_fluid_divergence_of_linear_field_next_to_wall_and_surface():
    x, kind, dx = _particle_set(4, 0.2)
    a = np.array([[0.3, 1.0, -0.2], [0.5, -0.7, 0.1], [0.2, 0.4, 0.9]])
    v = x @ a.T
    h = H_RATIO * dx
    nb = neighbours.find_pairs(x, h, x.min(0), x.max(0), (False, False, False))
    vol = np.full(len(x), dx**3)
    wv, fv = correction.kernel_values(nb.r, h)
    _, _, gs, _, _ = correction.corrected_gradients(nb.start, nb.nbr, nb.dx, wv, fv, vol, kernels.w(0.0, h), 10.0, True)
    div = correction.fluid_divergence(nb.start, nb.nbr, nb.dx, gs, vol, kind, v, 10.0)
    assert np.abs(div[kind == 0] - np.trace(a)).max() < 1e-10
