"""Every discovered validation case at its quick level (coarse resolution): each tolerance it declares must hold."""
import matplotlib.pyplot as plt
import pytest

from verification.framework import discover, rows_table, run_case

CASES = discover("validation")


@pytest.mark.parametrize("name", sorted(CASES))
def test_case(name):
    result = run_case(name, CASES[name], "quick")
    plt.close("all")
    assert result.rows, f"case {name} declared no quantities"
    assert result.passed, f"case {name} failed at the quick level:\n{rows_table(result)}"
