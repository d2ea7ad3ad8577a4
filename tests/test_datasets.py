"""Datasets that must not lie (#17): every reader checks a sweep folder's chunks before it reads them,
says precisely what is missing, and --resume redoes what is damaged — to the dataset an uninterrupted
run writes; a damaged manifest is rebuilt from the part files; two sweeps into one folder are refused."""
from __future__ import annotations

import fcntl
import json
import shutil

import pandas as pd
import pytest
from click.testing import CliRunner

import collsim
from collsim.cli import main
from collsim.errors import OutputError
from helpers import SCENARIOS

GRID = """format = 1
base = "{base}"
[sweep]
method = "grid"
chunk_size = 4
[sweep.parameters]
"collision.angle" = {{ values = [45.0, 60.0, 75.0, 90.0, 105.0, 120.0] }}
"collision.speed" = {{ values = [0.4, 0.6] }}
"""


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    """A finished sweep (12 cases, 3 chunks) and its sweep file."""
    root = tmp_path_factory.mktemp("ds")
    base = root / "base.toml"
    base.write_text((SCENARIOS / "model_scale_oblique_60.toml").read_text()
                    .replace('radiation = "memory"', 'radiation = "constant"'))
    sweep = root / "grid.toml"
    sweep.write_text(GRID.format(base=base.as_posix()))
    collsim.sweep(sweep, root / "ref", progress=False)
    return sweep, root / "ref"


def copy(reference, tmp_path):
    out = tmp_path / "out"
    shutil.copytree(reference[1], out)
    return out


def resume(sweep, out):
    res = CliRunner().invoke(main, ["sweep", str(sweep), "--out", str(out), "--resume", "--quiet"])
    assert res.exit_code == 0, res.output


def same(a, b):
    pd.testing.assert_frame_equal(collsim.read_results(a), collsim.read_results(b))


@pytest.mark.parametrize("damage, words", [
    (lambda out: (out / "energy" / "part-00001.parquet").unlink(), "chunk 1 damaged: energy part missing"),
    (lambda out: (out / "penetration" / "part-00002.parquet").write_bytes(b"PAR1 not really"),
     "chunk 2 damaged: penetration part unreadable"),
    (lambda out: shutil.copy(out / "cases" / "part-00000.parquet", out / "cases" / "part-00001.parquet"),
     "chunk 1 damaged: cases part from another sweep or chunk"),
])
def test_a_damaged_chunk_never_reads_as_complete_and_resume_redoes_it(reference, tmp_path, damage, words):
    out = copy(reference, tmp_path)
    damage(out)
    res = CliRunner().invoke(main, ["summarize", str(out)])
    assert res.exit_code == 0 and res.output.startswith("INCOMPLETE — 8 of 12 cases") and words in res.output
    with pytest.raises(OutputError) as err:
        collsim.read_results(out)
    assert words in str(err.value) and "--resume" in str(err.value)
    part = collsim.read_results(out, partial=True)
    assert len(part) == 8 and not part.attrs["complete"] and part.deformation_energy.notna().all()
    resume(reference[0], out)
    same(out, reference[1])


def test_a_chunk_killed_between_its_part_writes_is_not_read(reference, tmp_path):
    """The cases part of the last chunk written, its energy and penetration not, the manifest still
    pending: summarize counts the 8 finished cases and shows no NaN energies."""
    out = copy(reference, tmp_path)
    m = json.loads((out / "manifest.json").read_text())
    m["chunks"][2]["state"] = "pending"
    (out / "manifest.json").write_text(json.dumps(m))
    for ds in ("energy", "penetration"):
        (out / ds / "part-00002.parquet").unlink()
    text = collsim.summarize(out)
    assert "INCOMPLETE — 8 of 12 cases" in text and "1 chunk(s) not finished (2)" in text
    assert "8 of 12 cases (2/3 chunks)" in text
    resume(reference[0], out)
    same(out, reference[1])


def test_a_truncated_manifest_is_one_line_and_resume_rebuilds_it(reference, tmp_path):
    out = copy(reference, tmp_path)
    text = (out / "manifest.json").read_text()
    (out / "manifest.json").write_text(text[:100])
    (out / "energy" / "part-00001.parquet").unlink()
    for args in (["summarize", str(out)], ["damage", str(out)]):
        res = CliRunner().invoke(main, args)
        assert res.exit_code == 2 and "manifest.json is damaged" in res.output and "--resume" in res.output
        assert "Traceback" not in res.output and len(res.output.strip().splitlines()) == 1
    resume(reference[0], out)
    same(out, reference[1])
    assert json.loads((out / "manifest.json").read_text())["n_cases"] == 12


def test_two_sweeps_into_one_folder_at_once_are_refused(reference, tmp_path):
    out = copy(reference, tmp_path)
    (out / "energy" / "part-00001.parquet").unlink()
    with open(out / ".collsim.lock", "a") as fh:
        fcntl.flock(fh, fcntl.LOCK_EX | fcntl.LOCK_NB)         # another sweep holds the folder
        res = CliRunner().invoke(main, ["sweep", str(reference[0]), "--out", str(out), "--resume", "--quiet"])
        assert res.exit_code == 2 and "another collsim sweep is running into this folder" in res.output
        assert not (out / "energy" / "part-00001.parquet").exists()
    resume(reference[0], out)                                   # released: it goes on
    same(out, reference[1])


def _fail_on(monkeypatch, nth, module_attr):
    """Make the nth call of a writer raise 'No space left on device' (a full disk)."""
    import errno

    module, name = module_attr
    real = getattr(module, name)
    calls = [0]

    def writer(*a, **k):
        calls[0] += 1
        if calls[0] == nth:
            raise OSError(errno.ENOSPC, "No space left on device")
        return real(*a, **k)

    monkeypatch.setattr(module, name, writer)


def test_a_full_disk_is_one_line_leaves_no_temporary_file_and_the_folder_resumes(reference, tmp_path, monkeypatch):
    import collsim.io.parquet as parquet

    out = tmp_path / "full"
    _fail_on(monkeypatch, 5, (parquet.pq, "write_table"))          # the second chunk's energy part
    res = CliRunner().invoke(main, ["sweep", str(reference[0]), "--out", str(out), "--quiet"])
    assert res.exit_code == 2 and "No space left on device" in res.output and "Traceback" not in res.output
    assert len(res.output.strip().splitlines()) == 1
    assert not [p for p in out.rglob("*") if ".tmp" in p.name or p.name.startswith(".part")]
    monkeypatch.undo()
    resume(reference[0], out)
    same(out, reference[1])


def test_a_full_disk_before_the_manifest_leaves_a_folder_a_rerun_can_use(reference, tmp_path, monkeypatch):
    import collsim.runner as runner

    out = tmp_path / "full"
    _fail_on(monkeypatch, 1, (runner.json, "dump"))
    res = CliRunner().invoke(main, ["sweep", str(reference[0]), "--out", str(out), "--quiet"])
    assert res.exit_code == 2 and "cannot write there: No space left on device" in res.output
    monkeypatch.undo()
    res = CliRunner().invoke(main, ["sweep", str(reference[0]), "--out", str(out), "--quiet"])
    assert res.exit_code == 0, res.output
    same(out, reference[1])
