"""Running a scene to its end: frames, checkpoints, summary, progress, resume.

Files in the output folder (all written atomically, see :mod:`solver.run.io`):
  particles.vtkhdf   every frame: the fluid and the particles of moving walls (a lifted cone), in pid order;
  walls.vtkhdf       the particles of the walls that do not move (a plate, a tank), once: open both in ParaView;
  checkpoint.npz     the state at the last frame, from which ``--resume`` goes on;
  summary.json       the resolved scene, counts, step statistics, per frame the diagnostics and the cost to it,
                     and where each part of the run was computed (``segments``: what its wall time measures);
  report.md/.png     a readable page of the same, when the run ends or stops.

A new run refuses a folder that holds a run (any of ``RUN_FILES``) unless told to
overwrite it; a new or resumed run deletes the temporary files that a killed
writer left beside its files. How a run ends is its summary's ``status`` and
``exit_status`` (``EXIT_STATUS``): a corrupt or foreign checkpoint raises
``io.CheckpointError`` before anything is written; SIGINT and SIGTERM under
:class:`StopSignals` end the run after its current step ("interrupted"); a
failed write ends it with ``io.OutputError`` ("output-failed").

What a run measures besides its frames is what its scene's template declares: recorders
(solver.measure.recorder.Recorder, from solver.scene.recorders). The run samples each when it
is due (its steps shortened to land there), calls it after every step, adds its summary
entries, keeps its state in the checkpoint, ends, finished, where one says the run is over
(the slump test's concrete beyond the plate's edge: the summary's ``diagnosis`` says when and
where) and, with ``run.until_stopped``, where one that detects the stop says the flow has settled.

Progress: a line every ``output.progress_every`` s of wall time with the
simulated time, step, dt, solver iterations, what each effect reports, what each recorder
adds (a slump run: its spread and the front speed that the stop rule reads, so a run to the
stop, whose ETA is then a bound, shows how far it is from it) and an ETA to ``run.end_time``.

Time steps are shortened so that every frame falls exactly on a multiple of
``output.every``; a resumed run starts from the checkpoint's state, with the
same step sequence, and so ends where an uninterrupted run ends. A resume may
change the ``run`` and ``output`` keys (and nothing else): that extends a run,
finished or not, to a later ``run.end_time`` or on until the flow stops, its
frames from then on at multiples of the new ``output.every``; ``scc-sph run
--resume`` passes the checkpoint's own ``run`` and ``output`` keys but for those
given with ``--set`` (:func:`resumed_scene`), and an end time before the
checkpoint's time is refused. A key that the
checkpoint's scene lacks (added to the solver since) must hold its default. A
checkpoint of another model revision (``MODEL_REVISION``: the physics changed
without a key to show it) is refused. (Every particle
sum runs sequentially inside one particle's loop and the sort is stable, so the
two runs agree to round-off; in practice bit for bit.)
"""
import contextlib
import datetime
import math
import os
import platform
import signal
import sys
import threading
import time
from pathlib import Path

import numba
import numpy as np

from solver.core.errors import BlowUp, SceneError, SolverDiverged
from solver.core.particles import FLUID, Particles
from solver.run import io, report
from solver.scene import all_keys, recorders, unused_keys
from solver.step.simulation import Simulation

SERIES = "particles.vtkhdf"
WALLS = "walls.vtkhdf"
CHECKPOINT = "checkpoint.npz"
EXTENDABLE = ("run", "output")  # scene sections that a resume may change: when to stop and what to write
# The discrete model's revision: changed with every change of what the solver computes that no scene key
# expresses (a wall condition, a discretisation), so that a checkpoint of the old model is not resumed by the new
# one and a sweep does not reuse a run of it (cases/sweep.py puts it in the run's key). Checkpoints before
# the stamp carry none. The text is an identifier: it names modules as they were named when it was set (solver.friction
# is solver.effects.friction now), and is not edited unless the model changes, or every stored run and record is lost.
MODEL_REVISION = "2026-12-25: friction walls drag along the wall only and hold the normal velocity by a ghost (solver.friction)"
SUMMARY = "summary.json"
REPORT_FILES = ("report.md", "report.png")
RUN_FILES = (SERIES, WALLS, CHECKPOINT, SUMMARY, *REPORT_FILES)  # what a run writes: a folder holding any of them holds a run
# The exit status of each way a run ends (the CLI's, and summary.json's ``exit_status``): solver/run/cli.py documents them.
EXIT_STATUS = {"finished": 0, "output-failed": 2, "blew-up": 3, "interrupted": 130}


class RunFailed(RuntimeError):
    """The simulation blew up or a solver failed; the message is the diagnosis."""


def _still(sim):
    """Mask of the particles of walls that do not move (wall.velocity zero): the same in every frame."""
    st = sim.state
    return (st.kind != FLUID) & ~np.isin(st.wall, sim.moving_walls)


def _frame(sim, still=False):
    """Points (m) and point arrays, in pid order, of the particles a frame holds: the fluid and the moving walls'
    (``still`` False), or the still walls' (``still`` True). The still walls are written once (``WALLS``): in every
    frame they were four fifths of a slump run's frames (the plate's dummies), 1.9 GB over 17 s of Mix 1."""
    st = sim.state
    mine = np.nonzero(_still(sim) == still)[0]
    order = mine[np.argsort(st.pid[mine], kind="stable")]
    data = {
        "velocity": st.v[order],
        "pressure": st.p[order],
        "kind": st.kind[order],
        "tag": st.tag[order],
        "pid": st.pid[order],
    }
    return st.x[order], data


def _segment(step, time_s, wall_time_s):
    """Where the part of a run that starts now is computed, for reading its wall time: a run resumed on another
    machine, on other threads or beside other work is a different measure of cost. ``step``, ``time_s`` (s) and
    ``wall_time_s`` (s) are the run's at the start; the load is the 1-minute load average then (another run on the
    same CPUs shows there)."""
    return {"from_step": step, "from_time_s": time_s, "from_wall_time_s": wall_time_s,
            "started_utc": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M:%S"),
            "host": platform.node(), "cpu": _cpu_name(), "cpus": os.cpu_count(), "threads": numba.get_num_threads(),
            "load_1min": os.getloadavg()[0] if hasattr(os, "getloadavg") else None}


def _cpu_name():
    """The CPU's model name (Linux: /proc/cpuinfo), else what platform knows."""
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def _require_checkpoint(folder):
    if not (Path(folder) / CHECKPOINT).exists():
        started = held_run(folder)  # a run killed before its first checkpoint: nothing to resume, something to replace
        raise SceneError(f"--resume {str(folder)!r}: no {CHECKPOINT} there to resume from"
                         + (f" (it holds {', '.join(started)} of a run stopped before its first checkpoint: start it "
                            f"afresh with --out {str(folder)!r} --overwrite)" if started else ""))


def held_run(folder):
    """The names of a run's files (``RUN_FILES``) that ``folder`` holds: empty where it holds no run."""
    folder = Path(folder)
    return [name for name in RUN_FILES if (folder / name).exists()] if folder.is_dir() else []


def resumed_scene(scene, folder, overridden=()):
    """The scene a resume of the run in ``folder`` continues: ``scene`` with its ``run`` and ``output`` keys (its end
    time, frame interval) those of the checkpoint's scene, the interrupted run's, but for the key paths in
    ``overridden`` (``"run.end_time"``: what ``--set`` changes). A key the checkpoint's scene lacks keeps ``scene``'s."""
    _require_checkpoint(folder)
    _, meta = io.load_checkpoint(Path(folder) / CHECKPOINT)
    then = meta.get("scene")
    if not isinstance(then, dict):
        raise io.CheckpointError(f"checkpoint '{Path(folder) / CHECKPOINT}' is not a scc-sph checkpoint: it holds no scene")
    out = dict(scene)
    for section in EXTENDABLE:
        table, old = dict(scene[section]), then.get(section) if isinstance(then.get(section), dict) else {}
        for name in table:
            if f"{section}.{name}" not in overridden and name in old:
                table[name] = old[name]
        out[section] = table
    return out


class StopSignals:
    """While in force (``with StopSignals() as stop``), SIGINT (Ctrl-C) and SIGTERM set ``stop.received`` to the
    signal's name instead of stopping the process, and the run loop ends at the next step's end. A signal then
    never lands inside a Numba call, where the KeyboardInterrupt it raises turns into a SystemError, nor inside a
    file write. The earlier handlers are restored on leaving. Outside the main thread (a Dask worker) signals cannot
    be handled and this does nothing."""

    SIGNALS = ("SIGINT", "SIGTERM")

    def __init__(self):
        self.received = None
        self._before = {}

    def _handle(self, signum, frame):
        self.received = signal.Signals(signum).name

    def __enter__(self):
        if threading.current_thread() is threading.main_thread():
            for name in self.SIGNALS:
                number = getattr(signal, name)
                self._before[number] = signal.signal(number, self._handle)
        return self

    def __exit__(self, *exc):
        for number, handler in self._before.items():
            signal.signal(number, handler)
        self._before = {}
        return False


class Runner:
    def __init__(self, scene, out, resume=False, stream=None, overwrite=False):
        """A new run of the resolved ``scene`` into the folder ``out`` (one that holds a run is refused unless
        ``overwrite``: then its run's files are deleted, once every check of the input has passed), or with
        ``resume`` the run whose checkpoint is there, continued with ``scene`` (see :func:`resumed_scene`)."""
        self.scene = scene
        self.out = Path(out)
        self.stream = sys.stdout if stream is None else stream
        self.warnings = unused_keys(scene)
        self.status = "running"
        # Check everything that can fail on user input before anything is written.
        if resume:
            _require_checkpoint(self.out)
        elif held_run(self.out) and not overwrite:
            raise SceneError(f"--out {str(self.out)!r} holds a run ({', '.join(held_run(self.out))}): continue it with "
                             f"--resume {str(self.out)!r}, or replace it with --overwrite (deletes it)")
        self.recorders = recorders(scene)  # what the scene's template measures during the run
        # a run to the stop ends where a recorder that detects it says so; without one it runs to run.end_time
        self.until_stopped = scene["run"]["until_stopped"] and any(r.detects_stop for r in self.recorders)
        if not resume:
            self.sim = Simulation(scene)
        io.check_writable(self.out)
        self.series = io.VTKHDFSeries(self.out / SERIES)
        if resume:
            self._resume()
            io.remove_temporaries(self.out, RUN_FILES)
        else:
            io.remove_temporaries(self.out, RUN_FILES)
            for name in RUN_FILES:  # held_run was empty unless overwrite asked for this
                (self.out / name).unlink(missing_ok=True)
            self.stats = {"steps": 0, "wall_time_s": 0.0, "dt_min_s": math.inf, "dt_max_s": 0.0, "dt_sum_s": 0.0,
                          "pcg_iterations_total": 0, "pcg_iterations_max": 0, "correction_fallbacks_max": 0}
            self.diagnostics = []
            self.frames = 0
            self.series.truncate(0)
            self._measure()
            self._write_walls()
            self._write_frame()

    def _resume(self):
        """Read the checkpoint and check it against the scene and the series, then cut the series back to it:
        nothing is written before every check has passed."""
        where = self.out / CHECKPOINT
        arrays, meta = io.load_checkpoint(where)
        if meta.get("model_revision") != MODEL_REVISION:
            raise io.CheckpointError(f"--resume {str(self.out)!r}: the checkpoint was written by the solver's model revision "
                                     f"{meta.get('model_revision', 'none (before revisions were recorded)')!r}, this solver's is {MODEL_REVISION!r}:"
                                     f" the physics changed since; run it afresh (--out {str(self.out)!r} --overwrite, or another folder)")
        try:
            then, now = (_physics(s) for s in (meta["scene"], _jsonable(self.scene)))
            now = _without_added_defaults(now, then)
            if then != now:
                raise SceneError(f"--resume {str(self.out)!r}: the scene differs from the checkpoint's at {_first_difference(then, now)}"
                                 f" (a resume may change only the {' and '.join(EXTENDABLE)} keys)")
            t, end = float(meta["time_s"]), self.scene["run"]["end_time"]
            if end < t * (1 - 1e-12):
                raise SceneError(f"run.end_time = {end:g}: before the time of the run's checkpoint, t = {t:.6g} s; "
                                 f"must be at least {t:.6g} s (a resume goes on from there, it cannot go back)")
            state = Particles.from_arrays(arrays)
            stats, diagnostics, frames = meta["stats"], meta["diagnostics"], int(meta["frames"])
            steps, max_acceleration = stats["steps"], float(meta["max_acceleration"])
        except SceneError:
            raise
        except (KeyError, TypeError, ValueError, IndexError) as err:
            raise io.CheckpointError(f"checkpoint '{where}' is not a scc-sph checkpoint of a run: "
                                     f"{type(err).__name__} {err} reading it") from None
        try:
            stored = self.series.n_steps
        except OSError as err:
            raise io.CheckpointError(f"series '{self.series.path}' beside the checkpoint cannot be read ({err})") from None
        if stored < frames:
            raise io.CheckpointError(f"series '{self.series.path}' holds {stored} frames, the checkpoint {frames}: "
                                     "they are not of one run")
        self.sim = Simulation(self.scene, state=state, time_=t, step=steps)
        self.sim.max_acceleration = max_acceleration
        self.stats, self.diagnostics, self.frames = stats, diagnostics, frames
        self.checkpoint_time = t
        for r in self.recorders:  # before anything is written: a recorder may refuse the checkpoint (a hand-over before it)
            r.resume(meta.get(r.name), self.sim.state, self.sim.dx)
        self.series.truncate(self.frames)
        if not (self.out / WALLS).exists():  # a run from before the still walls had a file of their own, or copied without it
            self._write_walls()

    def _write_walls(self):
        """The still walls, once, as a one-step series at the current time (none: no file)."""
        walls = io.VTKHDFSeries(self.out / WALLS)
        walls.truncate(0)
        points, data = _frame(self.sim, still=True)
        if len(points):
            walls.append(self.sim.t, points, data)

    def _write_frame(self):
        sim = self.sim
        # The cost to this frame beside its state: a study that compares runs at one time reads it there (a run
        # may go on past it), and the headline of a longer run is read at the paper's 2.2 s.
        self.diagnostics.append(sim.diagnostics() | {"step": self.stats["steps"], "wall_time_s": self.stats["wall_time_s"]})
        points, data = _frame(sim)
        self.series.append(sim.t, points, data)
        self.frames += 1
        meta = {"scene": _jsonable(self.scene), "model_revision": MODEL_REVISION, "time_s": sim.t, "frames": self.frames, "stats": self.stats,
                "diagnostics": self.diagnostics, "max_acceleration": sim.max_acceleration}
        meta.update({r.name: r.state() for r in self.recorders})
        io.save_checkpoint(self.out / CHECKPOINT, sim.state.arrays(), meta)
        self.checkpoint_time = sim.t
        self._write_summary("running")

    def _write_summary(self, status, diagnosis=None):
        sim, s = self.sim, self.stats
        fluid = int(np.count_nonzero(sim.state.kind == FLUID))
        summary = {
            "status": status,
            "diagnosis": diagnosis,
            "model_revision": MODEL_REVISION,
            "scene": _jsonable(self.scene),
            "particles": {"fluid": fluid, "wall": len(sim.state) - fluid},
            "spacing_m": sim.dx,
            "smoothing_length_m": sim.h,
            "effects": list(self.scene["effects"]),
            "time_s": sim.t,
            "steps": s["steps"],
            "wall_time_s": s["wall_time_s"],
            "dt_s": {"min": s["dt_min_s"] if s["steps"] else None, "max": s["dt_max_s"],
                     "mean": s["dt_sum_s"] / s["steps"] if s["steps"] else None},
            "pcg_iterations": {"total": s["pcg_iterations_total"], "max": s["pcg_iterations_max"],
                               "mean": s["pcg_iterations_total"] / s["steps"] if s["steps"] else None},
            "correction_fallbacks_max": s["correction_fallbacks_max"],
            "effects_max": s.get("effects_max", {}),
            "effects_total": s.get("effects_total", {}),  # sums over the steps: the mean is total / steps
            "time_split_s": s.get("time_split_s", {}),  # wall seconds per part of the step over the run, and the frames' output
            "segments": s.get("segments", []),  # one per start or resume: the machine, threads and load each part ran on
            "diagnostics": self.diagnostics,
            "files": {"series": SERIES, "checkpoint": CHECKPOINT} | ({"walls": WALLS} if (self.out / WALLS).exists() else {}),
            "warnings": self.warnings,  # keys that the run does not use (solver.scene.unused_keys), printed before it
            "exit_status": EXIT_STATUS.get(status),  # scc-sph's exit status for this end (solver/run/cli.py); null while running
        }
        for r in self.recorders:  # the slump test's: t500_s, final_spread_m, stopped, stop_time_s, spread, ...
            summary.update(r.summary())
        io.write_json_atomic(self.out / SUMMARY, summary)
        if status != "running":
            report.write(self.out, summary)

    def run(self, stop=None):
        """Step to the end of the run, writing a frame and checkpoint at every multiple of ``output.every``; returns
        the stats, and ``status`` says how it ended ("finished", "interrupted"). ``stop``: a :class:`StopSignals`
        in force, read between steps: once it has received a signal the run ends there, its summary saying
        "interrupted", its checkpoint the last frame's (a resume goes on from that frame and gives the
        uninterrupted run's frames). A failed write of the output folder raises ``io.OutputError``, the summary
        saying "output-failed" where it can still be written."""
        try:
            return self._run(stop)
        except OSError as err:
            with contextlib.suppress(OSError):
                self._write_summary("output-failed", f"writing {self.out}: {err}")
            last = self.checkpoint_time
            raise io.OutputError(f"output folder '{self.out}' could not be written at t = {self.sim.t:.6g} s "
                                 f"({err.strerror or err}); its checkpoint holds t = {last:.6g} s: once the folder can "
                                 f"be written, continue with --resume {str(self.out)!r}") from None

    def _run(self, stop):
        sim, s = self.sim, self.stats
        s.setdefault("segments", []).append(_segment(s["steps"], sim.t, s["wall_time_s"]))
        end, every = self.scene["run"]["end_time"], self.scene["output"]["every"]
        progress_every = self.scene["output"]["progress_every"]
        start_wall = time.perf_counter()
        wall_before = s["wall_time_s"]
        last_print = -math.inf
        t_start = sim.t
        while sim.t < end * (1 - 1e-12) and s["steps"] < self.scene["run"]["max_steps"] and not self._settled() \
                and self._ended() is None and not (stop is not None and stop.received):
            next_frame = min(end, self._next_frame(every))
            next_sample = self._next_sample()
            try:
                info = sim.step(dt_cap=min(next_frame, next_sample) - sim.t)
            except (BlowUp, SolverDiverged) as err:
                s["wall_time_s"] = wall_before + time.perf_counter() - start_wall
                self._write_summary("blew-up", str(err))
                raise RunFailed(f"{err}; the last good state (t = {self.diagnostics[-1]['time_s']:.6g} s) is in {self.out / CHECKPOINT}") from None
            s["steps"] += 1
            for r in self.recorders:
                r.after_step(sim.t, sim.state)
            s["dt_min_s"] = min(s["dt_min_s"], info.dt)
            s["dt_max_s"] = max(s["dt_max_s"], info.dt)
            s["dt_sum_s"] += info.dt
            s["pcg_iterations_total"] += info.pcg_iterations
            s["pcg_iterations_max"] = max(s["pcg_iterations_max"], info.pcg_iterations)
            s["correction_fallbacks_max"] = max(s["correction_fallbacks_max"], info.fallback)
            # the largest value and the total over the run of what the effects report (e.g. viscous iterations), and the time split
            largest, total, split = (s.setdefault(name, {}) for name in ("effects_max", "effects_total", "time_split_s"))
            for key, value in info.effects.items():
                largest[key] = max(largest.get(key, value), value)
                total[key] = total.get(key, 0.0) + value
            for key, value in info.timings.items():
                split[key] = split.get(key, 0.0) + value
            if sim.t >= next_sample * (1 - 1e-12):
                self._measure(due_only=True)
            if sim.t >= next_frame * (1 - 1e-12):
                written = time.perf_counter()
                s["wall_time_s"] = wall_before + written - start_wall
                self._write_frame()
                split["output"] = split.get("output", 0.0) + time.perf_counter() - written
            now = time.perf_counter()
            if now - last_print >= progress_every:
                last_print = now
                self._progress(info, now - start_wall, t_start)
        s["wall_time_s"] = wall_before + time.perf_counter() - start_wall
        if stop is not None and stop.received:
            last = self.checkpoint_time
            self._write_summary("interrupted", f"stopped by {stop.received} at t = {sim.t:.6g} s (step {s['steps']}); the checkpoint "
                                               f"holds the last frame, t = {last:.6g} s: continue with --resume {str(self.out)!r}")
            print(f"interrupted by {stop.received} at t = {sim.t:.6g} s; the checkpoint holds t = {last:.6g} s", file=self.stream)
            self.status = "interrupted"
            return s
        ended = self._ended()
        self._write_summary("finished", ended)
        self.status = "finished"
        print(f"finished: t = {sim.t:.6g} s in {s['steps']} steps, {s['wall_time_s']:.1f} s wall" + (f" ({ended})" if ended else "")
              + f"; output in {self.out}", file=self.stream)
        return s

    def _ended(self):
        """Why the run is over before its end time (the first recorder's that says so), or None."""
        return next((why for why in (r.ended() for r in self.recorders) if why is not None), None)

    def _settled(self):
        """A run to the stop (``run.until_stopped``) whose flow a recorder says has stopped for good."""
        return self.until_stopped and any(r.settled for r in self.recorders if r.detects_stop)

    def _next_frame(self, every):
        """Simulated time of the next frame: the first multiple of ``every`` after the last frame (s)."""
        last = self.diagnostics[-1]["time_s"]
        # the last frame lies on a multiple up to round-off, either side of it
        return every * (math.floor(last / every * (1 + 1e-9)) + 1)

    def _next_sample(self):
        """Simulated time of the next recorder's sample (inf without recorders)."""
        return min((r.next_due() for r in self.recorders), default=math.inf)

    def _measure(self, due_only=False):
        """Each recorder's sample of the current state (``due_only``: those whose sample is due)."""
        for r in self.recorders:
            if not due_only or self.sim.t >= r.next_due() * (1 - 1e-12):
                r.measure(self.sim.t, self.sim.state, self.sim.dx)

    def _progress(self, info, wall, t_start):
        sim = self.sim
        end = min([self.scene["run"]["end_time"], *(r.ends_by for r in self.recorders)])  # a hand-over at a time ends it there
        done = (sim.t - t_start) / max(end - t_start, 1e-300)
        eta = wall * (1 - done) / done if done > 0 else math.inf
        extra = "".join(f"  {k} {v:.3g}" for k, v in info.effects.items())
        measured = "".join(r.progress(self.until_stopped) for r in self.recorders)
        print(
            f"t = {sim.t:.4f}/{end:g} s  step {sim.steps}  dt = {info.dt:.2e} s  PCG {info.pcg_iterations} it  "
            f"surface {info.surface}{extra}{measured}  wall {wall:.0f} s  "
            # a run to the stop ends when the flow does: its end time is a bound, and so is the ETA to it
            + (f"ETA <= {eta:.0f} s" if self.until_stopped else f"ETA {eta:.0f} s"),
            file=self.stream, flush=True,
        )


def latest_start(scene):
    """The latest simulated time (s) of a state that a run of the resolved ``scene`` may go on from (the earliest of
    its recorders' ``latest_start``: a hand-over at 5 s cannot go on from a state at 17 s); inf: any."""
    return min((r.latest_start for r in recorders(scene)), default=math.inf)


def ends_by(scene):
    """The simulated time (s) at which a run of the resolved ``scene`` ends at the latest, as far as known beforehand:
    run.end_time, or a recorder's earlier end (a hand-over at a time)."""
    return min([scene["run"]["end_time"], *(r.ends_by for r in recorders(scene))])


def _physics(scene):
    """The scene without the keys that a resume may change."""
    return {section: keys for section, keys in scene.items() if section not in EXTENDABLE}


def _without_added_defaults(now, then):
    """``now`` less the keys that ``then`` lacks and that hold their default: keys added by newer code, the old behaviour kept."""
    out = {section: dict(keys) if isinstance(keys, dict) else keys for section, keys in now.items()}
    for key in all_keys():
        table, old = out.get(key.section), then.get(key.section)
        if isinstance(table, dict) and key.name in table and not (isinstance(old, dict) and key.name in old) \
                and table[key.name] == _jsonable(key.default):
            del table[key.name]
    return out


def same_inputs(now, then):
    """Whether the resolved scene ``now`` asks for what ``then`` (a stored scene, as JSON) did: the same, but for
    keys added by newer code that ``then`` lacks and that hold their default (cases/sweep.py reuses such a run)."""
    now = _jsonable(now)
    return _without_added_defaults(now, then) == then


def same_physics(now, then):
    """Whether the resolved scene ``now`` computes what the stored scene ``then`` did, but for when it stops and what
    it writes (the ``EXTENDABLE`` keys): a run of ``then`` may be resumed as a run of ``now``."""
    return same_inputs(_physics(now), _physics(then))


def _jsonable(obj):
    if isinstance(obj, dict):
        return {k: _jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_jsonable(v) for v in obj]
    return obj


def _first_difference(a, b, where=""):
    if isinstance(a, dict) and isinstance(b, dict):
        for k in sorted(set(a) | set(b)):
            if a.get(k) != b.get(k):
                return _first_difference(a.get(k), b.get(k), f"{where}.{k}" if where else k)
    if isinstance(a, list) and isinstance(b, list) and len(a) == len(b):
        for i, (x, y) in enumerate(zip(a, b)):
            if x != y:
                return _first_difference(x, y, f"{where}[{i}]")
    return f"{where} ({a!r} there, {b!r} now)"
