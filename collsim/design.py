"""Sweep designs: a base scenario plus parameters → a validated table of cases (docs/formats.md).

Methods
-------
- ``grid``: cartesian product of axes (``values = [...]`` or ``start``/``stop``/``num``), the first
  parameter varying slowest (row-major, as ``itertools.product``);
- ``monte_carlo``: ``samples`` independent draws, ``numpy.random.default_rng(seed)``;
- ``lhs``: a Latin hypercube of ``samples`` points, ``scipy.stats.qmc.LatinHypercube(seed=seed)``.

Random designs draw one uniform number per parameter and case (columns in the order the parameters
are written) and map it through the distribution's inverse CDF, so the same seed gives the same
cases whatever the chunking, executor or thread count.

Distributions (all via the inverse CDF)::

    uniform    low, high
    normal     mean, std [, low, high]    (truncated to [low, high] when given)
    lognormal  mu, sigma [, low, high]    (ln X ~ N(mu, sigma²))
    beta       a, b, low, high            (scaled to [low, high])
    trapezoid  low, high, flat_fraction   (flat from low to low + f·(high − low), then linear to 0)
    discrete   values [, weights]
"""
from __future__ import annotations

import dataclasses
import difflib
import hashlib
import json
import math
import re
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
from scipy import stats
from scipy.stats import qmc

from .checks import check_scenario
from .errors import ScenarioError, grouped_failures
from .expressions import Expression, ExpressionError, evaluation_order, parse
from .model import Scenario, scenario_from_dict
from .model.scenario import FORMAT_VERSION, Scenario as _Scenario, apply_overrides, read_toml, scenario_builder
from .model.ship import Ship, Tank

METHODS = ("grid", "monte_carlo", "lhs")
#: a { start, stop, num } axis longer than this is not expanded: its values are computed per chunk
LAZY_AXIS = 100_000
#: the most cases one sweep folder holds (chunk ids, manifest and checks stay tractable); beyond: split it
MAX_CASES = 1_000_000_000
#: a Latin hypercube is drawn whole (its strata couple all samples): at most this many
MAX_LHS = 10_000_000
#: the prefix of a sweep variable: a swept or derived value that only derived keys read
VARIABLE = "var."
DISTRIBUTIONS = {
    "uniform": ({"low", "high"}, set()),
    "normal": ({"mean", "std"}, {"low", "high"}),
    "lognormal": ({"mu", "sigma"}, {"low", "high"}),
    "beta": ({"a", "b", "low", "high"}, set()),
    "trapezoid": ({"low", "high", "flat_fraction"}, set()),
    "discrete": ({"values"}, {"weights"}),
}


def _num(key, v, what="a finite number"):
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
        raise ScenarioError(key, "wrong type or not finite", v, what)
    return float(v)


@dataclasses.dataclass(frozen=True)
class Parameter:
    """One swept scenario key: a grid axis (``values``) or a distribution."""

    key: str                       # dotted scenario key
    kind: str                      # "axis" or a distribution name
    spec: dict
    values: tuple = ()             # grid axis values
    unit: str = ""
    integer: bool = False          # an integer scenario key (values are rounded)

    @property
    def n_values(self) -> int:
        """Points of a grid axis."""
        return len(self.values) if self.values or "num" not in self.spec else int(self.spec["num"])

    def axis_values(self, ix: np.ndarray) -> np.ndarray:
        """The axis at indices ``ix`` — as ``numpy.linspace`` computes it for { start, stop, num }."""
        if self.values:
            return np.asarray(self.values, dtype=float)[ix]
        s = self.spec
        start, stop, num = float(s["start"]), float(s["stop"]), int(s["num"])
        v = start + ix * ((stop - start) / (num - 1))
        return np.where(ix == num - 1, stop, v)

    def ppf(self, u: np.ndarray) -> np.ndarray:
        """Inverse CDF of the distribution at uniform numbers u ∈ (0, 1)."""
        s = self.spec
        k = self.kind
        if k == "uniform":
            return s["low"] + u * (s["high"] - s["low"])
        if k in ("normal", "lognormal"):
            loc, scale = (s["mean"], s["std"]) if k == "normal" else (s["mu"], s["sigma"])
            lo = s.get("low", -math.inf)
            hi = s.get("high", math.inf)
            if k == "lognormal":
                lo = math.log(lo) if lo > 0 else -math.inf
                hi = math.log(hi) if hi < math.inf else math.inf
            a, b = (lo - loc) / scale, (hi - loc) / scale
            x = stats.truncnorm.ppf(u, a, b, loc=loc, scale=scale)
            return np.exp(x) if k == "lognormal" else x
        if k == "beta":
            return s["low"] + stats.beta.ppf(u, s["a"], s["b"]) * (s["high"] - s["low"])
        if k == "trapezoid":
            return trapezoid_ppf(u, s["low"], s["high"], s["flat_fraction"])
        if k == "discrete":
            vals = np.asarray(s["values"], dtype=float)
            w = np.asarray(s.get("weights", [1.0] * len(vals)), dtype=float)
            cdf = np.cumsum(w) / w.sum()
            idx = np.minimum(np.searchsorted(cdf, u, side="right"), len(vals) - 1)
            return vals[idx]
        raise AssertionError(k)


def trapezoid_ppf(u, low, high, f):
    """Inverse CDF of the trapezoidal striking-speed model (Lützen 2001), scipy's trapezoid distribution:
    density flat from low to m = low + f·(high − low), then linear to 0 at high."""
    from scipy import stats

    return stats.trapezoid(0.0, f, loc=low, scale=high - low).ppf(np.asarray(u, dtype=float))


def _parse_parameter(key: str, spec: Any, method: str, base: dict) -> Parameter:
    path = f"sweep.parameters.{key}"
    if not isinstance(spec, dict):
        raise ScenarioError(path, "must be a table", spec, "{ values = [...] }, { start, stop, num } or "
                            "{ distribution = ..., ... }")
    unit, integer = check_swept_key(key, base, path)
    if "distribution" in spec:
        if method == "grid":
            raise ScenarioError(path, "a grid sweep takes axes, not distributions", spec,
                                "{ values = [...] } or { start, stop, num }; or method = 'monte_carlo' / 'lhs'")
        dist = spec["distribution"]
        if dist not in DISTRIBUTIONS:
            raise ScenarioError(f"{path}.distribution", "unknown distribution", dist,
                                "one of " + ", ".join(DISTRIBUTIONS))
        required, optional = DISTRIBUTIONS[dist]
        given = set(spec) - {"distribution"}
        if unknown := sorted(given - required - optional):
            raise ScenarioError(f"{path}.{unknown[0]}", f"unknown parameter of the {dist} distribution", None,
                                "one of " + ", ".join(sorted(required | optional)))
        if missing := sorted(required - given):
            raise ScenarioError(f"{path}.{missing[0]}", f"missing parameter of the {dist} distribution", None,
                                "required: " + ", ".join(sorted(required)))
        s = {}
        for name, v in spec.items():
            if name == "distribution":
                continue
            if name in ("values", "weights"):
                if not isinstance(v, list) or not v:
                    raise ScenarioError(f"{path}.{name}", "must be a non-empty list of numbers", v)
                s[name] = [_num(f"{path}.{name}", x) for x in v]
            else:
                s[name] = _num(f"{path}.{name}", v)
        _check_distribution(path, dist, s)
        return Parameter(key=key, kind=dist, spec=s, unit=unit, integer=integer)
    if method != "grid":
        raise ScenarioError(path, f"a {method} sweep takes distributions", spec,
                            "{ distribution = 'uniform', low = ..., high = ... } etc.; or method = 'grid'")
    if "values" in spec:
        if set(spec) != {"values"}:
            raise ScenarioError(path, "an axis is either { values } or { start, stop, num }", spec)
        vals = spec["values"]
        if not isinstance(vals, list) or not vals:
            raise ScenarioError(f"{path}.values", "must be a non-empty list of numbers", vals)
        return Parameter(key=key, kind="axis", spec={"values": vals}, unit=unit, integer=integer,
                         values=tuple(_num(f"{path}.values", x) for x in vals))
    if set(spec) == {"start", "stop", "num"}:
        start, stop = _num(f"{path}.start", spec["start"]), _num(f"{path}.stop", spec["stop"])
        num = spec["num"]
        if isinstance(num, bool) or not isinstance(num, int) or num < 1:
            raise ScenarioError(f"{path}.num", "must be an integer >= 1", num)
        return Parameter(key=key, kind="axis", spec=dict(spec), unit=unit, integer=integer,
                         values=tuple(np.linspace(start, stop, num).tolist()) if num <= LAZY_AXIS else ())
    raise ScenarioError(path, "not an axis or a distribution", spec,
                        "{ values = [...] }, { start, stop, num } or { distribution = ..., ... }")


def _check_distribution(path, dist, s):
    def need(cond, name, rule):
        if not cond:
            raise ScenarioError(f"{path}.{name}", rule, s.get(name))

    if dist in ("uniform", "beta", "trapezoid"):
        need(s["high"] > s["low"], "high", "must be > low")
    if dist == "normal":
        need(s["std"] > 0, "std", "must be > 0")
    if dist == "lognormal":
        need(s["sigma"] > 0, "sigma", "must be > 0")
    if dist in ("normal", "lognormal") and "low" in s and "high" in s:
        need(s["high"] > s["low"], "high", "must be > low")
    if dist == "beta":
        need(s["a"] > 0, "a", "must be > 0")
        need(s["b"] > 0, "b", "must be > 0")
    if dist == "trapezoid":
        need(0.0 <= s["flat_fraction"] <= 1.0, "flat_fraction", "must be in [0, 1]")
    if dist == "discrete" and "weights" in s:
        need(len(s["weights"]) == len(s["values"]), "weights", "must have as many entries as values")
        need(all(w >= 0 for w in s["weights"]) and sum(s["weights"]) > 0, "weights",
             "must be >= 0 with a positive sum")


def check_swept_key(dotted: str, base: dict, path: str) -> tuple[str, bool]:
    """A swept key must name a numeric field of the scenario model (tanks by index in the base), or be
    a sweep variable ``var.NAME`` (drawn or derived, recorded, read by derived keys, not a scenario
    key); returns the field's unit and whether it is an integer field."""
    if dotted.startswith(VARIABLE):
        if not re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*", dotted[len(VARIABLE):]):
            raise ScenarioError(path, "a sweep variable is var. and a name of letters, digits and _", dotted,
                                "e.g. var.speed_fraction")
        return "", False
    parts = dotted.split(".")
    cls: Any = _Scenario
    node: Any = base
    i = 0
    while i < len(parts):
        part = parts[i]
        fields = {f.name: f for f in dataclasses.fields(cls) if f.metadata.get("kind") != "key"}
        if part not in fields:
            raise ScenarioError(path, "no such scenario key", dotted,
                                "a dotted path to a numeric key, e.g. collision.angle, struck.side.springback")
        f = fields[part]
        node = node.get(part) if isinstance(node, dict) else None
        kind = f.metadata.get("kind")
        if kind == "nested":
            if part in ("tanks", "waterlines", "layers"):
                what = {"tanks": "tank", "waterlines": "waterline", "layers": "layer"}[part]
                if i + 1 >= len(parts) or not parts[i + 1].isdigit():
                    raise ScenarioError(path, f"{part} are swept by index", dotted,
                                        "e.g. striking.tanks.0.filling, striking.bow.waterlines.0.z or "
                                        "struck.side.layers.0.pressure")
                idx = int(parts[i + 1])
                if not isinstance(node, list) or idx >= len(node):
                    raise ScenarioError(path, f"the base scenario has no {what} {idx} there", dotted)
                node = node[idx]
                cls = {"tanks": Tank, "waterlines": _sub("Waterline"), "layers": _sub("Layer")}[part]
                i += 2
                continue
            cls = {"environment": _sub("Environment"), "striking": Ship, "struck": Ship,
                   "collision": _sub("Collision"), "solver": _sub("Solver"), "bow": _sub("Bow"),
                   "side": _sub("Side"), "hull_girder": _sub("HullGirder")}[part]
            i += 1
            continue
        if kind is tuple and i == len(parts) - 2 and parts[-1].isdigit():   # one element of a fixed list
            n, idx = f.metadata.get("length"), int(parts[-1])
            if n is not None and idx >= n:
                raise ScenarioError(path, f"{part} has {n} elements (0 … {n - 1})", dotted)
            if not isinstance(node, list) or idx >= len(node):
                raise ScenarioError(path, f"the base scenario has no {part} to take element {idx} of", dotted,
                                    f"give {part} in the base scenario")
            return f.metadata.get("unit", ""), False
        if i != len(parts) - 1 or kind not in (float, int):
            raise ScenarioError(path, "only numeric scenario keys can be swept", dotted,
                                "a number, or one element of a fixed list such as striking.gyradius.2")
        return f.metadata.get("unit", ""), kind is int
    raise ScenarioError(path, "names a table, not a numeric key", dotted)


def _sub(name):
    from . import model

    return getattr(model, name)


@dataclasses.dataclass(frozen=True)
class Derived:
    """A derived key: a scenario key computed per case from other keys (``[sweep.derived]``)."""

    key: str
    expression: Expression
    unit: str = ""
    integer: bool = False


@dataclasses.dataclass(frozen=True)
class Sweep:
    """A validated sweep file."""

    path: Path | None
    base_path: Path | None
    base: dict                       # the base scenario as parsed from TOML
    method: str
    samples: int | None
    seed: int
    chunk_size: int
    parameters: tuple[Parameter, ...]
    source: dict                     # the sweep file as parsed
    derived: tuple[Derived, ...] = ()   # in evaluation order

    @property
    def columns(self) -> dict[str, tuple[str, bool]]:
        """Every key a case sets — swept, then derived in the file's order — with (unit, integer)."""
        out = {p.key: (p.unit, p.integer) for p in self.parameters}
        for d in sorted(self.derived, key=lambda d: self.derived_order.index(d.key)):
            out[d.key] = (d.unit, d.integer)
        return out

    @property
    def derived_order(self) -> list[str]:
        """The derived keys as the sweep file writes them."""
        return list(self.source["sweep"].get("derived", {}))

    @property
    def hash(self) -> str:
        """sha256 of the canonical sweep definition and base scenario (16 hex digits)."""
        blob = json.dumps({"sweep": self.source, "base": self.base}, sort_keys=True, default=str)
        return hashlib.sha256(blob.encode()).hexdigest()[:16]

    @property
    def base_scenario(self) -> Scenario:
        return scenario_from_dict(self.base)

    @property
    def n_cases(self) -> int:
        """How many cases the sweep has (a grid: the product of its axes)."""
        if self.method == "grid":
            return math.prod(p.n_values for p in self.parameters)
        return int(self.samples)

    def design(self, start: int = 0, stop: int | None = None) -> pd.DataFrame:
        """The swept values of cases start … stop − 1, one row per case (columns: the dotted keys),
        before validation — the same rows whatever range they are asked for in: a grid row is its index
        unravelled over the axes (the first varying slowest), a Monte Carlo row the generator's draws
        start·d … (the generator advanced to them), a Latin hypercube drawn whole and sliced."""
        n = self.n_cases
        stop = n if stop is None else min(stop, n)
        keys = [p.key for p in self.parameters]
        if self.method == "grid":
            if not self.parameters:
                return self._derive(pd.DataFrame([()] * max(stop - start, 0), columns=keys, dtype=float))
            ix = np.unravel_index(np.arange(start, stop), tuple(p.n_values for p in self.parameters))
            return self._derive(pd.DataFrame({p.key: p.axis_values(i) for p, i in zip(self.parameters, ix)},
                                             columns=keys, dtype=float))
        d = len(self.parameters)
        if self.method == "monte_carlo":
            gen = np.random.default_rng(self.seed)
            gen.bit_generator.advance(start * d)          # one 64-bit draw per double
            u = gen.random((stop - start, d))
        else:
            u = qmc.LatinHypercube(d=d, seed=np.random.default_rng(self.seed)).random(self.samples)[start:stop]
        u = np.clip(u, 1e-12, 1 - 1e-12)
        return self._derive(pd.DataFrame({p.key: p.ppf(u[:, j]) for j, p in enumerate(self.parameters)},
                                         columns=keys))

    def _derive(self, df: pd.DataFrame) -> pd.DataFrame:
        """Round the integer keys (the table records what is simulated) and add the derived keys'
        columns, each from the swept, derived and base values it reads."""
        for p in self.parameters:
            if p.integer:
                df[p.key] = np.round(df[p.key].to_numpy(dtype=float))
        if not self.derived:
            return df
        values = {k: df[k].to_numpy(dtype=float) for k in df.columns}
        for d in self.derived:
            for name in d.expression.names - values.keys():
                values[name] = base_value(self.base, name)
            v = np.broadcast_to(d.expression.evaluate(values), (len(df),)).astype(float)
            values[d.key] = np.round(v) if d.integer else v
        for key in self.derived_order:
            df[key] = values[key]
        return df


def load_sweep(path: str | Path, chunk_size: int | None = None) -> Sweep:
    """Read and validate a sweep file; the base scenario path is relative to the sweep file."""
    path = Path(path)
    data = read_toml(path)
    return sweep_from_dict(data, path, chunk_size)


def sweep_from_dict(data: dict, path: Path | None = None, chunk_size: int | None = None) -> Sweep:
    allowed = {"format", "base", "sweep"}
    if unknown := sorted(set(data) - allowed):
        raise ScenarioError(unknown[0], "unknown key", None, "one of " + ", ".join(sorted(allowed)))
    if data.get("format") != FORMAT_VERSION:
        raise ScenarioError("format", "missing or unsupported", data.get("format"), f"format = {FORMAT_VERSION}")
    base = data.get("base")
    if isinstance(base, str):
        base_path = (path.parent if path else Path.cwd()) / base
        try:
            base_dict = read_toml(base_path)
        except Exception as exc:
            raise ScenarioError("base", f"cannot read the base scenario: {exc}", base) from None
    elif isinstance(base, dict):
        base_path, base_dict = None, base
    else:
        raise ScenarioError("base", "missing or wrong type", base, "a scenario file path relative to the sweep file")
    try:
        scenario_from_dict(base_dict)
    except ScenarioError as exc:
        raise ScenarioError(f"base: {exc.key}", exc.rule, exc.value, exc.allowed) from None
    sw = data.get("sweep")
    if not isinstance(sw, dict):
        raise ScenarioError("sweep", "missing table", None, "a [sweep] table")
    allowed = {"method", "samples", "seed", "chunk_size", "parameters", "derived"}
    if unknown := sorted(set(sw) - allowed):
        raise ScenarioError(f"sweep.{unknown[0]}", "unknown key", None, "one of " + ", ".join(sorted(allowed)))
    method = sw.get("method", "grid")
    if method not in METHODS:
        raise ScenarioError("sweep.method", "unknown method", method, "one of " + ", ".join(METHODS))

    def pos_int(name, v, default=None):
        if v is None:
            return default
        if isinstance(v, bool) or not isinstance(v, int) or v < 1:
            raise ScenarioError(f"sweep.{name}", "must be an integer >= 1", v)
        return v

    samples = pos_int("samples", sw.get("samples"))
    if method != "grid" and samples is None:
        raise ScenarioError("sweep.samples", f"required for method = '{method}'", None, "an integer >= 1")
    if method == "grid" and samples is not None:
        raise ScenarioError("sweep.samples", "a grid's size is the product of its axes", samples, "omit it")
    seed = sw.get("seed", 0)
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise ScenarioError("sweep.seed", "must be an integer >= 0", seed)
    cs = pos_int("chunk_size", chunk_size if chunk_size is not None else sw.get("chunk_size"), 1024)
    params = sw.get("parameters", {})
    if not isinstance(params, dict) or not params:
        raise ScenarioError("sweep.parameters", "missing or empty", params, "a [sweep.parameters] table")
    parsed = tuple(_parse_parameter(k, v, method, base_dict) for k, v in params.items())
    derived = _parse_derived(sw.get("derived", {}), parsed, base_dict)
    n = math.prod(p.n_values for p in parsed) if method == "grid" else samples
    if n > MAX_CASES:
        what = "sweep.samples" if method != "grid" else "sweep.parameters"
        raise ScenarioError(what, f"{n:.3g} cases, more than one sweep folder holds", n,
                            f"at most {MAX_CASES:.0e}: split it into several sweeps (other seeds, parts of the axes)")
    if method == "lhs" and n > MAX_LHS:
        raise ScenarioError("sweep.samples", "a Latin hypercube is drawn whole: too many samples for one", n,
                            f"at most {MAX_LHS:.0e} for lhs; method = 'monte_carlo' streams any number")
    source = {"format": data["format"], "base": base if isinstance(base, str) else "<inline>", "sweep": sw}
    return Sweep(path=path, base_path=base_path, base=base_dict, method=method, samples=samples, seed=seed,
                 chunk_size=cs, parameters=parsed, source=source, derived=derived)


def base_value(base: dict, dotted: str) -> float:
    """The number at a dotted key of a scenario mapping (list elements by index); KeyError if absent."""
    node: Any = base
    for part in dotted.split("."):
        if isinstance(node, list) and part.isdigit() and int(part) < len(node):
            node = node[int(part)]
        elif isinstance(node, dict) and part in node:
            node = node[part]
        else:
            raise KeyError(dotted)
    if isinstance(node, bool) or not isinstance(node, (int, float)):
        raise KeyError(dotted)
    return float(node)


def _parse_derived(table: Any, params: tuple[Parameter, ...], base: dict) -> tuple[Derived, ...]:
    """``[sweep.derived]``: key = "expression"; each key a numeric scenario key not also swept, each
    name it reads a swept, derived or (numeric) base key, no cycles; returned in evaluation order."""
    if not isinstance(table, dict):
        raise ScenarioError("sweep.derived", "must be a table", table, 'key = "expression", e.g. '
                            '"striking.breadth" = "striking.length / 6.5"')
    swept = {p.key for p in params}
    out: dict[str, Derived] = {}
    for key, text in table.items():
        path = f"sweep.derived.{key}"
        if key in swept:
            raise ScenarioError(path, "is swept as well as derived", key, "one or the other")
        if not isinstance(text, str):
            raise ScenarioError(path, "must be an expression in a string", text, 'e.g. "0.16 * striking.length"')
        unit, integer = check_swept_key(key, base, path)
        try:
            expr = parse(text)
        except ExpressionError as exc:
            raise ScenarioError(path, f"cannot read the expression: {exc}", text) from None
        out[key] = Derived(key, expr, unit, integer)
    for key, d in out.items():
        for name in sorted(d.expression.names):
            if name in swept or name in out:
                continue
            try:
                base_value(base, name)
            except KeyError:
                near = difflib.get_close_matches(name, sorted(swept | set(out) | _base_keys(base)), n=1)
                hint = f"; did you mean {near[0]}?" if near else ""
                raise ScenarioError(f"sweep.derived.{key}", f"unknown name {name!r} (not a swept or derived key "
                                    f"nor a number in the base scenario{hint})", d.expression.text) from None
    try:
        order = evaluation_order({k: d.expression.names for k, d in out.items()})
    except ValueError as exc:
        first = str(exc).split(" → ")[0]
        raise ScenarioError(f"sweep.derived.{first}", f"derived keys read each other in a cycle: {exc}",
                            out[first].expression.text) from None
    return tuple(out[k] for k in order)


def _base_keys(base: dict, prefix: str = "") -> set[str]:
    """Every dotted key of a numeric value in a scenario mapping (for a 'did you mean')."""
    out: set[str] = set()
    items = base.items() if isinstance(base, dict) else enumerate(base) if isinstance(base, list) else ()
    for k, v in items:
        key = f"{prefix}{k}"
        if isinstance(v, (dict, list)):
            out |= _base_keys(v, key + ".")
        elif isinstance(v, (int, float)) and not isinstance(v, bool):
            out.add(key)
    return out


@dataclasses.dataclass(frozen=True)
class Plan:
    """The validated cases of a sweep: a design table and one Scenario per case."""

    sweep: Sweep
    cases: pd.DataFrame              # case_id, swept keys, scenario_hash
    scenarios: list[Scenario]


def plan(sweep: Sweep, max_examples: int = 3, start: int = 0, stop: int | None = None) -> Plan:
    """Build and validate the cases start … stop − 1 (default: all); a failing case refuses them with a
    grouped report."""
    design = sweep.design(start, stop)
    keys = list(design.columns)
    integer = {k: integer for k, (_, integer) in sweep.columns.items()}
    scenarios, hashes = [], []
    failures: dict[tuple, list] = {}
    checked: set[tuple] = set()
    build = scenario_builder()          # the cases share the base's unchanged tables: each is built once
    for i, row in enumerate(design.itertuples(index=False)):
        over = {k: int(round(v)) if integer[k] else float(v) for k, v in zip(keys, row) if not k.startswith(VARIABLE)}
        try:
            scn = build(apply_overrides(sweep.base, over))
            sol = scn.solver
            ident = (id(scn.striking), id(scn.struck), id(scn.environment), scn.time_step, sol.radiation,
                     sol.sloshing, sol.hull_bending)
            if ident not in checked:                # cases share their unchanged sub-objects: check each once
                check_scenario(scn)
                checked.add(ident)
        except ScenarioError as exc:
            failures.setdefault((exc.key, exc.rule, exc.allowed), []).append((start + i, over))
            continue
        scenarios.append(scn)
        hashes.append(scn.hash)
    if failures:
        raise grouped_failures(failures, len(design), max_examples)
    cases = design.copy()
    cases.insert(0, "case_id", np.arange(start, start + len(design), dtype=np.int64))
    cases["scenario_hash"] = hashes
    return Plan(sweep=sweep, cases=cases, scenarios=scenarios)

