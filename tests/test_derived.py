"""Derived sweep keys (``[sweep.derived]``): the expression grammar against Python's own arithmetic,
what is refused (and how it is said), and derived cases through the plan and a sweep."""
from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest
from hypothesis import given, strategies as st

import collsim
from collsim.design import load_sweep, plan, sweep_from_dict
from collsim.errors import ScenarioError
from collsim.expressions import MAX_DEPTH, ExpressionError, parse
from helpers import SCENARIOS

BASE = (SCENARIOS / "model_scale_oblique_60.toml").as_posix()


@pytest.fixture(scope="module")
def const_base(tmp_path_factory):
    """The oblique base with constant added masses: these tests are about the sweep's cases, and each
    non-similar striking hull would cost a strip-theory solve (tests/test_fleet_hydro.py has those)."""
    path = tmp_path_factory.mktemp("derived") / "base.toml"
    path.write_text((SCENARIOS / "model_scale_oblique_60.toml").read_text()
                    .replace('radiation = "memory"', 'radiation = "constant"'))
    return path.as_posix()


# --- the grammar ----------------------------------------------------------------------------------

def _expr(depth):
    """Random expressions as (our text, Python's text) over the names a, b and small numbers."""
    leaf = st.sampled_from([("a", "a"), ("b", "b"), ("2", "2"), ("0.5", "0.5"), ("3e-1", "3e-1"), ("pi", "pi")])
    if depth == 0:
        return leaf

    def combine(x, op, y, power):
        if op == "^":
            return (f"{x[0]} {power} {y[0]}", f"{x[1]} ** {y[1]}")
        return (f"{x[0]} {op} {y[0]}", f"{x[1]} {op} {y[1]}")

    sub = _expr(depth - 1)
    return st.one_of(
        leaf,
        st.builds(combine, sub, st.sampled_from(["+", "-", "*", "/", "^"]), sub, st.sampled_from(["^", "**"])),
        st.builds(lambda x: (f"-{x[0]}", f"-{x[1]}"), sub),
        st.builds(lambda x: (f"({x[0]})", f"({x[1]})"), sub),
        st.builds(lambda x, y: (f"max({x[0]}, {y[0]})", f"max({x[1]}, {y[1]})"), sub, sub),
        st.builds(lambda x: (f"sqrt(abs({x[0]}))", f"math.sqrt(abs({x[1]}))"), sub),
    )


@given(_expr(3), st.floats(0.1, 5.0), st.floats(0.1, 5.0))
def test_the_grammar_computes_what_python_computes_for_the_same_text(pair, a, b):
    """Precedence, associativity (a power is right-associative, binds tighter than a unary minus on
    its left as in Python: -2^2 = -4), functions and constants — the oracle is Python's own parser
    evaluating the same expression written in Python (test code's text, never a user's)."""
    ours, python = pair
    try:
        want = eval(python, {"math": math, "max": max, "abs": abs, "pi": math.pi}, {"a": a, "b": b})  # noqa: S307
    except (ZeroDivisionError, OverflowError, ValueError):
        return
    if isinstance(want, complex) or not math.isfinite(want):
        return
    got = float(parse(ours).evaluate({"a": np.float64(a), "b": np.float64(b)}))
    assert got == pytest.approx(want, rel=1e-12, abs=1e-12), (ours, python)


def test_the_grammar_on_arrays_and_its_functions():
    e = parse("clip(x, 1, 3) + min(x, 2, y) * floor(2.5) - ceil(0.2) + log10(100) + exp(log(2)) + cos(0)")
    x, y = np.array([0.0, 2.0, 5.0]), np.array([1.5, 1.5, 1.5])
    want = np.clip(x, 1, 3) + np.minimum(np.minimum(x, 2), y) * 2 - 1 + 2 + 2 + 1
    assert e.evaluate({"x": x, "y": y}) == pytest.approx(want, rel=1e-15)
    assert parse("2^3^2").evaluate({}) == 512.0 and parse("-2^2").evaluate({}) == -4.0
    assert parse("striking.tanks.0.filling * 2").names == {"striking.tanks.0.filling"}


@pytest.mark.parametrize("text, words", [
    ("2 * (3 + 4", "expected ')'"),
    ("2 $ 3", "unexpected '$'"),
    ("__import__('os').system('true')", "unexpected \"'\""),
    ("__import__(1)", "unknown function '__import__'"),
    ("open(1)", "unknown function 'open'"),
    ("sqrt(1, 2)", "sqrt takes 1 argument, not 2"),
    ("max(1)", "max takes at least 2 arguments"),
    ("sqrt + 1", "needs its arguments in parentheses"),
    ("2 3", "unexpected '3' after a complete expression"),
    ("", "empty expression"),
    ("(" * (MAX_DEPTH + 5) + "1" + ")" * (MAX_DEPTH + 5), "nested deeper"),
    ("-" * 5000 + "1", "longer than"),
    ("lambda: 0", "unexpected ':'"),
    ("2 * ", "expected a number, a key or '(', found the end"),
])
def test_what_the_grammar_does_not_understand_is_said_with_its_place(text, words):
    with pytest.raises(ExpressionError) as err:
        parse(text)
    assert words in str(err.value) and "at character" in str(err.value)


# --- in a sweep file --------------------------------------------------------------------------------

def sweep_dict(derived, params=None, method="monte_carlo", samples=6, base=BASE):
    params = params if params is not None else {
        "striking.length": {"distribution": "uniform", "low": 2.1, "high": 2.5}}
    sw = {"method": method, "seed": 3, "parameters": params, "derived": derived}
    if method != "grid":
        sw["samples"] = samples
    return {"format": 1, "base": base, "sweep": sw}


FLEET = {
    "striking.breadth": "striking.length * 0.234 / 2.29",
    "striking.mass": "25.0 * (striking.length / 2.29)^2 * striking.breadth / 0.234",
    "striking.bow.tip.0": "striking.length / 2 + 0.09",
    "striking.gyradius.2": "0.25 * striking.length",
    "solver.contact_elements": "40 + 10 * (striking.length - 2.1)",     # an integer key: rounded
}


def test_derived_keys_are_computed_per_case_validated_and_recorded(tmp_path, const_base):
    """Each case's derived values are its formula of its own swept value (and of base values), the
    integer key rounded, the scenario built with them, and the cases table records them with units."""
    sw = sweep_from_dict(sweep_dict(FLEET, base=const_base), tmp_path / "s.toml")
    pl = plan(sw)
    c = pl.cases
    L = c["striking.length"].to_numpy()
    assert c["striking.breadth"].to_numpy() == pytest.approx(L * 0.234 / 2.29, rel=1e-15)
    assert c["striking.mass"].to_numpy() == pytest.approx(25.0 * (L / 2.29) ** 2 * L / 2.29, rel=1e-14)
    assert (c["solver.contact_elements"].to_numpy() == np.round(40 + 10 * (L - 2.1))).all()
    for i, scn in enumerate(pl.scenarios):
        assert scn.striking.breadth == c["striking.breadth"][i]
        assert scn.striking.bow.tip[0] == pytest.approx(L[i] / 2 + 0.09, rel=1e-15)
        assert scn.striking.gyradius[2] == pytest.approx(0.25 * L[i], rel=1e-15)
        assert scn.solver.contact_elements == c["solver.contact_elements"][i]
    out = tmp_path / "out"
    collsim.sweep(sw, out, progress=False)
    import pyarrow.parquet as pq

    t = pq.read_table(out / "cases")
    assert t.schema.field("striking.mass").metadata[b"unit"] == b"kg"
    df = collsim.read_results(out)
    assert df["striking.bow.tip.0"].to_numpy() == pytest.approx(L / 2 + 0.09, rel=1e-15)


def test_the_same_seed_gives_the_same_derived_cases_whatever_the_chunking(tmp_path, const_base):
    sw = sweep_from_dict(sweep_dict(FLEET, samples=7, base=const_base), tmp_path / "s.toml")
    a, b = tmp_path / "a", tmp_path / "b"
    collsim.sweep(sw, a, chunk_size=2, progress=False)
    collsim.sweep(sw, b, chunk_size=7, progress=False)
    pd.testing.assert_frame_equal(collsim.read_results(a), collsim.read_results(b))


def test_a_swept_integer_key_is_recorded_as_simulated(tmp_path):
    """#17: 'solver.contact_elements' drawn as 37.6 is simulated with 38 and recorded as 38."""
    sw = sweep_from_dict(sweep_dict({}, params={"solver.contact_elements": {"distribution": "uniform",
                                                                            "low": 30, "high": 40}}))
    pl = plan(sw)
    vals = pl.cases["solver.contact_elements"].to_numpy()
    assert (vals == np.round(vals)).all()
    assert [s.solver.contact_elements for s in pl.scenarios] == vals.astype(int).tolist()


@pytest.mark.parametrize("derived, params, key, words", [
    ({"striking.breadth": "striking.mass * 1e-3", "striking.mass": "striking.breadth * 1e3"}, None,
     "sweep.derived.striking.breadth", "cycle: striking.breadth → striking.mass → striking.breadth"),
    ({"striking.breadth": "striking.breadth + 1"}, None, "sweep.derived.striking.breadth",
     "cycle: striking.breadth → striking.breadth"),
    ({"striking.breadth": "striking.lenght / 6"}, None, "sweep.derived.striking.breadth",
     "unknown name 'striking.lenght'"),
    ({"striking.breadth": "striking.length / 6"}, None, "sweep.derived.striking.breadth", None),
    ({"striking.length": "2.0"}, None, "sweep.derived.striking.length", "swept as well as derived"),
    ({"striking.beam": "2.0"}, None, "sweep.derived.striking.beam", "no such scenario key"),
    ({"striking.gyradius.3": "2.0"}, None, "sweep.derived.striking.gyradius.3", "gyradius has 3 elements"),
    ({"striking.breadth": 0.2}, None, "sweep.derived.striking.breadth", "must be an expression in a string"),
    ({"striking.breadth": "striking.length / (6"}, None, "sweep.derived.striking.breadth", "expected ')'"),
    ({"striking.breadth": "striking.bow.shape * 2"}, None, "sweep.derived.striking.breadth", "unknown name"),
])
def test_bad_derived_keys_are_refused_with_the_key_and_the_rule(derived, params, key, words):
    if words is None:                          # the control: the same shape of entry is accepted
        assert sweep_from_dict(sweep_dict(derived, params)).derived
        return
    with pytest.raises(ScenarioError) as err:
        sweep_from_dict(sweep_dict(derived, params))
    assert err.value.key == key and words in str(err.value), str(err.value)


def test_an_unknown_name_gets_a_did_you_mean():
    with pytest.raises(ScenarioError) as err:
        sweep_from_dict(sweep_dict({"striking.breadth": "striking.lenght / 6"}))
    assert "did you mean striking.length" in str(err.value)


def test_a_derived_value_the_scenario_refuses_is_reported_with_its_case():
    """A formula that gives a non-physical value in some cases (here a breadth ≤ 0 for the longer
    ships) refuses the sweep with the grouped validation report, naming the derived key."""
    bad = sweep_from_dict(sweep_dict({"striking.breadth": "2.3 - striking.length"}, samples=20))
    with pytest.raises(ScenarioError) as err:
        plan(bad)
    assert "striking.breadth" in str(err.value) and "cases fail validation" in str(err.value)


def test_sweep_variables_feed_derived_keys_and_are_recorded_but_not_applied(const_base):
    """``var.NAME``: drawn like a parameter (or derived), read by derived keys, recorded in the cases
    table, never set in the scenario (it is no scenario key)."""
    sw = sweep_from_dict(sweep_dict({"var.v_service": "0.4 * sqrt(striking.length)",
                                     "collision.speed": "var.fraction * var.v_service"},
                                    params={"striking.length": {"distribution": "uniform", "low": 2.1, "high": 2.35},
                                            "var.fraction": {"distribution": "uniform", "low": 0.2, "high": 1.0}},
                                    base=const_base))
    pl = plan(sw)
    c = pl.cases
    assert c["collision.speed"].to_numpy() == pytest.approx(
        c["var.fraction"] * 0.4 * np.sqrt(c["striking.length"]), rel=1e-15)
    assert [s.collision.speed for s in pl.scenarios] == c["collision.speed"].tolist()
    with pytest.raises(ScenarioError) as err:
        sweep_from_dict(sweep_dict({}, params={"var.a-b": {"distribution": "uniform", "low": 0, "high": 1}}))
    assert "sweep variable" in str(err.value)


def test_the_shipped_fleet_sweep_scales_its_ships_geometrically():
    """scenarios/sweep_fleet.toml: every striking ship is the base's scaled by L/80.15 (one hull shape
    for the whole fleet), and its speed follows Lützen's trapezoid up to the service speed."""
    from collsim.hydro.strip import shape_id

    sw = load_sweep(SCENARIOS / "sweep_fleet.toml")
    pl = plan(sw)
    assert sw.derived and len(pl.cases) == sw.samples
    rho = pl.scenarios[0].environment.water_density
    assert len({shape_id(s.striking, rho) for s in pl.scenarios[:40]}) == 1
    assert pl.cases["striking.length"].nunique() == sw.samples
    c = pl.cases
    v_s = 0.16 * np.sqrt(9.81 * c["striking.length"])
    assert c["collision.speed"].to_numpy() == pytest.approx(np.maximum(0.2, c["var.speed_fraction"] * v_s),
                                                            rel=1e-15)
