"""The projection step (paper section 3): ``simulation`` (set-up of the particles from a resolved scene, the step
that composes the declared effects, the time step of Eq. (13)), ``projection`` (the pressure Poisson equation,
Eqs. (8)-(11), the free surface and the unilateral wall contact), ``boundaries`` (the dummy wall layers) and
``packing`` (evening out a generated fill's kernel sums).

Layer: imports solver.core, solver.sph, solver.linalg and solver.effects (the registry it composes from).
"""
