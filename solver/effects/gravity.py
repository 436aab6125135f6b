"""Gravity: a uniform body acceleration g (m/s^2) in the predictor, Eq. (6)."""
import numpy as np

from solver.effects import Effect, register
from solver.core.keys import Key, vec3


@register
class Gravity(Effect):
    """v* += g dt for every fluid particle."""

    name = "gravity"
    keys = (
        Key("gravity", "acceleration", vec3, [0.0, 0.0, -9.81], "m/s^2", "gravitational acceleration vector g"),
    )

    def __init__(self, scene, context):
        super().__init__(scene, context)
        self.body_acceleration = np.asarray(scene["gravity"]["acceleration"], dtype=np.float64)

    def accelerate(self, ctx, vstar, dt):
        vstar[ctx.fluid] += self.body_acceleration * dt
