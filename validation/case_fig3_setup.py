"""# Fig. 3: the boundary set-up of the slump scene, drawn from the scene itself

**What it checks.** That the slump scene, built as a run builds it (the slump
template's cone and plate, their dummy layers, the random fill), has the
boundary set-up of the paper's Fig. 3: the dummy layers of each wall, the
concrete's volume, and every particle on its side of the walls.

**Problem** (paper section 6, Fig. 3). The concrete in the Abrams cone
(EN 12350-8: 200 mm base, 100 mm top, 300 mm high, 5.498e-3 m^3) on the base
plate. Three kinds of boundary condition:

- zero pressure on the free surface;
- a Dirichlet condition on the velocity at the walls of the cone and the
  plate (with the sliding friction of c_f = 0.55 N s/m);
- a zero normal pressure gradient at the walls for the pressure Poisson
  equation.

The walls are dummy particles.

**Reference.** No closed form: the paper's Fig. 3, the slump scene's
specification (issue 4) and the cone's exact volume stand in for it.

**Setup.** `validation/scenes/mix1.toml` is built as a run builds it
(`Simulation(scene)`), without the packing relaxation, which moves the
concrete's particles but not the set-up. Full level: the paper's 23,581
particles; quick level: 1,000.

**Comparison.** The figure is the vertical section through the cone's axis
(|y| <= 0.6 r0): every particle drawn where it is, coloured by what it is,
and the conditions each wall carries as the scene states them.

**Tolerances** (what the set-up must be; tolerances are round-off or the
fill's own half spacing):

| quantity | tolerance | why |
|---|---|---|
| dummy layers of the plate and of the cone | 4 each | the slump scene's specification (issue 4), as the paper's Fig. 3 draws them |
| the concrete's assigned volumes against the cone's exact volume | 1e-9 relative | the volumes are the cone's, split over the particles (solver/effects/aggregates.py keeps the sum) |
| every concrete particle inside the cone | signed distance <= 0 | the fill keeps r0 / 2 inside the surface |
| every dummy particle outside the concrete's region | signed distance >= 0 | the walls lie outside the cone's surface (container) or below the plate's (solid) |
"""
import numpy as np

from solver.core import geometry
from solver import scene
from solver.core.particles import FLUID
from solver.step.simulation import Simulation

from cases import sweep

LEVELS = {"quick": ["resolution.particles=1000"], "full": []}
LAYERS = 4


def _levels(values, r0):
    """Distinct values to a tenth of a spacing."""
    return np.unique(np.round(np.asarray(values) / (0.1 * r0)))


def run(level):
    import matplotlib.pyplot as plt

    from cases.framework import Result

    res = Result("fig3_setup", level)
    sc = scene.load(sweep.SCENES / "mix1.toml", LEVELS[level] + ["resolution.packing=0"] +
                    (['effects=["gravity", "viscosity"]'] if level == "quick" else []))
    sim = Simulation(sc)
    st, r0 = sim.state, sim.dx
    fluid = st.kind == FLUID
    plate, cone = (~fluid) & (st.wall == 0), (~fluid) & (st.wall == 1)
    cone_shape = geometry.make_shape(sc["fluid"][0])
    res.check(f"abs(dummy layers of the plate (distinct heights) - {LAYERS})", abs(len(_levels(st.x[plate, 2], r0)) - LAYERS), 0.0)
    res.check(f"abs(dummy layers of the cone (distinct distances from its surface) - {LAYERS})",
              abs(len(_levels(cone_shape.sdf(st.x[cone]), r0)) - LAYERS), 0.0)
    c = sc["fluid"][0]
    volume = np.pi * c["height"] * (c["radius_bottom"] ** 2 + c["radius_bottom"] * c["radius_top"] + c["radius_top"] ** 2) / 3
    res.check("abs(sum of the concrete's assigned volumes / the cone's volume - 1)", abs(st.vol[fluid].sum() / volume - 1.0), 1e-9)
    res.check("largest signed distance of a concrete particle from the cone's surface (m)", float(cone_shape.sdf(st.x[fluid]).max()), 0.0)
    res.check("smallest signed distance of a cone dummy particle from the cone's surface (m)",
              float(cone_shape.sdf(st.x[cone]).min()), 0.0, op=">=")
    res.check("highest plate dummy particle (m; the plate's surface is z = 0)", float(st.x[plate, 2].max()), 0.0)

    walls = sc["wall"]
    lines = ["| part | particles | condition | friction coefficient (Pa s/m) | velocity (m/s) |", "|---|---|---|---|---|",
             f"| concrete (the fluid) | {int(fluid.sum())} | free surface: p = 0 where the kernel support is not full | — | at rest |",
             f"| base plate, {LAYERS} dummy layers | {int(plate.sum())} | {walls[0]['condition']} | {walls[0]['friction_coefficient']:g} | 0 |",
             f"| cone, {LAYERS} dummy layers | {int(cone.sum())} | {walls[1]['condition']} | {walls[1]['friction_coefficient']:g} | "
             f"{walls[1]['velocity'][2]:g} upwards, until lifted {walls[1]['travel']:g} m |"]
    res.markdown(f"## The set-up ({level} level: r0 = {1000 * r0:.2f} mm)\n\n" + "\n".join(lines) +
                 "\n\nAt every wall the pressure equation takes a zero normal gradient (the dummy particles carry the "
                 "pressure of the concrete next to them); the velocity condition is the wall's.")

    fig, axes = plt.subplots(1, 2, figsize=(11, 5.2), gridspec_kw={"width_ratios": [1.4, 1]})
    band = np.abs(st.x[:, 1]) <= 0.6 * r0  # the lattices of the plate sit at y = +-r0 / 2
    for ax, lim in zip(axes, [(-0.3, 0.3, -4.5 * r0, 0.38), (0.1 - 6 * r0, 0.1 + 6 * r0, -4.5 * r0, 6 * r0)]):
        for mask, colour, text in ((fluid, "0.65", "concrete"), (plate, "tab:brown", "plate: " + walls[0]["condition"]),
                                   (cone, "tab:blue", "cone: " + walls[1]["condition"] + ", lifted")):
            m = mask & band
            ax.scatter(st.x[m, 0], st.x[m, 2], s=3 if lim[1] - lim[0] > 0.5 else 12, c=colour, label=text, lw=0)
        ax.set_xlim(lim[0], lim[1])
        ax.set_ylim(lim[2], lim[3])
        ax.set_aspect("equal")
        ax.set_xlabel("x (m)")
        ax.set_ylabel("z (m)")
    axes[0].annotate("free surface: p = 0", (0.0, 0.30), xytext=(0.05, 0.35), fontsize=8, arrowprops={"arrowstyle": "->"})
    axes[0].annotate(f"cone wall: {walls[1]['condition']}, dp/dn = 0, moves up at {walls[1]['velocity'][2]:g} m/s",
                     (0.075, 0.15), xytext=(-0.05, 0.32), fontsize=8, arrowprops={"arrowstyle": "->"})
    axes[0].annotate(f"base plate: {walls[0]['condition']}, dp/dn = 0", (0.2, -0.01), xytext=(0.12, 0.06), fontsize=8,
                     arrowprops={"arrowstyle": "->"})
    axes[0].legend(fontsize=7, loc="upper left", markerscale=3)
    axes[0].set_title("vertical section through the axis, |y| <= 0.6 r0", fontsize=9)
    axes[1].set_title(f"the foot of the cone: {LAYERS} dummy layers on each wall", fontsize=9)
    res.figure("fig3_setup.png", fig)
    return res
