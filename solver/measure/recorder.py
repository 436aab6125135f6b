"""What a run records besides its frames: the protocol of a measurement that a scene template declares.

A scene template (solver.scene.templates) says what a run of its scenes measures by returning
:class:`Recorder` objects from ``Template.recorders(scene)``. The run (solver.run.runner) calls only the methods
below and knows nothing else of them: when a sample is due, what it records, what it adds to the summary, whether
it ends the run, its line in the progress output and its state in the checkpoint. A scene without a template
records nothing and pays nothing for it.
"""
import math

from solver.core.particles import FLUID


def fluid_positions(particles):
    """The fluid particles' positions (N, 3) m of a :class:`solver.core.particles.Particles`."""
    return particles.x[particles.kind == FLUID]


class Recorder:
    """A measurement the run records (the base does nothing; a subclass overrides what it uses).

    ``name`` is its entry in the checkpoint's metadata. ``detects_stop``: it can tell that the flow has stopped
    for good (``settled``), on which ``run.until_stopped`` ends a run.
    """

    name = ""
    detects_stop = False

    @property
    def settled(self):
        """The flow has stopped and stayed stopped: a run to the stop ends here."""
        return False

    @property
    def latest_start(self):
        """The latest simulated time (s) of a state that a run may go on from (another run's checkpoint,
        cases/sweep.py): inf, any, unless what the recorder does depends on seeing the run from earlier."""
        return math.inf

    @property
    def ends_by(self):
        """The simulated time (s) by which the recorder ends the run, where that is known beforehand (inf: not)."""
        return math.inf

    def next_due(self):
        """Simulated time (s) of the next sample; the run shortens its step to land on it (inf: none)."""
        return math.inf

    def measure(self, t, particles, dx):
        """Take a sample at time ``t`` (s) of the particles (solver.core.particles.Particles), spacing ``dx`` (m):
        at the start of a new run and after each step that reaches :meth:`next_due`."""

    def after_step(self, t, particles):
        """After every step (keep it cheap: a max over the particles)."""

    def ended(self):
        """Why the run is over before its end time (a sentence for the summary's diagnosis), or None."""
        return None

    def progress(self, until_stopped):
        """Text appended to the progress line (``until_stopped``: the run ends on :attr:`settled`)."""
        return ""

    def state(self):
        """JSON-ready state for the checkpoint."""
        return None

    def resume(self, state, particles, dx):
        """Continue from :meth:`state` of a checkpoint, with the checkpoint's particles and spacing ``dx`` (m)."""

    def summary(self):
        """Entries added to summary.json."""
        return {}
