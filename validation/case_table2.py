"""# Table 2: Mix 1's large aggregates as particles of their own

**What it checks.** That the particle classes of paper section 7 come out of
first principles as Table 2 prints them (solver/effects/aggregates.py).

**Problem.** A class k of spheres of diameter d_k, density rho_k and volume
fraction phi_k of the cone's volume V has n_k = round(phi_k V / (pi d_k^3 / 6))
particles, each of assigned volume (pi d_k^3 / 6) rho_k / rho (its mass over
the continuum's density, section 5). The paste takes the other N - sum n_k
particles and the rest of the volume, at the density rho_p = (rho - sum phi_k
rho_k) / (1 - sum phi_k).

**Reference.** Table 2 as printed:

| class | particles | assigned volume (mm^3) |
|---|---|---|
| paste, at 2332.4 kg/m^3 | 19,750 | 195.79 |
| 10 mm aggregates | 1,575 | 597.42 |
| 8 mm aggregates | 2,256 | 305.88 |

**Setup.** Mix 1: rho = 2454 kg/m^3, N = 23,581 particles in the Abrams cone,
V = pi H (R^2 + R r + r^2) / 3 = 5.4978e-3 m^3; 10 mm and 8 mm limestone at
2800 kg/m^3, 15 % and 11 % by volume (section 7, from the sieve analysis).
At the full level the scene itself is built too (`validation/scenes/mix1.toml`:
the `aggregates` effect and the random fill, which holds N exactly; built
without its packing, which moves no tag) and its particles are counted.

**Tolerances.** Exact: the counts equal, the volumes and the paste density
equal to their printed digits (within half a unit of the last one). The exact
cone volume is the one that reproduces Table 2: with the paper's rounded
V = 5.498e-3 m^3 the paste would get 195.796 mm^3, printed 195.80.
"""

from solver.scene.templates.abrams import cone_volume
from solver.effects.aggregates import classes
from validation import mixes
from cases.framework import Result

PARTICLES = 23581
PRINTED = [(19750, 195.79), (1575, 597.42), (2256, 305.88)]  # paste, 10 mm, 8 mm
PASTE_DENSITY = 2332.4


def run(level):
    res = Result("table2", level)
    m = mixes.load()["mix1"]
    big = m.aggregates
    found = classes(cone_volume({}), PARTICLES, m.density, [a.diameter for a in big], [a.density for a in big],
                    [a.volume_fraction for a in big])
    names = ["particles < 8 mm (paste)", "aggregates, 10 mm", "aggregates, 8 mm"]
    lines = ["| class | density (kg/m^3) | volume fraction | particles: Table 2 | here | assigned volume (mm^3): Table 2 | here |",
             "|---|---|---|---|---|---|---|"]
    for name, c, (n, v) in zip(names, found, PRINTED):
        here = 1e9 * c.assigned_volume
        lines.append(f"| {name} | {c.density:.1f} | {c.volume_fraction:.2f} | {n} | {c.particles} | {v:.2f} | {here:.3f} |")
        res.check(f"{name}: abs(particles - Table 2)", abs(c.particles - n), 0)
        res.check(f"{name}: abs(assigned volume - Table 2) (mm^3)", abs(here - v), 0.005)
    res.check("paste density: abs(rho_p - Table 2) (kg/m^3)", abs(found[0].density - PASTE_DENSITY), 0.05)
    if level == "full":
        from solver import scene
        from solver.step.simulation import Simulation

        st = Simulation(scene.load("validation/scenes/mix1.toml", ["resolution.packing=0"])).state
        fluid = st.kind == 0
        counted = [int((fluid & (st.tag == k)).sum()) for k in range(3)]
        lines += ["", f"In the scene (Mix 1 with the aggregates, random fill): {counted[0]:,} paste, {counted[1]:,} of 10 mm and "
                  f"{counted[2]:,} of 8 mm particles, {int(fluid.sum()):,} in all."]
        for name, n, (printed, _) in zip(names, counted, PRINTED):
            res.check(f"scene: {name}: abs(particles - Table 2)", abs(n - printed), 0)
        res.check("scene: abs(assigned volumes' sum / V - 1)", abs(st.vol[fluid].sum() / cone_volume({}) - 1), 1e-12)
    res.markdown("\n".join(lines))
    return res
