"""Hold the BLAS behind numpy and scipy to one thread for the whole simulation (threadpoolctl).

A step's parallel loops are Numba's. Its BLAS calls (norms and dot products
of vectors of tens of thousands, the coarsest AMG level's dense product) are
too small to gain from threads, and OpenBLAS's worker threads spin for a
while after each call, waiting for the next: on the 2-core machine they took
the second core from the Numba loops that followed. The lockstep sparse
product of the viscous solve (solver.linalg.sparse.matmul, 1.56 million entries,
three columns) took 7 ms a call after a two-thread BLAS call and 1.3 ms with
BLAS on one thread, and a Mix 1 step at 23,581 particles 0.66 s against
0.44 s (benchmarks/journal/2026-12-15-blas-lockstep-amg-stays.md). Earlier, scipy's cg with two BLAS threads took
7.8 ms per dot product of 20,000 against 4-7 us on one.

``single_threaded()`` sets the limit once per process and leaves it set: a
program that embeds the solver and wants threaded BLAS for its own work can
call ``threadpoolctl.threadpool_limits`` around that work.
"""
from threadpoolctl import threadpool_limits

_limit = None


def single_threaded():
    """Limit every BLAS library loaded in this process to one thread, once; returns the threadpoolctl limiter."""
    global _limit
    if _limit is None:
        _limit = threadpool_limits(limits=1, user_api="blas")
    return _limit
