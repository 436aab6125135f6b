"""A sliding viscoplastic sheet with its membrane stresses (the shallow-shelf equations): h(r, t) and u(r, t).

The model. A sheet thin against its radius slides on a plate that resists its slip u with a traction c u
(``Sheet.friction``, Pa s/m; 0 a free-slip plate) and deforms as a plug: its radial speed u does not vary
over the depth, and the surface is free of traction. At this order sigma_zz = -G (h - z) (G = rho g), so the
pressure is p = G (h - z) + tau_zz, and with the deviatoric stress tau = 2 mu d of the stretching
d = diag(du/dr, u/r, -(du/dr + u/r)) the depth-integrated radial balance and the volume are

    (1/r) d(r h T_rr)/dr - h T_tt / r - c u = G h dh/dr,      dh/dt + (1/r) d(r h u)/dr = 0,
    T_rr = 2 tau_rr + tau_tt,   T_tt = 2 tau_tt + tau_rr,

the "resistive" stresses of the shallow-shelf approximation (MacAyeal 1989 for ice shelves; Balmforth and
co-workers for viscoplastic sheets). mu = eta + tau0 / (gamma_dot^2 + delta^2)^(1/2), gamma_dot = (2 d:d)^(1/2):
Bingham, regularised by the rate ``Sheet.rate_floor`` delta (1/s). A plane sheet (``geometry = "plane"``,
uniform along y, x from its middle) has tau_yy = 0: T_xx = 4 mu du/dx, no hoop term, gamma_dot = 2 |du/dx|.

What it is beside solver.sheet.lubrication. The lubrication film's pressure is hydrostatic and its plug carries
no stress in the plane: it is the sheet under the paper's free surface (P = 0 there, the normal viscous stress
left unbalanced). This sheet is the traction-free one: the normal viscous stress is balanced at the surface,
and a plug stretched at yield resists the weight's thrust with about tau0 over its depth, so that a yield
stress stops it at a finite thickness even where the plate's friction has no threshold.

Closed forms (:func:`uniform_thickness`, :func:`stop_thickness`). A disk or slab of uniform thickness on a
free-slip plate stretches uniformly, u = a r, and stays uniform; the balance at its edge, h T_rr = G h^2 / 2
(the thrust of the hydrostatic part against the resistive stress), sets a. Axisymmetric: gamma_dot =
12^(1/2) a, T_rr = 6 eta a + 3^(1/2) tau0, dh/dt = -2 a h; plane: gamma_dot = 2 a, T_xx = 4 eta a + 2 tau0,
dh/dt = -a h. Both are dh/dt = -(G / (k eta)) h (h - h_s), k = 6 (axisymmetric) or 8 (plane), with the stop
thickness h_s = 2 3^(1/2) tau0 / G (axisymmetric) or 4 tau0 / G (plane):

    h(t) = h_s / (1 - (1 - h_s / h0) exp(-G h_s t / (k eta))),     Newtonian (h_s = 0): h0 / (1 + G h0 t / (k eta)).

Discretisation. h at the centres of cells of width dr (solver.sheet.lubrication.Grid), u on their faces (zero
on the axis and at the outer wall); the strain rates and stresses per cell from the two faces' speeds, the
balance per face, a tridiagonal system for u given mu. Faces between two dry cells (h below ``DRY``) carry
no speed. A time step is implicit in h with mu, the faces' thickness and its upwind side lagged, Picard-
iterated to a relative change of ``PICARD_TOLERANCE`` in u: the cells' volume,
h_new - dt Div(r h_up u_new) = h_old, and the faces' balance, M u_new = G h_face D h_new, solved together as
one sparse system (scipy's direct solver). Volume is
conserved by the finite-volume form (to round-off, but for the thicknesses below ``DRY`` that a step leaves
ahead of the front, set to zero and counted in :attr:`Solution.volume_error`).
Status. The Newtonian sheet meets its closed forms (solver/tests/test_membrane.py: the thickness of a
5 cm slab after 2 s within 0.1 %, of a disk within 0.5 %, on 2-mm cells). The Bingham sheet is not yet
usable: the Picard iteration of the secant viscosity contracts by tau0 / tau an iterate, near one at yield,
and stalls at its limit there, so that the stop thickness comes out between 33.9 and 38.1 mm against the
closed form's 34.0 mm for a plane slab (eta = 10 Pa s, tau0 = 200 Pa), depending on the grid (100-400
cells) and the regularisation (1e-6 or 1e-3 1/s), the failing the 3D solver's viscous iteration shows on the
creeping sheet (benchmarks/creeping_flow.md). A Newton iteration on the coupled step (its Jacobian banded)
is the next step; until then nothing in the solver uses this module.
"""
import math
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from scipy.linalg import solve_banded

from solver.sheet.lubrication import G_EARTH, Grid

DRY = 1e-6  # m: a cell thinner than this holds no sheet (set to zero after each step, counted as volume lost)
FRICTION_FLOOR = 1e-6  # Pa s/m: the least friction of a wet face, so that a patch cut off from the axis on a
# free-slip plate has a determined speed (against a membrane stiffness of order mu h / dr^2, 1e3-1e9 Pa s/m)
PICARD_TOLERANCE = 1e-4  # a step's iteration stops when u changes by less than this times its largest value
PICARD_LIMIT = 60  # iterations of a step at most (the last kept)
STEP_CHANGE = 0.02  # a step changes the largest thickness by about this fraction (the step's control)


@dataclass(frozen=True)
class Sheet:
    """The material and plate of the sheet: density (kg/m^3), plastic viscosity (Pa s), yield stress (Pa), the plate's
    friction coefficient c (Pa s/m; 0 free slip), gravity (m/s^2), ``geometry`` "axisymmetric" or "plane", and the
    regularisation rate of the Bingham viscosity (1/s)."""

    density: float
    plastic_viscosity: float
    yield_stress: float = 0.0
    friction: float = 0.0
    gravity: float = G_EARTH
    geometry: str = "axisymmetric"
    rate_floor: float = 1e-6

    def __post_init__(self):
        if self.geometry not in ("axisymmetric", "plane"):
            raise ValueError(f'Sheet.geometry = "{self.geometry}": "axisymmetric" or "plane"')

    @property
    def weight(self):
        """G = rho g (N/m^3)."""
        return self.density * self.gravity

    @property
    def plane(self):
        return self.geometry == "plane"


def _cell_rates(u, grid, sheet):
    """Per cell: du/dr, u/r (zero for a plane sheet) and gamma_dot (1/s) of the face speeds u (cells + 1 of them)."""
    ur = (u[1:] - u[:-1]) / grid.dr
    if sheet.plane:
        return ur, np.zeros_like(ur), 2.0 * np.abs(ur)
    uor = 0.5 * (u[1:] + u[:-1]) / grid.centres
    return ur, uor, np.sqrt(2.0 * (ur**2 + uor**2 + (ur + uor) ** 2))


def viscosity(u, grid, sheet):
    """mu per cell (Pa s) of the face speeds u (m/s)."""
    _, _, rate = _cell_rates(u, grid, sheet)
    return sheet.plastic_viscosity + sheet.yield_stress / np.sqrt(rate**2 + sheet.rate_floor**2)


def _balance(h, mu, grid, sheet):
    """The banded matrix (3, faces) of the faces' balance in the interior faces' speeds, for thicknesses h and mu
    per cell; dry faces' rows are u = 0. Also the mask of wet faces."""
    n, dr = grid.cells, grid.dr
    r = grid.centres
    rf = grid.faces
    # per cell i (faces i and i + 1): T_rr = A u_i + B u_i+1, T_tt = C u_i + D u_i+1
    if sheet.plane:
        a, b = -4.0 * mu / dr, 4.0 * mu / dr
        c_, d_ = np.zeros(n), np.zeros(n)
        rc, rfs = np.ones(n), np.ones(n - 1)
    else:
        a, b = mu * (-4.0 / dr + 1.0 / r), mu * (4.0 / dr + 1.0 / r)
        c_, d_ = mu * (2.0 / r - 2.0 / dr), mu * (2.0 / r + 2.0 / dr)
        rc, rfs = r, rf
    i = np.arange(1, n)  # face j = i: cells j - 1 (inner) and j (outer)
    hin, hout = h[i - 1], h[i]
    hoop = 0.0 if sheet.plane else 0.5
    inv = 1.0 / (rfs * dr)
    upper = rc[i] * hout * b[i] * inv - hoop * hout * d_[i] / rfs  # on u_j+1
    diag = (rc[i] * hout * a[i] - rc[i - 1] * hin * b[i - 1]) * inv - hoop * (hin * d_[i - 1] + hout * c_[i]) / rfs \
        - max(sheet.friction, FRICTION_FLOOR)
    lower = -rc[i - 1] * hin * a[i - 1] * inv - hoop * hin * c_[i - 1] / rfs  # on u_j-1
    wet = np.maximum(hin, hout) > DRY
    upper, diag, lower = np.where(wet, upper, 0.0), np.where(wet, diag, 1.0), np.where(wet, lower, 0.0)
    band = np.zeros((3, n - 1))
    band[0, 1:] = upper[:-1]
    band[1] = diag
    band[2, :-1] = lower[1:]
    return band, wet


def speeds(h, u, grid, sheet):
    """The face speeds (m/s, cells + 1 of them, zero on the axis and the wall) of the thicknesses h, Picard-iterated
    from u; returns (u, iterations)."""
    g = sheet.weight
    hf = 0.5 * (h[1:] + h[:-1])
    load = g * hf * (h[1:] - h[:-1]) / grid.dr
    for k in range(PICARD_LIMIT):
        band, wet = _balance(h, viscosity(u, grid, sheet), grid, sheet)
        new = np.zeros_like(u)
        new[1:-1] = solve_banded((1, 1), band, np.where(wet, load, 0.0))
        change = np.abs(new - u).max()
        u = new
        if change <= PICARD_TOLERANCE * max(np.abs(u).max(), 1e-12):
            break
    return u, k + 1


def _step(h, u, grid, sheet, dt):
    """One implicit step of dt (s) from h (m) with the speeds u (m/s) as the lagged state; returns (h, u, iterations).

    The cells' volume and the faces' balance as one sparse system in (h_new, u_new), with mu, the faces' thickness
    and the upwind side from the latest iterate."""
    n, dr, g = grid.cells, grid.dr, sheet.weight
    rf = np.ones(n + 1) if sheet.plane else np.arange(n + 1) * dr
    rc = np.ones(n) if sheet.plane else grid.centres
    # the divergence of the interior faces' fluxes per cell: face j (1..n-1) leaves cell j - 1 and enters cell j
    j = np.arange(1, n)
    grad = sp.diags([-np.ones(n - 1), np.ones(n - 1)], [0, 1], shape=(n - 1, n)) / dr
    h_new, iterations = h.copy(), 0
    for _ in range(PICARD_LIMIT):
        iterations += 1
        band, wet = _balance(h_new, viscosity(u, grid, sheet), grid, sheet)
        hf = 0.5 * (h_new[1:] + h_new[:-1])
        up = np.where(u[1:-1] >= 0.0, h_new[:-1], h_new[1:])  # the upwind side's thickness at each interior face
        flux = rf[1:-1] * up  # the face's r h_up: the flux is this times u
        div = sp.coo_matrix((np.concatenate([-flux / (rc[j - 1] * dr), flux / (rc[j] * dr)]),
                             (np.concatenate([j - 1, j]), np.concatenate([j - 1, j - 1]))), shape=(n, n - 1))
        balance = sp.diags([band[2, :-1], band[1], band[0, 1:]], [-1, 0, 1], shape=(n - 1, n - 1))
        load = sp.diags(np.where(wet, g * hf, 0.0)) @ grad
        system = sp.bmat([[sp.identity(n), -dt * div], [-load, balance]], format="csc")
        x = spla.spsolve(system, np.concatenate([h, np.zeros(n - 1)]))
        u_next = np.concatenate([[0.0], x[n:], [0.0]])
        change = np.abs(u_next - u).max()
        h_new, u = x[:n], u_next
        if change <= PICARD_TOLERANCE * max(np.abs(u).max(), 1e-12):
            break
    return h_new, u, iterations


def volume(h, grid, sheet):
    """The sheet's volume (m^3; per unit length in y for a plane sheet, over x > 0)."""
    if sheet.plane:
        return float(h.sum() * grid.dr)
    return float(2.0 * math.pi * (grid.centres * h).sum() * grid.dr)


@dataclass
class Solution:
    times: np.ndarray  # s
    h: np.ndarray  # (times, cells) m
    u: np.ndarray  # (times, cells + 1) m/s, on the faces
    grid: Grid
    steps: int
    iterations: int  # Picard iterations over all steps
    volume_error: float  # relative volume set to zero in the cells thinner than DRY


def spread(h0, grid, sheet, times, dt_max=1.0, dt_min=1e-6):
    """Step the sheet from the thicknesses ``h0`` (m, per cell) at times[0] to each of ``times`` (s)."""
    h = np.asarray(h0, float).copy()
    v0 = volume(h, grid, sheet)
    u, _ = speeds(h, np.zeros(grid.cells + 1), grid, sheet)
    t, dt, steps, iterations, lost = float(times[0]), dt_min, 0, 0, 0.0
    out_h, out_u = [h.copy()], [u.copy()]
    for target in times[1:]:
        while t < target - 1e-12:
            step = min(dt, target - t)
            h_new, u_new, its = _step(h, u, grid, sheet, step)
            iterations += its
            change = np.abs(h_new - h).max() / max(h.max(), 1e-12)
            if change > 2.0 * STEP_CHANGE and step > dt_min:
                dt = max(step / 2.0, dt_min)  # too large a change: again, shorter
                continue
            dry = h_new < DRY
            if dry.any():
                lost += volume(np.where(dry, h_new, 0.0), grid, sheet)
                h_new[dry] = 0.0
            h, u, t, steps = h_new, u_new, t + step, steps + 1
            dt = min(dt_max, max(dt_min, step * min(2.0, STEP_CHANGE / max(change, 1e-12))))
        out_h.append(h.copy())
        out_u.append(u.copy())
    return Solution(np.asarray(times, float), np.array(out_h), np.array(out_u), grid, steps, iterations, lost / v0)


# Closed forms: the uniform disk (or slab) on a free-slip plate


def _k(sheet):
    return 8.0 if sheet.plane else 6.0


def stop_thickness(sheet):
    """h_s (m): the uniform sheet's thickness at which its yield stress holds the weight's thrust."""
    return (4.0 if sheet.plane else 2.0 * math.sqrt(3.0)) * sheet.yield_stress / sheet.weight


def uniform_thickness(t, h0, sheet):
    """The thickness (m) of a uniform disk (slab) of thickness h0 (m) at t = 0, after t (s), on a free-slip plate."""
    g, eta, hs = sheet.weight, sheet.plastic_viscosity, stop_thickness(sheet)
    t = np.asarray(t, float)
    if hs == 0.0:
        return h0 / (1.0 + g * h0 * t / (_k(sheet) * eta))
    return hs / (1.0 - (1.0 - hs / h0) * np.exp(-g * hs * t / (_k(sheet) * eta)))
