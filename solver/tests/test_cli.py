"""Tests of the ``scc-sph`` command: bad input, ``--set``, blow-ups, ``--resume``, ``info``/``keys``, readable output.

Every run here is a coarse hydrostatic tank (512 fluid particles, spacing 12.5 mm) or
a small free-falling block, so the file runs in seconds once numba has compiled.
``main()`` is called in-process; only the killed run is a real subprocess.
"""
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import numba
import numpy as np
import pytest

from solver.run import io
from solver import scene
from solver.run.cli import main
from solver.core.particles import FLUID
from solver.run.runner import MODEL_REVISION

REPO = Path(__file__).resolve().parents[2]

TANK = """\
effects = ["gravity"]
[domain]
lo = [-0.05, -0.05, -0.05]
hi = [0.15, 0.15, 0.2]
[resolution]
spacing = 0.0125
[material]
density = 1000.0
[run]
end_time = 0.1
[output]
every = 0.025
[[fluid]]
shape = "box"
lo = [0.0, 0.0, 0.0]
hi = [0.1, 0.1, 0.1]
[[wall]]
shape = "box"
lo = [0.0, 0.0, 0.0]
hi = [0.1, 0.1, 0.15]
mode = "container"
open = ["top"]
"""

FLUID_BLOCK = """\
[[fluid]]
shape = "box"
lo = [0.0, 0.0, 0.0]
hi = [0.1, 0.1, 0.1]
"""
assert FLUID_BLOCK in TANK

# The tank run that gets killed and resumed: 20 steps of 10 ms and 11 frames, so
# that after its second frame it still runs for several seconds (room to kill it).
LONG_TANK = TANK.replace("end_time = 0.1", "end_time = 0.2").replace("every = 0.025", "every = 0.02")

# A block of water with no walls, the domain floor level with its bottom face:
# falling at 50 m/s^2 its lowest particles leave the domain within a few steps.
FALLING_BLOCK = """\
effects = ["gravity"]
[domain]
lo = [-0.05, -0.05, 0.0]
hi = [0.15, 0.15, 0.15]
[resolution]
spacing = 0.0125
[material]
density = 1000.0
[gravity]
acceleration = [0.0, 0.0, -50.0]
[run]
end_time = 0.1
[output]
every = 0.025
""" + FLUID_BLOCK


def write_scene(folder, text=TANK, name="tank.toml"):
    path = Path(folder) / name
    path.write_text(text)
    return path


def cli(capsys, *argv):
    """Run ``scc-sph ARGV`` in-process: (exit status, stdout, stderr)."""
    rc = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return rc, out, err


def error_line(err):
    """The single ``scc-sph: error:`` line of ``err`` (fails unless there is exactly one line)."""
    lines = err.splitlines()
    assert "Traceback" not in err
    assert len(lines) == 1, f"expected one line on stderr, got {len(lines)}:\n{err}"
    assert lines[0].startswith("scc-sph: error: "), lines[0]
    return lines[0]


def tree(folder):
    """Every path under ``folder`` with the bytes of each file: a snapshot to compare."""
    return {p.relative_to(folder): (p.read_bytes() if p.is_file() else None) for p in sorted(Path(folder).rglob("*"))}


def summary(folder):
    return json.loads((Path(folder) / "summary.json").read_text())


def by_pid(arrays):
    """Positions and velocities of a checkpoint, rows in pid order."""
    order = np.argsort(arrays["pid"], kind="stable")
    return arrays["pid"][order], arrays["x"][order], arrays["v"][order]


@pytest.fixture(scope="module")
def uninterrupted(tmp_path_factory):
    """LONG_TANK run to its end in one go: (scene path, output folder)."""
    folder = tmp_path_factory.mktemp("uninterrupted")
    path = write_scene(folder, LONG_TANK)
    out = folder / "A"
    assert main(["run", str(path), "--out", str(out)]) == 0
    return path, out


# --- bad input: one line, exit status 2, nothing written ------------------------------------

def _unwritable(tmp_path):
    blocker = tmp_path / "a-file"
    blocker.write_text("not a folder\n")
    return blocker / "out"


# id: (scene text or None for a missing file, extra arguments, output folder from tmp_path, fragments of the line)
BAD_INPUT = {
    "unknown-key": (TANK.replace("density = 1000.0", "densty = 1000.0"), [], None, ["material.densty", "density", "plastic_viscosity"]),
    "wrong-type": (TANK.replace("density = 1000.0", 'density = "heavy"'), [], None, ["material.density", "'heavy'", "a number"]),
    "negative-viscosity": (TANK.replace("density = 1000.0", "density = 1000.0\nplastic_viscosity = -1"), [], None,
                           ["material.plastic_viscosity", "-1", ">= 0"]),
    "zero-density": (TANK.replace("density = 1000.0", "density = 0"), [], None, ["material.density", "= 0", "> 0"]),
    "no-fluid": (TANK.replace(FLUID_BLOCK, ""), [], None, ["[[fluid]]", "at least one"]),
    "too-few-particles": (TANK.replace("spacing = 0.0125", "spacing = 0.05"), [], None,
                          ["resolution.spacing", "0.05", "fluid particles", "at least"]),
    "unwritable-output": (TANK, [], _unwritable, ["a-file", "cannot be written"]),
    "unknown-effect": (TANK.replace('effects = ["gravity"]', 'effects = ["gravty"]'), [], None, ["effects[0]", "'gravty'", '"gravity"']),
    "set-without-equals": (TANK, ["--set", "material.density"], None, ["--set", "material.density", "section.key=value"]),
    "set-below-a-number": (TANK, ["--set", "material.density.value=1"], None, ["material.density"]),
    "set-fluid-not-a-table": (TANK, ["--set", "fluid=[1]"], None, ["fluid"]),
    "friction-without-viscosity": (TANK.replace('effects = ["gravity"]', 'effects = ["gravity", "friction"]')
                                   .replace('open = ["top"]', 'open = ["top"]\ncondition = "friction"'), [], None,
                                   ["wall[0].condition", '"friction"', '"viscosity" effect']),
    "periodic-too-short": (TANK, ["--set", "domain.periodic=[true, false, false]", "--set", "domain.hi=[0.03, 0.15, 0.2]"], None,
                           ["domain.periodic[0]", "0.08 m long along x", "three kernel supports"]),
    "missing-scene-file": (None, [], None, ["nope.toml", "does not exist"]),
    "invalid-toml": (TANK.replace("density = 1000.0", "density = = 1000.0"), [], None, ["tank.toml", "not valid TOML", "line 8"]),
}


@pytest.mark.parametrize("case", BAD_INPUT, ids=list(BAD_INPUT))
def test_bad_input_gives_one_error_line_exit_2_and_writes_nothing(case, tmp_path, capsys):
    text, extra, out_of, fragments = BAD_INPUT[case]
    path = write_scene(tmp_path, text) if text is not None else tmp_path / "nope.toml"
    out = out_of(tmp_path) if out_of else tmp_path / "out"
    before = tree(tmp_path)

    rc, _, err = cli(capsys, "run", path, "--out", out, *extra)

    assert rc == 2
    line = error_line(err)
    for fragment in fragments:
        assert fragment in line, f"{fragment!r} not in {line!r}"
    assert not out.exists()
    assert tree(tmp_path) == before


def test_info_with_bad_input_gives_one_error_line_exit_2(tmp_path, capsys):
    path = write_scene(tmp_path)

    rc, out, err = cli(capsys, "info", path, "--set", "material.plastic_viscosity=-1")

    assert rc == 2
    assert out == ""
    assert "material.plastic_viscosity = -1" in error_line(err)


# --- --set -------------------------------------------------------------------------------

def test_set_zero_density_gives_the_same_error_as_the_file(tmp_path, capsys):
    edited = write_scene(tmp_path, TANK.replace("density = 1000.0", "density = 0"), "edited.toml")
    plain = write_scene(tmp_path, TANK, "plain.toml")

    rc_file, _, err_file = cli(capsys, "run", edited, "--out", tmp_path / "out")
    rc_set, _, err_set = cli(capsys, "run", plain, "--out", tmp_path / "out", "--set", "material.density=0")

    assert rc_file == rc_set == 2
    assert error_line(err_set) == error_line(err_file)
    assert "material.density = 0" in error_line(err_set)
    assert not (tmp_path / "out").exists()


def test_set_end_time_changes_the_run(tmp_path, capsys):
    path = write_scene(tmp_path)  # end_time = 0.1 s in the file
    out = tmp_path / "out"

    rc, _, err = cli(capsys, "run", path, "--out", out, "--set", "run.end_time=0.02")

    assert (rc, err) == (0, "")
    s = summary(out)
    assert s["status"] == "finished"
    assert s["scene"]["run"]["end_time"] == 0.02
    assert s["time_s"] == pytest.approx(0.02, abs=1e-12)
    assert io.VTKHDFSeries(out / "particles.vtkhdf").times() == pytest.approx([0.0, 0.02], abs=1e-12)


# --- blow-ups: exit 3, a diagnosis, the last good checkpoint kept ------------------------------

def test_time_step_below_minimum_stops_with_diagnosis_and_keeps_first_checkpoint(tmp_path, capsys):
    path = write_scene(tmp_path)
    out = tmp_path / "out"

    rc, _, err = cli(capsys, "run", path, "--out", out, "--set", "timestep.min=1.0")

    assert rc == 3
    lines = err.splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith("scc-sph: run stopped: ")
    assert "timestep.min" in lines[0]
    assert "checkpoint.npz" in lines[0]
    _, meta = io.load_checkpoint(out / "checkpoint.npz")
    assert meta["time_s"] == 0.0
    assert meta["frames"] == 1
    s = summary(out)
    assert s["status"] == "blew-up"
    assert s["diagnosis"] and "timestep.min" in s["diagnosis"]
    assert io.VTKHDFSeries(out / "particles.vtkhdf").times() == [0.0]


def test_particle_leaving_the_domain_is_named_and_last_good_checkpoint_kept(tmp_path, capsys):
    path = write_scene(tmp_path, FALLING_BLOCK, "falling.toml")
    out = tmp_path / "out"

    rc, _, err = cli(capsys, "run", path, "--out", out)

    assert rc == 3
    lines = err.splitlines()
    assert len(lines) == 1, err
    left = re.search(r"fluid particle (\d+) left the domain at t = (\S+) s.*x = \[([^\]]*)\]", lines[0])
    assert left, lines[0]
    pid, t_out, x = int(left[1]), float(left[2]), [float(c) for c in left[3].split(",")]
    assert x[2] < 0.0  # below domain.lo[2]: the named particle is really outside
    s = summary(out)
    assert s["status"] == "blew-up"
    assert f"fluid particle {pid} left the domain" in s["diagnosis"]
    assert 0 <= pid < s["particles"]["fluid"]  # fluid pids come first
    arrays, meta = io.load_checkpoint(out / "checkpoint.npz")
    assert meta["time_s"] == s["diagnostics"][-1]["time_s"] < t_out
    assert np.all(arrays["x"] >= [-0.05, -0.05, 0.0]) and np.all(arrays["x"] <= [0.15, 0.15, 0.15])


# --- --resume ------------------------------------------------------------------------------

def test_resume_after_kill_ends_where_an_uninterrupted_run_ends(uninterrupted, tmp_path, capsys):
    path, a = uninterrupted
    b = tmp_path / "B"
    log = (tmp_path / "B.log").open("w")
    proc = subprocess.Popen([sys.executable, "-m", "solver.run.cli", "run", str(path), "--out", str(b)],
                            cwd=REPO, stdout=log, stderr=subprocess.STDOUT)
    try:
        deadline = time.monotonic() + 300
        while True:
            assert proc.poll() is None, f"the run ended (status {proc.returncode}) before it could be killed; make LONG_TANK longer"
            assert time.monotonic() < deadline, "no second frame after 300 s"
            try:
                if len(summary(b)["diagnostics"]) >= 2:
                    break
            except (FileNotFoundError, json.JSONDecodeError):
                pass
            time.sleep(0.01)
        proc.send_signal(signal.SIGKILL)
        proc.wait(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
        log.close()
    assert proc.returncode == -signal.SIGKILL, "the run finished before the kill; make LONG_TANK longer"
    assert summary(b)["status"] == "running"
    _, killed_meta = io.load_checkpoint(b / "checkpoint.npz")
    assert 0.0 < killed_meta["time_s"] < 0.2  # killed mid-run, after its second frame

    rc, _, err = cli(capsys, "run", path, "--resume", b)

    assert (rc, err) == (0, "")
    pid_a, x_a, v_a = by_pid(io.load_checkpoint(a / "checkpoint.npz")[0])
    pid_b, x_b, v_b = by_pid(io.load_checkpoint(b / "checkpoint.npz")[0])
    assert np.array_equal(pid_a, pid_b)
    np.testing.assert_allclose(x_b, x_a, rtol=0, atol=1e-10)
    np.testing.assert_allclose(v_b, v_a, rtol=0, atol=1e-10)
    series_a, series_b = io.VTKHDFSeries(a / "particles.vtkhdf"), io.VTKHDFSeries(b / "particles.vtkhdf")
    assert series_b.n_steps == series_a.n_steps == 11
    np.testing.assert_allclose(series_b.times(), series_a.times(), rtol=0, atol=1e-12)
    sa, sb = summary(a), summary(b)
    assert sb["status"] == "finished"
    assert sb["time_s"] == pytest.approx(sa["time_s"], abs=1e-12)
    assert sb["steps"] == sa["steps"]
    assert len(sb["diagnostics"]) == len(sa["diagnostics"])
    # each frame's cost: the same steps to it as uninterrupted, and a wall time that never runs back across the kill
    assert [d["step"] for d in sb["diagnostics"]] == [d["step"] for d in sa["diagnostics"]]
    assert np.all(np.diff([d["wall_time_s"] for d in sb["diagnostics"]]) >= 0)


def test_resume_with_a_later_end_time_extends_a_finished_run_to_where_the_longer_run_ends(uninterrupted, tmp_path, capsys):
    path, a = uninterrupted
    b = tmp_path / "B"
    assert cli(capsys, "run", path, "--out", b, "--set", "run.end_time=0.1")[0] == 0
    assert summary(b)["status"] == "finished" and summary(b)["time_s"] == pytest.approx(0.1, abs=1e-12)
    (b / "walls.vtkhdf").unlink()  # as a run from before the still walls had a file of their own

    rc, _, err = cli(capsys, "run", path, "--resume", b, "--set", "run.end_time=0.2")  # the file's: 0.2 s

    assert (rc, err) == (0, "")
    _, x_a, v_a = by_pid(io.load_checkpoint(a / "checkpoint.npz")[0])
    _, x_b, v_b = by_pid(io.load_checkpoint(b / "checkpoint.npz")[0])
    np.testing.assert_allclose(x_b, x_a, rtol=0, atol=1e-10)
    np.testing.assert_allclose(v_b, v_a, rtol=0, atol=1e-10)
    times_a, times_b = (io.VTKHDFSeries(f / "particles.vtkhdf").times() for f in (a, b))
    np.testing.assert_allclose(times_b, times_a, rtol=0, atol=1e-12)
    assert summary(b)["steps"] == summary(a)["steps"]
    (_, walls_a, _), (_, walls_b, _) = (io.VTKHDFSeries(f / "walls.vtkhdf").read(0) for f in (a, b))
    np.testing.assert_array_equal(walls_b, walls_a)  # written again on the resume
    # where each part ran: one segment uninterrupted, two extended, the second from the first's end, on this process's threads
    short = summary(b)["segments"]
    assert len(summary(a)["segments"]) == 1 and len(short) == 2
    assert short[0]["from_step"] == 0 and short[1]["from_time_s"] == pytest.approx(0.1, abs=1e-12)
    assert 0 < short[1]["from_step"] < summary(b)["steps"] and short[1]["from_wall_time_s"] > 0
    assert short[1]["threads"] == numba.get_num_threads() and short[1]["cpus"] == os.cpu_count()


def test_resume_with_a_new_frame_interval_writes_the_new_frames_on_its_multiples(tmp_path, capsys):
    path = write_scene(tmp_path, LONG_TANK)  # frames every 0.02 s
    b = tmp_path / "B"
    assert cli(capsys, "run", path, "--out", b, "--set", "run.end_time=0.1")[0] == 0

    rc, _, err = cli(capsys, "run", path, "--resume", b, "--set", "output.every=0.05", "--set", "run.end_time=0.2")

    assert (rc, err) == (0, "")
    times = io.VTKHDFSeries(b / "particles.vtkhdf").times()
    np.testing.assert_allclose(times, [0.0, 0.02, 0.04, 0.06, 0.08, 0.1, 0.15, 0.2], rtol=0, atol=1e-12)
    assert summary(b)["status"] == "finished"


def _drop_from_checkpoint(folder, section, name):
    """The checkpoint as older code would have written it, without the key section.name."""
    arrays, meta = io.load_checkpoint(folder / "checkpoint.npz")
    del meta["scene"][section][name]
    io.save_checkpoint(folder / "checkpoint.npz", arrays, meta)


def test_resume_accepts_a_key_added_since_the_checkpoint_at_its_default_only(uninterrupted, tmp_path, capsys):
    path, a = uninterrupted
    for folder in ("B", "C"):
        shutil.copytree(a, tmp_path / folder)
        _drop_from_checkpoint(tmp_path / folder, "projection", "surface_threshold")

    rc, _, err = cli(capsys, "run", path, "--resume", tmp_path / "B")  # the default, 0.8: the old behaviour
    assert (rc, err) == (0, "")

    rc, _, err = cli(capsys, "run", path, "--resume", tmp_path / "C", "--set", "projection.surface_threshold=0.7")
    assert rc == 2
    assert "projection.surface_threshold" in error_line(err)


def test_resume_from_folder_without_checkpoint_gives_exit_2(tmp_path, capsys):
    path = write_scene(tmp_path)
    empty = tmp_path / "empty"
    empty.mkdir()

    rc, _, err = cli(capsys, "run", path, "--resume", empty)

    assert rc == 2
    line = error_line(err)
    assert "--resume" in line and str(empty) in line and "checkpoint.npz" in line
    assert list(empty.iterdir()) == []


def test_resume_from_missing_folder_gives_exit_2_and_creates_nothing(tmp_path, capsys):
    path = write_scene(tmp_path)
    missing = tmp_path / "missing"

    rc, _, err = cli(capsys, "run", path, "--resume", missing)

    assert rc == 2
    assert "checkpoint.npz" in error_line(err)
    assert not missing.exists()


def test_resume_with_changed_scene_names_the_key_and_changes_nothing(uninterrupted, tmp_path, capsys):
    path, a = uninterrupted
    b = tmp_path / "B"
    shutil.copytree(a, b)
    before = tree(b)

    rc, _, err = cli(capsys, "run", path, "--resume", b, "--set", "material.density=1001")

    assert rc == 2
    line = error_line(err)
    assert "material.density" in line and "1001" in line and "run and output" in line
    assert tree(b) == before


def test_resume_of_another_model_revision_names_both_exits_4_and_changes_nothing(uninterrupted, tmp_path, capsys):
    path, a = uninterrupted
    b = tmp_path / "B"
    shutil.copytree(a, b)
    arrays, meta = io.load_checkpoint(b / "checkpoint.npz")
    meta["model_revision"] = "an older model"
    io.save_checkpoint(b / "checkpoint.npz", arrays, meta)
    before = tree(b)

    rc, _, err = cli(capsys, "run", path, "--resume", b)

    assert rc == 4  # a foreign checkpoint
    line = error_line(err)
    assert "an older model" in line and MODEL_REVISION in line and "afresh" in line
    assert tree(b) == before


# --- info, keys ----------------------------------------------------------------------------

def test_info_prints_particle_counts_and_time_step(uninterrupted, capsys):
    path, a = uninterrupted

    rc, out, err = cli(capsys, "info", path)

    assert (rc, err) == (0, "")
    counts = re.search(r"(\d+) fluid, (\d+) wall", out)
    assert counts, out
    assert {"fluid": int(counts[1]), "wall": int(counts[2])} == summary(a)["particles"]
    dt = re.search(r"time step\s+(\S+) s", out)
    assert dt, out
    assert 0.0 < float(dt[1]) <= 0.01  # timestep.max


def test_keys_lists_every_declared_key(capsys):
    rc, out, err = cli(capsys, "keys")

    assert (rc, err) == (0, "")
    for key in scene.all_keys():
        assert f"| `{key.path}` |" in out


def test_keys_equals_committed_reference(capsys):
    reference = REPO / "docs" / "scene-keys.md"
    if not reference.exists():
        pytest.skip("docs/scene-keys.md is not committed yet (make docs generates it)")

    rc, out, _ = cli(capsys, "keys")

    assert rc == 0
    assert out == reference.read_text()


# --- output readable -----------------------------------------------------------------------

def test_pyvista_reads_the_series_and_the_still_walls_with_every_particle(uninterrupted):
    # the tank does not move: its particles are in walls.vtkhdf, once, and each frame holds the fluid
    pyvista = pytest.importorskip("pyvista")
    _, a = uninterrupted
    counts = summary(a)["particles"]

    frame, walls = pyvista.read(a / "particles.vtkhdf"), pyvista.read(a / "walls.vtkhdf")

    assert (frame.n_points, walls.n_points) == (counts["fluid"], counts["wall"]) == (512, 2972)
    assert (frame["kind"] == FLUID).all() and (walls["kind"] != FLUID).all()
    assert sorted(np.concatenate([frame["pid"], walls["pid"]])) == list(range(512 + 2972))
