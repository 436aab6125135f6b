"""The quick case matrix of make test: every run the validation tests read, run once per session, in the background.

The quick levels of the validation cases (``RUNS("quick")``) and the coarse Mix 1
run (validation/test_coarse_slump.py) are handed together to a local Dask cluster
(cases/sweep.py: one single-threaded worker per core) as soon as the tests
are collected, in a fresh store for the session, so that a test never reads a run
made by older code. The runs go on beside the other tests, which leave a core
idle much of the time (serial Python, small problems); a test that needs them
(the ``quick_matrix`` fixture) waits for the matrix to finish.
"""
import contextlib
import contextvars
import json
import shutil
import tempfile
import threading
from pathlib import Path

import pytest

from solver.run.runner import SUMMARY
from cases import sweep
from validation import slumpcase
from cases.framework import discover

_matrix = {}


def _runs():
    runs = [slumpcase.COARSE_MIX1]
    return runs + [r for m in discover("validation").values() if callable(getattr(m, "RUNS", None)) for r in m.RUNS("quick")]


def pytest_collection_finish(session):
    if session.config.option.collectonly or not any("quick_matrix" in getattr(i, "fixturenames", ()) for i in session.items):
        return
    _matrix["store"] = Path(tempfile.mkdtemp(prefix="scc-sweep-"))
    _matrix["settings"] = contextlib.ExitStack()  # the session's store, for the tests and the matrix's thread
    _matrix["settings"].enter_context(sweep.configured(store=_matrix["store"]))

    def work():
        try:
            _matrix["states"] = sweep.execute(_runs(), "quick", say=lambda text: None)
        except BaseException as err:  # handed to the tests that wait for it
            _matrix["error"] = err

    _matrix["thread"] = threading.Thread(target=contextvars.copy_context().run, args=(work,), name="quick case matrix",
                                         daemon=True)
    _matrix["thread"].start()


def pytest_sessionfinish(session):
    if "thread" in _matrix:
        _matrix["thread"].join()
        _matrix["settings"].close()
        shutil.rmtree(_matrix["store"], ignore_errors=True)


@pytest.fixture(scope="session")
def quick_matrix():
    if "thread" not in _matrix:
        pytest.fail("the quick case matrix was not started (validation/conftest.py, pytest_collection_finish)")
    _matrix["thread"].join()
    if "error" in _matrix:
        raise _matrix["error"]
    unfinished = {folder: state for folder, state in _matrix["states"].items() if state != "finished"}
    assert not unfinished, "runs of the quick matrix that did not finish:\n" + "\n".join(
        f"{folder.name}: {state}: {_diagnosis(folder)}" for folder, state in unfinished.items())


def _diagnosis(folder):
    """The summary's diagnosis of a run that did not finish, else the last lines of its log."""
    summary = folder / SUMMARY
    diagnosis = json.loads(summary.read_text()).get("diagnosis") if summary.exists() else None
    if diagnosis:
        return diagnosis
    log = folder / sweep.LOG
    return " | ".join(log.read_text().splitlines()[-3:]) if log.exists() else "no summary and no log"
