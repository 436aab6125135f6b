"""The particle state: flat arrays, one row per particle, fluid and wall together.

Fluid and dummy wall particles share the arrays so that the spatial sort keeps
neighbours together in memory whatever their kind. ``pid`` is a particle's
permanent identity (outputs are written in pid order), ``tag`` marks what a
particle represents (0 for the bulk fluid; aggregate classes and fibre ends get
their own tags in later effects), ``kind`` is FLUID or WALL.
"""
from dataclasses import dataclass, fields

import numpy as np

FLUID = 0
WALL = 1


@dataclass
class Particles:
    x: np.ndarray  # (N, 3) position, m
    v: np.ndarray  # (N, 3) velocity, m/s (prescribed for walls)
    p: np.ndarray  # (N,) pressure, Pa
    vol: np.ndarray  # (N,) assigned volume, m^3
    kind: np.ndarray  # (N,) int8, FLUID or WALL
    tag: np.ndarray  # (N,) int32
    pid: np.ndarray  # (N,) int64
    normal: np.ndarray  # (N, 3) wall normal into the fluid (zero for fluid)
    depth: np.ndarray  # (N,) depth below the wall surface, m (zero for fluid)
    noslip: np.ndarray  # (N,) 1 on no-slip walls, 0 on free-slip walls and fluid
    gradp: np.ndarray  # (N, 3) pressure gradient of the last corrector, Pa/m
    wall: np.ndarray  # (N,) int32 index of the [[wall]] table of a dummy particle (-1 for fluid)

    def __len__(self):
        return self.x.shape[0]

    def permute(self, perm):
        """Re-order every array in place by ``perm`` (after a spatial sort)."""
        for f in fields(self):
            setattr(self, f.name, np.ascontiguousarray(getattr(self, f.name)[perm]))

    def take(self, index):
        """A new state of the particles at ``index`` (copies)."""
        return Particles(**{f.name: np.ascontiguousarray(getattr(self, f.name)[index]) for f in fields(self)})

    def keep(self, mask):
        """Keep only the particles where ``mask`` is true (a wall that has left the flow)."""
        self.permute(np.nonzero(mask)[0])

    def arrays(self):
        return {f.name: getattr(self, f.name) for f in fields(self)}

    @classmethod
    def from_arrays(cls, arrays):
        return cls(**{f.name: np.array(arrays[f.name]) for f in fields(cls)})


def build(generated, dx, wall_noslip, wall_velocity=None):
    """State from :class:`solver.core.geometry.Generated`, fluid at rest.

    ``wall_noslip`` gives, per ``[[wall]]`` table, 1.0 for no-slip or 0.0 for
    free-slip and friction walls; ``wall_velocity`` (m/s, one vector per table)
    the velocity of a moving wall. Fluid particles carry the volumes of the
    generation (dx^3 on the lattice), dummy particles dx^3.
    """
    nf, nw = len(generated.fluid), len(generated.wall)
    n = nf + nw
    normal = np.zeros((n, 3))
    normal[nf:] = generated.wall_normal
    depth = np.zeros(n)
    depth[nf:] = generated.wall_depth
    noslip = np.zeros(n)
    noslip[nf:] = np.asarray(wall_noslip, float)[generated.wall_index] if nw else 0.0
    kind = np.full(n, WALL, dtype=np.int8)
    kind[:nf] = FLUID
    wall = np.full(n, -1, dtype=np.int32)
    wall[nf:] = generated.wall_index
    v = np.zeros((n, 3))
    if nw and wall_velocity is not None:
        v[nf:] = np.asarray(wall_velocity, float).reshape(-1, 3)[generated.wall_index]
    return Particles(
        x=np.concatenate([generated.fluid, generated.wall]).astype(np.float64),
        v=v,
        p=np.zeros(n),
        vol=np.concatenate([generated.fluid_volume, np.full(nw, dx**3)]),
        kind=kind,
        tag=np.zeros(n, dtype=np.int32),
        pid=np.arange(n, dtype=np.int64),
        normal=normal,
        depth=depth,
        noslip=noslip,
        gradp=np.zeros((n, 3)),
        wall=wall,
    )
