"""SPH operators on the particle state: ``kernels`` (the cubic spline and its sums), ``neighbours`` (the cell-list
pair search), ``correction`` (the Bonet-Lok gradient correction, paper Eq. (4)) and ``ghost`` (the no-slip
ghost's extrapolation factor across a dummy wall).

Layer: imports solver.core only.
"""
