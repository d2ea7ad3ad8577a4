"""Every bad-input class is refused by the CLI: key named, exit code 2, no traceback, nothing written."""
import re

import pytest
from click.testing import CliRunner

from collsim.cli import main
from helpers import BASE

TEXT = BASE.read_text()


def sub(pattern, repl, count=1):
    def f(text):
        new, n = re.subn(pattern, repl, text, count=count, flags=re.M)
        assert n, pattern
        return new
    return f


def add(section, line):
    return sub(rf"^\[{re.escape(section)}\]$", f"[{section}]\n{line}")


TANK = "\n[[striking.tanks]]\ncenter = {c}\nsize = {s}\nfilling = {f}\n"

CASES = [
    ("unknown key", add("striking", "lenght = 2.0"), "striking.lenght", "unknown key"),
    ("unknown table", lambda t: t + "\n[solverr]\ntime_step = 0.001\n", "solverr", "unknown key"),
    ("wrong type", sub(r"^mass = 25.72", 'mass = "heavy"'), "striking.mass", "wrong type"),
    ("bool for number", sub(r"^speed = 0.60", "speed = true"), "collision.speed", "wrong type"),
    ("nan", sub(r"^speed = 0.60", "speed = nan"), "collision.speed", "finite"),
    ("inf", sub(r"^draught = 0.06", "draught = inf"), "striking.draught", "finite"),
    ("negative mass", sub(r"^mass = 29.79", "mass = -29.79"), "struck.mass", "> 0"),
    ("zero breadth", sub(r"^breadth = 0.271", "breadth = 0.0"), "struck.breadth", "> 0"),
    ("negative bulb", sub(r"^a = 0.05", "a = -0.05"), "striking.bow.a", "> 0"),
    ("KG above depth", sub(r"^kg = 0.07", "kg = 0.15"), "striking.kg", "below the depth"),
    ("draught above depth", sub(r"^draught = 0.06", "draught = 0.13"), "striking.draught", "below the depth"),
    ("angle zero", sub(r"^angle = 60.0", "angle = 0.0"), "collision.angle", "(0, 180)"),
    ("angle 180", sub(r"^angle = 60.0", "angle = 180.0"), "collision.angle", "(0, 180)"),
    ("angle beyond", sub(r"^angle = 60.0", "angle = 250.0"), "collision.angle", "(0, 180)"),
    ("off parallel side", sub(r"^eccentricity = 0.18", "eccentricity = 0.45"), "collision.eccentricity",
     "parallel side"),
    ("negative friction", sub(r"^friction_coefficient = 0.3", "friction_coefficient = -0.1"),
     "struck.side.friction_coefficient", ">= 0"),
    ("zero crushing strength", sub(r"^crushing_strength = 0.121e6", "crushing_strength = 0.0"),
     "struck.side.crushing_strength", "> 0"),
    ("zero time step", add("solver", "time_step = 0.0"), "solver.time_step", "> 0"),
    ("negative time step", add("solver", "time_step = -1e-3"), "solver.time_step", "> 0"),
    ("coarse time step", add("solver", "time_step = 0.05"), "solver.time_step", "too coarse"),
    ("tip inside hull", sub(r"^tip = \[1.20, 0.05\]", "tip = [1.00, 0.05]"), "striking.bow.tip", "inside the hull"),
    ("tip above deck", sub(r"^tip = \[1.20, 0.05\]", "tip = [1.20, 0.13]"), "striking.bow.tip", "keel and deck"),
    ("tank outside hull", lambda t: t + TANK.format(c="[0.5, 0.1, 0.06]", s="[0.4, 0.1, 0.05]", f=0.4),
     "striking.tanks.0", "outside the hull"),
    ("tank overfilled", lambda t: t + TANK.format(c="[0.5, 0.0, 0.06]", s="[0.4, 0.1, 0.05]", f=1.2),
     "striking.tanks.0.filling", "[0, 1]"),
    ("tanks overlap", lambda t: t + TANK.format(c="[0.5, 0.0, 0.06]", s="[0.4, 0.1, 0.05]", f=0.4)
     + TANK.format(c="[0.6, 0.0, 0.06]", s="[0.4, 0.1, 0.05]", f=0.4), "striking.tanks.1", "overlaps"),
    ("missing table", sub(r"^\[struck.side\]$", "[struck.sid]"), "struck.sid", "unknown key"),
    ("missing required", sub(r"^crushing_strength = 0.121e6\n", ""), "struck.side.crushing_strength", "missing"),
    ("sections out of order", add("struck", "sections = [[0.5, 0.2, 0.06, 0.9], [0.0, 0.2, 0.06, 0.9], "
                                            "[1.0, 0.2, 0.06, 0.9]]"), "struck.sections[1]", "increase"),
    ("section row too short", add("struck", "sections = [[-1.0, 0.2, 0.06], [0.0, 0.2, 0.06, 0.9], "
                                            "[1.0, 0.2, 0.06, 0.9]]"), "struck.sections[0]", "row of 4"),
    ("missing format", sub(r"^format = 1\n", ""), "format", "missing"),
    ("wrong format", sub(r"^format = 1", "format = 2"), "format", "one of 1"),
    ("bad radiation", sub(r'^radiation = "memory"', 'radiation = "magic"'), "solver.radiation", "one of"),
    ("non-physical block coefficient", sub(r"^mass = 25.72", "mass = 60.0"), "striking.mass", "block coefficient"),
    ("unstable ship", sub(r"^kg = 0.07", "kg = 0.115"), "striking.kg", "unstable"),
    ("gyradius list", sub(r"^gyradius = \[0.089, 0.57, 0.57\]", "gyradius = [0.089, 0.57]"), "striking.gyradius",
     "3 numbers"),
    ("not TOML", lambda t: t + "\nthis is = = not toml\n", "not valid TOML", "TOML"),
]


@pytest.mark.parametrize("name, transform, key, rule", CASES, ids=[c[0] for c in CASES])
def test_bad_scenario_is_refused_with_key_and_nothing_is_written(tmp_path, name, transform, key, rule):
    bad = tmp_path / "bad.toml"
    bad.write_text(transform(TEXT))
    out = tmp_path / "out"
    res = CliRunner().invoke(main, ["run", str(bad), "--out", str(out)])
    assert res.exit_code == 2, res.output
    assert key in res.output and rule in res.output, res.output
    assert "Traceback" not in res.output
    assert len(res.output.strip().splitlines()) == 1            # one line
    assert not out.exists()


def _without_table(text: str, table: str) -> str:
    """The scenario text without ``[table]`` and its sub-tables (``[table.x]``, ``[[table.x]]``)."""
    out, skip = [], False
    for line in text.splitlines():
        m = re.match(r"^\[\[?([\w.]+)\]\]?", line)
        if m:
            skip = m.group(1) == table or m.group(1).startswith(table + ".")
        if not skip:
            out.append(line)
    return "\n".join(out) + "\n"


@pytest.mark.parametrize("table", ["collision", "struck", "striking"])
def test_a_missing_required_table_is_named_in_one_line_in_a_scenario_and_a_sweep_base(tmp_path, table):
    """Issue #17's first item: a scenario without [collision], [struck] or [striking] — also as a
    sweep's base — ended in a traceback (KeyError: 'unit')."""
    bad = tmp_path / "bad.toml"
    bad.write_text(_without_table(TEXT, table))
    sweep = tmp_path / "sweep.toml"
    sweep.write_text('format = 1\nbase = "bad.toml"\n[sweep]\nmethod = "grid"\n[sweep.parameters]\n'
                     '"environment.gravity" = { values = [9.81] }\n')
    for args in (["validate", str(bad)], ["run", str(bad), "--out", str(tmp_path / "o")],
                 ["sweep", str(sweep), "--out", str(tmp_path / "s")]):
        res = CliRunner().invoke(main, args)
        assert res.exit_code == 2, res.output
        assert f"{table}: missing required table" in res.output and f"a [{table}] table" in res.output
        assert "Traceback" not in res.output and len(res.output.strip().splitlines()) == 1
    assert not (tmp_path / "o").exists() and not (tmp_path / "s").exists()


def test_a_sweep_file_given_to_run_is_called_a_sweep_file():
    """Issue #17's item: `collsim run SWEEP.toml` answered "base: unknown key"."""
    from helpers import SWEEP_FILES

    for args in (["run", str(SWEEP_FILES[0]), "--out", "/nonexistent/never"], ["validate", str(SWEEP_FILES[0])]):
        res = CliRunner().invoke(main, args)
        assert res.exit_code == 2, res.output
        assert "this is a sweep file, not a scenario" in res.output and "collsim sweep" in res.output
        assert "Traceback" not in res.output and len(res.output.strip().splitlines()) == 1


def test_debug_shows_the_traceback(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text(TEXT.replace("angle = 60.0", "angle = 0.0"))
    res = CliRunner().invoke(main, ["--debug", "run", str(bad), "--out", str(tmp_path / "o")])
    assert res.exit_code == 2
    assert "Traceback" in res.output and "collision.angle" in res.output


def test_a_bug_is_one_line_that_says_so_and_exit_code_1(tmp_path, monkeypatch):
    """An exception that is not collsim's own (a fault of the code, whatever the input) is reported in
    one line naming it, exit code 1 (2 is for bad input); --debug adds the traceback; a usage error
    is still click's."""
    import collsim.single

    def broken(*a, **k):
        raise ValueError("cannot convert float NaN to integer")
    monkeypatch.setattr(collsim.single, "simulate", broken)
    path = tmp_path / "ok.toml"
    path.write_text(TEXT)
    args = ["run", str(path), "--out", str(tmp_path / "o"), "--quiet"]
    res = CliRunner().invoke(main, args)
    assert res.exit_code == 1, res.output
    line = res.output.strip()
    assert "\n" not in line and "Traceback" not in line
    assert line.startswith("error: internal error") and "ValueError: cannot convert float NaN" in line
    res = CliRunner().invoke(main, ["--debug", *args])
    assert res.exit_code == 1 and "Traceback" in res.output and "broken" in res.output
    assert not (tmp_path / "o").exists()
    res = CliRunner().invoke(main, ["run", str(path), "--out", str(tmp_path / "o"), "--plot", "--no-timeseries"])
    assert res.exit_code == 2 and "Usage:" in res.output


def test_missing_file_and_directory(tmp_path):
    for target in (tmp_path / "nope.toml", tmp_path):
        res = CliRunner().invoke(main, ["validate", str(target)])
        assert res.exit_code == 2 and "Traceback" not in res.output


def test_message_names_rule_value_and_allowed():
    bad = TEXT.replace("friction_coefficient = 0.3", "friction_coefficient = -0.1")
    from collsim.errors import ScenarioError
    from collsim.model import scenario_from_dict
    import tomllib

    with pytest.raises(ScenarioError) as exc:
        scenario_from_dict(tomllib.loads(bad))
    msg = str(exc.value)
    assert msg.startswith("struck.side.friction_coefficient: must be >= 0 (got -0.1); allowed:")


def test_editing_a_table_in_place_and_rebuilding_is_validated_again():
    import tomllib

    from collsim.errors import ScenarioError
    from collsim.model import scenario_from_dict

    d = tomllib.loads(TEXT)
    scenario_from_dict(d)
    d["striking"]["mass"] = -1.0                    # the same dict object, edited
    with pytest.raises(ScenarioError, match="striking.mass"):
        scenario_from_dict(d)
