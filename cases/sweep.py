"""The case matrix: the slump runs that validation cases share, run once, through Dask, and reused.

A case that needs whole runs declares them: ``RUNS(level) -> list[Run]``, each a
scene of ``validation/scenes/`` with ``--set`` overrides and a label. Its
``run(level)`` then reads them with :func:`results`, which runs in this
process whatever is not finished yet (that is what a pytest test of the case
does). ``python -m validation`` first collects the runs of every case it is
asked for, keeps one of each (two cases asking for the same resolved scene
share its run) and hands those not finished to a Dask distributed cluster
(:func:`execute`): a ``LocalCluster`` of one single-threaded worker process
per core by default, or the scheduler at ``--scheduler ADDRESS``
(``SCC_DASK_SCHEDULER``), so that the same sweep scales to a cluster whose
workers see this folder. The cases then find their runs finished.

Where a run lives: ``runs/sweep/<level>/<scene>-<key>/``, a normal run folder
(solver/run/runner.py: frames, checkpoint, summary.json, report, and ``run.log``, its
progress). ``key`` is the first 12 hex digits of the SHA-256 of the resolved
scene (every key with its default filled in, as ``summary.json`` stores it) and
of the solver's model revision (``solver.run.runner.MODEL_REVISION``), so a run is
reused exactly while its inputs are the same and a changed input, default or
override, or a changed model is a new run beside the old one. A run interrupted (a
killed worker, Ctrl-C) resumes from its last frame's checkpoint. A run that
blew up is kept with its diagnosis (``status = "blew-up"`` in summary.json) and
not retried: with the same inputs it would blow up again; the case reports it.
The solver's source is not part of the key, only its model revision: after a
change that does not move it (a speed-up), the runs stand; ``--fresh`` runs
everything again. A key added to the scenes with the old behaviour as its
default changes the hash of every run but not what any computes: a stored run
whose scene differs only by such keys is found and reused (:meth:`Run.folder`),
so a new opt-in effect or knob does not discard the matrix's hours. A new run
that only goes further than a finished one (the same physics and model; a
later ``run.end_time``, other ``output`` keys) starts from a copy of it and
resumes (:func:`run_one`): a study run to 3 s extended to 17 s costs the 14 s
it adds, and the shorter run stays as it was.

Pages while the runs go on: ``python -m validation --stored`` (within
:func:`configured` with ``stored_only=True``) runs nothing and draws the pages from what is stored. A case that can show a
subset of its runs, some of them unfinished (the figure cases, the results
table, the sensitivity and smoothing studies), asks for them with ``results(..., partial=True)``
and gets every run that has a summary, an unfinished one (``status =
"running"``) to its last checkpoint; any other case needs all its runs
finished, and :class:`NotStored` skips it.

Records: the store is not in git, and a new checkout starts without it. Every
summary that :func:`results` reads at a level of ``RECORDED`` (the full one,
whose runs take hours) is kept as the run's record,
``reports/validation/runs/<level>/<scene>-<key>.json`` (``ARCHIVE``), a copy of
its summary.json committed with the pages (:func:`keep`). A case that reads
only its runs' summaries, not their frames (the results table, the smoothing
and resolution studies: ``results(..., frames=False)``), is drawn under
``--stored`` from the record of a run that the store lacks or holds less far:
the table of eight runs to 17 s can then be drawn in a checkout that holds
some of them, the others recorded by the checkouts that ran them. A record
is found as a run folder is (the same key, or the same inputs but for keys
added since) and is of the same model revision; a new revision starts with
none.
"""
import hashlib
import json
import math
import os
import shutil
import time
from contextlib import contextmanager
from contextvars import ContextVar
from dataclasses import dataclass
from pathlib import Path

from solver.run import io
from solver import scene as scenes
from solver.run.runner import (CHECKPOINT, MODEL_REVISION, SUMMARY, RunFailed, Runner, ends_by, latest_start, same_inputs,
                               same_physics)

ROOT = Path(__file__).resolve().parent.parent
SCENES = ROOT / "validation" / "scenes"
LOG = "run.log"
DONE = ("finished", "blew-up")  # a run in either state is not run again
UNFINISHED = "running"  # the status in the summary of a run stopped before its end (read only under stored_only())
ARCHIVE = ROOT / "reports" / "validation" / "runs"  # the records: <level>/<folder name>.json, each a run's summary.json
RECORDED = ("full",)  # the levels whose runs are recorded; a quick run takes seconds to run again
# Where runs live, and whether results() may run any: set for a block by configured(), not assigned from outside
_STORE = ContextVar("sweep_store", default=ROOT / "runs" / "sweep")
_STORED_ONLY = ContextVar("sweep_stored_only", default=False)


@contextmanager
def configured(store=None, stored_only=None):
    """Within the block, runs live in ``store`` (a folder; default ``runs/sweep/``) and, with ``stored_only``,
    :func:`results` runs nothing and reads what is stored (``python -m validation --stored``). A setting left None
    stays as it is; both are restored when the block ends. They are context variables: a thread that should see
    them runs in a copy of the context (``contextvars.copy_context().run``)."""
    tokens = []
    if store is not None:
        tokens.append((_STORE, _STORE.set(Path(store))))
    if stored_only is not None:
        tokens.append((_STORED_ONLY, _STORED_ONLY.set(bool(stored_only))))
    try:
        yield
    finally:
        for var, token in reversed(tokens):
            var.reset(token)


def current_store():
    """The folder the runs live in now (:func:`configured`)."""
    return _STORE.get()


def stored_only():
    """True where :func:`results` runs nothing and reads what is stored (:func:`configured`)."""
    return _STORED_ONLY.get()


class NotStored(LookupError):
    """Runs a case needs that are not stored (finished, or with a summary where the case takes partial runs)."""

    def __init__(self, labels):
        super().__init__(f"not stored: {', '.join(labels)}")
        self.labels = labels


@dataclass(frozen=True)
class Run:
    """One slump run: ``validation/scenes/<scene>`` with ``overrides`` (``key=value`` strings, as ``--set``)."""

    label: str
    scene: str
    overrides: tuple = ()

    def resolved(self):
        return scenes.load(SCENES / self.scene, list(self.overrides))

    def key(self):
        """A hash of the resolved scene and the solver's model revision: what the run computes."""
        text = json.dumps({"scene": self.resolved(), "model": MODEL_REVISION}, sort_keys=True, default=str)
        return hashlib.sha256(text.encode()).hexdigest()[:12]

    def folder(self, level, store=None):
        """The run's folder: ``<store>/<level>/<scene>-<key>`` (store: :func:`current_store` unless given); the label is not in it,
        so runs of one resolved scene under two labels are one run.

        Where that folder does not exist, a stored run of the same scene file and model revision whose scene
        differs from this one only by keys added since, at their defaults (solver.run.runner.same_inputs, what a resume
        accepts), is this run: a new key that keeps the old behaviour by default leaves the stored runs in use.
        """
        base = Path(store or current_store()) / level
        exact = base / f"{Path(self.scene).stem}-{self.key()}"
        if exact.exists():
            return exact
        return self._same_inputs(base.glob(f"{Path(self.scene).stem}-*"), lambda other: other / SUMMARY) or exact

    def record(self, level, archive=None):
        """The run's record, ``<archive>/<level>/<scene>-<key>.json`` (archive: ARCHIVE unless given), or the record
        of a run that :meth:`folder` would take for this one; None where there is none."""
        base = Path(archive or ARCHIVE) / level
        exact = base / f"{Path(self.scene).stem}-{self.key()}.json"
        if exact.exists():
            return exact
        return self._same_inputs(base.glob(f"{Path(self.scene).stem}-*.json"), lambda other: other)

    def _same_inputs(self, candidates, summary_of):
        """The first of ``candidates`` whose summary (the file ``summary_of(candidate)``) is of this model revision and
        of this run's inputs but for keys added since at their defaults (solver.run.runner.same_inputs); None if none is."""
        scene = None
        for other in sorted(candidates):
            try:
                stored = json.loads(summary_of(other).read_text())
            except (OSError, ValueError):
                continue  # not started, or its summary being replaced: not a run to take over
            if stored.get("model_revision") == MODEL_REVISION:
                scene = scene or self.resolved()
                if same_inputs(scene, stored["scene"]):
                    return other
        return None


def status(folder):
    """"new", "resumable" (a checkpoint, not done), or the summary's status when done ("finished", "blew-up")."""
    folder = Path(folder)
    summary = folder / SUMMARY
    if summary.exists():
        state = json.loads(summary.read_text())["status"]
        if state in DONE:
            return state
    return "resumable" if (folder / CHECKPOINT).exists() else "new"


def run_one(scene_file, overrides, folder, threads=None, after=None):
    """Run (or resume) one run in ``folder``; returns its status. What a Dask worker executes. A new run goes on
    from the longest shorter finished run of the same physics in the store, where there is one (:func:`_earlier`).
    ``after`` is not read: :func:`execute` passes there the Dask future of the run this one goes on from, so that
    Dask starts it once that run has finished."""
    if threads:
        import numba

        numba.set_num_threads(min(threads, numba.config.NUMBA_NUM_THREADS))
    folder = Path(folder)
    state = status(folder)
    if state in DONE:
        return state
    sc = scenes.load(scene_file, list(overrides))
    earlier = _earlier(folder, sc) if state == "new" else None
    if earlier is not None:
        copy_to_resume(earlier, folder)
        state = "resumable"
    folder.mkdir(parents=True, exist_ok=True)
    with open(folder / LOG, "a") as log:
        if earlier is not None:
            print(f"extends {earlier.name} (finished at t = {json.loads((earlier / SUMMARY).read_text())['time_s']:g} s)", file=log)
        try:
            Runner(sc, folder, resume=state == "resumable", stream=log).run()
        except RunFailed as err:
            print(f"failed: {err}", file=log)
    return status(folder)


def _longest_before(scene, candidates):
    """Of ``candidates``, (key, stored scene as JSON, the time in s it ends at) each, the key of the one a run of the
    resolved ``scene`` goes on from: the same physics (solver.run.runner.same_physics: all but when it stops and what it
    writes), ending before this one's end and no later than the latest state it may start from (a hand-over's time:
    solver.run.runner.latest_start); of several, the longest. None if there is none."""
    best, latest = None, min(scene["run"]["end_time"], latest_start(scene))
    for key, stored, ends in candidates:
        if ends <= latest and ends < scene["run"]["end_time"] and same_physics(scene, stored) and (best is None or ends > best[1]):
            best = key, ends
    return None if best is None else best[0]


def _earlier(folder, scene):
    """The stored run that a new run in ``folder`` of the resolved ``scene`` goes on from, or None: a finished one in
    the same store, of the same scene file and model revision, with a checkpoint (:func:`_longest_before`). A study
    run to 3 s extended to 17 s thus costs the 14 s it adds."""
    def finished():
        for other in sorted(folder.parent.glob(f"{_stem(folder)}-*")):
            try:
                stored = json.loads((other / SUMMARY).read_text())
            except (OSError, ValueError):
                continue
            if stored["status"] == "finished" and stored.get("model_revision") == MODEL_REVISION and (other / CHECKPOINT).exists():
                yield other, stored["scene"], stored["time_s"]
    return _longest_before(scene, finished())


def _stem(folder):
    """The scene file's name in a run folder's name (``<scene>-<key>``)."""
    return folder.name.rsplit("-", 1)[0]


def _goes_on_from(folder, scenes_of, pending):
    """The folder of the pending run (of ``pending``; ``scenes_of`` their resolved scenes, as JSON, by folder) that
    the new run in ``folder`` will go on from once it has finished, by :func:`_earlier`'s rule; None if none."""
    if status(folder) != "new":
        return None
    return _longest_before(scenes_of[folder], ((other, scenes_of[other], ends_by(scenes_of[other]))
                                               for other in pending if other != folder and _stem(other) == _stem(folder)))


def copy_to_resume(earlier, folder):
    """The run in ``earlier`` copied into ``folder``, to go on from its last frame: its frames and log, its checkpoint
    last (the folder reads as resumable only once that is whole), not its summary (which says finished)."""
    folder.mkdir(parents=True, exist_ok=True)
    for f in sorted(earlier.iterdir(), key=lambda f: f.name == CHECKPOINT):
        if f.is_file() and f.name != SUMMARY:
            part = folder / f"{f.name}.part"
            shutil.copy2(f, part)
            os.replace(part, folder / f.name)


def unique(runs, level, store=None):
    """One Run per folder (the same resolved scene asked for twice is one run), in order."""
    seen = {}
    for r in runs:
        seen.setdefault(r.folder(level, store), r)
    return seen


def execute(runs, level, scheduler=None, workers=None, fresh=False, say=print, store=None):
    """Run every run not done, on a Dask cluster; returns {folder: status}.

    ``scheduler``: the address of a running Dask scheduler (default: the
    environment's SCC_DASK_SCHEDULER, else a LocalCluster of ``workers``
    single-threaded processes, one per core by default, at most one per run).
    ``fresh``: delete the folders first and run everything again.
    A run that goes on from another run of the matrix (:func:`_earlier`: the Mix 1 run to the stop from the figure
    run to 17 s, a figure run from a study run to 3 s) starts once that one has finished, not from t = 0 beside it.
    """
    todo = unique(runs, level, store)
    if fresh:
        for folder in todo:
            shutil.rmtree(folder, ignore_errors=True)
    states = {folder: status(folder) for folder in todo}
    pending = [f for f, s in states.items() if s not in DONE]
    say(f"[sweep] {len(todo)} runs: {len(todo) - len(pending)} done and reused, {len(pending)} to run ({level})")
    if not pending:
        return states
    from dask.distributed import Client, LocalCluster, as_completed

    scheduler = scheduler or os.environ.get("SCC_DASK_SCHEDULER")
    cores = os.cpu_count() or 1
    if scheduler:
        client, cluster, threads = Client(scheduler), None, None
    else:
        n = max(1, min(workers or cores, len(pending)))
        cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True, dashboard_address=None)
        client, threads = Client(cluster), max(1, cores // n)
    try:
        say(f"[sweep] Dask scheduler {client.scheduler.address}; each run's progress in <folder>/{LOG}")
        t0 = time.perf_counter()
        futures, of_folder = {}, {}
        scenes_of = {f: json.loads(json.dumps(todo[f].resolved(), default=str)) for f in pending}  # as a summary has it
        for f in sorted(pending, key=lambda f: ends_by(scenes_of[f])):  # the run another goes on from first
            first = _goes_on_from(f, scenes_of, pending)
            of_folder[f] = client.submit(run_one, str(SCENES / todo[f].scene), list(todo[f].overrides), str(f), threads,
                                         of_folder.get(first), key=f"run-{f.name}", pure=False)
            futures[of_folder[f]] = f
        for k, future in enumerate(as_completed(futures), 1):
            folder = futures[future]
            states[folder] = future.result()
            say(f"[sweep] {k}/{len(pending)} {folder.name}: {states[folder]} ({time.perf_counter() - t0:.0f} s)")
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    return states


def results(runs, level, store=None, partial=False, frames=True, archive=None):
    """Label -> summary.json of each run (run here, one after another, if not done yet), with ``folder`` its folder.

    Under :func:`stored_only` nothing is run: a run not done raises :class:`NotStored`,
    unless ``partial``, where the runs with a summary are returned (an unfinished
    one with ``status`` "running" and ``time_s`` its last checkpoint's) and the
    others left out (NotStored if that leaves none). ``frames=False``: the case
    reads only the summaries, and under :func:`stored_only` a run's record stands
    in for a run that the store lacks or holds less far (its ``folder`` then
    None, ``record`` the record's path). At a level of ``RECORDED`` every
    summary read from the store is kept as its run's record (:func:`keep`).
    """
    out, missing, only = {}, [], stored_only()
    for r in runs:
        folder, summary = r.folder(level, store), None
        if not only:
            run_one(SCENES / r.scene, r.overrides, folder)
        if not only or status(folder) in DONE or partial and (folder / SUMMARY).exists():
            summary = json.loads((folder / SUMMARY).read_text())
            if level in RECORDED:
                keep(summary, folder.name, level, archive)
            summary["folder"] = str(folder)
        recorded = r.record(level, archive) if only and not frames and level in RECORDED else None
        if recorded is not None:
            kept = json.loads(recorded.read_text())
            if (kept["status"] in DONE or partial) and (summary is None or further(kept, summary)):
                summary = kept | {"folder": None, "record": str(recorded)}
        if summary is None:
            missing.append(r.label)
            continue
        out[r.label] = summary
    if missing and not (partial and out):  # a partial case with none of its runs has nothing to show either
        raise NotStored(missing)
    return out


def further(a, b):
    """The summary ``a`` goes further than ``b``: done where ``b`` is not, or, neither done, later in time."""
    done_a, done_b = a["status"] in DONE, b["status"] in DONE
    return done_a and not done_b or done_a == done_b and a["time_s"] > b["time_s"]


def keep(summary, name, level, archive=None):
    """Keep ``summary`` (a run's summary.json, as read) as the record ``<archive>/<level>/<name>.json`` (archive: ARCHIVE
    unless given), unless the record there goes further (:func:`further`) or is the same: a checkout whose store lost a
    run and runs it again does not shorten its record."""
    path = Path(archive or ARCHIVE) / level / f"{name}.json"
    try:
        kept = json.loads(path.read_text())
    except (OSError, ValueError):
        kept = None
    if kept == summary or kept is not None and further(kept, summary):
        return
    path.parent.mkdir(parents=True, exist_ok=True)
    io.write_json_atomic(path, summary)


def spread_at(summary, t):
    """The mean spread diameter (m) at the sample nearest time ``t`` (s); NaN past the run's end."""
    times, diameters = summary["spread"]["t"], summary["spread"]["diameter_m"]
    if not times or t > summary["time_s"] + 1e-9:
        return math.nan
    k = min(range(len(times)), key=lambda i: abs(times[i] - t))
    return diameters[k]


def cost_to(summary, t):
    """(steps, wall time in s) of the run to its frame at time ``t`` (s), or None where that frame is not stored or
    holds no cost (frames written before 2026-12-18 record none: solver/run/runner.py)."""
    for d in summary["diagnostics"]:
        if abs(d["time_s"] - t) < 1e-9 and "step" in d:
            return d["step"], d["wall_time_s"]
    return None
