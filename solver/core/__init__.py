"""The vocabulary of the solver: what every layer shares and nothing depends on.

``errors`` (the exceptions whose message is the diagnosis), ``keys`` (the scene-key types), ``species`` (what a
particle's tag says it is: paste, aggregate class, fibre end), ``particles`` (the flat particle state),
``geometry`` (lattices, shapes, regions), ``rheology`` (the Bingham, Papanastasiou and Herschel-Bulkley laws),
``allocator`` (large arrays that are not faulted in twice).

Layer: the bottom. Imports numpy, numba and scipy, and within the solver only solver.core.
"""
