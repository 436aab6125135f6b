"""# Kernel consistency: partition of unity and linear reproduction

**What it checks.** The corrected kernel and corrected gradient of the paper,
Eqs. (17)-(19) (Bonet & Lok 1999 mixed correction, `solver/sph/correction.py`), on
the cubic spline of Eq. (16) (`solver/sph/kernels.py`) with the neighbour lists of
`solver/sph/neighbours.py`: that the corrected kernel is a partition of unity and
the corrected gradient differentiates linear fields exactly, on ordered,
disordered, free-surface and wall-adjacent particle sets, and how far the
uncorrected kernel is from both.

**Problem.** For particle a with neighbours b, volumes V_b (m^3), W_ab =
W(r_ab, h) with r_ab = abs(x_a - x_b) (1/m^3):

    S_a = sum_b V_b W_ab  (self included)            plain zeroth moment, 1 ideally
    W~_ab = W_ab / S_a,   sum_b V_b W~_ab = 1        corrected kernel (partition of unity)
    grad W~_ab = (grad W_ab - W~_ab sum_c V_c grad W_ac) / S_a
    M_a = sum_b V_b grad W~_ab (x) (x_b - x_a),   grad~ W~_ab = M_a^-1 grad W~_ab
    grad(phi)_a = sum_b V_b (phi_b - phi_a) G_ab                       (difference form, Eq. 19)

with G = grad W (plain), grad W~ (kernel correction only: the solver with
`kernel.correction = false`) or grad~ W~ (fully corrected, the default).

**Reference.** Exact values. W~ sums to one by construction. For a linear
field phi = a.x the difference form gives (sum_b V_b G_ab (x) (x_b - x_a)) a,
so the fully corrected gradient is a exactly and the others are off by their
moment matrix minus the identity. For the plain kernel, the closed-form sums
of `solver/sph/kernels.py`:

- ordered lattice: abs(S - 1) = 1 - lattice_sum(1.3), and the plain gradient
  error is 1 - lattice_moment(1.3)/3 (by cubic symmetry M = lattice_moment/3 I);
- top free-surface layer: abs(S - 1) = 1 - lattice_sum + half_space_sums(0.5),
  the kernel mass of the lattice sites missing above the face.

**Setup.** r0 = 0.01 m, V = r0^3 (as the solver assigns), h = 1.3 r0 (the
`resolution.smoothing_ratio` default: about 70 neighbours), `kernel.max_condition`
= 10 (default), a = (0.7, -1.3, 2.1) per m. Boxes are P r0 wide and periodic
in x and y (P = 8 quick, 12 full; at least three supports); the errors are
dimensionless and independent of r0.

- (a) ordered: a simple-cubic lattice P^3, periodic in all three directions
  (every support complete);
- (b) disordered: the same lattice with every coordinate displaced by a uniform
  random amount in [-j, j] r0, j = 0.1 and 0.25 (seed 0 quick; seeds 0-3 full);
- (c) free surface: the half space z < 0, layers at z = -(k + 1/2) r0 (the
  face half a spacing above the top layer, as the solver's lattice fills a
  shape), 12 (quick) or 16 (full) layers deep, on the lattice and jittered by
  0.25 r0;
- (d) wall-adjacent: fluid layers at z = (k + 1/2) r0 above a `solid` plate
  z = 0 and its 4 dummy layers at z = -(k + 1/2) r0 (`wall.layers` default),
  in every sum as in `Simulation.prepare`; fluid on the lattice or jittered by
  0.25 r0 (dummy particles stay on the lattice). For contrast the figure also
  shows the same fluid with the walls removed.

**Comparison.** Quantities per particle:

- the zeroth-order error abs(S_a - 1) against abs(sum_b V_b W~_ab - 1) (by
  `correction.shepard_interpolate` of ones);
- the relative gradient error abs(grad(phi)_a - a) / abs(a) for the three G;
- the first moment m1_a = sum_b V_b (x_b - x_a) W_ab over h, and its
  corrected-kernel counterpart m1_a / S_a. The first moment is not a check:
  the corrected kernel is only zeroth-order consistent, and a W~ interpolation
  of phi = a.x is off by a.m1_a / S_a; linear consistency is the gradient's
  job in Eqs. (17)-(19).

Statistics are over all particles in (a) and (b) and over the particles within
2 h = 2.6 r0 of the surface (c) or wall (d, fluid only); the figure shows the
errors down to 6 r0. Because a linear field is not periodic, phi_b - phi_a is
taken as a.(x_b - x_a) with the minimum-image separation of the neighbour list;
on particles whose support does not cross the periodic seam the same sum by
`correction.gradient` is compared with it.

**Tolerances.**

- Corrected partition of unity: <= 1e-12. In double precision the ~70-term
  sums carry about 70 x 1.1e-16 = 1e-14 of rounding, so 1e-12 leaves two
  orders of margin, while a wrong formula shows at the 1e-3 level (the
  lattice truncation of S) or above.
- Corrected linear gradient (relative): <= 1e-10, the bound of
  `solver/tests/test_kernels.py`. The rounding is also multiplied by the
  condition number of M_a, at most 10 where the correction is applied, i.e.
  about 1e-13.
- Particles in fallback (condition number of M above 10: M^-1 := I) would be
  excluded from both round-off checks and counted; none fell back in any set.
- Plain kernel against the closed-form sums of the Reference above (the same
  numbers summed two ways, round-off only): <= 1e-12.
- The physical fact the correction exists for: at the free surface (lattice)
  the plain and the kernel-corrected-only gradients are wrong by at least
  30 %.

**What the runs show** (full level: 1728 particles per bulk lattice, 6912 per
disorder over four seeds, 432 and 1548 surface particles, 432 and 1552
wall-adjacent ones).

- Corrected: every set, free surface and wall included, has its kernel sum
  within 1.3e-15 of one and its linear-gradient error at most 1.4e-15. No
  particle fell back: the largest condition number of M is 1.28 at the lattice
  free surface and 1.6 at the jittered one (1.06 in the 0.25 r0 bulk), far
  below 10, so the round-off checks exclude nothing.
- Plain kernel, bulk: the lattice sum is 0.274 % low and the plain gradient
  0.652 % off (both exactly the lattice formulas). Disorder makes this
  per-particle noise:

  | jitter | kernel sum error, max (mean) | plain gradient error, max (mean) |
  |---|---|---|
  | 0.1 r0 | 8.0 % (1.7 %) | 8.9 % (3.1 %) |
  | 0.25 r0 | 21 % (4.3 %) | 22 % (7.6 %) |

- Free surface: the top layer (0.5 r0 deep) has S = 0.768 (error 0.232) and a
  plain gradient error of 0.433; the second layer 0.0097 and 0.079; the third
  (2.5 r0 deep) already has the bulk values, as no lattice site above the face
  is within 2.6 r0 of it. Jittered by 0.25 r0: up to 0.417 and 0.581.
- The kernel correction alone does not fix gradients: the Shepard-only gradient
  is 0.437 off at the free surface and in the 0.25 r0 bulk is worse than the
  plain one (up to 29 % against 22 %, mean 8.5 % against 7.6 %); only on the
  perfect lattice is it better (0.379 % against 0.652 %). The gradient
  correction M^-1 does the work.
- First moment: zero to round-off wherever the support is symmetric (lattice
  bulk, lattice next to the wall); 0.18 h (W) and 0.24 h (W~: the division by
  S < 1 enlarges it) in the top free-surface layer, 0.13 h in the 0.25 r0
  bulk. A Shepard (W~) interpolation of a linear field is thus first order
  only; nothing in Eqs. (17)-(19) claims more.
- Wall: with the 4 dummy layers in the sums the lattice fluid next to the
  plate has a complete support, so its plain errors are the bulk lattice values
  (0.274 %, 0.652 %) and its first moment vanishes; with the walls removed the
  first fluid layer has the free-surface errors (0.232, 0.433). Jittered fluid
  over lattice walls: plain up to 0.191 and 0.183, corrected at round-off.
- The pair-sum gradient and `correction.gradient` agree to 1.5e-15 on the
  particles off the periodic seam (9675 of them at the full level).

Not covered here: the fluid-only velocity gradient and divergence
(`correction.fluid_velocity_gradient`, whose M is rebuilt from fluid neighbours
only; covered by `solver/tests/test_kernels.py`) and the fallback itself,
which no set here triggers (its degenerate-support test is in the same file).
Runtime: quick level 1-2 s, full level about 4 s, plus about 16 s of Numba
compilation when its cache is cold.
"""
import numpy as np

from solver.sph import correction, kernels, neighbours
from cases.framework import Result

R0 = 0.01  # particle spacing r0, m
RATIO = 1.3  # h / r0, the scene default (resolution.smoothing_ratio)
H = RATIO * R0  # smoothing length, m; support 2 h = 2.6 r0
MAX_CONDITION = 10.0  # kernel.max_condition default
LAYERS = 4  # wall.layers default: dummy layers below a solid plate
A = np.array([0.7, -1.3, 2.1])  # gradient of the linear test field phi = A.x (phi in any unit, A in that unit per m)
TINY = 1e-17  # floor for exact zeros on log axes
# lateral periodic box P r0 (P >= 8: three supports), block depth in r0, jitter seeds
LEVEL = {"quick": dict(P=8, depth=12, seeds=[0]), "full": dict(P=12, depth=16, seeds=[0, 1, 2, 3])}


def lattice(nx, ny, z_layers):
    """Cell centres ((i + 1/2) r0, (j + 1/2) r0, z) for z in ``z_layers`` (m)."""
    ax, ay = (np.arange(nx) + 0.5) * R0, (np.arange(ny) + 0.5) * R0
    X, Y, Z = np.meshgrid(ax, ay, np.asarray(z_layers, float), indexing="ij")
    return np.column_stack([X.ravel(), Y.ravel(), Z.ravel()])


def evaluate(x, periodic, lo, hi, keep):
    """Per-particle consistency errors of the particles ``keep`` (a mask), all of ``x`` in the sums.

    Returns a dict of arrays over the kept particles: ``pu_plain`` |S - 1|,
    ``pu_corr`` |sum V W~ - 1|; relative errors |grad phi - A| / |A| of the
    difference-form gradient with the plain kernel gradient (``g_plain``), the
    Shepard-corrected one (``g_shep``, the solver with kernel.correction = false)
    and the fully corrected one (``g_corr``); first moments |sum V (x_b - x_a) W| / h
    of W (``m1_plain``) and W~ (``m1_corr``); the condition number and fallback flag.
    """
    nb = neighbours.find_pairs(x, H, lo, hi, periodic)
    vol = np.full(len(x), R0**3)
    w0 = kernels.w(0.0, H)
    wv, fv = correction.kernel_values(nb.r, H)
    shepard, wt, gs, gw, fallback = correction.corrected_gradients(nb.start, nb.nbr, nb.dx, wv, fv, vol, w0, MAX_CONDITION, True)
    ones = correction.shepard_interpolate(nb.start, nb.nbr, wt, vol, w0, shepard, np.ones(len(x)))
    # per-pair sums by row (particle a); x_b - x_a = -dx (minimum image)
    row = np.repeat(np.arange(len(x)), nb.counts)
    rowsum = lambda v: np.bincount(row, v, len(x))
    # phi_b - phi_a = A.(x_b - x_a) from the pair separation: a linear field is not
    # periodic, so differences of particle values would jump across the periodic seam
    dphi = -vol[nb.nbr] * (nb.dx @ A)
    grad = lambda g: np.column_stack([rowsum(dphi * g[:, d]) for d in range(3)])
    err = lambda g: np.linalg.norm(grad(g) - A, axis=1) / np.linalg.norm(A)
    # the same sum by the solver's correction.gradient, where no pair crosses the seam
    wrapped = rowsum(np.abs(nb.dx - (x[row] - x[nb.nbr])).max(axis=1) > 1e-9 * R0) > 0
    phi = x @ A + 0.4  # a constant drops out of the difference form
    solver = np.linalg.norm(correction.gradient(nb.start, nb.nbr, gw, vol, phi) - grad(gw), axis=1) / np.linalg.norm(A)
    solver[wrapped] = np.nan
    grad_w = -fv[:, None] * nb.dx  # grad_a W_ab = -F_ab (x_a - x_b)
    m1 = np.zeros((len(x), 3))
    mat = np.zeros((len(x), 3, 3))
    for d in range(3):
        m1[:, d] = rowsum(-vol[nb.nbr] * wv * nb.dx[:, d])
        for e in range(3):
            mat[:, d, e] = rowsum(-vol[nb.nbr] * gs[:, d] * nb.dx[:, e])
    # Frobenius condition number of M, as correction._corrector computes it
    cond = np.linalg.norm(mat, axis=(1, 2)) * np.linalg.norm(np.linalg.inv(mat), axis=(1, 2)) / 3
    m1n = np.linalg.norm(m1, axis=1)
    out = dict(pu_plain=np.abs(shepard - 1), pu_corr=np.abs(ones - 1), g_plain=err(grad_w), g_shep=err(gs), g_corr=err(gw),
               m1_plain=m1n / H, m1_corr=m1n / (shepard * H), cond=cond, fallback=fallback, solver=solver, z=x[:, 2])
    return {k: v[keep] for k, v in out.items()}


def jitter(x, amp, seed, movable=None):
    """Uniform random displacement in [-amp, amp] r0 per coordinate (fixed seed)."""
    dxj = np.random.default_rng(seed).uniform(-amp, amp, x.shape) * R0
    if movable is not None:
        dxj[~movable] = 0.0
    return x + dxj


def merge(parts):
    return {k: np.concatenate([p[k] for p in parts]) for k in parts[0]}


def particle_sets(P, depth, seeds):
    """Name -> per-particle errors (the dicts of :func:`evaluate`) of every set."""
    sets = {}
    # (a), (b): fully periodic cube P^3, every support full
    cube = lattice(P, P, (np.arange(P) + 0.5) * R0)
    box = dict(periodic=(True, True, True), lo=np.zeros(3), hi=np.full(3, P * R0))
    sets["ordered"] = evaluate(cube, keep=np.ones(len(cube), bool), **box)
    for amp in (0.1, 0.25):
        sets[f"disordered {amp:g} r0"] = merge([evaluate(jitter(cube, amp, s), keep=np.ones(len(cube), bool), **box) for s in seeds])
    # (c): half space z < 0, periodic in x and y; its bottom face (depth r0 down) is far below what is looked at
    block = lattice(P, P, -(np.arange(depth) + 0.5) * R0)
    side = dict(periodic=(True, True, False), lo=np.array([0, 0, -depth * R0]), hi=np.array([P * R0, P * R0, 0]))
    keep = block[:, 2] > -depth * R0 / 2
    sets["free surface, lattice"] = evaluate(block, keep=keep, **side)
    sets["free surface, jitter 0.25 r0"] = merge([evaluate(jitter(block, 0.25, s), keep=keep, **side) for s in seeds])
    # (d): fluid z > 0 above a plate, LAYERS lattice layers of dummy particles below it, all in the sums
    fluid = lattice(P, P, (np.arange(depth) + 0.5) * R0)
    wall = lattice(P, P, -(np.arange(LAYERS) + 0.5) * R0)
    x = np.vstack([fluid, wall])
    isfluid = np.r_[np.ones(len(fluid), bool), np.zeros(len(wall), bool)]
    keep = isfluid & (x[:, 2] < depth * R0 / 2)
    side = dict(periodic=(True, True, False), lo=np.array([0, 0, -LAYERS * R0]), hi=np.array([P * R0, P * R0, depth * R0]))
    sets["wall, lattice"] = evaluate(x, keep=keep, **side)
    sets["wall, fluid jitter 0.25 r0"] = merge([evaluate(jitter(x, 0.25, s, isfluid), keep=keep, **side) for s in seeds])
    # the same fluid with the walls taken away: what the dummy layers are for (figure only)
    sets["wall removed"] = evaluate(fluid, keep=fluid[:, 2] < depth * R0 / 2, **side)
    return sets


def near(name, s):
    """Particles the statistics are over: all in the bulk sets, within 2 h of the surface or wall otherwise."""
    if name.startswith("free surface"):
        return -s["z"] < 2 * H
    if name.startswith("wall"):
        return s["z"] < 2 * H
    return np.ones(len(s["z"]), bool)


# table rows: (label, plain key, kernel-corrected key, fully corrected key)
QUANTITIES = [
    ("partition of unity, abs(sum V W - 1)", "pu_plain", "pu_corr", None),
    ("linear gradient, abs(grad phi - a) / abs(a)", "g_plain", "g_shep", "g_corr"),
    ("first moment, abs(sum V (x_b - x_a) W) / h", "m1_plain", "m1_corr", None),
]


def run(level):
    cfg = LEVEL[level]
    res = Result("kernel_consistency", level)
    sets = particle_sets(cfg["P"], cfg["depth"], cfg["seeds"])
    shown = [n for n in sets if n != "wall removed"]
    stat = lambda v: f"{v.max():.3g} / {v.mean():.3g}"
    lines = ["## Errors per particle set (max / mean over the particles looked at)", "",
             "| set | quantity | plain W | kernel-corrected W~ (gradient: Shepard only) | fully corrected |", "|---|---|---|---|---|"]
    counts = ["| set | particles looked at | fallback (condition > 10) | largest condition number of M |", "|---|---|---|---|"]
    for name in shown:
        s = sets[name]
        m = near(name, s)
        ok = m & ~s["fallback"]  # the round-off checks exclude fallback particles (none were found)
        for label, *keys in QUANTITIES:
            cells = [stat(s[k][ok]) if k else "—" for k in keys]
            lines.append(f"| {name} | {label} | " + " | ".join(cells) + " |")
        counts.append(f"| {name} | {m.sum()} | {s['fallback'][m].sum()} | {s['cond'][m].max():.3g} |")
        res.check(f"corrected partition of unity, max error, {name}", s["pu_corr"][ok].max(), 1e-12)
        res.check(f"corrected linear gradient, max relative error, {name}", s["g_corr"][ok].max(), 1e-10)
        res.check(f"fallback particles, {name}", s["fallback"][m].sum())
    res.markdown("\n".join(lines) + "\n\n" + "\n".join(counts))

    # The plain kernel on the lattice against the closed-form lattice sums of solver/sph/kernels.py
    o, fs = sets["ordered"], sets["free surface, lattice"]
    lat_sum, lat_moment = kernels.lattice_sum(RATIO), kernels.lattice_moment(RATIO)
    res.check("ordered: plain kernel-sum error minus (1 - lattice_sum)", np.abs(o["pu_plain"] - (1 - lat_sum)).max(), 1e-12)
    res.check("ordered: plain gradient error minus (1 - lattice_moment / 3)", np.abs(o["g_plain"] - (1 - lat_moment / 3)).max(), 1e-12)
    top = np.isclose(fs["z"], -0.5 * R0)
    missing = 1 - lat_sum + kernels.half_space_sums(RATIO, [0.5])[0]
    res.check("free surface top layer: plain kernel-sum error minus the half-space sum", np.abs(fs["pu_plain"][top] - missing).max(), 1e-12)
    diff = np.concatenate([sets[n]["solver"] for n in shown])
    res.check("pair-sum gradient minus correction.gradient (particles off the periodic seam)", np.nanmax(diff), 1e-12)
    res.check("particles off the periodic seam (compared with correction.gradient)", np.isfinite(diff).sum())
    # the correction is needed: cut supports make the uncorrected gradients wrong by tens of per cent
    surf = near("free surface", fs)
    res.check("free surface, lattice: plain gradient max relative error", fs["g_plain"][surf].max(), 0.3, ">=")
    res.check("free surface, lattice: Shepard-only gradient max relative error", fs["g_shep"][surf].max(), 0.3, ">=")
    _figures(res, sets)
    return res


def _floor(v):
    return np.maximum(v, TINY)


def _figures(res, sets):
    import matplotlib.pyplot as plt

    series = [("pu_plain", "C0", "-", "kernel sum, plain W"), ("pu_corr", "C0", ":", "kernel sum, corrected W~"),
              ("g_plain", "C3", "-", "gradient, plain"), ("g_shep", "C1", "-", "gradient, Shepard only"),
              ("g_corr", "C3", ":", "gradient, fully corrected")]
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2), sharey=True)
    for ax, pre, sign, xlabel in ((axes[0], "free surface", -1, "depth below the free surface (r0)"),
                                  (axes[1], "wall", 1, "height above the wall face (r0)")):
        lat = sets[f"{pre}, lattice"]
        jit = sets[[n for n in sets if n.startswith(pre) and "jitter" in n][0]]
        layers = np.arange(6) + 0.5

        def per_layer(s, key, red=np.max):  # error of the particles of each lattice layer
            k = np.floor(sign * s["z"] / R0)
            return [red(_floor(s[key][k == j])) for j in range(len(layers))]

        for key, c, ls, label in series:
            ax.plot(layers, per_layer(lat, key), ls, marker="o", ms=4, color=c, label=label)
            ax.plot(layers, per_layer(jit, key, np.mean), ls, marker="x", ms=5, lw=0.8, color=c, alpha=0.6)
        if pre == "wall":
            for key, c, label in (("pu_plain", "C0", "kernel sum"), ("g_plain", "C3", "gradient")):
                ax.plot(layers, per_layer(sets["wall removed"], key), "-.", lw=1, color=c, alpha=0.7,
                        label=f"{label}, plain, walls removed")
        ax.axvline(2 * RATIO, color="grey", lw=0.7, ls=":")
        ax.set_yscale("log")
        ax.set_ylim(5e-18, 2)
        ax.set_xlabel(xlabel)
        ax.set_title(f"{pre}: o lattice (max per layer), x jitter 0.25 r0 (mean per layer)", fontsize=9)
    axes[0].set_ylabel("error (kernel sum: absolute; gradient: relative)", fontsize=8)
    axes[1].legend(fontsize=7, loc="center right")
    fig.suptitle("Consistency errors against the distance to the boundary; grey dotted: support 2 h; "
                 "1e-17 stands for an exact zero", fontsize=9)
    res.figure("kernel_consistency_profiles.png", fig)

    fig, axes = plt.subplots(1, 2, figsize=(10, 3.8), sharey=True)
    bins = np.logspace(-17, 0, 69)
    panels = (("pu_plain", "pu_corr", "kernel sum error"), ("g_plain", "g_corr", "linear gradient relative error"))
    for ax, (plain, corr, title) in zip(axes, panels):
        for i, name in enumerate(n for n in sets if n.startswith("disordered")):
            s = sets[name]
            ax.hist(_floor(s[plain]), bins, histtype="step", color=f"C{i}", label=f"{name}, plain")
            ax.hist(_floor(s[corr]), bins, histtype="stepfilled", alpha=0.4, color=f"C{i}", label=f"{name}, corrected")
        ax.set_xscale("log")
        ax.set_xlabel(title)
        ax.set_title(f"disordered bulk: {title} (1e-17: exactly 0)", fontsize=9)
    axes[0].set_ylabel("particles")
    axes[0].legend(fontsize=7)
    res.figure("kernel_consistency_disorder_histogram.png", fig)
