"""# Table 1: the four mixes, and Eq. (1) for the fibre mixes' viscosities

**What it checks.** That `validation/mixes.toml` holds Table 1 as printed, that
the table is consistent with itself, and that the paper's Eq. (1) gives the
fibre mixes' plastic viscosities from the fibre-free ones, as the paper says
it did (section 2, after Ghanbari & Karihaloo 2009).

**Problem.** Eq. (1):

    eta = eta_NF { (1 - phi_f) + pi phi_f l_d^2 / (3 ln(2 l_d)) },

with the Dramix fibre's aspect ratio l_d = 54.5 (30 mm / 0.55 mm; the
diameter is not printed in this paper) and eta_NF the viscosity of the same
mix without fibres: Mix 1 for Mix 2 and Mix 3 for Mix 4 (their constituents
are the same in Table 1; the paper does not name eta_NF). The table's own
consistency: the fibre mixes' densities against the fibre-free ones with
phi_f of their volume replaced by steel at 7800 kg/m^3.

**Reference.** Table 1 as printed:

| | Mix 1 | Mix 2 | Mix 3 | Mix 4 |
|---|---|---|---|---|
| density (kg/m^3) | 2454 | 2480.7 | 2242.4 | 2381.4 |
| plastic viscosity (Pa s) | 9.77 | 42.1 | 3.1 | 54.3 |
| t500 (s) | 2.2 | 3 | 3 | 3 |
| final spread (mm) | 805 | 760 | 910 | 850 |

**Setup.** No simulation and no resolution: the case reads
`validation/mixes.toml` and evaluates Eq. (1) and the density rule on its
values; the quick and full levels are the same.

**Tolerances.**

- Eq. (1) against the printed value within what the printing allows. The
  input eta_NF is known to half a unit of its last printed digit, which
  Eq. (1) multiplies by its factor, and the output is printed to 0.1 Pa s:
  Mix 2: 4.31 x 0.005 + 0.05 = 0.07 Pa s; Mix 4: 17.55 x 0.05 + 0.05 =
  0.93 Pa s.
- The fibre mixes' densities against the fibre-free ones with phi_f of their
  volume replaced by steel: within the printed 0.1 kg/m^3.
"""
from validation import mixes
from cases.framework import Result

PRINTED = {  # Table 1: density (kg/m^3), plastic viscosity (Pa s), t500 (s), spread (mm)
    "mix1": (2454.0, 9.77, 2.2, 805.0), "mix2": (2480.7, 42.1, 3.0, 760.0),
    "mix3": (2242.4, 3.1, 3.0, 910.0), "mix4": (2381.4, 54.3, 3.0, 850.0),
}
HALF_DIGIT = {"mix2": 0.005, "mix4": 0.05}  # half a unit of the last printed digit of eta_NF (9.77, 3.1)


def run(level):
    res = Result("table1", level)
    data = mixes.load()
    lines = ["| mix | density (kg/m^3) | eta (Pa s) | t500 (s) | final spread (mm) | fibres (%) | f'c (MPa) |",
             "|---|---|---|---|---|---|---|"]
    for key, m in data.items():
        lines.append(f"| {m.name} | {m.density:g} | {m.table_viscosity:g} | {m.t500_s:g} | {m.spread_mm:g} | "
                     f"{100 * m.fibre_volume_fraction:g} | {m.compressive_strength_mpa:g} |")
        stored = (m.density, m.table_viscosity, m.t500_s, m.spread_mm)
        res.check(f"{m.name}: largest difference from Table 1 as printed (density, eta, t500, spread)",
                  max(abs(a - b) for a, b in zip(stored, PRINTED[key])), 0.0)
    lines += ["", "## Eq. (1)", "", "| mix | from | eta_NF (Pa s) | phi_f | factor | Eq. (1) (Pa s) | Table 1 (Pa s) | difference | allowed by the printing |",
              "|---|---|---|---|---|---|---|---|---|"]
    for key in ("mix2", "mix4"):
        m = data[key]
        base = data[m.fibre_free_counterpart]
        eta = mixes.recomputed_viscosity(data, key)
        factor = eta / base.table_viscosity
        allowed = factor * HALF_DIGIT[key] + 0.05
        lines.append(f"| {m.name} | {base.name} | {base.table_viscosity:g} | {m.fibre_volume_fraction:g} | {factor:.4f} | "
                     f"{eta:.2f} | {m.table_viscosity:g} | {eta - m.table_viscosity:+.2f} | {allowed:.2f} |")
        res.check(f"{m.name}: abs(Eq. (1) - Table 1) (Pa s)", abs(eta - m.table_viscosity), allowed)
        rho = (1 - m.fibre_volume_fraction) * base.density + m.fibre_volume_fraction * m.fibre.density
        res.check(f"{m.name}: abs(density - ({base.name} with phi_f of steel)) (kg/m^3)", abs(rho - m.density), 0.1)
    lines += ["", "Mix 2 is reproduced to Table 1's last digit. Mix 4 comes out 0.11 Pa s (0.2 %) above 54.3:",
              "an unrounded eta_NF = 3.094 Pa s would give 54.3, so the paper most likely used Mix 3's viscosity",
              "before rounding (validation/mixes.py)."]
    res.markdown("\n".join(lines))
    return res
