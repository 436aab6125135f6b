"""The case framework of the verification and validation layers: discovery of case files, results, report pages.

Layer: below ``verification/`` and ``validation/``, above ``solver/``; imports the solver and
:mod:`cases.sweep`, never a layer's own modules (it finds their cases by their folder's name).

A case is one file ``verification/case_<name>.py`` (or ``validation/case_<name>.py``: the
validation layer uses the same framework, ``python -m validation``, pages under
reports/validation/). Its module docstring is the
page's prose (Markdown); it defines ``run(level) -> Result`` with ``level`` one
of ``"quick"`` (the pytest size, run by ``make test``) or ``"full"`` (the report
size, run by ``make verify``). A case declares its tolerances through
:meth:`Result.check`; a NaN or a missed tolerance is a FAIL. Nothing else is
needed: :func:`discover` finds the file, ``verification/test_cases.py`` tests
it and ``python -m verification`` writes its page. A case made of independent
parts (the hard cases) lists their names in ``PARTS`` and accepts
``run(level, part=name)``: each part is then its own pytest test, and the page
runs them all. A case built on whole simulation runs declares them in
``RUNS(level)`` (a list of ``cases.sweep.Run``): the command line runs the
runs of every case it was asked for first, together, through Dask, and reuses
finished ones (cases/sweep.py); ``python -m validation --stored`` runs none
and draws what the stored runs allow (a case that shows unfinished runs lists
them with :meth:`Result.lacks`, and its page and verdict say it is partial).
"""
import importlib
import math
import os
import pkgutil
import platform
import re
import subprocess
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

import matplotlib

from cases import sweep
from solver.run import io as solver_io

matplotlib.use("Agg")

LEVELS = ("quick", "full")
ROOT = Path(__file__).resolve().parent.parent
REPORTS = ROOT / "reports" / "verification"


@dataclass
class Row:
    quantity: str
    value: float
    tolerance: float = None  # None: reported, not checked
    op: str = "<="  # the value must be op tolerance

    @property
    def checked(self):
        return self.tolerance is not None

    @property
    def passed(self):
        if not math.isfinite(self.value):
            return False
        if not self.checked:
            return True
        return self.value <= self.tolerance if self.op == "<=" else self.value >= self.tolerance

    @property
    def verdict(self):
        if not self.checked:
            return "info" if math.isfinite(self.value) else "FAIL (NaN)"
        return "PASS" if self.passed else "FAIL"


@dataclass
class Result:
    case: str
    level: str
    rows: list = field(default_factory=list)
    figures: list = field(default_factory=list)  # (file name, matplotlib Figure)
    sections: list = field(default_factory=list)  # extra Markdown (tables of numbers)
    partial: list = field(default_factory=list)  # what the page lacks: its runs not finished (python -m validation --stored)
    wall_s: float = 0.0

    def check(self, quantity, value, tolerance=None, op="<="):
        """Record a quantity; with a tolerance it is a check the case must pass."""
        self.rows.append(Row(quantity, float(value), None if tolerance is None else float(tolerance), op))

    def figure(self, name, fig):
        self.figures.append((name, fig))

    def markdown(self, text):
        self.sections.append(text)

    def lacks(self, what):
        """Record that the page is drawn without something it needs (a run not finished or not run)."""
        self.partial.append(what)

    @property
    def passed(self):
        return all(r.passed for r in self.rows)

    @property
    def failures(self):
        return [r for r in self.rows if not r.passed]


# --- discovery ----------------------------------------------------------------
def discover(layer="verification"):
    """Name -> module of every ``<layer>/case_*.py`` that defines ``run``."""
    found = {}
    for info in sorted(pkgutil.iter_modules([str(ROOT / layer)]), key=lambda m: m.name):
        if info.name.startswith("case_"):
            module = importlib.import_module(f"{layer}.{info.name}")
            if callable(getattr(module, "run", None)):
                found[info.name[len("case_"):]] = module
    return found


def run_case(name, module, level, part=None):
    if level not in LEVELS:
        raise ValueError(f"level {level!r}: must be one of {LEVELS}")
    t0 = time.perf_counter()
    result = module.run(level) if part is None else module.run(level, part=part)
    result.wall_s = time.perf_counter() - t0
    result.case = name
    return result


# --- pages --------------------------------------------------------------------
def provenance():
    import numba
    import numpy

    def git(*args):
        try:
            return subprocess.run(["git", *args], cwd=ROOT, capture_output=True, text=True, timeout=10).stdout.strip()
        except (OSError, subprocess.SubprocessError):
            return ""

    commit = git("rev-parse", "HEAD") or "unknown"
    dirty = " (working tree modified)" if git("status", "--porcelain", "--", "solver", "cases", "verification", "validation") else ""
    return {
        "git commit": commit + dirty,
        "python": platform.python_version(),
        "numpy": numpy.__version__,
        "numba": numba.__version__,
        "machine": f"{platform.machine()}, {os.cpu_count()} CPUs",
        "date": time.strftime("%Y-%m-%d %H:%M:%S %Z"),
    }


def _atomic_write(path, text):
    """A page, atomically (solver.run.io: fsynced, with the umask's permissions), its folder made if missing."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    solver_io.write_text_atomic(path, text)


def _fmt(x):
    if x is None:
        return "—"
    if not math.isfinite(x):
        return "NaN"
    return f"{x:.4g}"


def rows_table(result):
    lines = ["| quantity | value | tolerance | verdict |", "|---|---|---|---|"]
    for r in result.rows:
        tol = f"{r.op} {_fmt(r.tolerance)}" if r.checked else "—"
        lines.append(f"| {r.quantity} | {_fmt(r.value)} | {tol} | {r.verdict} |")
    return "\n".join(lines)


def write_page(result, module, out=REPORTS, prov=None):
    """``out/<case>.md`` with its PNG figures beside it; returns the page path."""
    prov = prov or provenance()
    verdict = ("PASS" if result.passed else "FAIL") + (" so far: a partial page" if result.partial else "")
    parts = [(module.__doc__ or "").strip(), "", f"## Verdict: {verdict}", ""]
    if result.partial:
        parts += ["Drawn from the runs stored so far (`python -m validation --stored`), without:", ""]
        parts += [f"- {what}" for what in result.partial] + [""]
    parts += [rows_table(result), ""]
    parts += [s.strip() + "\n" for s in result.sections]
    Path(out).mkdir(parents=True, exist_ok=True)
    for name, fig in result.figures:
        solver_io.write_figure_atomic(Path(out) / name, fig, bbox_inches="tight")
        parts += [f"![{name}]({name})", ""]
    parts += ["## Provenance", "", f"- level: `{result.level}`", f"- wall time: {result.wall_s:.1f} s"]
    parts += [f"- {k}: {v}" for k, v in prov.items()]
    parts.append(f"- source: `{module.__name__.replace('.', '/')}.py`")
    page = Path(out) / f"{result.case}.md"
    _atomic_write(page, "\n".join(parts) + "\n")
    return page


def _kept_rows(index, run_now):
    """Table rows of an existing index for cases not run now (``--case`` runs a subset)."""
    if not index.exists():
        return []
    rows = []
    for line in index.read_text(encoding="utf-8").splitlines():
        if line.startswith("| [") and line.split("](", 1)[0][3:] not in run_now:
            rows.append(line)
    return rows


PARTIAL_LINE = "Partial pages, drawn from runs not all finished (each page lists what it lacks): "


def _kept_partial(index, run_now):
    """The partial pages an existing index names, of cases not run now."""
    if not index.exists():
        return []
    for line in index.read_text(encoding="utf-8").splitlines():
        if line.startswith(PARTIAL_LINE):
            return [c for c in re.findall(r"\[([^\]]+)\]\(", line) if c not in run_now]
    return []


def write_index(results, out=REPORTS, prov=None, layer="verification"):
    prov = prov or provenance()
    kept = _kept_rows(Path(out) / "index.md", {r.case for r in results})
    ok = all(r.passed for r in results) and not any("| FAIL" in row for row in kept)
    partial = sorted([r.case for r in results if r.partial] + _kept_partial(Path(out) / "index.md", {r.case for r in results}))
    lines = [
        f"# {layer.capitalize()}",
        "",
        f"Overall: **{'PASS' if ok else 'FAIL'}{' so far' if partial else ''}**. Written by `python -m {layer}"
        f"{' --quick' if results and results[0].level == 'quick' else ''}{' --stored' if partial else ''}`; one page per case.",
        "",
    ]
    if partial:
        lines += [PARTIAL_LINE + ", ".join(f"[{c}]({c}.md)" for c in partial) + ".", ""]
    lines += [
        "| case | quantity | value | tolerance | verdict | wall time |",
        "|---|---|---|---|---|---|",
    ]
    rows = list(kept)
    for res in results:
        for i, r in enumerate(res.rows):
            if not r.checked and r.passed:
                continue
            tol = f"{r.op} {_fmt(r.tolerance)}" if r.checked else "—"
            rows.append(
                f"| [{res.case}]({res.case}.md) | {r.quantity} | {_fmt(r.value)} | {tol} | {r.verdict} | {res.wall_s:.1f} s |"
            )
    # by case, each case's rows in their order: a case run alone keeps its place in the table
    lines += sorted(rows, key=lambda row: row.split("](", 1)[0][3:])
    lines += ["", f"git commit {prov['git commit']}; numpy {prov['numpy']}, numba {prov['numba']}; {prov['date']}."]
    if kept:
        lines += ["", "Rows of cases not run this time are kept from their last run (each page has its provenance)."]
    _atomic_write(Path(out) / "index.md", "\n".join(lines) + "\n")


def main(argv=None, layer="verification"):
    """The command line of a layer (``python -m verification``, ``python -m validation``): run its cases, write their
    pages and the index; 0 if every case passed. ``--stored`` is offered where a case declares runs (``RUNS``)."""
    import argparse

    ap = argparse.ArgumentParser(prog=f"python -m {layer}", description=f"Run the {layer} cases and write their pages.")
    ap.add_argument("--quick", action="store_true", help="the CI (pytest) size instead of the full resolution")
    ap.add_argument("--case", action="append", help="run only this case (repeatable)")
    ap.add_argument("--out", default=str(ROOT / "reports" / layer), help=f"folder of the pages (default reports/{layer})")
    ap.add_argument("--scheduler", help="address of a running Dask scheduler for the cases' runs (default: "
                    "SCC_DASK_SCHEDULER, else a local cluster)")
    ap.add_argument("--workers", type=int, help="local cluster: worker processes (default: one per core)")
    ap.add_argument("--fresh", action="store_true", help="run the cases' runs again even where finished ones are stored")
    cases = discover(layer)
    if any(callable(getattr(module, "RUNS", None)) for module in cases.values()):  # cases with runs of the matrix
        ap.add_argument("--stored", action="store_true", help="run nothing: draw the pages from the runs stored so far "
                        "(unfinished ones to their last checkpoint); a case without its runs is skipped")
    args = ap.parse_args(argv)
    stored = getattr(args, "stored", False)
    if stored and args.fresh:
        ap.error("--stored runs nothing and --fresh runs everything again: give one of them")
    level = "quick" if args.quick else "full"
    if args.case:
        unknown = [c for c in args.case if c not in cases]
        if unknown:
            ap.error(f"unknown case {unknown[0]!r}: cases are {', '.join(cases)}")
        cases = {c: cases[c] for c in args.case}
    prov = provenance()
    runs = [r for module in cases.values() if callable(getattr(module, "RUNS", None)) for r in module.RUNS(level)]
    skipped = sweep.NotStored if stored else ()  # what a case raises when the runs it needs are not stored (--stored)
    if runs and not stored:  # the case matrix first, all at once (cases/sweep.py); the cases then read their runs
        sweep.execute(runs, level, scheduler=args.scheduler, workers=args.workers, fresh=args.fresh)
    with sweep.configured(stored_only=stored):
        results = _run_cases(cases, level, args.out, prov, layer, skipped)
    write_index(results, args.out, prov, layer)
    return 0 if all(r.passed for r in results) else 1


def _run_cases(cases, level, out, prov, layer, skipped):
    """Run each case of ``cases`` (name -> module) at ``level`` and write its page under ``out``; the results, in
    order. A case that raises ``skipped`` (the runs it needs not stored) is left out, its page kept as it was."""
    import matplotlib.pyplot as plt

    results = []
    for name, module in cases.items():
        print(f"[{layer}] {name} ({level}) ...", flush=True)
        try:
            result = run_case(name, module, level)
        except skipped as err:
            print(f"[{layer}] {name}: skipped, its runs are {err} (its page and index rows are kept)", flush=True)
            continue
        page = write_page(result, module, out, prov)
        plt.close("all")
        results.append(result)
        print(f"[{layer}] {name}: {'PASS' if result.passed else 'FAIL'}{' so far (partial)' if result.partial else ''} "
              f"in {result.wall_s:.1f} s -> {page}", flush=True)
        for r in result.failures:
            print(f"    FAIL {r.quantity}: {_fmt(r.value)} (tolerance {r.op} {_fmt(r.tolerance)})", flush=True)
    return results


if __name__ == "__main__":
    sys.exit(main())
