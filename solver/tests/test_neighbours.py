"""Neighbour search and the reach test (neighbours.within) equal brute force, with and without periodic directions."""
import numpy as np
import pytest

from solver.sph import neighbours


def _brute(x, rmax, lo, hi, periodic):
    d = x[:, None, :] - x[None, :, :]
    for k in range(3):
        if periodic[k]:
            length = hi[k] - lo[k]
            d[..., k] -= length * np.round(d[..., k] / length)
    r = np.sqrt((d * d).sum(-1))
    np.fill_diagonal(r, np.inf)
    return [set(np.nonzero(row < rmax)[0]) for row in r]


@pytest.mark.parametrize("periodic", [(False, False, False), (True, False, True), (True, True, True)])
@pytest.mark.parametrize("seed", [0, 1])
def test_pairs_equal_brute_force(periodic, seed):
    rng = np.random.default_rng(seed)
    lo, hi = np.zeros(3), np.array([1.0, 0.8, 0.9])
    x = lo + rng.random((700, 3)) * (hi - lo)
    h = 0.06
    nb = neighbours.find_pairs(x, h, lo, hi, periodic)
    ref = _brute(x, 2 * h, lo, hi, periodic)
    for i in range(len(x)):
        got = nb.nbr[nb.start[i]:nb.start[i + 1]]
        assert set(got.tolist()) == ref[i]
        assert len(got) == len(ref[i])  # no duplicates
        # stored separations are the minimum images
        sep = nb.dx[nb.start[i]:nb.start[i + 1]]
        assert np.allclose(np.linalg.norm(sep, axis=1), nb.r[nb.start[i]:nb.start[i + 1]])
        assert (nb.r[nb.start[i]:nb.start[i + 1]] < 2 * h).all()


def test_rows_longer_than_the_scratch_capacity_equal_brute_force():
    # a crowd of 400 particles within a ball of radius h (every row far over ROW_CAPACITY) next to a sparse cloud
    rng = np.random.default_rng(7)
    h = 0.05
    crowd = rng.normal(size=(400, 3))
    crowd = 0.5 + h * crowd / np.linalg.norm(crowd, axis=1)[:, None] * rng.random((400, 1)) ** (1 / 3)
    x = np.vstack([crowd, rng.random((300, 3))])
    nb = neighbours.find_pairs(x, h, np.zeros(3), np.ones(3), (False,) * 3)
    ref = _brute(x, 2 * h, np.zeros(3), np.ones(3), (False,) * 3)
    assert nb.counts.max() > neighbours.ROW_CAPACITY
    for i in range(len(x)):
        row = slice(nb.start[i], nb.start[i + 1])
        assert sorted(nb.nbr[row].tolist()) == sorted(ref[i])
        np.testing.assert_allclose(nb.dx[row], x[i] - x[nb.nbr[row]], rtol=0, atol=1e-15)
        np.testing.assert_allclose(nb.r[row], np.linalg.norm(nb.dx[row], axis=1), rtol=1e-15)


def test_sort_order_groups_cells_and_keeps_pairs():
    rng = np.random.default_rng(5)
    x = rng.random((2000, 3))
    h = 0.04
    perm = neighbours.sort_order(x, h, np.zeros(3), np.ones(3), (False,) * 3)
    assert sorted(perm.tolist()) == list(range(len(x)))
    xs = x[perm]
    cell = np.floor((xs - xs.min(0)) / (2 * h / neighbours.REACH)).astype(int)
    key = (cell[:, 0] * 1000 + cell[:, 1]) * 1000 + cell[:, 2]
    assert (np.diff(key) >= 0).all()  # sorted by cell
    before = neighbours.find_pairs(x, h, np.zeros(3), np.ones(3), (False,) * 3)
    after = neighbours.find_pairs(xs, h, np.zeros(3), np.ones(3), (False,) * 3)
    assert before.nbr.size == after.nbr.size


def test_periodic_direction_too_short_is_refused():
    with pytest.raises(ValueError, match="periodic direction x"):
        neighbours.find_pairs(np.random.default_rng(0).random((50, 3)) * 0.1, 0.02, np.zeros(3), np.full(3, 0.1), (True, False, False))


@pytest.mark.parametrize("periodic", [(False, False, False), (True, False, True)])
def test_within_equals_brute_force(periodic):
    rng = np.random.default_rng(3)
    lo, hi = np.zeros(3), np.array([1.0, 0.8, 0.9])
    x = lo + rng.random((900, 3)) * (hi - lo)
    source = rng.random(900) < 0.05
    radius = 0.12
    d = x[:, None, :] - x[None, source, :]
    for k in range(3):
        if periodic[k]:
            d[..., k] -= (hi[k] - lo[k]) * np.round(d[..., k] / (hi[k] - lo[k]))
    ref = (np.sqrt((d * d).sum(-1)) < radius).any(axis=1) | source
    got = neighbours.within(x, source, radius, lo, hi, periodic)
    assert got.dtype == np.bool_ and (got == ref).all()
    assert 0 < ref.sum() < len(x)  # the test means something: some in reach, some not
