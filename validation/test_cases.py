"""Every discovered validation case at its quick level (coarse resolution): each tolerance it declares must hold.

The cases built on whole runs (``RUNS``) share them: the quick case matrix runs
them at once through Dask from the start of the session (validation/conftest.py),
and every case then reads its runs.
"""
import matplotlib.pyplot as plt
import pytest

from verification.framework import discover, rows_table, run_case

CASES = discover("validation")


@pytest.mark.parametrize("name", sorted(CASES))
def test_case(name, quick_matrix):  # the runs of the cases that have them (validation/conftest.py)
    result = run_case(name, CASES[name], "quick")
    plt.close("all")
    assert result.rows, f"case {name} declared no quantities"
    assert result.passed, f"case {name} failed at the quick level:\n{rows_table(result)}"
