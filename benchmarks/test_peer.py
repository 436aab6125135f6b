"""The peer benchmark: the dam break of benchmarks/dambreak.py run in scc-sph and in PySPH, one after the other.

Both codes run the same 3D case (Martin & Moyce's n^2 = 2 column of water,
the same fluid lattice, the same physical time, T = 3.4) on the same
machine in the same process, each on all its threads (Numba's, OpenMP's).
``extra_info`` holds each run's record (dambreak.record): the front against
T, its RMS error against Martin & Moyce's measurements, the particle counts,
the steps and the wall time of the steps (code generation and compilation
excluded: each code compiles once, before it is timed). The benchmark page
(benchmarks/page.py) puts the two side by side with their wall-time ratio.

``make bench-peer`` installs PySPH (the ``peer`` extra, built from source) and
runs this (SCC_PEER=1, with pytest's ``-s``, so that each timed run's progress
shows: scc-sph's line every 10 s, PySPH's own bar); ``make bench`` skips it.
SCC_PEER_CELLS sets the particles across the column (default 20: 16,000 fluid
particles).
"""
import os
import platform

import pytest

from benchmarks import dambreak

CELLS = int(os.environ.get("SCC_PEER_CELLS", "20"))

pytestmark = pytest.mark.skipif(os.environ.get("SCC_PEER") != "1", reason="minutes, needs PySPH: run with make bench-peer (SCC_PEER=1)")


def _runner(code):
    if code == "scc-sph":
        return dambreak.run_scc
    return pytest.importorskip("benchmarks.pysph_dambreak", reason="PySPH is not installed (pip install -e '.[peer]')").run_pysph


@pytest.mark.parametrize("code", ["scc-sph", "pysph"])
def test_peer(benchmark, code):
    run = _runner(code)
    run(4, max_steps=3)  # compile (Numba) or generate and build (PySPH) outside the timing
    rec = benchmark.pedantic(run, args=(CELLS,), kwargs={"progress": True}, rounds=1, iterations=1)
    benchmark.extra_info.update(rec)
    benchmark.extra_info.update({
        "threads": {k: os.environ.get(k) for k in ("NUMBA_NUM_THREADS", "OMP_NUM_THREADS")},
        "machine": f"{platform.machine()}, {os.cpu_count()} CPUs",
    })
    # the run reached the end: PySPH stops up to a time step short of tf, so within one front sample (1.5 % of the run)
    assert rec["simulated_T"] >= dambreak.T_END - dambreak.SAMPLE
