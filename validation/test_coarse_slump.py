"""A coarse slump-flow run of Mix 1: what must hold of every run, checked on one.

Setup: validation/scenes/mix1.toml (the paper's set-up: the cone lifted at
0.15 m/s, friction on cone and plate, tau0 = 200 Pa) at about 5,000 particles
instead of 23,581, for the first second, frames every 0.05 s, the spread
measured every 0.02 s (solver.measure.slump), homogeneous and in the ring fill: the
aggregates of the scene need 20,508 particles to be resolved (section 7), and
the ring fill is the one these numbers were measured on. One run serves every
test below; it is run with the quick case matrix (validation/conftest.py,
`slumpcase.COARSE_MIX1`), beside the cases' runs.

References, each a property of the physical test, not of the paper's numbers:
- the spread starts at the cone's base diameter, 0.2 m (within a spacing: the
  measure adds half a spacing beyond the outermost particle centres), and the
  front never recedes: concrete that has touched the plate stays there (the
  measure counts the two lowest layers and ignores detached groups of up to
  three particles). The front is the largest diameter and the mean over 5
  degree sectors of the front radius; "never" is read to a hundredth of a
  spacing (0.1 mm here, a hundredth of the EN reading step), for a front
  particle that settles by the solvers' noise (measured: both grew by at least
  0.3 mm every 0.02 s). The EN spread itself, the mean of the largest diameter
  and the one at 90 degrees to it, need not grow with the front: the second
  diameter turns with the first. It dipped by 0.104 mm between 0.98 and 1 s,
  1.01 % of a spacing, as the flow came to rest (its second diameter fell by
  0.78 mm as the first rose by 0.57 mm);
- the largest diameter and the one at 90 degrees to it agree within EN
  12350-8's 50 mm (it repeats a test whose two diameters differ by more). The
  mix is homogeneous and the set-up axisymmetric, but the concrete leaves the
  lifted cone's wall where its contact pressure first turns negative, not all
  round at once (solver/step/projection.py, unilateral contact): measured, 7.6 mm
  (1.7 %) at 0.6 s, 2.4 mm at 1 s. While the friction still acted across the
  released pairs, the cone dragged the concrete on the side still on its wall
  and the difference reached 23.5 mm (6.3 %) at 0.46 s; with the bilateral
  contact, which held the concrete to the cone all round, 9.7 mm;
- the concrete is incompressible: its bulk number density (the kernel sum of
  the particles whose support holds neither a free surface nor a wall,
  against a full lattice's of the spacing r0, whose volume per particle is the
  filled cone's volume over the particle count) is within 1 % of the
  lattice's at every frame where the bulk holds at least 400 particles: the
  per-particle sums scatter by about 2 % in a disordered set, so the mean of
  400 is good to 0.1 %, a tenth of the tolerance. Measured: +0.61 % at t = 0
  (the ring fill), within 0.28 % from 0.05 s on. Why the bulk: next to the
  plate the sum also reads the fluid's offset against the dummy lattice (over
  every particle without a free surface in its support, the two bottom layers
  read -0.4 % and -1.8 % at 1 s). Why the lattice and not the first frame:
  the ring fill starts 0.6 % above the lattice's sum and the projection's
  density relaxation brings it there within 0.05 s, so against t = 0 the
  largest change is 0.75 %, most of it that first rearrangement. The layer
  thins below a kernel support after about 0.4 s here and the bulk empties:
  the check covers the collapse, not the thin spread;
- no particle passes through the plate.
"""
from pathlib import Path

import numpy as np
import pytest

from solver.run import io
from solver.core.particles import FLUID
from solver.run.runner import CHECKPOINT
from cases import sweep
from validation import slumpcase


@pytest.fixture(scope="module")
def run(quick_matrix):
    summary = sweep.results([slumpcase.COARSE_MIX1], "quick")["mix1-coarse"]
    arrays, _ = io.load_checkpoint(Path(summary["folder"]) / CHECKPOINT)
    return summary, arrays


@pytest.mark.slow
def test_spread_starts_at_the_cone_base_and_the_front_never_recedes(run):
    summary, _ = run
    sp, r0 = summary["spread"], summary["spacing_m"]
    d = sp["diameter_m"]
    assert len(d) == 51  # every 0.02 s from t = 0 to 1 s
    assert d[0] == pytest.approx(0.2, abs=r0)
    for front in (sp["d1_m"], sp["front_radius_m"]):
        assert all(b >= a - 0.01 * r0 for a, b in zip(front, front[1:]))
    assert d[-1] > 0.2 + 2 * r0  # it flowed
    assert summary["t500_s"] is None or summary["t500_s"] <= 1.0
    assert summary["stopped"] is False


@pytest.mark.slow
def test_perpendicular_diameters_agree(run):
    summary, _ = run
    sp = summary["spread"]
    assert np.abs(np.subtract(sp["d1_m"], sp["d2_m"])).max() <= slumpcase.EN_DIAMETERS


@pytest.mark.slow
def test_volume_is_conserved(run):
    summary, _ = run
    frames = [d for d in summary["diagnostics"] if d["bulk_particles"] >= 400]
    assert frames[0]["time_s"] == 0.0 and len(frames) >= 4  # the collapse, frames every 0.05 s
    change = np.array([d["density_change_mean"] for d in frames])
    assert np.abs(change).max() <= 0.01


@pytest.mark.slow
def test_no_particle_passes_through_the_plate(run):
    summary, arrays = run
    x = arrays["x"][arrays["kind"] == FLUID]
    r0 = summary["spacing_m"]
    assert (x[:, 2] >= -0.5 * r0).all()
    assert len(x) == summary["particles"]["fluid"]
