"""The paraboloid's column loop passes over columns bounded to carry nothing (``contact.skip_bound``,
docs/model.md §4 "Columns passed over"): an optimisation that must not change a single bit.

The oracle is the same kernel with the pass-over switched off (the case slot CP_COLUMN_SKIP = 0, which
only the packing sets): every output of every case must be identical, over cases chosen to stress the
bound — oblique and eccentric impacts (yaw), roll and pitch, a flexible girder, no springback and a
large one, a double hull that ruptures, tanks — and the pass-over must really happen (a test of an
optimisation that never triggers proves nothing).  The bound uses the poses at the updates only, not
the velocities, so a driver that jumps between poses is covered too: the contact harness of
tests/test_contact.py (oracle 4 re-indents a crater by jumps) runs with the pass-over on.
"""
import numpy as np
import pytest

import collsim
from collsim.kernels import layout as L
from collsim.pack import pack_batch
from collsim.runner import run_chunk
from helpers import SCENARIOS


def _variants(path, n, seed, **fixed):
    base = collsim.load_scenario(SCENARIOS / path)
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(n):
        over = {"collision.angle": float(rng.uniform(40.0, 140.0)),
                "collision.eccentricity": float(rng.uniform(-0.3, 0.3)),
                "collision.speed": base.collision.speed * float(rng.uniform(0.6, 1.3))}
        over.update(fixed)
        out.append(base.replace(**over))
    return out


def _both(scns):
    """(outputs with the pass-over, outputs without, statuses with, statuses without, paths with, without)."""
    packed = pack_batch(scns)
    args = list(packed.kernel_args())
    assert np.all(args[3][:, L.CP_COLUMN_SKIP] == 1.0)          # on by default, for every case
    on, st_on, path_on = run_chunk(*args)
    args[3] = args[3].copy()
    args[3][:, L.CP_COLUMN_SKIP] = 0.0
    off, st_off, path_off = run_chunk(*args)
    return on, off, st_on, st_off, path_on, path_off


CASES = {
    "model oblique": lambda: _variants("model_scale_oblique_60.toml", 6, 1),
    "model oblique, no springback": lambda: _variants("model_scale_oblique_60.toml", 3, 2,
                                                      **{"struck.side.springback": 0.0}),
    "model oblique, large springback": lambda: _variants("model_scale_oblique_60.toml", 3, 3,
                                                         **{"struck.side.springback": 0.01}),
    "model two tanks": lambda: _variants("model_scale_wet.toml", 4, 4),
    "full inland tankers (girder)": lambda: _variants("full_scale_inland_tanker.toml", 6, 5),
    "full double hull": lambda: _variants("full_scale_inland_tanker_double_hull.toml", 6, 6),
    "full double hull, a second impact": lambda: _variants("full_scale_inland_tanker_double_hull.toml", 3, 7,
                                                           **{"solver.end_dwell": 1.0}),
}


@pytest.mark.parametrize("name", list(CASES))
def test_passing_over_changes_no_bit(name):
    on, off, st_on, st_off, path_on, path_off = _both(CASES[name]())
    skipped = on[:, L.OUT_SKIPPED].sum() / on[:, L.OUT_COLUMNS].sum()
    assert np.all(off[:, L.OUT_SKIPPED] == 0.0)
    assert skipped > 0.02, f"{name}: only {skipped:.1%} of the columns visited were passed over"
    on[:, L.OUT_SKIPPED] = 0.0
    off[:, L.OUT_SKIPPED] = 0.0
    assert np.array_equal(st_on, st_off)
    assert np.array_equal(on, off, equal_nan=True), (
        f"{name}: outputs differ in slots {np.flatnonzero(np.any(on != off, axis=0))}")
    assert np.array_equal(path_on, path_off, equal_nan=True)


def test_long_contacts_pass_over_most_of_their_columns():
    """The double hull's long contact (its tail deep in its crater) is where the pass-over pays: more
    than a quarter of the columns visited (measured: docs/benchmarks.md)."""
    on, *_ = _both(_variants("full_scale_inland_tanker_double_hull.toml", 4, 8))
    assert on[:, L.OUT_SKIPPED].sum() > 0.25 * on[:, L.OUT_COLUMNS].sum()


def test_table_bows_visit_every_column():
    """A table bow is not convex in general (a bulb under a stem): the tangent-plane bound does not hold
    and its columns are all evaluated."""
    on, off, *_ = _both([collsim.load_scenario(SCENARIOS / "full_scale_cargo_ship_into_product_tanker.toml")])
    assert on[0, L.OUT_COLUMNS] > 0 and on[0, L.OUT_SKIPPED] == 0.0
    assert np.array_equal(on, off, equal_nan=True)


def test_a_driver_that_jumps_between_poses_gets_the_same_forces():
    """The contact harness evaluates the contact at prescribed poses, jumping between them with any
    velocity: indent, withdraw, slide sideways and jump back into the crater.  The bound takes the
    poses' own changes, so every force and diagnostic is the same with the pass-over on and off."""
    from helpers import ContactHarness, scenario

    on, off = ContactHarness(scenario()), ContactHarness(scenario())
    off.cp[L.CP_COLUMN_SKIP] = 0.0
    rng = np.random.default_rng(11)
    side = np.array([0.0, 0.0, 1.0])
    path = [on.axis * 0.03 * k / 30 for k in range(1, 31)]                          # indent
    path += [on.axis * 0.012] * 5                                                    # jump back, stay
    path += [on.axis * 0.012 + side * 0.002 * k for k in range(1, 11)]               # slide
    path += [on.axis * float(rng.uniform(0.0, 0.04)) + side * float(rng.uniform(-0.02, 0.02))
             for _ in range(40)]                                                     # jumps anywhere
    skipped = 0.0
    for p in path:
        vel = rng.normal(size=3) * 0.5
        f_on, d_on = on.eval(on.state(shift=p, vel=vel))
        f_off, d_off = off.eval(off.state(shift=p, vel=vel))
        skipped += d_on[L.CD_SKIPPED]
        d_on[L.CD_SKIPPED] = 0.0
        assert np.array_equal(f_on, f_off) and np.array_equal(d_on, d_off, equal_nan=True)
    assert np.array_equal(on.grid[:, :, L.GR_DEPTH] > 0.0, off.grid[:, :, L.GR_DEPTH] > 0.0)
    assert np.array_equal(np.maximum(on.grid[:, :, L.GR_DEPTH], 0.0), np.maximum(off.grid[:, :, L.GR_DEPTH], 0.0))
    assert skipped > 0.0
