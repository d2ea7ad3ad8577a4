"""The contact integration's resolution (docs/model.md §4 "Resolution"): the coverage of a cell through
which the side plane cuts the curved face, the crush grid sized from the contact patch the case is
expected to develop, and the documented accuracy target of the default against a four-times-refined
run, on cases of different proportions and scales."""
import math
import sys
from pathlib import Path

import numpy as np
import pytest

import collsim
from collsim.kernels import layout as L
from collsim.kernels.contact import covered_length, curved_coverage
from collsim.pack import expected_axial_advance, pack_case

sys.path.insert(0, str(Path(__file__).parent))
from test_contact import SIGMA, cut_area, h_bow, harness, indent  # noqa: E402

SC = Path(__file__).resolve().parents[1] / "scenarios"


def sampled_coverage(depth, pu, pw, cuu, cuw, cww, n=600):
    """Independent: the part of the unit cell where the quadratic depth is positive, on n × n points."""
    x = (np.arange(n) + 0.5) / n - 0.5
    X, Y = np.meshgrid(x, x, indexing="ij")
    d = depth + pu * X + pw * Y + 0.5 * (cuu * X * X + cww * Y * Y) + cuw * X * Y
    return float(np.mean(d > 0))


def test_covered_length_is_exact_for_every_sign_pattern():
    rng = np.random.default_rng(5)
    x = (np.arange(200_000) + 0.5) / 200_000 * 2.0 - 1.0
    for _ in range(300):
        a2, b1, c0 = rng.normal(size=3) * rng.choice([0.0, 1.0], size=3, p=[0.15, 0.85])
        expected = 2.0 * float(np.mean(a2 * x * x + b1 * x + c0 > 0))
        assert covered_length(a2, b1, c0, 1.0) == pytest.approx(expected, abs=2e-5)


def test_an_apex_inside_the_cell_is_covered_by_the_exact_ellipse():
    # the bulb's apex in a cell: no slope, so a linear ramp over the cell would count all of it as covered
    cuu, cww, cuw, dmax = -3.0, -5.0, 0.7, 0.02
    det = cuu * cww - cuw * cuw
    area = 2.0 * math.pi * dmax / math.sqrt(det)
    got = curved_coverage(dmax, 0.0, 0.0, cuu, cuw, cww, 1.0, 1.0)
    assert got == pytest.approx(area, rel=1e-12)
    assert got == pytest.approx(sampled_coverage(dmax, 0.0, 0.0, cuu, cuw, cww), rel=0.01)
    # moved off the centre (the apex elsewhere in the cell): the same area
    pu, pw = -(cuu * 0.2 + cuw * 0.1), -(cuw * 0.2 + cww * 0.1)      # apex at (0.2, 0.1)
    d0 = dmax - 0.5 * (pu * 0.2 + pw * 0.1)
    assert curved_coverage(d0, pu, pw, cuu, cuw, cww, 1.0, 1.0) == pytest.approx(area, rel=1e-9)


def test_the_coverage_of_a_curved_cell_matches_a_sampled_one():
    """Cells as the contact meets them: slopes and curvatures over the cell of every proportion."""
    rng = np.random.default_rng(2026)
    errs = []
    for _ in range(600):
        pu, pw = rng.normal(size=2) * rng.choice([0.01, 0.3, 1.0])
        cuu, cww = -np.abs(rng.normal(size=2)) * rng.choice([0.05, 0.5, 2.0])
        cuw = rng.normal() * 0.2 * min(abs(cuu), abs(cww))
        half = 0.5 * (abs(pu) + abs(pw)) + 0.125 * (abs(cuu) + abs(cww) + 2 * abs(cuw))
        depth = rng.uniform(-1, 1) * half
        errs.append(curved_coverage(depth, pu, pw, cuu, cuw, cww, 1.0, 1.0)
                    - sampled_coverage(depth, pu, pw, cuu, cuw, cww, n=300))
    errs = np.abs(errs)
    assert errs.mean() < 0.003 and errs.max() < 0.03


@pytest.mark.parametrize("beta", [50.0, 90.0])
@pytest.mark.parametrize("s_axial", [0.001, 0.002, 0.005])
def test_a_patch_a_few_cells_wide_gets_its_force(beta, s_axial):
    """Axial indentation into a tilted plane (oracle 2: σ_c × the cut's area) with a patch only 2–5 cells
    across (cells of 1/24 of the bulb's width at its usable length): within 0.5 % (the cells' linear
    ramps gave 6–21 % too much: a cell at the bulb's apex has no slope and counted as covered whole)."""
    base = harness(beta)
    bow = h_bow(base)
    width = 2.0 * bow.a * math.sqrt(bow.length / bow.c)
    height = 2.0 * bow.b * math.sqrt(bow.length / bow.c)
    from helpers import ContactHarness, scenario

    h = ContactHarness(scenario(**{"collision.angle": beta, "struck.side.friction_coefficient": 0.0,
                                   "struck.side.springback": 0.0,
                                   "solver.contact_cell": [width / 24, height / 24]}))
    f, d = indent(h, s_axial)
    assert -f[1] == pytest.approx(SIGMA * cut_area(bow, beta, s_axial), rel=0.005)


def test_the_grid_is_sized_from_the_patch_the_case_develops():
    """contact_elements cells across the expected patch: a faster case (a larger patch) gets larger
    cells; and the expected advance is neither short of the one the case develops (the patch the cells
    were sized for holds the developed one) nor more than 2.6 times it (cells at most 1.6 times the
    intended size), for a pointed and a blunter bulb and for a double hull, whose webs and stringers
    the estimate must count (smeared, ``collsim.sides.layer_table``: without them it read 3.4 times
    the developed advance on the shipped double-hull case)."""
    base = collsim.load_scenario(SC / "model_scale_oblique_60.toml")
    blunt = {"striking.bow.a": 0.05, "striking.bow.b": 0.05, "striking.bow.c": 0.25, "striking.bow.length": 0.12,
             "solver.time_step": 1e-3}
    double_hull = collsim.load_scenario(SC / "full_scale_inland_tanker_double_hull.toml")
    sizes = {}
    for v, over in ((0.3, {}), (0.6, {}), (1.2, {}), (0.6, blunt), (None, "double hull")):
        scn = double_hull if v is None else base.replace(**{"collision.speed": v, **over})
        row = pack_case(scn)
        bow = scn.striking.bow
        s = expected_axial_advance(scn)
        assert row[L.CP_GRID_DU] == pytest.approx(2 * bow.a * math.sqrt(s / bow.c) / scn.solver.contact_elements)
        r = collsim.simulate(scn, timeseries=False)
        developed = r.penetration.max_penetration.iloc[0] / math.sin(math.radians(scn.collision.angle))
        print(f"\n{over if v is None else v}: expected axial advance {s:.4g} m, developed {developed:.4g} m")
        assert developed <= s <= 2.6 * developed
        sizes[v, bool(over)] = row[L.CP_GRID_DU]
    assert sizes[0.3, False] < sizes[0.6, False] < sizes[1.2, False]


CASES = [("model_scale_oblique_60.toml", {"collision.angle": 50.4, "collision.speed": 0.56}),
         ("model_scale_oblique_60.toml", {"striking.bow.a": 0.05, "striking.bow.b": 0.05, "striking.bow.c": 0.25,
                                          "striking.bow.length": 0.12, "solver.time_step": 1e-3,
                                          "collision.angle": 72.0}),
         ("full_scale_inland_tanker.toml", {"collision.angle": 80.0}),
         ("full_scale_cargo_ship_into_product_tanker.toml", {})]


@pytest.mark.slow
@pytest.mark.parametrize("path, over", CASES)
def test_the_default_resolution_meets_its_accuracy_target(path, over):
    """Deformation energy within 0.1 % and maximum penetration within 1 % of a run with four times the
    contact elements and half the step (the documented target), on cases none of which set the target:
    an oblique paraboloid at 50° (the slowest to converge), a blunter bulb buried along its usable
    length, full-scale tankers, the bulb-and-stem bow."""
    scn = collsim.load_scenario(SC / path).replace(**over)
    fine = scn.replace(**{"solver.contact_elements": 4 * scn.solver.contact_elements,
                          "solver.time_step": scn.time_step / 2})
    a = collsim.simulate(scn, timeseries=False)
    b = collsim.simulate(fine, timeseries=False)
    assert a.energy.status.iloc[0] == b.energy.status.iloc[0] == "ok"
    assert a.energy.deformation_energy.iloc[0] == pytest.approx(b.energy.deformation_energy.iloc[0], rel=1e-3)
    assert a.penetration.max_penetration.iloc[0] == pytest.approx(b.penetration.max_penetration.iloc[0], rel=1e-2)
