"""The vocabulary of scene keys: a key's type, default, unit and meaning, and the value types that parse and check it.

Every key of a scene, the core's, a template's or an effect's, is one :class:`Key` declared next to the code that
reads it; the scene layer (solver.scene) collects them, and ``scc-sph keys`` prints the table. A value type's
``parse(key, value)`` returns the checked value or raises :class:`solver.core.errors.SceneError` with one line
naming the key, the value and what is allowed.
"""
import math
from dataclasses import dataclass

from solver.core.errors import SceneError

REQUIRED = object()


def show(value):
    """A value as the scene file writes it (TOML's true and false, strings quoted)."""
    return repr(value) if isinstance(value, str) else str(value).replace("True", "true").replace("False", "false")


class Number:
    def __init__(self, lo=None, hi=None, lo_open=False, integer=False):
        self.lo, self.hi, self.lo_open, self.integer = lo, hi, lo_open, integer

    def allowed(self):
        what = "an integer" if self.integer else "a number"
        if self.lo is not None:
            what += f" {'>' if self.lo_open else '>='} {self.lo:g}"
        if self.hi is not None:
            what += f"{',' if self.lo is not None else ''} <= {self.hi:g}"
        return what

    def parse(self, key, value):
        # an integer may be written as a float of integer value: --set resolution.particles=1e6
        whole = isinstance(value, float) and math.isfinite(value) and value.is_integer()
        ok_type = (isinstance(value, int) or whole) if self.integer else isinstance(value, (int, float))
        if isinstance(value, bool) or not ok_type or not math.isfinite(value):
            raise SceneError(f"{key} = {show(value)}: expected {self.allowed()}")
        low_bad = self.lo is not None and (value <= self.lo if self.lo_open else value < self.lo)
        if low_bad or (self.hi is not None and value > self.hi):
            raise SceneError(f"{key} = {show(value)}: must be {self.allowed()}")
        return int(value) if self.integer else float(value)


class Vector:
    def __init__(self, item, size=3, name="3 numbers"):
        self.item, self.size, self.name = item, size, name

    def allowed(self):
        return f"a list of {self.name}"

    def parse(self, key, value):
        if not isinstance(value, list) or len(value) != self.size:
            raise SceneError(f"{key} = {show(value)}: expected {self.allowed()}")
        return [self.item.parse(f"{key}[{i}]", v) for i, v in enumerate(value)]


class Boolean:
    def allowed(self):
        return "true or false"

    def parse(self, key, value):
        if not isinstance(value, bool):
            raise SceneError(f"{key} = {show(value)}: expected {self.allowed()}")
        return value


class OneOf:
    def __init__(self, *choices):
        self.choices = choices

    def allowed(self):
        return "one of " + ", ".join(f'"{c}"' for c in self.choices)

    def parse(self, key, value):
        if value not in self.choices:
            raise SceneError(f"{key} = {show(value)}: must be {self.allowed()}")
        return value


class ListOf:
    def __init__(self, item):
        self.item = item

    def allowed(self):
        return f"a list, each {self.item.allowed()}"

    def parse(self, key, value):
        if not isinstance(value, list):
            raise SceneError(f"{key} = {show(value)}: expected {self.allowed()}")
        return [self.item.parse(f"{key}[{i}]", v) for i, v in enumerate(value)]


class Text:
    def allowed(self):
        return "a string"

    def parse(self, key, value):
        if not isinstance(value, str):
            raise SceneError(f"{key} = {show(value)}: expected {self.allowed()}")
        return value


positive = Number(0.0, lo_open=True)
nonnegative = Number(0.0)
number = Number()
vec3 = Vector(number)
bool3 = Vector(Boolean(), name="3 booleans")
text = Text()


def one_of(*choices):
    return OneOf(*choices)


@dataclass(frozen=True)
class Key:
    section: str  # table name, or "" for a top-level key
    name: str
    kind: object  # a type above: parses and checks a value
    default: object  # REQUIRED, None (optional, meaning in the text) or a value
    unit: str
    doc: str

    @property
    def path(self):
        return f"{self.section}.{self.name}" if self.section else self.name
