"""An axisymmetric Bingham or Herschel-Bulkley film on a plate in the lubrication limit: h(r, t) by finite volumes, implicit in time.

The model (Liu & Mei 1989; Balmforth, Craster, Rust & Sassi 2006). A film of thickness h << its radius, density
rho, plastic viscosity eta and yield stress tau0 spreads under its own weight G = rho g on a no-slip plate, its
surface free of traction (at this order the pressure is hydrostatic, p = G (h - z), and the shear stress vanishes
at the surface). With the downhill slope s = -dh/dr, the shear stress at height z is G s (h - z): the material
yields in a layer of depth Y = max(h - tau0 / (G |s|), 0) next to the plate and rides as a plug above it. The
radial flux per unit circumference and the conservation of volume are

    q = sign(s) G |s| Y^2 (3 h - Y) / (6 eta),        dh/dt + (1/r) d(r q)/dr = 0,

which for tau0 = 0 (Y = h) is the Newtonian film's q = G s h^3 / (3 eta). A Herschel-Bulkley film,
tau = tau0 + K gamma_dot^n (``Film.flow_index`` n, ``plastic_viscosity`` the consistency K), shears at
((G |s| (Y - z)) / K)^(1/n) in the same layer:

    q = sign(s) (G |s| / K)^(1/n) n / (n + 1) Y^((n + 1) / n) (h - Y + Y (n + 1) / (2 n + 1)),

Bingham's at n = 1; for tau0 = 0 a power-law film, whose release spreads as t^(n / (3 n + 5))
(:func:`powerlaw_front`). On the paper's friction plate
(a traction c u_b against the base's slip u_b, solver.effects.friction) the base carries the film's whole
weight gradient, c u_b = G s h, and the film slides on it as well: q gains u_b h = G s h^2 / c. A plug
(Y = 0) then slides as the porous-medium equation dh/dt = (G / (3 c)) lap(h^3), whose point release is
Barenblatt's (:func:`sliding_front`), and never stops: the slip law has no threshold. On a no-slip plate
(c infinite) flow stops wherever G |s| h <= tau0:
the final state of a slump is the critical "pancake", G h |dh/dr| = tau0, h = sqrt(2 tau0 (R - r) / G), whose
radius for a volume V is Roussel & Coussot's (2005) R = (225 G V^2 / (128 pi^2 tau0))^(1/5) (:func:`pancake_radius`).

Discretisation. Cells of width dr on 0 < r < r_max, h at their centres; the flux at a face from the two cells'
mean thickness and the slope between them (second order where h is smooth), none through the axis or the outer
wall; the method of lines integrated by scipy's BDF with the tridiagonal Jacobian's pattern (the film's
diffusivity G h^3 / (3 eta) makes an explicit step of dr^2 3 eta / (G h^3) impractically small: 1e-7 s for a
0.3 m column at dr = 1 mm). The front is where the film ends, extrapolated from the cells behind it
(:func:`front`).

What it neglects: inertia and the vertical structure beyond the film assumption (the slope and the aspect ratio
h / R must be small); in a slump it holds once the sheet is thin, not during the lift.
Verified by verification/case_thin_sheet.py.
"""
import math
from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp
from scipy.sparse import diags

G_EARTH = 9.81  # m/s^2
FRONT_FRACTION = 0.2  # the cells that place the front (:func:`front`): at least this fraction of the largest thickness


@dataclass(frozen=True)
class Film:
    """The material of the film, density (kg/m^3), plastic viscosity (Pa s), yield stress (Pa; 0: Newtonian), and its
    plate's friction coefficient (Pa s/m; inf: no-slip)."""

    density: float
    plastic_viscosity: float  # Pa s^n: the consistency K of a Herschel-Bulkley film (flow_index n), eta where n = 1
    yield_stress: float = 0.0
    friction: float = math.inf  # Pa s/m: the plate's traction per unit slip, c; inf a no-slip plate
    gravity: float = G_EARTH
    flow_index: float = 1.0  # n of tau = tau0 + K gamma_dot^n (1: Bingham)

    @property
    def weight(self):
        """G = rho g (N/m^3)."""
        return self.density * self.gravity

    @property
    def front_power(self):
        """p such that h^p vanishes linearly at the front (:func:`front`): n + 2 for a power-law film on a no-slip
        plate (h^(n+2) ~ R^(n+1) - r^(n+1), :func:`powerlaw_front`), 2 where a yield stress holds the edge or the
        plate's slip carries it (the pancake, Barenblatt's plug)."""
        return self.flow_index + 2.0 if self.yield_stress == 0.0 and not math.isfinite(self.friction) else 2.0


@dataclass
class Grid:
    """``cells`` cells of equal width on 0 < r < ``r_max`` (m)."""

    r_max: float
    cells: int

    @property
    def dr(self):
        return self.r_max / self.cells

    @property
    def centres(self):
        return (np.arange(self.cells) + 0.5) * self.dr

    @property
    def faces(self):
        """The interior faces' radii (cells - 1 of them)."""
        return np.arange(1, self.cells) * self.dr


def face_flux(h, dr, film):
    """Flux q (m^2/s, per unit circumference) through each interior face of the cells' thicknesses ``h`` (m)."""
    hf = np.maximum(0.5 * (h[1:] + h[:-1]), 0.0)
    s = -(h[1:] - h[:-1]) / dr
    g, tau0, eta = film.weight, film.yield_stress, film.plastic_viscosity
    if tau0 > 0.0:
        # the yielded depth Y = h - tau0 / (G |s|), none where |s| h G <= tau0 (written so as never to divide by s)
        gs = g * np.abs(s)
        yields = gs * hf > tau0
        y = np.zeros_like(hf)
        y[yields] = hf[yields] - tau0 / gs[yields]
    else:
        y = hf
    n = film.flow_index
    if n == 1.0:
        q = g * s * y * y * (3.0 * hf - y) / (6.0 * eta)
    else:  # the sheared layer's rate ((G |s| (Y - z)) / K)^(1/n), integrated twice, and the plug above it
        q = (np.sign(s) * (g * np.abs(s) / eta) ** (1.0 / n) * n / (n + 1.0) * y ** ((n + 1.0) / n)
             * (y * (n + 1.0) / (2.0 * n + 1.0) + hf - y))
    if math.isfinite(film.friction):
        q += g * s * hf * hf / film.friction  # the base's slip u_b = G s h / c, carrying the whole film
    return q


def rate(h, grid, film):
    """dh/dt (m/s) per cell: minus the divergence of the flux, (1/r) d(r q)/dr, by cell."""
    r, dr = grid.centres, grid.dr
    rq = np.zeros(grid.cells + 1)
    rq[1:-1] = grid.faces * face_flux(h, dr, film)
    return -(rq[1:] - rq[:-1]) / (r * dr)


def volume(h, grid):
    """The film's volume (m^3): sum of 2 pi r h dr over the cells."""
    return float(2.0 * math.pi * (grid.centres * h).sum() * grid.dr)


def front(h, grid, power=2.0):
    """The film's front radius (m): h^power extrapolated linearly to zero from the centres of the last two cells
    thicker than FRONT_FRACTION of the largest thickness; the outer wall's face where the last cell is that thick.

    Exact where h^power vanishes linearly at the front (``Film.front_power``: 2 for a sliding plug and the stopped
    pancake, 3 for a Newtonian current on a no-slip plate). The front moves smoothly as h does: the thin cells ahead fill in turn, so a front read where they cross a
    fixed thickness moves by jerks, and the stop rule's speed over half a second scattered from 0.1 to 2 mm/s
    about a mean of 0.8 (the Mix 1 sheet from 9 s, 1-mm cells); read so, it falls smoothly.
    """
    c = FRONT_FRACTION * h.max()
    wet = np.nonzero(h > c)[0]
    if not len(wet):
        return 0.0
    k = wet[-1]
    if k == grid.cells - 1:
        return float(grid.r_max)
    if k == 0:
        return float(grid.dr)
    a, b = h[k - 1] ** power, h[k] ** power
    return float(min((k + 0.5) * grid.dr + b * grid.dr / max(a - b, 1e-300), grid.r_max))


@dataclass
class Solution:
    times: np.ndarray  # s
    h: np.ndarray  # (times, cells) m
    grid: Grid
    steps: int  # the integrator's steps
    film: Film = None

    def fronts(self):
        power = self.film.front_power if self.film is not None else 2.0
        return np.array([front(h, self.grid, power) for h in self.h])


def spread(h0, grid, film, times, rtol=1e-6):
    """Integrate the film from the thicknesses ``h0`` (m, per cell) at times[0] to each of ``times`` (s)."""
    n = grid.cells
    pattern = diags([1.0, 1.0, 1.0], [-1, 0, 1], shape=(n, n))
    scale = max(float(np.max(h0)), 1e-12)
    sol = solve_ivp(lambda t, h: rate(h, grid, film), (times[0], times[-1]), np.asarray(h0, float), method="BDF",
                    t_eval=times, jac_sparsity=pattern, rtol=rtol, atol=1e-9 * scale)
    if sol.status != 0:
        raise RuntimeError(f"the film's integration failed: {sol.message}")
    return Solution(np.asarray(sol.t), sol.y.T.copy(), grid, int(sol.nfev), film)


# Closed forms

ETA_N = (1024.0 / (81.0 * math.pi**3)) ** 0.125  # Huppert's (1982) front constant for an axisymmetric current


def huppert_front(t, vol, film):
    """The Newtonian current's front (m) at time t (s) from a point release of volume ``vol`` (m^3) at t = 0:
    r_N = eta_N (G V^3 t / (3 eta))^(1/8)."""
    return ETA_N * (film.weight * vol**3 * t / (3.0 * film.plastic_viscosity)) ** 0.125


def huppert_profile(r, t, vol, film):
    """The similarity solution h = h_0 (1 - r^2 / r_N^2)^(1/3), h_0 = 4 V / (3 pi r_N^2) (m), at radii ``r`` (m)."""
    rn = huppert_front(t, vol, film)
    h0 = 4.0 * vol / (3.0 * math.pi * rn * rn)
    return h0 * np.cbrt(np.clip(1.0 - (np.asarray(r) / rn) ** 2, 0.0, None))


def _powerlaw_c(t, film):
    """c of the power-law current's profile h^(n+2) = (n+2)/(n+1) c^n (R^(n+1) - r^(n+1)) at time t (s)."""
    n = film.flow_index
    return n / (3.0 * n + 5.0) * (2.0 * n + 1.0) / (n * t) * (film.plastic_viscosity / film.weight) ** (1.0 / n)


def powerlaw_front(t, vol, film):
    """The front (m) at time t (s) of a power-law current (tau0 = 0, index n, consistency K) of volume ``vol`` (m^3)
    released at a point at t = 0. Its depth-averaged speed is the similarity's, u = alpha r / t with
    alpha = n / (3 n + 5), so q = alpha r h / t; with the power-law flux this integrates to
    h^(n+2) = (n + 2) / (n + 1) c^n (R^(n+1) - r^(n+1)), c = alpha (2 n + 1) / (n t) (K / G)^(1/n), and the volume
    V = 2 pi ((n + 2) / (n + 1) c^n)^(1/(n+2)) R^((3 n + 5) / (n + 2)) B(2 / (n + 1), (n + 3) / (n + 2)) / (n + 1)
    gives R. At n = 1 it is Huppert's (:func:`huppert_front`)."""
    from scipy.special import beta

    n = film.flow_index
    integral = beta(2.0 / (n + 1.0), (n + 3.0) / (n + 2.0)) / (n + 1.0)
    coefficient = 2.0 * math.pi * ((n + 2.0) / (n + 1.0) * _powerlaw_c(t, film) ** n) ** (1.0 / (n + 2.0)) * integral
    return (vol / coefficient) ** ((n + 2.0) / (3.0 * n + 5.0))


def powerlaw_profile(r, t, vol, film):
    """The power-law current's h (m) at radii ``r`` (m) and time t (s) (:func:`powerlaw_front`)."""
    n = film.flow_index
    big_r = powerlaw_front(t, vol, film)
    inside = np.clip(big_r ** (n + 1.0) - np.asarray(r, float) ** (n + 1.0), 0.0, None)
    return ((n + 2.0) / (n + 1.0) * _powerlaw_c(t, film) ** n * inside) ** (1.0 / (n + 2.0))


def pancake_radius(vol, film):
    """Roussel & Coussot's (2005) final radius (m) of a yield-stress film of volume ``vol`` on a no-slip plate."""
    return (225.0 * film.weight * vol * vol / (128.0 * math.pi**2 * film.yield_stress)) ** 0.2


def pancake_profile(r, vol, film):
    """The critical film h = sqrt(2 tau0 (R - r) / G) (m) at radii ``r`` (m), R the pancake's radius."""
    big_r = pancake_radius(vol, film)
    return np.sqrt(2.0 * film.yield_stress * np.clip(big_r - np.asarray(r), 0.0, None) / film.weight)


def sliding_front(t, vol, film):
    """The front (m) at time t (s) of a plug of volume ``vol`` (m^3) released at a point at t = 0 sliding on a plate of
    friction c: Barenblatt's solution of dh/dt = D lap(h^3), D = G / (3 c), r_N = sqrt(18 C) (D t)^(1/6),
    C = (V / (12 pi))^(2/3)."""
    c = (vol / (12.0 * math.pi)) ** (2.0 / 3.0)
    return math.sqrt(18.0 * c) * (film.weight * t / (3.0 * film.friction)) ** (1.0 / 6.0)


def sliding_profile(r, t, vol, film):
    """Barenblatt's sliding plug h = (D t)^(-1/3) sqrt(C - r^2 (D t)^(-1/3) / 18) (m) at radii ``r`` (m)."""
    c = (vol / (12.0 * math.pi)) ** (2.0 / 3.0)
    s = film.weight * t / (3.0 * film.friction)
    return s ** (-1.0 / 3.0) * np.sqrt(np.clip(c - np.asarray(r) ** 2 * s ** (-1.0 / 3.0) / 18.0, 0.0, None))
