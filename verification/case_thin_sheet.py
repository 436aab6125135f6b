"""# The depth-averaged sheet: Huppert's current, Roussel & Coussot's pancake, Barenblatt's sliding plug

**What it checks.** The depth-averaged model of a thin sheet on a no-slip plate
(`solver/sheet/lubrication.py`), the model that a slump's late flow is to be
handed over to (issue 51): that its finite volumes and implicit time
integration solve the lubrication equation of a Bingham film, for a Newtonian
film and a yield-stress film that stops on a no-slip plate, and for a plug
that slides on the paper's friction plate.

**Problem.** An axisymmetric film of thickness h(r, t), density rho, plastic
viscosity eta and yield stress tau0 on a plate of friction coefficient c
(infinite: no-slip), its surface free of traction, G = rho g, s = -dh/dr:

    dh/dt + (1/r) d(r q)/dr = 0,   q = sign(s) G |s| Y^2 (3 h - Y) / (6 eta) + G s h^2 / c,   Y = max(h - tau0 / (G |s|), 0).

Two flows of Mix 1's material (rho = 2454 kg/m^3, eta = 9.77 Pa s) and volume
(the cone's, V = 5.498e-3 m^3):

- Newtonian (tau0 = 0): started at t = 1 s from the similarity solution,
  run to t = 256 s, when the front has doubled.
- Bingham (tau0 = 200 Pa): started from the critical film of a material of
  twice the yield stress (which therefore yields everywhere), run to 300 s.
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
- Sliding plug: q = G s h^2 / c makes the equation the porous-medium
  equation dh/dt = D lap(h^3), D = G / (3 c), whose point release is
  Barenblatt's: r_N = sqrt(18 C) (D t)^(1/6), C = (V / (12 pi))^(2/3),
  h = (D t)^(-1/3) sqrt(C - r^2 (D t)^(-1/3) / 18): a spread of 649 mm at 17 s
  (validation/case_final_spread.py's sliding plug).

**Setup.** Cells of equal width on 0 < r < 0.8 m (Newtonian, sliding plug) and
0 < r < 0.3 m (Bingham); scipy's BDF with the tridiagonal Jacobian's pattern, relative
tolerance 1e-6. Full level: 100, 200, 400 and 800 cells; quick (the pytest
test): 200 and 400.

**Comparison.** The front is the outer face of the last cell thicker than
1e-3 of the film's largest thickness (a cell width resolves it: 1.0 mm at 800
cells on 0.8 m, 0.17 % of the front at 256 s). The profile's error is the rms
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
(measured within 5e-4).

**What the runs show.** The references are met at 400 cells and beyond: the
Newtonian front 0.04 % past Huppert's at 256 s, the Bingham film stopped
0.03 % short of Roussel & Coussot's radius and critical at every face, the
sliding plug's front 0.07 % past Barenblatt's at 800 cells (0.32 % at 400).
The fronts move in whole cells, so their errors give no order. The sliding
plug's profile error falls to 4.0e-4 at 400 cells and rises to 6.6e-4 at
800; why was not traced. The
Bingham profile's error levels off at 1.2e-4 of the largest thickness
(7.6 um) from 400 cells on; it is not the integrator's (the same at a
relative tolerance of 1e-8), and where the stopped film departs from the
closed form was not traced further.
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
T_SLIDE = 64.0  # s: the sliding plug's end (its front doubles from 1 s)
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


def sliding(cells):
    film = film_model.Film(RHO, ETA, 1e9, friction=FRICTION)
    return _from_similarity(film, film_model.sliding_profile, film_model.sliding_front, cells, T_SLIDE)


def bingham(cells):
    film = film_model.Film(RHO, ETA, TAU0)
    grid = film_model.Grid(0.3, cells)
    h0 = film_model.pancake_profile(grid.centres, VOLUME, film_model.Film(RHO, ETA, 2.0 * TAU0))
    h0 *= VOLUME / film_model.volume(h0, grid)  # the cells' volume the cone's exactly
    t = time.perf_counter()
    times = np.array([0.0, 1.0, 3.0, 10.0, 30.0, 100.0, T_STOP])
    sol = film_model.spread(h0, grid, film, times)
    wall = time.perf_counter() - t
    big_r = film_model.pancake_radius(VOLUME, film)
    ref = film_model.pancake_profile(grid.centres, VOLUME, film)
    fronts = sol.fronts()
    h = sol.h[-1]
    slope, mean = np.diff(h) / grid.dr, 0.5 * (h[1:] + h[:-1])
    ratio = (film.weight * mean * np.abs(slope) / TAU0)[grid.faces < 0.9 * big_r]
    moving = [t for t, a, b in zip(times[1:], fronts[:-1], fronts[1:]) if b > a]  # the samples that end a move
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
              + f"; it does not move after {b['stopped by']:g} s."]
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
    res.check(f"Bingham, {fine} cells: largest abs(G h abs(dh/dr) / tau0 - 1) inside 0.9 R, stopped", b["stress ratio"], 1e-3)
    res.check(f"Bingham, {fine} cells: the sample time from which the front stays put (s)", b["stopped by"])

    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 3, figsize=(14, 3.6))
    for ax, (name, by_n) in zip(axes, flows.items()):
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
