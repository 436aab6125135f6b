"""Mixes 1-4 of Deeb, Kulasegaram & Karihaloo (2014) as data (`mixes.toml`, Table 1).

`load()` reads `mixes.toml` into `Mix` records (SI units, except the fields named by their unit,
e.g. spread_mm); `fibre_viscosity()` is the paper's Eq. (1) and `recomputed_viscosity()` applies it to
Mix 2 (from Mix 1) and Mix 4 (from Mix 3).

Eq. (1) against Table 1, with the printed inputs (eta_NF of Mixes 1 and 3, phi_f = 0.5
and 2.5 %, l_d = 54.5):

    Mix 2: 9.77 Pa s x 4.3101 = 42.11 Pa s   (Table 1: 42.1)
    Mix 4: 3.1  Pa s x 17.550 = 54.41 Pa s   (Table 1: 54.3)

Mix 2 is reproduced to Table 1's last digit. Mix 4 is 0.11 Pa s (0.2 %) above 54.3:
the input 3.1 Pa s has two significant figures, so eta_NF could lie anywhere in
[3.05, 3.15) Pa s and Eq. (1) anywhere in [53.5, 55.3) Pa s; 54.3 is what an unrounded
eta_NF = 3.094 Pa s gives, so the paper most likely used Mix 3's viscosity before
rounding. Nothing here is tuned to hide the gap. The aspect ratio matters more than
one might think: with the unrounded 30 / 0.55 = 54.55 Eq. (1) gives 42.16 and 54.48
Pa s (Mix 2 then rounds to 42.2, not 42.1), so the rounded 54.5 of the issue is the
value consistent with Table 1. The fibre-free counterparts (Mix 1 for Mix 2, Mix 3 for
Mix 4) are an inference from Table 1's identical constituents; the paper does not
print eta_NF for the fibre mixes.
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass
from pathlib import Path

DEFAULT_PATH = Path(__file__).with_name("mixes.toml")

# Table 1's rows as keys of [mixN], in the TOML's units.
CONSTITUENTS = (
    "cement_kg", "micro_silica_kg", "ggbs_kg", "limestone_powder_lt_2mm_kg",
    "coarse_aggregate_lt_10mm_kg", "sand_lt_2mm_kg", "quartz_sand_9_300um_kg",
    "quartz_sand_250_600um_kg", "water_kg",
)


class MixError(ValueError):
    """A malformed mixes.toml: the message names the file, the table, the key and what was expected."""


@dataclass(frozen=True)
class Fibre:
    """The steel fibre: length and diameter (m), aspect ratio l_d (-), density (kg/m^3)."""

    length: float
    diameter: float
    aspect_ratio: float
    density: float


@dataclass(frozen=True)
class AggregateClass:
    """A Table 2 class of large aggregates modelled as separate particles.

    diameter (m), density (kg/m^3), volume_fraction (-, of the cone's volume),
    particles (count at the paper's 23,581), assigned_volume (m^3 per particle).
    """

    diameter: float
    density: float
    volume_fraction: float
    particles: int
    assigned_volume: float


@dataclass(frozen=True)
class Mix:
    """One mix of Table 1.

    density (kg/m^3); plastic_viscosity and yield_stress (Pa s, Pa) are the rheology the
    simulation uses; table_viscosity (Pa s) is Table 1's value; spread_mm and t500_s are
    the measured final spread (mm) and t500 (s); fibre_volume_fraction is a fraction
    (not %); constituents are Table 1's masses (kg, per m^3 of concrete); aggregates are
    Table 2's classes (Mix 1 only); fibre_free_counterpart names the mix that is this
    one without fibres (fibre mixes only).
    """

    key: str
    name: str
    density: float
    plastic_viscosity: float
    yield_stress: float
    table_viscosity: float
    spread_mm: float
    t500_s: float
    compressive_strength_mpa: float
    fibre_volume_fraction: float
    superplasticiser_to_water: float
    water_to_binder: float
    constituents: dict[str, float]
    fibre: Fibre | None = None
    fibre_free_counterpart: str | None = None
    aggregates: tuple[AggregateClass, ...] = ()

    @property
    def spread(self) -> float:
        """Measured final spread diameter (m)."""
        return self.spread_mm * 1e-3


def _get(table: dict, key: str, where: str, kind: type, expected: str):
    """table[key], checked: a missing key or a wrong type names where, the key and what is expected."""
    if key not in table:
        raise MixError(f"{where}: missing key '{key}' (expected {expected})")
    value = table[key]
    # A TOML integer is a fine float; bool is an int subclass in Python but never a number here.
    ok = isinstance(value, (int, float) if kind is float else kind) and not isinstance(value, bool)
    if not ok:
        raise MixError(f"{where}: key '{key}' is {type(value).__name__} {value!r}, expected {expected}")
    if kind is float:
        value = float(value)
        if not math.isfinite(value) or value < 0:
            raise MixError(f"{where}: key '{key}' = {value!r}, expected {expected} (finite, >= 0)")
    return value


def _number(table, key, where, unit):
    return _get(table, key, where, float, f"a number in {unit}")


def _table(table, key, where):
    return _get(table, key, where, dict, "a table")


def _fibre(data: dict, where: str) -> Fibre:
    t = _table(data, "fibre", where)
    w = f"{where} [fibre]"
    return Fibre(length=_number(t, "length_mm", w, "mm") * 1e-3, diameter=_number(t, "diameter_mm", w, "mm") * 1e-3,
                 aspect_ratio=_number(t, "aspect_ratio", w, "- (length/diameter)"),
                 density=_number(t, "density_kg_m3", w, "kg/m^3"))


def _aggregates(t: dict, where: str) -> tuple[AggregateClass, ...]:
    if "table2" not in t:
        return ()
    rows = _get(_table(t, "table2", where), "aggregates", f"{where}.table2", list, "an array of tables")
    out = []
    for i, row in enumerate(rows):
        w = f"{where}.table2.aggregates[{i}]"
        if not isinstance(row, dict):
            raise MixError(f"{w}: is {type(row).__name__}, expected a table")
        out.append(AggregateClass(
            diameter=_number(row, "diameter_mm", w, "mm") * 1e-3, density=_number(row, "density_kg_m3", w, "kg/m^3"),
            volume_fraction=_number(row, "volume_fraction_percent", w, "%") / 100,
            particles=_get(row, "particles", w, int, "an integer count"),
            assigned_volume=_number(row, "assigned_volume_mm3", w, "mm^3") * 1e-9))
    return tuple(out)


def load(path: str | Path | None = None) -> dict[str, Mix]:
    """Read mixes.toml (default: next to this module) into {'mix1': Mix, ...}; raises MixError when malformed."""
    path = Path(path) if path is not None else DEFAULT_PATH
    try:
        with open(path, "rb") as f:
            data = tomllib.load(f)
    except tomllib.TOMLDecodeError as e:
        raise MixError(f"{path}: not valid TOML: {e}") from e
    fibre = _fibre(data, str(path))
    mixes = {}
    for key in sorted(k for k in data if k.startswith("mix")):
        where = f"{path} [{key}]"
        t = _table(data, key, str(path))
        rheology = _table(t, "rheology", where)
        phi = _number(t, "fibre_volume_fraction_percent", where, "%") / 100
        counterpart = _get(t, "fibre_free_counterpart", where, str, "a mix name") if phi > 0 else None
        mixes[key] = Mix(
            key=key, name=_get(t, "name", where, str, "a string"),
            density=_number(t, "density_kg_m3", where, "kg/m^3"),
            plastic_viscosity=_number(rheology, "plastic_viscosity_pa_s", f"{where}.rheology", "Pa s"),
            yield_stress=_number(rheology, "yield_stress_pa", f"{where}.rheology", "Pa"),
            table_viscosity=_number(t, "plastic_viscosity_pa_s", where, "Pa s"),
            spread_mm=_number(t, "spread_mm", where, "mm"), t500_s=_number(t, "t500_s", where, "s"),
            compressive_strength_mpa=_number(t, "compressive_strength_mpa", where, "MPa"),
            fibre_volume_fraction=phi,
            superplasticiser_to_water=_number(t, "superplasticiser_to_water", where, "- (ratio)"),
            water_to_binder=_number(t, "water_to_binder", where, "- (ratio)"),
            constituents={c: _number(t, c, where, "kg") for c in CONSTITUENTS},
            fibre=fibre if phi > 0 else None, fibre_free_counterpart=counterpart,
            aggregates=_aggregates(t, where))
    if not mixes:
        raise MixError(f"{path}: no [mixN] tables")
    for m in mixes.values():
        if m.fibre_free_counterpart is not None and m.fibre_free_counterpart not in mixes:
            raise MixError(f"{path} [{m.key}]: fibre_free_counterpart '{m.fibre_free_counterpart}' is not a mix "
                           f"(expected one of {sorted(mixes)})")
    return mixes


def fibre_viscosity(eta_nf: float, phi_f: float, aspect_ratio: float) -> float:
    """Plastic viscosity of the fibre-reinforced SCC, Eq. (1) of the paper (Pa s).

        eta = eta_NF * { (1 - phi_f) + pi * phi_f * l_d**2 / (3 * ln(2 * l_d)) }

    eta_nf: plastic viscosity of the same mix without fibres, eta_NF (Pa s);
    phi_f: fibre volume fraction (-, e.g. 0.005 for 0.5 %);
    aspect_ratio: fibre length / diameter, l_d (-).
    From the paper (section 2, after Ghanbari & Karihaloo 2009): rigid slender fibres
    in translation and rotation (Russell's slender-body resistance), randomly oriented,
    dilute (phi_f < 3 %).
    """
    if not (eta_nf > 0 and 0 <= phi_f < 1 and aspect_ratio > 0.5):
        raise ValueError(f"Eq. (1) needs eta_nf > 0, 0 <= phi_f < 1, aspect_ratio > 0.5; got {eta_nf}, {phi_f}, {aspect_ratio}")
    ld = aspect_ratio
    return eta_nf * ((1 - phi_f) + math.pi * phi_f * ld**2 / (3 * math.log(2 * ld)))


def recomputed_viscosity(mixes: dict[str, Mix], key: str) -> float:
    """Eq. (1) for fibre mix `key` from its fibre-free counterpart's Table 1 viscosity (Pa s)."""
    mix = mixes[key]
    if mix.fibre is None or mix.fibre_free_counterpart is None:
        raise ValueError(f"{key} has no fibres: Eq. (1) does not apply")
    base = mixes[mix.fibre_free_counterpart]
    return fibre_viscosity(base.table_viscosity, mix.fibre_volume_fraction, mix.fibre.aspect_ratio)
