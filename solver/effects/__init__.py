"""Physics effects: the registry from which a scene's ``effects`` list is composed.

An effect is one class with one job. The step calls, for each declared effect
and in the declared order, ``accelerate(ctx, vstar, dt)`` in the predictor
(Eq. (6)), ``correct_velocity(ctx, v, dt)`` on the projected velocity before
the position update (an implicit solve that must see the pressure),
``correct_positions(ctx, dt)`` after the position update (Eq. (12))
and ``dt_limit(ctx)`` when choosing the time step; after the projection, before
the velocity corrections, ``viscous_wall(ctx)``: a wall condition of the viscous
operator for this step (wall friction), which the step hands to the viscous
effect as ``ctx.viscous_wall`` (at most one declared effect provides one); before the first step, on
the generated particles of a new run, ``populate(state, rng)`` (particles that
represent something other than the bulk: aggregates, fibre ends); and
``accept(ctx, dt)`` at the end of the step, where an effect that iterates a
constraint through the whole step (the paper's fibre penalty, section 8) may
ask for the step again from its start; ``body_acceleration``
is the uniform acceleration it applies everywhere (gravity), which the wall
condition of the pressure equation needs. Undeclared effects are never
constructed, so they cost nothing; an effect owns the scene keys of its table.

Adding an effect means one file in this package with one ``@register``-ed class: :func:`registry` imports every
module of the package (those whose name starts with an underscore excepted), so nothing else is edited.

Layer: effects import solver.core, solver.sph and solver.linalg, never each other, the step or anything above.
"""

import numpy as np

from solver.core.errors import SceneError
from solver.core.plugins import import_modules

REGISTRY = {}


def register(cls):
    """Class decorator: make an effect available to scenes under ``cls.name``."""
    if cls.name in REGISTRY and REGISTRY[cls.name] is not cls:
        raise ValueError(f'two effects are named "{cls.name}": {REGISTRY[cls.name].__module__} and {cls.__module__}')
    REGISTRY[cls.name] = cls
    return cls


def registry():
    """Name -> effect class of every effect of this package, by name."""
    import_modules(__path__, __name__)
    return dict(sorted(REGISTRY.items()))


def require_last(effects, name, hook, what):
    """Refuse an ``effects`` list in which an effect that overrides Effect.<hook> comes after ``name``.

    ``what`` says what such an effect does and why ``name`` must act after it (the error's end).
    """
    known = registry()
    for other in effects[effects.index(name) + 1:]:
        if getattr(known[other], hook) is not getattr(Effect, hook):
            listed = "[" + ", ".join(f'"{e}"' for e in effects) + "]"
            raise SceneError(f'effects = {listed}: "{name}" must come after "{other}", which also {what}')


class Effect:
    """Base class: an effect that does nothing (subclasses override what they use)."""

    name = ""
    keys = ()  # scene keys (solver.scene.Key) of the effect's own table

    def __init__(self, scene, context):
        self.scene = scene
        self.last_info = {}  # per-step figures the run records (solver iterations, yielded fraction)

    body_acceleration = np.zeros(3)

    def accelerate(self, ctx, vstar, dt):
        """Add this effect's velocity increment over dt to the fluid rows of vstar (m/s)."""

    def correct_velocity(self, ctx, v, dt):
        """Act on the velocity after the projection (Eq. (11)), in place on the fluid rows of v (m/s)."""

    def correct_positions(self, ctx, dt):
        """Move fluid positions after Eq. (12) (in place on ctx.state.x)."""

    def populate(self, state, rng):
        """Change the generated particles of a new run (tags, volumes, inserted particles), in place on
        :class:`solver.core.particles.Particles`; ``rng`` is the run's numpy Generator (``resolution.seed``)."""

    def accept(self, ctx, dt):
        """Keep the step just taken (True), or take it again from its start (False) with what this
        effect changed for the next attempt; an effect that never accepts must stop the run itself."""
        return True

    def dt_limit(self, ctx):
        """Largest stable time step this effect allows (s)."""
        return np.inf

    def viscous_wall(self, ctx):
        """This step's wall condition of the viscous operator, or None: an object with ``rates(mu)`` (the drag rates
        along and across the wall, its normal and velocity per particle for the viscosities mu) and
        ``decay(v, mu, dt)`` (the slip's exact decay over dt, in place on v), as solver.effects.friction.WallSlip.
        Called after the projection (the wall contact known); the viscous effect couples it into its solve."""
        return None
