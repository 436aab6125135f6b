"""Nothing lost, nothing silently ignored: the run folder under user mistakes, kills and corruption.

One table of bad inputs (the command, its exit status, words its one line must hold, no traceback, the run
folder unchanged), the end of a run by each way it can end (finished, interrupted, output folder failing), the
keys a run does not use, and a fault-injection loop: a small run killed at random moments by SIGINT, SIGTERM or
SIGKILL and resumed each time, whose frames must equal an uninterrupted run's. The loop kills ``SCC_FAULT_KILLS``
times (3 here; ``make reliability`` runs 20 and writes reports/reliability.md from ``SCC_RELIABILITY_PAGE``),
drawn with the seed ``SCC_FAULT_SEED``.

Every run is a coarse tank of water (512 fluid particles, spacing 12.5 mm, 10 ms steps), so each takes about a
second once numba has compiled; the killed runs are subprocesses, the others run in-process.
"""
import errno
import json
import os
import random
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from solver.run import io
from solver import scene
from solver.run.cli import main
from solver.tests.test_cli import TANK as CLI_TANK

REPO = Path(__file__).resolve().parents[2]

# test_cli.py's tank, run to 0.3 s with a frame every 0.02 s
TANK = CLI_TANK.replace("end_time = 0.1", "end_time = 0.3").replace("every = 0.025", "every = 0.02")
FRAMES = 16  # 0, 0.02, ..., 0.3 s
# The tank killed again and again: 2.5 ms steps, 80 of them and 11 frames to 0.2 s, a few seconds of stepping, so
# that a kill a fraction of a second into the run loop lands at a random point of it twenty times over; the few
# kills of the test suite take half of it (40 steps, 6 frames to 0.1 s).
FAULT_TANK = TANK + "[timestep]\nmax = 0.0025\n"
SHORT = "run.end_time=0.04"  # a finished run of 3 frames, to make mistakes on


def write_scene(folder, text=TANK, name="tank.toml"):
    path = Path(folder) / name
    path.write_text(text)
    return path


def cli(capsys, *argv):
    rc = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return rc, out, err


def tree(folder):
    """Every path under ``folder`` with its bytes (None for a folder): a snapshot to compare."""
    folder = Path(folder)
    if not folder.exists():
        return None
    return {p.relative_to(folder): (p.read_bytes() if p.is_file() else None) for p in sorted(folder.rglob("*"))}


def summary(folder):
    return json.loads((Path(folder) / "summary.json").read_text())


def temporaries(folder):
    return sorted(p.name for p in Path(folder).iterdir() if p.name.endswith(".tmp"))


def by_pid(arrays):
    order = np.argsort(arrays["pid"], kind="stable")
    return arrays["pid"][order], arrays["x"][order], arrays["v"][order]


def assert_same_run(a, b):
    """The runs in folders a and b hold the same frames and end in the same state (to round-off)."""
    pid_a, x_a, v_a = by_pid(io.load_checkpoint(a / "checkpoint.npz")[0])
    pid_b, x_b, v_b = by_pid(io.load_checkpoint(b / "checkpoint.npz")[0])
    assert np.array_equal(pid_a, pid_b)
    np.testing.assert_allclose(x_b, x_a, rtol=0, atol=1e-10)
    np.testing.assert_allclose(v_b, v_a, rtol=0, atol=1e-10)
    sa, sb = io.VTKHDFSeries(a / "particles.vtkhdf"), io.VTKHDFSeries(b / "particles.vtkhdf")
    times = sb.times()
    assert len(times) == sa.n_steps  # every frame once
    assert np.all(np.diff(times) > 0)  # strictly increasing
    np.testing.assert_allclose(times, sa.times(), rtol=0, atol=1e-12)
    for k in (1, len(times) // 2, -1):
        (_, pa, da), (_, pb, db) = sa.read(k), sb.read(k)
        np.testing.assert_allclose(pb, pa, rtol=0, atol=1e-10)
        assert np.array_equal(da["pid"], db["pid"])
    assert summary(b)["status"] == "finished" and summary(b)["steps"] == summary(a)["steps"]


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    """TANK run to its end in one go, and a short finished run: (scene path, full run folder, short run folder)."""
    folder = tmp_path_factory.mktemp("reference")
    path = write_scene(folder)
    assert main(["run", str(path), "--out", str(folder / "full")]) == 0
    assert main(["run", str(path), "--out", str(folder / "short"), "--set", SHORT]) == 0
    return path, folder / "full", folder / "short"


# --- bad input: one line, the table's exit status, the folder as it was ------------------------------------------

def _flip_a_byte(checkpoint):
    data = bytearray(checkpoint.read_bytes())
    data[len(data) // 2] ^= 0x40  # inside the position array: the zip's CRC no longer matches
    checkpoint.write_bytes(bytes(data))


def _foreign_npz(checkpoint):
    with open(checkpoint, "wb") as fh:
        np.savez(fh, x=np.zeros(3))


def _not_utf8(path):
    path.write_bytes(TANK.replace("tank", "t\xe2nk").encode("latin-1").replace(b'[domain]', b'# caf\xe9\n[domain]'))


def _under_a_file(tmp):
    (tmp / "a-file").write_text("x\n")
    return tmp / "a-file" / "tank.toml"


# id: (how the folder to run into is made, the arguments after "run", exit status, words the line must hold).
# The folder is a copy of the short finished run ("run") or a new path ("new"); SCENE, DIR stand for the scene
# file and the folder; a callable of the checkpoint spoils it first.
BAD = {
    "out-onto-a-run": ("run", ["SCENE", "--out", "DIR"], 2, ["holds a run", "--resume", "--overwrite"]),
    "out-onto-a-run-with-set": ("run", ["SCENE", "--out", "DIR", "--set", "run.end_time=0.1"], 2, ["--resume", "--overwrite"]),
    "out-is-a-file": ("file", ["SCENE", "--out", "DIR"], 2, ["is a file, not a folder"]),
    "overwrite-with-resume": ("run", ["SCENE", "--resume", "DIR", "--overwrite"], 2, ["--overwrite", "--out"]),
    "resume-end-before-state": ("run", ["SCENE", "--resume", "DIR", "--set", "run.end_time=0.01"], 2,
                                ["run.end_time = 0.01", "t = 0.04 s", "at least"]),
    "checkpoint-truncated": ("run", ["SCENE", "--resume", "DIR"], 4, ["checkpoint", "cannot be read", "left as it was"]),
    "checkpoint-empty": ("run", ["SCENE", "--resume", "DIR"], 4, ["checkpoint", "cannot be read"]),
    "checkpoint-bit-flipped": ("run", ["SCENE", "--resume", "DIR"], 4, ["checkpoint", "cannot be read"]),
    "checkpoint-foreign": ("run", ["SCENE", "--resume", "DIR"], 4, ["not a scc-sph checkpoint"]),
    "series-missing": ("run", ["SCENE", "--resume", "DIR"], 4, ["particles.vtkhdf", "0 frames"]),
    "resume-before-first-checkpoint": ("run", ["SCENE", "--resume", "DIR"], 2, ["no checkpoint.npz", "--overwrite"]),
    "scene-is-a-folder": ("new", ["FOLDER", "--out", "DIR"], 2, ["is a folder"]),
    "scene-not-utf8": ("new", ["LATIN1", "--out", "DIR"], 2, ["not UTF-8", "byte"]),
    "scene-under-a-file": ("new", ["UNDERFILE", "--out", "DIR"], 2, ["cannot be read", "Not a directory"]),
    "particles-1e9": ("new", ["SCENE", "--out", "DIR", "--set", "resolution.particles=1e9"], 2,
                      ["resolution.particles = 1000000000", "GiB", "allowed here: at most"]),
    "spacing-too-fine": ("new", ["SCENE", "--out", "DIR", "--set", "resolution.spacing=1e-5"], 2,
                         ["resolution.spacing = 1e-05", "allowed here: at least"]),
    "particles-not-whole": ("new", ["SCENE", "--out", "DIR", "--set", "resolution.particles=1.5"], 2,
                            ["resolution.particles = 1.5", "an integer"]),
    "fluid-outside": ("new", ["SCENE", "--out", "DIR", "--set", "fluid.0.lo=[1.0, 1.0, 1.0]", "--set", "fluid.0.hi=[1.1, 1.1, 1.1]"],
                      2, ["fluid[0] lies outside the domain", "x from 1 to 1.1", "domain.hi[0] = 0.15"]),
    "unknown-flag": ("new", ["SCENE", "--out", "DIR", "--overwirte"], 2, ["--overwirte"]),
}
SPOIL = {
    "checkpoint-truncated": lambda c: c.write_bytes(c.read_bytes()[: c.stat().st_size // 3]),
    "checkpoint-empty": lambda c: c.write_bytes(b""),
    "checkpoint-bit-flipped": _flip_a_byte,
    "checkpoint-foreign": _foreign_npz,
    "series-missing": lambda c: (c.parent / "particles.vtkhdf").unlink(),
    "resume-before-first-checkpoint": lambda c: c.unlink(),
}


@pytest.mark.parametrize("case", BAD, ids=list(BAD))
def test_bad_input_gives_one_line_its_exit_status_and_leaves_the_folder(case, reference, tmp_path, capsys):
    path, _, short = reference
    made, argv, status, words = BAD[case]
    out = tmp_path / "out"
    if made == "run":
        shutil.copytree(short, out)
        if case in SPOIL:
            SPOIL[case](out / "checkpoint.npz")
    elif made == "file":
        out.write_text("not a folder\n")
    latin = tmp_path / "latin1.toml"
    _not_utf8(latin)
    stand_in = {"SCENE": path, "DIR": out, "FOLDER": tmp_path, "LATIN1": latin, "UNDERFILE": _under_a_file(tmp_path)}
    before = tree(out)

    try:
        rc, _, err = cli(capsys, "run", *[stand_in.get(a, a) for a in argv])
    except SystemExit as exit_:  # argparse's own mistakes
        rc, err = exit_.code, capsys.readouterr().err

    assert rc == status, err
    assert "Traceback" not in err
    lines = err.splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith("scc-sph: error: "), lines[0]
    for word in words:
        assert word in lines[0], f"{word!r} not in {lines[0]!r}"
    assert tree(out) == before


@pytest.mark.skipif(os.geteuid() == 0, reason="root reads any file")
def test_unreadable_scene_gives_one_line_exit_2(tmp_path, capsys):
    path = write_scene(tmp_path)
    path.chmod(0)
    rc, _, err = cli(capsys, "run", path, "--out", tmp_path / "out")
    assert rc == 2 and "cannot be read" in err and len(err.splitlines()) == 1


# --- what a run keeps and says -------------------------------------------------------------------------------

def test_overwrite_replaces_a_run_and_cleans_its_temporaries(reference, tmp_path, capsys):
    path, full, short = reference
    out = tmp_path / "out"
    shutil.copytree(full, out)
    (out / f".particles.vtkhdf.{'a' * 32}.tmp").write_bytes(b"left by a kill")
    (out / "notes.txt").write_text("mine\n")

    rc, _, err = cli(capsys, "run", path, "--out", out, "--overwrite", "--set", SHORT)

    assert (rc, err) == (0, "")
    assert io.VTKHDFSeries(out / "particles.vtkhdf").n_steps == 3
    assert summary(out)["status"] == "finished" and summary(out)["exit_status"] == 0
    assert temporaries(out) == []
    assert (out / "notes.txt").read_text() == "mine\n"
    assert summary(out)["files"] == {"series": "particles.vtkhdf", "checkpoint": "checkpoint.npz", "walls": "walls.vtkhdf"}


def test_resume_goes_on_to_the_interrupted_runs_own_end_time_and_cleans_temporaries(reference, tmp_path, capsys):
    path, full, short = reference
    out = tmp_path / "out"
    shutil.copytree(short, out)
    # a run started to 0.3 s and stopped at 0.04 s; the scene file now says 0.5 s
    arrays, meta = io.load_checkpoint(out / "checkpoint.npz")
    meta["scene"]["run"]["end_time"] = 0.3
    io.save_checkpoint(out / "checkpoint.npz", arrays, meta)
    for target in ("particles.vtkhdf", "checkpoint.npz", "summary.json"):
        (out / f".{target}.{os.urandom(16).hex()}.tmp").write_bytes(b"left by a kill")
    (out / ".other.tmp").write_bytes(b"not ours")
    edited = write_scene(tmp_path, TANK.replace("end_time = 0.3", "end_time = 0.5"), "edited.toml")

    rc, stdout, err = cli(capsys, "run", edited, "--resume", out)

    assert (rc, err) == (0, "")
    assert summary(out)["time_s"] == pytest.approx(0.3, abs=1e-12)  # its own end time, not the file's 0.5 s
    assert_same_run(full, out)
    assert temporaries(out) == [".other.tmp"]


def test_unused_keys_are_warned_before_the_run_recorded_and_shown_by_info(reference, tmp_path, capsys):
    path, _, _ = reference
    bingham_less = write_scene(tmp_path, TANK.replace("density = 1000.0", "density = 1000.0\nyield_stress = 1e5")
                               .replace('effects = ["gravity"]', 'effects = ["gravity", "viscosity"]'), "newtonian.toml")
    out = tmp_path / "out"

    rc, _, err = cli(capsys, "run", bingham_less, "--out", out, "--set", SHORT)

    assert rc == 0
    assert err.splitlines() == ['scc-sph: warning: material.yield_stress = 100000.0 has no effect: viscosity.model = "newtonian" '
                                '(mu = eta) has no yield stress; set viscosity.model = "bingham" or "herschel-bulkley"']
    assert summary(out)["warnings"] == [err.splitlines()[0].removeprefix("scc-sph: warning: ")]

    rc, stdout, err = cli(capsys, "info", bingham_less)
    assert rc == 0 and err == ""
    assert "viscosity  model newtonian, solver explicit" in stdout
    assert "material.yield_stress = 100000.0" in stdout and "unused     material.yield_stress" in stdout
    assert "memory     about" in stdout


@pytest.mark.parametrize("text, key", [
    (TANK.replace("density = 1000.0", "density = 1000.0\nplastic_viscosity = 20.0"), "material.plastic_viscosity"),
    (TANK + "[fibres]\nvolume_fraction = 0.01\n", "fibres.volume_fraction"),
    (TANK.replace('effects = ["gravity"]', 'effects = ["gravity", "viscosity"]') + '[viscosity]\npreconditioner = "jacobi"\n',
     "viscosity.preconditioner"),
    (TANK.replace('open = ["top"]', 'open = ["top"]\nfriction_coefficient = 5.0'), "wall[0].friction_coefficient"),
    (TANK.replace("hi = [0.1, 0.1, 0.1]", "hi = [0.1, 0.1, 0.5]"), "fluid[0] reaches outside the domain along z"),
], ids=["no-viscosity-effect", "undeclared-effect-table", "explicit-solver", "friction-off", "fluid-partly-outside"])
def test_a_key_of_no_effect_is_named(text, key, tmp_path):
    warnings = scene.unused_keys(scene.load(write_scene(tmp_path, text)))
    assert len(warnings) == 1 and warnings[0].startswith(key), warnings


def test_shipped_scenes_use_every_key_they_set():
    for path in sorted((REPO / "validation" / "scenes").glob("*.toml")):
        assert scene.unused_keys(scene.load(path)) == [], path.name


def test_set_particles_replaces_the_files_spacing(reference, capsys):
    path, _, _ = reference
    rc, stdout, err = cli(capsys, "info", path, "--set", "resolution.particles=1e3")
    assert (rc, err) == (0, "")
    assert "resolution.particles = 1000" in stdout and "resolution.spacing" not in stdout


def test_help_and_version(capsys):
    for argv in (["--help"], ["run", "--help"]):
        with pytest.raises(SystemExit) as exit_:
            main(argv)
        assert exit_.value.code == 0
        text = capsys.readouterr().out
        assert "examples:" in text and "--resume" in text
        for status in ("0 ", "2 ", "3 ", "4 ", "130 "):
            assert f"\n  {status}" in text
    with pytest.raises(SystemExit):
        main(["--version"])
    assert capsys.readouterr().out.startswith("scc-sph ")


def test_output_folder_failing_mid_run_gives_one_line_exit_2_and_a_resumable_run(reference, tmp_path, capsys, monkeypatch):
    path, full, _ = reference
    out = tmp_path / "out"
    save, calls = io.save_checkpoint, []

    def disk_full_at_the_fourth(*args):
        calls.append(1)
        if len(calls) == 4:
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC), str(args[0]))
        save(*args)

    monkeypatch.setattr(io, "save_checkpoint", disk_full_at_the_fourth)
    rc, _, err = cli(capsys, "run", path, "--out", out)
    monkeypatch.setattr(io, "save_checkpoint", save)

    assert rc == 2
    assert len(err.splitlines()) == 1 and "Traceback" not in err
    assert "could not be written" in err and "No space left" in err and "t = 0.04 s" in err and "--resume" in err
    assert summary(out)["status"] == "output-failed" and summary(out)["exit_status"] == 2
    assert cli(capsys, "run", path, "--resume", out)[0] == 0
    assert_same_run(full, out)


# --- fault injection: kills at random moments, each followed by --resume -----------------------------------------

def _start(path, out, resume, overwrite):
    argv = [sys.executable, "-m", "solver.run.cli", "run", str(path), "--resume" if resume else "--out", str(out)]
    return subprocess.Popen(argv + (["--overwrite"] if overwrite else []), cwd=REPO, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)


def _frames_written(out):
    try:
        return len(summary(out)["diagnostics"])
    except (FileNotFoundError, json.JSONDecodeError, KeyError):
        return 0


def test_kills_at_random_moments_then_resume_give_the_uninterrupted_frames(tmp_path):
    kills = int(os.environ.get("SCC_FAULT_KILLS", "3"))
    end = 0.1 if kills <= 3 else 0.2
    path = write_scene(tmp_path, FAULT_TANK.replace("end_time = 0.3", f"end_time = {end}"), "fault.toml")
    full = tmp_path / "uninterrupted"
    assert main(["run", str(path), "--out", str(full)]) == 0
    rng = random.Random(int(os.environ.get("SCC_FAULT_SEED", "48")))
    out = tmp_path / "killed"
    record = []
    while len(record) < kills:
        how = rng.choice(["SIGINT", "SIGTERM", "SIGKILL"])
        resume = (out / "checkpoint.npz").exists()
        proc = _start(path, out, resume, overwrite=not resume and out.exists())
        if how == "SIGKILL" and rng.random() < 0.3:  # any moment: start-up, the resume's cut of the series
            time.sleep(rng.uniform(0.0, 2.5))
        else:  # a moment of the run loop, which prints its first progress line at its first step (a SIGINT in
            # the interpreter's start-up, before scc-sph runs, would test Python, not the run)
            proc.stdout.readline()
            time.sleep(rng.uniform(0.0, 0.3))
        if proc.poll() is not None:  # ended before the kill: the run is through
            assert proc.returncode == 0, proc.stderr.read()
            break
        proc.send_signal(getattr(signal, how))
        _, err = proc.communicate(timeout=120)
        assert "Traceback" not in err, err
        if how == "SIGKILL":
            assert proc.returncode == -signal.SIGKILL
        elif proc.returncode != 0:  # 0: the signal came as the run was ending
            assert proc.returncode == 130, err
            assert err.splitlines()[-1].startswith(f"scc-sph: interrupted by {how}"), err
            assert summary(out)["status"] == "interrupted" and summary(out)["exit_status"] == 130
        record.append((how, _frames_written(out)))
    if not (out / "checkpoint.npz").exists() or summary(out)["status"] != "finished":
        resume = (out / "checkpoint.npz").exists()
        proc = _start(path, out, resume=resume, overwrite=not resume)
        _, err = proc.communicate(timeout=300)
        assert proc.returncode == 0, err

    assert_same_run(full, out)
    assert temporaries(out) == []
    page = os.environ.get("SCC_RELIABILITY_PAGE")
    if page:
        _write_page(Path(page), record, kills)


def _write_page(page, record, kills):
    """reports/reliability.md: what the fault-injection loop tried and what it lost."""
    rows = "\n".join(f"| {i + 1} | {how} | {frames} |" for i, (how, frames) in enumerate(record))
    bad = len(BAD)
    page.write_text(f"""# Reliability: kills, corruption and mistakes

Written by `make reliability` (solver/tests/test_reliability.py with SCC_FAULT_KILLS={kills}, seed
{os.environ.get('SCC_FAULT_SEED', '48')}). A tank of water (512 fluid particles, 80 steps and 11 frames to 0.2 s) was
killed at random moments, most of them in its run loop, by SIGINT, SIGTERM or SIGKILL and resumed each time with
`--resume` (or, killed before its first checkpoint, started again with `--overwrite`); its frames and final state
were then compared with an uninterrupted run's.

- kills survived: {len(record)} of {len(record)} ({', '.join(f'{n} {s}' for s, n in sorted(_count(record).items()))})
- frames lost: 0 (every frame once, times strictly increasing, positions and velocities equal to 1e-10 m, m/s)
- temporary files left: 0
- bad inputs tried: {bad} (each one line, its exit status, no traceback, the run folder left as it was)

| kill | signal | frames in the summary after it |
|---|---|---|
{rows}
""")


def _count(record):
    counts = {}
    for how, _ in record:
        counts[how] = counts.get(how, 0) + 1
    return counts
