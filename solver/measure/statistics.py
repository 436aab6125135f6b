"""Distribution statistics of aggregates and fibres (paper section 9: Figs. 8-10 for Mix 1, Figs. 11-16 for Mixes 2 and 4).

Pure functions over particle arrays, SI units throughout (m, rad). ``x`` is an (N, 3) array of positions, ``tag``
the particles' tags: 0 the paste, 1..K the aggregate classes (solver/effects/aggregates.py), FIBRE_TAG0 + j the two ends of
fibre j (solver/effects/fibres.py). The slump spreads on the plate z = z_base around the cone axis, the vertical through
``centre`` = (xc, yc). Functions that take ``kind`` keep only the fluid (kind == FLUID) when it is given, so a frame
read back with its walls can be passed as it is.

What the paper does (section 9.1) and what is chosen here
---------------------------------------------------------
"By cutting the simulated slump flow by diametrical planes (A, B and C as illustrated above in Fig. 8a) after 17 s
flow time, the statistics of the large aggregates (>= 8 mm) along these sections can be investigated" (Fig. 9), and
the histograms of Fig. 10 are fitted best by a Weibull distribution, "almost identical along the three
cross-sections". The paper gives neither the planes' angles, nor their thickness, nor the variable histogrammed.

- Planes (:data:`SECTION_ANGLES`): three vertical planes through the axis at 0, 60 and 120 deg from the x axis,
  named A, B, C. Equally spaced diametrical planes sample the spread evenly: every azimuth lies within 30 deg of a
  section, and each plane is a full diameter (both halves, s < 0 and s > 0).
- Thickness (:data:`SECTION_THICKNESS` = 20 mm, a slab |d| <= t/2 about the plane): a fixed physical thickness,
  so that sections of runs at different resolutions are the same cut of the concrete (a slab in units of r0 would
  change with resolution). 20 mm is twice the largest modelled aggregate (10 mm): every aggregate the plane itself
  cuts (centre within d/2 = 5 mm) is in, with one diameter of margin each side for the particles' packing noise;
  at the paper's resolution (r0 = (233.15 mm^3)^(1/3) = 6.2 mm) it is 3.2 r0, about three particle layers, so
  the count does not jump with the packing texture. It holds 2 t / (pi R) of a flat disc of radius R, 4.2 % at
  the 17 s spread (R ~ 0.3 m), and 8 t / (3 pi R) = 5.7 % of a pancake h0 (1 - r^2 / R^2): ~160 to 220 of Mix 1's
  3,831 aggregates per section, enough for a Weibull fit to ~6 % in shape (se(k)/k = 0.78 / sqrt(n)).
  Planes 60 deg apart share the particles within t of the axis (the rhombus where the slabs cross, ~4 % of a
  section at R = 0.3 m): tests between sections are then slightly conservative.
- Fitted variable: the distance from the axis along the section, r_s = |s| (m). It is positive (a Weibull's
  support), has a natural origin (the axis), and for an axisymmetric spread both halves of a diameter sample the
  same distribution. The Weibull is fitted with loc = 0 fixed (two parameters, shape k and scale lambda): a free
  loc makes the maximum-likelihood problem irregular (unbounded likelihood as loc -> min r_s for k < 1) and the
  fits of different sections incomparable. The signed coordinate s is kept for Fig. 9-style pictures.
  What to expect: along a slab of constant width the density of r_s is proportional to the layer's local height
  h(r), so a flat disc gives a uniform r_s (which the goodness of fit rejects as non-Weibull) and a pancake
  thicker at the centre a decreasing one. The fit describes the shape; homogeneity is what the tests judge.

Homogeneity and segregation (why these tests)
---------------------------------------------
The aggregate particles are chosen at random among the generated fluid (solver/effects/aggregates.py) and, if nothing
sorts them, stay a random subset of the fluid: their labels are exchangeable with the paste's. A two-sample test of
a class against the paste in the same region is then a permutation test, valid even though SPH particle positions
are correlated (packing) and not independent draws. Comparing with the paste in the same section or column also
removes the spread's geometry (an asymmetric front, a thicker centre), which a comparison between sections or
with the initial state does not. So:

- between sections (:func:`between_sections`): pairwise two-sample Kolmogorov-Smirnov on r_s (p-values, Holm
  adjusted for the three pairs), and the k-sample Anderson-Darling test (scipy.stats.anderson_ksamp, midrank) of
  all sections at once. A difference shared by the paste is the spread's shape, not segregation: run it on the
  paste too.
- against the paste in each section (:class:`SectionStats`): KS and AD on r_s and on the height above the plate.
- against the paste over the whole spread, per snapshot (:func:`segregation`, :func:`segregation_series`): mean
  height, mean distance from the axis and mean vertical rank in the particle's column (:func:`vertical_rank`) of
  each class over the paste's, with standard errors, and KS p-values class vs paste. The vertical rank
  zeta = (number of particles below it in its column + 1/2) / (particles in the column) has mean exactly 1/2 for
  any random subset whatever the column's height, so it isolates sinking or rising from radial sorting (a class
  that lags in the thick centre has a larger mean height without settling: the height ratio alone confuses both).
  Fibre ends, if any, are one more class (tag FIBRE_TAG0, all fibres pooled): steel is the heaviest constituent.
- radial profiles (:func:`fraction_profile`): the fraction of marked particles (a class, fibre ends) in annuli,
  with binomial standard errors and a chi-square test of homogeneity; against "the initial state" compare
  normalised radii r / R_front of two snapshots with :func:`compare`.

KS p-values of samples with ties (the vertical rank takes few values) are conservative; the AD p-values are
interpolated from tables and clipped to [0.001, 0.25] by scipy (a p-value printed 0.25 means "at least 0.25").

Fibres (Figs. 11-16)
--------------------
A fibre's direction p = (x_second - x_first) / |...| is sign-free (p and -p are the same fibre); it is stored with
p_z >= 0. The second-order orientation tensor A = <p p> (Advani & Tucker 1987) has trace 1, A = I/3 for an
isotropic set, diag(1, 0, 0) for fibres all along x; its eigenvalues (descending) and eigenvectors give the degree
and the axes of alignment. In a radial spreading flow the natural frame is the local cylindrical one (e_r, e_phi,
e_z) at each fibre's centre (:func:`cylindrical_directions`): a ring of tangential fibres is A = diag(1/2, 1/2, 0) in
Cartesian components, but diag(0, 1, 0) in the local frame. Isotropy is tested by Bingham's statistic
S = (15 M / 2) tr[(A - I/3)^2], asymptotically chi-square with 5 degrees of freedom for M isotropic fibres
(Bingham 1974, the test of uniformity of axial data; Mardia & Jupp, Directional Statistics, 2000). Angles
(:func:`fibre_angles`): in-plane phi = atan2(p_y, p_x) folded to [0, pi) (uniform if isotropic), out-of-plane
theta = asin|p_z| in [0, pi/2] from the horizontal (density cos theta if isotropic), and psi in [0, pi/2] between
the horizontal projection and the local radial direction (0 radial, pi/2 tangential; uniform if isotropic).
The fibre centres' number density over the spread is :func:`radial_density`: counts in annuli over the annulus
areas pi (r_{i+1}^2 - r_i^2), 1/m^2.
"""
import math
import warnings
from typing import NamedTuple

import numpy as np
from scipy import stats

from solver.core import species
from solver.core.species import FIBRE_TAG0
from solver.core.particles import FLUID

SECTION_NAMES = ("A", "B", "C")
SECTION_ANGLES = (0.0, math.pi / 3.0, 2.0 * math.pi / 3.0)  # rad from the x axis (paper Fig. 8a: A, B, C)
SECTION_THICKNESS = 0.020  # m: the slab |d| <= 10 mm about each plane (module docstring: why)
SECTION_BINS = 12  # ~13 aggregates a bin at the paper's ~160 per section (relative Poisson error ~28 %)
N_MC = 999  # Monte Carlo samples of the Weibull goodness of fit: p resolved to 0.001, its own se at p = 0.05 is 0.007
EULER_GAMMA = 0.5772156649015329


def _fluid(kind, *arrays):
    """The arrays restricted to the fluid when ``kind`` is given."""
    arrays = [np.asarray(a) for a in arrays]
    if kind is None:
        return arrays
    keep = np.asarray(kind) == FLUID
    return [a[keep] for a in arrays]


def radial_distance(x, centre=(0.0, 0.0)):
    """Horizontal distance r = |(x, y) - centre| from the cone axis (m), for (N, 2) or (N, 3) positions."""
    x = np.asarray(x, dtype=float)
    return np.hypot(x[:, 0] - centre[0], x[:, 1] - centre[1])


# --- diametrical sections (Figs. 8a, 9) ---------------------------------------------------------------------------

class Section(NamedTuple):
    """The particles of one slab: ``mask`` (N,) selects them; for those, ``s`` the signed coordinate along the plane
    from the axis (m), ``height`` z - z_base (m) and ``offset`` d the signed distance from the plane (m)."""
    angle: float
    thickness: float
    mask: np.ndarray
    s: np.ndarray
    height: np.ndarray
    offset: np.ndarray


def section(x, angle, thickness=SECTION_THICKNESS, centre=(0.0, 0.0), z_base=0.0):
    """The slab of the vertical plane through the axis at ``angle`` (rad from the x axis), ``thickness`` t (m) wide.

    With the in-plane direction e = (cos a, sin a, 0) and the normal n = (-sin a, cos a, 0), a particle at
    q = (x - xc, y - yc) has s = q . e and d = q . n, and is in the slab when |d| <= t/2 (paper Fig. 8a, planes A,
    B, C; Fig. 9 shows (s, height) of the aggregates in it). The planes at a and a + pi are the same slab with s
    reversed.
    """
    if not thickness > 0.0:
        raise ValueError(f"thickness = {thickness!r}: must be positive (m)")
    x = np.asarray(x, dtype=float)
    qx, qy = x[:, 0] - centre[0], x[:, 1] - centre[1]
    c, sn = math.cos(angle), math.sin(angle)
    s = qx * c + qy * sn
    d = -qx * sn + qy * c
    mask = np.abs(d) <= 0.5 * thickness
    return Section(float(angle), float(thickness), mask, s[mask], x[mask, 2] - z_base, d[mask])


def sections(x, angles=SECTION_ANGLES, thickness=SECTION_THICKNESS, centre=(0.0, 0.0), z_base=0.0):
    """:func:`section` for each angle (default: A, B, C at 0, 60 and 120 deg)."""
    return [section(x, a, thickness, centre, z_base) for a in angles]


# --- Weibull fit (Fig. 10) -----------------------------------------------------------------------------------------

class WeibullFit(NamedTuple):
    """Two-parameter Weibull fit of a positive sample, F(r) = 1 - exp(-((r - loc) / scale)^shape), loc fixed.

    ``shape`` k (-), ``scale`` lambda (units of the data), their asymptotic standard errors, ``n``; the
    Kolmogorov-Smirnov distance ``ks_statistic`` D = sup |F_n - F| to the fitted distribution and its p-value:
    ``ks_pvalue`` by parametric bootstrap (``n_mc`` refitted samples: the parameters were estimated from the same
    data), ``ks_pvalue_plain`` the textbook KS p-value that ignores that and is conservative (too large).
    """
    shape: float
    scale: float
    loc: float
    se_shape: float
    se_scale: float
    n: int
    ks_statistic: float
    ks_pvalue: float
    ks_pvalue_plain: float
    n_mc: int

    def pdf(self, r):
        return stats.weibull_min.pdf(r, self.shape, self.loc, self.scale)

    def cdf(self, r):
        return stats.weibull_min.cdf(r, self.shape, self.loc, self.scale)


def _weibull_mle(logs):
    """Maximum-likelihood Weibull shape and scale (loc 0) of each row of ``logs`` = ln(data), a (B, n) array.

    The shape solves the profile equation g(k) = sum(x^k ln x) / sum(x^k) - 1/k - mean(ln x) = 0 (g increases from
    -inf to max ln x - mean ln x > 0, one root), by Newton's method kept inside a bracket (bisection where a step
    leaves it), started from the moment estimate k0 = pi / (sqrt 6 sd(ln x)) (ln x is Gumbel with sd pi/(k sqrt 6)).
    Then lambda = (mean x^k)^(1/k). Weights are x^k / max x^k, so nothing overflows.
    """
    logs = np.atleast_2d(np.asarray(logs, dtype=float))
    mean = logs.mean(axis=1)
    top = logs.max(axis=1)
    u = logs - top[:, None]
    sd = logs.std(axis=1)
    if np.any(sd <= 0.0):
        raise ValueError("the Weibull fit needs at least two distinct values")
    k = math.pi / math.sqrt(6.0) / sd
    lo, hi = np.zeros_like(k), np.full_like(k, np.inf)
    for _ in range(200):
        w = np.exp(k[:, None] * u)
        s0 = w.sum(axis=1)
        m1 = (w * logs).sum(axis=1) / s0
        m2 = (w * logs * logs).sum(axis=1) / s0
        g = m1 - 1.0 / k - mean
        lo = np.where(g < 0.0, k, lo)
        hi = np.where(g > 0.0, k, hi)
        new = k - g / (m2 - m1 * m1 + 1.0 / (k * k))
        out = ~((new > lo) & (new < hi))
        new = np.where(out, np.where(np.isfinite(hi), 0.5 * (lo + hi), 2.0 * k), new)
        done = np.abs(new - k) <= 1e-12 * k
        k = new
        if done.all():
            break
    scale = np.exp(top + np.log(np.mean(np.exp(k[:, None] * u), axis=1)) / k)
    return k, scale


def _ks_weibull(sorted_data, k, scale):
    """KS distance of each sorted row to its Weibull(k, scale) CDF."""
    n = sorted_data.shape[1]
    f = -np.expm1(-((sorted_data / scale[:, None]) ** k[:, None]))
    i = np.arange(1, n + 1)
    return np.maximum(np.max(i / n - f, axis=1), np.max(f - (i - 1) / n, axis=1))


def weibull_se(shape, scale, n):
    """Asymptotic standard errors (se_shape, se_scale) of the two-parameter Weibull MLE from n values.

    The inverse Fisher information of (k, lambda): Var k = 6 k^2 / (pi^2 n) = 0.608 k^2 / n and
    Var lambda = (1 + 6 (1 - gamma)^2 / pi^2) lambda^2 / (k^2 n) = 1.109 lambda^2 / (k^2 n), gamma Euler's constant.
    """
    se_k = shape * math.sqrt(6.0 / (math.pi**2 * n))
    se_l = scale / shape * math.sqrt((1.0 + 6.0 * (1.0 - EULER_GAMMA) ** 2 / math.pi**2) / n)
    return se_k, se_l


def weibull_fit(values, loc=0.0, n_mc=N_MC, seed=0):
    """Maximum-likelihood two-parameter Weibull fit of ``values`` - ``loc`` (> 0) with its goodness of fit (Fig. 10).

    The same estimate as scipy.stats.weibull_min.fit(values, floc=loc), vectorised so that the parametric bootstrap
    is cheap: ``n_mc`` samples of size n are drawn from the fitted Weibull (``seed``), each refitted, and
    p = (1 + #{D_b >= D}) / (n_mc + 1). Because ln r is a location-scale (Gumbel) variable, the null distribution of
    D with both parameters estimated does not depend on them, so the bootstrap p-value is exact up to Monte Carlo
    error. ``n_mc`` = 0 skips it (``ks_pvalue`` is then the plain, conservative one).
    """
    r = np.asarray(values, dtype=float).ravel() - loc
    if r.size < 3:
        raise ValueError(f"the Weibull fit needs at least 3 values, got {r.size}")
    if not np.all(np.isfinite(r)) or np.any(r <= 0.0):
        raise ValueError(f"the Weibull fit needs finite values above loc = {loc!r}: got min {r.min() + loc!r}")
    n = r.size
    k, lam = (float(v[0]) for v in _weibull_mle(np.log(r)[None, :]))
    d = float(_ks_weibull(np.sort(r)[None, :], np.array([k]), np.array([lam]))[0])
    plain = float(stats.kstest(r, stats.weibull_min(k, 0.0, lam).cdf).pvalue)
    p = plain
    if n_mc > 0:
        rng = np.random.default_rng(seed)
        exceed = 0
        chunk = max(1, min(n_mc, 2_000_000 // n))
        for start in range(0, n_mc, chunk):
            b = min(chunk, n_mc - start)
            sample = np.sort(lam * rng.weibull(k, size=(b, n)), axis=1)
            kb, lb = _weibull_mle(np.log(sample))
            exceed += int(np.sum(_ks_weibull(sample, kb, lb) >= d))
        p = (1 + exceed) / (n_mc + 1)
    se_k, se_l = weibull_se(k, lam, n)
    return WeibullFit(k, lam, float(loc), se_k, se_l, n, d, float(p), plain, int(n_mc))


def histogram(values, edges):
    """Counts of ``values`` in the bins ``edges`` and the density counts / (n width) (1 / units of the data), which
    integrates to the fraction inside the edges and is what a fitted pdf is drawn against (Fig. 10)."""
    values = np.asarray(values, dtype=float)
    edges = np.asarray(edges, dtype=float)
    counts = np.histogram(values, edges)[0]
    density = counts / (max(values.size, 1) * np.diff(edges))
    return counts, density


# --- two-sample and k-sample tests -------------------------------------------------------------------------------

class TwoSample(NamedTuple):
    """Two samples a, b compared: sizes, the KS distance and p-value, the AD k-sample statistic and p-value (clipped
    to [0.001, 0.25] by scipy), and mean(a) / mean(b) with its delta-method standard error."""
    n1: int
    n2: int
    ks_statistic: float
    ks_pvalue: float
    ad_statistic: float
    ad_pvalue: float
    mean_ratio: float
    mean_ratio_se: float


def _anderson(samples):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)  # the documented p-value clipping, scipy's midrank renaming
        try:
            res = stats.anderson_ksamp(samples, variant="midrank")
        except TypeError:  # scipy < 1.17: no `variant`
            res = stats.anderson_ksamp(samples, midrank=True)
    return float(res.statistic), float(res.pvalue)


def _ratio(a, b):
    """mean(a) / mean(b) and its standard error sqrt(var a / (n_a mb^2) + ma^2 var b / (n_b mb^4)) (independent)."""
    ma, mb = a.mean(), b.mean()
    va = a.var(ddof=1) / a.size if a.size > 1 else np.nan
    vb = b.var(ddof=1) / b.size if b.size > 1 else np.nan
    return float(ma / mb), float(math.sqrt(va / mb**2 + ma**2 * vb / mb**4))


def compare(a, b):
    """Is sample ``a`` distributed as sample ``b``? Two-sample KS and AD tests and the ratio of the means."""
    a, b = np.asarray(a, dtype=float).ravel(), np.asarray(b, dtype=float).ravel()
    if a.size == 0 or b.size == 0:
        nan = float("nan")
        return TwoSample(a.size, b.size, nan, nan, nan, nan, nan, nan)
    ks = stats.ks_2samp(a, b)
    if np.unique(np.concatenate([a, b])).size > 1:
        ad, adp = _anderson([a, b])
    else:
        ad, adp = float("nan"), float("nan")
    return TwoSample(a.size, b.size, float(ks.statistic), float(ks.pvalue), ad, adp, *_ratio(a, b))


def holm(pvalues):
    """Holm's step-down adjustment of m p-values (family-wise error rate): sorted ascending, p_(i) (m - i + 1),
    made non-decreasing, capped at 1, in the input order."""
    p = np.asarray(pvalues, dtype=float)
    order = np.argsort(p)
    adj = np.minimum(1.0, np.maximum.accumulate(p[order] * (p.size - np.arange(p.size))))
    out = np.empty_like(adj)
    out[order] = adj
    return out


class Homogeneity(NamedTuple):
    """Samples compared pairwise and all together: ``pairs`` (names), KS distances, p-values and Holm-adjusted
    p-values per pair, and the k-sample Anderson-Darling statistic and p-value (clipped to [0.001, 0.25])."""
    pairs: list
    ks_statistic: np.ndarray
    ks_pvalue: np.ndarray
    ks_pvalue_holm: np.ndarray
    ad_statistic: float
    ad_pvalue: float


def between_sections(samples, names=SECTION_NAMES):
    """Are the samples of the sections (e.g. their r_s) from one distribution? (Fig. 10: "almost identical")."""
    samples = [np.asarray(s, dtype=float).ravel() for s in samples]
    names = list(names)[:len(samples)] if len(names) >= len(samples) else [str(i) for i in range(len(samples))]
    pairs, d, p = [], [], []
    for i in range(len(samples)):
        for j in range(i + 1, len(samples)):
            pairs.append((names[i], names[j]))
            if samples[i].size and samples[j].size:
                ks = stats.ks_2samp(samples[i], samples[j])
                d.append(float(ks.statistic))
                p.append(float(ks.pvalue))
            else:
                d.append(np.nan)
                p.append(np.nan)
    p = np.array(p)
    ok = [s for s in samples if s.size]
    ad, adp = _anderson(ok) if len(ok) >= 2 and np.unique(np.concatenate(ok)).size > 1 else (np.nan, np.nan)
    padj = np.full_like(p, np.nan)
    finite = np.isfinite(p)
    padj[finite] = holm(p[finite])
    return Homogeneity(pairs, np.array(d), p, padj, ad, adp)


# --- the aggregates along the sections (Figs. 9, 10) -------------------------------------------------------------

def aggregate_tags(tag):
    """The aggregate classes present (tags 1 .. FIBRE_TAG0 - 1), sorted."""
    t = np.unique(np.asarray(tag))
    return t[species.is_aggregate(t)]


class SectionStats(NamedTuple):
    """One section's aggregates: ``s`` signed coordinate, ``radial`` r_s = |s|, ``height`` above the plate (m);
    the paste's ``paste_radial``, ``paste_height``; the histogram of r_s (``counts``, ``density`` 1/m, on ``edges``
    m, shared by all sections), its Weibull ``fit`` (None under 3 aggregates); aggregates vs paste in the same slab
    on r_s (``vs_paste_radial``) and on height (``vs_paste_height``)."""
    name: str
    angle: float
    s: np.ndarray
    radial: np.ndarray
    height: np.ndarray
    paste_radial: np.ndarray
    paste_height: np.ndarray
    edges: np.ndarray
    counts: np.ndarray
    density: np.ndarray
    fit: WeibullFit
    vs_paste_radial: TwoSample
    vs_paste_height: TwoSample


class Sections(NamedTuple):
    """:func:`aggregate_sections`: the per-section statistics, the aggregates' r_s compared between sections
    (``between``) and the paste's likewise (``paste_between``: the spread's own asymmetry, for reference)."""
    sections: list
    between: Homogeneity
    paste_between: Homogeneity


def aggregate_sections(x, tag, kind=None, classes=None, angles=SECTION_ANGLES, names=SECTION_NAMES,
                       thickness=SECTION_THICKNESS, centre=(0.0, 0.0), z_base=0.0, edges=None, bins=SECTION_BINS,
                       n_mc=N_MC, seed=0):
    """Figs. 9 and 10 in one call: the aggregates (tags ``classes``, default every aggregate class pooled, as the
    paper pools those >= 8 mm) in each diametrical section, their histogram of r_s = |s| with a Weibull fit and its
    goodness of fit, the comparison with the paste (tag 0) of the same slab, and the homogeneity between sections.

    ``edges`` default: ``bins`` equal bins from 0 to the largest r_s of any fluid particle in any section.
    """
    x, tag = _fluid(kind, x, tag)
    x = np.asarray(x, dtype=float)
    classes = aggregate_tags(tag) if classes is None else np.asarray(classes)
    agg = np.isin(tag, classes)
    paste = species.is_paste(tag)
    cuts = sections(x, angles, thickness, centre, z_base)
    if edges is None:
        reach = max((float(np.max(np.abs(c.s))) for c in cuts if c.s.size), default=0.0)
        edges = np.linspace(0.0, reach if reach > 0.0 else 1.0, bins + 1)
    edges = np.asarray(edges, dtype=float)
    names = list(names) if len(names) >= len(cuts) else [str(i) for i in range(len(cuts))]
    out = []
    for i, (name, cut) in enumerate(zip(names, cuts)):
        a, p = agg[cut.mask], paste[cut.mask]
        s, h = cut.s[a], cut.height[a]
        r = np.abs(s)
        counts, density = histogram(r, edges)
        fit = weibull_fit(r, n_mc=n_mc, seed=seed + i) if r.size >= 3 and np.unique(r).size > 1 else None
        pr, ph = np.abs(cut.s[p]), cut.height[p]
        out.append(SectionStats(name, cut.angle, s, r, h, pr, ph, edges, counts, density, fit,
                                compare(r, pr), compare(h, ph)))
    return Sections(out, between_sections([o.radial for o in out], names),
                    between_sections([o.paste_radial for o in out], names))


# --- segregation against the paste, per snapshot ------------------------------------------------------------------

def vertical_rank(x, column, centre=(0.0, 0.0)):
    """Each particle's relative vertical rank in its column, zeta = (m_below + 1/2) / m in (0, 1).

    The plane is cut into square columns of side ``column`` (m; 2 r0 is a good choice: a handful of particles a
    column through a thin layer) from ``centre``; m is the number of particles in the particle's column, m_below
    those of them lower than it (ties by input order). For any random subset of the particles the mean of zeta is
    exactly 1/2, whatever the columns' heights: a class below 1/2 against the paste has sunk, above has risen.
    """
    if not column > 0.0:
        raise ValueError(f"column = {column!r}: must be positive (m)")
    x = np.asarray(x, dtype=float)
    if len(x) == 0:
        return np.zeros(0)
    cell = np.floor((x[:, :2] - np.asarray(centre, dtype=float)) / column).astype(np.int64)
    _, col = np.unique(cell, axis=0, return_inverse=True)
    col = col.reshape(-1)
    order = np.lexsort((x[:, 2], col))
    m = np.bincount(col)
    start = np.cumsum(m) - m
    pos = np.empty(len(x), dtype=np.int64)
    pos[order] = np.arange(len(x))
    return (pos - start[col] + 0.5) / m[col]


class Segregation(NamedTuple):
    """Per class (arrays over ``tags``; FIBRE_TAG0 stands for all fibre ends pooled) against the paste, one
    snapshot: counts; mean height above the plate (class / paste, se, KS p); mean distance from the axis (the
    same); mean vertical rank in the column (the same; NaN without ``column``)."""
    tags: np.ndarray
    n: np.ndarray
    n_paste: int
    height_ratio: np.ndarray
    height_ratio_se: np.ndarray
    height_ks: np.ndarray
    height_pvalue: np.ndarray
    radius_ratio: np.ndarray
    radius_ratio_se: np.ndarray
    radius_ks: np.ndarray
    radius_pvalue: np.ndarray
    rank_ratio: np.ndarray
    rank_ratio_se: np.ndarray
    rank_ks: np.ndarray
    rank_pvalue: np.ndarray


def segregation(x, tag, kind=None, column=None, centre=(0.0, 0.0), z_base=0.0, classes=None):
    """Vertical and radial distribution of each aggregate class (and the fibre ends) against the paste (section 7:
    "heavier aggregate particles do not segregate from the paste"; Figs. 6-9 and 11-16 judge it by eye).

    For class k and the paste p: height_ratio = mean(z_k - z_base) / mean(z_p - z_base), radius_ratio =
    mean(r_k) / mean(r_p) with r the distance from the axis, rank_ratio = mean(zeta_k) / mean(zeta_p) with zeta
    :func:`vertical_rank` over all the fluid (columns of side ``column``); each with its delta-method standard
    error and the two-sample KS distance and p-value of the class against the paste. All 1 (within the se, p
    uniform) without segregation; settling shows as height and rank ratios below 1.
    """
    x, tag = _fluid(kind, x, tag)
    x = np.asarray(x, dtype=float)
    tag = np.asarray(tag)
    tags = list(aggregate_tags(tag)) if classes is None else list(classes)
    if classes is None and np.any(species.is_fibre_end(tag)):
        tags.append(FIBRE_TAG0)
    z = x[:, 2] - z_base
    r = radial_distance(x, centre)
    zeta = vertical_rank(x, column, centre) if column is not None else None
    paste = species.is_paste(tag)
    rows = []
    for t in tags:
        sel = species.is_fibre_end(tag) if t == FIBRE_TAG0 else tag == t
        row = [int(sel.sum())]
        for v in (z, r, zeta):
            if v is None:
                row += [np.nan] * 4
                continue
            c = compare(v[sel], v[paste])
            row += [c.mean_ratio, c.mean_ratio_se, c.ks_statistic, c.ks_pvalue]
        rows.append(row)
    cols = np.array(rows, dtype=float).reshape(len(tags), 13).T
    return Segregation(np.array(tags, dtype=np.int64), cols[0].astype(np.int64), int(paste.sum()), *cols[1:])


def segregation_series(frames, kind=None, column=None, centre=(0.0, 0.0), z_base=0.0):
    """:func:`segregation` of each frame (x, tag) or (x, tag, kind), stacked: every field a (T, K) array (``tags``
    (K,), ``n_paste`` (T,)). The classes are those of the first frame."""
    out = []
    classes = None
    for f in frames:
        x, tag = f[0], f[1]
        k = f[2] if len(f) > 2 else kind
        if classes is None:
            xs, ts = _fluid(k, x, tag)
            classes = list(aggregate_tags(ts)) + ([FIBRE_TAG0] if np.any(species.is_fibre_end(ts)) else [])
        out.append(segregation(x, tag, k, column, centre, z_base, classes))
    if not out:
        raise ValueError("segregation_series needs at least one frame")
    fields = {name: np.stack([getattr(o, name) for o in out]) for name in Segregation._fields}
    fields["tags"] = out[0].tags
    fields["n_paste"] = np.array([o.n_paste for o in out])
    return Segregation(**fields)


class FractionProfile(NamedTuple):
    """Marked particles in bins of a coordinate: ``edges``, counts ``n_marked`` and ``n_total`` per bin, their
    ``fraction`` with binomial se sqrt(f (1 - f) / n), the ``overall`` fraction, and the chi-square test of
    homogeneity (the same fraction in every non-empty bin): ``chi2``, degrees of freedom ``dof``, ``pvalue``."""
    edges: np.ndarray
    n_marked: np.ndarray
    n_total: np.ndarray
    fraction: np.ndarray
    se: np.ndarray
    overall: float
    chi2: float
    dof: int
    pvalue: float


def fraction_profile(values, marked, edges):
    """The fraction of ``marked`` particles (bool) in bins of ``values`` (e.g. r from :func:`radial_distance`, or
    height), to see whether a class (aggregates, fibre ends) thins out towards the front or the top (Figs. 8, 13,
    16: "homogeneously distributed"). Bins with expected counts under 5 make the chi-square p-value approximate."""
    values = np.asarray(values, dtype=float)
    marked = np.asarray(marked, dtype=bool)
    edges = np.asarray(edges, dtype=float)
    n_tot = np.histogram(values, edges)[0]
    n_mark = np.histogram(values[marked], edges)[0]
    f = np.divide(n_mark, n_tot, out=np.full(n_tot.shape, np.nan), where=n_tot > 0)
    se = np.sqrt(np.divide(f * (1.0 - f), n_tot, out=np.full(n_tot.shape, np.nan), where=n_tot > 0))
    inside = int(n_tot.sum())
    overall = n_mark.sum() / inside if inside else float("nan")
    ok = n_tot > 0
    if ok.sum() >= 2 and 0 < n_mark[ok].sum() < inside:
        table = np.vstack([n_mark[ok], n_tot[ok] - n_mark[ok]])
        chi2, p, dof, _ = stats.chi2_contingency(table, correction=False)
    else:
        chi2, p, dof = float("nan"), float("nan"), 0
    return FractionProfile(edges, n_mark, n_tot, f, se, float(overall), float(chi2), int(dof), float(p))


# --- fibres (Figs. 11-16) ------------------------------------------------------------------------------------------

class FibreGeometry(NamedTuple):
    """Fibre ``centres`` (M, 3) m, unit ``directions`` p (M, 3) with p_z >= 0 (sign-free), ``lengths`` (M,) m."""
    centres: np.ndarray
    directions: np.ndarray
    lengths: np.ndarray


def fibre_geometry(x, first, second, period=None):
    """Centres, directions and lengths of the fibres whose ends are x[first], x[second] (solver.effects.fibres.pairs).

    d = x_second - x_first (nearest image when ``period`` (3,) gives periodic lengths, 0 for a bounded direction),
    L = |d|, p = d / L flipped to p_z >= 0, centre x_first + d / 2.
    """
    x = np.asarray(x, dtype=float)
    d = x[second] - x[first]
    if period is not None:
        period = np.asarray(period, dtype=float)
        d = d - period * np.round(d / np.where(period > 0.0, period, 1.0))
    length = np.linalg.norm(d, axis=1)
    if np.any(length <= 0.0):
        raise ValueError("a fibre has coincident ends: no direction")
    p = d / length[:, None]
    p[p[:, 2] < 0.0] *= -1.0
    return FibreGeometry(x[first] + 0.5 * d, p, length)


class Orientation(NamedTuple):
    """The orientation tensor A = <p p> (3, 3), its eigenvalues (descending) and eigenvectors (columns), the
    standard error of each component sd(p_i p_j) / sqrt(M), M, and Bingham's isotropy statistic and p-value."""
    tensor: np.ndarray
    eigenvalues: np.ndarray
    eigenvectors: np.ndarray
    se: np.ndarray
    n: int
    bingham_statistic: float
    bingham_pvalue: float


def orientation_tensor(p):
    """Second-order orientation tensor A_ij = (1/M) sum p_i p_j of M unit directions (Figs. 11-16, orientation).

    tr A = 1; isotropic: A = I/3 (se of a diagonal component sqrt(4/45 / M), off-diagonal sqrt(1/15 / M));
    all along e: A = e e. Isotropy: S = (15 M / 2) tr[(A - I/3)^2] ~ chi2(5) (Bingham 1974), p = P(chi2_5 >= S).
    The components are those of the frame p is given in (see :func:`cylindrical_directions`).
    """
    p = np.asarray(p, dtype=float)
    m = len(p)
    if m == 0:
        raise ValueError("no fibres")
    pp = p[:, :, None] * p[:, None, :]
    a = pp.mean(axis=0)
    se = pp.std(axis=0, ddof=1) / math.sqrt(m) if m > 1 else np.full((3, 3), np.nan)
    w, v = np.linalg.eigh(a)
    dev = a - np.eye(3) / 3.0
    s = 7.5 * m * float(np.sum(dev * dev))
    return Orientation(a, w[::-1].copy(), v[:, ::-1].copy(), se, m, s, float(stats.chi2.sf(s, 5)))


def cylindrical_directions(p, centres, centre=(0.0, 0.0)):
    """Directions in the local frame (e_r, e_phi, e_z) at each fibre's centre: (p . e_r, p . e_phi, p_z), with
    e_r = (X, Y) / rho, e_phi = (-Y, X) / rho, (X, Y) the centre from the axis (e_r = e_x on the axis itself)."""
    p = np.asarray(p, dtype=float)
    c = np.asarray(centres, dtype=float)
    dx, dy = c[:, 0] - centre[0], c[:, 1] - centre[1]
    rho = np.hypot(dx, dy)
    on = rho == 0.0
    ex = np.where(on, 1.0, dx / np.where(on, 1.0, rho))
    ey = np.where(on, 0.0, dy / np.where(on, 1.0, rho))
    return np.column_stack([p[:, 0] * ex + p[:, 1] * ey, -p[:, 0] * ey + p[:, 1] * ex, p[:, 2]])


class FibreAngles(NamedTuple):
    """In-plane ``phi`` in [0, pi), out-of-plane ``theta`` in [0, pi/2] from the horizontal, and ``psi`` in
    [0, pi/2] from the local radial direction (None without centres), rad."""
    phi: np.ndarray
    theta: np.ndarray
    psi: np.ndarray


def fibre_angles(p, centres=None, centre=(0.0, 0.0)):
    """phi = atan2(p_y, p_x) mod pi, theta = atan2(|p_z|, |p_h|), psi = atan2(|p_phi|, |p_r|) (|p_h| the horizontal
    part). A vertical fibre has phi = psi = 0 by convention (no horizontal part)."""
    p = np.asarray(p, dtype=float)
    phi = np.mod(np.arctan2(p[:, 1], p[:, 0]), math.pi)
    phi[phi >= math.pi] = 0.0  # -0 mod pi can round to pi
    theta = np.arctan2(np.abs(p[:, 2]), np.hypot(p[:, 0], p[:, 1]))
    psi = None
    if centres is not None:
        q = cylindrical_directions(p, centres, centre)
        psi = np.arctan2(np.abs(q[:, 1]), np.abs(q[:, 0]))
    return FibreAngles(phi, theta, psi)


class AngleHistogram(NamedTuple):
    """One angle's histogram: ``edges`` (rad), ``counts``, ``expected`` counts if isotropic, and the KS distance
    and p-value of the angles against the isotropic distribution."""
    edges: np.ndarray
    counts: np.ndarray
    expected: np.ndarray
    ks_statistic: float
    ks_pvalue: float


# the isotropic CDFs: phi uniform on [0, pi); sin(theta) = |p_z| uniform on [0, 1]; psi uniform on [0, pi/2]
_ISOTROPIC = {
    "phi": (math.pi, lambda a: np.clip(a / math.pi, 0.0, 1.0)),
    "theta": (0.5 * math.pi, lambda a: np.sin(np.clip(a, 0.0, 0.5 * math.pi))),
    "psi": (0.5 * math.pi, lambda a: np.clip(a / (0.5 * math.pi), 0.0, 1.0)),
}


def angle_histograms(angles, bins_phi=18, bins_theta=9, bins_psi=9):
    """Histograms of phi (10 deg bins by default), theta and psi, with the isotropic expectation per bin
    (M (F(b) - F(a)), F the isotropic CDF: phi / pi, sin theta, 2 psi / pi) and a KS test against it."""
    out = {}
    for name, bins in (("phi", bins_phi), ("theta", bins_theta), ("psi", bins_psi)):
        a = getattr(angles, name)
        if a is None:
            continue
        top, cdf = _ISOTROPIC[name]
        edges = np.linspace(0.0, top, bins + 1)
        counts = np.histogram(a, edges)[0]
        expected = a.size * np.diff(cdf(edges))
        ks = stats.kstest(a, cdf) if a.size else None
        out[name] = AngleHistogram(edges, counts, expected, float(ks.statistic) if ks else np.nan,
                                   float(ks.pvalue) if ks else np.nan)
    return out


class RadialDensity(NamedTuple):
    """Points per annulus: ``edges`` (m), ``counts``, annulus ``area`` (m^2), number ``density`` = counts / area
    and its Poisson ``se`` = sqrt(counts) / area (1/m^2)."""
    edges: np.ndarray
    counts: np.ndarray
    area: np.ndarray
    density: np.ndarray
    se: np.ndarray


def radial_density(points, edges, centre=(0.0, 0.0)):
    """Number of points (e.g. fibre centres) per unit plate area against the distance from the axis (Figs. 13, 16:
    the fibres' spread over the plate): counts in annuli [r_i, r_{i+1}) over pi (r_{i+1}^2 - r_i^2)."""
    edges = np.asarray(edges, dtype=float)
    counts = np.histogram(radial_distance(points, centre), edges)[0]
    area = math.pi * np.diff(edges**2)
    return RadialDensity(edges, counts, area, counts / area, np.sqrt(counts) / area)
