"""The quick case matrix of make test: every run the validation tests read, run once per session, at once.

The quick levels of the validation cases (``RUNS("quick")``) and the coarse Mix 1
run (validation/test_coarse_slump.py) are handed together to a local Dask cluster
(validation/sweep.py: one single-threaded worker per core), in a fresh store for
the session, so that a test never reads a run made by older code.
"""
import pytest

from validation import slumpcase, sweep
from verification.framework import discover


@pytest.fixture(scope="session")
def quick_matrix(tmp_path_factory):
    runs = [slumpcase.COARSE_MIX1]
    runs += [r for m in discover("validation").values() if callable(getattr(m, "RUNS", None)) for r in m.RUNS("quick")]
    kept, sweep.STORE = sweep.STORE, tmp_path_factory.mktemp("sweep")
    try:
        states = sweep.execute(runs, "quick")
        assert all(s == "finished" for s in states.values()), states
        yield
    finally:
        sweep.STORE = kept
