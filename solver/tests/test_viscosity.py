"""Rheology and the viscous solve: the models, the shear-rate invariant, explicit and implicit decay.

Setup: a periodic cube (L = 16 r0, no walls, no gravity) with the shear wave
u_x = A sin(2 pi z / L), Newtonian eta. Reference: the wave decays as
exp(-nu k^2 t), k = 2 pi / L; backward Euler (the implicit solve) decays it by
(1 + nu k^2 dt)^-1 per step. Verdict: explicit at its stable step and implicit
at the same step follow exp(-nu k^2 t) within 3 % (the SPH Laplacian's
truncation error at 16 particles per wavelength); implicit at 20 times the
explicit limit stays stable and follows backward Euler's own factor within 3 %.
A Bingham block in its unyielded limit (mu = eta + m tau0 = 2e7 Pa s) is solved
implicitly at dt = 1 ms.
"""
import math

import numpy as np
import pytest

from solver.core import rheology
from solver import scene
from solver.core.particles import FLUID
from solver.step.simulation import Simulation
from solver.effects.viscosity import STALLED, Anderson

R0 = 0.01
L = 16 * R0
WAVE = f"""
effects = ["viscosity"]
[domain]
lo = [0.0, 0.0, 0.0]
hi = [{L}, {L}, {L}]
periodic = [true, true, true]
[resolution]
spacing = {R0}
[material]
density = 1000.0
plastic_viscosity = 1.0
[run]
end_time = 1.0
[[fluid]]
shape = "box"
lo = [0.0, 0.0, 0.0]
hi = [{L}, {L}, {L}]
"""


def test_shear_rate_invariant_is_the_simple_shear_rate():
    grad = np.zeros((1, 3, 3))
    grad[0, 0, 1] = 7.0  # u_x = 7 y
    assert rheology.shear_rate(grad, np.array([True]))[0] == pytest.approx(7.0)


def test_bingham_viscosity_limits():
    model = rheology.Rheology("bingham", eta=9.77, tau0=200.0, m=1e5, flow_index=1.0)
    mu = model.viscosity(np.array([0.0, 1e-9, 10.0]))
    assert mu[0] == pytest.approx(9.77 + 200.0 * 1e5)  # unyielded limit eta + m tau0
    assert mu[1] == pytest.approx(9.77 + 200.0 * 1e5, rel=1e-3)
    assert mu[2] == pytest.approx(9.77 + 200.0 / 10.0, rel=1e-12)  # Eq. (2): tau = eta g + tau0
    hb = rheology.Rheology("herschel-bulkley", eta=2.0, tau0=0.0, m=1e5, flow_index=0.5)
    assert hb.viscosity(np.array([4.0]))[0] == pytest.approx(2.0 * 4.0**-0.5)


def _amplitude(sim):
    st = sim.state
    fluid = st.kind == FLUID
    s = np.sin(2 * np.pi * st.x[fluid, 2] / L)
    return float((st.v[fluid, 0] * s).sum() / (s * s).sum())


def _decay(tmp_path, overrides, steps, dt):
    path = tmp_path / "wave.toml"
    path.write_text(WAVE)
    sim = Simulation(scene.load(path, overrides))
    fluid = sim.state.kind == FLUID
    sim.state.v[fluid, 0] = 0.01 * np.sin(2 * np.pi * sim.state.x[fluid, 2] / L)
    a0 = _amplitude(sim)
    for _ in range(steps):
        sim.step(dt_cap=dt)
    return _amplitude(sim) / a0, sim


def test_explicit_and_implicit_follow_the_analytic_decay(tmp_path):
    nu, k = 1.0 / 1000.0, 2 * np.pi / L
    dt = 0.1 * R0**2 / nu  # the explicit limit, Eq. (13)
    steps = 40
    exact = math.exp(-nu * k * k * dt * steps)  # about 0.54
    explicit, _ = _decay(tmp_path, [], steps, dt)
    implicit, _ = _decay(tmp_path, ["viscosity.solver=implicit"], steps, dt)
    assert explicit == pytest.approx(exact, rel=0.03)
    assert implicit == pytest.approx(exact, rel=0.03)


def test_implicit_is_stable_far_beyond_the_explicit_limit(tmp_path):
    nu, k = 1.0 / 1000.0, 2 * np.pi / L
    dt = 20 * 0.1 * R0**2 / nu
    ratio, sim = _decay(tmp_path, ["viscosity.solver=implicit", "timestep.max=1.0", "timestep.cfl=100"], 4, dt)
    backward_euler = (1 + nu * k * k * dt) ** -4
    assert ratio == pytest.approx(backward_euler, rel=0.03)


def test_implicit_solve_converges_for_an_unyielded_bingham_block(tmp_path):
    path = tmp_path / "wave.toml"
    path.write_text(WAVE)
    overrides = ["viscosity.model=bingham", "viscosity.solver=implicit", "material.yield_stress=200",
                 "material.plastic_viscosity=9.77", "material.density=2454"]
    sim = Simulation(scene.load(path, overrides))
    fluid = sim.state.kind == FLUID
    sim.state.v[fluid, 0] = 1e-6 * np.sin(2 * np.pi * sim.state.x[fluid, 2] / L)  # far below yield
    info = sim.step(dt_cap=1e-3)
    assert info.effects["viscosity.yielded_fraction"] == 0.0
    assert 0 < info.effects["viscosity.viscous_iterations"] < 3 * 5000
    # a block of viscosity 2e7 Pa s stops a 1e-6 m/s shear within one 1 ms step
    assert np.abs(sim.state.v[fluid, 0]).max() < 1e-8


def test_amg_preconditioner_gives_the_jacobi_solution(tmp_path):
    ratios = [_decay(tmp_path, ["viscosity.solver=implicit", f"viscosity.preconditioner={p}"], 3, 0.05)[0] for p in ("jacobi", "amg")]
    assert ratios[0] == pytest.approx(ratios[1], rel=1e-6)


def _viscous_matrix(mu):
    """I + L(mu) on a 14^3 grid: L the graph Laplacian with the harmonic mean of the node viscosities mu per edge."""
    import pyamg
    import scipy.sparse as sp

    pattern = pyamg.gallery.poisson(mu.shape, format="coo")
    off = pattern.row != pattern.col
    i, j, m = pattern.row[off], pattern.col[off], mu.ravel()
    w = sp.csr_matrix((2 * m[i] * m[j] / (m[i] + m[j]), (i, j)), shape=pattern.shape)
    return (sp.identity(m.size) + sp.diags(np.asarray(w.sum(axis=1)).ravel()) - w).tocsr()


def _diagonal_first(a):
    """(indptr, indices, data) of the scipy CSR matrix ``a`` in the solver's layout: the diagonal first in each row."""
    order = np.concatenate([np.r_[[k for k in range(a.indptr[i], a.indptr[i + 1]) if a.indices[k] == i],
                                  [k for k in range(a.indptr[i], a.indptr[i + 1]) if a.indices[k] != i]] for i in range(a.shape[0])])
    return a.indptr, a.indices[order], a.data[order]


def _cg_iterations(a, b, preconditioner):
    import scipy.sparse.linalg as spla

    count = [0]
    x, info = spla.cg(a, b, rtol=1e-8, maxiter=500, M=spla.LinearOperator(a.shape, preconditioner, dtype=float),
                      callback=lambda _: count.__setitem__(0, count[0] + 1))
    assert info == 0 and np.linalg.norm(b - a @ x) <= 1e-8 * np.linalg.norm(b)
    return count[0]


def test_amg_v_cycle_is_pyamgs_and_a_regalerkined_hierarchy_preconditions_as_a_fresh_one():
    """Setup: an unyielded plug (mu = 1e3, the rest 1) in a mass-plus-Laplacian matrix, as two Picard
    iterates see it: in the second the plug's edge has moved by one layer (particles flipping between
    yielded and unyielded). Reference: pyamg's own V-cycle, and a hierarchy built afresh on the second
    matrix. Verdict: solver.effects.viscosity.v_cycle gives pyamg's preconditioner to round-off; the first
    iterate's hierarchy, reused whole on the second matrix, takes several times the iterations of a
    fresh one (79 against 11 to 1e-8), and regalerkin() wins back at least 90 % of that loss (14: its
    prolongators are still smoothed with the first matrix; in the Mix 1 slump step, where the Picard
    iterates differ less, it takes what a fresh hierarchy takes, benchmarks/journal/2026-12-15-lean-v-cycle.md). Every CG here
    converges, so each V-cycle is a valid (SPD) preconditioner of the second matrix."""
    from solver.effects.viscosity import amg_hierarchy, regalerkin, v_cycle

    z = np.arange(14)[None, None, :] * np.ones((14, 14, 14))
    first, second = (np.where(z < edge, 1e3, 1.0) for edge in (7, 8))
    a1, a2 = _viscous_matrix(first), _viscous_matrix(second)
    b = np.random.default_rng(1).standard_normal(a1.shape[0])

    h = amg_hierarchy(a1)
    pyamg_cycle = h.aspreconditioner(cycle="V") @ b
    assert np.abs(v_cycle(h, b) - pyamg_cycle).max() <= 1e-12 * np.abs(pyamg_cycle).max()

    stale = _cg_iterations(a2, b, lambda r: v_cycle(h, r))
    regalerkin(h, a2)
    redone = _cg_iterations(a2, b, lambda r: v_cycle(h, r))
    fresh_h = amg_hierarchy(a2)
    fresh = _cg_iterations(a2, b, lambda r: v_cycle(fresh_h, r))
    assert stale - redone >= 0.9 * (stale - fresh)


def test_block_pcg_runs_each_column_as_cg_on_it_alone():
    """Setup: the plug matrix above, three right-hand sides of different sizes (one zero) and a start x0.
    Reference: scipy's cg on each column alone, with the same Jacobi preconditioner and the same absolute
    tolerance. Verdict: solver.linalg.sparse.block_pcg takes each column's iteration count exactly and its
    solution to 1e-10 of its size; the zero column, started from zero, takes no iteration."""
    import scipy.sparse.linalg as spla
    from solver.linalg.sparse import block_pcg

    z = np.arange(14)[None, None, :] * np.ones((14, 14, 14))
    a = _viscous_matrix(np.where(z < 7, 1e3, 1.0))
    rng = np.random.default_rng(2)
    b = rng.standard_normal((a.shape[0], 3)) * np.array([1.0, 1e-3, 0.0])
    x0 = rng.standard_normal(b.shape) * np.array([1e-2, 0.0, 0.0])
    csr = _diagonal_first(a)
    atol = 1e-9 * np.linalg.norm(b)
    x, iterations = block_pcg(*csr, b.copy(), x0.copy(), atol, 2000)
    assert iterations[2] == 0 and not x[:, 2].any()
    m = spla.LinearOperator(a.shape, lambda r: r / a.diagonal(), dtype=float)
    for c in range(2):
        count = [0]
        ref, info = spla.cg(a, b[:, c], x0=x0[:, c].copy(), rtol=0.0, atol=atol, maxiter=2000, M=m,
                            callback=lambda _: count.__setitem__(0, count[0] + 1))
        assert info == 0 and iterations[c] == count[0]
        assert np.abs(x[:, c] - ref).max() <= 1e-10 * np.abs(ref).max()


def _random_normals(rng, rows, n):
    """Unit normals off every axis (a cone's wall), drawn for every row."""
    normal = rng.standard_normal((n, 3))
    return normal / np.linalg.norm(normal, axis=1)[:, None]


def _plate_normals(rng, rows, n):
    """The plate's normal e_z on the wall rows (nothing drawn)."""
    normal = np.zeros((n, 3))
    normal[rows, 2] = 1.0
    return normal


def _plug_with_wall(seed, normals):
    """The plug matrix above plus, on a tenth of its rows, the friction wall's block w_t (I - n n) + w_n n n (w_t and
    w_n of the sizes of a drag at k dt = 7 and of an unyielded ghost, n from ``normals``), a right-hand side, and the
    assembled 3n x 3n system's direct solution: (a, w_t, w_n, n, system, b, solution)."""
    import scipy.sparse as sp
    from scipy.sparse.linalg import spsolve

    z = np.arange(14)[None, None, :] * np.ones((14, 14, 14))
    a = _viscous_matrix(np.where(z < 7, 1e3, 1.0))
    n = a.shape[0]
    rng = np.random.default_rng(seed)
    d = a.diagonal().mean()
    rows = rng.random(n) < 0.1
    wt, wn = np.where(rows, 7.0 * d, 0.0), np.where(rows, 50.0 * d, 0.0)
    normal = normals(rng, rows, n)
    blocks = wt[:, None, None] * (np.eye(3) - normal[:, :, None] * normal[:, None, :]) \
        + wn[:, None, None] * normal[:, :, None] * normal[:, None, :]
    big = sp.kron(a, sp.eye(3)) + sp.block_diag(list(blocks))
    b = rng.standard_normal((n, 3))
    return a, wt, wn, normal, big, b, spsolve(big.tocsc(), b.ravel()).reshape(n, 3)


def test_coupled_pcg_solves_the_tangential_wall_block_with_the_components_coupled():
    """Setup: the plug matrix above plus, on a tenth of its rows, the friction wall's block
    w_t (I - n n) + w_n n n with n off every axis (a cone's wall), w_t and w_n of the sizes of a
    drag at k dt = 7 and of an unyielded ghost. Reference: scipy's sparse direct solve of the
    assembled 3n x 3n system. Verdict: solver.linalg.sparse.coupled_pcg's solution within 1e-8 of the
    reference's size (its tolerance 1e-10 of |b|, the system's condition about 1e3), and
    coupled_matmul gives the operator's product to round-off."""
    from solver.linalg.sparse import coupled_matmul, coupled_pcg

    a, wt, wn, normal, big, b, ref = _plug_with_wall(4, _random_normals)
    n = a.shape[0]
    csr = _diagonal_first(a)
    x, iterations = coupled_pcg(*csr, wt, wn, normal, b.copy(), np.zeros_like(b), 1e-10 * np.linalg.norm(b), 5000)
    assert 0 < iterations[0] < 5000 and (iterations == iterations[0]).all()
    assert np.abs(x - ref).max() <= 1e-8 * np.abs(ref).max()
    out = np.empty_like(b)
    coupled_matmul(*csr, wt, wn, normal, ref, out)
    assert np.abs(out - (big @ ref.ravel()).reshape(n, 3)).max() <= 1e-10 * np.abs(b).max()


def test_a_plate_wall_block_is_solved_component_by_component():
    """Setup: the plug matrix above plus, on a tenth of its rows, the friction wall's block w_t (I - n n) + w_n n n
    with n = e_z (the plate once the cone has gone), as in the coupled test. Reference: scipy's sparse direct solve
    of the assembled 3n x 3n system. Verdict: the block is a diagonal per component (axis_wall_shift), and
    shifted_block_pcg, each component on its own, solves the system within 1e-8 of the reference's size and each
    column as scipy's cg on (A + S_c) alone, iteration for iteration; a normal off the axes is not decoupled."""
    import scipy.sparse as sp
    import scipy.sparse.linalg as spla
    from solver.effects.viscosity import axis_wall_shift
    from solver.linalg.sparse import shifted_block_pcg

    a, wt, wn, normal, big, b, ref = _plug_with_wall(5, _plate_normals)
    rows = wt > 0.0
    n = a.shape[0]
    shift = axis_wall_shift(wt, wn, normal)
    assert shift is not None and np.array_equal(shift[:, 0], wt) and np.array_equal(shift[:, 2], wn)
    atol = 1e-10 * np.linalg.norm(b)
    x, iterations = shifted_block_pcg(*_diagonal_first(a), shift, b.copy(), np.zeros_like(b), atol, 5000)
    assert np.abs(x - ref).max() <= 1e-8 * np.abs(ref).max()
    for c in range(3):
        ac = (a + sp.diags(shift[:, c])).tocsr()
        m = spla.LinearOperator(a.shape, lambda r, ac=ac: r / ac.diagonal(), dtype=float)
        count = [0]
        _, info = spla.cg(ac, b[:, c], x0=np.zeros(n), rtol=0.0, atol=atol, maxiter=5000, M=m,
                          callback=lambda _: count.__setitem__(0, count[0] + 1))
        assert info == 0 and iterations[c] == count[0]
    tilted = normal.copy()
    tilted[rows] = [0.6, 0.0, 0.8]
    assert axis_wall_shift(wt, wn, tilted) is None


def test_block_pcg_gives_the_same_bits_on_one_thread_and_on_two():
    """Setup: the plug matrix above, three right-hand sides. Reference: the same solve on one Numba thread.
    Verdict: on two threads the iterations and the solution are identical to the last bit: the
    reductions are summed over fixed row blocks (solver.linalg.sparse.CHUNKS), not over whatever rows a thread
    took, so the solve does not depend on the machine's core count."""
    import numba

    if numba.config.NUMBA_NUM_THREADS < 2:
        pytest.skip("one Numba thread on this machine")
    from solver.linalg.sparse import block_pcg

    z = np.arange(14)[None, None, :] * np.ones((14, 14, 14))
    a = _viscous_matrix(np.where(z < 7, 1e3, 1.0))
    b = np.random.default_rng(3).standard_normal((a.shape[0], 3))
    csr = _diagonal_first(a)
    atol = 1e-9 * np.linalg.norm(b)
    before = numba.get_num_threads()
    out = {}
    try:
        for threads in (1, 2):
            numba.set_num_threads(threads)
            out[threads] = block_pcg(*csr, b.copy(), np.zeros_like(b), atol, 2000)
    finally:
        numba.set_num_threads(before)
    (x1, it1), (x2, it2) = out[1], out[2]
    assert (it1 == it2).all() and (x1 == x2).all()


def test_anderson_solves_a_linear_fixed_point_in_as_many_steps_as_gmres():
    # u = A u + b with A diagonal, three distinct eigenvalues up to 0.95: plain iteration contracts
    # by 0.95 a step (~450 steps to 1e-10); Anderson over 3 iterates is GMRES on (I - A) u = b
    # (Walker & Ni 2011), exact after as many steps as A has distinct eigenvalues, plus the first
    rng = np.random.default_rng(1)
    a = rng.choice([0.95, 0.5, -0.6], size=300)
    b = rng.normal(size=300)
    exact = b / (1 - a)
    acc, u = Anderson(3), np.zeros(300)
    for steps in range(1, 20):
        u = acc.next(u, a * u + b)
        if np.abs(u - exact).max() <= 1e-10 * np.abs(exact).max():
            break
    assert steps <= 5


def test_anderson_picard_is_closer_to_the_converged_yielded_bingham_wave_in_fewer_iterates(tmp_path):
    # a yielded shear wave of Mix 1's rheology, three implicit steps of 50 ms (viscous coupling
    # dt eta / (rho r0^2) = 2 with eta alone, far more where the concrete is unyielded). From rest
    # it is compared in verification/case_accuracy_cost.py
    path = tmp_path / "wave.toml"
    path.write_text(WAVE)
    base = ["viscosity.model=bingham", "viscosity.solver=implicit", "material.yield_stress=200",
            "material.plastic_viscosity=9.77", "material.density=2454", "timestep.max=1.0", "timestep.cfl=100"]

    def decay(*overrides):
        sim = Simulation(scene.load(path, base + list(overrides)))
        fluid = sim.state.kind == FLUID
        sim.state.v[fluid, 0] = 0.5 * np.sin(2 * np.pi * sim.state.x[fluid, 2] / L)
        picard = sum(sim.step(dt_cap=0.05).effects["viscosity.nonlinear_iterations"] for _ in range(3))
        return sim.state.v[fluid].copy(), picard

    converged, _ = decay("viscosity.nonlinear_history=3", "viscosity.nonlinear_tolerance=1e-8", "viscosity.nonlinear_max_iterations=300")
    scale = np.abs(converged).max()
    errors, counts = {}, {}
    for depth in (0, 3):
        v, counts[depth] = decay(f"viscosity.nonlinear_history={depth}")
        errors[depth] = np.abs(v - converged).max() / scale
    # both stop at a fixed-point change of 1e-3 of the largest speed; plain Picard, contracting slowly,
    # is further from the converged velocity than that change (measured: 7.6e-3 in 46 iterates,
    # Anderson 1.2e-3 in 28)
    assert errors[3] <= errors[0]
    assert counts[3] <= 0.8 * counts[0]


def test_a_picard_step_that_does_not_converge_stops_when_stalled_and_keeps_its_best_iterate(tmp_path):
    # Scripted linear solves: F(u_k) = u_k + c_k along x, the change c_k / max|F(u_k)| smallest at the third
    # iterate and growing after it (the slow flow of the paper-resolution Mix 1 run: solver/effects/viscosity.py).
    # The step stops STALLED iterates after that best and keeps its F(u_k), the velocity nearest the fixed point.
    path = tmp_path / "wave.toml"
    path.write_text(WAVE)
    sim = Simulation(scene.load(path, ["viscosity.model=bingham", "viscosity.solver=implicit", "material.yield_stress=200"]))
    visc = next(e for e in sim.effects if e.name == "viscosity")
    increments = [0.5, 0.1, 0.01] + [0.02 * k for k in range(1, 20)]
    solves = []

    def scripted(ctx, load, mu, out, dt, row_of, drag, reuse, tolerance):
        out[ctx.fluid, 0] += increments[len(solves)]
        solves.append((ctx.state.pid[ctx.fluid].copy(), out[ctx.fluid].copy()))
        return 1

    visc._linear_solve = scripted
    fluid = sim.state.kind == FLUID
    sim.state.v[fluid, 0] = 1.0
    info = sim.step(dt_cap=1e-3)
    assert info.effects["viscosity.nonlinear_iterations"] == len(solves) == 3 + STALLED
    pid, best = solves[2]
    assert info.effects["viscosity.nonlinear_change"] == pytest.approx(0.01 / np.abs(best).max())
    order = np.argsort(sim.state.pid)
    kept = sim.state.v[order][np.searchsorted(sim.state.pid[order], pid)]
    assert np.array_equal(kept, best)


def scripted_tolerances(tmp_path, increments):
    """The tolerances of a step's linear solves, scripted as F(u_k) = u_k + c_k along x (c_k = ``increments[k]``),
    from u = 1 along x, with nonlinear_forcing = 0.1 and viscosity.tolerance = 1e-6."""
    path = tmp_path / "wave.toml"
    path.write_text(WAVE)
    sim = Simulation(scene.load(path, ["viscosity.model=bingham", "viscosity.solver=implicit", "material.yield_stress=200",
                                       "viscosity.tolerance=1e-6", "viscosity.nonlinear_forcing=0.1"]))
    visc = next(e for e in sim.effects if e.name == "viscosity")
    tolerances = []

    def scripted(ctx, load, mu, out, dt, row_of, drag, reuse, tolerance):
        out[ctx.fluid, 0] += increments[len(tolerances)]
        tolerances.append(tolerance)
        return 1

    visc._linear_solve = scripted
    sim.state.v[sim.state.kind == FLUID, 0] = 1.0
    info = sim.step(dt_cap=1e-3)
    return tolerances, info


def test_inexact_picard_confirms_convergence_with_an_exact_solve(tmp_path):
    # The first solve goes to the forcing, 0.1 (no change measured yet), the next ones to 0.1 times the last
    # change; a change below nonlinear_tolerance (1e-3) after such a loose solve may be the PCG stopping early
    # from its start u_k (from the paper-resolution Mix 1 run at 9.5 s, forcing 0.3 "converged" 19 % of the
    # largest speed away from a tight solve): the step ends only after an exact one.
    tolerances, info = scripted_tolerances(tmp_path, [0.5, 0.05, 0.0005, 0.0002])
    assert info.effects["viscosity.nonlinear_iterations"] == 4
    changes = [0.5 / 1.5, 0.05 / 1.55]
    assert tolerances == pytest.approx([0.1, 0.1 * changes[0], 0.1 * changes[1], 1e-6])


def test_inexact_picard_stops_no_further_from_the_converged_wave_than_exact_iterates(tmp_path):
    # the yielded Bingham shear wave above, two 50-ms steps (a third stops it: the yield stress holds it),
    # Anderson over 3 iterates with Jacobi-PCG to 1e-5 as in the mix scenes. What the loose solves save
    # shows at scale (benchmarks/journal/2026-12-18-inexact-picard.md): here each solve takes a few PCG iterations either way
    path = tmp_path / "wave.toml"
    path.write_text(WAVE)
    base = ["viscosity.model=bingham", "viscosity.solver=implicit", "material.yield_stress=200",
            "material.plastic_viscosity=9.77", "material.density=2454", "timestep.max=1.0", "timestep.cfl=100",
            "viscosity.nonlinear_history=3", "viscosity.preconditioner=jacobi", "viscosity.tolerance=1e-5"]

    def decay(*overrides):
        sim = Simulation(scene.load(path, base + list(overrides)))
        fluid = sim.state.kind == FLUID
        sim.state.v[fluid, 0] = 0.5 * np.sin(2 * np.pi * sim.state.x[fluid, 2] / L)
        changes = [sim.step(dt_cap=0.05).effects["viscosity.nonlinear_change"] for _ in range(2)]
        return sim.state.v[fluid].copy(), max(changes)

    converged, _ = decay("viscosity.nonlinear_tolerance=1e-8", "viscosity.tolerance=1e-10", "viscosity.nonlinear_max_iterations=300")
    scale = np.abs(converged).max()
    errors = {}
    for forcing in (0.0, 0.1):
        v, change = decay(f"viscosity.nonlinear_forcing={forcing}")
        assert change <= 1e-3  # converged (the inexact run: confirmed by an exact solve)
        errors[forcing] = np.abs(v - converged).max() / scale
    # the loose solves add nothing to what the Picard stop leaves: no further from the converged velocity
    # than the exact iterates, within half again (measured: 0.98e-3 of the largest speed against 2.09e-3)
    assert errors[0.1] <= 1.5 * errors[0.0]


def test_a_stalled_inexact_picard_step_solves_from_its_best_iterate_exactly(tmp_path):
    # The scripted stall above, inexact: the best iterate (the third) came from a loose solve, whose error the
    # PCG's global residual may leave at a few particles (a 1,000-particle slump shot one ahead of its front
    # without this rule: benchmarks/journal/2026-12-18-inexact-picard.md). The step ends with one more solve, at viscosity.tolerance.
    tolerances, _ = scripted_tolerances(tmp_path, [0.5, 0.1, 0.01] + [0.02 * k for k in range(1, 20)])
    assert len(tolerances) == 3 + STALLED + 1
    assert tolerances[2] > 1e-6 and tolerances[-1] == 1e-6


def test_the_rms_change_reads_the_whole_field_and_the_max_change_its_worst_particle():
    # 1,000 particles at 1 m/s along x, one of them changed by 0.1 m/s: the largest change is 0.1 of the largest
    # speed, the rms change 0.1 / sqrt(1000) of the rms speed
    from solver.effects.viscosity import _max_change, _rms_change

    old = np.zeros((1000, 3))
    old[:, 0] = 1.0
    new = old.copy()
    new[7, 0] += 0.1
    assert _max_change(new, old, 1e-6) == pytest.approx(0.1 / 1.1)
    rms_new = math.sqrt((999 + 1.1**2) / 1000)
    assert _rms_change(new, old, 1e-6) == pytest.approx(0.1 / math.sqrt(1000) / rms_new)
    assert _rms_change(np.zeros((3, 3)), np.zeros((3, 3)), 1e-6) == 0.0  # at rest: the floor, no division by zero


def test_picard_from_the_previous_velocity_starts_its_first_solve_there(tmp_path):
    # nonlinear_start = "previous": u_0 is the velocity at the step's start, so the first solve starts from it
    # (its viscosity is that velocity's); "projected": from v**. Scripted solves record their start.
    path = tmp_path / "wave.toml"
    path.write_text(WAVE)
    starts = {}
    for start in ("projected", "previous"):
        sim = Simulation(scene.load(path, ["viscosity.model=bingham", "viscosity.solver=implicit", "material.yield_stress=200",
                                           f"viscosity.nonlinear_start={start}", "effects=[\"gravity\", \"viscosity\"]"]))
        visc = next(e for e in sim.effects if e.name == "viscosity")
        seen = []

        def scripted(ctx, load, mu, out, dt, row_of, drag, reuse, tolerance):
            seen.append(out[ctx.fluid].copy())
            return 1  # F(u) = u: converged at once

        visc._linear_solve = scripted
        fluid = sim.state.kind == FLUID
        sim.state.v[fluid, 0] = 0.5 * np.sin(2 * np.pi * sim.state.x[fluid, 2] / L)
        sim.step(dt_cap=1e-3)
        starts[start] = seen[0]
    # under gravity in a periodic cube the projection keeps g dt in v** (no wall takes it): the two starts
    # differ by it along z
    assert np.allclose(starts["previous"][:, 2], 0.0, atol=1e-12)
    assert np.allclose(starts["projected"][:, 2], -9.81e-3, rtol=1e-6)


def test_the_one_sided_viscous_sum_is_a_surface_traction():
    """The paper's free surface in the viscous operator, measured (issue 50).

    Setup: a lattice sheet four layers deep on a free-slip plate (solver/tests/test_free_surface.py's), the
    planar extension u = eps x, w = -eps z imposed, mu = 1 Pa s. Reference: a linear field has no viscous
    force, div(2 mu d) = 0; a consistent operator gives zero in every layer. Comparison: the pair Laplacian of
    the explicit update, summed over the layers next to each face of the sheet. Verdict: the interior pairs
    cancel, but the sum cut off by the surface (and by the plate, whose free-slip ghosts carry nothing) leaves a
    force per unit area of exactly -mu dw/dn on each face (measured 0.91 + 0.09 times mu eps over the two top
    layers' spacings, to 1e-3): the one-sided sum acts as a surface traction of mu eps, pulling the top
    up and the bottom down against the thinning. A traction-free surface must not have it.
    """
    from solver.effects.viscosity import explicit_increment
    from solver.sph.ghost import MIN_HEIGHT
    from solver.tests.test_free_surface import PERIOD, layer_of, sheet

    r0 = 0.01
    eps, mu = 1.0, 1.0
    sim = sheet(4)
    st, nb = sim.state, sim.ctx.nb
    fluid = st.kind == FLUID
    centre = PERIOD * r0 / 2
    v = np.zeros_like(st.x)
    v[fluid, 0] = eps * (st.x[fluid, 0] - centre)
    v[fluid, 2] = -eps * st.x[fluid, 2]
    out = np.zeros_like(v)
    explicit_increment(nb.start, nb.nbr, nb.dx, sim.ctx.fv, st.vol, st.kind, st.normal, st.depth, np.zeros(len(st)), v,
                       np.full(len(st), mu), sim.projection.kappa, 1.0, MIN_HEIGHT * r0, out)
    layer = layer_of(sim)
    away = np.abs(st.x[:, 0] - centre) < 1.5 * r0  # supports that do not reach the periodic seam, where u jumps
    per_area = [r0 * out[fluid & (layer == i) & away].mean(axis=0) for i in range(4)]  # force per unit area of a layer
    assert np.abs(np.array(per_area)[:, :2]).max() < 1e-9 * mu * eps
    assert per_area[2][2] + per_area[3][2] == pytest.approx(mu * eps, rel=1e-3)
    assert per_area[0][2] + per_area[1][2] == pytest.approx(-mu * eps, rel=1e-3)
