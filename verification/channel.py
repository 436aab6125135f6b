"""Shared setup of the plate-channel cases (Poiseuille and Couette start-up).

The fluid fills 0 < z < L between two no-slip `solid` plates (four dummy
layers each, below z = 0 and above z = L); x and y are periodic over a box of
P r0 x P r0. Units: rho = 1, eta = nu (so nu is in m^2/s), L = 1 m.
The plates are boxes much thicker than four layers and wider than the domain,
so that every dummy particle's depth and normal refer to the wetted face (a
box exactly four layers thick would give its lower layers the far face's
depth and normal).
"""
import time

import numpy as np

from solver import scene
from solver.core.particles import FLUID
from solver.step.simulation import Simulation

PERIOD = 8  # periodic box length in spacings: >= 3 kernel supports (2.6 r0 each)


def build(n_across, nu, accel=(0.0, 0.0, 0.0), length=1.0, material=None, viscosity=None, lower=None, effects=(), timestep=None):
    """Simulation of the channel with ``n_across`` particles across the gap.

    ``material``, ``viscosity`` and ``timestep`` add keys to those tables (a Bingham model, a longer step),
    ``lower`` to the lower plate's wall table (a friction condition);
    ``effects`` are appended to the effects list, after all others (``("smoothing",)``).
    """
    r0 = length / n_across
    big = 10.0 * length
    raw = {
        "effects": ["gravity", "viscosity"] if any(accel) else ["viscosity"],
        "domain": {"lo": [0.0, 0.0, -4 * r0], "hi": [PERIOD * r0, PERIOD * r0, length + 4 * r0], "periodic": [True, True, False]},
        "resolution": {"spacing": r0},
        "material": {"density": 1.0, "plastic_viscosity": nu},
        "run": {"end_time": 1.0},
        "fluid": [{"shape": "box", "lo": [-big, -big, 0.0], "hi": [big, big, length]}],
        "wall": [
            {"shape": "box", "lo": [-big, -big, -big], "hi": [big, big, 0.0], "mode": "solid", "condition": "no-slip"},
            {"shape": "box", "lo": [-big, -big, length], "hi": [big, big, big], "mode": "solid", "condition": "no-slip"},
        ],
    }
    raw["wall"][0].update(lower or {})
    if raw["wall"][0]["condition"] == "friction":
        raw["effects"].append("friction")
    if any(accel):
        raw["gravity"] = {"acceleration": list(map(float, accel))}
    raw["material"].update(material or {})
    if viscosity:
        raw["viscosity"] = dict(viscosity)
    if timestep:
        raw["timestep"] = dict(timestep)
    raw["effects"].extend(effects)
    return Simulation(scene.resolve(raw))


def sample(sim, times):
    """Advance to each time (exactly) and record the fluid profile there.

    Returns a list of dicts: t, z, u (x velocity), w (largest |u_z|), steps, and
    the wall time of the whole run.
    """
    out = []
    t0 = time.perf_counter()
    for t in times:
        while sim.t < t * (1 - 1e-12):
            sim.step(dt_cap=t - sim.t)
        st = sim.state
        fl = st.kind == FLUID
        out.append({"t": sim.t, "z": st.x[fl, 2].copy(), "u": st.v[fl, 0].copy(), "w": float(np.abs(st.v[fl, 1:]).max()), "steps": sim.steps})
    return out, time.perf_counter() - t0


def errors(u, exact, scale):
    """(L2 relative error, max error / scale) of particle values against the exact ones."""
    l2 = float(np.sqrt(np.sum((u - exact) ** 2) / np.sum(exact**2)))
    return l2, float(np.abs(u - exact).max() / scale)


def order(ns, errs):
    """Least-squares slope p of log(err) = c - p log(N)."""
    ns, errs = np.asarray(ns, float), np.asarray(errs, float)
    if len(ns) < 2 or not np.all(np.isfinite(errs)) or np.any(errs <= 0):
        return float("nan")
    return float(-np.polyfit(np.log(ns), np.log(errs), 1)[0])


def convergence(runs, ns, scale):
    """Worst L2 error over times per N, the largest cross-stream speed / scale, and the observed order."""
    worst = {n: max(s["l2"] for s in runs[n][0]) for n in ns}
    cross = max(s["w"] for n in ns for s in runs[n][0]) / scale
    return worst, cross, order(ns, [worst[n] for n in ns])


def bin_profile(z, u, length, n_bins):
    """Mean u in n_bins equal z-bins (one per particle layer at the start)."""
    edges = np.linspace(0.0, length, n_bins + 1)
    idx = np.clip(np.digitize(z, edges) - 1, 0, n_bins - 1)
    counts = np.bincount(idx, minlength=n_bins)
    sums = np.bincount(idx, weights=u, minlength=n_bins)
    centres = 0.5 * (edges[1:] + edges[:-1])
    ok = counts > 0
    return centres[ok], sums[ok] / counts[ok]


def error_table(ns, runs, times, nu, length):
    """Markdown lines: the errors of every run at every time, and the order at each time."""
    lines = ["## Errors", "", "| N | t nu/L^2 | steps | L2 relative | max / u_max |", "|---|---|---|---|---|"]
    for n in ns:
        for s in runs[n][0]:
            lines.append(f"| {n} | {s['t'] * nu / length**2:g} | {s['steps']} | {s['l2']:.4g} | {s['max']:.4g} |")
    lines += ["", "| t nu/L^2 | observed order of the L2 error |", "|---|---|"]
    for i, t in enumerate(times):
        lines.append(f"| {t:g} | {order(ns, [runs[n][0][i]['l2'] for n in ns]):.3g} |")
    return lines


def verdict(res, level, worst, p):
    """The issue's tolerances, checked at the full level (the quick bounds are each case's own)."""
    if level == "full":
        res.check("L2 relative error, N = 20 (worst over times)", worst[20], 0.01)
        res.check("observed order of the L2 error, N = 10-20", p, 1.5, op=">=")
        for n in sorted(worst)[:-1]:
            res.check(f"L2 relative error, N = {n} (worst over times)", worst[n])


def figures(res, name, title, ns, runs, worst, p, exact, times, length):
    """Profiles against the exact solution at the finest N, and the log-log error plot."""
    import matplotlib.pyplot as plt

    n = ns[-1]
    fig, ax = plt.subplots(figsize=(6, 4))
    zz = np.linspace(0, length, 201)
    for i, s in enumerate(runs[n][0]):
        colour = f"C{i}"
        ax.plot(exact(zz, s["t"]), zz, "-", color=colour, lw=1, label=f"exact, t nu/L^2 = {times[i]:g}")
        zc, uc = bin_profile(s["z"], s["u"], length, n)
        ax.plot(uc, zc, "o", color=colour, ms=4)
    ax.set_xlabel("u_x (m/s)")
    ax.set_ylabel("z (m)")
    ax.set_title(f"{title}, N = {n}: SPH (dots, layer means) and exact")
    ax.legend(fontsize=7)
    res.figure(f"{name}_profiles.png", fig)

    fig, ax = plt.subplots(figsize=(5, 4))
    e = np.array([worst[k] for k in ns])
    ax.loglog(ns, e, "o-", label=f"SPH, worst over times (order {p:.2f})")
    ax.loglog(ns, e[0] * (np.asarray(ns, float) / ns[0]) ** -1.5, "k--", lw=1, label="slope -1.5 (required)")
    ax.axhline(0.01, color="r", lw=0.8, ls=":", label="1 % tolerance")
    ax.set_xlabel("N (particles across the gap)")
    ax.set_ylabel("L2 relative error")
    ax.legend(fontsize=7)
    res.figure(f"{name}_convergence.png", fig)
