"""Particle packing: the generated fluid relaxed until its kernel sums are even.

A fluid particle's kernel sum C_a = sum_b V_b W_ab (fluid and dummy
neighbours, itself included) is its number density in units of its assigned
volumes: 1 in a fluid at rest whatever the particles' volumes, if each
particle has the room its volume claims. The generators do not give that
room everywhere: particles drawn at random cluster and leave holes
(``placement = "random"``), and aggregates of 2.6 times the paste's volume
sitting where paste particles were (solver/effects/aggregates.py) raise the sums
around them (Mix 1 at 23,581 particles in the ring fill: mean |C / C_lattice - 1|
0.34 % without aggregates, 8.3 % with them, 55 % at worst). The projection's
density relaxation would even those sums out in the first steps, as a flow.
Packing does it before the run, as a fixed-point iteration on positions
alone (no velocities, no time):

    x_a <- x_a - beta h^2 grad C_a,     grad C_a = sum_b V_b grad_a W_ab,

every move capped at ``CAP`` r0, with beta = ``BETA``: particles move down
the gradient of the concentration, away from crowded neighbours and towards
holes, as in particle shifting (Lind et al. 2012), here at rest and to
convergence. The dummy particles stay where they are and fill the walls'
side of the support. A particle that the move takes closer than r0 / 2 to
the surface of its region (inside none of the scene's ``[[fluid]]`` shapes
by that margin) is put back at r0 / 2 along the surface normal: the first
layer of a lattice lies there against a wall, and at a free surface it keeps
the region's volume. ``resolution.packing`` sets the number of iterations (0:
none, the default; the generation's positions are used as they are).

Tags and volumes do not change; only fluid positions do, before the run's
first step and its first frame. Fibre ends (solver.effects.fibres) stay where they
were placed, at their exact length: the particles around them make the room.
"""
import numpy as np
from numba import njit, prange

from solver.core import geometry
from solver.core import species
from solver.core.particles import FLUID

BETA = 0.5  # of the move -beta h^2 grad C (h^2 grad C ~ h dC: half the sum's excess over a smoothing length)
CAP = 0.1  # largest move per iteration, in r0
RECORD_EVERY = 10  # iterations between two records of the kernel-sum error
MARGIN = 0.5  # particles are kept this far (in r0) inside their region's surface


@njit(cache=True, parallel=True)
def concentration_gradient(start, nbr, dx, fv, vol, kind):
    """grad C_a = sum_b V_b grad_a W_ab for fluid a (1/m), zero for dummy particles.

    ``fv`` is F_ab = -W'(r) / r, so grad_a W_ab = -F_ab (x_a - x_b), ``dx`` = x_a - x_b per pair
    (solver.sph.correction.kernel_values, solver.sph.neighbours).
    """
    n = start.shape[0] - 1
    g = np.zeros((n, 3))
    for a in prange(n):
        if kind[a] != 0:
            continue
        for k in range(start[a], start[a + 1]):
            b = nbr[k]
            for d in range(3):
                g[a, d] -= vol[b] * fv[k] * dx[k, d]
    return g


def _put_back(x, shapes, margin, passes=4):
    """Move points closer than ``margin`` to the surface of the region (the union of ``shapes``) back to it.

    Along the nearest face's normal; a point in a corner that this takes within the margin of
    the other face is moved again (a few passes settle it)."""
    for _ in range(passes):
        d = np.min([s.sdf(x) for s in shapes], axis=0)
        out = np.nonzero(d > -margin)[0]
        if not len(out):
            return
        nearest = np.argmin([s.sdf(x[out]) for s in shapes], axis=0)
        for k, s in enumerate(shapes):
            sel = out[nearest == k]
            if len(sel):
                x[sel] -= (s.sdf(x[sel]) + margin * (1.0 + 1e-9))[:, None] * geometry.sdf_normal(s, x[sel], 1e-6)


def relax(sim, iterations):
    """Pack the fluid of ``sim`` (a :class:`solver.step.simulation.Simulation` before its first step) in place.

    Returns the history of mean and largest |C_a / C_lattice - 1| over the fluid whose support holds
    no free-surface particle, every ``RECORD_EVERY`` iterations and for the final state.
    """
    shapes = [geometry.make_shape(spec) for spec in sim.scene["fluid"]]
    history = []
    for it in range(iterations + 1):
        if it % RECORD_EVERY == 0 or it == iterations:
            d = sim.diagnostics()  # neighbours, kernel sums, free surface of the current positions
            history.append((d["density_error_mean"], d["density_error_max"]))
        if it == iterations:
            break
        # as the step does: only the fluid and the dummy particles within two supports of it
        index = sim.in_reach()
        st = sim.state.take(index)
        _, perm = sim.prepare_part(st)
        index = index[perm]
        ctx = sim.ctx
        fluid = (st.kind == FLUID) & ~species.is_fibre_end(st.tag)
        g = concentration_gradient(ctx.nb.start, ctx.nb.nbr, ctx.nb.dx, ctx.fv, st.vol, st.kind)[fluid]
        move = -BETA * sim.h * sim.h * g
        length = np.linalg.norm(move, axis=1)
        cap = CAP * sim.dx
        move *= np.minimum(1.0, cap / np.maximum(length, 1e-300))[:, None]
        x = st.x[fluid] + move
        _put_back(x, shapes, MARGIN * sim.dx)
        st.x[fluid] = x
        sim.state.x[index] = st.x
    return history
