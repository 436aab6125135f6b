"""A run from a scene to its output folder: ``runner`` (the run loop: frames, checkpoints and resume, progress,
the summary), ``io`` (atomic writes, the VTKHDF series, checkpoints), ``report`` (the run's page) and ``cli``
(the ``scc-sph`` command).

Layer: the top; imports any layer below.
"""
