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
cone), where a container may be ``open`` at its top and/or bottom; an open
cylinder or cone may instead have its layers placed ``conformal`` to its
lateral surface (:func:`conformal_shell`), and a solid box its layers below its
top face on a grid centred on the box (:func:`plate_layers`); a cylinder or cone
of fluid may be filled in rings (:func:`conformal_fill`) or at random
(:func:`random_fill`, to be packed by solver.step.packing). Each dummy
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

    def bounds(self):
        r = max(self.radius_bottom, self.radius_top)
        return self.base - [r, r, 0.0], self.base + [r, r, self.height]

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
    fluid_volume: np.ndarray  # (Nf,) assigned volumes, m^3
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


def conformal_shell(shape, layers, dx):
    """Dummy layers on the lateral surface of an open cylinder or cone (m).

    Rings along the slant, dx apart, each with round(2 pi rho / dx) particles
    (alternate rings offset by half a spacing), in ``layers`` layers at depths
    (k + 1/2) dx outside the surface: a smooth wall, where the lattice would
    staircase the slanted face into shelves that a lifted cone would carry the
    concrete on. Returns positions, normals into the fluid and depths.
    """
    r1, r2, height = shape.radius_bottom, shape.radius_top, shape.height
    slant = float(np.hypot(r1 - r2, height))
    out_rho, out_z = height / slant, (r1 - r2) / slant  # outward normal in the (rho, z) plane
    rings = max(1, int(round(slant / dx)))
    pts, nrm, dep = [], [], []
    for k in range(layers):
        off = (k + 0.5) * dx
        for j in range(rings):
            s = (j + 0.5) * slant / rings
            rho = r1 + (r2 - r1) * s / slant + off * out_rho
            z = s * height / slant + off * out_z
            count = max(3, int(round(2.0 * np.pi * rho / dx)))
            phi = 2.0 * np.pi * (np.arange(count) + 0.5 * ((j + k) % 2)) / count
            c, sn = np.cos(phi), np.sin(phi)
            pts.append(np.column_stack([shape.base[0] + rho * c, shape.base[1] + rho * sn, np.full(count, shape.base[2] + z)]))
            nrm.append(np.column_stack([-out_rho * c, -out_rho * sn, np.full(count, -out_z)]))
            dep.append(np.full(count, off))
    return np.concatenate(pts), np.concatenate(nrm), np.concatenate(dep)


def conformal_fill(shape, dx):
    """Fluid particles filling a cylinder or cone in rings, with their volumes (m, m^3).

    Layers dz = H / round(H / dx) apart; in a layer of radius R, round(R / dx)
    rings r = (i + 1/2) s, s = R / round(R / dx), each with round(2 pi r / s)
    particles: the outer ring lies s / 2 inside the lateral surface and the
    first layer dz / 2 above the base, as a lattice lies against a flat wall,
    so the kernel sums next to a slanted wall are those of a flat one (a
    lattice fill leaves gaps of up to a spacing there, which read as free
    surface). Each particle carries the volume of its ring cell.
    """
    height = shape.height
    nz = max(1, int(round(height / dx)))
    dz = height / nz
    pts, vols = [], []
    for k in range(nz):
        z = (k + 0.5) * dz
        radius = shape.radius_bottom + (shape.radius_top - shape.radius_bottom) * z / height
        n_rings = max(1, int(round(radius / dx)))
        s = radius / n_rings
        for i in range(n_rings):
            r = (i + 0.5) * s
            count = max(1, int(round(2.0 * np.pi * r / s)))
            phi = 2.0 * np.pi * (np.arange(count) + 0.5 * ((i + k) % 2)) / count
            pts.append(np.column_stack([shape.base[0] + r * np.cos(phi), shape.base[1] + r * np.sin(phi), np.full(count, shape.base[2] + z)]))
            vols.append(np.full(count, 2.0 * np.pi * r * s * dz / count))
    return np.concatenate(pts), np.concatenate(vols)


def random_fill(shape, dx, rng, margin=0.5):
    """round(V / dx^3) fluid particles drawn uniformly at random inside ``shape``, at least
    ``margin`` dx inside its surface, each carrying V / count (m, m^3).

    Random positions cluster and leave holes: the fill is meant to be packed
    (solver.step.packing, ``resolution.packing``) before a run.
    """
    count = max(1, int(round(shape.volume() / dx**3)))
    lo, hi = shape.bounds()
    found = []
    total = 0
    while total < count:
        trial = lo + (hi - lo) * rng.random((2 * (count - total) + 16, 3))
        trial = trial[shape.sdf(trial) < -margin * dx]
        found.append(trial)
        total += len(trial)
    return np.concatenate(found)[:count], np.full(count, shape.volume() / count)


def plate_layers(box, layers, dx):
    """Dummy layers of a solid box below its top face (a base plate), on a square grid centred on the box."""
    c = 0.5 * (box.lo + box.hi)
    axes = []
    for d in (0, 1):
        n = int(np.floor((box.hi[d] - box.lo[d]) / dx))
        axes.append(c[d] + dx * (np.arange(n) - (n - 1) / 2.0))
    X, Y = np.meshgrid(*axes, indexing="ij")
    pts, dep = [], []
    for k in range(min(layers, int(np.floor((box.hi[2] - box.lo[2]) / dx)))):
        depth = (k + 0.5) * dx
        pts.append(np.column_stack([X.ravel(), Y.ravel(), np.full(X.size, box.hi[2] - depth)]))
        dep.append(np.full(X.size, depth))
    p = np.concatenate(pts)
    return p, np.tile([0.0, 0.0, 1.0], (len(p), 1)), np.concatenate(dep)


def generate(fluid_specs, wall_specs, lo, hi, dx, rng=None):
    """Fluid and wall particles of spacing ``dx`` (m); ``rng`` (a numpy Generator) draws random fills."""
    points = lattice(np.asarray(lo, float), np.asarray(hi, float), dx)
    blocked = np.zeros(len(points), dtype=bool)
    taken = np.zeros(len(points), dtype=bool)
    wp, wn, wd, wi = [], [], [], []
    for k, spec in enumerate(wall_specs):
        shape = make_shape(spec)
        d = shape.sdf(points)
        if spec.get("placement", "lattice") == "conformal":
            p, n, depth = plate_layers(shape, spec["layers"], dx) if spec["shape"] == "box" else conformal_shell(shape, spec["layers"], dx)
            wp.append(p)
            wn.append(n)
            wd.append(depth)
        else:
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
    rings, ring_vol = [], []
    for spec in fluid_specs:
        placement = spec.get("placement", "lattice")
        if placement in ("conformal", "random"):
            shape = make_shape(spec)
            p, v = conformal_fill(shape, dx) if placement == "conformal" else random_fill(shape, dx, rng if rng is not None else np.random.default_rng(0))
            rings.append(p)
            ring_vol.append(v)
        else:
            fluid_mask |= (make_shape(spec).sdf(points) < 0.0) & ~blocked

    def cat(parts, shape):
        return np.concatenate(parts) if parts else np.zeros(shape)

    fluid = np.concatenate([points[fluid_mask], *rings])
    return Generated(
        fluid=fluid,
        fluid_volume=np.concatenate([np.full(int(fluid_mask.sum()), dx**3), *ring_vol]),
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


def region_box(region):
    """Lower and upper corners (m) of the box that holds a parsed ``[[fluid]]`` or ``[[wall]]`` shape."""
    if region["shape"] == "box":
        return region["lo"], region["hi"]
    r = region["radius"] if region["shape"] == "cylinder" else max(region["radius_bottom"], region["radius_top"])
    (x, y, z), height = region["base"], region["height"]
    return [x - r, y - r, z], [x + r, y + r, z + height]
