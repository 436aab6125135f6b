"""Shapes and particle generation: fluid regions on a lattice, walls as dummy layers.

Every shape is given by its signed distance function (negative inside, m). Boxes
are axis-aligned; cylinders and truncated cones stand on their base centre with
their axis along z. Particles sit on one simple-cubic lattice of spacing dx whose
cell centres are lo + (i + 1/2) dx, lo being the domain's lower corner, so that
a box face on a lattice plane has fluid at dx/2 on one side and wall layers at
dx/2, 3 dx/2, ... on the other (paper section 6: dummy layers r0 apart).

A wall is either ``solid`` (dummy particles fill the inside of the shape up to
``layers`` spacings below its surface: a base plate) or a ``container`` (dummy
particles in ``layers`` spacings outside its surface, fluid inside: a tank, the
cone), where a container may be ``open`` at its top and/or bottom. Each dummy
particle stores its depth below the wall surface and the unit normal of the
surface pointing into the fluid, which the boundary conditions use.
"""
from dataclasses import dataclass

import numpy as np


def _revolved_polygon_sdf(rho, z, poly):
    """Signed distance to a convex polygon in the (rho, z) half plane (m)."""
    best = np.full(rho.shape, np.inf)
    inside = np.ones(rho.shape, dtype=bool)
    n = len(poly)
    for k in range(n):
        (ax, az), (bx, bz) = poly[k], poly[(k + 1) % n]
        ex, ez = bx - ax, bz - az
        t = np.clip(((rho - ax) * ex + (z - az) * ez) / (ex * ex + ez * ez), 0.0, 1.0)
        d = np.hypot(rho - ax - t * ex, z - az - t * ez)
        best = np.minimum(best, d)
        # counter-clockwise polygon: inside is to the left of every edge
        inside &= (ex * (z - az) - ez * (rho - ax)) >= 0.0
    return np.where(inside, -best, best)


@dataclass
class Box:
    lo: np.ndarray
    hi: np.ndarray

    def sdf(self, x):
        c = 0.5 * (self.lo + self.hi)
        e = 0.5 * (self.hi - self.lo)
        q = np.abs(x - c) - e
        outside = np.linalg.norm(np.maximum(q, 0.0), axis=1)
        inside = np.minimum(q.max(axis=1), 0.0)
        return outside + inside

    @property
    def zrange(self):
        return self.lo[2], self.hi[2]

    def volume(self):
        return float(np.prod(self.hi - self.lo))


@dataclass
class Frustum:
    """Truncated cone (a cylinder when the radii are equal), axis along z."""

    base: np.ndarray
    radius_bottom: float
    radius_top: float
    height: float

    def sdf(self, x):
        rel = x - self.base
        rho = np.hypot(rel[:, 0], rel[:, 1])
        poly = [(0.0, 0.0), (self.radius_bottom, 0.0), (self.radius_top, self.height), (0.0, self.height)]
        return _revolved_polygon_sdf(rho, rel[:, 2], poly)

    @property
    def zrange(self):
        return self.base[2], self.base[2] + self.height

    def volume(self):
        r1, r2 = self.radius_bottom, self.radius_top
        return float(np.pi * self.height * (r1 * r1 + r1 * r2 + r2 * r2) / 3.0)


def make_shape(spec):
    """Shape from a validated scene table (see :mod:`solver.scene`)."""
    kind = spec["shape"]
    if kind == "box":
        return Box(np.asarray(spec["lo"], float), np.asarray(spec["hi"], float))
    base = np.asarray(spec["base"], float)
    if kind == "cylinder":
        return Frustum(base, spec["radius"], spec["radius"], spec["height"])
    return Frustum(base, spec["radius_bottom"], spec["radius_top"], spec["height"])


def sdf_normal(shape, x, eps):
    """Unit gradient of the signed distance (outward normal of the shape)."""
    g = np.empty_like(x)
    for d in range(3):
        e = np.zeros(3)
        e[d] = eps
        g[:, d] = shape.sdf(x + e) - shape.sdf(x - e)
    norm = np.linalg.norm(g, axis=1, keepdims=True)
    return g / np.where(norm > 0.0, norm, 1.0)


def lattice(lo, hi, dx):
    """Cell centres lo + (i + 1/2) dx of the lattice inside [lo, hi] (m)."""
    axes = [lo[d] + dx * (np.arange(int(np.floor((hi[d] - lo[d]) / dx + 1e-9))) + 0.5) for d in range(3)]
    X, Y, Z = np.meshgrid(*axes, indexing="ij")
    return np.column_stack([X.ravel(), Y.ravel(), Z.ravel()])


@dataclass
class Generated:
    """Particles of a scene before the solver state is built."""

    fluid: np.ndarray  # (Nf, 3) positions, m
    wall: np.ndarray  # (Nw, 3) positions, m
    wall_normal: np.ndarray  # (Nw, 3) unit normals into the fluid
    wall_depth: np.ndarray  # (Nw,) depth below the wall surface, m
    wall_index: np.ndarray  # (Nw,) which [[wall]] table made each dummy particle


def _wall_mask(shape, spec, d, points, dx):
    """Lattice points that are dummy particles of this wall, and the normal sign."""
    layers = spec["layers"] * dx
    if spec["mode"] == "solid":
        return (d <= 0.0) & (d > -layers), 1.0
    keep = (d > 0.0) & (d <= layers)
    z0, z1 = shape.zrange
    if "top" in spec["open"]:
        keep &= points[:, 2] <= z1
    if "bottom" in spec["open"]:
        keep &= points[:, 2] >= z0
    return keep, -1.0


def generate(fluid_specs, wall_specs, lo, hi, dx):
    """Fluid and wall particles on the lattice of spacing ``dx`` (m)."""
    points = lattice(np.asarray(lo, float), np.asarray(hi, float), dx)
    blocked = np.zeros(len(points), dtype=bool)
    taken = np.zeros(len(points), dtype=bool)
    wp, wn, wd, wi = [], [], [], []
    for k, spec in enumerate(wall_specs):
        shape = make_shape(spec)
        d = shape.sdf(points)
        keep, sign = _wall_mask(shape, spec, d, points, dx)
        # A point claimed by two walls (a cone standing on a plate) stays in the first.
        keep &= ~taken
        taken |= keep
        p = points[keep]
        wp.append(p)
        wn.append(sign * sdf_normal(shape, p, 1e-3 * dx))
        wd.append(np.abs(d[keep]))
        wi.append(np.full(len(p), k, dtype=np.int32))
        # Fluid keeps a quarter spacing clear of every wall surface.
        if spec["mode"] == "solid":
            blocked |= d < 0.25 * dx
        else:
            blocked |= (d > -0.25 * dx) & (d <= spec["layers"] * dx)
    fluid_mask = np.zeros(len(points), dtype=bool)
    for spec in fluid_specs:
        fluid_mask |= (make_shape(spec).sdf(points) < 0.0) & ~blocked

    def cat(parts, shape):
        return np.concatenate(parts) if parts else np.zeros(shape)

    return Generated(
        fluid=points[fluid_mask],
        wall=cat(wp, (0, 3)),
        wall_normal=cat(wn, (0, 3)),
        wall_depth=cat(wd, (0,)),
        wall_index=cat(wi, (0,)).astype(np.int32),
    )


def spacing_for_count(fluid_specs, wall_specs, lo, hi, target):
    """Lattice spacing (m) whose fluid particle count is closest to ``target``."""
    volume = sum(make_shape(s).volume() for s in fluid_specs)
    dx = (volume / target) ** (1.0 / 3.0)
    best = None
    for _ in range(4):
        count = len(generate(fluid_specs, wall_specs, lo, hi, dx).fluid)
        if count == 0:
            break
        if best is None or abs(count - target) < abs(best[1] - target):
            best = (dx, count)
        dx *= (count / target) ** (1.0 / 3.0)
    return best[0] if best else dx
