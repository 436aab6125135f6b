"""Linear algebra the step needs: ``sparse`` (CSR patterns, products and the PCG solvers, one and three
components in lockstep) and ``blas`` (numpy's and scipy's BLAS held to one thread while Numba runs the loops).

Layer: imports solver.core only.
"""
