"""# What stops the slump flow: the yield stress, or the plate's friction

**What it checks.** What each of the two mechanisms of the paper's model, the
yield stress and the friction walls (`walls.friction_coefficient`), lets the
spread reach, and when, with two closed-form models and no run; and, at the
full level, the run to stop and the stop rule (`run.until_stopped`,
`slump.stop_speed`) against the friction model.

**Problem.** The paper gives every mix tau0 = 200 Pa (sections 3 and 9) and
friction walls whose traction is proportional to the slip velocity, with no
static threshold (section 6; here `walls.friction_coefficient`, c =
1.45e4 Pa s/m). Its Mix 1 run was "just over 600 mm" at 17 s and still
moving; Table 1's measured final spreads are 760 to 910 mm. Which mechanism
stops the flow, and where?

**Reference.** No exact solution of the run; two closed-form models stand in
for it, one per mechanism, next to the paper's printed numbers and Table 1.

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
its depth), the lift of the cone and inertia. It is an upper bound on what
the friction lets the late flow reach, not a description of its first
second. Where the paper's tau0 stops a sliding pancake, if it does, is for
the run to stop to show (3: in the paper's equations it does not).

What model 2 leaves out, the yield stress within the plug, the paper's
equations leave out too where the plug stretches uniformly, u = e (x, y,
-2z), the motion the run shows (its radial velocity is the same through the
depth and proportional to r: the page measures both on the run's last
frame). A Bingham material at yield then has the uniform deviatoric stress
(tau0 / sqrt(3)) diag(1, 1, -2), whose divergence in Eq. (6) vanishes. What
would hold the plug back is the traction at its free surface: sigma . n = 0
needs P = sigma'_zz there, and the paper's free surface has P = 0 (section
6, Fig. 3), as the solver's has (solver/step/projection.py; its viscous term,
solver/effects/viscosity.py, is div(2 mu d) where mu is uniform and sums to zero for
a linear velocity wherever a particle's neighbours surround it
symmetrically). With a traction-free surface the depth-integrated balance
would be tau_w = |dh/dr| (rho g h - sqrt(3) tau0), and the power of the
uniform stretch, e (rho g int h^2 dA - 2 sqrt(3) tau0 V), would vanish at a
mean depth of 2 sqrt(3) tau0 / (rho g kappa), kappa = int h^2 dA / (h_mean
V) (1 for a flat sheet, 9/8 for model 2's profile). So friction alone, model
2, is the late physics of the paper's equations, and the run is set against
it.

**Setup.** Models 1 and 2 take Mix 1's rho (Table 1) and tau0 (200 Pa)
from `validation/mixes.toml`, and c, `slump.stop_speed` and the cone's volume
from `validation/scenes/mix1.toml`; they need no run. Our own runs enter the
figure from the headline records (benchmarks/results/, the spread at their
last time) and the run to stop's spread series.

**3. The run to stop against the slip model.** The paper-resolution Mix 1
run until the flow stops (validation/slumpcase.TO_STOP, the headline
benchmark's), at the full level only: a run of a minute of flow.

**Comparison.** The run is set against model 2 at the same front radius, not
at the same time: the model starts from a point at t = 0, the run from the
full cone, and the model's front speed at a radius,

    dR/dt = BETA R / t(R)  proportional to R^-5,

does not depend on that origin.

The run's front speed is the stop rule's: the least-squares slope of the
mean front radius over the latest 0.5 s (solver.measure.slump.window_speed,
STOP_WINDOW). While the run has not stopped, the page forecasts where it
will: a front that keeps a constant fraction f of the model's speed (the
mean ratio of its last 2 s), f c R^-5, slows to `slump.stop_speed` v at R* =
(f c / v)^(1/5), a further (R*^6 - R^6) / (6 V R^5) s after the front's
radius R and speed V now.

The page reports, next to the paper and Table 1, what each model gives, and
the run to stop's front against model 2 (reported, not checked: the model
starts from a point, leaves out the first seconds and has a shape of its
own, so it is no prediction to hold the run to).

**Tolerances.** The page checks the two closed forms numerically, and the
comparison of a run with the model on fronts whose answer is known (the
values are the checks' in the code below):

- the volume of each profile by quadrature: model 1's within 1e-9 of the
  cone's, model 2's at 3 and 17 s within 1e-8; model 1's centre height below
  0.5 of its radius (thin: well below 1);
- the Barenblatt profile against the equation by finite differences (5 s,
  0.1 to 0.8 R): within 1e-5 of the largest dh/dt (second-order differences
  with steps 1e-4 of the scales: truncation ~1e-7 relative);
- the model's own front sampled as a run is sampled (ratio 1), 3 to 100 s:
  the speed ratio within twice the window slope's own error of 1. The
  least-squares slope of R ~ t^BETA over a window 2a wide errs by
  (1 - BETA)(2 - BETA) a^2 / (10 t^2) (the cubic term), 1.1e-3 at 3 s;
- a front at 0.8 of the model's speed, sampled to 30 s (the forecast stop
  time is that front's): the forecast within 1e-4 of it (the slope's error
  at 30 s, 1e-5, moves the forecast by about as much).
"""
import json
import math
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
from scipy import integrate

from solver import scene
from solver.core.particles import FLUID
from solver.measure.slump import STOP_WINDOW, window_speed
from validation import mixes, slumpcase
from cases.framework import Result

ROOT = Path(__file__).resolve().parents[1]
SCENE = ROOT / "validation" / "scenes" / "mix1.toml"
G = 9.81  # m/s^2
PAPER_17S = (17.0, 0.600)  # section 9.1: "just over 600 mm" after 17 s, Mix 1
PAPER_T500 = (2.2, 0.500)  # section 9.1: 500 mm at 2.2 s
# The run to stop against the slip model: its table's times (s); the slump sampling of the checks' fronts that are sampled
# as a run's (slump.sample_every), and the fraction of the model's speed of the second.
COMPARE_TIMES = (3.0, 5.0, 10.0, 17.0, 20.0, 25.0, 30.0, 40.0, 50.0, 60.0, 80.0, 100.0)
SAMPLE_EVERY = 0.02
SLOWER = 0.8
KAPPA_SLIP = 9 / 8  # int h^2 dA / (h_mean V) of model 2's profile h ~ sqrt(1 - r^2 / R^2)
PLUG_BAND = 0.04  # m: the radial bands in which the run's last frame is read for the plug's velocity profile
RECENT_S = 2.0  # s: the forecast keeps the mean ratio of the run's windows over its last 2 s (they scatter by +-0.05)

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

    def speed_at(self, radius):
        """Front speed (m/s) when the front is at ``radius`` (m; scalar or array): BETA R / t(R), proportional to R^-5."""
        return BETA * radius * self.d / (radius / math.sqrt(self.C / K)) ** (1 / BETA)

    def radius_at_speed(self, v):
        """The front radius (m) at which the front has slowed to v (m/s)."""
        return (BETA * self.d * math.sqrt(self.C / K) ** (1 / BETA) / v) ** (1 / (1 / BETA - 1))

    def time_at_speed(self, v):
        """The time (s) at which the front has slowed to v (m/s)."""
        # dR/dt = BETA sqrt(C/K) d^BETA t^(BETA - 1)
        return (v / (BETA * math.sqrt(self.C / K) * self.d**BETA)) ** (1 / (BETA - 1))


def front_against_slip(summary, slip):
    """The run's front against ``slip`` (a SlipSpread) at the same radius, at every slump sample of ``summary`` (a
    run's summary.json) whose stop window fits: arrays of the window's mean time (s), the mean front radius then (m),
    the run's front speed (m/s, the stop rule's slope over the window) and the model's at that radius (m/s)."""
    t, r = summary["spread"]["t"], summary["spread"]["front_radius_m"]
    fits = (window_speed(t, r, k, summary["stop_window_s"], summary["lift_start_s"]) for k in range(len(t)))
    w = np.array([f for f in fits if f is not None], dtype=float).reshape(-1, 2)
    radius = np.interp(w[:, 1], t, r)
    return w[:, 1], radius, w[:, 0], slip.speed_at(radius)


def stop_forecast(t, radius, speed, slip, stop):
    """(radius m, time s) at which a front at ``radius`` (m) and time ``t`` (s), moving at ``speed`` (m/s), slows to
    ``stop`` (m/s) if it keeps its fraction f of ``slip``'s speed, f c R^-5: R* = (f c / stop)^(1/5), reached after
    (R*^6 - R^6) / (6 speed R^5)."""
    f = speed / slip.speed_at(radius)
    r_stop = slip.radius_at_speed(stop / f)
    return r_stop, t + (r_stop**6 - radius**6) / (6 * speed * radius**5)


def _model_front(slip, end, slower=1.0):
    """A summary whose front is ``slip``'s at ``slower`` times its speed (R(t) = front(slower t)), sampled as a run's
    slump is to ``end`` (s), with the stop rule's window."""
    t = np.arange(1, round(end / SAMPLE_EVERY) + 1) * SAMPLE_EVERY
    return {"spread": {"t": t.tolist(), "front_radius_m": [slip.front(slower * x) for x in t]},
            "stop_window_s": STOP_WINDOW, "lift_start_s": 0.0}


def plug_profile(summary, volume):
    """The run's last frame as a stretched plug: (the range of the mean u_r / r over radial bands PLUG_BAND wide from
    one band out to the front, 1/s; the largest departure of a particle layer's mean u_r from its band's, as a
    fraction of it). Layers are the particles of one height in spacings r0 = (V / N)^(1/3), six at least."""
    _, x, data = slumpcase.frame_near(summary, summary["time_s"])
    fluid = data["kind"] == FLUID
    x, v = x[fluid], data["velocity"][fluid]
    r0 = (volume / len(x)) ** (1 / 3)
    r = np.hypot(x[:, 0], x[:, 1])
    ur = (x[:, 0] * v[:, 0] + x[:, 1] * v[:, 1]) / np.maximum(r, r0)
    layer = np.round(x[:, 2] / r0 - 0.5).astype(int)
    rates, departure = [], 0.0
    for lo in np.arange(PLUG_BAND, r.max(), PLUG_BAND):
        band = (r >= lo) & (r < lo + PLUG_BAND)
        if band.sum() < 6:
            continue
        mean = ur[band].mean()
        rates.append(float(np.mean(ur[band] / r[band])))
        for k in np.unique(layer[band]):
            one = band & (layer == k)
            if one.sum() >= 6:
                departure = max(departure, abs(ur[one].mean() / mean - 1))
    return (min(rates), max(rates)), float(departure)


def RUNS(level):
    """The run to stop (slumpcase.TO_STOP) at the full level; none at the quick level, whose 1,000 particles on a
    0.5 m plate would leave it before a minute of creeping flow."""
    return [slumpcase.TO_STOP] if level == "full" else []


def _against_run(res, label, s, front, slip, stop, volume):
    """The run ``label`` (summary ``s``; ``front`` its front_against_slip) against the slip model at the same
    radius: rows on ``res``, and the page's table and reading (markdown), and the forecast (the ratio f it keeps,
    the radius in m where it stops) of a run not stopped, else None; ``volume`` (m^3) the concrete's."""
    t, radius, v, vm = front
    ratio = v / vm
    depth = volume / (math.pi * radius**2)  # m, the mean depth of a sheet of that radius
    material = s["scene"]["material"]
    h_star = math.sqrt(3) * material["yield_stress"] / (material["density"] * G)
    plug = ""
    if s.get("folder"):  # the frames are there (a record stands in for the run's summary only)
        (slow, fast), departure = plug_profile(s, volume)
        res.check(f"{label}: last frame: largest departure of a layer's mean radial velocity from its band's (fraction)", departure)
        res.check(f"{label}: last frame: mean u_r / r over {1000 * PLUG_BAND:.0f} mm bands, smallest (1/s)", slow)
        res.check(f"{label}: last frame: mean u_r / r over {1000 * PLUG_BAND:.0f} mm bands, largest (1/s)", fast)
        plug = (f"On its last frame the sheet is such a plug: each particle layer's mean radial velocity is within "
                f"{100 * departure:.0f} % of its band's, and u_r / r is {slow:.1e} to {fast:.1e} 1/s from the centre to the "
                "front, where the Papanastasiou viscosity departs from Bingham's only below 1 / m = "
                f"{1 / material['papanastasiou_m']:.0e} 1/s: the material is at yield, not creeping through the "
                "regularisation. ")
    at = {x: int(np.argmin(np.abs(t - x))) for x in COMPARE_TIMES if x <= t[-1]}
    sp = s["spread"]
    lines = [f"**The run to stop against the slip model** (`{label}`, {s['particles']['fluid']:,} particles, "
             f"{'stopped at %.2f s' % s['stop_time_s'] if s['stopped'] else 'not stopped: stored to %.2f s' % s['time_s']}; "
             "t is the mean time of the stop rule's window, the spread read there):", "",
             "| t (s) | spread, EN (mm) | mean front diameter (mm) | mean depth V / (pi R^2) (mm) | front speed (mm/s) | "
             "slip model at that radius (mm/s) | ratio | slip model's spread at t (mm) |", "|---|---|---|---|---|---|---|---|"]
    for k in sorted(set(at.values()) | {len(t) - 1}):
        lines.append(f"| {t[k]:.2f} | {1000 * np.interp(t[k], sp['t'], sp['diameter_m']):.0f} | {2000 * radius[k]:.0f} | "
                     f"{1000 * depth[k]:.1f} | {1000 * v[k]:.2f} | {1000 * vm[k]:.2f} | {ratio[k]:.2f} | {2000 * slip.front(t[k]):.0f} |")
    res.check(f"{label}: simulated to (s)", s["time_s"])
    for x in (5.0, PAPER_17S[0]):
        if x in at:
            res.check(f"{label}: front speed / slip model's at the same radius, t = {t[at[x]]:.2f} s", ratio[at[x]])
    res.check(f"{label}: front speed / slip model's at the same radius, last window (t = {t[-1]:.2f} s)", ratio[-1])
    res.check(f"{label}: mean depth V / (pi R^2) in the last window (m)", depth[-1])
    late = t >= PAPER_17S[0]
    if late.any():
        res.check(f"{label}: largest front speed / slip model's at the same radius from {PAPER_17S[0]:g} s", float(ratio[late].max()))
    ratios = [f"{ratio[at[x]]:.2f} at {x:g} s" for x in (5.0, PAPER_17S[0]) if x in at] + [f"{ratio[-1]:.2f} at {t[-1]:.1f} s"]
    text = (f"**Reading.** With no constant of its own (rho, c and the cone's volume), the slip model gives the run's front "
            f"speed at the same radius to a ratio of {', '.join(ratios[:-1])}{' and ' if len(ratios) > 1 else ''}{ratios[-1]} "
            f"({1000 * v[-1]:.2f} against {1000 * vm[-1]:.2f} mm/s at a mean front radius of {1000 * radius[-1]:.0f} mm). "
            "The paper's friction, with no static threshold, is what keeps the late flow going, and the yield stress "
            "does not hold the sliding plug back (above): had the free surface been traction-free, gravity's power would "
            f"no longer have paid for the yield stress's work in the uniform stretch below a mean depth of {1000 * 2 * h_star / KAPPA_SLIP:.1f} to {1000 * 2 * h_star:.1f} mm "
            f"(kappa = {KAPPA_SLIP:g} to 1), a mean front diameter of {2000 * math.sqrt(volume / (math.pi * 2 * h_star)):.0f} to "
            f"{2000 * math.sqrt(volume * KAPPA_SLIP / (math.pi * 2 * h_star)):.0f} mm, and the run's mean depth was "
            + (f"{1000 * depth[at[5.0]]:.1f} mm at 5 s, when it moved at the model's speed, and is " if 5.0 in at else "")
            + f"{1000 * depth[-1]:.1f} mm now. " + plug + "Where the run is slower than the model, the candidates are "
            "the sheet's shape (model 2's profile is not the run's) and the viscous sum at the free surface, which is "
            "one-sided there and does not vanish for a linear velocity: with mu = tau0 / gamma_dot it acts as a surface "
            f"stress of order tau0 on a sheet {depth[-1] / (volume / s['particles']['fluid']) ** (1 / 3):.1f} spacings deep "
            "on average; which of them it is is not separated here.")
    if s["stopped"]:
        text += (f" The run stopped (front below {1000 * stop:g} mm/s) at {s['stop_time_s']:.1f} s with a spread of "
                 f"{1000 * s['final_spread_m']:.0f} mm, against Table 1's {mixes.load()['mix1'].spread_mm:g} mm.")
        res.check(f"{label}: stop time (s)", s["stop_time_s"])
        res.check(f"{label}: final spread, EN (m)", s["final_spread_m"])
        forecast = None
    else:
        recent = ratio[t >= t[-1] - RECENT_S]
        r_star, t_star = stop_forecast(t[-1], radius[-1], recent.mean() * vm[-1], slip, stop)
        text += (f" Over its last {RECENT_S:g} s the ratio of each window lies between {recent.min():.2f} and "
                 f"{recent.max():.2f}, {recent.mean():.2f} on average. Were it to keep that mean, its front would slow to {1000 * stop:g} mm/s at a mean front radius of "
                 f"{1000 * r_star:.0f} mm (a mean front diameter of {2000 * r_star:.0f} mm) near {t_star:.0f} s; the "
                 f"model's own front does so at {1000 * slip.radius_at_speed(stop):.0f} mm. A ratio still falling brings "
                 "the stop sooner and nearer.")
        res.check(f"{label}: forecast at the mean ratio of its last {RECENT_S:g} s: mean front radius at the stop (m)", r_star)
        res.check(f"{label}: forecast at the mean ratio of its last {RECENT_S:g} s: stop time (s)", t_star)
        forecast = (float(recent.mean()), r_star)
    return "\n".join(lines + ["", text]), forecast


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
    cap = slumpcase.TO_STOP.resolved()["run"]["end_time"]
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

    # The comparison with a run, verified on fronts whose answer is known. The least-squares slope of R ~ t^BETA over a
    # window 2a wide errs by (1 - BETA)(2 - BETA) a^2 / (10 t^2) (the cubic term; exact for a quadratic): 1.1e-3 at 3 s.
    t_m, _, v_m, v_model = front_against_slip(_model_front(slip, COMPARE_TIMES[-1]), slip)
    first = t_m >= COMPARE_TIMES[0]
    slope_error = (1 - BETA) * (2 - BETA) * (STOP_WINDOW / 2) ** 2 / (10 * COMPARE_TIMES[0] ** 2)
    res.check(f"run against the slip model, on the model's own front sampled as a run's, {COMPARE_TIMES[0]:g}-{COMPARE_TIMES[-1]:g} s: "
              "largest abs(speed ratio at the same radius - 1)", float(np.abs(v_m[first] / v_model[first] - 1).max()), 2 * slope_error)
    end = 30.0
    t_s, r_s, v_s, _ = front_against_slip(_model_front(slip, end, SLOWER), slip)
    forecast = stop_forecast(t_s[-1], r_s[-1], v_s[-1], slip, stop)[1]
    exact = slip.time_at_speed(stop / SLOWER) / SLOWER
    # the slope's error at 30 s, 1e-5, moves the forecast by about as much
    res.check(f"stop forecast, on a front at {SLOWER:g} of the model's speed sampled to {end:g} s: abs(forecast stop time / "
              f"its stop time, {exact:.1f} s, - 1)", abs(forecast / exact - 1), 1e-4)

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
              f"{t_stop:.0f} s, at {2000 * slip.front(t_stop):.0f} mm ({'within' if t_stop <= cap else 'beyond'} the "
              f"{cap:g} s cap of the headline run to stop). The yield stress inside the sliding plug, which the model leaves out, does not stop it in the paper's equations "
              f"either (the run to stop, part 3 of this page): a run until the flow stops on the paper's plate is a minute of flow or more, and what ends it is the friction "
              f"coefficient, not the yield stress. On a no-slip plate (`walls.base = \"no-slip\"`) the yield stress would "
              f"hold it near {2000 * r1:.0f} mm."]
    res.markdown("\n".join(lines))
    runs = slumpcase.stored_results(res, RUNS(level), level, frames=False)
    fronts = {label: front_against_slip(summary, slip) for label, summary in runs.items()}
    forecasts = {}
    for label, summary in runs.items():
        text, forecasts[label] = _against_run(res, label, summary, fronts[label], slip, stop, volume)
        res.markdown(text)

    fig, (ax, ax_v) = plt.subplots(1, 2, figsize=(11, 4.0))
    tt = np.geomspace(0.5, cap * 1.2, 200)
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

    rr = np.linspace(0.25, 0.45, 100)
    ax_v.plot(1000 * rr, 1000 * slip.speed_at(rr), label="slip model")
    ax_v.axhline(1000 * stop, color="k", ls=":", lw=1, label="slump.stop_speed")
    for label, summary in runs.items():
        sp = summary["spread"]
        ax.plot(sp["t"], 1000 * np.asarray(sp["diameter_m"]), color="C1", lw=1.2, label=f"{label} (EN spread)")
        t_r, r_r, v_r, _ = fronts[label]
        ax_v.plot(1000 * r_r, 1000 * v_r, color="C1", lw=0.8, label=f"{label}, window slope")
        if forecasts[label] is not None:
            f, r_star = forecasts[label]
            ahead = np.linspace(r_r[-1], r_star, 20)
            ax_v.plot(1000 * ahead, 1000 * f * slip.speed_at(ahead), color="C1", ls="--", lw=1,
                      label=f"forecast at its last {RECENT_S:g} s's mean ratio")
    ax_v.set_yscale("log")
    ax_v.set_xlabel("mean front radius (mm)")
    ax_v.set_ylabel("front speed (mm/s)")
    ax_v.set_title("Front speed at the same radius")
    for a in (ax, ax_v):
        a.legend(fontsize=7)
    fig.tight_layout()
    res.figure("final_spread.png", fig)
    return res
