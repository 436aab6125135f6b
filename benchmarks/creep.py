"""The creeping Mix 1 sheet at the paper's resolution: the fixture of the creeping-flow benchmarks.

Late in a Mix 1 run at 23,581 particles the concrete is a sheet about 730 mm
across and 13 mm deep (two particle layers), a plug stretched at yield that
spreads at 1-3 mm/s on the paper's friction plate (reports/validation/
final_spread.md: mean depth 13.5 mm at 33 s, the layers within 5 % of one
another). That state is what a run to stop spends its time on; reaching it
from t = 0 costs an hour or more, so the fixture is constructed directly:

1. the slump scene of validation/scenes/mix1.toml without its aggregate
   particles, with its "cone" a cylinder of radius ``RADIUS`` = 0.365 m and
   the cone's volume (5.498e-3 m^3, so a depth of 13.1 mm), filled in rings
   (``cone.placement = "conformal"``) at ``resolution.particles = 23581``; the
   cylinder's wall is taken away after the first step (``cone.lift_height``);
2. the velocity of a plug in uniform planar extension, u_r = EPS r,
   u_z = -2 EPS z with EPS = 4e-3 1/s (the run's u_r / r at 33 s: 3.6-4.2e-3);
3. ``SETTLE_STEPS`` = 30 steps of the scene as it stood when the fixture was
   made (commit in the file's provenance), after which the velocity is the
   creeping flow's own: a Stokes flow forgets its start within a few steps.
   The largest speed, 0.39 m/s after the first step (the rim let go), is
   2.5-2.9 mm/s at the rim from the 20th on, at 9-10 Picard iterates a step.

What it is not: the lost run's sheet at 36-38 s took 17 iterates and
19,000 viscous PCG iterations a step, this one 9 and 4,600. Its interior
is held (u_r / r = 6e-6 1/s) and only the rim, r > 0.33 m, moves; the run's
sheet was stretching throughout (u_r / r = 3.6-4.2e-3 1/s at 33 s).

It is saved as single precision (positions, velocities, pressures and
pressure gradients of the fluid, by pid) in ``FIXTURE``; the plate is made
again from the scene when it is loaded (:func:`load`). ``python -m
benchmarks.creep`` makes it anew (about two minutes).

The run's own sheet (``RUN_FIXTURE``): the fluid of a checkpoint of the
Mix 1 figure run itself (validation/scenes/mix1.toml as it stands, late in
its flow), saved the same way with each particle's volume and tag (the
aggregate classes), by pid, one step after the checkpoint
(:func:`make_from_run` says why); :func:`load_run` puts it on the plate of
the scene made without packing (the random fill holds the same 23,581 fluid
particles). ``python -m benchmarks.creep --from-run RUN_FOLDER`` makes it
from a run folder; its provenance records the run, its time, the step taken
and the model revision.
"""
import json
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

from solver.core import particles
from solver import scene
from solver.step.simulation import Simulation

ROOT = Path(__file__).resolve().parents[1]
SCENE = ROOT / "validation" / "scenes" / "mix1.toml"
FIXTURE = ROOT / "benchmarks" / "fixtures" / "creep-23581.npz"
RUN_FIXTURE = ROOT / "benchmarks" / "fixtures" / "creep-run-23581.npz"
PARTICLES = 23_581
RADIUS = 0.365  # m: the run's spread of about 730 mm near 33 s
EPS = 4e-3  # 1/s: the plug's stretching rate u_r / r
SETTLE_STEPS = 30
CONE_VOLUME = 5.498e-3  # m^3, EN 12350-8's cone filled


def overrides(extra=()):
    """The scene overrides of the sheet: mix1.toml's physics, the geometry of the late sheet."""
    depth = CONE_VOLUME / (np.pi * RADIUS**2)
    return [f"resolution.particles={PARTICLES}", "resolution.packing=0", "cone.placement=conformal",
            f"cone.base_radius={RADIUS}", f"cone.top_radius={RADIUS}", f"cone.height={depth:.6f}",
            "cone.lift_speed=1.0", f"cone.lift_height={depth / 10:.6f}", 'effects=["gravity", "viscosity"]',
            "run.end_time=1000", *extra]


def load(extra=()):
    """A Simulation on the fixture's state, with mix1.toml's keys plus ``extra`` overrides ("section.key=value")."""
    data = np.load(FIXTURE)
    sim = Simulation(scene.load(SCENE, overrides(extra)))
    st = sim.state
    st.keep((st.kind == particles.FLUID) | (st.wall == 0))  # the plate alone: the cylinder went after the first step
    _fill(st, data)
    sim.t, sim.steps = float(data["t"]), int(data["steps"])
    return sim


def _fill(st, data):
    """Overwrite the fluid of ``st`` by the fixture ``data``'s, matched by pid order (the counts must agree)."""
    fl = np.nonzero(st.kind == particles.FLUID)[0]
    if len(fl) != len(data["pid"]):
        raise RuntimeError(f"the fixture holds {len(data['pid'])} fluid particles, the scene now makes {len(fl)}: "
                           "the fill changed; make the fixture anew (python -m benchmarks.creep)")
    row = fl[np.argsort(st.pid[fl])]
    order = np.argsort(data["pid"])
    for name in ("x", "v", "gradp"):
        getattr(st, name)[row] = data[name][order].astype(np.float64)
    st.p[row] = data["p"][order].astype(np.float64)
    for name in ("vol", "tag"):
        if name in data:
            getattr(st, name)[row] = data[name][order]


def load_run(extra=()):
    """A Simulation on the run's own late sheet (``RUN_FIXTURE``), with mix1.toml's keys plus ``extra``."""
    data = np.load(RUN_FIXTURE)
    sim = Simulation(scene.load(SCENE, ["resolution.packing=0", "run.end_time=1000", *extra]))
    st = sim.state
    st.keep((st.kind == particles.FLUID) | (st.wall == 0))  # the plate alone: the cone was lifted away long before
    _fill(st, data)
    sim.t, sim.steps = float(data["t"]), int(data["steps"])
    sim.max_acceleration = float(data["max_acceleration"])
    return sim


def make_from_run(folder, steps=1):
    """``RUN_FIXTURE`` from the checkpoint of a mix1.toml run in ``folder``, ``steps`` steps on: its fluid, single
    precision, by pid. The step after a checkpoint is the run's own, but it may be one whose Picard iteration stalls
    (the Mix 1 figure run's at 9.0 s stalled at a change of 0.21, the run going on from its best iterate); the fixture's
    first step is then an ordinary one."""
    from solver.run import io
    from solver.core.particles import Particles
    from solver.run.runner import CHECKPOINT

    arrays, meta = io.load_checkpoint(Path(folder) / CHECKPOINT)
    sim = Simulation(scene.load(SCENE, ["run.end_time=1000"]), state=Particles.from_arrays(arrays), time_=float(meta["time_s"]),
                     step=meta["stats"]["steps"])
    sim.max_acceleration = float(meta["max_acceleration"])
    log = []
    for _ in range(steps):
        info = sim.step()
        log.append({"dt_s": info.dt, "picard": info.effects.get("viscosity.nonlinear_iterations"),
                    "change": info.effects.get("viscosity.nonlinear_change"),
                    "viscous_iterations": info.effects.get("viscosity.viscous_iterations")})
    st = sim.state
    fl = st.kind == particles.FLUID
    commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=ROOT, capture_output=True, text=True).stdout.strip()
    provenance = {"made_by": f"python -m benchmarks.creep --from-run {folder}", "commit": commit,
                  "scene": str(SCENE.relative_to(ROOT)), "checkpoint_time_s": meta["time_s"], "run_steps": meta["stats"]["steps"],
                  "steps_after_checkpoint": log, "model_revision": meta.get("model_revision"),
                  "run_wall_time_s": meta["stats"]["wall_time_s"]}
    RUN_FIXTURE.parent.mkdir(parents=True, exist_ok=True)
    tmp = RUN_FIXTURE.with_suffix(".tmp.npz")
    np.savez_compressed(tmp, pid=st.pid[fl], x=st.x[fl].astype(np.float32), v=st.v[fl].astype(np.float32),
                        p=st.p[fl].astype(np.float32), gradp=st.gradp[fl].astype(np.float32), vol=st.vol[fl],
                        tag=st.tag[fl].astype(np.int8), t=sim.t, steps=sim.steps, max_acceleration=sim.max_acceleration,
                        provenance=json.dumps(provenance))
    tmp.replace(RUN_FIXTURE)
    print(f"{RUN_FIXTURE.relative_to(ROOT)}: {int(fl.sum())} fluid particles at t = {sim.t:.4f} s, "
          f"{RUN_FIXTURE.stat().st_size / 2**20:.2f} MiB", file=sys.stderr)


def fluid_positions(sim):
    """The fluid particles' positions (m), ordered by pid."""
    st = sim.state
    f = st.kind == particles.FLUID
    return st.x[f][np.argsort(st.pid[f])]


def advance(sim, ends):
    """Step ``sim`` to each of the times ``ends`` (s after its present time), in order: (the fluid positions at the
    start and at each end, counts of steps, Picard iterates and viscous PCG iterations)."""
    t0 = sim.t
    snaps, counts = [fluid_positions(sim)], {"steps": 0, "picard": 0, "viscous_pcg": 0}
    for end in ends:
        while sim.t < t0 + end - 1e-9:
            info = sim.step(dt_cap=t0 + end - sim.t)
            counts["steps"] += 1
            counts["picard"] += info.effects.get("viscosity.nonlinear_iterations", 1)
            counts["viscous_pcg"] += info.effects.get("viscosity.viscous_iterations", 0)
        snaps.append(fluid_positions(sim))
    return snaps, counts


def make():
    t0 = time.perf_counter()
    sim = Simulation(scene.load(SCENE, overrides()))
    st = sim.state
    fl = st.kind == particles.FLUID
    st.v[fl, 0], st.v[fl, 1], st.v[fl, 2] = EPS * st.x[fl, 0], EPS * st.x[fl, 1], -2 * EPS * st.x[fl, 2]
    log = []
    for k in range(SETTLE_STEPS):
        info = sim.step()
        log.append({"step": k, "dt_s": info.dt, "picard": info.effects.get("viscosity.nonlinear_iterations"),
                    "viscous_iterations": info.effects.get("viscosity.viscous_iterations")})
        print(f"settle {k + 1}/{SETTLE_STEPS}: dt {info.dt * 1e3:.2f} ms, Picard {log[-1]['picard']}, "
              f"viscous PCG {log[-1]['viscous_iterations']}", flush=True)
    st = sim.state
    fl = st.kind == particles.FLUID
    commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=ROOT, capture_output=True, text=True).stdout.strip()
    provenance = {"made_by": "python -m benchmarks.creep", "commit": commit, "scene": str(SCENE.relative_to(ROOT)),
                  "overrides": overrides(), "eps_1_s": EPS, "settle_steps": SETTLE_STEPS, "settle_log": log,
                  "wall_s": round(time.perf_counter() - t0, 1)}
    FIXTURE.parent.mkdir(parents=True, exist_ok=True)
    tmp = FIXTURE.with_suffix(".tmp.npz")
    np.savez_compressed(tmp, pid=st.pid[fl], x=st.x[fl].astype(np.float32), v=st.v[fl].astype(np.float32),
                        p=st.p[fl].astype(np.float32), gradp=st.gradp[fl].astype(np.float32), t=sim.t, steps=sim.steps,
                        provenance=json.dumps(provenance))
    tmp.replace(FIXTURE)
    print(f"{FIXTURE.relative_to(ROOT)}: {int(fl.sum())} fluid particles at t = {sim.t:.3f} s, "
          f"{FIXTURE.stat().st_size / 2**20:.2f} MiB", file=sys.stderr)


if __name__ == "__main__":
    if len(sys.argv) == 3 and sys.argv[1] == "--from-run":
        make_from_run(sys.argv[2])
    elif len(sys.argv) == 1:
        make()
    else:
        sys.exit("usage: python -m benchmarks.creep [--from-run RUN_FOLDER]")
