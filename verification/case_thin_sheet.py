"""# The depth-averaged sheet: Huppert's current, Roussel & Coussot's pancake, Barenblatt's sliding plug, power laws

**What it checks.** The depth-averaged model of a thin sheet on a no-slip plate
(`solver/sheet/lubrication.py`), the model that a slump's late flow is to be
handed over to (issue 51): that its finite volumes and implicit time
integration solve the lubrication equation of a Bingham or Herschel-Bulkley
film, for a Newtonian and two power-law films, yield-stress films that stop on
a no-slip plate, and a plug that slides on the paper's friction plate.

**Problem.** An axisymmetric film of thickness h(r, t), density rho, plastic
viscosity eta and yield stress tau0 on a plate of friction coefficient c
(infinite: no-slip), its surface free of traction, G = rho g, s = -dh/dr:

    dh/dt + (1/r) d(r q)/dr = 0,   q = sign(s) G |s| Y^2 (3 h - Y) / (6 eta) + G s h^2 / c,   Y = max(h - tau0 / (G |s|), 0),

and for a Herschel-Bulkley film, tau = tau0 + K gamma_dot^n (K in the place of eta),

    q = sign(s) (G |s| / K)^(1/n) n / (n + 1) Y^((n + 1) / n) (h - Y + Y (n + 1) / (2 n + 1)) + G s h^2 / c.

Two flows of Mix 1's material (rho = 2454 kg/m^3, eta = 9.77 Pa s) and volume
(the cone's, V = 5.498e-3 m^3):

- Newtonian (tau0 = 0): started at t = 1 s from the similarity solution,
  run to t = 256 s, when the front has doubled.
- Bingham (tau0 = 200 Pa): started from the critical film of a material of
  twice the yield stress (which therefore yields everywhere), run to 300 s.
- Power law (tau0 = 0, K = 9.77 Pa s^n) at n = 0.8 and 1.5 (SCC is often
  shear-thickening, n > 1): started at t = 1 s from the similarity solution,
  run to 1,000 s.
- Herschel-Bulkley (tau0 = 200 Pa, the same K) at n = 0.8 and 1.5: as the
  Bingham film, run to 1,000 s.
- Sliding plug: the paper's friction plate, c = 1.45e4 Pa s/m
  (`walls.friction_coefficient`), and a yield stress so large (1e9 Pa) that
  nothing shears; started at t = 1 s from the reference, run to 64 s (the
  front doubles).

**Reference.**

- Newtonian: Huppert's (1982) similarity solution of a constant volume,
  r_N = eta_N (G V^3 t / (3 eta))^(1/8), eta_N = (1024 / (81 pi^3))^(1/8) =
  0.8941, h = h_0 (1 - r^2 / r_N^2)^(1/3), h_0 = 4 V / (3 pi r_N^2).
- Bingham: the flow stops where G h |dh/dr| <= tau0; a film that yields
  everywhere ends as the critical "pancake" h = sqrt(2 tau0 (R - r) / G), of
  radius R = (225 G V^2 / (128 pi^2 tau0))^(1/5) (Roussel & Coussot 2005):
  230.3 mm, a spread of 461 mm.
- Power law: the similarity solution of a constant volume moves at the
  depth-averaged speed alpha r / t, alpha = n / (3 n + 5), so q = alpha r h / t,
  which integrates to h^(n+2) = (n + 2) / (n + 1) c^n (R^(n+1) - r^(n+1)),
  c = alpha (2 n + 1) / (n t) (K / G)^(1/n); the volume then gives
  R = (V / (2 pi ((n + 2) / (n + 1) c^n)^(1/(n+2)) B(2 / (n + 1), (n + 3) / (n + 2)) / (n + 1)))^((n + 2) / (3 n + 5)),
  which grows as t^(n / (3 n + 5)) and is Huppert's at n = 1 (to 1e-16).
- Herschel-Bulkley: the stopped film is the same critical pancake (the
  stress at rest does not depend on n).
- Sliding plug: q = G s h^2 / c makes the equation the porous-medium
  equation dh/dt = D lap(h^3), D = G / (3 c), whose point release is
  Barenblatt's: r_N = sqrt(18 C) (D t)^(1/6), C = (V / (12 pi))^(2/3),
  h = (D t)^(-1/3) sqrt(C - r^2 (D t)^(-1/3) / 18): a spread of 649 mm at 17 s
  (validation/case_final_spread.py's sliding plug).

**Setup.** Cells of equal width on 0 < r < 0.8 m (Newtonian, sliding plug) and
0 < r < 0.3 m (Bingham, Herschel-Bulkley); the power laws on 0 < r < 0.8 m; scipy's BDF with the tridiagonal Jacobian's pattern, relative
tolerance 1e-6. Full level: 100, 200, 400 and 800 cells; quick (the pytest
test): 200 and 400.

**Comparison.** The front is where the film's thickness falls to 1e-3 of its
largest, interpolated linearly between cell centres (a cell width, 1.0 mm at
800 cells on 0.8 m, is 0.17 % of the front at 256 s). The profile's error is the rms
of h minus the reference over the cells inside the front, over the
reference's largest thickness. The volume is the sum of 2 pi r h dr. For
the stopped film, the stress ratio G h |dh/dr| / tau0 at each face inside
0.9 R (the face's mean thickness and the slope across it): 1 where the film
is critical, as the reference is everywhere.

**Tolerances.** The issue's bar: the Newtonian front at the late time within
1 % of Huppert's law at the finest grid, and the Bingham film's final front
within 1 % of Roussel & Coussot's radius; the sliding plug's front within
1 % of Barenblatt's. The profiles within 1 % rms at the
finest grid. The volume conserved to 1e-9 (the scheme is conservative; what
is left is the integrator's tolerance). The Newtonian profile error's
observed order between the two finest grids at least 0.5: the similarity
solution's cube-root front, where dh/dr is unbounded, holds the rms below
first order (measured 0.67 from 400 to 800 cells, 1.4 from 200 to 400). The
stopped film's stress ratio within 1e-3 of 1 at every face inside 0.9 R
(measured within 5e-4). A Herschel-Bulkley film of n < 1 shears at
((tau - tau0) / K)^(1/n) near yield, so its excess over yield decays as a
power of t, not exponentially (n = 0.8 at 400 cells: 1.2e-3 at 300 s,
4.6e-4 at 1,000 s, 1.9e-4 at 3,000 s): it is read at 1,000 s.

**What the runs show.** The references are met at 400 cells and beyond: the
Newtonian front 0.04 % past Huppert's at 256 s, the Bingham film stopped
0.03 % short of Roussel & Coussot's radius and critical at every face, the
sliding plug's front 0.07 % past Barenblatt's at 800 cells (0.32 % at 400).
The sliding
plug's profile error falls to 4.0e-4 at 400 cells and rises to 6.6e-4 at
800; why was not traced. The
Bingham profile's error levels off at 1.2e-4 of the largest thickness
(7.6 um) from 400 cells on; it is not the integrator's (the same at a
relative tolerance of 1e-8), and where the stopped film departs from the
closed form was not traced further. The power-law currents (n = 0.8 and
1.5) reach their similarity solution's front within 0.09 % at 800 cells and
its profile within 1.4e-3 of the largest thickness, with no clean order (the
front's edge, where h^(n+2) vanishes linearly, dominates the rms). The
Herschel-Bulkley films stop 0.03 % short of Roussel & Coussot's radius at
both indices, as the Bingham film does: the stopped state does not depend
on n. What was not made to work: n = 0.5 from the critical film of twice the
yield stress stops scipy's BDF at 400 cells (its step size collapses at the
start, where the front's slope is infinite; at 800 cells it runs).
"""
import math
import time

import numpy as np

from cases.framework import Result
from solver.sheet import lubrication as film_model

RHO, ETA, TAU0 = 2454.0, 9.77, 200.0
VOLUME = 5.498e-3  # m^3: the Abrams cone
T0, T1 = 1.0, 256.0  # s: the Newtonian run's start and end (its front doubles)
T_STOP = 300.0  # s: the Bingham run's end
T_STOP_HB = 1000.0  # s: the Herschel-Bulkley runs' end
T_SLIDE = 64.0  # s: the sliding plug's end (its front doubles from 1 s)
T_POWER = 1000.0  # s: the power-law currents' end (their fronts grow 1.4 to 1.7 times from 1 s)
INDICES = (0.8, 1.5)  # the flow indices of the power-law and Herschel-Bulkley films: shear-thinning and -thickening
FRICTION = 1.45e4  # Pa s/m: the paper's plate (the slump template's walls.friction_coefficient, rounded)
LEVEL_CELLS = {"quick": [200, 400], "full": [100, 200, 400, 800]}


def _profile_error(h, reference, inside):
    return float(np.sqrt(((h - reference)[inside] ** 2).mean()) / reference.max())


def _from_similarity(film, profile, front_of, cells, t_end):
    """A film started at T0 from its similarity ``profile`` (r, t, V, film) and run to ``t_end``, against it and
    against ``front_of`` (t, V, film) there."""
    grid = film_model.Grid(0.8, cells)
    h0 = profile(grid.centres, T0, VOLUME, film)
    t = time.perf_counter()
    sol = film_model.spread(h0, grid, film, np.array([T0, t_end]))
    wall = time.perf_counter() - t
    rn = front_of(t_end, VOLUME, film)
    ref = profile(grid.centres, t_end, VOLUME, film)
    return {"front": sol.fronts()[-1], "reference front": rn, "profile": _profile_error(sol.h[-1], ref, grid.centres < rn),
            "volume": abs(film_model.volume(sol.h[-1], grid) / film_model.volume(h0, grid) - 1), "wall": wall, "grid": grid,
            "h": sol.h[-1], "ref": ref}


def newtonian(cells):
    return _from_similarity(film_model.Film(RHO, ETA), film_model.huppert_profile, film_model.huppert_front, cells, T1)


def power_law(cells, n):
    film = film_model.Film(RHO, ETA, flow_index=n)
    return _from_similarity(film, film_model.powerlaw_profile, film_model.powerlaw_front, cells, T_POWER)


def sliding(cells):
    film = film_model.Film(RHO, ETA, 1e9, friction=FRICTION)
    return _from_similarity(film, film_model.sliding_profile, film_model.sliding_front, cells, T_SLIDE)


def bingham(cells, n=1.0):
    film = film_model.Film(RHO, ETA, TAU0, flow_index=n)
    grid = film_model.Grid(0.3, cells)
    h0 = film_model.pancake_profile(grid.centres, VOLUME, film_model.Film(RHO, ETA, 2.0 * TAU0))
    h0 *= VOLUME / film_model.volume(h0, grid)  # the cells' volume the cone's exactly
    t = time.perf_counter()
    # near yield a Herschel-Bulkley film shears at ((tau - tau0) / K)^(1/n): for n < 1 its excess over yield decays as a
    # power of t, not exponentially, and it is run on to T_STOP_HB
    times = np.array([0.0, 1.0, 3.0, 10.0, 30.0, 100.0, T_STOP] + ([] if n == 1.0 else [T_STOP_HB]))
    sol = film_model.spread(h0, grid, film, times)
    wall = time.perf_counter() - t
    big_r = film_model.pancake_radius(VOLUME, film)
    ref = film_model.pancake_profile(grid.centres, VOLUME, film)
    fronts = sol.fronts()
    h = sol.h[-1]
    slope, mean = np.diff(h) / grid.dr, 0.5 * (h[1:] + h[:-1])
    ratio = (film.weight * mean * np.abs(slope) / TAU0)[grid.faces < 0.9 * big_r]
    # the samples that end a move of more than a hundredth of a cell (the interpolated front creeps by microns as the
    # film relaxes to yield)
    moving = [t for t, a, b in zip(times[1:], fronts[:-1], fronts[1:]) if b - a > 0.01 * grid.dr]
    return {"front": fronts[-1], "reference front": big_r, "profile": _profile_error(sol.h[-1], ref, grid.centres < big_r),
            "volume": abs(film_model.volume(sol.h[-1], grid) / VOLUME - 1), "wall": wall, "grid": grid,
            "fronts": dict(zip(times.tolist(), fronts.tolist())), "stopped by": max(moving) if moving else 0.0,
            "stress ratio": float(np.abs(ratio - 1.0).max()),
            "h": sol.h[-1], "ref": ref}


def run(level):
    res = Result("thin_sheet", level)
    cells = LEVEL_CELLS[level]
    flows = {"Newtonian": {n: newtonian(n) for n in cells}, "Bingham": {n: bingham(n) for n in cells},
             "sliding plug": {n: sliding(n) for n in cells}}
    for index in INDICES:
        flows[f"power law, n = {index:g}"] = {n: power_law(n, index) for n in cells}
        flows[f"Herschel-Bulkley, n = {index:g}"] = {n: bingham(n, index) for n in cells}
    lines = ["| flow | cells | dr (mm) | front (mm) | reference (mm) | front error | profile rms error | volume error | wall (s) |",
             "|---|---|---|---|---|---|---|---|---|"]
    for name, by_n in flows.items():
        for n, r in by_n.items():
            lines.append(f"| {name} | {n} | {1e3 * r['grid'].dr:.2f} | {1e3 * r['front']:.1f} | {1e3 * r['reference front']:.1f} | "
                         f"{r['front'] / r['reference front'] - 1:+.2%} | {r['profile']:.2e} | {r['volume']:.1e} | {r['wall']:.1f} |")
    fine = cells[-1]
    b = flows["Bingham"][fine]
    lines += ["", f"The Bingham film's front at {fine} cells (mm) at each time (s): "
              + ", ".join(f"{t:g}: {1e3 * f:.1f}" for t, f in b["fronts"].items())
              + f"; it moves by under a hundredth of a cell after {b['stopped by']:g} s."]
    res.markdown("\n".join(lines))

    for name, by_n in flows.items():
        r = by_n[fine]
        res.check(f"{name}, {fine} cells: abs(front / reference - 1)", abs(r["front"] / r["reference front"] - 1), 0.01)
        res.check(f"{name}, {fine} cells: profile rms error / largest thickness", r["profile"], 0.01)
        res.check(f"{name}: largest volume error over the grids", max(x["volume"] for x in by_n.values()), 1e-9)
        errors = [by_n[n]["profile"] for n in cells]
        order = math.log(errors[-2] / errors[-1]) / math.log(fine / cells[-2])
        res.check(f"{name}: observed order of the profile error, {cells[-2]}-{fine} cells", order,
                  0.5 if name == "Newtonian" else None, op=">=")
    for name in ["Bingham", *(f"Herschel-Bulkley, n = {index:g}" for index in INDICES)]:
        r = flows[name][fine]
        res.check(f"{name}, {fine} cells: largest abs(G h abs(dh/dr) / tau0 - 1) inside 0.9 R, stopped", r["stress ratio"], 1e-3)
        res.check(f"{name}, {fine} cells: the sample time from which the front stays put (s)", r["stopped by"])

    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 3, figsize=(14, 3.6))
    for ax, (name, by_n) in zip(axes, list(flows.items())[:3]):
        r = by_n[fine]
        ax.plot(1e3 * r["grid"].centres, 1e3 * r["ref"], "k-", lw=2, label="reference")
        ax.plot(1e3 * r["grid"].centres, 1e3 * r["h"], "r--", label=f"model, {fine} cells")
        ax.set_xlim(0, 1.1e3 * r["reference front"])
        ax.set_xlabel("r (mm)")
        ax.set_ylabel("h (mm)")
        ax.set_title(f"{name}: " + {"Newtonian": "t = 256 s", "Bingham": "stopped", "sliding plug": "t = 64 s"}[name])
        ax.legend()
    fig.tight_layout()
    res.figure("thin_sheet.png", fig)
    return res
