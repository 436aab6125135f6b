"""The errors the solver raises on a user's mistake or a failed run, each with a message that is the diagnosis.

A leaf module: every layer raises these, so they import nothing.
"""


class SceneError(ValueError):
    """A scene value that is not allowed; the message names key, value and rule."""


class BlowUp(RuntimeError):
    """The state stopped being physical; the message is the diagnosis."""


class SolverDiverged(RuntimeError):
    """A linear solve failed: the run stops with this diagnosis."""
