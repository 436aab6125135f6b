"""Scene templates: a scene that names one (``template = "<name>"``) has it make its regions and effects.

A template is one module of this package that registers a :class:`Template`: its scene keys, the expansion of a
raw scene into [[fluid]] and [[wall]] tables, domain and effects, and what it measures during a run (the
recorders, solver.run.runner), and a check of what its keys ask beyond each key's range. :func:`registry` imports every module of the package, so adding a template is
adding its file; the scene code (solver.scene.schema) never names one.

Layer: templates import solver.core, solver.measure and solver.sheet (what their recorders measure), nothing above.
"""
from dataclasses import dataclass
from typing import Callable

from solver.core.plugins import import_modules

REGISTRY = {}


@dataclass(frozen=True)
class Template:
    name: str  # the value of the scene's top-level ``template`` key
    keys: tuple  # its scene keys (solver.core.keys.Key)
    expand: Callable  # raw scene -> raw scene with the regions, the domain and the effects it implies
    recorders: Callable = lambda scene: []  # resolved scene -> new solver.measure.recorder.Recorder objects for a run
    check: Callable = lambda scene: None  # resolved scene -> None, or SceneError where its keys ask what cannot be made


def register(template):
    """Make ``template`` available to scenes under its name; returns it."""
    REGISTRY[template.name] = template
    return template


def registry():
    """Name -> :class:`Template` of every template of this package, by name."""
    import_modules(__path__, __name__)
    return dict(sorted(REGISTRY.items()))


def check(scene):
    """Raise SceneError where the resolved ``scene`` asks its template for what it cannot make (a scene without a
    template: nothing to check)."""
    if scene["template"]:
        registry()[scene["template"]].check(scene)


def recorders(scene):
    """New recorders (solver.measure.recorder.Recorder) for a run of the resolved ``scene``: those its template
    declares, none without a template."""
    return list(registry()[scene["template"]].recorders(scene)) if scene["template"] else []
