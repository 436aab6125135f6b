"""Slump-flow measurements on particle sets of known geometry (solver/measure/slump.py).

Shapes are filled on a lattice of spacing r0 with centres at (i + 1/2) r0, the way the scene generator fills
regions. A lattice shape's outermost centre lies up to r0/2 (diagonally r0/sqrt 2) inside the true boundary, and
the measures add r0/2 beyond a centre, so a measured length matches the true one within r0: that is the tolerance
unless a test says otherwise.
"""
import json
import math

import numpy as np
import pytest

from solver.measure import slump

R0 = 0.005


def lattice(inside, half, r0=R0, layers=1, z_base=0.0, centre=(0.0, 0.0)):
    """Lattice points (centres (i + 1/2) r0 about ``centre``) in [-half, half]^2 where inside(x, y) holds,
    ``layers`` deep above z_base (``layers`` may be a function of (x, y) giving the column height, m)."""
    c = (np.arange(-round(half / r0), round(half / r0)) + 0.5) * r0
    x, y = [a.ravel() for a in np.meshgrid(c, c, indexing="ij")]
    keep = inside(x, y)
    x, y = x[keep], y[keep]
    height = layers(x, y) if callable(layers) else np.full(len(x), layers * r0)
    pts = [np.column_stack([x, y, np.full(len(x), z_base + (j + 0.5) * r0)])[(j + 0.5) * r0 < height]
           for j in range(int(np.ceil(height.max() / r0)) + 1)]
    p = np.concatenate(pts)
    p[:, :2] += centre
    return p


def disc(radius, r0=R0, layers=1):
    return lattice(lambda x, y: np.hypot(x, y) <= radius, radius + r0, r0, layers)


def test_disc_spread_is_its_diameter():
    R = 0.2
    s = slump.measure_spread(disc(R, layers=3), R0)
    assert s.diameter == pytest.approx(2 * R, abs=R0)
    assert s.d1 == pytest.approx(2 * R, abs=R0) and s.d2 == pytest.approx(2 * R, abs=R0)
    assert s.front_radius == pytest.approx(R, abs=R0) and s.front_max == pytest.approx(R, abs=R0)
    # a round front: its radius varies over the sectors by less than the lattice step
    assert s.roughness < 0.5 * R0


def test_ellipse_diameters_are_its_axes():
    a, b, phi = 0.3, 0.18, math.radians(30.0)
    c, s_ = math.cos(phi), math.sin(phi)
    p = lattice(lambda x, y: ((x * c + y * s_) / a) ** 2 + ((-x * s_ + y * c) / b) ** 2 <= 1.0, a + R0)
    s = slump.measure_spread(p, R0)
    assert s.d1 == pytest.approx(2 * a, abs=R0)
    assert s.d2 == pytest.approx(2 * b, abs=R0)
    assert s.diameter == pytest.approx(a + b, abs=R0)
    # the direction search is 0.5 deg apart; the long axis of the lattice ellipse is found within 1 deg
    assert abs(math.degrees(s.theta1) - 30.0) < 1.0


def test_stray_particles_are_ignored_but_a_filament_counts():
    R = 0.15
    base = slump.measure_spread(disc(R), R0)
    stray = np.array([[0.4, 0.0, 0.5 * R0], [-0.3, 0.3, 0.5 * R0], [-0.3 + R0, 0.3, 0.5 * R0], [0.0, -0.35, 0.5 * R0],
                      [0.0, -0.35 + R0, 0.5 * R0], [R0, -0.35, 0.5 * R0]])  # a single, a pair and a triple
    above = np.array([[0.0, 0.4, 5 * R0]])  # out of the 2 r0 band above the plate: not on the plate
    s = slump.measure_spread(np.vstack([disc(R), stray, above]), R0)
    assert s == base
    # a tongue two particles wide and 10 r0 long from the rim is part of the body: its tip sets the front
    along = R - 0.5 * R0 + R0 * np.arange(1, 11)
    tail = np.vstack([np.column_stack([along, np.full(10, y), np.full(10, 0.5 * R0)]) for y in (-0.5 * R0, 0.5 * R0)])
    s = slump.measure_spread(np.vstack([disc(R), tail]), R0)
    assert s.front_max == pytest.approx(math.hypot(along[-1], 0.5 * R0) + 0.5 * R0, abs=1e-12)
    assert s.d1 == pytest.approx(along[-1] + R + 0.5 * R0, abs=R0)


def test_t500_interpolates_between_samples():
    assert slump.t500([0.0, 1.0, 2.0], [0.1, 0.2, 0.3]) == pytest.approx(1.5, abs=1e-12)
    assert slump.t500([0.0, 1.0, 2.0], [0.1, 0.2, 0.3], lift_start=0.5) == pytest.approx(1.0, abs=1e-12)
    assert slump.t500([0.0, 1.0], [0.1, 0.2]) is None


@pytest.mark.parametrize("lift_start", [0.0, 0.5])
def test_t500_of_a_growing_disc(lift_start):
    # R(t) = 0.1 + 0.1 (t - lift) reaches 0.25 m 1.5 s after the lift; samples every dt = 0.1 s with r0 = 10 mm:
    # the lattice error r0/2 in R is 0.05 s at 0.1 m/s, within the sampling step
    dt, r0 = 0.1, 0.01
    rec = slump.SlumpRecorder(lift_start=lift_start)
    for t in np.arange(0.0, 2.5 + lift_start, dt):
        rec.record(t, disc(0.1 + 0.1 * max(t - lift_start, 0.0), r0), r0)
    assert rec.summary()["t500_s"] == pytest.approx(1.5, abs=dt)


def test_t500_is_none_when_never_reached():
    rec = slump.SlumpRecorder()
    for t in np.arange(0.0, 1.0, 0.1):
        rec.record(t, disc(0.1 + 0.05 * t, 0.01), 0.01)
    summary = rec.summary()
    assert summary["t500_s"] is None
    assert json.loads(json.dumps(summary))["t500_s"] is None


def test_stop_on_an_exponential_approach():
    # R = R_inf (1 - exp(-t/tau)): dR/dt = (R_inf/tau) exp(-t/tau) = threshold at t* = tau ln(R_inf/(tau threshold))
    r_inf, tau, dt = 0.35, 2.0, 0.02
    t = np.arange(0.0, 20.0, dt)
    t_star = tau * math.log(r_inf / (tau * slump.STOP_SPEED))
    stop, detected = slump.detect_stop(t, r_inf * (1 - np.exp(-t / tau)))
    assert stop == pytest.approx(t_star, abs=slump.STOP_WINDOW)
    # the window's mean time is where its slope is the derivative: far closer than the window in fact
    assert stop == pytest.approx(t_star, abs=0.05)
    assert t_star <= detected <= t_star + slump.STOP_WINDOW + dt
    # a front at rest before it starts to move (concrete still in the cone) is no stop
    t_wait = 1.0
    r = np.where(t < t_wait, 0.1, 0.1 + r_inf * (1 - np.exp(-(t - t_wait) / tau)))
    stop, _ = slump.detect_stop(t, r)
    assert stop == pytest.approx(t_star + t_wait, abs=0.05)
    assert slump.detect_stop(t[t < 5], r_inf * (1 - np.exp(-t[t < 5] / tau))) == (None, None)


def test_recorder_detects_the_stop_of_a_spreading_disc():
    # a lattice disc scaled about the axis: R(t) = 0.3 + 0.05 (1 - exp(-t)), dR/dt = 1 mm/s at t* = ln 50.
    # The measured front radius is the scaled outermost centre + r0/2, whose speed is dR/dt within 1 %:
    # a shift of tau * 1 % = 0.01 s in t*, well inside the window.
    r0, t_star = 0.01, math.log(50.0)
    p0 = disc(0.3, r0)
    rec = slump.SlumpRecorder()
    for t in np.arange(0.0, 6.0, 0.05):
        p = p0.copy()
        p[:, :2] *= (0.3 + 0.05 * (1 - math.exp(-t))) / 0.3
        rec.record(t, p, r0)
        if t < t_star:
            assert not rec.stopped
    assert rec.stopped and rec.stop_time == pytest.approx(t_star, abs=slump.STOP_WINDOW)
    with pytest.raises(ValueError):
        rec.record(1.0, p0, r0)


def test_front_speed_is_the_slope_the_stop_rule_reads():
    # the disc above, scaled by R(t) / 0.3 with R(t) = 0.3 + 0.05 (1 - exp(-t)), sampled every 0.05 s. Its measured
    # front is the outermost centres (per sector, scaled) + r0/2, so it moves at (R_f - r0/2) / 0.3 dR/dt, R_f the
    # front of the unscaled disc. The speed the recorder reports (the progress line's) is that at the mean time of
    # the latest 0.5 s window (its samples' mean time, about t - 0.25 s), within 1 %: the least-squares slope's own
    # error is a^2/10 = 0.6 % of f'''/f' (a = 0.25 s, the half-window; f'''/f' = 1 here)
    r0 = 0.01
    p0 = disc(0.3, r0)
    lever = (slump.measure_spread(p0, r0).front_radius - 0.5 * r0) / 0.3
    rec = slump.SlumpRecorder()
    for t in np.arange(0.0, 3.0, 0.05):
        p = p0.copy()
        p[:, :2] *= (0.3 + 0.05 * (1 - math.exp(-t))) / 0.3
        rec.record(t, p, r0)
        if t < slump.STOP_WINDOW - 1e-9:
            assert rec.front_speed() is None  # no window yet
        else:
            mean = np.mean([ti for ti in rec.t if ti >= t - slump.STOP_WINDOW])
            assert rec.front_speed() == pytest.approx(lever * 0.05 * math.exp(-mean), rel=0.01)


def test_a_pause_is_not_a_stop():
    # a front at 10 mm/s that halts for 0.8 s at t = 5 s (windows wholly inside the halt are quiet), moves on
    # until 8 s and then rests: the halt is a pause, revoked when the front moves again, and only the rest is a stop;
    # the run loop's ``settled`` (run.until_stopped) waits a further window, which the pause never lasts.
    def radius(t):
        return 0.3 + 0.01 * (min(t, 5.0) + max(min(t, 8.0) - 5.8, 0.0))

    t = np.arange(0.0, 10.0, 0.02)
    r = np.array([radius(ti) for ti in t])
    stop, detected = slump.detect_stop(t, r)
    assert 8.0 - slump.STOP_WINDOW <= stop <= 8.0 + slump.STOP_WINDOW / 2 and detected <= 8.0 + slump.STOP_WINDOW
    assert slump.detect_stop(t[t < 7.0], r[t < 7.0]) == (None, None)
    r0 = 0.01
    p0 = disc(0.3, r0)
    rec, seen_stopped, settled_at = slump.SlumpRecorder(), False, None
    for ti in t:
        p = p0.copy()
        p[:, :2] *= radius(ti) / 0.3
        rec.record(ti, p, r0)
        seen_stopped |= 5.0 < ti < 6.0 and rec.stopped
        assert not (ti < 8.0 and rec.settled)
        if settled_at is None and rec.settled:
            settled_at = ti
    assert seen_stopped and rec.stopped and rec.stop_time == pytest.approx(stop, abs=0.05)
    (paused, resumed), = rec.pauses
    assert 5.0 <= paused <= 5.8 and 5.8 <= resumed <= 5.8 + slump.STOP_WINDOW
    assert settled_at == pytest.approx(rec.detected_at + slump.STOP_WINDOW, abs=0.03)
    assert rec.summary()["stop_pauses_s"] == [[paused, resumed]]


def test_height_profile_of_a_cylinder_and_a_cone():
    # off-axis and on a raised plate, so that the centre and z_base are used
    centre, z_base, R, H = (0.02, -0.01), 0.1, 0.1, 0.05
    p = lattice(lambda x, y: np.hypot(x, y) <= R, R + R0, layers=lambda x, y: np.full(len(x), H), z_base=z_base,
                centre=centre)
    r, h = slump.height_profile(p, R0, centre, z_base)
    assert len(r) == 20 and r[-1] == pytest.approx(R, abs=R0)
    assert np.all(np.abs(h - H) <= R0)
    # a cone h = H (1 - r/R): each bin is the cone's height at its centre within r0 (the column tops are r0 steps)
    R = 0.2
    p = lattice(lambda x, y: np.hypot(x, y) <= R - R0, R, layers=lambda x, y: H * (1 - np.hypot(x, y) / R))
    r, h = slump.height_profile(p, R0, r_max=R)
    assert np.all(np.abs(h - H * (1 - r / R)) <= R0)


def test_summary_is_json_with_the_required_keys():
    rec = slump.SlumpRecorder(centre=(0.45, 0.45))
    for t in np.arange(0.0, 2.0, 0.1):
        p = disc(0.1 + 0.1 * t, 0.01, layers=2)
        p[:, :2] += 0.45
        rec.record(t, p, 0.01)
    summary = json.loads(json.dumps(rec.summary(), allow_nan=False))
    assert isinstance(summary["t500_s"], float) and isinstance(summary["final_spread_m"], float)
    assert isinstance(summary["stopped"], bool) and summary["stopped"] is False and summary["stop_time_s"] is None
    assert len(summary["spread"]["t"]) == len(summary["spread"]["diameter_m"]) == 20
    assert summary["final_spread_m"] == summary["spread"]["diameter_m"][-1] == pytest.approx(2 * (0.1 + 0.19), abs=0.01)
    assert summary["height_profile"]["h_m"] == pytest.approx([0.02] * 20, abs=0.01)


def test_diverged_particles_are_ignored():
    p = disc(0.15)
    bad = np.array([[np.nan, 0.0, 0.0], [np.inf, 1.0, 0.0], [1e6, -1e6, 0.0], [1e300, 0.0, 0.0], [1e300, 1e300, 0.0]])
    assert slump.measure_spread(np.vstack([p, bad]), R0) == slump.measure_spread(p, R0)


@pytest.mark.parametrize("shape", ["star", "crescent", "off_axis"])
def test_extents_equal_a_projection_of_every_particle(shape):
    # the hull is taken of an outer ring only (slump.measure_spread): the extents must be those of all particles
    rng = np.random.default_rng(3)
    inside = {
        "star": lambda x, y: np.hypot(x, y) <= 0.2 + 0.08 * np.cos(5 * np.arctan2(y, x)),
        "crescent": lambda x, y: (np.hypot(x, y) <= 0.25) & (np.hypot(x - 0.12, y) >= 0.2),
        "off_axis": lambda x, y: np.hypot(x - 0.2, y - 0.1) <= 0.08,  # the axis outside the body: no ring cut
    }[shape]
    p = lattice(inside, 0.3)
    p[:, :2] += 0.2 * R0 * rng.standard_normal((len(p), 2))  # disordered, as SPH particles are
    s = slump.measure_spread(p, R0)
    keep = slump.coherent(p[:, :2], R0)
    assert (~keep).sum() <= 2  # at most the crescent's two horn tips, single particles with < 3 neighbours
    theta = np.pi * np.arange(slump.N_DIRECTIONS) / slump.N_DIRECTIONS
    proj = p[keep, :2] @ np.stack([np.cos(theta), np.sin(theta)])
    ext = proj.max(axis=0) - proj.min(axis=0) + R0
    i1 = np.argmax(ext)
    assert s.d1 == pytest.approx(ext[i1], abs=1e-12)
    assert s.d2 == pytest.approx(ext[(i1 + slump.N_DIRECTIONS // 2) % slump.N_DIRECTIONS], abs=1e-12)


def test_footprint_of_a_disc_a_ring_and_a_tongue():
    R = 0.2
    assert slump.footprint_diameter(disc(R, layers=3), R0) == pytest.approx(2 * R, abs=R0)
    # a hole takes its area away: a ring's footprint is the disc of the same area, 2 sqrt(R^2 - a^2)
    a = 0.1
    ring = lattice(lambda x, y: (np.hypot(x, y) <= R) & (np.hypot(x, y) > a), R + R0, layers=2)
    assert slump.footprint_diameter(ring, R0) == pytest.approx(2 * math.sqrt(R * R - a * a), abs=2 * R0)
    # a tongue two particles wide and 10 r0 long moves the EN front by 10 r0 but adds only its 20 r0^2
    along = R - 0.5 * R0 + R0 * np.arange(1, 11)
    tail = np.vstack([np.column_stack([along, np.full(10, y), np.full(10, 0.5 * R0)]) for y in (-0.5 * R0, 0.5 * R0)])
    body = disc(R)
    with_tail, without = (slump.footprint_diameter(p, R0) for p in (np.vstack([body, tail]), body))
    # within 2 r0^2: where the tongue meets the rim, the lattice disc's boundary steps by up to r0
    assert math.pi / 4 * (with_tail**2 - without**2) == pytest.approx(20 * R0 * R0, abs=2 * R0 * R0)
    assert slump.measure_spread(np.vstack([body, tail]), R0).front_max - slump.measure_spread(body, R0).front_max > 9 * R0


def test_concrete_beyond_the_plate_edge():
    # a disc of R = 0.2 m on a square plate of half-width 0.25 m lies over it; a particle 1 mm past the edge
    # along y (and below the plate's top, as one that ran off and fell) is beyond it, in plate coordinates
    centre = (0.45, 0.45)
    p = disc(0.2) + [*centre, 0.0]
    assert slump.beyond_plate(p, 0.25, centre) is None
    off = np.vstack([p, [[0.45 + 0.1, 0.45 - 0.251, -0.003]]])
    assert slump.beyond_plate(off, 0.25, centre) == len(p)
    rec = slump.SlumpRecorder(centre=centre, plate_half_width=0.25)
    rec.watch_edge(0.1, p)
    assert rec.left_plate is None
    rec.watch_edge(0.2, off)
    rec.watch_edge(0.3, off + [0.01, 0.0, 0.0])  # the first time is kept
    assert rec.left_plate["t_s"] == 0.2 and rec.left_plate["xy_m"] == pytest.approx([0.1, -0.251])
    # without a plate's half-width there is no edge
    free = slump.SlumpRecorder(centre=centre)
    free.watch_edge(0.2, off)
    assert free.left_plate is None
