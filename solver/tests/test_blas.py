"""solver.linalg.blas: a Simulation holds the BLAS of numpy and scipy to one thread (its loops are Numba's)."""
import numpy as np
from threadpoolctl import threadpool_info

from solver.linalg import blas


def test_every_blas_library_is_on_one_thread_after_the_limit():
    np.dot(np.ones(10), np.ones(10))  # numpy's BLAS is loaded
    blas.single_threaded()
    libraries = [lib for lib in threadpool_info() if lib["user_api"] == "blas"]
    assert libraries, "numpy's BLAS is not visible to threadpoolctl"
    assert {lib["num_threads"] for lib in libraries} == {1}
