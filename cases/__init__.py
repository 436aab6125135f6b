"""The case harness shared by the verification and validation layers.

Layer: below ``verification/`` and ``validation/``, above ``solver/``. It holds
:mod:`cases.framework` (a case file's discovery, its result rows and tolerances,
its report page and the layer's index, the ``python -m <layer>`` command line)
and :mod:`cases.sweep` (the case matrix: whole slump runs run once through Dask,
stored, resumed and reused, and their records under ``reports/validation/runs/``).
It may import the solver; it never imports ``verification`` or ``validation``.
"""
