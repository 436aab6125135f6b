"""Every discovered validation case at its quick level (coarse resolution): each tolerance it declares must hold.

The cases built on whole runs (``RUNS``) share them: the quick case matrix runs
them at once through Dask from the start of the session (validation/conftest.py),
and every case then reads its runs.
"""
import matplotlib.pyplot as plt
import pytest

from cases.framework import discover, rows_table, run_case

CASES = discover("validation")


@pytest.mark.parametrize("name", sorted(CASES))
def test_case(name, quick_matrix):  # the runs of the cases that have them (validation/conftest.py)
    result = run_case(name, CASES[name], "quick")
    plt.close("all")
    assert result.rows, f"case {name} declared no quantities"
    assert result.passed, f"case {name} failed at the quick level:\n{rows_table(result)}"


def test_stored_pages_show_what_is_stored_and_say_what_they_lack(quick_matrix, tmp_path, monkeypatch):
    """``python -m validation --stored`` with one of Mix 1's two quick runs stored (the fast lift), and nothing run.

    Verdict: the Mix 1 figure page is drawn from that run, lists the other as not run and makes no lift-speed
    comparison; its page and the index say they are partial; the resolution case, which needs all its runs
    finished and has none of them, is skipped (no page).
    """
    from cases import sweep
    from cases.framework import main
    from validation import case_mix1_flow, slumpcase

    slow, fast = slumpcase.runs(case_mix1_flow.SCENE, "quick")
    store = tmp_path / "store"
    (store / "quick").mkdir(parents=True)
    (store / "quick" / fast.folder("quick").name).symlink_to(fast.folder("quick"))
    pages = tmp_path / "pages"

    with sweep.configured(store=store):
        code = main(["--stored", "--quick", "--case", "mix1_flow", "--case", "resolution", "--out", str(pages)],
                    layer="validation")
    assert not sweep.stored_only()  # main's --stored holds for its own cases only
    plt.close("all")

    assert code == 0
    page = (pages / "mix1_flow.md").read_text()
    assert "## Verdict: PASS so far: a partial page" in page and f"- {slow.label}: not run" in page
    assert f"| {fast.label}: largest difference of the two perpendicular diameters (m) |" in page
    assert "lift 1 m/s minus" not in page
    assert not (pages / "resolution.md").exists()
    assert "Partial pages, drawn from runs not all finished" in (pages / "index.md").read_text()


def test_an_index_written_for_some_cases_keeps_the_partial_pages_of_the_others(tmp_path):
    """``--stored --case X`` rewrites the index for X only: the other cases' rows stay, and so must the list of
    partial pages. Verdict: after a partial page a, then a full page b alone, the index still names a as partial, and
    its rows, and the list of partial pages, stay in the order of the cases."""
    from cases.framework import Result, write_index

    prov = {"git commit": "test", "numpy": "-", "numba": "-", "date": "-"}
    a, b = Result("a", "full"), Result("b", "full")
    a.check("x", 1.0, 2.0)
    a.lacks("run a2: not run")
    b.check("y", 1.0, 2.0)
    write_index([a], tmp_path, prov, "validation")
    write_index([b], tmp_path, prov, "validation")

    index = (tmp_path / "index.md").read_text()
    assert "Overall: **PASS so far**" in index and "(each page lists what it lacks): [a](a.md)." in index
    assert "| [a](a.md) | x |" in index and "| [b](b.md) | y |" in index
    write_index([b], tmp_path, prov, "validation")  # b alone again keeps its place after a: the rows stay by case
    index = (tmp_path / "index.md").read_text()
    assert index.index("| [a](a.md) | x |") < index.index("| [b](b.md) | y |")
    b.lacks("run b2: not run")  # b partial as well: the list of partial pages is in the order of the cases too
    write_index([b], tmp_path, prov, "validation")
    assert "(each page lists what it lacks): [a](a.md), [b](b.md)." in (tmp_path / "index.md").read_text()
