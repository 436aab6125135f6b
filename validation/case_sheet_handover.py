"""# The late Mix 1 sheet handed over to the depth-averaged model

**What it checks.** Whether the depth-averaged sheet of `solver/sheet/lubrication.py`
(verified on reports/verification/thin_sheet.md) carries the 3D run's late flow
on: the Mix 1 figure run's state at 9.0 s averaged onto a thickness h(r) and
spread by the sheet model, against the same 3D run continued (issue 51, a
first hand-over time; the scene key that declares a hand-over is not built
yet).

**Problem.** The slump of Mix 1 at the paper's resolution (validation/scenes/mix1.toml,
23,581 particles, lift 0.15 m/s, the paper's friction plate c = 1.45e4 Pa s/m,
tau0 = 200 Pa, eta = 9.77 Pa s). By 9 s the concrete is a sheet about 600 mm
across and 23 mm deep on average, a plug sliding on the plate
(reports/validation/final_spread.md).

**Reference.** The 3D run itself: its record
`reports/validation/runs/full/mix1-3039d4df6586.json` (the figure run under
the current model revision, recorded to 15.47 s), from which the hand-over
state was taken (`benchmarks/fixtures/creep-run-23581.npz`: its fluid at
9.007 s, one step after its checkpoint at 9.0 s, `benchmarks/creep.py`).
No closed form stands in: the sliding plug's Barenblatt spread is the sheet
model's own limit.

**Setup.** The fixture's fluid particles (each with its volume) are averaged
onto 700 cells of 1 mm on 0 < r < 0.7 m: the volume within radius r,
smoothed over one particle spacing (6.15 mm), differenced over each cell's
annulus. The sheet model takes the scene's density, plastic viscosity, yield
stress (exact Bingham, no regularisation) and the plate's friction
coefficient, and runs from the hand-over to 40 s. Quick and full levels are
the same (a few seconds).

**Comparison.** The sheet's diameter is twice its front (the outer face of
the last cell thicker than 1e-3 of its largest thickness); the 3D run's is
EN 12350-8's (the mean of two perpendicular diameters). Compared at the
record's samples 10, 12 and 15.47 s: the diameters, and the growth since
the hand-over of each, whose ratio is the sheet's speed against the run's.

**Tolerances.** The volume carried over to 1e-4 (what the smoothing at the
axis and the edge may lose). The issue's bar: the sheet's diameter within
2 % of the 3D run's at the latest time both reach (15.47 s here, not the
issue's 17 s: the record ends there).

**What the runs show.** The sheet meets the issue's bar at 15.47 s with
little to spare: 652 against 639.5 mm, +1.95 %. Half of it is there at the
hand-over, where the two fronts are defined differently (606 against
599.9 mm: the averaged sheet ends half a spacing beyond the outermost
particles' centres). The rest is speed: from 12 s on the sheet's diameter
grows 1.10-1.16 times as fast as the run's (in its first second it adjusts
from the averaged state and grows at 0.57 of the run's). The run's late
sheet is slower than a lubrication film, as its front is slower than the
sliding plug's closed form (0.85 of its speed at 17 s,
reports/validation/final_spread.md): what the 3D model resists the stretch
with, and the film does not, is not yet known (issue 50's question). So the
sheet reproduces the spread within 2 % over 6.5 s but forecasts a faster
late flow than the 3D model: 756 mm at 40 s, still moving at 1.7 mm/s.
"""
import json
import math
from pathlib import Path

import numpy as np

from cases.framework import Result
from solver.sheet import lubrication as sheet

ROOT = Path(__file__).resolve().parents[1]
FIXTURE = ROOT / "benchmarks" / "fixtures" / "creep-run-23581.npz"
RECORD = ROOT / "reports" / "validation" / "runs" / "full" / "mix1-3039d4df6586.json"
CELLS, R_MAX = 700, 0.7  # 1 mm cells
COMPARE = (10.0, 12.0, 15.47)  # s: samples of the record after the hand-over
T_END = 40.0


def averaged(x, vol, grid, spacing):
    """h per cell (m) of particles at x (N, 3) m of volumes vol (m^3): the volume within each radius, smoothed over
    one spacing (m), differenced over the cells' annuli (the axis is the plate's centre)."""
    r = np.hypot(x[:, 0], x[:, 1])
    order = np.argsort(r)
    rs, cum = r[order], np.cumsum(vol[order])
    edges = np.arange(grid.cells + 1) * grid.dr
    shifts = np.linspace(-0.5, 0.5, 11) * spacing
    inside = np.mean([np.interp(np.clip(edges + s, 0.0, None), rs, cum, left=0.0) for s in shifts], axis=0)
    return np.diff(inside) / (math.pi * np.diff(edges**2))


def _sample(record, t):
    times = np.asarray(record["spread"]["t"])
    k = int(np.argmin(np.abs(times - t)))
    return float(times[k]), float(record["spread"]["diameter_m"][k])


def run(level):
    res = Result("sheet_handover", level)
    data, record = np.load(FIXTURE), json.loads(RECORD.read_text())
    sc = record["scene"]
    film = sheet.Film(sc["material"]["density"], sc["material"]["plastic_viscosity"], sc["material"]["yield_stress"],
                      friction=sc["walls"]["friction_coefficient"])
    grid = sheet.Grid(R_MAX, CELLS)
    vol = np.asarray(data["vol"], float)
    h0 = averaged(np.asarray(data["x"], float), vol, grid, record["spacing_m"])
    t0 = float(data["t"])
    _, d0 = _sample(record, t0)
    times = np.array([t0, *COMPARE, 17.0, 20.0, 30.0, T_END])
    sol = sheet.spread(h0, grid, film, times)
    diameters = 2.0 * sol.fronts()
    res.check("volume carried over: abs(sheet / particles - 1)", abs(sheet.volume(h0, grid) / vol.sum() - 1), 1e-4)
    lines = [f"Handed over at t = {t0:.3f} s: the sheet {1e3 * diameters[0]:.0f} mm across (the run's EN diameter "
             f"{1e3 * d0:.1f} mm), {1e3 * h0.max():.1f} mm at its thickest, "
             f"{1e3 * sheet.volume(h0, grid) / (math.pi * (diameters[0] / 2) ** 2):.1f} mm deep on average.", "",
             "| t (s) | sheet D (mm) | 3D run D (mm) | sheet / run - 1 | growth since the hand-over, sheet / run |",
             "|---|---|---|---|---|"]
    for t, d in zip(times, diameters):
        if t == t0 or t not in COMPARE:
            continue
        t3, d3 = _sample(record, t)
        growth = (d - diameters[0]) / (d3 - d0)
        lines.append(f"| {t:g} | {1e3 * d:.0f} | {1e3 * d3:.1f} | {d / d3 - 1:+.2%} | {growth:.2f} |")
    last_t, last_d = _sample(record, COMPARE[-1])
    d_last = diameters[list(times).index(COMPARE[-1])]
    res.check(f"sheet diameter / 3D run's - 1 at {last_t:.2f} s", abs(d_last / last_d - 1), 0.02)
    res.check(f"growth of the diameter since the hand-over, {t0:.1f}-{last_t:.2f} s: sheet / 3D run",
              (d_last - diameters[0]) / (last_d - d0))
    lines += ["", "The sheet on alone: " + ", ".join(f"{1e3 * d:.0f} mm at {t:g} s" for t, d in zip(times, diameters) if t > COMPARE[-1])
              + f"; its front's speed from 30 to 40 s {1e3 * (diameters[-1] - diameters[-2]) / 2 / (times[-1] - times[-2]):.2f} mm/s "
              "(on the friction plate the plug has no static hold: it slows as Barenblatt's t^(1/6), never stops)."]
    res.markdown("\n".join(lines))
    for t, d in zip(times, diameters):
        if t > COMPARE[-1]:
            res.check(f"sheet diameter at {t:g} s (m)", d)
    return res
