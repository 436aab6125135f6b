"""The ``scc-sph`` command: run a scene, inspect it, list its keys.

  scc-sph run SCENE.toml --out DIR [--set section.key=value ...]
  scc-sph run SCENE.toml --resume DIR        continue a killed run in DIR
  scc-sph run SCENE.toml --resume DIR --set run.end_time=T
                                              extend a run (only run.* and output.* may change)
  scc-sph info SCENE.toml [--set ...]         counts, effects, time step; no run
  scc-sph keys                                the scene-key reference (Markdown)

A user mistake (bad key or value, missing file, unwritable folder) prints one
line ``scc-sph: error: ...`` and exits with status 2; a run that blows up prints
its diagnosis and exits with status 3, its last good checkpoint kept.
"""
import argparse
import os
import sys

from . import io, scene


class _Parser(argparse.ArgumentParser):
    """argparse, but a usage mistake is one ``scc-sph: error:`` line like every other."""

    def error(self, message):
        print(f"scc-sph: error: {message} (see scc-sph {self.prog.split()[-1] if ' ' in self.prog else ''} --help)".replace("  ", " "), file=sys.stderr)
        sys.exit(2)


def _parser():
    p = _Parser(prog="scc-sph", description="3D incompressible SPH for self-compacting concrete")
    sub = p.add_subparsers(dest="command", required=True)
    run = sub.add_parser("run", help="run a scene")
    run.add_argument("scene")
    where = run.add_mutually_exclusive_group(required=True)
    where.add_argument("--out", help="output folder")
    where.add_argument("--resume", metavar="DIR", help="continue the run whose checkpoint is in DIR (with --set run.* or output.*: extend it)")
    run.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="override a scene key")
    info = sub.add_parser("info", help="particle counts, effects and time step, without running")
    info.add_argument("scene")
    info.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    sub.add_parser("keys", help="print the scene-key reference table")
    return p


def _info(sc):
    from .particles import FLUID
    from .simulation import Simulation

    sim = Simulation(sc)
    nf = int((sim.state.kind == FLUID).sum())
    print(f"scene      {sc['scene']['name'] or '(unnamed)'}")
    print(f"particles  {nf} fluid, {len(sim.state) - nf} wall")
    print(f"spacing    r0 = {sim.dx:.6g} m, h = {sim.h:.6g} m")
    print(f"effects    {', '.join(sc['effects']) or '(none)'}")
    print(f"time step  {sim.estimate_dt():.4g} s at rest")
    print(f"end time   {sc['run']['end_time']:g} s, frames every {sc['output']['every']:g} s")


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
        from .run import RunFailed, Runner

        out = args.out or args.resume
        try:
            Runner(sc, out, resume=args.resume is not None).run()
        except RunFailed as err:
            print(f"scc-sph: run stopped: {err}", file=sys.stderr)
            return 3
        return 0
    except (scene.SceneError, io.OutputError) as err:
        print(f"scc-sph: error: {err}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("scc-sph: interrupted; resume with --resume", file=sys.stderr)
        return 130


if __name__ == "__main__":
    os.environ.setdefault("VTK_DEFAULT_OPENGL_WINDOW", "vtkEGLRenderWindow")
    sys.exit(main())
