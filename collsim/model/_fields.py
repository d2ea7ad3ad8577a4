"""Field declarations and checks shared by the frozen model dataclasses.

A field carries its unit and its rule as dataclass metadata; ``check(obj)`` (called from each
``__post_init__``) enforces type, finiteness and rule and raises :class:`ScenarioError` naming the
key path.  The key path of an object is its ``key`` attribute (e.g. ``"striking.bow"``), set by
the loader and excluded from equality and hashing.
"""
from __future__ import annotations

import dataclasses
import math
import operator
from typing import Any, Callable

from ..errors import ScenarioError

MODEL = dataclasses.dataclass(frozen=True, slots=True, kw_only=True)


class Rule:
    """A predicate with a human description used in error messages."""

    def __init__(self, pred: Callable[[Any], bool], text: str):
        self.pred, self.text = pred, text
        #: the condition alone ("> 0", "in [0, 1]", "one of 'a', 'b'"), for the "allowed" part
        self.cond = text.removeprefix("must be ").removeprefix("must ")

    def __call__(self, v) -> bool:
        return self.pred(v)


def positive() -> Rule:
    return Rule(lambda v: v > 0, "must be > 0")


def nonneg() -> Rule:
    return Rule(lambda v: v >= 0, "must be >= 0")


def closed(lo: float, hi: float) -> Rule:
    return Rule(lambda v: lo <= v <= hi, f"must be in [{lo:g}, {hi:g}]")


def open_(lo: float, hi: float) -> Rule:
    return Rule(lambda v: lo < v < hi, f"must be in ({lo:g}, {hi:g})")


def one_of(*choices) -> Rule:
    return Rule(lambda v: v in choices, "must be one of " + ", ".join(repr(c) for c in choices))


def fld(default=dataclasses.MISSING, *, kind: type | tuple = float, unit: str = "", rule: Rule | None = None,
        length: int | None = None, doc: str = "", optional: bool = False, omit_default: bool = False):
    """Declare a model field.  ``kind`` is float, int, bool, str, tuple (of floats, ``length``) or
    "table" (rows of ``length`` floats, checked for type here and for meaning by the owner).
    ``omit_default``: left out of the canonical form (hashes, provenance) while at its default, so
    that adding the key leaves the hashes of existing scenarios unchanged."""
    md = dict(kind=kind, unit=unit, rule=rule, length=length, doc=doc, optional=optional, omit_default=omit_default)
    if isinstance(default, (list, tuple)):
        return dataclasses.field(default=tuple(tuple(r) if isinstance(r, (list, tuple)) else r for r in default),
                                 metadata=md)
    return dataclasses.field(default=default, metadata=md)


def keyfield(name: str):
    return dataclasses.field(default=name, compare=False, repr=False, metadata=dict(kind="key"))


def cachefield():
    """A frozen object's memo of its derived values (a dict filled on first use): like the key path it
    is no key of the file (kind "key": outside the checks, the mapping, equality and hashing)."""
    return dataclasses.field(default_factory=dict, init=False, compare=False, repr=False, metadata=dict(kind="key"))


class IdentityMemo:
    """Values kept per tuple of objects and found again by identity: the frozen model objects that the
    cases of a sweep share give the same value every time.  The memo holds the objects (so that their
    ids cannot pass to other objects) and at most ``size`` of them; beyond that, values are computed
    each time.  A computation that raises stores nothing."""

    def __init__(self, size: int = 1024):
        self._values: dict[tuple, tuple] = {}
        self._size = size

    def get(self, objs: tuple, compute: Callable[[], Any]) -> Any:
        key = tuple(map(id, objs))
        hit = self._values.get(key)
        if hit is not None and all(map(operator.is_, objs, hit[0])):
            return hit[1]
        value = compute()
        if len(self._values) < self._size:
            self._values[key] = (objs, value)
        return value


def derived(fn):
    """A read-only property computed once per object and memoised in its ``derived_values`` field (a
    frozen, slotted model object has no ``__dict__`` for ``functools.cached_property``)."""
    name = fn.__name__

    def get(self):
        memo = self.derived_values
        if name not in memo:
            memo[name] = fn(self)
        return memo[name]
    get.__doc__ = fn.__doc__
    get.__name__ = name
    return property(get)


def _allowed(md) -> str:
    if md.get("kind") in ("nested", "key", None):
        return ""
    unit = f" [{md['unit']}]" if md["unit"] else ""
    r = md["rule"]
    if md["kind"] == "table":
        return f"a list of rows, each a list of {md['length']} finite numbers" + unit
    if md["kind"] is tuple:
        base = f"a list of {md['length']} finite numbers"
        return base + (f", each {r.cond}" if r else "") + unit
    if md["kind"] is float:
        return "a finite number" + (f" {r.cond}" if r else "") + unit
    if md["kind"] is int:
        return "an integer" + (f" {r.cond}" if r else "")
    if md["kind"] is bool:
        return "true or false"
    if md["kind"] is str:
        return r.cond if r else "a string"
    return ""


def join(key: str, name: str) -> str:
    """Dotted key path: join("striking", "bow") == "striking.bow"; join("", "format") == "format"."""
    return f"{key}.{name}" if key else name


_CHECKED: dict[type, tuple] = {}
_KEYED: dict[type, dict] = {}


def _checked_fields(cls) -> tuple:
    """The fields ``check`` checks, per class (``dataclasses.fields`` is not free, and a sweep checks
    every case)."""
    out = _CHECKED.get(cls)
    if out is None:
        out = _CHECKED[cls] = tuple(f for f in dataclasses.fields(cls)
                                    if f.metadata.get("kind") not in (None, "key", "nested"))
    return out


def _key_fields(cls) -> dict:
    """name -> field of the keys a table of ``cls`` may hold, per class."""
    out = _KEYED.get(cls)
    if out is None:
        out = _KEYED[cls] = {f.name: f for f in dataclasses.fields(cls) if f.metadata.get("kind") != "key"}
    return out


#: value types whose declared kind is the type itself (a float of kind float, …): checked fast
_SCALARS = frozenset((float, int, bool, str))


def check(obj) -> None:
    """Type-, finiteness- and rule-check every declared field of a model object."""
    for f in _checked_fields(type(obj)):
        md = f.metadata
        kind = md.get("kind")
        v = getattr(obj, f.name)
        t = type(v)
        if t is kind and t in _SCALARS and (t is not float or math.isfinite(v)):   # the common case, checked fast
            r = md.get("rule")
            if r is None or r(v):
                continue
        key = join(obj.key, f.name)
        if v is None and md.get("optional"):
            continue
        if kind is float:
            if isinstance(v, bool) or not isinstance(v, (int, float)):
                raise ScenarioError(key, "wrong type", v, _allowed(md))
            if not math.isfinite(v):
                raise ScenarioError(key, "must be finite", v, _allowed(md))
            object.__setattr__(obj, f.name, float(v))
        elif kind is int:
            if isinstance(v, bool) or not isinstance(v, int):
                raise ScenarioError(key, "wrong type", v, _allowed(md))
        elif kind is bool:
            if not isinstance(v, bool):
                raise ScenarioError(key, "wrong type", v, _allowed(md))
        elif kind is str:
            if not isinstance(v, str):
                raise ScenarioError(key, "wrong type", v, _allowed(md))
        elif kind is tuple:
            if not isinstance(v, (list, tuple)) or len(v) != md["length"]:
                raise ScenarioError(key, f"must be a list of {md['length']} numbers", v, _allowed(md))
            for x in v:
                if isinstance(x, bool) or not isinstance(x, (int, float)):
                    raise ScenarioError(key, "wrong type of element", v, _allowed(md))
                if not math.isfinite(x):
                    raise ScenarioError(key, "elements must be finite", v, _allowed(md))
            v = tuple(float(x) for x in v)
            object.__setattr__(obj, f.name, v)
        elif kind == "table":
            if not isinstance(v, (list, tuple)):
                raise ScenarioError(key, "must be a list of rows", v, _allowed(md))
            rows = []
            for i, row in enumerate(v):
                if not isinstance(row, (list, tuple)) or len(row) != md["length"]:
                    raise ScenarioError(f"{key}[{i}]", f"must be a row of {md['length']} numbers", row, _allowed(md))
                for x in row:
                    if isinstance(x, bool) or not isinstance(x, (int, float)) or not math.isfinite(x):
                        raise ScenarioError(f"{key}[{i}]", "elements must be finite numbers", row, _allowed(md))
                rows.append(tuple(float(x) for x in row))
            v = tuple(rows)
            object.__setattr__(obj, f.name, v)
            continue
        r = md.get("rule")
        if r is not None:
            vals = v if kind is tuple else (v,)
            for x in vals:
                if not r(x):
                    raise ScenarioError(key, r.text, v, _allowed(md))


def from_mapping(cls, data: Any, key: str, nested: dict[str, Callable] | None = None):
    """Build a model object from a TOML table: unknown keys and missing required keys are errors.

    ``nested`` maps a field name to a builder ``(value, key_path) -> object`` for sub-tables.
    """
    if not isinstance(data, dict):
        raise ScenarioError(key, "must be a table", data, f"a TOML table [{key}]")
    nested = nested or {}
    names = _key_fields(cls)
    if not names.keys() >= data.keys():
        unknown = sorted(set(data) - set(names))
        raise ScenarioError(join(key, unknown[0]), "unknown key", None,
                            "one of " + ", ".join(sorted(names)))
    kwargs = {}
    for name, f in names.items():
        if name in data:
            v = data[name]
            kwargs[name] = nested[name](v, join(key, name)) if name in nested else v
        elif f.default is dataclasses.MISSING and f.default_factory is dataclasses.MISSING:
            sub = join(key, name)
            if f.metadata.get("kind") == "nested":
                raise ScenarioError(sub, "missing required table", None, f"a [{sub}] table")
            raise ScenarioError(sub, "missing required key", None, _allowed(f.metadata) or "a table")
    return cls(key=key, **kwargs)


_FIELD_NAMES: dict[type, tuple[str, ...]] = {}


def _names(cls) -> tuple[str, ...]:
    names = _FIELD_NAMES.get(cls)
    if names is None:
        names = _FIELD_NAMES[cls] = tuple(_key_fields(cls))
    return names


def to_mapping(obj) -> Any:
    """Canonical plain-data form of a model object (used for hashing and provenance)."""
    cls = type(obj)
    if cls in _FIELD_NAMES or dataclasses.is_dataclass(obj):
        names = obj.mapping_fields() if hasattr(obj, "mapping_fields") else _names(cls)
        out = {}
        for name in names:
            v = getattr(obj, name)
            f = obj.__dataclass_fields__[name]
            if f.metadata.get("omit_default") and v == f.default:
                continue
            out[name] = to_mapping(v)
        return out
    if isinstance(obj, (list, tuple)):
        return [to_mapping(x) for x in obj]
    return obj
