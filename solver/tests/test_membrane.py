"""The membrane (shallow-shelf) sheet, solver.sheet.membrane: the Newtonian thinning of a uniform slab and disk.

Setup: a layer 50 mm thick and 100 mm in half-width (radius) on a free-slip plate, rho = 2,400 kg/m^3,
eta = 1,000 Pa s, 200 cells on 0.4 m (2 mm). Reference: a uniform layer stretches uniformly and stays uniform;
the balance at its edge, h T = G h^2 / 2, gives h(t) = h0 / (1 + G h0 t / (k eta)), k = 8 for a plane slab
(Trouton's 4 eta of planar extension) and 6 for a disk (solver.sheet.membrane, "Closed forms"). Comparison:
the thickness at the middle at 0.5, 1 and 2 s. Verdict: within 0.1 % (slab) and 0.5 % (disk) at 2 s, where
the layer has thinned by 23 % and 28 %: the edge, a step of one cell, is the error (measured 0.07 % and
0.41 %); the volume set to zero ahead of the front below 1e-4 of the whole (measured 2e-5 and 4e-5).
"""
import numpy as np
import pytest

from solver.sheet import membrane
from solver.sheet.lubrication import Grid

TIMES = np.array([0.0, 0.5, 1.0, 2.0])


@pytest.mark.parametrize("geometry, bound", [("plane", 1e-3), ("axisymmetric", 5e-3)])
def test_a_newtonian_layer_thins_as_the_closed_form(geometry, bound):
    sheet = membrane.Sheet(2400.0, 1000.0, 0.0, 0.0, geometry=geometry)
    grid = Grid(0.4, 200)
    h0 = np.where(grid.centres < 0.1, 0.05, 0.0)
    sol = membrane.spread(h0, grid, sheet, TIMES)
    exact = membrane.uniform_thickness(TIMES, 0.05, sheet)
    assert np.abs(sol.h[1:, 0] / exact[1:] - 1.0).max() < bound
    assert np.allclose(sol.h[:, 10], sol.h[:, 0], rtol=1e-9)  # uniform: the middle and 20 mm out agree
    assert 0.0 <= sol.volume_error < 1e-4


def test_the_closed_forms_stop_where_the_yield_stress_holds_the_thrust():
    """h_s = 2 sqrt(3) tau0 / G for a disk, 4 tau0 / G for a slab; the Bingham thinning tends to it and starts at h0."""
    disk = membrane.Sheet(2454.0, 9.77, 200.0)
    slab = membrane.Sheet(2454.0, 9.77, 200.0, geometry="plane")
    assert membrane.stop_thickness(disk) == pytest.approx(2.0 * np.sqrt(3.0) * 200.0 / (2454.0 * 9.81))
    assert membrane.stop_thickness(slab) == pytest.approx(4.0 * 200.0 / (2454.0 * 9.81))
    assert membrane.uniform_thickness(0.0, 0.05, disk) == pytest.approx(0.05)
    assert membrane.uniform_thickness(100.0, 0.05, disk) == pytest.approx(membrane.stop_thickness(disk), rel=1e-9)
