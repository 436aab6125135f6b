"""mixes.toml holds Table 1 of the paper, and Eq. (1) recomputes the fibre mixes' viscosities."""

import math
import tomllib

import pytest

from validation.mixes import DEFAULT_PATH, MixError, fibre_viscosity, load, recomputed_viscosity

MIXES = load()


def test_table1_as_printed():
    m1, m2, m3, m4 = (MIXES[k] for k in ("mix1", "mix2", "mix3", "mix4"))
    assert [m.name for m in (m1, m2, m3, m4)] == ["Mix 1", "Mix 2", "Mix 3", "Mix 4"]
    assert m1.constituents["cement_kg"] == 500 and m3.constituents["cement_kg"] == 543.5
    assert m3.constituents["ggbs_kg"] == 311.5 and m1.constituents["ggbs_kg"] == 0
    assert m2.constituents["coarse_aggregate_lt_10mm_kg"] == 833 and m4.constituents["quartz_sand_250_600um_kg"] == 470
    assert m1.constituents["water_kg"] == 138 and m4.constituents["water_kg"] == 188
    assert (m2.superplasticiser_to_water, m4.superplasticiser_to_water) == (0.14, 0.28)
    assert [m.density for m in (m1, m2, m3, m4)] == [2454.0, 2480.7, 2242.4, 2381.4]
    assert [m.spread_mm for m in (m1, m2, m3, m4)] == [805, 760, 910, 850]
    assert [m.t500_s for m in (m1, m2, m3, m4)] == [2.20, 3, 3, 3]
    assert [m.table_viscosity for m in (m1, m2, m3, m4)] == [9.77, 42.1, 3.1, 54.3]
    assert [m.compressive_strength_mpa for m in (m1, m2, m3, m4)] == [80, 100, 140, 160]
    assert [m.fibre_volume_fraction for m in (m1, m2, m3, m4)] == [0, 0.005, 0, 0.025]
    assert m1.spread == pytest.approx(0.805)


def test_table1_is_self_consistent():
    # Water/(cement + micro-silica + GGBS) as printed, to its two decimals.
    for m in MIXES.values():
        c = m.constituents
        assert c["water_kg"] / (c["cement_kg"] + c["micro_silica_kg"] + c["ggbs_kg"]) == pytest.approx(m.water_to_binder, abs=0.005)
    # The fibre mixes' densities are the fibre-free ones with phi_f of the volume steel
    # at 7800 kg/m^3 (not printed), to the printed 0.1 kg/m^3.
    for key in ("mix2", "mix4"):
        m, base = MIXES[key], MIXES[MIXES[key].fibre_free_counterpart]
        phi = m.fibre_volume_fraction
        assert (1 - phi) * base.density + phi * m.fibre.density == pytest.approx(m.density, abs=0.1)


def test_table2_mix1_aggregates():
    big = MIXES["mix1"].aggregates
    assert [(a.diameter, a.density, a.volume_fraction, a.particles) for a in big] == [(0.010, 2800, 0.15, 1575), (0.008, 2800, 0.11, 2256)]
    # Table 2's total density 2454 is the volume average with the 74 % paste at 2332.4 kg/m^3.
    assert 0.74 * 2332.4 + sum(a.volume_fraction * a.density for a in big) == pytest.approx(2454.0, abs=0.05)
    # Assigned volume = real sphere volume x density / 2454 (section 5), to Table 2's digits.
    for a in big:
        assert math.pi / 6 * a.diameter**3 * a.density / 2454.0 == pytest.approx(a.assigned_volume, rel=1e-4)
    assert MIXES["mix3"].aggregates == ()


def test_rheology_used():
    for m in MIXES.values():
        assert m.yield_stress == 200.0
        assert m.plastic_viscosity == m.table_viscosity
    assert MIXES["mix2"].fibre.aspect_ratio == 54.5 and MIXES["mix2"].fibre.length == pytest.approx(0.030)
    assert MIXES["mix1"].fibre is None


# half_digit: half a unit of the last printed digit of the input eta_NF (9.77, 3.1 Pa s).
@pytest.mark.parametrize("key, table, eq1, half_digit", [("mix2", 42.1, 42.11, 0.005), ("mix4", 54.3, 54.41, 0.05)])
def test_eq1_recomputes_fibre_mixes(key, table, eq1, half_digit):
    eta = recomputed_viscosity(MIXES, key)
    # What Eq. (1) gives with the printed inputs: 9.77 x 4.3101 and 3.1 x 17.550.
    assert eta == pytest.approx(eq1, abs=0.005)
    # Against Table 1: the input eta_NF is printed to its last digit (9.77, 3.1), so Eq. (1)
    # is known to factor x half a unit of that digit; the output is printed to 0.1 Pa s.
    # Mix 2: 4.31 x 0.005 + 0.05 = 0.07 Pa s; Mix 4: 17.55 x 0.05 + 0.05 = 0.93 Pa s.
    base = MIXES[MIXES[key].fibre_free_counterpart]
    factor = eta / base.table_viscosity
    assert abs(eta - table) <= factor * half_digit + 0.05


def test_table3_fibre_particles():
    # Table 3's assigned volume per fibre-end particle is the fibres' mass over the mix
    # density, shared by the end particles, with steel at 7800 kg/m^3 (as in Table 1).
    raw = tomllib.loads(DEFAULT_PATH.read_text())
    for key in ("mix2", "mix4"):
        t, m = raw[key]["table3"], MIXES[key]
        assert t["fibre_end_particles"] == 2 * t["fibres"]
        mass_volume = m.fibre_volume_fraction * 5.498e6 * m.fibre.density / m.density  # mm^3, cone of section 7
        assert mass_volume / t["fibre_end_particles"] == pytest.approx(t["assigned_volume_mm3"], rel=2e-4)


def test_eq1_limits():
    assert fibre_viscosity(9.77, 0.0, 54.5) == 9.77
    with pytest.raises(ValueError, match="Eq. \\(1\\)"):
        fibre_viscosity(9.77, -0.01, 54.5)
    with pytest.raises(ValueError, match="no fibres"):
        recomputed_viscosity(MIXES, "mix1")


def _broken(tmp_path, old, new):
    text = DEFAULT_PATH.read_text()
    assert old in text
    path = tmp_path / "mixes.toml"
    path.write_text(text.replace(old, new, 1))
    return path


def test_missing_key_names_mix_and_key(tmp_path):
    path = _broken(tmp_path, "density_kg_m3 = 2480.7\n", "")
    with pytest.raises(MixError, match=r"\[mix2\]: missing key 'density_kg_m3' \(expected a number in kg/m\^3\)"):
        load(path)


def test_wrong_type_names_mix_and_key(tmp_path):
    path = _broken(tmp_path, "t500_s = 2.20", 't500_s = "fast"')
    with pytest.raises(MixError, match=r"\[mix1\]: key 't500_s' is str 'fast', expected a number in s"):
        load(path)
    path = _broken(tmp_path, "yield_stress_pa = 200.0", "yield_stress_pa = true")
    with pytest.raises(MixError, match=r"\[mix1\]\.rheology: key 'yield_stress_pa' is bool"):
        load(path)
