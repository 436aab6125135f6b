"""Files a run writes: a VTKHDF particle time series, JSON summaries, checkpoints.

Every writer here is atomic: it writes a temporary file in the target's folder,
fsyncs it and ``os.replace``-s it onto the target, so a process killed at any
moment leaves either the old file or the new one, never a torn one. (A kill can
leave a stray ``.<name>.<hex>.tmp`` beside the target; it is never read, and
:func:`remove_temporaries` deletes those of a run's files when a run starts or
resumes.)

Units are SI throughout (positions in m, times in s); arrays are stored with the
dtype they are given, so float64 stays float64.
"""

from __future__ import annotations

import contextlib
import json
import os
import re
import shutil
import uuid
import zipfile
import zlib
from io import BytesIO
from pathlib import Path

import h5py
import numpy as np

# The four cell kinds of a VTK PolyData, in the order the VTKHDF spec numbers
# the columns of Steps/CellOffsets and Steps/ConnectivityIdOffsets.
_TOPOLOGIES = ("Vertices", "Lines", "Polygons", "Strips")
_POINT_DTYPES = tuple(np.dtype(t) for t in ("float64", "int8", "int32", "int64"))
_META_KEY = "__meta__"  # the npz entry that holds a checkpoint's meta as JSON


class OutputError(ValueError):
    """An output folder or file cannot be written; the message names it and why."""


class CheckpointError(ValueError):
    """A checkpoint (or the series beside it) that cannot be read or is not a scc-sph one; the message names it and why."""


# the name _replacing gives a temporary file: "." + the target's name + "." + 32 hex digits + ".tmp"
_TEMPORARY = re.compile(r"^\.(?P<target>.+)\.[0-9a-f]{32}\.tmp$")


@contextlib.contextmanager
def _replacing(path):
    """Yield a fresh temporary path beside ``path``; on success make it ``path``.

    The body writes the temporary file. On normal exit it is fsynced and renamed
    onto ``path`` (atomic on POSIX within one folder), then the folder is fsynced
    so the rename itself survives a power cut. On any exception the temporary file
    is removed and ``path`` is left untouched.
    """
    path = Path(path)
    # A name we create ourselves (not mkstemp) so the file gets the umask's
    # permissions rather than mkstemp's owner-only 0600.
    tmp = path.with_name(f".{path.name}.{uuid.uuid4().hex}.tmp")
    try:
        yield tmp
        fd = os.open(tmp, os.O_RDONLY)
        try:
            os.fsync(fd)
        finally:
            os.close(fd)
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
    fd = os.open(path.parent, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


def _clone(src, dst):
    """Copy file ``src`` to ``dst``.

    ``os.copy_file_range`` lets the kernel share blocks instead of copying them
    on filesystems with reflinks (btrfs, XFS, bcachefs, recent ZFS), so there the
    copy costs O(1) and only the blocks HDF5 later modifies are duplicated.
    Elsewhere (ext4, here) it is an in-kernel byte copy. Filesystems that refuse
    it fall back to a plain user-space copy.
    """
    with open(src, "rb") as fin, open(dst, "wb") as fout:
        try:
            remaining = os.fstat(fin.fileno()).st_size
            while remaining > 0:
                copied = os.copy_file_range(fin.fileno(), fout.fileno(), remaining)
                if copied == 0:
                    break
                remaining -= copied
        except OSError:
            fin.seek(0)
            fout.seek(0)
            fout.truncate()
            shutil.copyfileobj(fin, fout)


def _json_default(obj):
    """``json.dump`` hook: numpy scalars/arrays become numbers/lists, paths strings."""
    if isinstance(obj, np.generic):
        return obj.item()
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    if isinstance(obj, os.PathLike):
        return os.fspath(obj)
    raise TypeError(f"{type(obj).__name__} is not JSON serialisable")


def _extend(group, name, rows):
    """Append ``rows`` along axis 0 of ``group[name]``, creating it on first use.

    Datasets are chunked with an unlimited first axis so later steps can grow
    them. A chunk holds at least 256 rows (so the per-step bookkeeping arrays do
    not get one tiny chunk per step) and about one step of particles, capped at
    4 MiB so a huge cloud does not make huge chunks.
    """
    rows = np.asarray(rows)
    if name not in group:
        row_bytes = max(1, rows.itemsize * int(np.prod(rows.shape[1:])))
        chunk_rows = max(256, min(len(rows), (4 << 20) // row_bytes))
        group.create_dataset(
            name,
            data=rows,
            maxshape=(None, *rows.shape[1:]),
            chunks=(chunk_rows, *rows.shape[1:]),
        )
        return
    ds = group[name]
    if ds.dtype != rows.dtype or ds.shape[1:] != rows.shape[1:]:
        raise ValueError(
            f"'{ds.name}' holds {ds.dtype} rows of shape {ds.shape[1:]}, "
            f"cannot append {rows.dtype} rows of shape {rows.shape[1:]}"
        )
    start = ds.shape[0]
    ds.resize(start + len(rows), axis=0)
    ds[start:] = rows


class VTKHDFSeries:
    """A particle cloud over time, in one VTKHDF file ParaView and pyvista read.

    Layout: VTKHDF 2.x temporal PolyData, one part per time step. Each step's
    points (m) are appended to ``/VTKHDF/Points`` and each particle is one vertex
    cell; ``/VTKHDF/Steps`` holds the time (s) of each step and, per step, where
    its rows start in every concatenated dataset (``PointOffsets``,
    ``CellOffsets`` and ``ConnectivityIdOffsets`` with one column per topology
    Vertices/Lines/Polygons/Strips, ``PointDataOffsets/<name>``). The number of
    particles may change from step to step; the set of point arrays, their dtypes
    and their component counts may not, since VTK indexes every array by step.

    Atomicity and cost: every change copies the file to a temporary file beside
    it, edits the copy with h5py and ``os.replace``-s it onto the original. This
    is O(file size) per append (O(1) copy on filesystems with reflinks, see
    ``_clone``). It was chosen because HDF5 updates its metadata (superblock,
    chunk B-trees, object headers) in place and in several writes: a process
    killed mid-append in ``r+`` mode can leave a file that no longer opens,
    losing every frame already written. SWMR mode is no remedy: it cannot create
    datasets or attributes, and a writer that dies leaves the file marked open
    so plain readers refuse it until ``h5clear`` is run.
    """

    def __init__(self, path):
        """``path``: the ``.vtkhdf`` file; it need not exist yet."""
        self.path = Path(path)

    @property
    def n_steps(self) -> int:
        """Number of time steps stored (0 when the file does not exist)."""
        if not self.path.exists():
            return 0
        with h5py.File(self.path, "r") as f:
            return int(f["VTKHDF/Steps"].attrs["NSteps"])

    def times(self) -> list[float]:
        """Time (s) of each stored step, in order."""
        if not self.path.exists():
            return []
        with h5py.File(self.path, "r") as f:
            return [float(t) for t in f["VTKHDF/Steps/Values"][()]]

    def read(self, step) -> tuple[float, np.ndarray, dict[str, np.ndarray]]:
        """Time (s), points (N, 3) in m and point arrays of stored step ``step`` (negative counts from the end)."""
        with h5py.File(self.path, "r") as f:
            root = f["VTKHDF"]
            steps = root["Steps"]
            total = int(steps.attrs["NSteps"])
            if not -total <= step < total:
                raise IndexError(f"step {step} of '{self.path}', which has {total}")
            step %= total
            n = int(root["NumberOfPoints"][step])
            start = int(steps["PointOffsets"][step])
            points = root["Points"][start:start + n]
            arrays = {}
            for name, ds in root["PointData"].items():
                first = int(steps[f"PointDataOffsets/{name}"][step])
                arrays[name] = ds[first:first + n]
            return float(steps["Values"][step]), points, arrays

    def append(self, time, points, point_data) -> None:
        """Append one time step atomically.

        ``time``: s, larger than every stored time (VTK expects increasing times).
        ``points``: (N, 3) particle positions in m, N >= 1, stored as float64.
        ``point_data``: name -> (N,) or (N, 3) array of dtype float64, int8, int32
        or int64; the same names, dtypes and shapes as in the first step.
        """
        points = np.asarray(points, dtype=np.float64)
        n = len(points)
        # N = 0 is refused: vtkHDFReader (VTK 9.7) then reads the next step's
        # vertex offsets one row too early and returns broken cells.
        if points.shape != (n, 3) or n == 0:
            raise ValueError(f"points must have shape (N, 3) with N >= 1, got {points.shape}")
        arrays = {name: np.asarray(a) for name, a in point_data.items()}
        for name, a in arrays.items():
            if a.dtype not in _POINT_DTYPES:
                raise ValueError(f"point array '{name}' has dtype {a.dtype}; allowed: "
                                 f"{', '.join(str(d) for d in _POINT_DTYPES)}")
            if a.shape not in ((n,), (n, 3)):
                raise ValueError(f"point array '{name}' has shape {a.shape}, expected ({n},) or ({n}, 3)")
        with _replacing(self.path) as tmp:
            if self.path.exists():
                _clone(self.path, tmp)
            with h5py.File(tmp, "a") as f:
                _append_step(f, float(time), points, arrays)

    def truncate(self, n_steps) -> None:
        """Keep only the first ``n_steps`` steps (atomically); 0 removes the file.

        Used on resume from a checkpoint older than the last written frame.
        """
        total = self.n_steps
        if not 0 <= n_steps <= total:
            raise ValueError(f"cannot keep {n_steps} steps of '{self.path}', it has {total}")
        if n_steps == total:
            return
        if n_steps == 0:
            self.path.unlink()  # atomic; an absent file is an empty series
            return
        with _replacing(self.path) as tmp:
            _clone(self.path, tmp)
            with h5py.File(tmp, "r+") as f:
                _truncate_steps(f["VTKHDF"], n_steps)


def _append_step(f, time, points, arrays):
    """Append one step (one part) to the open file ``f``, creating the layout if new."""
    new = "VTKHDF" not in f
    root = f.require_group("VTKHDF")
    if new:
        root.attrs["Version"] = np.array([2, 2], dtype=np.int64)
        # Fixed-length ASCII, as VTK's own writer stores it.
        root.attrs["Type"] = np.bytes_("PolyData")
        root.create_group("Steps").attrs["NSteps"] = 0
    steps = root["Steps"]
    pdata = root.require_group("PointData")
    if not new and set(pdata) != set(arrays):
        raise ValueError(f"point arrays {sorted(arrays)} differ from the stored {sorted(pdata)}")
    if not new and time <= steps["Values"][-1]:
        raise ValueError(f"time {time} s is not after the last stored time {steps['Values'][-1]} s")

    step = int(steps.attrs["NSteps"])
    n = len(points)
    n_before = root["Points"].shape[0] if not new else 0
    # Cells and connectivity ids stored before this step, per topology: one
    # vertex (one id) per particle, and no lines, polygons or strips.
    cells_before = [n_before, 0, 0, 0]

    _extend(root, "NumberOfPoints", np.array([n], dtype=np.int64))
    _extend(root, "Points", points)
    for name, a in arrays.items():
        _extend(pdata, name, a)
    for topo in _TOPOLOGIES:
        # Connectivity and offsets are local to the part: 0..N-1 for this step.
        n_cells = n if topo == "Vertices" else 0
        g = root.require_group(topo)
        _extend(g, "NumberOfCells", np.array([n_cells], dtype=np.int64))
        _extend(g, "NumberOfConnectivityIds", np.array([n_cells], dtype=np.int64))
        _extend(g, "Offsets", np.arange(n_cells + 1, dtype=np.int64))
        _extend(g, "Connectivity", np.arange(n_cells, dtype=np.int64))

    _extend(steps, "Values", np.array([time]))
    _extend(steps, "PartOffsets", np.array([step], dtype=np.int64))
    _extend(steps, "NumberOfParts", np.array([1], dtype=np.int64))
    _extend(steps, "PointOffsets", np.array([n_before], dtype=np.int64))
    _extend(steps, "CellOffsets", np.array([cells_before], dtype=np.int64))
    _extend(steps, "ConnectivityIdOffsets", np.array([cells_before], dtype=np.int64))
    offsets = steps.require_group("PointDataOffsets")
    for name in arrays:
        _extend(offsets, name, np.array([n_before], dtype=np.int64))
    steps.attrs["NSteps"] = step + 1


def _truncate_steps(root, k):
    """Cut every dataset of the VTKHDF group ``root`` back to its first ``k`` steps.

    The Steps offsets of step ``k`` are exactly the row counts of steps 0..k-1,
    so they give each concatenated dataset's new length.
    """
    steps = root["Steps"]
    root["Points"].resize(steps["PointOffsets"][k], axis=0)
    root["NumberOfPoints"].resize(k, axis=0)
    for name, ds in root["PointData"].items():
        ds.resize(steps[f"PointDataOffsets/{name}"][k], axis=0)
    for j, topo in enumerate(_TOPOLOGIES):
        g = root[topo]
        g["NumberOfCells"].resize(k, axis=0)
        g["NumberOfConnectivityIds"].resize(k, axis=0)
        g["Offsets"].resize(steps["CellOffsets"][k, j] + k, axis=0)  # +1 offset per part
        g["Connectivity"].resize(steps["ConnectivityIdOffsets"][k, j], axis=0)
    for name in ("Values", "PartOffsets", "NumberOfParts", "PointOffsets",
                 "CellOffsets", "ConnectivityIdOffsets"):
        steps[name].resize(k, axis=0)
    for ds in steps["PointDataOffsets"].values():
        ds.resize(k, axis=0)
    steps.attrs["NSteps"] = k


def write_json_atomic(path, obj) -> None:
    """Write ``obj`` as indented JSON to ``path`` atomically.

    numpy scalars and arrays (and paths) are converted to plain JSON values.
    """
    with _replacing(path) as tmp:
        with open(tmp, "w", encoding="utf-8") as fh:
            json.dump(obj, fh, indent=2, default=_json_default)
            fh.write("\n")


def write_text_atomic(path, text) -> None:
    """Write a text file (a report page) atomically."""
    with _replacing(path) as tmp:
        Path(tmp).write_text(text, encoding="utf-8")


def write_figure_atomic(path, figure, **savefig) -> None:
    """Save a matplotlib figure as PNG (110 dpi) atomically; ``savefig``: further keywords of ``Figure.savefig``.

    The PNG holds a palette of 256 colours (Pillow's median cut, no dithering) in place of matplotlib's RGBA: the
    report figures are committed, and a page of particle pictures takes a third of the bytes this way (530 against
    175 kB for Figs. 6-8) with no change that shows (solver/tests/test_io.py bounds it).
    """
    from PIL import Image

    rendered = BytesIO()
    figure.savefig(rendered, format="png", dpi=110, **savefig)
    image = Image.open(rendered).convert("RGB").quantize(256, method=Image.Quantize.MEDIANCUT, dither=Image.Dither.NONE)
    with _replacing(path) as tmp:
        image.save(tmp, format="png", optimize=True)


def save_checkpoint(path, arrays, meta) -> None:
    """Write a checkpoint ``.npz`` atomically: ``arrays`` plus ``meta`` as JSON.

    ``arrays``: name -> ndarray (numeric; object arrays are refused on load).
    ``meta``: JSON-serialisable dict (numpy scalars allowed), stored as a 0-d
    string array so the file loads without pickle.
    """
    if _META_KEY in arrays:
        raise ValueError(f"array name '{_META_KEY}' is reserved for the checkpoint meta")
    meta_json = np.array(json.dumps(meta, default=_json_default))
    with _replacing(path) as tmp:
        # A file object, because np.savez appends '.npz' to a name lacking it.
        with open(tmp, "wb") as fh:
            np.savez(fh, **arrays, **{_META_KEY: meta_json})


def load_checkpoint(path) -> tuple[dict[str, np.ndarray], dict]:
    """Read a checkpoint written by ``save_checkpoint``: ``(arrays, meta)``.

    Every array is read in full here, so a truncated, empty or bit-flipped file (the zip's CRC) fails now, before
    anything is written from it: ``CheckpointError`` naming the file and what is wrong. A missing file raises
    ``FileNotFoundError``.
    """
    path = Path(path)
    try:
        with np.load(path, allow_pickle=False) as npz:
            if _META_KEY not in npz.files:
                raise CheckpointError(f"checkpoint '{path}' is not a scc-sph checkpoint: it holds no {_META_KEY} entry")
            arrays = {name: npz[name] for name in npz.files if name != _META_KEY}
            meta = json.loads(npz[_META_KEY][()])
    except FileNotFoundError:
        raise
    except CheckpointError:
        raise
    except (OSError, EOFError, ValueError, KeyError, zipfile.BadZipFile, zlib.error) as err:
        raise CheckpointError(f"checkpoint '{path}' cannot be read ({type(err).__name__}: {err})") from None
    if not isinstance(meta, dict):
        raise CheckpointError(f"checkpoint '{path}' is not a scc-sph checkpoint: its meta is not a table")
    return arrays, meta


def remove_temporaries(folder, targets) -> list[Path]:
    """Delete the temporary files a killed writer left in ``folder`` beside any of the file names ``targets``
    (``.<target>.<32 hex digits>.tmp``, see ``_replacing``); returns those deleted. Other files are left alone."""
    removed = []
    folder = Path(folder)
    if not folder.is_dir():
        return removed
    for p in folder.iterdir():
        m = _TEMPORARY.match(p.name)
        if m and m["target"] in targets and p.is_file():
            p.unlink(missing_ok=True)
            removed.append(p)
    return removed


def check_writable(folder) -> None:
    """Raise ``OutputError`` unless ``folder`` can be created and written.

    Creates the folder (and missing parents) if needed and writes then deletes a
    probe file. On failure it removes the folders it created, so it leaves
    nothing behind; on success only the (now existing) folder remains.
    """
    folder = Path(folder)
    if folder.exists() and not folder.is_dir():
        raise OutputError(f"output folder '{folder}' is a file, not a folder: name a folder (new or holding a run)")
    created = []  # folders this call creates, deepest first
    for p in (folder, *folder.parents):
        if p.exists():
            break
        created.append(p)
    try:
        folder.mkdir(parents=True, exist_ok=True)
        probe = folder / f".write-probe-{uuid.uuid4().hex}"
        probe.touch(exist_ok=False)
        probe.unlink()
    except OSError as exc:
        for p in created:
            with contextlib.suppress(OSError):
                p.rmdir()
        raise OutputError(
            f"output folder '{folder}' cannot be written: {exc.strerror or exc}"
        ) from exc
