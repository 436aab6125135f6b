"""Neighbour search: a cell-linked list in Numba, O(N), with spatial sorting.

Particles are binned into cubic cells at least half a kernel support (h) wide
and sorted by cell with a stable counting sort; a particle's pairs are searched
in the 5 x 5 x 5 cells around its own, 125 h^3 of candidates against the
216 h^3 of 27 cells of 2 h (the support's ball is 33.5 h^3). The caller re-orders every particle
array with the returned permutation, so that particles close in space are close
in memory and the pair loops stream through memory. Pairs are stored in
compressed-row form: the neighbours of particle i are nbr[start[i]:start[i+1]],
with the separation dx = x_i - x_j (minimum image in periodic directions) and
the distance r. A particle is not its own neighbour.

Units: positions, h, box bounds in m.
"""
from dataclasses import dataclass

import numpy as np
from numba import njit, prange

from solver.sph.kernels import SUPPORT


@dataclass
class Pairs:
    """Neighbour pairs within the kernel support, for particles in sorted order."""

    start: np.ndarray  # (N+1,) int64
    nbr: np.ndarray  # (M,) int32
    dx: np.ndarray  # (M, 3) float64, x_i - x_j, m
    r: np.ndarray  # (M,) float64, m

    @property
    def counts(self):
        return np.diff(self.start)


def _grid(x, cell_size, lo, hi, periodic, reach=1):
    """Origin, cell widths and counts per direction, for a search ``reach`` cells each side (a periodic direction needs 3 reach cells)."""
    origin = np.empty(3)
    width = np.empty(3)
    ncell = np.empty(3, dtype=np.int64)
    for d in range(3):
        if periodic[d]:
            length = hi[d] - lo[d]
            n = int(length // cell_size)
            if n < 3 * reach:
                raise ValueError(
                    f"periodic direction {'xyz'[d]} is {length:g} m long; at least "
                    f"3 kernel supports ({3 * reach * cell_size:g} m) are needed"
                )
            origin[d], width[d], ncell[d] = lo[d], length / n, n
        else:
            xmin, xmax = x[:, d].min(), x[:, d].max()
            origin[d] = xmin
            width[d] = cell_size
            ncell[d] = int((xmax - xmin) // cell_size) + 1
    return origin, width, ncell


@njit(cache=True)
def _cell_ids(x, origin, width, ncell, periodic):
    n = x.shape[0]
    cid = np.empty(n, dtype=np.int64)
    for i in range(n):
        c = np.empty(3, dtype=np.int64)
        for d in range(3):
            k = int(np.floor((x[i, d] - origin[d]) / width[d]))
            if periodic[d]:
                k = k % ncell[d]
            else:
                k = min(max(k, 0), ncell[d] - 1)
            c[d] = k
        cid[i] = (c[0] * ncell[1] + c[1]) * ncell[2] + c[2]
    return cid


@njit(cache=True)
def _counting_sort(cid, ncells):
    """Stable counting sort: permutation and start index of each cell."""
    n = cid.shape[0]
    cell_start = np.zeros(ncells + 1, dtype=np.int64)
    for i in range(n):
        cell_start[cid[i] + 1] += 1
    for c in range(ncells):
        cell_start[c + 1] += cell_start[c]
    fill = cell_start[:-1].copy()
    perm = np.empty(n, dtype=np.int64)
    for i in range(n):
        c = cid[i]
        perm[fill[c]] = i
        fill[c] += 1
    return perm, cell_start


@njit(cache=True, inline="always")
def _image(dx, length, periodic):
    """The minimum image of a separation dx along a direction of this length (periodic) or dx itself."""
    return dx - length * np.round(dx / length) if periodic else dx


@njit(cache=True, inline="always")
def _index(i, n, periodic):
    """Cell index i along a direction of n cells: wrapped where periodic, -1 outside an open edge."""
    if periodic:
        return i % n
    return i if 0 <= i < n else -1


REACH = 2  # cells are a support / REACH wide: a particle's pairs lie in the (2 REACH + 1)^3 cells around its own
ROW_CAPACITY = 160  # pair slots per particle in the search's scratch (about 74 in a full support; a row over it is searched again)


@njit(cache=True, inline="always")
def _around(c, ncell, periodic, cells):
    """The cells of the 3 x 3 x 3 block around cell c (c included) into ``cells``; returns how many (27, fewer at an open edge)."""
    cz = c % ncell[2]
    cy = (c // ncell[2]) % ncell[1]
    cx = c // (ncell[2] * ncell[1])
    m = 0
    for ox in range(-1, 2):
        ix = _index(cx + ox, ncell[0], periodic[0])
        if ix < 0:
            continue
        for oy in range(-1, 2):
            iy = _index(cy + oy, ncell[1], periodic[1])
            if iy < 0:
                continue
            for oz in range(-1, 2):
                iz = _index(cz + oz, ncell[2], periodic[2])
                if iz < 0:
                    continue
                cells[m] = (ix * ncell[1] + iy) * ncell[2] + iz
                m += 1
    return m


@njit(cache=True, inline="always")
def _ranges(c, ncell, periodic, reach, cell_start, first, last):
    """Particle index ranges [first, last) of the cells within ``reach`` of cell c; returns how many.

    Cells along z are consecutive in the cell numbering, so each (x, y) column
    of the block is one range of the sorted particles (two where a periodic z
    wraps): 25 ranges for the 125 cells.
    """
    cz = c % ncell[2]
    cy = (c // ncell[2]) % ncell[1]
    cx = c // (ncell[2] * ncell[1])
    nz = ncell[2]
    m = 0
    for ox in range(-reach, reach + 1):
        ix = _index(cx + ox, ncell[0], periodic[0])
        if ix < 0:
            continue
        for oy in range(-reach, reach + 1):
            iy = _index(cy + oy, ncell[1], periodic[1])
            if iy < 0:
                continue
            col = (ix * ncell[1] + iy) * nz
            z0, z1 = cz - reach, cz + reach
            if not periodic[2]:
                z0, z1 = max(z0, 0), min(z1, nz - 1)
            elif z0 < 0:
                first[m], last[m] = cell_start[col + z0 + nz], cell_start[col + nz]
                m += 1
                z0 = 0
            elif z1 >= nz:
                first[m], last[m] = cell_start[col], cell_start[col + z1 - nz + 1]
                m += 1
                z1 = nz - 1
            first[m], last[m] = cell_start[col + z0], cell_start[col + z1 + 1]
            m += 1
    return m


@njit(cache=True, parallel=True)
def _candidates(x, cid, cell_start, ncell, periodic, length, rmax2, rows, capacity, slots):
    """Neighbours of each particle of ``rows`` into its ``capacity`` slots of ``slots``; returns their counts (all of them, also past the capacity)."""
    count = np.zeros(rows.shape[0], dtype=np.int64)
    px, py, pz = periodic[0], periodic[1], periodic[2]
    lx, ly, lz = length[0], length[1], length[2]
    for q in prange(rows.shape[0]):
        i = rows[q]
        xi, yi, zi = x[i, 0], x[i, 1], x[i, 2]
        first = np.empty(2 * (2 * REACH + 1) ** 2, dtype=np.int64)
        last = np.empty_like(first)
        k = 0
        base = q * capacity
        for c in range(_ranges(cid[i], ncell, periodic, REACH, cell_start, first, last)):
            for j in range(first[c], last[c]):
                dx = _image(xi - x[j, 0], lx, px)
                dy = _image(yi - x[j, 1], ly, py)
                dz = _image(zi - x[j, 2], lz, pz)
                if dx * dx + dy * dy + dz * dz < rmax2 and j != i:
                    if k < capacity:
                        slots[base + k] = j
                    k += 1
        count[q] = k
    return count


@njit(cache=True, parallel=True)
def _compact(x, periodic, length, start, rows, capacity, slots, nbr, sep, dist):
    """Rows ``rows`` of the pair arrays from their slots: neighbour, separation, distance."""
    for q in prange(rows.shape[0]):
        i = rows[q]
        base = q * capacity
        for k in range(start[i + 1] - start[i]):
            j = slots[base + k]
            p = start[i] + k
            dx = _image(x[i, 0] - x[j, 0], length[0], periodic[0])
            dy = _image(x[i, 1] - x[j, 1], length[1], periodic[1])
            dz = _image(x[i, 2] - x[j, 2], length[2], periodic[2])
            nbr[p] = j
            sep[p, 0], sep[p, 1], sep[p, 2] = dx, dy, dz
            dist[p] = np.sqrt(dx * dx + dy * dy + dz * dz)


def _pairs(x, cid, cell_start, ncell, periodic, length, rmax):
    """Pairs in compressed rows: one scan of the cells around each particle.

    The scan stores each row's neighbours in a scratch of ROW_CAPACITY slots
    per particle while it counts them; the rows are then copied to their place
    (separations recomputed from the positions, a subtraction per pair). A row
    longer than the capacity (a particle in a packed crowd) is scanned again
    with room for its count.
    """
    n = x.shape[0]
    rmax2 = rmax * rmax
    every = np.arange(n)
    slots = np.empty(n * ROW_CAPACITY, dtype=np.int32)
    counts = _candidates(x, cid, cell_start, ncell, periodic, length, rmax2, every, ROW_CAPACITY, slots)
    start = np.zeros(n + 1, dtype=np.int64)
    np.cumsum(counts, out=start[1:])
    m = int(start[n])
    nbr = np.empty(m, dtype=np.int32)
    sep = np.empty((m, 3))
    dist = np.empty(m)
    long_rows = np.nonzero(counts > ROW_CAPACITY)[0]
    short = every if not len(long_rows) else np.nonzero(counts <= ROW_CAPACITY)[0]
    if len(long_rows):
        # the short rows keep their slots at their own index; the scan writes the long ones afresh
        slots_short = slots.reshape(n, ROW_CAPACITY)[short].ravel()
        _compact(x, periodic, length, start, short, ROW_CAPACITY, slots_short, nbr, sep, dist)
        wide = int(counts.max())
        more = np.empty(len(long_rows) * wide, dtype=np.int32)
        _candidates(x, cid, cell_start, ncell, periodic, length, rmax2, long_rows, wide, more)
        _compact(x, periodic, length, start, long_rows, wide, more, nbr, sep, dist)
    else:
        _compact(x, periodic, length, start, every, ROW_CAPACITY, slots, nbr, sep, dist)
    return start, nbr, sep, dist


@njit(cache=True, parallel=True)
def _near(x, source, cid, cell_start, order, ncell, periodic, length, rmax2):
    """Whether each particle is a source or closer than sqrt(rmax2) to one (``order``: the sources by cell)."""
    n = x.shape[0]
    out = np.zeros(n, dtype=np.bool_)
    for i in prange(n):
        if source[i]:
            out[i] = True
            continue
        cells = np.empty(27, dtype=np.int64)
        found = False
        for q in range(_around(cid[i], ncell, periodic, cells)):
            cc = cells[q]
            for s in range(cell_start[cc], cell_start[cc + 1]):
                j = order[s]
                dx = _image(x[i, 0] - x[j, 0], length[0], periodic[0])
                dy = _image(x[i, 1] - x[j, 1], length[1], periodic[1])
                dz = _image(x[i, 2] - x[j, 2], length[2], periodic[2])
                if dx * dx + dy * dy + dz * dz < rmax2:
                    found = True
                    break
            if found:
                break
        out[i] = found
    return out


def within(x, source, radius, lo, hi, periodic):
    """Mask of the particles closer than ``radius`` (m) to some ``source`` particle (sources included).

    ``x`` (N, 3) in m, ``source`` (N,) bool; O(N) on cells ``radius`` wide.
    """
    periodic = np.asarray(periodic, dtype=np.bool_)
    lo = np.asarray(lo, dtype=np.float64)
    hi = np.asarray(hi, dtype=np.float64)
    origin, width, ncell = _grid(x, radius, lo, hi, periodic)
    cid = _cell_ids(x, origin, width, ncell, periodic)
    src = np.nonzero(source)[0]
    # Only the sources are binned: a cell without one is skipped at once.
    perm, cell_start = _counting_sort(cid[src], int(np.prod(ncell)))
    return _near(x, np.asarray(source, dtype=np.bool_), cid, cell_start, src[perm], ncell, periodic, hi - lo, radius * radius)


def sort_order(x, h, lo, hi, periodic):
    """Permutation that sorts particles by cell (apply it to every particle array)."""
    periodic = np.asarray(periodic, dtype=np.bool_)
    origin, width, ncell = _grid(x, SUPPORT * h / REACH, lo, hi, periodic, REACH)
    cid = _cell_ids(x, origin, width, ncell, periodic)
    perm, _ = _counting_sort(cid, int(np.prod(ncell)))
    return perm


def find_pairs(x, h, lo, hi, periodic):
    """All pairs closer than the kernel support 2 h, as a :class:`Pairs`.

    ``x`` (N, 3) in m; ``lo``, ``hi`` bound the periodic directions. Works for
    any order of ``x``; memory access is local when ``x`` is sorted by
    :func:`sort_order` first.
    """
    periodic = np.asarray(periodic, dtype=np.bool_)
    lo = np.asarray(lo, dtype=np.float64)
    hi = np.asarray(hi, dtype=np.float64)
    origin, width, ncell = _grid(x, SUPPORT * h / REACH, lo, hi, periodic, REACH)
    cid = _cell_ids(x, origin, width, ncell, periodic)
    # The pair loop needs particles grouped by cell: use the sorted copy and map back.
    perm, cell_start = _counting_sort(cid, int(np.prod(ncell)))
    xs = np.ascontiguousarray(x[perm])
    count, nbr, sep, dist = _pairs(xs, cid[perm], cell_start, ncell, periodic, hi - lo, SUPPORT * h)
    if np.all(perm == np.arange(len(perm))):
        return Pairs(count, nbr, sep, dist)
    # Rows back in the caller's order (only when x was not sorted).
    inv = np.empty_like(perm)
    inv[perm] = np.arange(len(perm))
    counts = np.diff(count)[inv]
    start = np.zeros(len(perm) + 1, dtype=np.int64)
    np.cumsum(counts, out=start[1:])
    rows = np.concatenate([np.arange(count[k], count[k + 1]) for k in inv]) if len(perm) else np.zeros(0, np.int64)
    return Pairs(start, perm[nbr[rows]].astype(np.int32), sep[rows], dist[rows])
