"""# Viscous gravity current on a no-slip plate (Huppert 1982)

**What it checks.** The regime in which the slump flow spends most of its
time: a layer a few particle spacings thick spreading over a plate, driven by
its own weight against its viscosity. The free surface (P = 0 and its
detection), the plate's no-slip dummy layers, the implicit viscous solve and
the projection must together give the lubrication flow of a thin film, whose
front has an exact similarity law. The slump's concrete ends at about 600 mm
in a layer three of the paper's spacings thick (reports/validation/mix1_flow.md):
this case says what a layer that thin costs in accuracy, with a Newtonian fluid,
where the answer is known.

**Problem.** A column of Newtonian fluid (density rho, kinematic viscosity
nu, volume V) released on a horizontal no-slip plate. Once the current is
thin (height h << radius) the momentum balance is lubrication, and the
height obeys

    dh/dt = g / (3 nu) (1/r) d/dr ( r h^3 dh/dr ),

with the volume fixed.

**Reference.** Its similarity solution for a constant
volume (Huppert 1982, JFM 121; here from the Barenblatt solution of the
porous-medium equation dh/dtau = lap(h^4), tau = g t / (12 nu), in two
dimensions):

    r_N(t) = eta_N (g V^3 t / (3 nu))^(1/8),   eta_N = (1024 / (81 pi^3))^(1/8) = 0.8941,
    h(r, t) = h_0(t) (1 - r^2 / r_N^2)^(1/3),   h_0 = tau^(-1/4) C^(1/3),   C = (V / (16 pi))^(3/4).

The released column is not thin, so the current reaches this law from its own
start: the similarity solution holds with a virtual time origin t_0,
r_N^8 = eta_N^8 g V^3 (t - t_0) / (3 nu). The spreading rate, the slope of
r_N^8 against t, does not depend on t_0; it gives an effective
eta = (3 nu slope / (g V^3))^(1/8) to compare with eta_N.

**Setup.** rho = 2454 kg/m^3 (Mix 1), eta = 50 Pa s (nu = 0.0204 m^2/s, about
five times Mix 1's plastic viscosity, so that the current is viscous, Re =
U h / nu below 0.1, from 0.5 s on), V = 5.50 litres (the Abrams cone's) as a
cylinder of radius 0.1 m and height 0.175 m filled in rings
(`fluid.placement = "conformal"`), on a no-slip plate 0.8 m square; the
implicit viscous solve (Jacobi-PCG to 1e-5, as the mix scenes). Sampled at
t = 0.5, 1, 2, 3, 4 and 5 s. Full level: 2,000, 5,000 and 15,000 particles
(r0 = 13.6, 10.3 and 7.2 mm; the paper's 6.15 mm is 23,581 in the cone);
quick level (the pytest test): 2,000.

**Comparison.** The front r_N is the slump pages' (solver/measure/slump.py): the
mean over 72 sectors of 5 degrees of the outermost particle's radius, plus
half a spacing (a particle stands for the cube of fluid about it); the
profile the mean column top per radial bin. Its relative difference from the similarity law
at each time; eta from a least-squares line through r_N^8 over 2 to 5 s; the
height at the axis (the highest particle within 2 spacings of the axis, plus
half a spacing) against h_0; and the layer's depth in spacings, h_0 / r0.

**Tolerances.** At the finest resolution the front at 5 s within 5 % of the
similarity law (the virtual origin alone moves it by about 1 %, and EN
12350-8 reads a spread of 600 mm to 10 mm, 1.7 %; 5 % is what the slump
pages can claim for their own layer, three spacings deep) and eta within 5 %
of eta_N. Quick level: the 2,000-particle front at 5 s, measured 9.9 % short
(3.8 % before the plate's kinematic condition, below), within 12 %, so that
a regression of the thin-layer flow trips it.

**What the runs show.** At every resolution the front follows the
similarity law within 8 % from 0.5 s and within 5.2 % from 3 s where the
layer is more than two spacings deep, and the finest run passes: its front
3.6 % ahead at 5 s and its spreading rate (eta) 3.8 % above Huppert's. Its
height at the axis is 17 % above h_0 (31.9 against 27.2 mm; the highest
particle, so the surface's roughness adds to it). The error does not shrink
steadily with the spacing: at 2,002 particles (the layer 2.0 spacings deep
at the axis at 5 s) the front is 9.9 % short and spreads 16.7 % slow, at
5,338 (2.6 spacings) 4.3 % ahead, at 14,784 (3.8 spacings) 3.6 % ahead. So at two to four spacings across the layer the
discretisation is not yet in its asymptotic range; a finer run (40,000
particles, 5.4 spacings) would say whether the excess goes to zero, and was
not run (about 25 minutes here). What it is not: the no-slip plate sits
where it should to 0.01 r0 (`case_couette.py`), the current is viscous (Re
below 0.1 from 0.5 s), and lubrication's own error at h / r = 0.1 is of
order (h / r)^2, 1 %; half a spacing of the front's definition is 1.2 % at
the finest run. What goes with it: the layer dilates. Inside half the front
radius, the layer's height (the 95th percentile of the particles' heights,
plus half a spacing) over the fluid volume per unit plate area there is
0.69, 1.54 and 1.16 at 5 s for 2,002, 5,338 and 14,784 particles: the layer
that holds fewer particles than its depth lags, the ones that stand taller
than their volume run ahead, the most dilated the most. At 5,338 particles
about two spacings' worth of fluid stands in three layers. Nothing in the
model closes such a layer: where a pressure row's support holds a free-surface
particle, and in a layer three spacings deep every row's does, the density relaxation
corrects compression only (solver/step/projection.py, "Density invariance"), so
an expanded thin layer stays expanded, and a thicker layer carries more
flux (h^3). The profile (the mean column top per radial bin, as the slump
pages draw it) shows the same layer from above: inside the front it lies
below the similarity profile, by about a quarter at mid-radius at 14,784
particles, while the highest particles stand above it, so the top layer is
full of holes, which lower the columns' mean. And it shows what a particle
layer cannot do: it does not taper below about two spacings, and ends in a
step of 10 to 17 mm where the similarity profile goes to zero.

The plate's kinematic condition (solver/step/boundaries.py, since 2026-12-18).
Before it the no-slip plate held the layer by its viscous ghost and the
projection's contact alone, and the 2,002-particle current sank into it:
at 5 s 265 of its particles were below the plate's surface, down to 0.86 r0
(161 at 0.5 s), and its front was 3.8 % short. Held out of the plate, its
bottom layer would move down at a median 2 to 7 mm/s after the projection
(from 1 s; the fluid's median speed is 4 to 30 mm/s), where lubrication
gives about 0.1 mm/s at that height: the pressure of a layer this thin does
not carry all of its weight while it spreads (a layer at rest, two to five
spacings deep, it carries to 1e-3 of g dt). So the layer above settles onto
the held bottom layer, the two merge (the height at the axis 19.4 mm, 1.4
spacings, against 27.0 before), and the thinner layer carries less flux.
The two finer runs, more than two spacings deep, moved by less than half a
per cent (5,338: 4.7 to 4.3 % ahead; 14,784: 3.5 to 3.6 %).

What it means for the slump: Mix 1 at the paper's spacing ends in a layer
about three spacings deep at about the same radius (300 mm). A Newtonian
layer that deep runs 3.6 to 4.3 % ahead of lubrication theory here, 10 to 13 mm
of radius, 20 to 26 mm of a spread's diameter: the discretisation's share in
a slump spread, before rheology and friction enter.
"""
import math
import time

import numpy as np

from solver import scene
from solver.measure import slump
from solver.core.particles import FLUID
from solver.step.simulation import Simulation
from cases.framework import Result

RHO, ETA, G = 2454.0, 50.0, 9.81
NU = ETA / RHO
RADIUS, HEIGHT = 0.1, 0.175  # m: the initial column, the Abrams cone's 5.50 litres
PLATE = 0.4  # m: half the plate's side (the similarity front reaches 0.293 m at 5 s)
TIMES = [0.5, 1.0, 2.0, 3.0, 4.0, 5.0]  # s
FIT_FROM = 2.0  # s: the slope of r_N^8 is fitted from here to the end
ETA_N = (1024.0 / (81.0 * math.pi**3)) ** 0.125
LEVEL_N = {"quick": [2000], "full": [2000, 5000, 15000]}


def front_radius(t, volume):
    """Huppert's similarity front r_N(t) (m) for a current of ``volume`` (m^3) released at t = 0."""
    return ETA_N * (G * volume**3 * t / (3.0 * NU)) ** 0.125


def axis_height(t, volume):
    """Similarity height at the axis h_0(t) = tau^(-1/4) (V / (16 pi))^(1/4), tau = g t / (12 nu) (m)."""
    return (G * t / (12.0 * NU)) ** -0.25 * (volume / (16.0 * math.pi)) ** 0.25


def profile(r, t, volume):
    """Similarity height h(r, t) (m): h_0 (1 - r^2 / r_N^2)^(1/3), zero beyond the front."""
    return axis_height(t, volume) * np.cbrt(np.clip(1.0 - (r / front_radius(t, volume)) ** 2, 0.0, None))


def build(n):
    raw = {
        "effects": ["gravity", "viscosity"],
        "domain": {"lo": [-PLATE, -PLATE, -0.1], "hi": [PLATE, PLATE, HEIGHT + 0.1]},
        "resolution": {"particles": n},
        "material": {"density": RHO, "plastic_viscosity": ETA},
        "viscosity": {"model": "newtonian", "solver": "implicit", "tolerance": 1e-5, "preconditioner": "jacobi"},
        "run": {"end_time": TIMES[-1]},
        "fluid": [{"shape": "cylinder", "base": [0.0, 0.0, 0.0], "radius": RADIUS, "height": HEIGHT, "placement": "conformal"}],
        "wall": [{"shape": "box", "lo": [-PLATE, -PLATE, -1.0], "hi": [PLATE, PLATE, 0.0], "mode": "solid", "condition": "no-slip"}],
    }
    return Simulation(scene.resolve(raw))


def measure(sim):
    """Front radius (m), the height at the axis (m), the surface height profile (bin centres, heights; m) and the
    layer's dilation inside half the front radius (its height over the fluid volume per unit plate area there).

    The front and the profile are the slump pages' own (solver.measure.slump): the mean over 5-degree sectors of the
    outermost particle's radius plus r0 / 2, and the mean column top per radial bin.
    """
    st, dx = sim.state, sim.dx
    fluid = st.kind == FLUID
    x = st.x[fluid]
    r = np.hypot(x[:, 0], x[:, 1])
    front = slump.measure_spread(x, dx).front_radius
    axis = float(x[r < 2 * dx, 2].max()) + 0.5 * dx
    centres, heights = slump.height_profile(x, dx)
    inner = r < 0.5 * front
    per_area = st.vol[fluid][inner].sum() / (math.pi * (0.5 * front) ** 2)
    dilation = (np.percentile(x[inner, 2], 95) + 0.5 * dx) / per_area
    return front, axis, centres, heights, dilation


def simulate(n):
    sim = build(n)
    volume = float(sim.state.vol[sim.state.kind == FLUID].sum())
    t0 = time.perf_counter()
    samples = []
    for t in TIMES:
        while sim.t < t - 1e-12:
            sim.step(dt_cap=t - sim.t)
        front, axis, r, h, dilation = measure(sim)
        samples.append({"t": sim.t, "front": front, "axis": axis, "r": r, "h": h, "dilation": dilation})
    return {"n": int((sim.state.kind == FLUID).sum()), "dx": sim.dx, "volume": volume, "samples": samples,
            "steps": sim.steps, "wall": time.perf_counter() - t0}


def effective_eta(run):
    """eta from the least-squares slope of r_N^8 against t over t >= FIT_FROM, and the virtual origin t_0 (s)."""
    t = np.array([s["t"] for s in run["samples"]])
    r8 = np.array([s["front"] for s in run["samples"]]) ** 8
    late = t >= FIT_FROM - 1e-9
    slope, intercept = np.polyfit(t[late], r8[late], 1)
    return (3.0 * NU * slope / (G * run["volume"] ** 3)) ** 0.125, -intercept / slope


def run(level):
    ns = LEVEL_N[level]
    res = Result("gravity_current", level)
    runs = {n: simulate(n) for n in ns}

    lines = ["| particles | r0 (mm) | t (s) | front (mm) | similarity (mm) | difference | height at the axis (mm) | h_0 (mm) | h_0 / r0 |",
             "|---|---|---|---|---|---|---|---|---|"]
    for n in ns:
        ru = runs[n]
        for s in ru["samples"]:
            ref = front_radius(s["t"], ru["volume"])
            h0 = axis_height(s["t"], ru["volume"])
            lines.append(f"| {ru['n']:,} | {ru['dx'] * 1e3:.1f} | {s['t']:.2f} | {s['front'] * 1e3:.1f} | {ref * 1e3:.1f} | "
                         f"{s['front'] / ref - 1:+.1%} | {s['axis'] * 1e3:.1f} | {h0 * 1e3:.1f} | {h0 / ru['dx']:.2f} |")
    lines += ["", "| particles | eta from the slope of r_N^8, 2-5 s | against eta_N = 0.8941 | virtual origin t_0 (s) | dilation at 1 s | at 5 s | steps | wall time (s) |",
              "|---|---|---|---|---|---|---|---|"]
    for n in ns:
        eta, origin = effective_eta(runs[n])
        lines.append(f"| {runs[n]['n']:,} | {eta:.4f} | {eta / ETA_N - 1:+.1%} | {origin:.2f} | {runs[n]['samples'][TIMES.index(1.0)]['dilation']:.3f} | "
                     f"{runs[n]['samples'][-1]['dilation']:.3f} | {runs[n]['steps']} | {runs[n]['wall']:.0f} |")
    res.markdown("\n".join(lines))

    finest = runs[ns[-1]]
    last = finest["samples"][-1]
    miss = last["front"] / front_radius(last["t"], finest["volume"]) - 1
    eta, _ = effective_eta(finest)
    label = f"{finest['n']:,} particles"
    if level == "quick":
        res.check(f"{label}: abs(front at 5 s / similarity law - 1)", abs(miss), 0.12)
    else:
        res.check(f"{label}: abs(front at 5 s / similarity law - 1)", abs(miss), 0.05)
        res.check(f"{label}: abs(eta from the spreading rate / eta_N - 1)", abs(eta / ETA_N - 1), 0.05)
        for n in ns[:-1]:
            s = runs[n]["samples"][-1]
            res.check(f"{runs[n]['n']:,} particles: front at 5 s / similarity law - 1", s["front"] / front_radius(s["t"], runs[n]["volume"]) - 1)
    res.check(f"{label}: dilation at 5 s (height over volume per area inside half the front radius)", last["dilation"])
    res.check(f"{label}: depth at the axis at 5 s in spacings, h_0 / r0",
              axis_height(last["t"], finest["volume"]) / finest["dx"])
    res.figure("gravity_current.png", _figure(ns, runs))
    return res


def _figure(ns, runs):
    import matplotlib.pyplot as plt

    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(9.5, 3.8))
    tt = np.linspace(0.3, TIMES[-1], 100)
    volume = runs[ns[-1]]["volume"]
    ax1.plot(tt, front_radius(tt, volume) * 1e3, "k-", lw=1, label="similarity (Huppert 1982)")
    for n in ns:
        ru = runs[n]
        ax1.plot([s["t"] for s in ru["samples"]], [s["front"] * 1e3 for s in ru["samples"]], "o-", ms=3, lw=0.8, label=f"{ru['n']:,} particles")
        last = ru["samples"][-1]
        ax2.plot(last["r"] * 1e3, last["h"] * 1e3, ".-", ms=3, lw=0.8, label=f"{ru['n']:,} particles")
    rr = np.linspace(0.0, front_radius(TIMES[-1], volume), 200)
    ax2.plot(rr * 1e3, profile(rr, TIMES[-1], volume) * 1e3, "k-", lw=1, label="similarity")
    ax1.set(xlabel="t (s)", ylabel="front radius (mm)", title="front")
    ax2.set(xlabel="r (mm)", ylabel="surface height (mm)", title=f"profile at t = {TIMES[-1]:g} s")
    ax1.legend(fontsize=7)
    ax2.legend(fontsize=7)
    fig.tight_layout()
    return fig
