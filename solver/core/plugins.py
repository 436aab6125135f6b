"""Packages whose modules register themselves: the effects (solver.effects) and the scene templates
(solver.scene.templates). Adding one is adding its file; the registry imports every module of the package."""
import importlib
import pkgutil


def import_modules(path, package):
    """Import every module of ``package`` (its dotted name) found on ``path`` (its ``__path__``), but those whose name
    starts with an underscore, so that each registers what it defines."""
    for info in pkgutil.iter_modules(path):
        if not info.name.startswith("_"):
            importlib.import_module(f"{package}.{info.name}")
