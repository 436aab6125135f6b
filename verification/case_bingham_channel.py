"""# Bingham channel flow: the steady profile with its plug

**What it checks.** The Papanastasiou-regularised Bingham model (paper Eqs. (2)
and (5), `solver/core/rheology.py`) through the implicit viscous solve
(`viscosity.solver = "implicit"`), with the shear rate sqrt(2 d:d) from the
corrected velocity gradient, no-slip dummy-particle walls and a body force.

**Problem.** A Bingham fluid (density rho, plastic viscosity eta, yield stress
tau0) between fixed plates z = 0 and z = L = 2H, periodic in x and y, driven by
a body force f per unit mass along x, at steady state. With y = |z - H| the
distance from the mid-plane, the shear stress is rho f y. The fluid is rigid
where that is below tau0, in a plug of half-width

    y0 = tau0 / (rho f).

**Reference** (Bird, Stewart & Lightfoot, ideal Bingham):

    u(y) = rho f / (2 eta) (H^2 - y^2) - tau0 / eta (H - y)   for y >= y0,
    u(y) = u(y0)                                              in the plug.

The regularised model is the ideal one to within tau0 e^{-m gamma_dot}.

**Setup.** L = 1 m, rho = 1 kg/m^3, eta = 1 Pa s, f = 8 m/s^2 and
tau0 = 2 Pa, so that y0 = H / 2 (the plug fills half the channel) and the plug
speed is 0.25 m/s (a Newtonian fluid would reach 1 m/s). N particles across the
gap in a periodic box of 8 r0 x 8 r0. The fluid starts at rest; the run goes to
t = 3 s (three viscous times L^2 rho / eta), where the profile no longer
changes. m is swept (1e3, 1e4, 1e5 s; the paper's is 1e5 s): the m dependence
shows where the regularisation, not the discretisation, sets the error.

- Full level: N = 10, 15, 20 at m = 1e5; N = 20 at m = 1e3, 1e4; then N = 30
  and 40 at m = 1e5, to see where the tolerance is met.
- Quick level (the pytest test): N = 10 at m = 1e5.

**Comparison.** Per fluid particle, u_x against the exact u(z) (L2 relative
error). The computed plug half-width is the largest |z - H| among particles
whose speed is within 1 % of the largest. For the exact profile that edge lies
sqrt(0.02 eta u_plug / (rho f)) = 0.025 m outside y0. A yield criterion
mu gamma_dot >= tau0 cannot mark the plug: with m = 1e5 s any shear rate above
1e-4 /s counts as yielded, and the particle noise is larger than that.

**Tolerances** (issue 3, not relaxed):

- N = 20: L2 error at most 2 %; plug half-width within one particle spacing
  of y0.
- Quick level, N = 10: the L2 error against its measured value plus a tenth.
  The plug width is only reported there: at N = 10 its edge is smeared over
  the kernel support, 2 spacings narrower than y0.
- Plug half-width against H checked below 0.75 (0.5 for one invariant, 1 for
  the other; see below).

**The shear-rate invariant.** `solver/core/rheology.py` takes gamma_dot =
sqrt(2 d:d), which is |du/dz| here; the paper writes sqrt(tr(d^2)/2), half of
it. With the paper's invariant Eq. (5) gives tau = eta gamma_dot + 2 tau0 in
this flow: the plug half-width would be 2 tau0 / (rho f) = H, the whole
channel, and nothing would flow. The measured plug half-width against H and
the plug speed tell the two apart.

**What the runs show.** The error is set by resolution, not by m.

| N | L2 relative error |
|---|---|
| 10 | 33 % |
| 15 | 14 % |
| 20 | 6.2 % (the same at m = 1e3, 1e4 and 1e5) |
| 30 | 3.3 % |
| 40 | 2.1 % |

- Order 2.0 over N = 10-40. The 2 % tolerance is not met at the N = 20 the
  issue names, nor quite at N = 40.
- Why: at N = 10 the sheared layer between wall and plug (L/4) is 2.5
  spacings wide, less than the kernel support (2.6 r0). The corrected
  velocity gradient averages the shear rate over the whole layer and part of
  the plug, underestimates it, and overestimates mu = eta + tau0 / gamma_dot:
  the flow comes out slow.
- The plug edge, by the 1 % criterion, lies 1.5 r0 inside y0 at N = 20 and 40
  (1.0 r0 at 30): the flow just outside the plug is slow by the same
  smearing.
- The computed plug half-width is 0.42 H at N = 40: the shear-rate invariant
  sqrt(2 d:d) is the one the flow follows (the paper's would have held the
  whole channel still).
"""
import numpy as np

from verification import channel
from cases.framework import Result

L, RHO, ETA, F, TAU0 = 1.0, 1.0, 1.0, 8.0, 2.0
H = L / 2
Y0 = TAU0 / (RHO * F)
T_END = 3.0
LEVELS = {"quick": [(10, 1e5)], "full": [(10, 1e5), (15, 1e5), (20, 1e3), (20, 1e4), (20, 1e5), (30, 1e5), (40, 1e5)]}


def exact(z):
    y = np.abs(z - H)
    ys = np.maximum(y, Y0)
    return RHO * F / (2 * ETA) * (H**2 - ys**2) - TAU0 / ETA * (H - ys)


def simulate(n, m):
    sim = channel.build(n, ETA / RHO, accel=(F, 0.0, 0.0), length=L,
                        material={"yield_stress": TAU0, "papanastasiou_m": m},
                        viscosity={"model": "bingham", "solver": "implicit"})
    samples, wall = channel.sample(sim, [T_END])
    s = samples[0]
    s["l2"], s["max"] = channel.errors(s["u"], exact(s["z"]), exact(np.array([H]))[0])
    # the plug: particles within 1 % of the largest speed
    rigid = s["u"] >= 0.99 * s["u"].max()
    s["plug"] = float(np.abs(s["z"][rigid] - H).max())
    s["r0"] = L / n
    return s, wall


def run(level):
    res = Result("bingham_channel", level)
    runs = {(n, m): simulate(n, m) for n, m in LEVELS[level]}
    lines = ["## Errors at t = 3 s", "", "| N | m (s) | steps | L2 relative | max / u_plug | plug half-width y0_h / r0 off | run wall time (s) |",
             "|---|---|---|---|---|---|---|"]
    for (n, m), (s, wall) in runs.items():
        lines.append(f"| {n} | {m:g} | {s['steps']} | {s['l2']:.4g} | {s['max']:.4g} | {(s['plug'] - Y0) / s['r0']:+.3g} | {wall:.1f} |")
    res.markdown("\n".join(lines))
    for (n, m), (s, _) in runs.items():
        if level == "quick":
            # the measured N = 10 error, 0.34, plus a tenth: a regression trips it
            res.check(f"L2 relative error, N = {n}, m = {m:g}", s["l2"], 0.37)
        else:
            res.check(f"L2 relative error, N = {n}, m = {m:g}", s["l2"], 0.02 if n == 20 else None)
        # at N = 10 the plug edge is smeared over the kernel support: reported, checked at N = 20
        res.check(f"plug half-width error (abs) / r0, N = {n}, m = {m:g}", abs(s["plug"] - Y0) / s["r0"], 1.0 if n == 20 else None)
    # the invariant: sqrt(2 d:d) gives y0 = H/2, the paper's sqrt(tr(d^2)/2) y0 = H (no flow)
    finest = runs[max(runs, key=lambda k: (k[0], k[1]))][0]
    res.check(f"plug half-width / H, N = {max(n for n, _ in runs)} (0.5 for sqrt(2 d:d), 1 for the paper's invariant)",
              finest["plug"] / H, 0.75)
    if level == "full":
        ns = [n for n, m in runs if m == 1e5]
        res.check("observed order of the L2 error, m = 1e5", channel.order(ns, [runs[(n, 1e5)][0]["l2"] for n in ns]))
    _figure(res, runs)
    return res


def _figure(res, runs):
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 4))
    zz = np.linspace(0, L, 401)
    ax.plot(exact(zz), zz, "k-", lw=1, label="exact (ideal Bingham)")
    for i, ((n, m), (s, _)) in enumerate(runs.items()):
        zc, uc = channel.bin_profile(s["z"], s["u"], L, n)
        ax.plot(uc, zc, "o", ms=3, color=f"C{i}", label=f"N = {n}, m = {m:g} s")
    for y in (H - Y0, H + Y0):
        ax.axhline(y, color="grey", lw=0.6, ls=":")
    ax.set_xlabel("u_x (m/s)")
    ax.set_ylabel("z (m)")
    ax.set_title("Bingham channel flow at steady state (dotted: plug edges)")
    ax.legend(fontsize=7)
    res.figure("bingham_channel_profiles.png", fig)
