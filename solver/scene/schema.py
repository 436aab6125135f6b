"""Scene files: the one documented source of every key, loading, overrides, checks.

A scene is a TOML file. Each key is declared once below (or by the effect that
owns it) as a :class:`Key` with its type, default, unit, allowed range and
meaning; ``scc-sph keys`` prints the reference table generated from these
declarations (docs/scene-keys.md). Loading checks every value and raises
:class:`SceneError` with one line naming the key, the value and what is allowed.
"""
import tomllib

from solver import effects
from solver.core.errors import SceneError
from solver.core.geometry import region_box
from solver.core.keys import (REQUIRED, Boolean, Key, ListOf, Number, OneOf, Text, bool3, nonnegative, one_of,
                              positive, show, text, vec3)
from solver.scene import templates

CORE_KEYS = (
    Key("", "effects", ListOf(Text()), [], "-", "physics effects the step composes, in order (see the effect tables)"),
    Key("", "template", one_of("", *templates.registry()), "", "-",
        'a scene that makes its own regions and effects: one of the templates of solver.scene.templates (their keys in the template tables)'),
    Key("scene", "name", text, "", "-", "short name of the scene"),
    Key("scene", "description", text, "", "-", "what the scene is for"),
    Key("domain", "lo", vec3, REQUIRED, "m", "lower corner of the domain; the particle lattice starts here"),
    Key("domain", "hi", vec3, REQUIRED, "m", "upper corner; a fluid particle leaving the domain stops the run"),
    Key("domain", "periodic", bool3, [False, False, False], "-", "periodic directions x, y, z (domain length >= 3 supports)"),
    Key("resolution", "spacing", positive, None, "m", "initial particle spacing r0 (give this or resolution.particles)"),
    Key("resolution", "particles", Number(1, integer=True), None, "-", "target number of fluid particles; sets the spacing"),
    Key("resolution", "seed", Number(0, integer=True), 0, "-", "seed of the random generator of the particle generation (the same seed gives the same particles)"),
    Key("resolution", "packing", Number(0, integer=True), 0, "-",
        "iterations of the packing that evens out the generated fluid's kernel sums before the run (solver.step.packing): random fills and aggregates need it"),
    Key("resolution", "smoothing_ratio", Number(1.0, 2.0), 1.3, "-", "smoothing length h over spacing r0 (h = 1.3 r0: about 70 neighbours)"),
    Key("material", "density", positive, REQUIRED, "kg/m^3", "density rho of the continuum"),
    Key("material", "plastic_viscosity", nonnegative, 0.0, "Pa s", "plastic (Newtonian) viscosity eta"),
    Key("material", "yield_stress", nonnegative, 0.0, "Pa", "yield stress tau0 of the Bingham and Herschel-Bulkley models"),
    Key("material", "papanastasiou_m", positive, 1e5, "s", "regularisation m of Eq. (2) (paper: 1e5 s)"),
    Key("material", "flow_index", positive, 1.0, "-", "power-law index n of the Herschel-Bulkley model"),
    Key("timestep", "cfl", positive, 0.1, "-", "alpha_1 of Eq. (13): dt <= alpha_1 r0 / V_max"),
    Key("timestep", "viscous", positive, 0.1, "-", "alpha_2 of Eq. (13): dt <= alpha_2 r0^2 rho / eta (explicit viscosity)"),
    Key("timestep", "force", positive, 0.25, "-", "force criterion: dt <= force sqrt(h / a_max), a_max the largest gravity + viscous acceleration"),
    Key("timestep", "force_limits_step", Boolean(), True, "-",
        "whether the force criterion bounds the step; false: it sets only the density relaxation time (the implicit "
        "pressure takes the body force, so the CFL criterion and the effects' limits bound the step: solver/step/simulation.py)"),
    Key("timestep", "max", positive, 0.01, "s", "largest time step"),
    Key("timestep", "min", positive, 1e-7, "s", "a stable time step below this stops the run as blown up"),
    Key("kernel", "correction", Boolean(), True, "-", "gradient correction of Bonet & Lok (kernel correction always on)"),
    Key("kernel", "max_condition", Number(1.0), 10.0, "-", "condition number of the correction matrix above which it is dropped"),
    Key("projection", "tolerance", positive, 1e-8, "-", "relative residual at which the pressure PCG stops"),
    Key("projection", "max_iterations", Number(1, integer=True), 2000, "-", "PCG iteration limit; exceeding it stops the run"),
    Key("projection", "density_relaxation", Number(0.0, 1.0), 1.0, "-", "fraction gamma of the kernel-sum error removed per force time scale (0: divergence-free only)"),
    Key("projection", "relaxation_time", positive, None, "s",
        "time tau within which the density relaxation undoes its fraction of the kernel-sum error (default: the force "
        "criterion's time, timestep.force sqrt(h / a_max))"),
    Key("projection", "wall_contact", one_of("unilateral", "bilateral"), "unilateral", "-",
        "walls push but do not pull: a pair whose contact pressure would be below zero releases the fluid to air "
        "(unilateral), or every wall pair holds the fluid's normal velocity to the wall's, pulling too (bilateral): "
        "solver/step/projection.py"),
    Key("projection", "surface_threshold", Number(0.0, 1.0, lo_open=True), 0.8, "-", "free-surface candidates where div r < threshold x its full-support value (then the scan of Marrone et al. 2010: solver/step/projection.py)"),
    Key("run", "end_time", positive, REQUIRED, "s", "simulated time at which the run ends"),
    Key("run", "max_steps", Number(1, integer=True), 10_000_000, "-", "step limit (a safety cap)"),
    Key("run", "until_stopped", Boolean(), False, "-", "slump template: end the run when the flow has stopped and stayed stopped for a further 0.5 s (the window of the stop rule, solver/measure/slump.py), so that a pause does not end it (run.end_time is then a cap)"),
    Key("output", "every", positive, None, "s", "simulated time between frames and checkpoints (default run.end_time / 20)"),
    Key("output", "progress_every", positive, 5.0, "s", "wall time between progress lines"),
)

SHAPE_KEYS = {
    "box": {"lo": vec3, "hi": vec3},
    "cylinder": {"base": vec3, "radius": positive, "height": positive},
    "cone": {"base": vec3, "radius_bottom": positive, "radius_top": positive, "height": positive},
}
SHAPE_DOCS = {
    "shape": ("-", '"box" (lo, hi), "cylinder" (base, radius, height) or "cone" (base, radius_bottom, radius_top, height); axes along z'),
    "lo": ("m", "box: lower corner"),
    "hi": ("m", "box: upper corner"),
    "base": ("m", "cylinder, cone: centre of the base"),
    "radius": ("m", "cylinder: radius"),
    "radius_bottom": ("m", "cone: radius at the base"),
    "radius_top": ("m", "cone: radius at the top"),
    "height": ("m", "cylinder, cone: height"),
}
FLUID_KEYS = (
    Key("fluid", "placement", one_of("lattice", "conformal", "random"), "lattice", "-",
        "particles on the lattice, or a cylinder or cone filled in rings that fit its lateral surface, or drawn "
        "uniformly at random in it (resolution.seed; pack them with resolution.packing)"),
)
WALL_KEYS = (
    Key("wall", "mode", one_of("solid", "container"), REQUIRED, "-", "dummy layers inside the shape (a plate) or outside it with the fluid inside (a tank)"),
    Key("wall", "open", ListOf(one_of("top", "bottom")), [], "-", "container: faces left open"),
    Key("wall", "layers", Number(1, integer=True), 4, "-", "dummy particle layers, r0 apart (paper section 6: four)"),
    Key("wall", "condition", one_of("no-slip", "free-slip", "friction"), "no-slip", "-",
        'velocity condition: no-slip, free-slip, or "friction" (a slip traction in series with the viscous stress: solver.effects.friction)'),
    Key("wall", "friction_coefficient", nonnegative, 0.0, "Pa s/m", 'friction walls: traction per unit slip velocity, t = -c (v - v_w)_t'),
    Key("wall", "placement", one_of("lattice", "conformal"), "lattice", "-",
        'dummy particles on the lattice (staircased curved faces), or conformal: on the lateral surface of an open cylinder or cone container, below the top face of a solid box (a plate)'),
    Key("wall", "velocity", vec3, [0.0, 0.0, 0.0], "m/s", "velocity of a moving wall (a lifted cone); its particles move with it and leave the scene once clear of the fluid"),
    Key("wall", "travel", positive, None, "m", "moving wall: it leaves the scene after moving this far, fluid still touching it or not (default: only once clear)"),
)


def all_keys():
    """Every key a scene may set: the core's, each template's and each effect's."""
    keys = list(CORE_KEYS)
    for template in templates.registry().values():
        keys.extend(template.keys)
    for cls in effects.registry().values():
        keys.extend(cls.keys)
    return keys


def _parse_shape(where, table, extra_keys):
    table = dict(table)
    shape = table.pop("shape", None)
    if shape is None:
        raise SceneError(f"{where}.shape is missing: must be one of " + ", ".join(f'"{s}"' for s in SHAPE_KEYS))
    OneOf(*SHAPE_KEYS).parse(f"{where}.shape", shape)
    out = {"shape": shape}
    allowed = dict(SHAPE_KEYS[shape])
    for name, kind in allowed.items():
        if name not in table:
            raise SceneError(f"{where}.{name} is missing: a {shape} needs " + ", ".join(allowed))
        out[name] = kind.parse(f"{where}.{name}", table.pop(name))
    for key in extra_keys:
        if key.name in table:
            out[key.name] = key.kind.parse(f"{where}.{key.name}", table.pop(key.name))
        elif key.default is REQUIRED:
            raise SceneError(f"{where}.{key.name} is missing: must be {key.kind.allowed()}")
        else:
            out[key.name] = key.default
    if table:
        name = sorted(table)[0]
        ok = ", ".join(["shape", *allowed, *(k.name for k in extra_keys)])
        raise SceneError(f"unknown key {where}.{name} for a {shape}: allowed keys are {ok}")
    if shape == "box" and any(h <= l for l, h in zip(out["lo"], out["hi"])):
        raise SceneError(f"{where}.hi = {show(out['hi'])}: must exceed {where}.lo = {show(out['lo'])} in every direction")
    return out


def resolve(raw):
    """Checked scene with defaults filled in, from a parsed TOML document."""
    name = raw.get("template", "")
    if name:
        known = templates.registry()
        if name not in known:
            raise SceneError(f"template = {show(name)}: must be one of " + ", ".join(f'"{n}"' for n in ["", *known]))
        raw = known[name].expand(raw)
    keys = all_keys()
    by_section = {}
    for k in keys:
        by_section.setdefault(k.section, {})[k.name] = k
    scene = {s: {} for s in by_section if s}
    raw = dict(raw)
    fluids = raw.pop("fluid", [])
    walls = raw.pop("wall", [])
    for name, value in raw.items():
        if isinstance(value, dict):
            if name not in by_section or not name:
                raise SceneError(f"unknown table [{name}]: allowed tables are " + ", ".join(sorted(s for s in by_section if s) + ["fluid", "wall"]))
            for kname, kval in value.items():
                if kname not in by_section[name]:
                    raise SceneError(f"unknown key {name}.{kname}: allowed keys in [{name}] are " + ", ".join(by_section[name]))
                scene[name][kname] = by_section[name][kname].kind.parse(f"{name}.{kname}", kval)
        elif name in by_section[""]:
            scene[name] = by_section[""][name].kind.parse(name, value)
        else:
            raise SceneError(f"unknown key {name}: allowed top-level keys are " + ", ".join(by_section[""]))
    for k in keys:
        target = scene if not k.section else scene[k.section]
        if k.name not in target:
            if k.default is REQUIRED:
                raise SceneError(f"{k.path} is missing: must be {k.kind.allowed()} ({k.unit})")
            target[k.name] = k.default
    registry = effects.registry()
    for i, e in enumerate(scene["effects"]):
        if e not in registry:
            raise SceneError(f"effects[{i}] = {show(e)}: must be one of " + ", ".join(f'"{n}"' for n in registry))
    if not isinstance(fluids, list) or not isinstance(walls, list) or not all(isinstance(t, dict) for t in [*fluids, *walls]):
        raise SceneError("fluid and wall must be arrays of tables: write [[fluid]] and [[wall]]")
    scene["fluid"] = [_parse_shape(f"fluid[{i}]", t, FLUID_KEYS) for i, t in enumerate(fluids)]
    for i, f in enumerate(scene["fluid"]):
        if f["placement"] in ("conformal", "random") and f["shape"] == "box":
            raise SceneError(f'fluid[{i}].placement = "{f["placement"]}": only for a cylinder or cone (got shape = "box")')
    scene["wall"] = [_parse_shape(f"wall[{i}]", t, WALL_KEYS) for i, t in enumerate(walls)]
    for i, w in enumerate(scene["wall"]):
        plate = w["shape"] == "box" and w["mode"] == "solid"
        shell = w["shape"] != "box" and w["mode"] == "container" and sorted(w["open"]) == ["bottom", "top"]
        if w["placement"] == "conformal" and not (plate or shell):
            raise SceneError(f'wall[{i}].placement = "conformal": only for a solid box (a plate) or a cylinder or cone with mode = "container" '
                             f'and open = ["top", "bottom"] (got shape = {show(w["shape"])}, mode = {show(w["mode"])}, open = {show(w["open"])})')
        if w["condition"] == "friction" and "friction" not in scene["effects"]:
            raise SceneError(f'wall[{i}].condition = "friction" needs the "friction" effect: add it to effects')
        if w["condition"] == "friction" and "viscosity" not in scene["effects"]:
            raise SceneError(f'wall[{i}].condition = "friction" needs the "viscosity" effect (the slip law acts in series with the '
                             'fluid\'s shear): add it to effects')
    if not scene["fluid"]:
        raise SceneError("fluid: the scene declares no [[fluid]] region; at least one is needed")
    res = scene["resolution"]
    if (res["spacing"] is None) == (res["particles"] is None):
        raise SceneError(
            f"resolution.spacing = {show(res['spacing'])}, resolution.particles = {show(res['particles'])}: give exactly one of them"
        )
    dom = scene["domain"]
    if any(h <= l for l, h in zip(dom["lo"], dom["hi"])):
        raise SceneError(f"domain.hi = {show(dom['hi'])}: must exceed domain.lo = {show(dom['lo'])} in every direction")
    for i, f in enumerate(scene["fluid"]):
        lo, hi = region_box(f)
        for axis, name in enumerate("xyz"):
            if hi[axis] <= dom["lo"][axis] or lo[axis] >= dom["hi"][axis]:
                raise SceneError(f"fluid[{i}] lies outside the domain: {name} from {lo[axis]:g} to {hi[axis]:g} m, the domain "
                                 f"from domain.lo[{axis}] = {dom['lo'][axis]:g} to domain.hi[{axis}] = {dom['hi'][axis]:g} m; "
                                 "move the region into the domain or enlarge it")
    if scene["output"]["every"] is None:
        scene["output"]["every"] = scene["run"]["end_time"] / 20.0
    templates.check(scene)
    return scene


# Keys that one choice makes of no effect: (key path, whether the resolved scene leaves it unused, why). Each is
# read only by the code the condition switches off (solver.effects.viscosity, solver.core.rheology, solver.step.projection,
# solver.scene.templates.abrams); unused_keys reports a key here or in an undeclared effect's table when it is set off its default.
_NEWTONIAN = 'viscosity.model = "newtonian" (mu = eta) has no yield stress; set viscosity.model = "bingham" or "herschel-bulkley"'
_EXPLICIT = 'viscosity.solver = "explicit" solves nothing; it acts with viscosity.solver = "implicit"'
_UNUSED_WHEN = (
    *((f"material.{name}", lambda sc: "viscosity" not in sc["effects"],
       'the scene declares no "viscosity" effect, so the material has no viscosity; add "viscosity" to effects')
      for name in ("plastic_viscosity", "yield_stress", "papanastasiou_m", "flow_index")),
    *((f"material.{name}", lambda sc: "viscosity" in sc["effects"] and sc["viscosity"]["model"] == "newtonian", _NEWTONIAN)
      for name in ("yield_stress", "papanastasiou_m", "flow_index")),
    ("material.flow_index", lambda sc: "viscosity" in sc["effects"] and sc["viscosity"]["model"] == "bingham",
     'viscosity.model = "bingham" has no power law; set viscosity.model = "herschel-bulkley"'),
    *((f"viscosity.{name}", lambda sc: sc["viscosity"]["solver"] == "explicit", _EXPLICIT)
      for name in ("preconditioner", "tolerance", "max_iterations", "nonlinear", "nonlinear_tolerance",
                   "nonlinear_max_iterations", "nonlinear_damping", "nonlinear_start", "nonlinear_norm",
                   "nonlinear_velocity_floor", "nonlinear_history", "nonlinear_forcing")),
    *((f"viscosity.{name}", lambda sc: sc["viscosity"]["solver"] == "implicit" and sc["viscosity"]["nonlinear"] == "lagged",
       'viscosity.nonlinear = "lagged" makes one solve a step, no Picard iteration')
      for name in ("nonlinear_tolerance", "nonlinear_max_iterations", "nonlinear_damping", "nonlinear_start",
                   "nonlinear_norm", "nonlinear_velocity_floor", "nonlinear_history", "nonlinear_forcing")),
    ("projection.relaxation_time", lambda sc: sc["projection"]["density_relaxation"] == 0,
     "projection.density_relaxation = 0 relaxes nothing"),
    ("run.until_stopped", lambda sc: not any(r.detects_stop for r in templates.recorders(sc)),
     "the scene's template records no stop of the flow (none without a template); a template whose recorder detects "
     'it does (template = "slump")'),
    *((f"run.{name}", lambda sc: not any(r.name == "handover" for r in templates.recorders(sc)),
       "the run hands nothing over: a slump scene (template = \"slump\") does where it declares run.handover_time or run.handover_depth")
      for name in ("handover_time", "handover_depth", "handover_cell", "handover_sample_every")),
)


def unused_keys(scene):
    """What in the resolved ``scene`` is set off its default and yet has no effect on the run, one line each naming
    the key, its value and why: a key of an effect the scene does not declare, a material constant of a viscosity
    model or solver not chosen (``_UNUSED_WHEN``), a wall's friction coefficient on a wall without the friction
    condition; and a fluid region that reaches outside the domain along a direction that is not periodic (its part
    outside is not filled). The run prints them before it starts and records them in summary.json."""
    keys = {k.path: k for k in all_keys()}
    registry = effects.registry()
    found = []
    owner = {k.section: name for name, cls in registry.items() for k in cls.keys}

    def off_default(path):
        section, name = path.split(".", 1)
        key = keys.get(path)
        return key is not None and key.default is not REQUIRED and scene.get(section, {}).get(name) != key.default

    def shown(path):
        section, name = path.split(".", 1)
        return f"{path} = {show(scene[section][name])}"

    said = set()
    for path, key in keys.items():
        effect = owner.get(key.section)
        if effect is not None and effect not in scene["effects"] and off_default(path):
            found.append(f'{shown(path)} has no effect: the scene does not declare the "{effect}" effect '
                         f'(effects = [{", ".join(chr(34) + e + chr(34) for e in scene["effects"])}])')
            said.add(path)
    for path, unused, why in _UNUSED_WHEN:
        if path not in said and off_default(path) and unused(scene):
            found.append(f"{shown(path)} has no effect: {why}")
            said.add(path)
    dom = scene["domain"]
    for i, f in enumerate(scene["fluid"]):
        lo, hi = region_box(f)
        # along a periodic direction a region larger than the domain is the way to fill it: the lattice is the domain's
        for axis, name in enumerate("xyz"):
            if not dom["periodic"][axis] and (lo[axis] < dom["lo"][axis] - 1e-12 or hi[axis] > dom["hi"][axis] + 1e-12):
                found.append(f"fluid[{i}] reaches outside the domain along {name} ({lo[axis]:g} to {hi[axis]:g} m, the domain "
                             f"{dom['lo'][axis]:g} to {dom['hi'][axis]:g} m): only its part inside is filled")
                break
    for i, w in enumerate(scene["wall"]):
        if w["condition"] != "friction" and w["friction_coefficient"] != 0.0:
            found.append(f"wall[{i}].friction_coefficient = {show(w['friction_coefficient'])} has no effect: "
                         f"wall[{i}].condition = {show(w['condition'])}; it acts with condition = \"friction\"")
    return found


def in_force(scene):
    """The keys of the resolved ``scene`` set off their defaults (and required ones), as ``path = value`` lines:
    what the run is told, besides the defaults (``scc-sph keys`` lists those)."""
    lines = []
    for k in all_keys():
        table = scene if not k.section else scene.get(k.section, {})
        if k.name in table and (k.default is REQUIRED or table[k.name] != k.default):
            lines.append(f"{k.path} = {show(table[k.name])}")
    return lines


def _set(raw, assignment):
    """Apply one ``section.key=value`` (or ``wall.1.condition=...``) override."""
    if "=" not in assignment:
        raise SceneError(f"--set {assignment!r}: expected section.key=value")
    path, text_value = assignment.split("=", 1)
    try:
        value = tomllib.loads(f"v = {text_value}")["v"]
    except tomllib.TOMLDecodeError:
        value = text_value  # a bare word is a string: --set walls.base=no-slip
    parts = path.strip().split(".")
    node = raw
    for i, part in enumerate(parts[:-1]):
        if isinstance(node, list):
            if not part.isdigit() or int(part) >= len(node):
                raise SceneError(f"--set {path}: index {part} is not one of 0..{len(node) - 1}")
            node = node[int(part)]
        else:
            node = node.setdefault(part, [] if part in ("fluid", "wall") else {})
        if not isinstance(node, (dict, list)):
            raise SceneError(f"--set {path}: {'.'.join(parts[:i + 1])} = {show(node)} is a value, not a table")
    if isinstance(node, list):
        raise SceneError(f"--set {path}: name a key inside the table, e.g. {path}.0.<key>")
    node[parts[-1]] = value


def load(path, overrides=()):
    """Read, override and check a scene file; returns the resolved scene dict."""
    try:
        with open(path, "rb") as fh:
            raw = tomllib.load(fh)
    except FileNotFoundError:
        raise SceneError(f"scene file {str(path)!r} does not exist") from None
    except IsADirectoryError:
        raise SceneError(f"scene file {str(path)!r} is a folder: name a .toml file") from None
    except OSError as err:
        raise SceneError(f"scene file {str(path)!r} cannot be read: {err.strerror or err}") from None
    except UnicodeDecodeError as err:
        raise SceneError(f"scene file {str(path)!r} is not UTF-8 text (byte {err.start}: {err.object[err.start:err.start + 1]!r}): "
                         "a TOML file must be UTF-8") from None
    except tomllib.TOMLDecodeError as err:
        raise SceneError(f"scene file {str(path)!r} is not valid TOML: {err}") from None
    for assignment in overrides:
        _set(raw, assignment)
        _one_resolution_key(raw, assignment)
    return resolve(raw)


def _one_resolution_key(raw, assignment):
    """After ``--set resolution.particles=N`` drop the file's resolution.spacing, and the other way round: the
    scene gives one of them and the command line's choice replaces the file's."""
    path = assignment.split("=", 1)[0].strip()
    other = {"resolution.particles": "spacing", "resolution.spacing": "particles"}.get(path)
    if other and isinstance(raw.get("resolution"), dict):
        raw["resolution"].pop(other, None)


def keys_markdown():
    """The reference table of every scene key, generated from the declarations."""
    lines = [
        "# Scene keys",
        "",
        "Generated by `scc-sph keys` from the declarations in `solver/` (do not edit by hand).",
        "SI units throughout. *required* keys have no default.",
        "",
        "| key | unit | default | allowed | meaning |",
        "|---|---|---|---|---|",
    ]

    def row(path, kind, default, unit, doc):
        shown = "*required*" if default is REQUIRED else ("—" if default is None else f"`{show(default)}`")
        lines.append(f"| `{path}` | {unit} | {shown} | {kind.allowed()} | {doc.replace('|', chr(92) + '|')} |")

    for k in all_keys():
        row(k.path, k.kind, k.default, k.unit, k.doc)
    lines += ["", "## Regions: `[[fluid]]` and `[[wall]]` tables", "", "| key | unit | allowed | meaning |", "|---|---|---|---|"]
    kinds = {"shape": OneOf(*SHAPE_KEYS)}
    for shape_keys in SHAPE_KEYS.values():
        kinds.update(shape_keys)
    for name, (unit, doc) in SHAPE_DOCS.items():
        lines.append(f"| `{name}` | {unit} | {kinds[name].allowed()} | {doc} |")
    lines += ["", "`[[fluid]]` and `[[wall]]` tables take these keys as well:", "", "| key | unit | default | allowed | meaning |", "|---|---|---|---|---|"]
    for k in (*FLUID_KEYS, *WALL_KEYS):
        row(k.path, k.kind, k.default, k.unit, k.doc)
    lines.append("")
    lines.append("Effects: " + ", ".join(f"`{n}`" for n in effects.registry()) + ".")
    return "\n".join(lines) + "\n"
