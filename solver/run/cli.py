"""The ``scc-sph`` command: run a scene, inspect it, list its keys.

  scc-sph run SCENE.toml --out DIR [--set section.key=value ...]
  scc-sph run SCENE.toml --out DIR --overwrite   replace the run DIR holds
  scc-sph run SCENE.toml --resume DIR        continue an interrupted run in DIR to its own end time
  scc-sph run SCENE.toml --resume DIR --set run.end_time=T
                                              extend a run (only run.* and output.* may change)
  scc-sph info SCENE.toml [--set ...]         counts, effects, viscosity, keys in force, memory, time step; no run
  scc-sph keys                                the scene-key reference (Markdown)
  scc-sph --version

Every failure prints one line ``scc-sph: error: ...`` (or ``scc-sph: run stopped: ...``) and exits with a status
of ``EXIT_TABLE``; a run's summary.json records its end as ``status`` and ``exit_status``. A key that the run does
not use prints a ``scc-sph: warning:`` line before it starts (solver.scene.unused_keys).
"""
import argparse
import os
import sys

from solver.run import io
from solver import scene

EXIT_TABLE = """\
exit status:
  0    the run finished (or info, keys printed)
  2    the user's input: a scene key or value, a command-line mistake, a scene file that cannot be read, an
       output folder that cannot be written (or stops being writable: the checkpoint is kept, --resume goes on)
  3    the physics blew up (a non-finite value, a particle leaving the domain, a collapsing time step, a solver
       that does not converge); the last good checkpoint is kept
  4    a corrupt or foreign checkpoint (or series) in the --resume folder; the folder is left as it was
  130  interrupted (Ctrl-C, SIGINT or SIGTERM): the run stops after its current step and keeps the last frame's
       checkpoint; --resume goes on from there"""

EXAMPLES = """\
examples:
  scc-sph info validation/scenes/column_collapse.toml
  scc-sph run  validation/scenes/column_collapse.toml --out runs/demo
  scc-sph run  validation/scenes/column_collapse.toml --out runs/demo --overwrite --set run.end_time=0.5
  scc-sph run  validation/scenes/column_collapse.toml --resume runs/demo
  scc-sph run  validation/scenes/column_collapse.toml --resume runs/demo --set run.end_time=2
  scc-sph keys > docs/scene-keys.md"""


def _version():
    from importlib import metadata

    from solver.run.runner import MODEL_REVISION

    try:
        number = metadata.version("scc-sph")
    except metadata.PackageNotFoundError:
        number = "(not installed)"
    return f"scc-sph {number}, model revision {MODEL_REVISION!r}"


class _Parser(argparse.ArgumentParser):
    """argparse, but a usage mistake is one ``scc-sph: error:`` line like every other."""

    def error(self, message):
        print(f"scc-sph: error: {message} (see scc-sph {self.prog.split()[-1] if ' ' in self.prog else ''} --help)".replace("  ", " "), file=sys.stderr)
        sys.exit(2)


def _parser():
    epilog = f"{EXAMPLES}\n\n{EXIT_TABLE}"
    p = _Parser(prog="scc-sph", description="3D incompressible SPH for self-compacting concrete", epilog=epilog,
                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--version", action="version", version=_version())
    sub = p.add_subparsers(dest="command", required=True)
    run = sub.add_parser("run", help="run a scene", epilog=epilog, formatter_class=argparse.RawDescriptionHelpFormatter)
    run.add_argument("scene")
    where = run.add_mutually_exclusive_group(required=True)
    where.add_argument("--out", metavar="DIR", help="output folder: new, empty, or (with --overwrite) holding a run to replace")
    where.add_argument("--resume", metavar="DIR", help="continue the run whose checkpoint is in DIR, to its own end time "
                                                       "(with --set run.* or output.*: extend it)")
    run.add_argument("--overwrite", action="store_true", help="with --out: delete the run DIR holds and start afresh")
    run.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="override a scene key")
    info = sub.add_parser("info", help="particle counts, effects, viscosity, keys in force, memory and time step, without running")
    info.add_argument("scene")
    info.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    sub.add_parser("keys", help="print the scene-key reference table")
    return p


def _warn(sc):
    for line in scene.unused_keys(sc):
        print(f"scc-sph: warning: {line}", file=sys.stderr)


def _info(sc):
    from solver.core.particles import FLUID
    from solver.step.simulation import Simulation, memory_estimate

    estimate = memory_estimate(sc)
    sim = Simulation(sc)
    nf = int((sim.state.kind == FLUID).sum())
    print(f"scene      {sc['scene']['name'] or '(unnamed)'}")
    print(f"particles  {nf} fluid, {len(sim.state) - nf} wall")
    print(f"spacing    r0 = {sim.dx:.6g} m, h = {sim.h:.6g} m")
    print(f"effects    {', '.join(sc['effects']) or '(none)'}")
    if "viscosity" in sc["effects"]:
        v = sc["viscosity"]
        print(f"viscosity  model {v['model']}, solver {v['solver']}" + (f", {v['preconditioner']} preconditioner" if v["solver"] == "implicit" else ""))
    else:
        print("viscosity  none (no \"viscosity\" effect: the material's viscosity keys are not used)")
    print(f"memory     about {estimate.text()}")
    print(f"time step  {sim.estimate_dt():.4g} s at rest")
    print(f"end time   {sc['run']['end_time']:g} s, frames every {sc['output']['every']:g} s")
    print("keys in force (set off their defaults):")
    for line in scene.in_force(sc):
        print(f"  {line}")
    for line in scene.unused_keys(sc):
        print(f"unused     {line}")


def _set_paths(assignments):
    """The key paths that ``--set`` assignments name ("run.end_time=2" -> "run.end_time")."""
    return {a.split("=", 1)[0].strip() for a in assignments}


def main(argv=None):
    args = _parser().parse_args(argv)
    try:
        if args.command == "keys":
            sys.stdout.write(scene.keys_markdown())
            return 0
        sc = scene.load(args.scene, args.set)
        if args.command == "info":
            _info(sc)
            return 0
        from solver.run.runner import EXIT_STATUS, RunFailed, Runner, StopSignals, resumed_scene

        if args.overwrite and args.resume is not None:
            raise scene.SceneError("--overwrite goes with --out (a new run in place of the old); --resume keeps the run")
        out = args.out or args.resume
        if args.resume is not None:
            sc = resumed_scene(sc, args.resume, _set_paths(args.set))
        _warn(sc)
        with StopSignals() as stop:
            try:
                runner = Runner(sc, out, resume=args.resume is not None, overwrite=args.overwrite)
                runner.run(stop)
            except RunFailed as err:
                print(f"scc-sph: run stopped: {err}", file=sys.stderr)
                return EXIT_STATUS["blew-up"]
        if runner.status == "interrupted":
            print(f"scc-sph: interrupted by {stop.received}; continue with --resume {out}", file=sys.stderr)
        return EXIT_STATUS[runner.status]
    except io.CheckpointError as err:
        print(f"scc-sph: error: {err}; the run folder is left as it was", file=sys.stderr)
        return 4
    except (scene.SceneError, io.OutputError) as err:
        print(f"scc-sph: error: {err}", file=sys.stderr)
        return 2
    except OSError as err:  # a write that failed outside the run loop (the first frame on a full disk)
        print(f"scc-sph: error: {err.filename or ''}: {err.strerror or err}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("scc-sph: interrupted; resume with --resume", file=sys.stderr)
        return 130


if __name__ == "__main__":
    os.environ.setdefault("VTK_DEFAULT_OPENGL_WINDOW", "vtkEGLRenderWindow")
    sys.exit(main())
