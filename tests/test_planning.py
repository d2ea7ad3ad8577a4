"""Planning a sweep fast without changing what it plans (#16's sweep overhead): the shared-table
builder gives the scenarios one-by-one validation gives, the scenario hash is the sha256 of the
canonical JSON it always was, derived settings are each case's own, and the writer thread that
overlaps the Parquet parts with the next chunk's kernel neither loses a write nor hides its error."""
import hashlib
import json
import math
import threading
import time

import pyarrow.parquet as pq
import pytest

import collsim
from collsim.design import load_sweep, plan
from collsim.model.scenario import apply_overrides, scenario_builder, scenario_from_dict
from collsim.runner import _pipelined
from helpers import SCENARIOS, SWEEP_FILES

CANONICAL_KEYS = ("collision", "environment", "format", "name", "solver", "striking", "struck")


def naive_hash(scn) -> str:
    """The definition: sha256 of the sorted, compact JSON of the canonical form, first 16 hex digits."""
    d = scn.to_dict()
    blob = json.dumps({k: d[k] for k in CANONICAL_KEYS}, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(blob.encode()).hexdigest()[:16]


@pytest.mark.parametrize("path", SWEEP_FILES, ids=lambda p: p.stem)
def test_a_plan_builds_the_scenarios_one_by_one_validation_builds(path):
    sw = load_sweep(path)
    pl = plan(sw, stop=min(sw.n_cases, 60))
    swept = [c for c in pl.cases.columns if c not in ("case_id", "scenario_hash") and not c.startswith("var.")]
    integer = {k: i for k, (_, i) in sw.columns.items()}
    for scn, (_, row) in zip(pl.scenarios, pl.cases.iterrows()):
        over = {k: int(round(row[k])) if integer[k] else float(row[k]) for k in swept}
        alone = scenario_from_dict(apply_overrides(sw.base, over))
        assert scn == alone
        assert scn.hash == alone.hash == naive_hash(alone) == row["scenario_hash"]
        assert (scn.time_step, scn.max_duration, scn.contact_period) == (alone.time_step, alone.max_duration,
                                                                        alone.contact_period)


def test_cases_share_the_tables_they_do_not_vary_as_objects():
    sw = load_sweep(SCENARIOS / "sweep_monte_carlo.toml")      # varies the collision and the striking tanks
    pl = plan(sw, stop=20)
    first = pl.scenarios[0]
    assert all(s.struck is first.struck and s.environment is first.environment and s.solver is first.solver
               for s in pl.scenarios)
    assert len({id(s.striking) for s in pl.scenarios}) == 20       # each case's own fillings
    assert len({s.striking.tanks[0].filling for s in pl.scenarios}) == 20


def test_a_builder_refuses_a_bad_case_like_validation_and_goes_on():
    base = collsim.load_scenario(SCENARIOS / "model_scale_wet.toml").to_dict()
    build = scenario_builder()
    good = build(apply_overrides(base, {"collision.angle": 70.0}))
    with pytest.raises(collsim.ScenarioError) as exc:
        build(apply_overrides(base, {"collision.angle": 190.0}))
    assert exc.value.key == "collision.angle"
    with pytest.raises(collsim.ScenarioError) as exc:
        build(apply_overrides(base, {"striking.tanks.0.filling": 1.5}))
    assert exc.value.key.startswith("striking.tanks")
    again = build(apply_overrides(base, {"collision.angle": 70.0}))
    assert again == good and again.striking is good.striking


def test_a_builder_s_collision_only_shortcut_gives_validation_s_scenarios():
    """Mappings that differ from the previous one in their collision only reuse its sub-objects; any
    other difference (a ship, a new top-level key, a table dropped) goes the whole way again."""
    base = collsim.load_scenario(SCENARIOS / "model_scale_wet.toml").to_dict()
    build = scenario_builder()
    seq = [apply_overrides(base, {"collision.angle": 70.0}),
           apply_overrides(base, {"collision.angle": 80.0, "collision.speed": 0.9}),
           apply_overrides(base, {"collision.angle": 80.0, "striking.mass": 1.05 * base["striking"]["mass"]}),
           apply_overrides(base, {"collision.eccentricity": 0.1}),
           {k: v for k, v in apply_overrides(base, {"collision.angle": 75.0}).items() if k != "solver"}]
    built = [build(d) for d in seq]
    for d, scn in zip(seq, built):
        alone = scenario_from_dict(d)
        assert scn == alone and scn.hash == alone.hash == naive_hash(alone)
    assert built[1].striking is built[0].striking and built[1].solver is built[0].solver
    assert built[2].striking is not built[0].striking and built[2].striking.mass != built[0].striking.mass
    assert built[4].solver == collsim.model.Solver()                 # the dropped table: its defaults
    with pytest.raises(collsim.ScenarioError) as exc:               # a new top-level key after a shortcut
        build({**seq[1], "bogus": 1.0})
    assert exc.value.key == "bogus" and exc.value.rule == "unknown key"
    with pytest.raises(collsim.ScenarioError) as exc:               # the collision's own keys are checked
        build(apply_overrides(seq[1], {"collision.spin": 1.0}))
    assert exc.value.key == "collision.spin"
    with pytest.raises(collsim.ScenarioError) as exc:               # and the whole scenario's rules
        build(apply_overrides(seq[1], {"collision.eccentricity": 0.49}))
    assert exc.value.key == "collision.eccentricity"


def test_preflight_with_a_sweep_s_memo_warns_as_for_each_case_alone():
    """A sweep's preflight keeps the ships' part of the warnings once per set of shared objects: each
    case still gets its own angle's warning, and a case with another ship that ship's."""
    from collsim.model._fields import IdentityMemo
    from collsim.single import preflight

    base = collsim.load_scenario(SCENARIOS / "model_scale_wet.toml").to_dict()
    build = scenario_builder()
    cases = [build(apply_overrides(base, over)) for over in (
        {"collision.angle": 60.0}, {"collision.angle": 5.0}, {"collision.angle": 60.0, "striking.tanks.0.filling": 0.05},
        {"collision.angle": 6.0, "striking.tanks.0.filling": 0.05}, {"collision.angle": 60.0})]
    memo = IdentityMemo()
    got = [preflight(s, memo) for s in cases]
    assert got == [preflight(s) for s in cases]
    assert [len(g) for g in got] == [0, 1, 1, 2, 0]
    assert "glancing_angle" in got[1][0] and "shallow" in got[2][0] and "glancing_angle" in got[3][0]


def test_the_reference_pressure_is_the_largest_of_the_side_s_structure():
    """The time step's σ_c, read without building the side's structure, is its largest layer pressure."""
    seen = set()
    for path in sorted(SCENARIOS.glob("*.toml")):
        if path.stem.startswith("sweep"):
            continue
        scn = collsim.load_scenario(path)
        side = scn.struck.side
        seen.add(side.model)
        for v in (0.0, scn.normal_speed, 5.0):
            assert side.reference_pressure(v) == max(row[2] for row in side.structure(v).layers)
    assert seen == {"homogeneous", "layers", "double_hull"}


def test_the_scenario_hash_is_the_canonical_json_s_sha256_for_awkward_numbers():
    """The hash writes each case's collision directly (floats by their repr): it must stay the JSON
    encoder's text for the numbers that print oddly — tiny, huge, negative zero, integral."""
    for path in sorted(SCENARIOS.glob("*.toml")):
        if path.stem.startswith("sweep"):
            continue
        scn = collsim.load_scenario(path)
        assert scn.hash == naive_hash(scn), path.stem
    base = collsim.load_scenario(SCENARIOS / "model_scale_oblique_60.toml")
    for ecc in (0.0, -0.0, 1e-300, -2.5e-17, 0.1, 1 / 3):
        for speed in (1, 0.5, 1e-5, 2.0000000000000004):
            scn = base.replace(**{"collision.eccentricity": ecc, "collision.speed": speed,
                                  "collision.struck_speed": 1e22 * ecc})
            assert scn.hash == naive_hash(scn)
    moved = base.replace(**{"collision.angle": 61.0})
    assert moved.hash != base.hash


def test_derived_settings_are_each_scenario_s_own():
    """The memo of time step, stiffness and period is per object: two cases of one builder at
    different angles keep k_β = k / sin²β each, and the step follows its own period."""
    base = collsim.load_scenario(SCENARIOS / "model_scale_oblique_60.toml").to_dict()
    build = scenario_builder()
    for angle in (30.0, 60.0, 90.0, 30.0):
        s = build(apply_overrides(base, {"collision.angle": angle, "solver.time_step": None}))
        side = s.struck.side.reference_pressure(s.normal_speed)
        k = math.pi * side * s.striking.bow.a * s.striking.bow.b / s.striking.bow.c
        assert s.contact_stiffness == pytest.approx(k, rel=1e-14)
        assert s.oblique_stiffness == pytest.approx(k / math.sin(math.radians(angle)) ** 2, rel=1e-14)
        ma, mb = s.striking.mass, s.struck.mass
        period = 2 * math.pi * math.sqrt(ma * mb / (ma + mb) / s.oblique_stiffness)
        froude = 0.010 * math.sqrt(s.struck.length / 80.15)
        assert s.time_step == pytest.approx(min(froude, period / 100), rel=1e-14)


def test_the_writer_thread_keeps_every_write_and_raises_its_errors():
    log, lock = [], threading.Lock()

    def run(c):
        if c == "boom":
            raise KeyboardInterrupt
        with lock:
            log.append(("run", c))
        return (c * 2,)

    def write(c, doubled):
        time.sleep(0.05)                        # still under way when the next chunk's run fails
        with lock:
            log.append(("write", c, doubled))

    with pytest.raises(KeyboardInterrupt):
        _pipelined(["a", "b", "boom", "c"], run, write)
    assert ("write", "a", "aa") in log and ("write", "b", "bb") in log       # the write under way finished
    assert ("run", "c") not in log
    assert log.index(("run", "b")) < log.index(("write", "b", "bb"))

    def bad_write(c, doubled):
        if c == "b":
            raise OSError("disk full")
        log.append(("write", c, doubled))
    log.clear()
    with pytest.raises(OSError, match="disk full"):
        _pipelined(["a", "b", "c", "d"], run, bad_write)
    assert ("run", "d") not in log                  # at most one chunk past the failed write


def test_parts_dictionary_encode_only_their_text_columns(tmp_path):
    """The float columns and the tip-path lists are written plain (a dictionary of distinct floats
    only slowed the writes and grew the files); the status keeps its dictionary."""
    sw = collsim.load_sweep(SCENARIOS / "sweep_grid.toml", chunk_size=8)
    collsim.sweep(sw, tmp_path / "out", progress=False)
    md = pq.ParquetFile(next((tmp_path / "out" / "penetration").glob("*.parquet"))).metadata
    rg = md.row_group(0)
    assert rg.num_columns > 20
    for i in range(rg.num_columns):
        col = rg.column(i)
        dictionary = any("DICTIONARY" in e for e in col.encodings)
        assert dictionary == (col.path_in_schema == "status"), (col.path_in_schema, col.encodings)
