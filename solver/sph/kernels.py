"""Cubic spline smoothing kernel, paper Eq. (16), normalised in three dimensions.

W(r, h) = c / h^3 * { 1 - 3/2 q^2 + 3/4 q^3       0 <= q <= 1
                    { 1/4 (2 - q)^3               1 <  q <= 2      q = r / h
                    { 0                           q > 2
with c = 1 / pi, so that the integral of W over R^3 is one. Units: W in 1/m^3,
r and h in m. The support radius is 2 h.

Besides W the solver needs F(r) = -(1/r) dW/dr >= 0 (1/m^5): the gradient of the
kernel at particle a with respect to x_a is grad_a W_ab = -F_ab (x_a - x_b), and
the SPH Laplacian (Morris et al. 1997) is written with F.
"""
import math

import numpy as np
from numba import njit

C3D = 1.0 / math.pi  # Eq. (16): normalisation constant c for d = 3
SUPPORT = 2.0  # support radius in units of h


@njit(cache=True, inline="always")
def w(r, h):
    """Kernel value W(r, h) in 1/m^3."""
    q = r / h
    s = C3D / (h * h * h)
    if q <= 1.0:
        return s * (1.0 - 1.5 * q * q + 0.75 * q * q * q)
    if q <= 2.0:
        t = 2.0 - q
        return s * 0.25 * t * t * t
    return 0.0


@njit(cache=True, inline="always")
def f(r, h):
    """F(r, h) = -(1/r) dW/dr in 1/m^5; finite at r = 0 (the limit is 3 c / h^5)."""
    q = r / h
    s = C3D / (h * h * h * h * h)
    if q <= 1.0:
        return s * (3.0 - 2.25 * q)
    if q <= 2.0:
        t = 2.0 - q
        return s * 0.75 * t * t / q
    return 0.0


def _lattice_radii(smoothing_ratio):
    """Distances (in r0) from a lattice site to every site of a simple-cubic lattice within reach."""
    n = int(math.ceil(SUPPORT * smoothing_ratio)) + 1
    idx = np.arange(-n, n + 1, dtype=np.float64)
    X, Y, Z = np.meshgrid(idx, idx, idx, indexing="ij")
    return np.sqrt(X * X + Y * Y + Z * Z).ravel()


def lattice_moment(smoothing_ratio):
    """Second moment sum_b V_b r_ab^2 F_ab of a full simple-cubic lattice (dimensionless).

    In the continuum this is exactly 3 (the dimension): integrating by parts,
    the integral of -r W'(r) over R^3 equals 3. On a lattice of spacing dx with
    h = smoothing_ratio * dx it deviates slightly; the Laplacian is renormalised
    with this number so that it is exact for quadratic fields on the lattice.
    """
    h = float(smoothing_ratio)
    return float(sum(ri * ri * f(ri, h) for ri in _lattice_radii(h) if ri > 0.0))


def lattice_f_sum(smoothing_ratio):
    """sum_b V_b F_ab over a full simple-cubic lattice, in units of 1/r0^2."""
    h = float(smoothing_ratio)
    return float(sum(f(ri, h) for ri in _lattice_radii(h) if ri > 0.0))


def lattice_sum(smoothing_ratio):
    """Kernel sum sum_b V_b W_ab of a full simple-cubic lattice (about 1)."""
    h = float(smoothing_ratio)
    return float(sum(w(ri, h) for ri in _lattice_radii(h)))


def half_space_sums(smoothing_ratio, depths):
    """Kernel sum of a half lattice of fluid, seen from a point ``depths`` (in r0) below its face.

    The fluid fills the lattice sites z = (k + 1/2) r0, k >= 0, with unit
    volumes; the point sits at z = -depth on a lattice column. This is the fluid
    kernel sum a wall particle at that depth has when the fluid above it is
    complete (used to tell wet wall particles from dry ones).
    """
    h = float(smoothing_ratio)
    n = int(math.ceil(SUPPORT * h)) + 1
    lateral = np.arange(-n, n + 1, dtype=np.float64)
    X, Y = np.meshgrid(lateral, lateral, indexing="ij")
    out = np.zeros(len(depths))
    for i, depth in enumerate(depths):
        for k in range(n + 1):
            z = k + 0.5 + depth
            r = np.sqrt(X * X + Y * Y + z * z).ravel()
            out[i] += sum(w(ri, h) for ri in r if ri < SUPPORT * h)
    return out
