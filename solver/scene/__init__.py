"""The scene layer: a TOML scene file read, checked and completed with every default.

``schema`` holds the core keys (domain, resolution, material, time step, projection, run, output), the shapes of
[[fluid]] and [[wall]] regions, loading with ``--set`` overrides, and the key reference (docs/scene-keys.md);
``templates`` the registry of scene templates (the slump-flow test) and what a run of each records (``recorders``). The key vocabulary itself is
solver.core.keys, and each effect declares its own keys (solver.effects). The names below are the layer's
public interface: ``from solver import scene; scene.load(path)``.

Layer: imports solver.core, solver.measure and solver.effects (for their keys), never the step or the run.
"""
from solver.core.errors import SceneError
from solver.core.keys import Key, text
from solver.scene.schema import CORE_KEYS, all_keys, in_force, keys_markdown, load, resolve, unused_keys
from solver.scene.templates import recorders

__all__ = ["CORE_KEYS", "Key", "SceneError", "all_keys", "in_force", "keys_markdown", "load", "recorders", "resolve",
           "text", "unused_keys"]
