"""Every discovered case (each part of a case with ``PARTS``) at its quick level: each tolerance it declares must hold."""
import matplotlib.pyplot as plt
import pytest

from cases.framework import discover, rows_table, run_case

CASES = discover()
PARAMS = [pytest.param(name, part, id=name if part is None else f"{name}-{part}")
          for name in sorted(CASES) for part in getattr(CASES[name], "PARTS", (None,))]


@pytest.mark.slow
@pytest.mark.parametrize("name, part", PARAMS)
def test_case(name, part):
    result = run_case(name, CASES[name], "quick", part)
    plt.close("all")
    assert result.rows, f"case {name} declared no quantities"
    assert result.passed, f"case {name} failed at the quick level:\n{rows_table(result)}"
