"""The slump-flow test scene (EN 12350-8, paper sections 2 and 6): ``template = "slump"``.

A scene with ``template = "slump"`` declares no ``[[fluid]]`` or ``[[wall]]``
tables: they are made from the keys below.

- The Abrams cone, a frustum of base radius 100 mm, top radius 50 mm and height
  300 mm standing on the plate (filled volume pi H (R^2 + R r + r^2) / 3 =
  5.498e-3 m^3), is filled with the concrete in rings (conformal fill) or, as
  the paper did, at random (``cone.placement``, packed by ``resolution.packing``), and has
  four dummy layers on its lateral surface (conformal), open at both ends.
- The cone is lifted straight up at ``cone.lift_speed`` from t = 0 (the paper:
  0.15 and 1 m/s): its dummy particles move with it, the concrete touching it
  feels its wall condition (paper Fig. 3d), the rest is a free surface, and the
  cone leaves the scene once it is a kernel support clear of the concrete, or
  once lifted ``cone.lift_height`` (default its height: 2 s at 0.15 m/s, within
  EN 12350-8's 1-3 s), as the operator takes it away. Without that, concrete
  that a friction cone carries up (the paper's coefficient pulls more than the
  concrete's weight, reports/verification/wall_friction.md) would ride with it
  out of the domain: a 2,000-particle Mix 1 run stopped so at 3.5 s.
- The base plate, ``plate.size`` square (EN 12350-8: at least 900 mm), has four
  dummy layers below its top face z = 0.
- ``walls.base`` and ``walls.cone`` choose each wall's condition; "friction"
  (the paper's, for both) is the slip traction of solver.effects.friction with
  ``walls.friction_coefficient``. The paper's 0.55 N s/m per particle at its
  resolution (r0 = 6.154 mm) is c = 0.55 / r0^2 = 1.45e4 Pa s/m, the default.
  The template adds the "friction" effect when a wall needs it.

The domain spans the plate and, above it, the cone lifted until it clears the
concrete. A run records the spread, t500 and the stop with solver.measure.slump's
recorder, which the template declares (``slump.sample_every``, ``slump.stop_speed``,
the plate's edge), and, where the scene declares ``run.handover_time`` or
``run.handover_depth``, the hand-over of the late flow to the depth-averaged sheet
(solver.sheet.handover), which continues that recorder's series.
"""
import math

from solver.core.keys import Key, OneOf, nonnegative, positive
from solver.core.errors import SceneError
from solver.measure.slump import SlumpRecorder
from solver.sheet.handover import HandOver, film_of
from solver.scene.templates import Template, register

PAPER_SPACING = (5.498e-3 / 23581) ** (1.0 / 3.0)  # m: the paper's resolution, 233.15 mm^3 per particle
PAPER_FRICTION = 0.55 / PAPER_SPACING**2  # Pa s/m: 0.55 N s/m per particle over the particle's wall area
CONDITIONS = OneOf("no-slip", "free-slip", "friction")

KEYS = (
    Key("cone", "base_radius", positive, 0.1, "m", 'slump template: cone radius at the plate (EN 12350-8: 100 mm)'),
    Key("cone", "top_radius", positive, 0.05, "m", "slump template: cone radius at the top (50 mm)"),
    Key("cone", "height", positive, 0.3, "m", "slump template: cone height (300 mm)"),
    Key("cone", "lift_speed", positive, 0.15, "m/s", "slump template: speed at which the cone is lifted from t = 0 (paper: 0.15 and 1)"),
    Key("cone", "lift_height", positive, None, "m", "slump template: the cone is taken away once lifted this far, concrete still on it or not (default: cone.height)"),
    Key("cone", "placement", OneOf("conformal", "random"), "conformal", "-",
        "slump template: the concrete in rings that fit the cone, or drawn at random (the paper's; pack it with resolution.packing)"),
    Key("plate", "size", positive, 1.0, "m", "slump template: side of the square base plate (EN 12350-8: at least 0.9 m)"),
    Key("walls", "base", CONDITIONS, "friction", "-", "slump template: condition of the base plate"),
    Key("walls", "cone", CONDITIONS, "friction", "-", "slump template: condition of the cone"),
    Key("walls", "friction_coefficient", nonnegative, round(PAPER_FRICTION, 1), "Pa s/m",
        "slump template: traction per unit slip velocity of friction walls (paper: 0.55 N s/m per particle = 1.45e4 Pa s/m)"),
    Key("slump", "sample_every", positive, 0.02, "s", "slump template: simulated time between spread measurements (solver.measure.slump)"),
    Key("slump", "stop_speed", positive, 1e-3, "m/s", "slump template: the flow has stopped when the mean front radius grows slower than this"),
    Key("run", "handover_time", positive, None, "s",
        "slump template: end the 3D run at this time and spread the concrete on as a depth-averaged film to its stop or run.end_time (solver.sheet.handover; default: no hand-over)"),
    Key("run", "handover_depth", positive, None, "-",
        "slump template: hand over (as run.handover_time) once the mean depth, the fluid's volume over the disc of the spread, is at most this many particle spacings"),
    Key("run", "handover_cell", positive, 1e-3, "m", "slump template: radial cell width of the depth-averaged film after a hand-over"),
    Key("run", "handover_sample_every", positive, 0.1, "s", "slump template: simulated time between the film's spread samples after a hand-over"),
)


def _value(raw, key):
    table = raw.get(key.section, {})
    if not isinstance(table, dict):
        raise SceneError(f"[{key.section}] must be a table")
    return key.kind.parse(key.path, table[key.name]) if key.name in table else key.default


def expand(raw):
    """The raw scene with the cone, the plate, the fluid, the domain and the effects the template implies."""
    if raw.get("fluid") or raw.get("wall"):
        raise SceneError('template = "slump" makes the [[fluid]] and [[wall]] tables itself: remove them from the scene')
    v = {k.path: _value(raw, k) for k in KEYS}
    r1, r2, height, size = v["cone.base_radius"], v["cone.top_radius"], v["cone.height"], v["plate.size"]
    if r2 > r1:
        raise SceneError(f"cone.top_radius = {r2:g}: must not exceed cone.base_radius = {r1:g}")
    if size < 2 * r1:
        raise SceneError(f"plate.size = {size:g}: must be at least the cone's base diameter {2 * r1:g} m")
    cone = {"shape": "cone", "base": [0.0, 0.0, 0.0], "radius_bottom": r1, "radius_top": r2, "height": height}
    friction = v["walls.friction_coefficient"]
    out = dict(raw)
    out["fluid"] = [dict(cone, placement=v["cone.placement"])]
    half = size / 2
    out["wall"] = [
        {"shape": "box", "lo": [-half, -half, -1.0], "hi": [half, half, 0.0], "mode": "solid", "placement": "conformal",
         "condition": v["walls.base"], "friction_coefficient": friction},
        dict(cone, mode="container", open=["top", "bottom"], placement="conformal", condition=v["walls.cone"],
             friction_coefficient=friction, velocity=[0.0, 0.0, v["cone.lift_speed"]],
             travel=v["cone.lift_height"] if v["cone.lift_height"] is not None else height),
    ]
    margin = 0.05 * size
    out.setdefault("domain", {"lo": [-half - margin, -half - margin, -0.1], "hi": [half + margin, half + margin, 2.5 * height]})
    effects = list(raw.get("effects", []))
    if "friction" in (v["walls.base"], v["walls.cone"]) and "friction" not in effects:
        # after "viscosity": the place does not change what is computed (friction only offers the viscous solve a
        # wall condition), but it is part of the resolved scene, and so of the stored runs' keys (cases/sweep.py)
        effects.insert(effects.index("viscosity") + 1 if "viscosity" in effects else len(effects), "friction")
    out["effects"] = effects
    return out


def cone_volume(raw_or_scene):
    """Filled volume of the cone (m^3): pi H (R^2 + R r + r^2) / 3."""
    v = {k.path: _value(raw_or_scene, k) for k in KEYS}
    r1, r2 = v["cone.base_radius"], v["cone.top_radius"]
    return math.pi * v["cone.height"] * (r1 * r1 + r1 * r2 + r2 * r2) / 3.0


def plate_half_width(raw_or_scene):
    """Half the side of the square base plate (m); the plate is centred on the cone's axis."""
    return 0.5 * _value(raw_or_scene, next(k for k in KEYS if k.path == "plate.size"))


def recorders(scene):
    """The slump-flow test's measurements for a run of the resolved ``scene``: the spread sampled every
    ``slump.sample_every``, the stop at ``slump.stop_speed``, the plate's edge."""
    slump = SlumpRecorder(threshold=scene["slump"]["stop_speed"], plate_half_width=plate_half_width(scene),
                          sample_every=scene["slump"]["sample_every"])
    handover = _handover(scene)
    if handover is None:
        return [slump]
    film, cleared = handover
    run = scene["run"]
    # after the slump recorder, whose series it continues (its summary entries then override the slump's final spread)
    return [slump, HandOver(slump, film, plate_half_width(scene), run["handover_cell"], run["handover_sample_every"],
                            run["end_time"], run["until_stopped"], at_time=run["handover_time"], at_depth=run["handover_depth"],
                            not_before=cleared)]


def _handover(scene):
    """(the film, the time by which the cone has gone, s) of a resolved scene that declares a hand-over, None if it
    declares none; SceneError where it cannot be made."""
    run = scene["run"]
    if run["handover_time"] is None and run["handover_depth"] is None:
        return None
    if run["handover_time"] is not None and run["handover_depth"] is not None:
        raise SceneError(f"run.handover_time = {run['handover_time']:g} and run.handover_depth = {run['handover_depth']:g}: "
                         "give one criterion of the hand-over, not both")
    lift = scene["cone"]["lift_height"] if scene["cone"]["lift_height"] is not None else scene["cone"]["height"]
    cleared = lift / scene["cone"]["lift_speed"]
    if run["handover_time"] is not None and run["handover_time"] < cleared:
        raise SceneError(f"run.handover_time = {run['handover_time']:g}: before the cone is taken away (at {cleared:g} s at the latest: "
                         f"cone.lift_height / cone.lift_speed); the depth-averaged sheet has no cone: hand over at {cleared:g} s or later")
    return film_of(scene), cleared


def check(scene):
    """What the resolved ``scene`` asks of the template beyond each key's own range: a hand-over it can make."""
    _handover(scene)


SLUMP = register(Template("slump", KEYS, expand, recorders, check))
