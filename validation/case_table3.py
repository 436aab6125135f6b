"""# Table 3: the fibres of Mixes 2 and 4 as pairs of end particles

**What it checks.** That the fibre particles of paper sections 8 and 9.2 come
out of first principles as Table 3 prints them (solver/effects/fibres.py).

**Problem.** With N particles in the cone's volume V, the resolution V / N
(233.15 mm^3), a fibre volume fraction phi_f, steel at rho_s = 7800 kg/m^3 and
the mix's density rho,

    fibres n = round(phi_f V / (V / N)),  2 n end particles,
    each of assigned volume rho_s phi_f V / (2 n) / rho

(half a fibre's steel mass over the continuum's density, section 5).

**Reference.** Table 3 as printed:

| | Mix 2 | Mix 4 |
|---|---|---|
| fibres | 118 | 590 |
| end particles | 236 | 1,180 |
| assigned volume (mm^3) | 366.20 | 381.52 |

**Setup.** N = 23,581, V = pi H (R^2 + R r + r^2) / 3 = 5.4978e-3 m^3;
Mix 2: phi_f = 0.5 %, rho = 2480.7 kg/m^3; Mix 4: 2.5 %, 2381.4 kg/m^3
(Table 1). At the full level the scenes themselves are built
(`validation/scenes/mix2.toml`, `mix4.toml`, random fill) and their fibres
counted.

**Tolerances.**

- The counts exact.
- The volumes within 0.02 %. They come out 366.24 and 381.51 mm^3
  (+0.011 %, -0.002 %), and no single rule with Table 1's densities gives
  both printed values.

Nothing is tuned to match; the difference is most likely the paper's rounding
of Mix 2's density. The steel per end is the same in both mixes
(0.005 / 118 = 0.025 / 590), so the two volumes' ratio is a density ratio:
printed 381.52 / 366.20 = 1.04184, Table 1's 2480.7 / 2381.4 = 1.04170. Mix
2's printed value implies rho = 2481.0 kg/m^3 (Mix 4's 2381.35, the density
that Table 1's constituents give, 2381.3).
"""
from solver.core import species
from solver.effects import fibres
from solver.scene.templates.abrams import cone_volume
from validation import mixes
from cases.framework import Result

PARTICLES = 23581
PRINTED = {"mix2": (118, 236, 366.20), "mix4": (590, 1180, 381.52)}


def run(level):
    res = Result("table3", level)
    data = mixes.load()
    lines = ["| mix | phi_f | fibres: Table 3 | here | end particles: Table 3 | here | assigned volume (mm^3): Table 3 | here | difference |",
             "|---|---|---|---|---|---|---|---|---|"]
    for key, (nf, ne, v) in PRINTED.items():
        m = data[key]
        n, ends, vol = fibres.counts(cone_volume({}), PARTICLES, m.fibre_volume_fraction, m.fibre.density, m.density)
        here = 1e9 * vol
        lines.append(f"| {m.name} | {m.fibre_volume_fraction:g} | {nf} | {n} | {ne} | {ends} | {v:.2f} | {here:.3f} | {100 * (here / v - 1):+.4f} % |")
        res.check(f"{m.name}: abs(fibres - Table 3)", abs(n - nf), 0)
        res.check(f"{m.name}: abs(end particles - Table 3)", abs(ends - ne), 0)
        res.check(f"{m.name}: abs(assigned volume / Table 3 - 1)", abs(here / v - 1), 2e-4)
        if level == "full":
            from solver import scene
            from solver.step.simulation import Simulation

            st = Simulation(scene.load(f"validation/scenes/{key}.toml", ["resolution.packing=0"])).state
            tags = st.tag[species.is_fibre_end(st.tag)]
            lines.append(f"| {m.name}, the scene ({int((st.kind == 0).sum()):,} particles) | | | {len(set(tags))} | | {len(tags)} | | | |")
            res.check(f"scene {m.name}: abs(fibres - Table 3)", abs(len(set(tags)) - nf), 0)
    res.markdown("\n".join(lines))
    return res
