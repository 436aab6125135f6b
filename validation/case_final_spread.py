"""# What stops the slump flow: the yield stress, or the plate's friction

**The question.** The paper gives every mix tau0 = 200 Pa (sections 3 and 9)
and friction walls whose traction is proportional to the slip velocity, with
no static threshold (section 6; here `walls.friction_coefficient`, c =
1.45e4 Pa s/m). Its Mix 1 run was "just over 600 mm" at 17 s and still
moving; Table 1's measured final spreads are 760 to 910 mm. This page asks,
with two closed-form models and no run, what each of the two mechanisms lets
the spread reach, and when.

**1. Yield stress on a no-slip plate (Roussel & Coussot 2005).** A thin
pancake at rest holds its weight by the yield stress at the plate:
rho g h |dh/dr| = tau0, so h(r)^2 = 2 tau0 (R - r) / (rho g), and its volume

    Omega = int_0^R 2 pi r h dr = (8 pi / 15) sqrt(2 tau0 / (rho g)) R^(5/2),
    i.e.  tau0 = 225 rho g Omega^2 / (128 pi^2 R^5),

Roussel & Coussot's relation for the final spread (valid where h << R;
inertia and surface tension neglected), with Omega = 5.498e-3 m^3, the
Abrams cone's volume.

**2. Slip on the friction plate.** Once the base stress is below tau0 the
concrete moves as a plug that slides at v = tau_w / c, tau_w = rho g h |dh/dr|
the base stress. Mass conservation then gives a porous-medium equation,

    dh/dt = (rho g / (3 c)) lap(h^3),

whose point-release (Barenblatt) solution spreads as R(t) ~ t^(1/6) with a
front speed R / (6 t). Its front never stops: it only slows, and it reaches
`slump.stop_speed` (1 mm/s, the criterion of `run.until_stopped`) at a time
given below. The pancake at the end of model 1 would still slide at
tau0 / c = 14 mm/s on this plate: with the paper's friction law the yield
stress does not hold the concrete where it would hold it on a no-slip plate.
The model leaves out the yield stress inside the plug (a sliding pancake
must still thin, and that deformation costs a stress of order tau0 through
its depth), the lift of the cone and inertia: it is an upper bound on what
the friction lets the late flow reach, not a description of its first
second. Where the paper's tau0 stops a sliding pancake, if it does, is for
the run to stop to show (benchmarks/test_headline.py).

**Comparison.** The page checks the two closed forms numerically (the
volume of each profile by quadrature, and the Barenblatt profile against the
equation by finite differences) and reports, next to the paper and Table 1,
what each model gives. Our own runs enter the figure from the headline
records (benchmarks/results/, the spread at their last time).
"""
import json
import math
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
from scipy import integrate

from solver import scene
from validation import mixes
from verification.framework import Result

ROOT = Path(__file__).resolve().parents[1]
SCENE = ROOT / "validation" / "scenes" / "mix1.toml"
G = 9.81  # m/s^2
PAPER_17S = (17.0, 0.600)  # section 9.1: "just over 600 mm" after 17 s, Mix 1
PAPER_T500 = (2.2, 0.500)  # section 9.1: 500 mm at 2.2 s
CAP_S = 120.0  # run.end_time of the headline run to stop (benchmarks/test_headline.py)

# The Barenblatt solution of u_t = lap(u^m) in d dimensions (time rescaled by D = rho g / (3 c)):
M, DIM = 3, 2
ALPHA = DIM / (DIM * (M - 1) + 2)  # 1/3
BETA = ALPHA / DIM  # 1/6: R ~ t^(1/6)
K = ALPHA * (M - 1) / (2 * M * DIM)  # 1/18


def cone_volume(sc):
    """Volume of the Abrams cone of the scene (m^3)."""
    c = sc["cone"]
    return math.pi * c["height"] * (c["base_radius"] ** 2 + c["base_radius"] * c["top_radius"] + c["top_radius"] ** 2) / 3


def yield_radius(tau0, rho, volume):
    """Final radius of a pancake held by its yield stress on a no-slip plate (m), Roussel & Coussot (2005)."""
    return (225 * rho * G * volume**2 / (128 * math.pi**2 * tau0)) ** 0.2


def yield_stress_of(radius, rho, volume):
    """The yield stress (Pa) whose pancake has this final radius (m)."""
    return 225 * rho * G * volume**2 / (128 * math.pi**2 * radius**5)


def yield_profile(r, tau0, rho, radius):
    """Thickness h(r) of the pancake at rest (m)."""
    return np.sqrt(2 * tau0 * np.clip(radius - r, 0.0, None) / (rho * G))


class SlipSpread:
    """The Barenblatt solution of dh/dt = (rho g / (3 c)) lap(h^3): a plug of volume V sliding on a plate of friction c."""

    def __init__(self, rho, c, volume):
        self.d = rho * G / (3 * c)  # m/s: the rescaling of time
        self.C = (3 * K * volume / (2 * math.pi)) ** (2 / 3)  # from the volume, independent of time

    def h(self, r, t):
        s = self.d * t
        return s**-ALPHA * np.sqrt(np.clip(self.C - K * r**2 * s ** (-2 * BETA), 0.0, None))

    def front(self, t):
        """Front radius (m) at time t (s)."""
        return math.sqrt(self.C / K) * (self.d * t) ** BETA

    def speed(self, t):
        """Front speed dR/dt (m/s)."""
        return BETA * self.front(t) / t

    def time_at_speed(self, v):
        """The time (s) at which the front has slowed to v (m/s)."""
        # dR/dt = BETA sqrt(C/K) d^BETA t^(BETA - 1)
        return (v / (BETA * math.sqrt(self.C / K) * self.d**BETA)) ** (1 / (BETA - 1))


def headline_points():
    """(simulated s, spread m) of every saved headline run with a spread (benchmarks/results/)."""
    out = []
    for path in sorted((ROOT / "benchmarks" / "results").glob("*/*_headline*.json")):
        for b in json.loads(path.read_text())["benchmarks"]:
            e = b["extra_info"]
            if e.get("final_spread_m"):
                out.append((e["simulated_s"], e["final_spread_m"], path.stem.split("_")[0]))
    return out


def run(level):
    res = Result("final_spread", level)
    sc = scene.load(SCENE)
    volume, c = cone_volume(sc), sc["walls"]["friction_coefficient"]
    stop = sc["slump"]["stop_speed"]
    data = mixes.load()
    tau0 = data["mix1"].yield_stress
    rho1 = data["mix1"].density

    # Model 1, verified: the profile's volume by quadrature.
    r1 = yield_radius(tau0, rho1, volume)
    vol = integrate.quad(lambda r: 2 * math.pi * r * yield_profile(r, tau0, rho1, r1), 0, r1, epsabs=0, epsrel=1e-12)[0]
    res.check("yield pancake: abs(volume by quadrature / cone volume - 1)", abs(vol / volume - 1), 1e-9)
    h0 = float(yield_profile(0.0, tau0, rho1, r1))
    res.check("yield pancake: centre height / radius (thin: well below 1)", h0 / r1, 0.5)

    # Model 2, verified: volume conserved, and the profile solves the equation.
    slip = SlipSpread(rho1, c, volume)
    for t in (3.0, 17.0):
        vol = integrate.quad(lambda r: 2 * math.pi * r * slip.h(r, t), 0, slip.front(t), epsabs=0, epsrel=1e-12)[0]
        res.check(f"slip spread at {t:g} s: abs(volume by quadrature / cone volume - 1)", abs(vol / volume - 1), 1e-8)
    t, dt = 5.0, 1e-4
    r = np.linspace(0.1, 0.8, 8) * slip.front(t)
    dr = 1e-4 * slip.front(t)
    lhs = (slip.h(r, t + dt) - slip.h(r, t - dt)) / (2 * dt)

    def flux(rr):
        return rr * (slip.h(rr + dr / 2, t) ** 3 - slip.h(rr - dr / 2, t) ** 3) / dr

    rhs = slip.d * (flux(r + dr / 2) - flux(r - dr / 2)) / dr / r
    # second-order differences with steps 1e-4 of the scales: truncation ~1e-7 relative
    res.check("slip spread: largest abs(dh/dt - D lap(h^3)) / largest abs(dh/dt), 5 s, 0.1-0.8 R", float(np.abs(lhs - rhs).max() / np.abs(lhs).max()), 1e-5)

    # What each model says, against the paper and Table 1.
    res.check("Mix 1, tau0 = 200 Pa, no-slip plate: final spread (m)", 2 * r1)
    res.check("slip on the paper's friction plate: the yield pancake's sliding speed tau0 / c (m/s)", tau0 / c)
    res.check("slip model: spread at 17 s (m; the paper: just over 0.6)", 2 * slip.front(17.0))
    t_stop = slip.time_at_speed(stop)
    res.check(f"slip model: time at which the front slows to slump.stop_speed = {stop:g} m/s (s)", t_stop)
    res.check("slip model: spread then (m)", 2 * slip.front(t_stop))

    implied = {}
    lines = ["| mix | rho (kg/m^3) | Table 1 spread (mm) | final spread with tau0 = 200 Pa, no slip (mm) | "
             "tau0 that Table 1's spread implies (Pa) | slip model at 17 s (mm) |", "|---|---|---|---|---|---|"]
    for key, m in data.items():
        rad = yield_radius(m.yield_stress, m.density, volume)
        implied[key] = yield_stress_of(m.spread_mm / 2000, m.density, volume)
        lines.append(f"| {m.name} | {m.density:g} | {m.spread_mm:g} | {2000 * rad:.0f} | {implied[key]:.1f} | "
                     f"{2000 * SlipSpread(m.density, c, volume).front(17.0):.0f} |")
        res.check(f"{m.name}: tau0 implied by Table 1's spread (Pa)", implied[key])
    low, high = min(implied.values()), max(implied.values())
    times = [1.0, 2.2, 3.0, 5.0, 10.0, 17.0, 30.0, 60.0]
    lines += ["", "The slip model for Mix 1 (c = %.4g Pa s/m):" % c, "",
              "| t (s) | " + " | ".join(f"{x:g}" for x in times) + " |", "|---|" + "---|" * len(times),
              "| spread (mm) | " + " | ".join(f"{2000 * slip.front(x):.0f}" for x in times) + " |",
              "| front speed (mm/s) | " + " | ".join(f"{1000 * slip.speed(x):.1f}" for x in times) + " |"]
    lines += ["", f"**Reading.** With tau0 = {tau0:g} Pa a no-slip plate would hold Mix 1 at {2000 * r1:.0f} mm, "
              f"{data['mix1'].spread_mm - 2000 * r1:.0f} mm short of Table 1's {data['mix1'].spread_mm:g} mm; Table 1's four spreads "
              f"imply yield stresses of {low:.0f} to {high:.0f} Pa by the same relation, {tau0 / high:.0f} to {tau0 / low:.0f} "
              f"times less than the paper's {tau0:g} Pa. So the paper's rheology cannot give Table 1's spreads by its yield "
              f"stress on a plate the concrete does not slide on. Its friction law lets the concrete slide, with no static "
              f"threshold: the slip model spreads to {2000 * slip.front(17.0):.0f} mm at 17 s (the paper's run: just over "
              f"600 mm, still moving), and its front slows to {1000 * stop:g} mm/s (`slump.stop_speed`) only after "
              f"{t_stop:.0f} s, at {2000 * slip.front(t_stop):.0f} mm ({'within' if t_stop <= CAP_S else 'beyond'} the "
              f"{CAP_S:g} s cap of the headline run to stop). Unless the yield stress inside the sliding plug stops it first (the model leaves that out), a run "
              f"until the flow stops on the paper's plate is a minute of flow or more, and what ends it is the friction "
              f"coefficient, not the yield stress. On a no-slip plate (`walls.base = \"no-slip\"`) the yield stress would "
              f"hold it near {2000 * r1:.0f} mm."]
    res.markdown("\n".join(lines))

    fig, ax = plt.subplots(figsize=(6.4, 3.8))
    tt = np.geomspace(0.5, CAP_S * 1.2, 200)
    ax.plot(tt, [2000 * slip.front(x) for x in tt], label="slip model (paper's friction plate)")
    ax.axhline(2000 * r1, color="k", ls="--", lw=1, label=f"yield stress {tau0:g} Pa, no-slip plate")
    ax.axhline(805, color="grey", ls=":", lw=1, label="Table 1, measured")
    ax.plot(*zip(*[(a, 1000 * b) for a, b in (PAPER_T500, PAPER_17S)]), "s", color="C3", label="paper, simulated")
    pts = headline_points()
    if pts:
        ax.plot([p[0] for p in pts], [1000 * p[1] for p in pts], "o", color="C2", label="headline runs here")
    ax.axvline(t_stop, color="C0", lw=0.8, alpha=0.5)
    ax.set_xscale("log")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("spread (mm)")
    ax.set_title("Mix 1: what each mechanism lets the spread reach")
    ax.legend(fontsize=7)
    fig.tight_layout()
    res.figure("final_spread.png", fig)
    return res
