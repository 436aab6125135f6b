"""Every case page has the house structure (that of reports/verification/couette.md).

Setup: the module docstring of every ``verification/case_*.py`` and ``validation/case_*.py`` (parsed, not imported):
the page's prose, which the framework writes above the verdict and the result tables. Reference: the labelled
paragraphs **What it checks**, **Problem**, **Reference**, **Setup** and **Tolerances**, each opening a line, in
this order (others, such as **Comparison** or a discussion of the results, may come between or after). Verdict:
each page has all five, in order, under a ``# `` title.
"""
import ast
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
LABELS = ("What it checks", "Problem", "Reference", "Setup", "Tolerances")
CASES = sorted([*ROOT.glob("verification/case_*.py"), *ROOT.glob("validation/case_*.py")])


@pytest.mark.parametrize("path", CASES, ids=[str(p.relative_to(ROOT)) for p in CASES])
def test_a_case_page_has_the_house_structure(path):
    doc = ast.get_docstring(ast.parse(path.read_text())) or ""
    assert doc.startswith("# "), f"{path.name}: the page's prose must open with a '# ' title"
    where = {label: re.search(r"^\*\*" + re.escape(label), doc, re.M) for label in LABELS}
    missing = [label for label, m in where.items() if m is None]
    assert not missing, f"{path.name}: no paragraph labelled {', '.join(f'**{m}**' for m in missing)}"
    starts = [where[label].start() for label in LABELS]
    assert starts == sorted(starts), f"{path.name}: the labels must come in the order {', '.join(LABELS)}"
