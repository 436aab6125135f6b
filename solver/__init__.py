"""scc-sph: an incompressible SPH solver for the flow of self-compacting concrete (SI units throughout).

The solver is layered; a package imports only from the layers listed before it:

1. ``core``: the vocabulary every layer shares: errors, scene-key types, particle species, the particle state,
   geometry, rheology, the page allocator. Imports nothing of the solver.
2. ``sph``: kernels, neighbour search, the Bonet-Lok correction, the no-slip ghost; ``linalg``: the sparse
   products and Krylov solvers, BLAS threads.
3. ``measure``: what a run measures of a state (the slump's spread, segregation statistics); ``sheet``: the
   depth-averaged model of a thin sheet on a plate (the slump's late flow), which no other layer imports.
4. ``effects``: the physics a scene declares (gravity, viscosity, wall friction, aggregates, fibres, shifting,
   velocity smoothing), one file each.
5. ``step``: the projection step that composes the declared effects: particle set-up, packing, walls, pressure.
6. ``scene``: scene files, their keys, and the templates (the slump-flow test).
7. ``run``: a run from a scene to its output folder: the run loop, output files, report, command line.
"""
