"""The hand-over of a slump's late flow from the 3D particle run to the depth-averaged sheet.

A slump scene that declares ``run.handover_time`` (s) or ``run.handover_depth`` (particle spacings) ends its 3D
run there and spreads the concrete on as a thin film, h(r, t) (:mod:`solver.sheet.lubrication`), to its stop or
to ``run.end_time``. The run's step knows nothing of it: :class:`HandOver` is a recorder
(:mod:`solver.measure.recorder`) that the slump template declares beside the slump recorder whose spread series
it continues.

At the hand-over:

1. the fluid particles, each with its volume V_a (m^3), are averaged onto cells of width ``run.handover_cell``
   on 0 < r < the plate's half-width, about the cone's axis: the volume within each radius, smoothed over one
   particle spacing, differenced over each cell's annulus (:func:`thickness`); the volume is carried over to
   round-off. The film model is first order in time, so no velocity is carried: the film's
   flux follows from h alone.
2. the film takes the scene's density, plastic viscosity and yield stress (Bingham, exact: no regularisation;
   a Newtonian scene has tau0 = 0; a Herschel-Bulkley scene's consistency and flow index), and the plate's condition, ``walls.base``: no-slip, or the paper's friction
   with ``walls.friction_coefficient``. A free-slip plate carries no shear and the film model has none to
   offer: its plug would need an extensional model (issue 50), and the scene is refused.
3. the film's front is its end (:func:`solver.sheet.lubrication.front`); the 3D run's is the mean front radius
   of the outermost particles' centres (solver.measure.slump). The smoothed film ends about half a spacing
   beyond them, and its edge, a ramp a spacing wide, relaxes to the film's own within its first sample (0.1 s).
   So the sheet's series are continued from the 3D run's: its front radius and diameter less their excess at
   the first sample over the 3D run's carried on at its last speed (``front_offset_m``, ``diameter_offset_m``
   in the summary), so that the stop rule reads one continuous series and the final spread is measured as the
   3D run measures it; a run to the stop ends the series once its stop has held a further window, as the 3D
   run ends.
4. the stop rule of the slump recorder (the mean front radius's speed over its window below
   ``slump.stop_speed``, solver.measure.slump.detect_stop) reads the 3D series followed by the sheet's, sampled
   every ``run.handover_sample_every``; a run to the stop (``run.until_stopped``) ends the sheet once that
   stop has held for a further window, otherwise at ``run.end_time``. On the paper's friction plate a sliding
   plug has no static hold (its spread grows as Barenblatt's t^(1/6)): the stop it reports is the threshold's.

What the film neglects (inertia, the vertical structure beyond the lubrication limit) is recorded at the hand-over:
the aspect ratio (mean depth over front radius) and the sheet's Reynolds number rho U h / eta (the front's speed,
the mean depth, the plastic viscosity: the largest Reynolds number the concrete can have there).
"""
import math
import time

import numpy as np

from solver.core.errors import SceneError
from solver.core.particles import FLUID
from solver.measure.recorder import Recorder
from solver.measure.slump import detect_stop, t500
from solver.sheet import lubrication as sheet

CHUNK = 10.0  # s of sheet integrated between two looks at the stop rule


def thickness(x, vol, grid, spacing, centre=(0.0, 0.0)):
    """h per cell (m) of ``grid`` from particles at x (N, 3) m of volumes vol (m^3): the volume within each radius
    about ``centre`` (m), smoothed over one ``spacing`` (m) (over the radius itself nearer the axis), differenced
    over the cells' annuli."""
    r = np.hypot(x[:, 0] - centre[0], x[:, 1] - centre[1])
    order = np.argsort(r)
    rs, cum = r[order], np.cumsum(vol[order])
    edges = np.arange(grid.cells + 1) * grid.dr
    # the smoothing narrows to the radius itself near the axis: nothing lies within radius 0, and a width that did
    # not narrow would give the first cells the volume of a spacing around the axis (108 mm in a 1-mm cell of Mix 1)
    width = np.minimum(spacing, edges)
    inside = np.mean([np.interp(edges + s * width, rs, cum, left=0.0) for s in np.linspace(-0.5, 0.5, 11)], axis=0)
    return np.diff(inside) / (math.pi * np.diff(edges**2))


def film_of(scene):
    """The :class:`solver.sheet.lubrication.Film` of a resolved slump ``scene``; SceneError where the film model
    has no counterpart of the scene's physics."""
    where = "run.handover_time" if scene["run"]["handover_time"] is not None else "run.handover_depth"
    if "viscosity" not in scene["effects"]:
        raise SceneError(f'{where}: the depth-averaged sheet needs the material\'s viscosity; the scene declares no "viscosity" effect')
    model = scene["viscosity"]["model"]
    base = scene["walls"]["base"]
    if base == "free-slip":
        raise SceneError(f'{where} with walls.base = "free-slip": a film on a free-slip plate carries no shear and needs an '
                         'extensional model, which the sheet does not have; use walls.base = "no-slip" or "friction"')
    m = scene["material"]
    return sheet.Film(m["density"], m["plastic_viscosity"], 0.0 if model == "newtonian" else m["yield_stress"],
                      friction=scene["walls"]["friction_coefficient"] if base == "friction" else math.inf,
                      flow_index=m["flow_index"] if model == "herschel-bulkley" else 1.0)


class HandOver(Recorder):
    """Ends the 3D run at its criterion and spreads the concrete on as a film (the module's docstring says how).

    ``slump``: the run's :class:`solver.measure.slump.SlumpRecorder`, whose series this continues and whose stop
    rule it applies; ``at_time`` (s) or ``at_depth`` (spacings): the criterion; ``r_max`` (m): the plate's
    half-width, the film's outer wall; ``cell`` (m), ``sample_every`` (s); ``end_time`` (s) and
    ``until_stopped``: the run's; ``not_before`` (s): no hand-over at a depth before this time (the cone's).
    """

    name = "handover"
    detects_stop = True

    def __init__(self, slump, film, r_max, cell, sample_every, end_time, until_stopped, at_time=None, at_depth=None,
                 not_before=0.0):
        if (at_time is None) == (at_depth is None):
            raise ValueError("a hand-over needs exactly one criterion: a time or a depth")
        self.slump, self.film = slump, film
        self.grid = sheet.Grid(r_max, max(int(round(r_max / cell)), 10))
        self.sample_every, self.end_time, self.until_stopped = float(sample_every), float(end_time), bool(until_stopped)
        self.at_time, self.at_depth, self.not_before = at_time, at_depth, float(not_before)
        self.result = None

    @property
    def criterion(self):
        return {"time_s": self.at_time} if self.at_time is not None else {"mean_depth_spacings": self.at_depth}

    @property
    def latest_start(self):
        """A run may go on from a state no later than its hand-over time; at a depth, from none (when the sheet is
        that thin is not known beforehand)."""
        return self.at_time if self.at_time is not None else 0.0

    @property
    def ends_by(self):
        return self.at_time if self.at_time is not None else math.inf

    @property
    def settled(self):
        return self.result is not None

    def next_due(self):
        """The hand-over time itself (the run lands a step on it), or each of the slump recorder's samples (a depth)."""
        if self.result is not None:
            return math.inf
        return self.at_time if self.at_time is not None else self.slump.next_due()

    def measure(self, t, particles, dx):
        if self.result is not None:
            return
        fluid = particles.kind == FLUID
        if self.at_time is not None:
            if t < self.at_time * (1 - 1e-12):
                return
            if not self.slump.t or self.slump.t[-1] < t:  # the 3D series ends at the hand-over, on the slump's grid or not
                self.slump.record(t, particles.x[fluid], dx)
        elif t < self.not_before or not self.slump.t or self.slump.t[-1] != t:
            return  # a depth: read at the slump recorder's samples, once the cone has gone
        else:
            depth = float(particles.vol[fluid].sum()) / (math.pi * (0.5 * self.slump.samples[-1].diameter) ** 2)
            if depth > self.at_depth * dx:
                return
        self.hand_over(t, particles.x[fluid], particles.vol[fluid], dx)

    def hand_over(self, t0, x, vol, dx):
        """Spread the fluid at x (N, 3) m of volumes vol (m^3), spacing dx (m), at time t0 (s) on as the film, to its
        stop or the end time; the slump recorder's last sample is of this state. Returns (and keeps) the summary's
        "handover" entry."""
        wall = time.perf_counter()
        slump, grid, film = self.slump, self.grid, self.film
        depth = float(vol.sum()) / (math.pi * (0.5 * slump.samples[-1].diameter) ** 2)
        h = thickness(x, vol, grid, dx, slump.centre)
        h_start = h
        last, speed = slump.samples[-1], slump.front_speed()
        ts, fronts, profiles, stop, left, evaluations = [t0], [sheet.front(h, grid, film.front_power)], [h], (None, None), None, 0
        off_r = off_d = None
        t = t0
        while t < self.end_time * (1 - 1e-12):
            n = max(int(math.ceil((min(t + CHUNK, self.end_time) - t) / self.sample_every - 1e-9)), 1)
            times = np.minimum(t + self.sample_every * np.arange(n + 1), self.end_time)
            sol = sheet.spread(h, grid, film, times)
            evaluations += sol.steps
            h, t = sol.h[-1], float(times[-1])
            ts.extend(float(s) for s in times[1:])
            fronts.extend(sol.fronts()[1:].tolist())
            profiles.extend(sol.h[1:])
            if off_r is None:
                # the film's first sample stands in for its start: the averaged edge, a ramp a spacing wide, relaxes
                # to the film's own edge within it (10 mm in 0.1 s at 9 s); the 3D front carried on at its last speed
                moved = (speed or 0.0) * (ts[1] - t0)
                off_r, off_d = fronts[1] - last.front_radius - moved, 2.0 * (fronts[1] - moved) - last.diameter
            stop = detect_stop(slump.t + ts[1:], slump.front + [f - off_r for f in fronts[1:]], slump.threshold,
                               slump.window, slump.lift_start)
            if fronts[-1] >= grid.r_max - 2 * grid.dr:
                left = float(ts[-1])
                break
            if self.until_stopped and stop[0] is not None and ts[-1] - stop[1] >= slump.window:
                # as the 3D run would: it ends once its stop has held a further window
                keep = int(np.searchsorted(ts, stop[1] + slump.window - 1e-9)) + 1
                ts, fronts, profiles = ts[:keep], fronts[:keep], profiles[:keep]
                h = profiles[-1]
                break
        fronts = np.asarray(fronts)
        radius, diameter = fronts - off_r, 2.0 * fronts - off_d
        radius[0], diameter[0] = last.front_radius, last.diameter  # the hand-over's instant: the 3D run's own sample
        self.result = {
            "time_s": float(t0), "criterion": self.criterion,
            "mean_depth_m": depth, "mean_depth_spacings": depth / dx, "aspect_ratio": depth / last.front_radius,
            "reynolds": None if speed is None else film.density * speed * depth / film.plastic_viscosity,
            "front_speed_m_s": speed,
            "film": {"density": film.density, "plastic_viscosity": film.plastic_viscosity, "yield_stress": film.yield_stress,
                     "flow_index": film.flow_index,
                     "friction_coefficient": film.friction if math.isfinite(film.friction) else None,
                     "base": "friction" if math.isfinite(film.friction) else "no-slip"},
            "cells": grid.cells, "cell_m": grid.dr, "r_max_m": grid.r_max,
            "volume_m3": float(vol.sum()), "volume_error": sheet.volume(h, grid) / float(vol.sum()) - 1.0,
            "volume_error_start": sheet.volume(h_start, grid) / float(vol.sum()) - 1.0,
            "front_offset_m": off_r, "diameter_offset_m": off_d,
            "sheet": {"t": ts, "front_radius_m": radius.tolist(), "diameter_m": diameter.tolist(), "film_front_m": fronts.tolist()},
            "final_profile": {"r_m": grid.centres.tolist(), "h_m": h.tolist()},
            "stop_time_s": stop[0], "stop_detected_at_s": stop[1], "left_plate_s": left,
            "end_s": float(ts[-1]), "evaluations": int(evaluations), "wall_time_s": time.perf_counter() - wall,
        }
        return self.result

    def ended(self):
        if self.result is None:
            return None
        r = self.result
        how = (f"stopped at {r['stop_time_s']:.3g} s" if r["stop_time_s"] is not None else f"still moving at {r['end_s']:.3g} s")
        if r["left_plate_s"] is not None:
            how = f"reached the plate's edge at {r['left_plate_s']:.3g} s"
        return (f"handed over at t = {r['time_s']:.6g} s (mean depth {1e3 * r['mean_depth_m']:.1f} mm, "
                f"{r['mean_depth_spacings']:.2f} spacings) to the depth-averaged sheet, which {how}, "
                f"{1e3 * r['sheet']['diameter_m'][-1]:.1f} mm across ({r['wall_time_s']:.1f} s of wall)")

    def progress(self, until_stopped):
        if self.at_time is not None:
            return f"  hand-over at {self.at_time:g} s"
        if self.slump.samples:
            return f"  hand-over below {self.at_depth:g} spacings"
        return ""

    @property
    def inputs(self):
        """What the sheet's result depends on besides the 3D state: a checkpoint's result is kept only under the same."""
        f = self.film
        return {"criterion": self.criterion, "end_time_s": self.end_time, "until_stopped": self.until_stopped,
                "cells": self.grid.cells, "r_max_m": self.grid.r_max, "sample_every_s": self.sample_every,
                "film": [f.density, f.plastic_viscosity, f.yield_stress, f.friction if math.isfinite(f.friction) else None,
                         f.flow_index],
                "stop": [self.slump.threshold, self.slump.window]}

    def state(self):
        return {"inputs": self.inputs, "result": self.result}

    def resume(self, state, particles, dx):
        """Continue from the checkpoint's state where it was made with the same inputs; else start afresh (a run
        extended with a hand-over or with another end time, cases/sweep.py), handing over at once where the
        checkpoint lies at the hand-over time. A time criterion before the checkpoint cannot be kept."""
        if state is not None and state.get("inputs") == self.inputs:
            self.result = state["result"]
            return
        t = self.slump.t[-1] if self.slump.t else 0.0
        if self.at_time is not None and t > self.at_time * (1 + 1e-12):
            raise SceneError(f"run.handover_time = {self.at_time:g}: before the checkpoint's time, t = {t:.6g} s; a run "
                             "hands over at or after the state it goes on from")
        if self.at_time is not None and t >= self.at_time * (1 - 1e-12):
            self.measure(t, particles, dx)  # the checkpoint is the hand-over's state: the run steps no further

    def summary(self):
        """The "handover" entry; after the hand-over, the run's final spread, stop and (where the 3D run had not
        reached it) t500 are the sheet's, measured as the slump recorder measures them."""
        if self.result is None:
            return {"handover": {"criterion": self.criterion, "time_s": None}}
        r = self.result
        # the film is axisymmetric: no two diameters, no roughness of its front
        out = {"handover": r, "final_spread_m": r["sheet"]["diameter_m"][-1], "final_spread_from": "sheet",
               "final_front_radius_m": r["sheet"]["front_radius_m"][-1], "final_d1_m": None, "final_d2_m": None,
               "final_front_roughness_m": None, "stopped": r["stop_time_s"] is not None, "stop_time_s": r["stop_time_s"],
               "stop_detected_at_s": r["stop_detected_at_s"],
               "height_profile": r["final_profile"]}
        s = self.slump
        if t500(s.t, [x.front_max for x in s.samples], s.lift_start) is None:
            # the front's largest radius is not carried by the axisymmetric film: its mean radius stands in
            out["t500_s"] = t500(s.t + r["sheet"]["t"][1:], [x.front_max for x in s.samples] + r["sheet"]["front_radius_m"][1:],
                                 s.lift_start)
        return out
