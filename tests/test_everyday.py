"""Everyday use (#17): a run folder holds one run, text fields are bounded, summarize says what its
quantiles leave out, the result columns can be listed with their units, the path figure has sensible
axes."""
from __future__ import annotations

import pyarrow.parquet as pq
import pytest
from click.testing import CliRunner

import collsim
from collsim.cli import main
from helpers import SCENARIOS

SYM = str(SCENARIOS / "model_scale_symmetric.toml")
OBL = str(SCENARIOS / "model_scale_oblique_60.toml")


def test_a_run_into_a_folder_with_an_earlier_run_replaces_it_whole(tmp_path):
    """The symmetric case with figures, then the oblique one without: the folder then holds the oblique
    run's tables and no figure of the symmetric one; stderr says that a run was replaced."""
    out = tmp_path / "run"
    r1 = CliRunner().invoke(main, ["run", SYM, "--out", str(out), "--plot", "--quiet"])
    assert r1.exit_code == 0, r1.output
    assert (out / "force_penetration.png").exists()
    (out / "notes.txt").write_text("mine")
    r2 = CliRunner().invoke(main, ["run", OBL, "--out", str(out), "--no-timeseries"])
    assert r2.exit_code == 0, r2.output
    assert "held an earlier run" in r2.output                 # said on stderr (not with --quiet)
    assert sorted(p.name for p in out.iterdir()) == ["energy.parquet", "notes.txt", "penetration.parquet"]
    meta = pq.read_schema(out / "energy.parquet").metadata
    assert collsim.load_scenario(OBL).hash.encode() in b" ".join(meta.values())
    r3 = CliRunner().invoke(main, ["run", OBL, "--out", str(tmp_path / "fresh"), "--quiet"])
    assert r3.exit_code == 0 and "earlier run" not in r3.output


def test_a_huge_name_is_refused_in_one_short_line(tmp_path):
    """A 2 MB name wrote Parquet files pyarrow could not read back: now refused, and the message
    quotes only the start of the value."""
    text = (SCENARIOS / "model_scale_oblique_60.toml").read_text().splitlines()
    text = [ln for ln in text if not ln.startswith("name")]
    bad = tmp_path / "big.toml"
    bad.write_text(f'name = "{"x" * 2_000_000}"\n' + "\n".join(text) + "\n")
    res = CliRunner().invoke(main, ["run", str(bad), "--out", str(tmp_path / "out")])
    assert res.exit_code == 2 and "name: must be at most 500 printable characters" in res.output
    assert len(res.output) < 400 and "(2000002 characters)" in res.output   # the repr, quotes included
    assert not (tmp_path / "out").exists()
    ctrl = tmp_path / "ctrl.toml"
    ctrl.write_text('name = "a\\u0007b"\n' + "\n".join(text) + "\n")
    assert CliRunner().invoke(main, ["validate", str(ctrl)]).exit_code == 2


def test_summarize_says_which_cases_its_quantiles_leave_out(tmp_path):
    base = tmp_path / "base.toml"
    base.write_text((SCENARIOS / "model_scale_oblique_60.toml").read_text()
                    .replace('radiation = "memory"', 'radiation = "constant"'))
    sweep = tmp_path / "s.toml"
    sweep.write_text(f'format = 1\nbase = "{base.as_posix()}"\n[sweep]\nmethod = "grid"\n[sweep.parameters]\n'
                     '"collision.angle" = { values = [5.0, 60.0, 90.0] }\n')
    collsim.sweep(sweep, tmp_path / "out", progress=False)
    df = collsim.read_results(tmp_path / "out")
    left = df.status[df.status != "ok"].value_counts()
    assert len(left)                                   # the 5° case glances
    text = collsim.summarize(tmp_path / "out")
    assert f"over the {int((df.status == 'ok').sum())} ok cases; left out: " in text
    for k, v in left.items():
        assert f"{k} {v}" in text
    # collsim plot draws the same folder: one figure per swept key and the exceedance curves
    res = CliRunner().invoke(main, ["plot", str(tmp_path / "out")])
    assert res.exit_code == 0, res.output
    assert sorted(p.name for p in (tmp_path / "out" / "figures").iterdir()) == ["exceedance.png",
                                                                               "vs_collision_angle.png"]
    (tmp_path / "out" / "energy" / "part-00000.parquet").unlink()
    res = CliRunner().invoke(main, ["plot", str(tmp_path / "out")])
    assert res.exit_code == 2 and "not complete" in res.output


def test_every_result_column_is_listed_with_its_unit_and_carried_by_pandas(tmp_path):
    """collsim.columns() against the tables a run writes: the same columns, and the units the Parquet
    files carry; read_results and simulate put them into DataFrame.attrs."""
    res = collsim.simulate(collsim.load_scenario(OBL))
    res.write(tmp_path)
    cols = collsim.columns()
    for table in ("energy", "penetration", "timeseries"):
        schema = pq.read_schema(tmp_path / f"{table}.parquet")
        listed = cols[cols.table == table]
        assert list(listed.column) == schema.names
        for f in schema:
            unit = listed.set_index("column").unit[f.name]
            assert unit == (f.metadata or {}).get(b"unit", b"").decode()
            assert getattr(res, table).attrs["units"][f.name] == unit
    assert (cols.description != "").all()
    out = CliRunner().invoke(main, ["columns", "energy"])
    assert out.exit_code == 0
    assert all(c in out.output for c in cols[cols.table == "energy"].column)
    assert "[J]" in out.output and "penetration:" not in out.output
    assert CliRunner().invoke(main, ["columns", "bogus"]).exit_code == 2


def test_the_path_figure_of_a_straight_path_has_a_sensible_span():
    """A path straight into the side (x constant to 1e-9 mm): the x axis spans the depth, not ±6e-9 mm;
    equal scales, depth downwards."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    from collsim.plots import _path_limits

    fig, ax = plt.subplots()
    _path_limits(ax, np.array([0.0, 1e-9, -2e-9]), np.array([0.0, 5.0, 20.0]))
    x0, x1 = ax.get_xlim()
    y0, y1 = ax.get_ylim()
    assert x1 - x0 == pytest.approx(22.0) and y0 - y1 == pytest.approx(22.0) and y0 > y1
    plt.close(fig)


def test_init_writes_a_template_that_validates_and_names_every_key(tmp_path):
    """collsim init: the file validates; uncommenting every '# key = default' line gives the same
    scenario (the defaults in the comments are the model's); every key of the paraboloid and
    homogeneous-side tables is named; an existing file is kept unless --force."""
    import dataclasses
    import re

    from collsim.model import Collision, Solver
    from collsim.template import TABLES

    path = tmp_path / "mine.toml"
    res = CliRunner().invoke(main, ["init", str(path)])
    assert res.exit_code == 0, res.output
    scn = collsim.load_scenario(path)
    text = path.read_text()
    opened = tmp_path / "opened.toml"
    opened.write_text(re.sub(r"^# (\w+ = \S.*)$", r"\1", text, flags=re.M))
    assert collsim.load_scenario(opened).hash == scn.hash
    for cls in (Collision, Solver):
        for f in dataclasses.fields(cls):
            if f.metadata.get("kind") not in ("key", None, "nested"):
                assert re.search(rf"^(# )?{f.name} =", text, flags=re.M), f.name
    assert [t for t, *_ in TABLES] == [m.group(1) for m in re.finditer(r"^\[([\w.]+)\]$", text, flags=re.M)]
    again = CliRunner().invoke(main, ["init", str(path)])
    assert again.exit_code == 2 and "exists; pass --force" in again.output
    assert CliRunner().invoke(main, ["init", str(path), "--force"]).exit_code == 0
