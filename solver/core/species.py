"""What a fluid particle represents, read from its ``tag`` (solver.core.particles): named here once.

- the paste (the bulk continuum): tag 0;
- an aggregate of class i (i = 0, 1, ...: the i-th diameter of the scene's ``aggregates`` lists,
  solver.effects.aggregates): tag i + 1;
- an end of fibre j (solver.effects.fibres): tag FIBRE_TAG0 + j; a fibre's two ends share it.

Each predicate takes an array of tags and returns a boolean array of the same shape.
"""
import numpy as np

PASTE = 0
FIBRE_TAG0 = 1_000_000  # fibre j's two ends carry tag FIBRE_TAG0 + j


def is_paste(tag):
    """True where the particle is the bulk paste."""
    return np.asarray(tag) == PASTE


def is_aggregate(tag):
    """True where the particle is an aggregate of any class."""
    tag = np.asarray(tag)
    return (tag > PASTE) & (tag < FIBRE_TAG0)


def is_fibre_end(tag):
    """True where the particle is an end of a fibre."""
    return np.asarray(tag) >= FIBRE_TAG0


def aggregate_tag(i):
    """The tag of aggregate class i (0-based, the scene's list order)."""
    return i + 1


def fibre_tag(j):
    """The tag of fibre j's two ends (j an integer or an integer array)."""
    return FIBRE_TAG0 + j


def fibre_index(tag):
    """Fibre j of each fibre end's tag."""
    return np.asarray(tag) - FIBRE_TAG0
