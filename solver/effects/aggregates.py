"""Coarse aggregates as tagged particles of their own mass (paper section 7, Table 2).

The aggregates at least as large as the resolution are particles of their own;
the finer ones stay in the paste. A class k of spheres of diameter d_k,
density rho_k and volume fraction phi_k of the concrete's volume V has

    n_k = round(phi_k V / (pi d_k^3 / 6))                 particles,
    V_k = (pi d_k^3 / 6) rho_k / rho                      assigned volume each,

rho the density of the concrete (the continuum): a particle's assigned volume
is its mass over the continuum's density (section 5). The paste takes the
remaining particles and the remaining mass, so that mass and volume add up
exactly, whatever the rounding of the n_k:

    n_p = N - sum_k n_k,   V_p = (V - sum_k n_k V_k) / n_p,

which is (1 - sum_k phi_k) V rho_p / rho / n_p but for that rounding, with the
paste's density rho_p = (rho - sum_k phi_k rho_k) / (1 - sum_k phi_k).

For Mix 1 (N = 23,581, rho = 2454 kg/m^3; 10 mm and 8 mm limestone at
2800 kg/m^3, 15 % and 11 %) in the cone's volume pi H (R^2 + R r + r^2) / 3 =
5.4978e-3 m^3 this is Table 2: 19,750 paste particles of 195.79 mm^3 at
2332.4 kg/m^3, 1,575 of 597.42 mm^3 and 2,256 of 305.88 mm^3
(validation/case_table2.py). The paper's rounded 5.498e-3 m^3 would give the
paste 195.80 mm^3.

Which particles represent aggregates is drawn at random from the generated
fluid (``resolution.seed``); the i-th class of the scene's lists (i = 0, 1,
...) carries ``tag = i + 1``, the paste tag 0. Everything else about them is
the paste's (section 7: "the same continuum properties except for their
assigned volumes"): the same density in the momentum equation, so gravity and pressure
accelerate them as the paste, and any segregation can only come from how the
different volumes enter the kernel sums. The particles keep the positions of
the generation, so a particle of 2.6 times the paste's volume starts where a
paste particle would: the kernel sums Sum_b V_b W_ab start uneven (Mix 1 in the
ring fill: 8.3 % mean error against 0.34 % without aggregates), which packing
evens out before the run (solver/step/packing.py, ``resolution.packing``).

A class whose sphere is smaller than the resolution volume V / N cannot be
told apart from the paste (section 7: why the paper models only aggregates of
8 mm and more at 23,581 particles): the scene is refused and told how many
particles the class needs. A scene that does not declare the effect has no
aggregates and pays nothing.
"""
import math
from dataclasses import dataclass

import numpy as np

from solver.effects import Effect, register
from solver.core import species
from solver.core.particles import FLUID
from solver.core.keys import Key, ListOf, positive
from solver.core.errors import SceneError


@dataclass(frozen=True)
class ParticleClass:
    """One class of particles: diameter (m, None for the paste), density (kg/m^3), volume fraction (-),
    particle count and assigned volume per particle (m^3)."""

    diameter: float
    density: float
    volume_fraction: float
    particles: int
    assigned_volume: float


def classes(volume, particles, density, diameters, densities, fractions):
    """The paste and the aggregate classes for ``particles`` particles filling ``volume`` (m^3) of concrete
    of ``density`` (kg/m^3): a list whose first entry is the paste. Raises SceneError where the
    classes cannot be represented (the message names the key)."""
    if not len(diameters) == len(densities) == len(fractions):
        raise SceneError(f"aggregates.diameters, aggregates.densities, aggregates.volume_fractions: lists of "
                         f"{len(diameters)}, {len(densities)} and {len(fractions)} values; they must have one value per class")
    total = sum(fractions)
    if total >= 1.0:
        raise SceneError(f"aggregates.volume_fractions = {list(fractions)}: must add up to less than 1 (the paste takes the rest)")
    resolution = volume / particles
    out = []
    for i, (d, rho_k, phi) in enumerate(zip(diameters, densities, fractions)):
        sphere = math.pi * d**3 / 6.0
        if sphere < resolution:
            need = math.ceil(volume / sphere)
            raise SceneError(f"aggregates.diameters[{i}] = {d:g}: a sphere of this size ({sphere * 1e9:.4g} mm^3) is smaller "
                             f"than the resolution, {resolution * 1e9:.4g} mm^3 per particle at {particles} particles; "
                             f"it needs at least {need} particles (paper section 7)")
        out.append(ParticleClass(d, rho_k, phi, int(round(phi * volume / sphere)), sphere * rho_k / density))
    n_paste = particles - sum(c.particles for c in out)
    rho_paste = (density - sum(c.volume_fraction * c.density for c in out)) / (1.0 - total)
    if n_paste < 1 or rho_paste <= 0.0:
        raise SceneError(f"aggregates.volume_fractions = {list(fractions)}, aggregates.densities = {list(densities)}: "
                         f"leave {n_paste} paste particles of density {rho_paste:.5g} kg/m^3 (material.density = {density:g}); "
                         f"both must be positive")
    taken = sum(c.particles * c.assigned_volume for c in out)
    paste = ParticleClass(None, rho_paste, 1.0 - total, n_paste, (volume - taken) / n_paste)
    return [paste, *out]


@register
class Aggregates(Effect):
    """Coarse aggregate classes as tagged particles of their own assigned volume (Table 2)."""

    name = "aggregates"
    keys = (
        Key("aggregates", "diameters", ListOf(positive), [], "m", "aggregate classes modelled as particles of their own: sphere diameters (paper Table 2: 0.010, 0.008)"),
        Key("aggregates", "densities", ListOf(positive), [], "kg/m^3", "density of each class (Table 2: 2800)"),
        Key("aggregates", "volume_fractions", ListOf(positive), [], "-", "fraction of the concrete's volume of each class (Table 2: 0.15, 0.11)"),
    )

    def __init__(self, scene, context):
        super().__init__(scene, context)
        sec = scene["aggregates"]
        self.spec = (sec["diameters"], sec["densities"], sec["volume_fractions"])
        if not sec["diameters"]:
            raise SceneError('aggregates.diameters = []: the "aggregates" effect needs at least one class')
        self.density = scene["material"]["density"]
        self.classes = None

    def populate(self, state, rng):
        fluid = np.nonzero((state.kind == FLUID) & species.is_paste(state.tag))[0]
        self.classes = classes(float(state.vol[fluid].sum()), len(fluid), self.density, *self.spec)
        chosen = rng.permutation(fluid)
        state.vol[fluid] = self.classes[0].assigned_volume
        start = 0
        for k, c in enumerate(self.classes[1:], start=1):
            members = chosen[start:start + c.particles]
            state.tag[members] = species.aggregate_tag(k - 1)
            state.vol[members] = c.assigned_volume
            start += c.particles
