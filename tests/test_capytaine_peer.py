"""Peer check of collsim's strip theory against capytaine's 3-D panel method (issue 3).

capytaine needs pandas < 3, so it runs in its own environment: ``make peer`` (part of ``make test``)
writes ``.cache/capytaine_peer.json`` from ``tools/peer_input.py`` and ``tools/capytaine_peer.py``.
Strip theory is a 2-D approximation: it cannot see the flow around the ends, and in heave it
overestimates the added mass at low frequencies (the 2-D heave added mass grows without bound as
ω → 0).  The agreement asserted here is the one the comparison shows, printed in full."""
import json
import os

import numpy as np
import pytest

from collsim.hydro.strip import hull_hydro
from collsim.model import Ship
from helpers import ROOT

pytestmark = pytest.mark.slow

PEER = ROOT / ".cache" / "capytaine_peer.json"


def load_peer():
    if not PEER.exists():
        if os.environ.get("CI"):
            pytest.fail(f"{PEER} missing: make test runs 'make peer' first")
        pytest.skip("run 'make peer' for the capytaine comparison")
    return json.loads(PEER.read_text())


def strip_for(name, h):
    import collsim

    if name.startswith("box"):
        ship = Ship(key="striking", length=h["length"], breadth=h["breadth"], depth=8.0, draught=h["draught"],
                    mass=h["mass"], kg=4.0, gyradius=(7.0, 25.0, 25.0), block_coefficient=1.0,
                    midship_coefficient=0.995)
    else:
        ship = collsim.load_scenario(ROOT / "scenarios" / "model_scale_oblique_60.toml").struck
    return ship, hull_hydro(ship, h["rho"], 9.81)


def test_strip_theory_against_capytaine():
    peer = load_peer()
    print(f"\ncapytaine {peer['capytaine']}, {peer['seconds']:.1f} s")
    for name, h in peer["hulls"].items():
        ship, hh = strip_for(name, h)
        om = np.array(h["omega"])
        m = h["mass"]
        rows = {"A22": (np.interp(om, hh.omega, hh.A[:, 1, 1]), np.array(h["Sway"]["A"])),
                "B22": (np.interp(om, hh.omega, hh.B[:, 1, 1]), np.array(h["Sway"]["B"])),
                "A33": (np.interp(om, hh.omega, hh.A[:, 2, 2]), np.array(h["Heave"]["A"])),
                "B33": (np.interp(om, hh.omega, hh.B[:, 2, 2]), np.array(h["Heave"]["B"]))}
        print(f"{name} ({h['panels']} panels), coefficients / mass [1/s for B]; ω = "
              + " ".join(f"{w:.3g}" for w in om))
        for k, (ours, theirs) in rows.items():
            print(f"  {k} strip  " + " ".join(f"{x / m:7.3f}" for x in ours))
            print(f"  {k} capyt. " + " ".join(f"{x / m:7.3f}" for x in theirs))
        # sway: the frequency dependence agrees to 30 % of the peak at every frequency
        for k in ("A22", "B22"):
            ours, theirs = rows[k]
            assert np.max(np.abs(ours - theirs)) < 0.30 * np.max(np.abs(theirs)), (name, k)
        # heave: beyond the lowest frequencies (where 2-D heave diverges), within 35 % of the peak
        for k in ("A33", "B33"):
            ours, theirs = rows[k]
            assert np.max(np.abs(ours - theirs)[2:]) < 0.35 * np.max(np.abs(theirs)), (name, k)
