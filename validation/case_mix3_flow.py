"""# Mix 3, which the paper does not simulate: its slump flow at 0.2 s, at 500 mm and at 17 s, both lift speeds

**Why.** Mix 3 (Table 1: tau0 = 200 Pa, eta = 3.1 Pa s, rho = 2242.4 kg/m^3,
no fibres) is the fibre-free counterpart of Mix 4: Eq. (1) gives Mix 4's
plastic viscosity from it (`case_table1.py`). The paper measured it (t500 =
3 s, final spread 910 mm) but did not simulate it. This page is the figure set
the paper would have printed for it, Figs. 6-8's times (0.2 s, the moment the
spread reaches 500 mm, 17 s), and the worked example of `validation/README.md`
(how to add a case).

**How it is regenerated.** `validation/scenes/mix3.toml` (random fill, packed,
the paper's friction, no aggregate particles: the paper resolved Table 2's
classes for Mix 1 only), `cone.lift_speed` 0.15 and 1 m/s, to 17 s; the runs
are shared with `case_results.py`. Level `quick`: 1,000 particles, 0.25 s.
Until the wall contact was made unilateral (solver/projection.py,
`projection.wall_contact`) the quick runs stopped at 0.2 s: the 1 m/s cone
held a lump of this mix by suction, and after 0.2 s it could blow up.

**Comparison and tolerances.** What holds of every slump run and the
lift-speed effect, as for Mix 1 (`case_mix1_flow.py`). t500 and the final
spread against Table 1 are on the results page.
"""

from . import slumpcase

SCENE = "mix3.toml"
TIMES = (0.2, "t500", 17.0)  # the times of Figs. 6-8
PAPER = [(3.0, 500.0, "Table 1: 500 mm at 3 s")]


def RUNS(level):
    return slumpcase.runs(SCENE, level)


def run(level):
    return slumpcase.figure_case("mix3_flow", SCENE, TIMES, level, paper=PAPER)
