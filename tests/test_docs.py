"""The documentation documents every scenario key and output column, its generated parts are up to
date, every citation resolves, and the code blocks a reader would run do run."""
import dataclasses
import re
import subprocess
import sys

import pytest

from collsim.io import ENERGY_COLUMNS, PENETRATION_COLUMNS
from collsim.model import Bow, Collision, Environment, HullGirder, Layer, Ship, Side, Solver, Tank
from helpers import ROOT, SCENARIO_FILES, SWEEP_FILES

README = (ROOT / "README.md").read_text()
DOCS = {p.name: p.read_text() for p in (ROOT / "docs").glob("*.md")}
FORMATS = DOCS["formats.md"]
OUTPUTS = DOCS["outputs.md"]


@pytest.mark.parametrize("cls", [Environment, Ship, Bow, Side, Layer, Tank, HullGirder, Collision, Solver])
def test_every_scenario_key_is_documented(cls):
    for f in dataclasses.fields(cls):
        if f.metadata.get("kind") == "key":
            continue
        if f.metadata.get("kind") == "nested":          # sub-tables: [striking.bow], [[struck.tanks]], …
            assert f".{f.name}]" in FORMATS, f"table {f.name} missing from docs/formats.md"
            continue
        assert f"`{f.name}`" in FORMATS, f"{cls.__name__}.{f.name} missing from docs/formats.md"


def test_every_output_column_is_documented():
    for name, *_ in ENERGY_COLUMNS + PENETRATION_COLUMNS:
        assert f"`{name}`" in OUTPUTS, name


def test_the_generated_reference_is_up_to_date():
    res = subprocess.run([sys.executable, str(ROOT / "tools" / "gen_docs.py"), "--check"], capture_output=True,
                         text=True)
    assert res.returncode == 0, res.stdout + res.stderr


def test_every_shipped_scenario_is_listed_and_says_what_is_estimated():
    for path in SWEEP_FILES:
        assert path.name in README, path.name
    for path in SCENARIO_FILES:
        text = path.read_text()
        assert "PUBLISHED" in text and "ESTIMATED" in text, path.name
        stem = path.stem
        assert stem in README or stem.rsplit("_", 1)[0] in README, path.name


def _cited_files():
    """(where, cited path, section) for every `docs/<name>.md [§N]`, `[text](<name>.md)` and `collsim/…`, `tests/…`,
    `tools/…`, `benchmarks/…` file named in the code, tests, scenarios and documentation."""
    sources = [p for d in ("collsim", "tests", "benchmarks", "tools", "scenarios") for p in (ROOT / d).rglob("*")
               if p.suffix in (".py", ".toml") and "__pycache__" not in p.parts]
    sources += [ROOT / "README.md", *(ROOT / "docs").glob("*.md")]
    pat = re.compile(r"\b((?:docs|collsim|tests|tools|benchmarks|scenarios)/[\w/.-]+\.(?:md|py|toml))(?: §(\d+))?")
    link = re.compile(r"\]\(((?:docs/)?[\w-]+\.md)\)")
    for src in sources:
        text = src.read_text()
        for m in pat.finditer(text):
            yield src, m.group(1), m.group(2)
        for m in link.finditer(text):
            target = m.group(1) if m.group(1).startswith("docs/") or src.parent.name != "docs" else f"docs/{m.group(1)}"
            yield src, target, None


def test_every_citation_resolves_to_a_file_of_the_repository():
    bad = []
    n = 0
    for src, cited, section in _cited_files():
        n += 1
        path = ROOT / cited
        if not path.exists():
            bad.append(f"{src.relative_to(ROOT)}: {cited}")
        elif section and not re.search(rf"^## {section}\. ", path.read_text(), re.M):
            bad.append(f"{src.relative_to(ROOT)}: {cited} §{section}")
    assert n > 40 and not bad, bad
    for src in [ROOT / "README.md", *(ROOT / "docs").glob("*.md")]:
        for gone in (f"{n}.md" for n in ("PHYSICS", "FORMATS", "REFERENCE", "ARCHITECTURE")):
            assert gone not in src.read_text(), (src.name, gone)


def test_the_readme_is_a_first_page():
    assert len(README.splitlines()) <= 150
    for name in DOCS:
        assert f"docs/{name}" in README, name


def _blocks(text):
    """(language, code, marked as an example) of every fenced block."""
    for m in re.finditer(r"(<!-- example:[^>]*-->\n)?```(\w+)\n(.*?)```", text, re.S):
        yield m.group(2), m.group(3), m.group(1) is not None


def _sandbox(tmp_path):
    (tmp_path / "scenarios").symlink_to(ROOT / "scenarios")
    (tmp_path / ".venv").symlink_to(ROOT / ".venv")
    return tmp_path


@pytest.mark.slow
@pytest.mark.parametrize("name", ["README.md"] + sorted(DOCS))
def test_the_code_blocks_run(tmp_path, name):
    """Every sh and python block of the README and docs runs as written (from a folder with the
    repository's scenarios and .venv), unless it is marked as an example."""
    text = README if name == "README.md" else DOCS[name]
    cwd = _sandbox(tmp_path)
    for lang, code, example in _blocks(text):
        if example or lang not in ("sh", "python"):
            continue
        if lang == "sh":
            res = subprocess.run(["bash", "-euo", "pipefail", "-c", code], cwd=cwd, capture_output=True, text=True)
        else:
            res = subprocess.run([sys.executable, "-c", code], cwd=cwd, capture_output=True, text=True)
        assert res.returncode == 0, f"{name}:\n{code}\n{res.stdout[-2000:]}\n{res.stderr[-2000:]}"
        assert "Traceback" not in res.stderr
