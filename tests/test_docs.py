"""The README documents every scenario key and every output column (the public contract)."""
import dataclasses

import pytest

from collsim.io import ENERGY_COLUMNS, PENETRATION_COLUMNS
from collsim.model import Bow, Collision, Environment, HullGirder, Ship, Side, Solver, Tank
from helpers import ROOT, SCENARIO_FILES, SWEEP_FILES

README = (ROOT / "README.md").read_text()


@pytest.mark.parametrize("cls", [Environment, Ship, Bow, Side, Tank, HullGirder, Collision, Solver])
def test_every_scenario_key_is_documented(cls):
    for f in dataclasses.fields(cls):
        if f.metadata.get("kind") == "key":
            continue
        if f.metadata.get("kind") == "nested":          # sub-tables: [striking.bow], [[struck.tanks]], …
            assert f".{f.name}]" in README, f"table {f.name} missing from README"
            continue
        assert f"`{f.name}`" in README, f"{cls.__name__}.{f.name} missing from README"


def test_every_output_column_is_documented():
    for name, *_ in ENERGY_COLUMNS + PENETRATION_COLUMNS:
        assert f"`{name}`" in README, name


def test_every_shipped_scenario_is_listed_and_says_what_is_estimated():
    for path in SWEEP_FILES:
        assert path.name in README, path.name
    for path in SCENARIO_FILES:
        text = path.read_text()
        assert "PUBLISHED" in text and "ESTIMATED" in text, path.name
        stem = path.stem
        assert stem in README or stem.rsplit("_", 1)[0] in README, path.name
