"""Slump-flow measurements (EN 12350-8) as pure functions of fluid particle data.

SI units throughout (m, s). The base plate is the plane z = z_base, the cone
axis is vertical through ``centre`` = (xc, yc); ``x`` is an (N, 3) array of fluid
particle positions and ``r0`` the particle spacing (from volumes:
r0 = mean(volume) ** (1/3)). A particle stands for a cube of side r0, so every
extent and radius adds the half width r0/2 beyond a particle centre.

Robustness rules (why): SPH throws off the odd particle at a splashing front.
- Only particles in the bottom ``band`` = 2 r0 above the plate count for the
  spread (the two lowest layers: the spread is what touches the plate; an
  overhang counts when it lands).
- A particle counts only if at least ``MIN_NEIGHBOURS`` = 3 others lie within
  2 r0 of it in the plate plane. On a square lattice one layer thick, a particle
  has 12 such neighbours inside a sheet, 8 at a straight edge, 5 at a corner, 4
  at the tip of a tongue two particles wide (a filament one particle wide loses
  its tip particle only), so the coherent body is kept, while a detached single,
  pair or triple is ignored.

``SlumpRecorder`` is fed (t, x, r0) at every sample and accumulates the series;
its ``summary()`` is the slump part of summary.json. The slump template declares
it to the run as a recorder (solver.measure.recorder). Given the plate's half-width
it also notes when concrete first lies beyond the plate's edge: EN 12350-8's
plate must hold the spread, and a test whose concrete runs off it is over
(``left_plate``, which a run loop ends the run on).
"""
import math
from bisect import bisect_left
from typing import NamedTuple

import numpy as np
from numba import njit
from scipy.spatial import ConvexHull, Delaunay, QhullError

from solver.measure.recorder import Recorder, fluid_positions

MIN_NEIGHBOURS = 3
# over 180 deg, 0.5 deg apart (even, so +90 deg is one): the largest extent of a D = 0.8 m body is found to
# D (1 - cos 0.25 deg) < 0.01 mm
N_DIRECTIONS = 360
N_SECTORS = 72  # 5 deg: at R = 0.3 m an arc of 26 mm, several front particles at the paper's r0 ~ 6 mm
# Stop threshold on the front (radius) speed, m/s. EN 12350-8 reads the final diameter once the flow has visibly
# stopped and records it to 10 mm; at 1 mm/s the diameter grows 2 mm/s (0.25-0.33 %/s at 0.6-0.8 m), i.e. it takes
# 5 s to change by one reading step, which the eye does not see as flow.
STOP_SPEED = 1e-3
STOP_WINDOW = 0.5  # s: the least-squares slope over 0.5 s averages out a front that advances particle by particle
SAMPLE_EVERY = 0.02  # s between spread samples, the slump template's default (slump.sample_every)
T500_RADIUS = 0.25  # m, the 500 mm circle


class Spread(NamedTuple):
    """One instant: d1, d2, diameter = (d1 + d2)/2 (m), theta1 the direction of d1 (rad), front_radius the mean
    over sectors of the front radius, front_max its maximum (t500), roughness the std over sectors (m), count the
    particles that counted."""
    diameter: float
    d1: float
    d2: float
    theta1: float
    front_radius: float
    front_max: float
    roughness: float
    count: int


@njit(cache=True)
def _cells(p, radius, ref, limit):
    """Cells (N, 3) of side radius from the valid points' lower corner, sort keys (-1 for invalid points: not
    finite, or farther than limit from ref), ny and nz."""
    n, dim = p.shape
    valid = np.ones(n, dtype=np.bool_)
    for i in range(n):
        for d in range(dim):
            if not abs(p[i, d] - ref[d]) < limit:  # False for nan and inf too
                valid[i] = False
    c = np.zeros((n, 3), dtype=np.int64)
    for d in range(dim):
        lo = np.inf
        for i in range(n):
            if valid[i]:
                lo = min(lo, p[i, d])
        for i in range(n):
            if valid[i]:
                c[i, d] = int((p[i, d] - lo) / radius)
    ny, nz = c[:, 1].max() + 1, c[:, 2].max() + 1
    key = (c[:, 0] * ny + c[:, 1]) * nz + c[:, 2]
    for i in range(n):
        if not valid[i]:
            key[i] = -1
    return c, key, ny, nz


@njit(cache=True)
def _has_neighbours(p, c, key, order, ny, nz, r2, k):
    """Whether each point of p (N, dim) has at least k others within sqrt(r2), visiting the points in cell-key
    order (key -1: invalid, False). The 3 cells along z of a neighbour (x, y) column are one key range whose
    start only grows along the sorted points, so 9 pointers sweep the sorted keys once each: O(N), no search."""
    n, dim = p.shape
    ks = key[order]
    ptr = np.zeros(9, dtype=np.int64)
    ok = np.zeros(n, dtype=np.bool_)
    for s in range(n):
        i = order[s]
        if ks[s] < 0:
            continue
        m = 0
        for o in range(9):
            jx, jy = c[i, 0] + o // 3 - 1, c[i, 1] + o % 3 - 1
            if jy < 0 or jy >= ny:
                continue
            base = (jx * ny + jy) * nz
            lo, end = base + max(c[i, 2] - 1, 0), base + min(c[i, 2] + 2, nz)
            while ptr[o] < n and ks[ptr[o]] < lo:
                ptr[o] += 1
            a = ptr[o]
            while a < n and ks[a] < end and m < k:
                j = order[a]
                d2 = 0.0
                for d in range(dim):
                    d2 += (p[i, d] - p[j, d]) ** 2
                if j != i and d2 <= r2:
                    m += 1
                a += 1
        ok[i] = m >= k
    return ok


def coherent(p, r0, min_neighbours=MIN_NEIGHBOURS):
    """Mask of points (N, 2 or 3) with at least ``min_neighbours`` others within 2 r0 (stray particles are False;
    so are non-finite ones and those 2^20 r0 (5 km at r0 = 5 mm) from the bulk: diverged, and they would
    overflow the cell keys)."""
    p = np.ascontiguousarray(p, dtype=float)
    sample = p[:: max(1, len(p) // 1000)]
    sample = sample[np.isfinite(sample).all(axis=1)]
    if len(p) <= min_neighbours or len(sample) == 0:
        return np.zeros(len(p), dtype=bool)
    # widened by 1e-9 so that lattice neighbours at exactly 2 r0 count on either side of round-off
    radius = 2.0 * r0 * (1 + 1e-9)
    # a cell list on sorted keys rather than a dense grid, which one far stray could make huge
    c, key, ny, nz = _cells(p, radius, np.median(sample, axis=0), 2.0**20 * r0)
    return _has_neighbours(p, c, key, np.argsort(key), ny, nz, radius * radius, min_neighbours)


def _on_plate(x, r0, centre, z_base, band):
    """The coherent particles within ``band`` r0 of the plate, in plate coordinates about ``centre`` (N, 2), m."""
    x = np.asarray(x, dtype=float)
    p = x[x[:, 2] - z_base <= band * r0, :2] - np.asarray(centre, dtype=float)
    return p[coherent(p, r0)]


def measure_spread(x, r0, centre=(0.0, 0.0), z_base=0.0, band=2.0, n_directions=N_DIRECTIONS, n_sectors=N_SECTORS):
    """The spread at one instant from the coherent particles within ``band`` r0 of the plate.

    d(theta) = max - min of the projections onto direction theta, plus r0 (a single particle is r0 wide);
    d1 = max over theta, d2 = d(theta1 + 90 deg). Front radius per 5 deg sector = the largest distance from
    the axis of a particle in it plus r0/2; empty sectors are skipped.
    """
    p = _on_plate(x, r0, centre, z_base, band)
    if len(p) == 0:
        return Spread(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0)
    r = np.hypot(p[:, 0], p[:, 1])
    phi = np.arctan2(p[:, 1], p[:, 0])
    sector = ((phi + np.pi) * (n_sectors / (2 * np.pi))).astype(int) % n_sectors
    rmax = np.full(n_sectors, -np.inf)
    np.maximum.at(rmax, sector, r)
    front = rmax[np.isfinite(rmax)] + 0.5 * r0
    imax = np.flatnonzero(r == rmax[sector])  # the farthest particle(s) of each sector
    # The extents depend on the convex hull only. The sector maxima make a polygon round the axis whose sides lie
    # at least r_in = min r cos(largest angular gap / 2) from it (gaps < 180 deg), so the particles nearer than
    # r_in are inside the hull: dropped before the hull is taken (an outer ring of the particles is left)
    gaps = np.diff(np.sort(phi[imax]), append=np.min(phi[imax]) + 2 * np.pi)
    cand = p[r >= r[imax].min() * np.cos(0.5 * gaps.max())] if gaps.max() < np.pi else p
    try:
        h = cand[ConvexHull(cand).vertices] if len(cand) >= 3 else cand
    except QhullError:  # collinear or coincident points
        h = cand
    theta = np.pi * np.arange(n_directions) / n_directions
    proj = h @ np.stack([np.cos(theta), np.sin(theta)])
    ext = proj.max(axis=0) - proj.min(axis=0) + r0
    i1 = int(np.argmax(ext))
    d1, d2 = ext[i1], ext[(i1 + n_directions // 2) % n_directions]
    return Spread(float(0.5 * (d1 + d2)), float(d1), float(d2), float(theta[i1]),
                  float(front.mean()), float(front.max()), float(front.std()), len(p))


def footprint_diameter(x, r0, centre=(0.0, 0.0), z_base=0.0, band=2.0):
    """Diameter (m) of the disc whose area is the plate area that the spread covers, 2 sqrt(A / pi).

    The EN reading (``measure_spread``) follows the farthest particle of each direction: a front that fingers
    reads wider while the sheet behind it does not move. This reads the area instead. A is the area of the
    Delaunay triangles of the coherent particles within ``band`` r0 of the plate (projected on it) whose edges
    are all at most 2 r0 (what ``coherent`` counts as touching: a gap wider than that is uncovered plate), plus
    the half width r0/2 along the covered region's boundary (a particle stands for a cube of side r0), so that a
    lattice disc of radius R reads 2R within r0 and a hole or a notch reads as what it takes away.
    """
    p = _on_plate(x, r0, centre, z_base, band)
    try:
        tri = Delaunay(p).simplices
    except (QhullError, ValueError):  # fewer than three, or collinear (a single row): r0^2 a particle
        return float(2 * np.sqrt(len(p) * r0 * r0 / np.pi))
    a, b, c = (p[tri[:, k]] for k in range(3))
    longest = np.maximum.reduce([np.hypot(*(b - a).T), np.hypot(*(c - b).T), np.hypot(*(a - c).T)])
    tri, a, b, c = (v[longest <= 2.0 * r0 * (1 + 1e-9)] for v in (tri, a, b, c))
    area = 0.5 * np.abs((b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0])).sum()
    edges = np.sort(np.concatenate([tri[:, [0, 1]], tri[:, [1, 2]], tri[:, [2, 0]]]), axis=1)
    edges, count = np.unique(edges, axis=0, return_counts=True)
    rim = edges[count == 1]  # an edge of one kept triangle only is on the covered region's boundary
    boundary = np.hypot(*(p[rim[:, 0]] - p[rim[:, 1]]).T).sum()
    return float(2 * np.sqrt((area + 0.5 * r0 * boundary) / np.pi))


def beyond_plate(x, half_width, centre=(0.0, 0.0)):
    """Index of the particle of x (N, 3) m farthest beyond the edge of the square plate of half-width ``half_width``
    (m) about ``centre``, or None if every particle lies over the plate (any height: one that ran off and fell counts)."""
    if not len(x):
        return None
    out = np.max(np.abs(x[:, :2] - np.asarray(centre, dtype=float)), axis=1) - half_width
    i = int(np.argmax(out))
    return i if out[i] > 0.0 else None


def height_profile(x, r0, centre=(0.0, 0.0), z_base=0.0, r_max=None, n_bins=20):
    """Layer height above the plate in ``n_bins`` radial bins out to ``r_max`` (default: the front), m.

    The fluid is cut into vertical columns of r0 x r0; a column's height is its highest coherent particle top
    (z + r0/2 - z_base), and a bin's height is the mean over the columns whose centre falls in it (0 where none:
    a hole). The mean of column tops, not of particles, so a full cylinder of height H gives H in every bin.
    Returns (bin centres, heights) as float arrays.
    """
    x = np.asarray(x, dtype=float)
    x = x[coherent(x, r0)]
    if r_max is None:
        r_max = measure_spread(x, r0, centre, z_base).front_max
    edges = np.linspace(0.0, r_max, n_bins + 1)
    h = np.zeros(n_bins)
    if len(x) and r_max > 0:
        cell = np.floor((x[:, :2] - np.asarray(centre, dtype=float)) / r0).astype(np.int64)
        key = (cell[:, 0] - cell[:, 0].min()) * (cell[:, 1].max() - cell[:, 1].min() + 1) + cell[:, 1] - cell[:, 1].min()
        ukey, first, inv = np.unique(key, return_index=True, return_inverse=True)
        top = np.full(len(ukey), -np.inf)
        np.maximum.at(top, inv, x[:, 2] + 0.5 * r0 - z_base)
        rc = np.hypot(*((cell[first] + 0.5) * r0).T)  # column centre's distance from the axis
        b = np.minimum((rc / (r_max / n_bins)).astype(int), n_bins - 1)
        ok = rc < r_max + r0  # a column centre can lie up to ~r0/5 beyond the front (r + r0/2): the last bin
        n = np.bincount(b[ok], minlength=n_bins)
        s = np.bincount(b[ok], weights=top[ok], minlength=n_bins)
        h = np.divide(s, n, out=np.zeros(n_bins), where=n > 0)
    return 0.5 * (edges[1:] + edges[:-1]), h


def t500(t, front_max, lift_start=0.0, radius=T500_RADIUS):
    """Time (s) from ``lift_start`` until ``front_max`` (m) first reaches ``radius``, linearly interpolated
    between samples; None when never reached."""
    t, f = np.asarray(t, dtype=float), np.asarray(front_max, dtype=float)
    hit = np.flatnonzero((f >= radius) & (t >= lift_start))
    if len(hit) == 0:
        return None
    k = hit[0]
    if k == 0 or t[k - 1] < lift_start or f[k - 1] >= radius:
        return float(t[k] - lift_start)
    tk = t[k - 1] + (radius - f[k - 1]) * (t[k] - t[k - 1]) / (f[k] - f[k - 1])
    return float(tk - lift_start)


def window_speed(t, r, k, window=STOP_WINDOW, lift_start=0.0):
    """Least-squares slope dr/dt (m/s) over the samples in [t_k - window, t_k] after ``lift_start`` (at least 3,
    extended back when sparse), and the mean sample time, where that slope is exact for a quadratic r(t).
    None while the window does not yet fit after the lift start."""
    if t[k] - lift_start < window:
        return None
    i_lift = bisect_left(t, lift_start, 0, k + 1)
    i0 = min(bisect_left(t, t[k] - window, 0, k + 1), k - 2)
    if i0 < i_lift:
        return None
    tw, rw = np.asarray(t[i0:k + 1], dtype=float), np.asarray(r[i0:k + 1], dtype=float)
    dt = tw - tw.mean()
    return float(dt @ (rw - rw.mean()) / (dt @ dt)), float(tw.mean())


def _stop_step(t, r, k, started, threshold, window, lift_start):
    """(started, stop_time or None) after sample k: the flow has started once a window's speed reached threshold."""
    w = window_speed(t, r, k, window, lift_start)
    if w is None:
        return started, None
    started = started or w[0] >= threshold
    return started, (w[1] if started and w[0] < threshold else None)


def detect_stop(t, r, threshold=STOP_SPEED, window=STOP_WINDOW, lift_start=0.0):
    """(stop_time, detected_at) in s, or (None, None): stop_time is the mean time of the first window whose front
    speed is below ``threshold`` (m/s) once the flow has started (a window above it: before the lift or while the
    concrete is still in the cone the front does not move, which is no stop), with no window above it after it;
    detected_at its last sample. A quiet stretch followed by a window above the threshold is a pause, not a stop
    (a Mix 1 run at 1 m/s, paper resolution: quiet from 14.80 to 15.16 s, then 2 mm/s to 17 s)."""
    started, stop, pauses = False, None, []
    for k in range(len(t)):
        started, quiet = _stop_step(t, r, k, started, threshold, window, lift_start)
        stop = _next_stop(stop, quiet, float(t[k]), pauses)
    return stop or (None, None)


def _next_stop(stop, quiet, t_k, pauses):
    """The stop (stop_time, detected_at) or None after the window ending at sample time t_k (s), whose mean time is
    ``quiet`` if its front speed is below the threshold, else None: the front moves, and an earlier stop was a
    pause, appended to ``pauses`` as [stop_time, resumed_at]."""
    if quiet is None:
        if stop is not None:
            pauses.append([stop[0], t_k])
        return None
    return stop or (quiet, t_k)


class SlumpRecorder(Recorder):
    """Accumulates the spread series; ``summary()`` is JSON-ready. The slump template declares it to the run
    (:class:`solver.measure.recorder.Recorder`): a sample every ``sample_every`` s, the edge watched every step. A record costs ~20-50 ms at 100k particles
    (~10 ms at 24k), so feed it at the output interval (say every 0.01-0.05 s), not every step.
    ``stopped`` is kept up to date at every record (a stop that the front moves on from is revoked and kept in
    ``pauses``), and ``settled`` once a stop has held for a further window, so a run loop can end a run on it
    (run.until_stopped) without ending it on a pause; and
    ``left_plate``, by :meth:`watch_edge`: None while all the concrete lies over the plate of half-width
    ``plate_half_width`` (m; inf: no edge), else the time (s) and the plate coordinates (m) of the particle farthest
    beyond the edge when one first did not.
    """

    name = "slump"
    detects_stop = True

    def __init__(self, centre=(0.0, 0.0), z_base=0.0, lift_start=0.0, threshold=STOP_SPEED, window=STOP_WINDOW,
                 plate_half_width=np.inf, sample_every=SAMPLE_EVERY):
        self.sample_every = float(sample_every)
        self.centre, self.z_base, self.lift_start = tuple(float(c) for c in centre), float(z_base), float(lift_start)
        self.threshold, self.window = float(threshold), float(window)
        self.plate_half_width = float(plate_half_width)
        self.left_plate = None
        self.t, self.samples = [], []
        self.front = []  # mean front radius, for the stop detection
        self.stop_time = self.detected_at = None
        self.pauses = []  # [stop_time, resumed_at] (s) of the stops that the front moved on from
        self._started = False
        self._last = None

    @property
    def stopped(self):
        return self.stop_time is not None

    @property
    def settled(self):
        """A stop that has held for a window after its detection (the Mix 1 pause above lasted 0.36 s)."""
        return self.stopped and self.t[-1] - self.detected_at >= self.window

    def record(self, t, x, r0):
        """Append the spread at time t (s) of fluid positions x (N, 3) m with spacing r0 (m); returns the Spread."""
        if self.t and t <= self.t[-1]:
            raise ValueError(f"slump samples must be in increasing time: {t} after {self.t[-1]}")
        s = measure_spread(x, r0, self.centre, self.z_base)
        self.t.append(float(t))
        self.samples.append(s)
        self.front.append(s.front_radius)
        self._last = (np.array(x, dtype=float), float(r0))  # the height profile is computed once, in summary()
        self._started, quiet = _stop_step(self.t, self.front, len(self.t) - 1, self._started, self.threshold,
                                          self.window, self.lift_start)
        stop = _next_stop((self.stop_time, self.detected_at) if self.stopped else None, quiet, self.t[-1], self.pauses)
        self.stop_time, self.detected_at = stop or (None, None)
        return s

    def front_speed(self):
        """The mean front radius's speed (m/s) over the latest window, the one the stop rule reads; None before a
        window fits after the lift start."""
        w = window_speed(self.t, self.front, len(self.t) - 1, self.window, self.lift_start) if self.t else None
        return None if w is None else w[0]

    def watch_edge(self, t, x):
        """Note the first time (s) at which a particle of x (N, 3) m lies beyond the plate's edge (``left_plate``).
        Cheap (a max over the particles): a run loop calls it every step, so that concrete running off the plate at
        the CFL speed cannot cross the domain's margin beyond the edge between two records."""
        if self.left_plate is None and np.isfinite(self.plate_half_width):
            i = beyond_plate(x, self.plate_half_width, self.centre)
            if i is not None:
                self.left_plate = {"t_s": float(t), "xy_m": (np.asarray(x[i, :2], dtype=float) - self.centre).tolist()}

    def state(self):
        """JSON-ready state for a checkpoint (the last positions are not kept: :meth:`restore` takes them)."""
        return {"t": self.t, "samples": [[float(v) for v in s] for s in self.samples], "front": self.front,
                "stop_time": self.stop_time, "detected_at": self.detected_at, "started": self._started,
                "pauses": self.pauses}

    def restore(self, state, x, r0):
        """Continue from :meth:`state` of a checkpoint, with the checkpoint's fluid positions x and spacing r0."""
        self.t, self.front = list(state["t"]), list(state["front"])
        self.samples = [Spread(*s) for s in state["samples"]]
        self.stop_time, self.detected_at, self._started = state["stop_time"], state["detected_at"], state["started"]
        self.pauses = [list(p) for p in state.get("pauses", [])]  # checkpoints from before pauses were kept have none
        self._last = (np.array(x, dtype=float), float(r0))

    # What the run calls (solver.measure.recorder.Recorder)

    def next_due(self):
        """The time (s) of the next spread sample: ``sample_every`` after the last."""
        return (self.t[-1] if self.t else -math.inf) + self.sample_every

    def measure(self, t, particles, dx):
        self.record(t, fluid_positions(particles), dx)

    def after_step(self, t, particles):
        self.watch_edge(t, fluid_positions(particles))

    def ended(self):
        """The concrete beyond the plate's edge: EN 12350-8's plate must hold the spread, so the test is over there
        (the particle would go on to leave the domain, a blow-up that is not the step's)."""
        if self.left_plate is None:
            return None
        x, y = self.left_plate["xy_m"]
        return (f"the concrete left the plate at t = {self.left_plate['t_s']:.6g} s: a fluid particle at (x, y) = "
                f"({x:.3f}, {y:.3f}) m, beyond the edge of the {2 * self.plate_half_width:g} m plate; the slump-flow test "
                "ends there")

    def progress(self, until_stopped):
        """The spread (EN 12350-8's diameter, mm) and the front speed (mm/s) that the stop rule reads, and the speed
        at which a run to the stop ends."""
        if not self.samples:
            return ""
        text = f"  spread {1000 * self.samples[-1].diameter:.1f} mm"
        speed = self.front_speed()
        if speed is not None:
            text += f"  front {1000 * speed:.2f} mm/s"
            if until_stopped:
                text += f" (stops below {1000 * self.threshold:g})"
        return text

    def resume(self, state, particles, dx):
        self.restore(state, fluid_positions(particles), dx)

    def summary(self):
        """The summary.json entries: t500_s, final_spread_m, stopped, stop_time_s, spread{t, diameter_m, ...}, extras."""
        col = {f: [float(getattr(s, f)) for s in self.samples] for f in Spread._fields}
        last = self.samples[-1] if self.samples else None
        out = {
            "t500_s": t500(self.t, col["front_max"], self.lift_start) if self.samples else None,
            "final_spread_m": last.diameter if last else None,
            "stopped": self.stopped,
            "stop_time_s": self.stop_time,
            "spread": {"t": list(self.t), "diameter_m": col["diameter"], "d1_m": col["d1"], "d2_m": col["d2"],
                       "front_radius_m": col["front_radius"], "front_max_m": col["front_max"],
                       "front_roughness_m": col["roughness"]},
            "stop_detected_at_s": self.detected_at,
            "stop_pauses_s": [list(p) for p in self.pauses],
            "left_plate": self.left_plate,
            "stop_threshold_m_s": self.threshold, "stop_window_s": self.window, "lift_start_s": self.lift_start,
        }
        out["height_profile"] = {"r_m": [], "h_m": []}
        if last:
            out.update(final_d1_m=last.d1, final_d2_m=last.d2, final_front_radius_m=last.front_radius,
                       final_front_roughness_m=last.roughness)
            r, h = height_profile(*self._last, self.centre, self.z_base, r_max=last.front_max)
            out["height_profile"] = {"r_m": r.tolist(), "h_m": h.tolist()}  # of the last sample
        return out
