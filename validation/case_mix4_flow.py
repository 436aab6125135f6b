"""# Figs. 14-16: the slump flow of Mix 4 (2.5 % steel fibres) at 0.2 s, 3 s and 17 s, both lift speeds

**What the paper shows** (section 9.2). Mix 4 (Table 1: tau0 = 200 Pa, eta =
54.3 Pa s, rho = 2381.4 kg/m^3, 2.5 % of Dramix fibres 30 mm long), the mix
with the most fibres: 590 at 23,581 particles, 1,180 end particles (Table 3).
Figs. 14, 15 and 16 show it after 0.2 s, 3 s and 17 s at both lift speeds; the
text makes the same statements as for Mix 2 (t500 = 3 s as in the laboratory,
fibres homogeneous at all times, the lift speed visible at 0.2 s only).

**How it is regenerated, compared and with which tolerances**: as Mix 2's page
(`case_mix2_flow.py`), with `validation/scenes/mix4.toml`; the quick level
has 25 fibres. With five times Mix 2's fibres the homogeneity check has five
times the ends, and so a KS critical value sqrt(5) smaller.
"""

from . import slumpcase

SCENE = "mix4.toml"
TIMES = (0.2, 3.0, 17.0)  # Figs. 14, 15 and 16
PAPER = [(3.0, 500.0, "paper and Table 1: 500 mm at 3 s")]


def RUNS(level):
    return slumpcase.runs(SCENE, level)


def run(level):
    return slumpcase.figure_case("mix4_flow", SCENE, TIMES, level, paper=PAPER, fibre_set=True)
