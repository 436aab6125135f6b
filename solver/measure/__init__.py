"""Measurements of a state: ``slump`` (EN 12350-8's spread, t500, the front and the stop rule) and
``statistics`` (aggregate and fibre distributions along sections, segregation, the tests of section 9).

Layer: imports solver.core only.
"""
