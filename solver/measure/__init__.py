"""Measurements of a state: ``slump`` (EN 12350-8's spread, t500, the front and the stop rule) and
``statistics`` (aggregate and fibre distributions along sections, segregation, the tests of section 9), and
``recorder``, the protocol by which a scene template declares what a run records (the slump recorder is one).

Layer: imports solver.core only.
"""
