"""Distribution statistics of aggregates and fibres (solver/measure/statistics.py; paper Figs. 8-10 and 11-16).

Setup: constructed point sets with exact answers (a slab's members, fibres all along one axis, a ring of
tangential fibres), samples from known distributions (Weibull, isotropic directions, uniform discs), and a
synthetic "pancake" spread: N = 20,000 particles uniform in the volume under h(r) = h0 (1 - r^2 / R^2)
(R = 0.3 m, h0 = 30 mm, about the paper's 17 s spread; r0 = (V / N)^(1/3) = 6.0 mm, the paper's 6.2 mm), 26 % of
them aggregates of two classes (Mix 1: 3,831 of 23,581), either a random subset (homogeneous), or moved down
(settled), or drawn towards the centre (radially sorted, no settling).
Reference: geometry to round-off; the distributions' parameters and their asymptotic standard errors; the exact
expectations of the synthetic spreads (a mean height ratio of 2/3 for z = h u^2 against z = h u, u uniform).
Verdict: geometry to round-off; estimates within 4 standard errors (two-sided false-failure probability 6e-5 per
check); a p-value under its null hypothesis above 0.001 (a test checking m of them fails for a random seed with
probability ~m / 1000, at most ~1.5 % here); rejection rates under the null within binomial 3-sigma bounds of the
nominal 5 %; significant signals at p < 1e-4 or far below (each test says why). The seeds are fixed, so
each test is deterministic, but the tolerances are not tuned to them: the suite was also run with 25 other seed
offsets.
"""
import math

import numpy as np
import pytest
from scipy import stats

from solver.measure import statistics as st
from solver.core.species import FIBRE_TAG0
from solver.core.particles import FLUID, WALL

R, H0, N = 0.3, 0.03, 20_000
R0 = (math.pi * R**2 * H0 / 2 / N) ** (1 / 3)  # the pancake's volume pi R^2 h0 / 2 over N particles


def height(r):
    return H0 * (1.0 - (r / R) ** 2)


def pancake(seed, n=N, mode="homogeneous", fraction=0.26):
    """(x, tag) of a synthetic spread: uniform in the volume under h(r), aggregates of tags 1 and 2.

    mode "settled": the aggregates' heights are redrawn as h(r) u^2 (paste: h(r) u), "inward": the aggregates are
    chosen with probability proportional to 1 - r / R (their heights stay those of the volume-uniform cloud)."""
    rng = np.random.default_rng(seed)
    pts = []
    while sum(len(p) for p in pts) < n:
        q = rng.uniform(-R, R, size=(2 * n, 3))
        q[:, 2] = rng.uniform(0.0, H0, 2 * n)
        r = np.hypot(q[:, 0], q[:, 1])
        pts.append(q[(r < R) & (q[:, 2] < height(r))])
    x = np.concatenate(pts)[:n]
    r = np.hypot(x[:, 0], x[:, 1])
    m = int(round(fraction * n))
    if mode == "inward":
        w = 1.0 - r / R
        agg = rng.choice(n, size=m, replace=False, p=w / w.sum())
    else:
        agg = rng.choice(n, size=m, replace=False)
    tag = np.zeros(n, dtype=np.int32)
    tag[agg] = 1 + (rng.random(m) < 11 / 26)  # Mix 1: 15 % of 10 mm, 11 % of 8 mm
    if mode == "settled":
        x[agg, 2] = height(r[agg]) * rng.random(m) ** 2
    return x, tag


def isotropic(m, rng):
    p = rng.normal(size=(m, 3))
    return p / np.linalg.norm(p, axis=1)[:, None]


# --- sections ------------------------------------------------------------------------------------------------------

def test_section_selects_the_slab():
    """Points placed at known in-plane coordinate s and offset d from the plane at 60 deg about an off-origin axis:
    exactly those with |d| <= t/2 are selected, with their s, height and d back to round-off."""
    angle, t, centre = math.radians(60.0), 0.02, (0.05, -0.02)
    e, nrm = np.array([math.cos(angle), math.sin(angle)]), np.array([-math.sin(angle), math.cos(angle)])
    s = np.repeat(np.linspace(-0.25, 0.25, 11), 6)
    d = np.tile([-0.0110, -0.0099, -0.004, 0.0, 0.0099, 0.0110], 11)  # inside: |d| < 10 mm by 0.1 mm; outside by 1 mm
    z = np.linspace(0.001, 0.03, s.size)
    x = np.column_stack([centre[0] + s * e[0] + d * nrm[0], centre[1] + s * e[1] + d * nrm[1], z + 0.002])
    cut = st.section(x, angle, t, centre, z_base=0.002)
    inside = np.abs(d) < 0.5 * t
    assert np.array_equal(cut.mask, inside) and inside.sum() == 44
    assert np.allclose(cut.s, s[inside], atol=1e-15) and np.allclose(cut.offset, d[inside], atol=1e-15)
    assert np.allclose(cut.height, z[inside], atol=1e-15)
    # the plane at angle + pi is the same slab with s reversed; angle 0 is the slab |y| <= t/2 with s = x
    back = st.section(x, angle + math.pi, t, centre, 0.002)
    assert np.array_equal(back.mask, cut.mask) and np.allclose(back.s, -cut.s, atol=1e-15)
    rng = np.random.default_rng(0)
    q = rng.uniform(-0.3, 0.3, size=(5000, 3))
    a = st.section(q, 0.0, t)
    assert np.array_equal(a.mask, np.abs(q[:, 1]) <= 0.01) and np.array_equal(a.s, q[a.mask, 0])
    # the three default planes: A, B, C at 0, 60, 120 deg, 20 mm
    assert [c.angle for c in st.sections(q)] == pytest.approx([0.0, math.pi / 3, 2 * math.pi / 3], abs=0.0)
    assert all(c.thickness == 0.02 for c in st.sections(q))
    with pytest.raises(ValueError, match="thickness"):
        st.section(q, 0.0, 0.0)


# --- Weibull fit ---------------------------------------------------------------------------------------------------

def test_weibull_fit_recovers_shape_and_scale():
    """n = 2000 draws of Weibull(k = 1.7, lambda = 0.21 m): k and lambda within 4 asymptotic se (se(k) = 0.78 k /
    sqrt(n) = 1.7 % of k, se(lambda) = 1.05 lambda / (k sqrt n) = 1.4 %); the estimate is scipy's MLE (likelihood at
    least scipy's, parameters within 1e-4 relative: scipy's optimiser stops earlier); the fit is not rejected."""
    k, lam, n = 1.7, 0.21, 2000
    r = stats.weibull_min.rvs(k, scale=lam, size=n, random_state=np.random.default_rng(1))
    fit = st.weibull_fit(r)
    assert fit.se_shape / fit.shape == pytest.approx(math.sqrt(6 / math.pi**2 / n), rel=1e-12)  # 0.78 / sqrt(n)
    assert abs(fit.shape - k) < 4 * fit.se_shape and abs(fit.scale - lam) < 4 * fit.se_scale
    ks, _, ls = stats.weibull_min.fit(r, floc=0.0)
    assert fit.shape == pytest.approx(ks, rel=1e-4) and fit.scale == pytest.approx(ls, rel=1e-4)
    ll = lambda a, b: stats.weibull_min.logpdf(r, a, 0.0, b).sum()  # noqa: E731
    assert ll(fit.shape, fit.scale) >= ll(ks, ls) - 1e-9
    assert fit.ks_pvalue > 0.001 and fit.n == n and fit.n_mc == st.N_MC and fit.loc == 0.0
    # a fixed loc is subtracted before the fit
    shifted = st.weibull_fit(r + 0.05, loc=0.05, n_mc=0)
    assert shifted.shape == pytest.approx(fit.shape, rel=1e-9) and shifted.loc == 0.05
    with pytest.raises(ValueError, match="above loc"):
        st.weibull_fit(np.array([0.0, 0.1, 0.2]))


def test_weibull_standard_errors_are_honest():
    """300 samples of n = 200 from Weibull(1.3, 1): the spread of the estimates matches the asymptotic se within
    12 % (the sd of 300 estimates is itself known to 1 / sqrt(2 * 299) = 4 %; 12 % is 3 of those)."""
    rng = np.random.default_rng(2)
    fits = [st.weibull_fit(stats.weibull_min.rvs(1.3, size=200, random_state=rng), n_mc=0) for _ in range(300)]
    k = np.array([f.shape for f in fits])
    lam = np.array([f.scale for f in fits])
    se_k, se_l = st.weibull_se(1.3, 1.0, 200)
    assert k.std(ddof=1) == pytest.approx(se_k, rel=0.12) and lam.std(ddof=1) == pytest.approx(se_l, rel=0.12)


def test_weibull_goodness_of_fit_has_its_size_and_power():
    """Under the null (200 Weibull samples, n = 50), the bootstrap p-value rejects at 5 % at a rate within binomial
    3-sigma bounds of 5 % ([0.5 %, 9.6 %] over 200), while the plain KS p-value, blind to the fitted parameters, is
    far too conservative (under 2 %). A uniform r_s (a homogeneous flat disc's section) is rejected at n = 160
    (the paper's section size): the power at 5 % was measured 0.98 (0.80 at 1 %) over 200 other samples, so at
    least 17 rejections of 20 are required (P(16 or fewer) = 8e-4 at power 0.98)."""
    rng = np.random.default_rng(3)
    fits = [st.weibull_fit(stats.weibull_min.rvs(1.5, size=50, random_state=rng), n_mc=199, seed=i) for i in range(200)]
    mc = np.mean([f.ks_pvalue < 0.05 for f in fits])
    plain = np.mean([f.ks_pvalue_plain < 0.05 for f in fits])
    assert 0.005 <= mc <= 0.096 and plain < 0.02
    rejected = sum(st.weibull_fit(rng.uniform(0.0, R, 160), n_mc=199, seed=i).ks_pvalue < 0.05 for i in range(20))
    assert rejected >= 17


def test_histogram_density_integrates_to_one():
    rng = np.random.default_rng(4)
    v = rng.uniform(0.0, 0.3, 1000)
    counts, density = st.histogram(v, np.linspace(0.0, 0.3, 13))
    assert counts.sum() == 1000 and np.sum(density * 0.025) == pytest.approx(1.0, abs=1e-12)


# --- homogeneity between sections and against the paste -------------------------------------------------------------

def test_holm():
    """Holm on (0.01, 0.04, 0.03): sorted 0.01 * 3, 0.03 * 2, 0.04 * 1, made non-decreasing: 0.03, 0.06, 0.06;
    (0.5, 0.9): 0.5 * 2 = 1 caps, and 0.9 is raised to it (non-decreasing): 1, 1; (0.2, 0.001): 0.2, 0.002."""
    assert st.holm([0.01, 0.04, 0.03]) == pytest.approx([0.03, 0.06, 0.06], abs=1e-15)
    assert st.holm([0.5, 0.9]) == pytest.approx([1.0, 1.0], abs=1e-15)
    assert st.holm([0.2, 0.001]) == pytest.approx([0.2, 0.002], abs=1e-15)


def test_homogeneous_spread_sections_agree():
    """A homogeneous pancake: the aggregates (~290 a section) are distributed alike along A, B and C and like the
    paste of their slab (fixed seed: all p > 0.001); over 60 independent spreads the pairwise KS rejects at 5 % no
    more often than 10 % of the 180 tests (nominal 5 %, sd 1.6 %; the shared near-axis particles and the KS's
    discreteness only make it rarer), and the aggregates-vs-paste tests likewise."""
    x, tag = pancake(5)
    kind = np.full(len(x), FLUID, dtype=np.int8)
    walls = np.column_stack([np.linspace(-R, R, 50), np.zeros(50), np.full(50, -0.003)])  # a plate row, ignored
    res = st.aggregate_sections(np.vstack([x, walls]), np.concatenate([tag, np.zeros(50, np.int32)]),
                                kind=np.concatenate([kind, np.full(50, WALL, np.int8)]))
    assert [s.name for s in res.sections] == ["A", "B", "C"]
    assert all(250 < s.radial.size < 340 for s in res.sections)  # 8 t / (3 pi R) * 26 % * N = 294
    assert np.all(res.between.ks_pvalue > 0.001) and res.between.ad_pvalue > 0.001
    for s in res.sections:
        assert s.vs_paste_radial.ks_pvalue > 0.001 and s.vs_paste_height.ks_pvalue > 0.001
        assert s.counts.sum() == s.radial.size and np.all(s.radial <= s.edges[-1])
        assert s.fit is not None and s.fit.n == s.radial.size
    rejected = paste_rejected = 0
    for seed in range(100, 160):
        x, tag = pancake(seed, n=10_000)
        r = st.aggregate_sections(x, tag, n_mc=0)
        rejected += int(np.sum(r.between.ks_pvalue < 0.05))
        paste_rejected += sum(s.vs_paste_radial.ks_pvalue < 0.05 for s in r.sections)
    assert rejected <= 18 and paste_rejected <= 18


def test_settled_aggregates_are_detected_in_the_sections():
    """Aggregates moved down (z = h u^2 instead of h u): every section's aggregates differ from their paste in
    height, mean ratio 2/3 within 4 se (the slab holds both at the same radii) and KS p < 1e-4 (measured 5e-6 at
    worst, 1e-14 typically, over 26 seeds: ~290 aggregates against ~840 paste, KS distance ~0.2), but not along the
    section (p > 0.001)."""
    x, tag = pancake(6, mode="settled")
    for s in st.aggregate_sections(x, tag, n_mc=0).sections:
        assert s.vs_paste_height.ks_pvalue < 1e-4
        assert abs(s.vs_paste_height.mean_ratio - 2 / 3) < 4 * s.vs_paste_height.mean_ratio_se
        assert s.vs_paste_radial.ks_pvalue > 0.001


# --- segregation per snapshot ---------------------------------------------------------------------------------------

def test_vertical_rank_has_mean_one_half_for_any_random_subset():
    """Columns of 1 to 30 particles: zeta = (rank + 1/2) / m, so each column's zeta average exactly 1/2; a random
    subset's mean is 1/2 within 4 se whatever the heights; a column of three is (1/6, 1/2, 5/6) bottom to top."""
    x = np.array([[0.001, 0.001, 0.03], [0.002, 0.002, 0.01], [0.003, 0.001, 0.02], [0.05, 0.05, 0.01]])
    assert st.vertical_rank(x, 0.01) == pytest.approx([5 / 6, 1 / 6, 1 / 2, 1 / 2], abs=1e-15)
    x, _ = pancake(7)
    zeta = st.vertical_rank(x, 2 * R0)
    assert zeta.mean() == pytest.approx(0.5, abs=1e-12)
    sub = np.random.default_rng(7).random(len(x)) < 0.1
    assert abs(zeta[sub].mean() - 0.5) < 4 * zeta[sub].std() / math.sqrt(sub.sum())


def test_segregation_homogeneous():
    """A homogeneous pancake: both classes' height, radius and vertical-rank ratios to the paste within 4 se of 1,
    KS p > 0.001 (fixed seed)."""
    x, tag = pancake(8)
    seg = st.segregation(x, tag, column=2 * R0)
    assert list(seg.tags) == [1, 2] and seg.n.sum() + seg.n_paste == N
    for name in ("height", "radius", "rank"):
        ratio, se, p = (getattr(seg, f"{name}_{f}") for f in ("ratio", "ratio_se", "pvalue"))
        assert np.all(np.abs(ratio - 1.0) < 4 * se) and np.all(se < 0.03) and np.all(p > 0.001), name


def test_segregation_settled():
    """Aggregates at z = h u^2 against the paste's h u: mean height ratio 2/3 exactly in expectation (the same
    radial distribution; E u^2 / E u = (1/3) / (1/2)), found within 4 se; the vertical rank falls too; KS p
    < 1e-10 for both; radially nothing (within 4 se of 1)."""
    x, tag = pancake(9, mode="settled")
    seg = st.segregation(x, tag, column=2 * R0)
    assert np.all(np.abs(seg.height_ratio - 2 / 3) < 4 * seg.height_ratio_se)
    assert np.all(seg.rank_ratio < 1.0 - 10 * seg.rank_ratio_se)
    assert np.all(seg.height_pvalue < 1e-10) and np.all(seg.rank_pvalue < 1e-10)
    assert np.all(np.abs(seg.radius_ratio - 1.0) < 4 * seg.radius_ratio_se)


def test_segregation_radial_sorting_is_not_settling():
    """Aggregates gathered towards the thick centre, heights those of the paste at the same place: the mean radius
    falls (by ~28 se at this size) and the mean height rises (by ~12 se; required > 6 se: the height ratio alone
    would read this as aggregates rising),
    while the vertical rank ratio stays within 4 se of 1: no settling, as built."""
    x, tag = pancake(10, mode="inward")
    seg = st.segregation(x, tag, column=2 * R0)
    assert np.all(seg.radius_ratio < 1.0 - 10 * seg.radius_ratio_se) and np.all(seg.radius_pvalue < 1e-10)
    assert np.all(seg.height_ratio > 1.0 + 6 * seg.height_ratio_se)
    assert np.all(np.abs(seg.rank_ratio - 1.0) < 4 * seg.rank_ratio_se)


def test_segregation_series_and_fibre_class():
    """Frames stacked to (T, K); fibre ends are one pooled class reported under FIBRE_TAG0; without a column the
    rank fields are NaN; the walls of a frame are dropped by ``kind``."""
    x, tag = pancake(11, n=5000)
    tag = tag.copy()
    ends = np.nonzero(tag == 0)[0][:200]
    tag[ends] = FIBRE_TAG0 + np.repeat(np.arange(100), 2)
    kind = np.zeros(len(x), dtype=np.int8)
    kind[:10] = WALL
    ser = st.segregation_series([(x, tag, kind), (x + [0, 0, 0.0], tag, kind), (x, tag, kind)])
    assert list(ser.tags) == [1, 2, FIBRE_TAG0] and ser.height_ratio.shape == (3, 3)
    assert ser.n[0, 2] == 200 - np.sum(kind[ends] == WALL)
    assert np.all(np.isnan(ser.rank_ratio)) and np.array_equal(ser.n_paste, [ser.n_paste[0]] * 3)
    assert np.all(ser.height_ratio[0] == ser.height_ratio[1])


def test_fraction_profile():
    """A random 26 % subset of a uniform disc is 26 % in every annulus (within 4 binomial se; chi-square p > 0.001);
    a subset thinned towards the rim (chosen with probability 1 - r / R) is rejected (p < 1e-10)."""
    rng = np.random.default_rng(12)
    r = R * np.sqrt(rng.random(20_000))
    edges = np.linspace(0.0, R, 11)
    flat = st.fraction_profile(r, rng.random(r.size) < 0.26, edges)
    assert flat.n_total.sum() == r.size and np.all(np.abs(flat.fraction - 0.26) < 4 * flat.se + 1e-3)
    assert flat.dof == 9 and flat.pvalue > 0.001
    inward = st.fraction_profile(r, rng.random(r.size) < 0.5 * (1.0 - r / R), edges)
    assert inward.pvalue < 1e-10 and inward.fraction[0] > inward.fraction[-1]


# --- fibres --------------------------------------------------------------------------------------------------------

def test_fibre_geometry_from_ends():
    """Ends c -/+ (L/2) p in either order: centres, lengths and +-p (p_z >= 0) back to round-off; across a periodic
    boundary the nearest image is used."""
    rng = np.random.default_rng(13)
    m, length = 50, 0.03
    p, c = isotropic(m, rng), rng.uniform(-0.2, 0.2, size=(m, 3))
    a, b = c - 0.5 * length * p, c + 0.5 * length * p
    swap = rng.random(m) < 0.5
    x = np.vstack([np.where(swap[:, None], b, a), np.where(swap[:, None], a, b)])
    g = st.fibre_geometry(x, np.arange(m), np.arange(m, 2 * m))
    assert np.allclose(g.centres, c, atol=1e-15) and np.allclose(g.lengths, length, rtol=1e-13)
    assert np.all(g.directions[:, 2] >= 0.0) and np.allclose(np.abs(np.sum(g.directions * p, axis=1)), 1.0, atol=1e-13)
    box = np.array([0.1, 0.0, 0.0])
    y = np.array([[0.099, 0.0, 0.0], [0.009, 0.0, 0.0]])  # 10 mm apart through the periodic boundary x = 0.1 = 0
    gp = st.fibre_geometry(y, [0], [1], period=box)
    assert gp.lengths == pytest.approx([0.010], abs=1e-15) and gp.directions[0] == pytest.approx([1.0, 0.0, 0.0])


def test_isotropic_fibres():
    """M = 20,000 isotropic directions: A within 4 se of I/3 per component (se returned matches the analytic
    sqrt(4/45 / M) on the diagonal, sqrt(1/15 / M) off it, within 5 %), tr A = 1, every eigenvalue within
    ||A - I/3||_F <= 4 sqrt(2 / (3 M)) of 1/3 (E ||A - I/3||_F^2 = 2 / (3 M)), Bingham p > 0.001; phi, theta, psi
    distributed as for isotropy (KS p > 0.001) and their histograms match the isotropic counts (chi-square p > 0.001)."""
    rng = np.random.default_rng(14)
    m = 20_000
    p = isotropic(m, rng) * rng.choice([-1.0, 1.0], size=(m, 1))
    o = st.orientation_tensor(p)
    ref = np.where(np.eye(3, dtype=bool), math.sqrt(4 / 45 / m), math.sqrt(1 / 15 / m))
    assert np.allclose(o.se, ref, rtol=0.05)
    assert np.all(np.abs(o.tensor - np.eye(3) / 3) < 4 * o.se) and np.trace(o.tensor) == pytest.approx(1.0, abs=1e-12)
    assert np.all(np.abs(o.eigenvalues - 1 / 3) < 4 * math.sqrt(2 / (3 * m))) and np.all(np.diff(o.eigenvalues) <= 0)
    assert o.bingham_pvalue > 0.001
    centres = np.column_stack([rng.uniform(-R, R, (m, 2)), np.zeros(m)])
    ang = st.fibre_angles(p, centres)
    assert ang.phi.min() >= 0.0 and ang.phi.max() < math.pi and ang.theta.max() <= math.pi / 2 and ang.psi.max() <= math.pi / 2
    for name, h in st.angle_histograms(ang).items():
        assert h.counts.sum() == m and h.expected.sum() == pytest.approx(m, rel=1e-12)
        assert h.ks_pvalue > 0.001, name
        assert stats.chisquare(h.counts, h.expected).pvalue > 0.001, name


def test_bingham_test_has_its_size_at_mix2_fibre_count():
    """400 isotropic sets of Mix 2's 118 fibres: Bingham's chi2(5) test rejects at 5 % at a rate within binomial
    3-sigma bounds ([1.7 %, 8.3 %])."""
    rng = np.random.default_rng(15)
    rate = np.mean([st.orientation_tensor(isotropic(118, rng)).bingham_pvalue < 0.05 for _ in range(400)])
    assert 0.017 <= rate <= 0.083


def test_aligned_fibres():
    """All fibres along +-x: A = diag(1, 0, 0), eigenvalues (1, 0, 0) with e_x the first axis, phi = theta = 0, all
    to round-off; Bingham rejects isotropy (p < 1e-10)."""
    m = 100
    p = np.zeros((m, 3))
    p[:, 0] = np.where(np.arange(m) % 2, 1.0, -1.0)
    o = st.orientation_tensor(p)
    assert np.array_equal(o.tensor, np.diag([1.0, 0.0, 0.0])) and o.eigenvalues == pytest.approx([1, 0, 0], abs=1e-15)
    assert abs(o.eigenvectors[0, 0]) == pytest.approx(1.0, abs=1e-15) and o.bingham_pvalue < 1e-10
    ang = st.fibre_angles(p)
    assert np.all(ang.phi == 0.0) and np.all(ang.theta == 0.0) and ang.psi is None
    hist = st.angle_histograms(ang)
    assert hist["phi"].counts[0] == m and hist["phi"].ks_pvalue < 1e-10 and "psi" not in hist


def test_ring_of_tangential_fibres_in_the_local_frame():
    """Fibres on a circle about the axis: tangential ones are A = diag(1/2, 1/2, 0) in Cartesian components (the
    ring is isotropic in the plane) but diag(0, 1, 0) in (r, phi, z) with psi = pi/2; radial ones diag(1, 0, 0)
    and psi = 0; a fibre tilted by 30 deg out of the plane has theta = 30 deg. All to round-off."""
    m = 360
    a = 2 * np.pi * (np.arange(m) + 0.5) / m
    c = np.column_stack([0.2 * np.cos(a) + 0.01, 0.2 * np.sin(a) - 0.02, np.full(m, 0.01)])
    tang = np.column_stack([-np.sin(a), np.cos(a), np.zeros(m)])
    rad = np.column_stack([np.cos(a), np.sin(a), np.zeros(m)])
    centre = (0.01, -0.02)
    assert np.allclose(st.orientation_tensor(tang).tensor, np.diag([0.5, 0.5, 0.0]), atol=1e-14)
    local = st.orientation_tensor(st.cylindrical_directions(tang, c, centre)).tensor
    assert np.allclose(local, np.diag([0.0, 1.0, 0.0]), atol=1e-14)
    assert np.allclose(st.fibre_angles(tang, c, centre).psi, np.pi / 2, atol=1e-7)
    assert np.allclose(st.orientation_tensor(st.cylindrical_directions(rad, c, centre)).tensor, np.diag([1.0, 0, 0]), atol=1e-14)
    assert np.allclose(st.fibre_angles(rad, c, centre).psi, 0.0, atol=1e-7)
    tilt = np.array([[math.cos(math.pi / 6), 0.0, math.sin(math.pi / 6)]])
    assert st.fibre_angles(tilt).theta == pytest.approx([math.pi / 6], abs=1e-15)


def test_radial_density_of_a_uniform_disc():
    """20,000 fibre centres uniform over a disc of R = 0.3 m: number density M / (pi R^2) = 70,736 / m^2 in every
    annulus within 4 Poisson se; the annuli areas add up to pi R^2."""
    rng = np.random.default_rng(16)
    m = 20_000
    r, a = R * np.sqrt(rng.random(m)), 2 * np.pi * rng.random(m)
    pts = np.column_stack([r * np.cos(a), r * np.sin(a)])
    d = st.radial_density(pts, np.linspace(0.0, R, 11))
    assert d.counts.sum() == m and d.area.sum() == pytest.approx(math.pi * R**2, rel=1e-14)
    assert np.all(np.abs(d.density - m / (math.pi * R**2)) < 4 * d.se)
