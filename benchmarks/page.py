"""The benchmark page: reports/benchmarks/index.md from the saved pytest-benchmark JSON.

``make bench`` and ``make bench-headline`` write it after saving their run;
``python -m benchmarks.page`` writes it from whatever is saved under
benchmarks/results/. It reads only those files (committed with the page), so
the page says what was measured, when, on which commit, and nothing else:

- issue 7's targets, each with the measured value and by how much it is met
  or missed;
- cost per fluid particle-step against particle count (the O(N) target), from
  the latest run holding each case, and its time split per part of the step;
- one against two Numba threads, where runs of both are saved;
- the headline runs (test_headline.py) next to the paper's wall times;
- the peer (test_peer.py): the dam break in scc-sph and PySPH, wall time and
  front against Martin & Moyce (1952);
- the history of each case's full step over the saved runs.

Times are wall seconds; a run records its machine, threads and commit, and
those are printed next to its numbers.
"""
import functools
import json
import subprocess
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from solver.run import io  # noqa: E402
from solver.run.runner import MODEL_REVISION  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
RESULTS = ROOT / "benchmarks" / "results"
OUT = ROOT / "reports" / "benchmarks"

# Issue 7's targets on the 2-core machine (s, us, fractions).
STEP_TARGET_S = 0.060  # a full Mix 1 step at 23,581 particles
SEARCH_TARGET_US = 0.5  # neighbour search per particle per rebuild
FIBRE_TARGET = 0.10  # the fibre constraint's share of a Mix 4 step
FLAT_TARGET = 1.30  # largest over smallest cost per particle-step, 5,000 to 100,000
PAPER_S = {"mix1_paper_run": 40 * 3600.0, "mix4_paper_run": 65 * 3600.0}  # paper section 9.2: 40 h for 2.2 s of Mix 1, 65 h for 3 s with fibres
HEADLINE_TARGET_S = 600.0  # issue 4: the 2.2 s run in under 10 minutes
SIZES = (5_000, 23_581, 100_000)


def load(results=RESULTS):
    """Every saved run, oldest first: dicts with id, kind ('step', 'headline', ...), file, date, commit, benchmarks by name."""
    runs = []
    for path in sorted(Path(results).glob("*/*.json")):
        data = json.loads(path.read_text())
        stem = path.stem  # NNNN_name
        commit = data.get("commit_info", {})
        runs.append({
            "id": stem.split("_")[0], "name": stem.split("_", 1)[1], "file": path.relative_to(ROOT).as_posix(),
            "date": data["datetime"][:16].replace("T", " "),
            "commit": (commit.get("id") or "")[:7] + (" (modified)" if commit.get("dirty") else ""),
            "commit_time": commit.get("time") or "",
            "depth": _depth(commit.get("id") or ""),
            "benchmarks": {b["name"]: b for b in data["benchmarks"]},
        })
    return runs


def _default_threads(b):
    """Whether a benchmark ran on as many Numba threads as the machine has CPUs (the solver's default)."""
    e = b["extra_info"]
    return e.get("numba_threads") is None or e.get("numba_threads") == e.get("cpu_count")


@functools.cache
def _depth(commit):
    """Commits in the history up to ``commit`` (the order of the code, where commit times tie); 0 without git."""
    try:
        out = subprocess.run(["git", "rev-list", "--count", commit], cwd=ROOT, capture_output=True, text=True, timeout=10)
        return int(out.stdout) if out.returncode == 0 else 0
    except (OSError, ValueError, subprocess.SubprocessError):
        return 0


def _code_order(run):
    return run["depth"], run["commit_time"], run["id"]


def latest(runs, name):
    """(run, benchmark) of benchmark ``name`` on the newest code (history, then commit time, then run), default threads; (None, None) if none.

    A run of an older commit saved later (a parent measured for comparison) does not count as the latest.
    """
    for run in sorted(runs, key=_code_order, reverse=True):
        b = run["benchmarks"].get(name)
        if b is not None and _default_threads(b):
            return run, b
    return None, None


def _cite(run):
    return f"run {run['id']} ({run['date']}, commit {run['commit']})"


def _times(x, target):
    return f"met ({x / target:.2g} of it)" if x <= target else f"missed by {x / target:.3g} times"


def targets(runs):
    """Rows (target, measured, verdict, source) of issue 7's four targets."""
    rows = []
    run, b = latest(runs, "test_step[mix1-23581]")
    if b:
        rows.append(("full Mix 1 step at 23,581 particles <= 60 ms", f"{b['stats']['mean'] * 1e3:.0f} ms",
                     _times(b["stats"]["mean"], STEP_TARGET_S), _cite(run)))
    run, b = latest(runs, "test_neighbours[mix1-23581]")
    if b:
        us = b["stats"]["mean"] / b["extra_info"]["particles"] * 1e6
        rows.append(("neighbour search <= 0.5 us per particle per rebuild", f"{us:.2f} us ({b['extra_info']['particles']:,} particles)",
                     _times(us, SEARCH_TARGET_US), _cite(run)))
    run, b = latest(runs, "test_step[mix4-23581]")
    if b and "fibres" in b["extra_info"].get("split_mean_s", {}):
        share = b["extra_info"]["split_mean_s"]["fibres"] / b["stats"]["mean"]
        rows.append(("fibre constraint <= 10 % of a Mix 4 step", f"{100 * share:.2g} %", _times(share, FIBRE_TARGET), _cite(run)))
    for mix in ("mix1", "mix4"):
        costs = {n: latest(runs, f"test_step[{mix}-{n}]")[1] for n in SIZES}
        got = {n: b["extra_info"]["us_per_fluid_particle_step"] for n, b in costs.items() if b}
        if len(got) < len(SIZES):
            missing = ", ".join(f"{n:,}" for n in SIZES if n not in got)
            rows.append((f"{mix}: cost per particle-step flat within 30 % from 5,000 to 100,000", "—",
                         f"not measured at {missing} particles", "—"))
            continue
        ratio = max(got.values()) / min(got.values())
        rows.append((f"{mix}: cost per particle-step flat within 30 % from 5,000 to 100,000",
                     " / ".join(f"{got[n]:.0f}" for n in SIZES) + " us (largest / smallest " + f"{ratio:.2f})",
                     "met" if ratio <= FLAT_TARGET else f"missed ({ratio:.2f} > {FLAT_TARGET})",
                     ", ".join(sorted({f"run {latest(runs, f'test_step[{mix}-{n}]')[0]['id']}" for n in SIZES}))))
    return rows


def scaling_figure(runs):
    """Cost per fluid particle-step against fluid particles, and the split of each case's step."""
    cases = [(mix, n) for mix in ("mix1", "mix4") for n in SIZES if latest(runs, f"test_step[{mix}-{n}]")[1]]
    if not cases:
        return None, []
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(11, 3.8))
    rows = []
    parts = []
    for mix, marker in (("mix1", "o"), ("mix4", "s")):
        pts = [(latest(runs, f"test_step[{mix}-{n}]")[1]["extra_info"]) for n in SIZES if (mix, n) in cases]
        if pts:
            ax.plot([e["fluid_particles"] for e in pts], [e["us_per_fluid_particle_step"] for e in pts], marker=marker, label=mix.replace("mix", "Mix "))
    for mix, n in cases:
        run, b = latest(runs, f"test_step[{mix}-{n}]")
        e = b["extra_info"]
        split = e.get("split_mean_s", {})
        for p in split:
            if p not in parts:
                parts.append(p)
        rows.append((f"{mix.replace('mix', 'Mix ')}, {e['fluid_particles']:,}", e["particles_in_step"] if "particles_in_step" in e else None,
                     b["stats"]["mean"], e["us_per_fluid_particle_step"], split, e.get("numba_threads"), run["id"]))
    ax.axhline(STEP_TARGET_S / 23_581 * 1e6, color="grey", ls="--", label="target (60 ms at 23,581)")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("fluid particles")
    ax.set_ylabel("us per fluid particle-step")
    ax.legend(fontsize=8)
    ax.set_title("cost per particle-step")
    bottom = [0.0] * len(rows)
    for p in parts:
        vals = [r[4].get(p, 0.0) / r[2] for r in rows]
        bx.bar(range(len(rows)), vals, bottom=bottom, label=p)
        bottom = [a + v for a, v in zip(bottom, vals)]
    bx.set_xticks(range(len(rows)), [r[0] for r in rows], rotation=30, ha="right", fontsize=8)
    bx.set_ylabel("fraction of the step")
    bx.set_title("time split")
    bx.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    fig.tight_layout()
    return fig, rows


def threads(runs):
    """Rows (case, 1 thread s, 2 threads s, speed-up) from the latest runs of each thread count."""
    out = []
    names = sorted({n for r in runs for n in r["benchmarks"] if n.startswith("test_step[")})
    for name in names:
        by = {}
        for run in sorted(runs, key=_code_order):
            b = run["benchmarks"].get(name)
            if b and b["extra_info"].get("numba_threads") in (1, 2):
                by[b["extra_info"]["numba_threads"]] = (run, b)
        if 1 in by and 2 in by:
            one, two = by[1][1]["stats"]["mean"], by[2][1]["stats"]["mean"]
            out.append((name[len("test_step["):-1], one, two, one / two, f"runs {by[1][0]['id']} and {by[2][0]['id']}"))
    return out


def headline(runs):
    """Rows of every saved headline run, the latest of each name."""
    rows = []
    names = sorted({n for r in runs if r["name"].startswith("headline") for n in r["benchmarks"]})
    for name in names:
        run, b = latest(runs, name)
        e = b["extra_info"]
        key = name[name.find("[") + 1:-1]
        rows.append((key, e, run))
    return rows


def _cases(runs, prefix):
    """The parameters of every saved benchmark named ``prefix[...]``, in the order they were first saved."""
    seen = {}
    for run in runs:
        for name in run["benchmarks"]:
            if name.startswith(prefix + "["):
                seen.setdefault(name[len(prefix) + 1:-1], None)
    return list(seen)


def creep(runs, test="test_creep_step_23581"):
    """Rows (case, mean s, Picard iterates, viscous PCG, error, run) of the latest creeping-sheet step of each case
    of ``test`` (the constructed sheet's, or ``test_creep_run_step_23581``, the figure run's own)."""
    rows = []
    for case in _cases(runs, test):
        run, b = latest(runs, f"{test}[{case}]")
        e = b["extra_info"]
        rows.append((case, b["stats"]["mean"], e["picard_iterates"][0], e["viscous_pcg_iterations"][0],
                     e["first_step_rms_error_vs_reference"], run))
    return rows


def creep_steps(runs):
    """(factor, extra_info, run) of the latest creeping-sheet step study at each step factor, finest first."""
    rows = []
    for factor in sorted(_cases(runs, "test_creep_time_step_23581"), key=float):
        run, b = latest(runs, f"test_creep_time_step_23581[{factor}]")
        rows.append((float(factor), b["extra_info"] | {"wall_s": b["stats"]["mean"]}, run))
    return rows


def _model(extra):
    """'current', or which earlier model revision a headline run is of."""
    rev = extra.get("model_revision")
    if rev == MODEL_REVISION:
        return "current"
    return f"earlier: {rev}" if rev else "earlier (before revisions were recorded, 2026-12-17)"


PEER_CODES = ("scc-sph", "pysph")


def peer(runs):
    """{code: (run, extra_info)} of the latest peer benchmark of each code."""
    out = {}
    for code in PEER_CODES:
        run, b = latest(runs, f"test_peer[{code}]")
        if b is not None:
            out[code] = (run, b["extra_info"])
    return out


def peer_figure(found):
    """The front Z = x / a against T = t sqrt(2 g / a) of each code, with Martin & Moyce's points."""
    from benchmarks.dambreak import MARTIN_MOYCE

    fig, ax = plt.subplots(figsize=(5.5, 3.8))
    for code, (_, e) in found.items():
        ax.plot(e["front"]["T"], e["front"]["Z"], label=f"{e['code']} ({e['fluid_particles']:,} fluid particles)")
    ax.plot(MARTIN_MOYCE[:, 0], MARTIN_MOYCE[:, 1], "ko", label="Martin & Moyce (1952), a = 2.25 in")
    ax.set_xlabel("T = t sqrt(2 g / a)")
    ax.set_ylabel("Z = front / a")
    ax.set_xlim(0.0, max(e["simulated_T"] for _, e in found.values()) + 0.2)
    ax.legend(fontsize=8)
    ax.set_title("dam break, n^2 = 2")
    fig.tight_layout()
    return fig


def history(runs):
    """{case: [(run id, date, commit, mean s)]} of every saved test_step."""
    out = {}
    for run in runs:
        for name, b in run["benchmarks"].items():
            if name == "test_step":  # runs 0001-0003, before the slump cases: the column alone
                name = "test_step[column-23600]"
            if name.startswith("test_step["):
                out.setdefault(name[len("test_step["):-1], []).append((run["id"], run["date"], run["commit"], b["stats"]["mean"]))
    return out


def _f(x, fmt):
    return "—" if x is None else format(x, fmt)


def page(runs):
    """The page's Markdown and its figures [(file name, figure)]."""
    lines = ["# Benchmarks", ""]
    lines += ["Written by `python -m benchmarks.page` (run by `make bench` and `make bench-headline`) from the saved "
              "runs under `benchmarks/results/`; what each benchmark times is in `benchmarks/README.md`, with links to the profiles "
              "that say where the time goes. On this machine the two vCPUs give the throughput of about one core "
              "(benchmarks/README.md, Machine): read the numbers as a one-core record.", ""]
    lines += ["## Targets (issue 7)", "", "| target | measured | verdict | source |", "|---|---|---|---|"]
    lines += [f"| {a} | {b} | {c} | {d} |" for a, b, c, d in targets(runs)]
    figs = []
    fig, rows = scaling_figure(runs)
    if rows:
        parts = []
        for r in rows:
            parts += [p for p in r[4] if p not in parts]
        lines += ["", "## Cost per particle-step and its split", "",
                  "The latest run of each slump case: the state a few steps into the cone's lift, one full step "
                  "(`test_step`), mean over its rounds.", "",
                  "| case | particles in the step | step (s) | us per fluid particle-step | " + " | ".join(parts) + " | threads | run |",
                  "|---|---|---|---|" + "---|" * len(parts) + "---|---|"]
        for case, n_step, mean, us, split, nt, rid in rows:
            shares = " | ".join(f"{100 * split[p] / mean:.0f} %" if p in split else "—" for p in parts)
            lines.append(f"| {case} | {_f(n_step, ',')} | {mean:.3f} | {us:.0f} | {shares} | {nt} | {rid} |")
        figs.append(("scaling.png", fig))
        lines += ["", "![cost per particle-step and the split](scaling.png)"]
    lines += ["", "## One against two threads", ""]
    rows = threads(runs)
    if rows:
        lines += ["| case | 1 thread (s) | 2 threads (s) | speed-up | runs |", "|---|---|---|---|---|"]
        lines += [f"| {c} | {a:.3f} | {b:.3f} | {s:.2f} | {r} |" for c, a, b, s, r in rows]
    else:
        lines += ["No saved run has one Numba thread yet: `NUMBA_NUM_THREADS=1 make bench BENCH_SAVE=step-1thread` records it."]
    lines += ["", "## Headline runs (`test_headline.py`)", ""]
    rows = headline(runs)
    if rows:
        lines += ["| run | simulated (s) | wall time | steps | mean dt (ms) | pressure PCG per step | t500 (s) | spread at the end (mm) | stopped | paper | model | source |",
                  "|---|---|---|---|---|---|---|---|---|---|---|---|"]
        for key, e, run in rows:
            wall = e["wall_time_s"]
            paper = PAPER_S.get(key)
            against = f"{paper / 3600:.0f} h: {paper / wall:.0f} times faster" if paper else "—"
            if key == "mix1_paper_run":
                against += f"; target {HEADLINE_TARGET_S / 60:.0f} min: {_times(wall, HEADLINE_TARGET_S)}"
            if key == "mix1_figure_run":  # the paper's run also went to 17 s; its wall time is given to 2.2 s only
                to_paper = e.get("cost_to_2.2_s")
                against = (f"to 2.2 s {to_paper[1]:,.0f} s: 40 h {PAPER_S['mix1_paper_run'] / to_paper[1]:.0f} times faster" if to_paper
                           else "40 h to 2.2 s; this run's cost to 2.2 s is not recorded (its frames there predate the record)")
            stopped = "—" if e.get("stopped") is None else (f"yes, at {e['stop_time_s']:.2f} s" if e["stopped"] else "no")
            handed = e.get("handover")
            simulated = (f"{e['simulated_s']:.2f} in 3D, then the sheet to {handed['sheet_end_s']:.0f}" if handed
                         else f"{e['simulated_s']:.2f}")
            if handed:
                against = f"the 3D part {handed['three_d_wall_time_s']:,.0f} s, the sheet {handed['sheet_wall_time_s']:.1f} s"
            lines.append(f"| {key} | {simulated} | {wall:,.0f} s ({wall / 3600:.2f} h) | {e['steps']:,} | "
                         f"{1e3 * e['dt_s']['mean']:.2f} | {e['pcg_iterations']['mean']:.0f} | {_f(e.get('t500_s'), '.2f')} | "
                         f"{_f(1e3 * e['final_spread_m'] if e.get('final_spread_m') is not None else None, '.0f')} | {stopped} | {against} | "
                         f"{_model(e)} | {_cite(run)} |")
        lines += ["", "A run of an earlier model revision (solver/run/runner.py, `MODEL_REVISION`) is not of the physics the solver "
                  "runs now: its cost and its slump numbers are a record, not the current solver's (`make bench-headline` "
                  "runs it afresh)."]
    else:
        lines += ["No headline run is saved yet (`make bench-headline`)."]
    lines += ["", "## The peer: a dam break in scc-sph and in PySPH (`test_peer.py`)", ""]
    found = peer(runs)
    if found:
        lines += ["The same 3D Newtonian dam break (benchmarks/dambreak.py: Martin & Moyce's n^2 = 2 column of water, "
                  "a = 2.25 in, the same fluid lattice) in both codes, to the same physical time, one after the other on "
                  "this machine; the wall time is that of the time steps (compilation excluded). The front error is the "
                  "RMS of Z(T_i) - Z_i over Martin & Moyce's points within the run, in units of a.", "",
                  "| code | fluid / wall particles | simulated T (s) | steps | wall time of the steps (s) | s per step | "
                  "front error (a) | source |", "|---|---|---|---|---|---|---|---|"]
        for code, (run, e) in found.items():
            lines.append(f"| {e['code']} | {e['fluid_particles']:,} / {e['wall_particles']:,} | {e['simulated_T']:.2f} "
                         f"({e['simulated_s']:.3f}) | {e['steps']:,} | {e['wall_time_s']:.1f} | {e['wall_per_step_s']:.3f} | "
                         f"{_f(e['front_error'], '.3f')} | {_cite(run)} |")
        if len(found) == len(PEER_CODES):
            ours, theirs = found["scc-sph"][1], found["pysph"][1]
            ratio = ours["wall_time_s"] / theirs["wall_time_s"]
            lines += ["", f"Wall-time ratio scc-sph / PySPH: **{ratio:.2f}** "
                      f"({'scc-sph faster' if ratio < 1 else 'PySPH faster'}, by {max(ratio, 1 / ratio):.2f} times)."]
        figs.append(("peer_front.png", peer_figure(found)))
        lines += ["", "![the front of each code against Martin & Moyce](peer_front.png)"]
    else:
        lines += ["No peer run is saved yet (`make bench-peer`)."]
    lines += ["", "## The creeping sheet (`test_creep.py`)", "",
              "One step of the late Mix 1 sheet at the paper's resolution (benchmarks/creep.py: 23,380 particles, 730 mm "
              "across, 13 mm deep), per candidate; the error is the first step's rms distance from a reference step "
              "(Picard to 1e-6, PCG to 1e-8) against the rms speed. What was chosen and why: benchmarks/journal/2026-12-25-creeping-sheet.md, "
              "\"The creeping sheet\".", ""]
    rows = creep(runs)
    if rows:
        lines += ["| case | step (s) | Picard iterates | viscous PCG iterations | per iterate | error | source |",
                  "|---|---|---|---|---|---|---|"]
        lines += [f"| {c} | {m:.2f} | {p} | {g:,} | {g / p:.0f} | {err:.1e} | {_cite(run)} |" for c, m, p, g, err, run in rows]
    else:
        lines += ["No creeping-sheet run is saved yet (`make bench`)."]
    rows = creep(runs, "test_creep_run_step_23581")
    if rows:
        lines += ["", "The same for the Mix 1 figure run's own sheet (benchmarks/creep.py, `RUN_FIXTURE`: 23,581 particles, "
                  "stretching throughout, its provenance in the file), `test_creep_run_step_23581`:", "",
                  "| case | step (s) | Picard iterates | viscous PCG iterations | per iterate | error | source |",
                  "|---|---|---|---|---|---|---|"]
        lines += [f"| {c} | {m:.2f} | {p} | {g:,} | {g / p:.0f} | {err:.1e} | {_cite(run)} |" for c, m, p, g, err, run in rows]
    steps = creep_steps(runs)
    if steps:
        lines += ["", "The same sheet for 0.3 s at fractions and multiples of the force criterion's step (the density relaxation "
                  "time held at the force criterion's): the rim's (r > 0.33 m) mean radial creep per 0.1 s. The sheet, "
                  "13.1 mm deep, is under the depth that the yield stress holds (14.4 mm).", "",
                  "| step | dt (ms) | steps | Picard iterates | viscous PCG | wall per simulated s | rim dr per 0.1 s (um) | source |",
                  "|---|---|---|---|---|---|---|---|"]
        for factor, e, run in steps:
            dr = ", ".join(f"{1e6 * x:+.1f}" for x in e["rim_mean_dr_m"])
            lines.append(f"| {factor:g} x | {1e3 * factor * e['force_time_s']:.2f} | {e['steps']} | {e['picard']:,} | "
                         f"{e['viscous_pcg']:,} | {e['wall_s'] / e['windows_s'][-1]:.0f} s | {dr} | {_cite(run)} |")
    lines += ["", "## History of the full step", "", "Each saved `test_step`, mean in s (the host's speed varies by up to two "
              "times between sessions: benchmarks/README.md).", ""]
    hist = history(runs)
    ids = sorted({rid for v in hist.values() for rid, *_ in v})
    lines += ["| case | " + " | ".join(ids) + " |", "|---|" + "---|" * len(ids)]
    for case, vals in sorted(hist.items()):
        by = {rid: mean for rid, _, _, mean in vals}
        lines.append(f"| {case} | " + " | ".join(_f(by.get(i), ".3f") for i in ids) + " |")
    lines += ["", "| run | date | commit | file |", "|---|---|---|---|"]
    lines += [f"| {r['id']} | {r['date']} | {r['commit']} | `{r['file']}` |" for r in runs]
    return "\n".join(lines) + "\n", figs


def write(out=OUT, results=RESULTS):
    """Write index.md and its figures under ``out``; returns the page path."""
    text, figs = page(load(results))
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    for name, fig in figs:
        io.write_figure_atomic(out / name, fig)
        plt.close(fig)
    io.write_text_atomic(out / "index.md", text)
    return out / "index.md"


if __name__ == "__main__":
    print(write(*(Path(a) for a in sys.argv[1:2])))
