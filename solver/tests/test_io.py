"""Tests of solver.run.io: VTKHDF series read back by pyvista/VTK, atomic writers, checkpoints."""

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import pyvista
import vtk

from solver.run import io
from solver.run.io import OutputError, VTKHDFSeries, check_writable, load_checkpoint, save_checkpoint, write_json_atomic

REPO = Path(__file__).resolve().parents[2]


def make_step(rng, n, i):
    """One step's points (m) and point arrays of every supported dtype and shape."""
    points = rng.random((n, 3))
    data = {
        "density": rng.random(n),
        "velocity": rng.random((n, 3)),
        "phase": rng.integers(-3, 3, n).astype(np.int8),
        "cell": (np.arange(n) + 100 * i).astype(np.int32),
        "id": np.arange(n, dtype=np.int64) * 10**12 + i,
    }
    return points, data


def write_series(path, sizes, t0=0.0, seed=0):
    """Append one step per size to the series at ``path``; return what was written."""
    rng = np.random.default_rng(seed)
    series = VTKHDFSeries(path)
    written = []
    for i, n in enumerate(sizes):
        t = t0 + 0.25 * (i + 1)
        points, data = make_step(rng, n, i)
        series.append(t, points, data)
        written.append((t, points, data))
    return written


def read_steps(path):
    """Every step of a VTKHDF file as (time, pyvista mesh), read through pyvista.

    pyvista 0.49's HDFReader has no time_values/set_active_time_value (it is not
    a TimeReader), so steps are chosen on the wrapped vtkHDFReader (``reader.reader``):
    its pipeline TIME_STEPS gives the times and SetStep picks one.
    """
    reader = pyvista.get_reader(path)
    vtk_reader = reader.reader
    vtk_reader.UpdateInformation()
    times = vtk_reader.GetOutputInformation(0).Get(vtk.vtkStreamingDemandDrivenPipeline.TIME_STEPS())
    assert vtk_reader.GetNumberOfSteps() == len(times)
    steps = []
    for i, t in enumerate(times):
        vtk_reader.SetStep(i)
        steps.append((t, reader.read()))
    return steps


def assert_matches(steps, written):
    assert len(steps) == len(written)
    for (t_read, mesh), (t, points, data) in zip(steps, written):
        assert t_read == t
        assert mesh.n_points == len(points)
        assert mesh.n_verts == len(points)  # one vertex cell per particle
        np.testing.assert_array_equal(mesh.points, points)
        for name, values in data.items():
            assert mesh.point_data[name].dtype == values.dtype, name
            np.testing.assert_array_equal(mesh.point_data[name], values, err_msg=name)


def test_series_with_varying_particle_count_reads_back_in_pyvista(tmp_path):
    path = tmp_path / "particles.vtkhdf"
    written = write_series(path, [10, 12, 7])
    series = VTKHDFSeries(path)
    assert series.n_steps == 3
    assert series.times() == [t for t, _, _ in written]
    assert_matches(read_steps(path), written)
    # pyvista.read gives the first step.
    first = pyvista.read(path)
    np.testing.assert_array_equal(first.points, written[0][1])


def test_read_gives_each_step_as_written(tmp_path):
    """VTKHDFSeries.read: every step's time, points and arrays, bit for bit (what pyvista reads, without VTK)."""
    path = tmp_path / "particles.vtkhdf"
    written = write_series(path, [10, 12, 7])
    series = VTKHDFSeries(path)
    for k, (t, points, data) in enumerate(written):
        t_read, p_read, d_read = series.read(k)
        assert t_read == t
        np.testing.assert_array_equal(p_read, points)
        assert set(d_read) == set(data)
        for name, values in data.items():
            np.testing.assert_array_equal(d_read[name], values, err_msg=name)
    assert series.read(-1)[0] == written[-1][0]
    with pytest.raises(IndexError, match="step 3 .* which has 3"):
        series.read(3)


def test_truncate_then_append_reads_back(tmp_path):
    path = tmp_path / "particles.vtkhdf"
    written = write_series(path, [10, 12, 7])
    series = VTKHDFSeries(path)
    series.truncate(1)
    assert series.times() == [written[0][0]]
    more = write_series(path, [9, 15], t0=written[0][0], seed=1)
    assert series.n_steps == 3
    assert_matches(read_steps(path), written[:1] + more)


def test_truncate_to_zero_removes_file_and_bad_counts_are_refused(tmp_path):
    path = tmp_path / "particles.vtkhdf"
    write_series(path, [4, 5])
    series = VTKHDFSeries(path)
    with pytest.raises(ValueError, match="cannot keep 3 steps"):
        series.truncate(3)
    series.truncate(0)
    assert not path.exists()
    assert series.n_steps == 0 and series.times() == []


def test_append_refuses_changed_arrays_and_non_increasing_time(tmp_path):
    path = tmp_path / "particles.vtkhdf"
    written = write_series(path, [4])
    before = path.read_bytes()
    series = VTKHDFSeries(path)
    points, data = make_step(np.random.default_rng(2), 4, 1)
    with pytest.raises(ValueError, match="differ from the stored"):
        series.append(1.0, points, {"density": data["density"]})
    with pytest.raises(ValueError, match="cannot append int64"):
        series.append(1.0, points, {**data, "cell": data["cell"].astype(np.int64)})
    with pytest.raises(ValueError, match="not after"):
        series.append(written[0][0], points, data)
    with pytest.raises(ValueError, match="dtype float32"):
        series.append(1.0, points, {**data, "density": data["density"].astype(np.float32)})
    with pytest.raises(ValueError, match="N >= 1"):
        series.append(1.0, np.empty((0, 3)), {})
    assert path.read_bytes() == before
    assert sorted(os.listdir(tmp_path)) == ["particles.vtkhdf"]


def fail_os_replace(monkeypatch):
    def boom(src, dst):
        raise OSError("simulated crash before the rename")

    monkeypatch.setattr(io.os, "replace", boom)


def fail_mid_hdf5_write(monkeypatch):
    """Raise after a few datasets of the new step were already written to the temp file."""
    real_extend = io._extend
    calls = []

    def extend(group, name, rows):
        calls.append(name)
        if len(calls) == 5:
            raise KeyboardInterrupt("simulated kill in the middle of the HDF5 write")
        real_extend(group, name, rows)

    monkeypatch.setattr(io, "_extend", extend)


@pytest.mark.parametrize("crash", [fail_os_replace, fail_mid_hdf5_write])
def test_crash_during_append_leaves_file_unchanged_and_no_temp(tmp_path, monkeypatch, crash):
    path = tmp_path / "particles.vtkhdf"
    written = write_series(path, [10, 12])
    before = path.read_bytes()
    crash(monkeypatch)
    points, data = make_step(np.random.default_rng(3), 8, 2)
    with pytest.raises((OSError, KeyboardInterrupt), match="simulated"):
        VTKHDFSeries(path).append(5.0, points, data)
    monkeypatch.undo()
    assert path.read_bytes() == before
    assert sorted(os.listdir(tmp_path)) == ["particles.vtkhdf"]
    assert_matches(read_steps(path), written)


def test_sigkill_during_appends_leaves_a_readable_series(tmp_path):
    path = tmp_path / "particles.vtkhdf"
    script = (
        "import numpy as np\n"
        "from solver.run.io import VTKHDFSeries\n"
        f"s = VTKHDFSeries({str(path)!r})\n"
        "rng = np.random.default_rng(0)\n"
        "for i in range(100000):\n"
        "    n = 2000 + i % 7\n"
        "    s.append(float(i), rng.random((n, 3)), {'rho': rng.random(n)})\n"
    )
    proc = subprocess.Popen([sys.executable, "-c", script], cwd=REPO)
    deadline = time.monotonic() + 30
    while VTKHDFSeries(path).n_steps < 3 and time.monotonic() < deadline:
        time.sleep(0.01)
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    series = VTKHDFSeries(path)
    assert series.n_steps >= 3
    assert series.times() == [float(i) for i in range(series.n_steps)]
    steps = read_steps(path)
    assert [mesh.n_points for _, mesh in steps] == [2000 + i % 7 for i in range(series.n_steps)]


def test_checkpoint_round_trip_is_exact(tmp_path):
    path = tmp_path / "state.npz"
    arrays = {
        "x": np.array([[0.1, np.nan], [-0.0, 1e-310]]),
        "v": np.asfortranarray(np.random.default_rng(4).random((5, 3))),
        "phase": np.array([1, -2, 3], dtype=np.int8),
        "ids": np.arange(6, dtype=np.int64).reshape(2, 3),
        "scalar": np.float64(2.0 / 3.0) * np.ones(()),
    }
    meta = {"step": 12, "time": 0.1 + 0.2, "dt": 1e-300, "name": "slump", "ok": True,
            "none": None, "list": [1, 2.5, "a"], "nested": {"m": 1e5}}
    save_checkpoint(path, arrays, meta)
    loaded, loaded_meta = load_checkpoint(path)
    assert loaded_meta == meta
    assert loaded.keys() == arrays.keys()
    for name, a in arrays.items():
        assert loaded[name].dtype == a.dtype and loaded[name].shape == a.shape, name
        assert loaded[name].tobytes(order="A") == a.tobytes(order="A"), name
    assert sorted(os.listdir(tmp_path)) == ["state.npz"]


def test_checkpoint_meta_accepts_numpy_scalars(tmp_path):
    path = tmp_path / "state.npz"
    save_checkpoint(path, {"x": np.zeros(2)}, {"step": np.int64(3), "t": np.float64(0.5)})
    assert load_checkpoint(path)[1] == {"step": 3, "t": 0.5}


def test_json_atomic_converts_numpy_types_and_replaces(tmp_path):
    path = tmp_path / "summary.json"
    path.write_text("old")
    obj = {"n": np.int32(7), "x": np.float64(0.1), "flag": np.bool_(True),
           "v": np.array([1.5, 2.5]), "m": np.arange(4, dtype=np.int8).reshape(2, 2),
           "out": tmp_path / "run"}
    write_json_atomic(path, obj)
    assert json.loads(path.read_text()) == {"n": 7, "x": 0.1, "flag": True, "v": [1.5, 2.5],
                                            "m": [[0, 1], [2, 3]], "out": str(tmp_path / "run")}
    assert "\n  " in path.read_text()  # indented
    assert sorted(os.listdir(tmp_path)) == ["summary.json"]


def test_json_atomic_failure_keeps_old_file(tmp_path):
    path = tmp_path / "summary.json"
    path.write_text("old")
    with pytest.raises(TypeError, match="not JSON serialisable"):
        write_json_atomic(path, {"bad": object()})
    assert path.read_text() == "old"
    assert sorted(os.listdir(tmp_path)) == ["summary.json"]


def test_check_writable_under_a_regular_file_raises_with_path(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("")
    folder = blocker / "sub" / "deeper"
    with pytest.raises(OutputError, match="cannot be written: Not a directory") as err:
        check_writable(folder)
    assert f"'{folder}'" in str(err.value)
    assert "\n" not in str(err.value)
    assert isinstance(err.value, ValueError)
    assert sorted(os.listdir(tmp_path)) == ["file"]


def test_check_writable_removes_folders_it_created_when_the_probe_fails(tmp_path, monkeypatch):
    def refuse(self, exist_ok=True):
        raise PermissionError(13, "Permission denied")

    monkeypatch.setattr(io.Path, "touch", refuse)
    with pytest.raises(OutputError, match="Permission denied"):
        check_writable(tmp_path / "a" / "b")
    assert os.listdir(tmp_path) == []


def test_check_writable_creates_folder_and_leaves_no_probe(tmp_path):
    folder = tmp_path / "out" / "run1"
    check_writable(folder)
    assert folder.is_dir() and os.listdir(folder) == []
    check_writable(folder)  # an existing folder is fine too
    assert os.listdir(folder) == []


def test_figure_is_written_in_a_palette_that_does_not_show(tmp_path):
    """write_figure_atomic keeps 256 colours: on a figure with more than that (a 256-level colour map, six
    antialiased lines, a translucent scatter of random colours), the mean error is under one level of 255 (the
    eye sees about two) and 99 % of the pixels are within 20 levels, the rest on the edges of antialiased lines."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from io import BytesIO

    from PIL import Image

    fig, ax = plt.subplots(1, 2, figsize=(6, 3))
    rng = np.random.default_rng(1)
    ax[0].imshow(np.linspace(0, 1, 256)[None, :] * np.ones((64, 1)), cmap="viridis", aspect="auto")
    for k in range(6):
        ax[1].plot(np.sin(np.linspace(0, 6, 200) + k), lw=1.5)
    ax[1].scatter(rng.random(300) * 200, rng.random(300) * 2 - 1, c=rng.random(300), s=8, alpha=0.5)
    rendered = BytesIO()
    fig.savefig(rendered, format="png", dpi=110)
    full = np.asarray(Image.open(rendered).convert("RGB")).astype(int)
    io.write_figure_atomic(tmp_path / "f.png", fig)
    plt.close(fig)
    written = Image.open(tmp_path / "f.png")
    error = np.abs(np.asarray(written.convert("RGB")).astype(int) - full)
    assert written.mode == "P" and len(np.unique(full.reshape(-1, 3), axis=0)) > 256
    assert error.mean() < 1.0 and np.percentile(error, 99) <= 20
    assert sorted(os.listdir(tmp_path)) == ["f.png"]
