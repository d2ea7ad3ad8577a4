"""Shared test helpers: scenario builders and a contact-only harness around the kernels."""
from __future__ import annotations

import copy
import math
from pathlib import Path

import numpy as np

from collsim.kernels import layout as L
from collsim.kernels.case import contact_scratch, grid_geometry, initial_state
from collsim.kernels.contact import VIRGIN, contact_eval
from collsim.model import scenario_from_dict
from collsim.model.scenario import read_toml
from collsim.pack import pack_batch

ROOT = Path(__file__).resolve().parents[1]
SCENARIOS = ROOT / "scenarios"
BASE = SCENARIOS / "model_scale_oblique_60.toml"
#: scenario files (everything in scenarios/ that is not a sweep file)
SCENARIO_FILES = sorted(p for p in SCENARIOS.glob("*.toml") if not p.name.startswith("sweep_"))
SWEEP_FILES = sorted(SCENARIOS.glob("sweep_*.toml"))


def base_dict() -> dict:
    return copy.deepcopy(read_toml(BASE))


def scenario(**overrides):
    """The model-scale base scenario with dotted-key overrides (None deletes a key)."""
    d = base_dict()
    for dotted, value in overrides.items():
        node = d
        parts = dotted.split(".")
        for p in parts[:-1]:
            node = node.setdefault(p, {})
        if value is None:
            node.pop(parts[-1], None)
        else:
            node[parts[-1]] = value
    return scenario_from_dict(d)


def paraboloid_waterlines(bow: dict, n_waterlines: int = 15, n_offsets: int = 12, depth: float = 1.0) -> dict:
    """The paraboloid bow table ``bow`` (a scenario dict's [striking.bow]) as a ``waterlines`` bow: its
    lines plan, waterlines equally spaced strictly inside the bulb's height at ``depth`` × its usable
    length, each with offsets from its stem to that depth, equally spaced in half-breadth."""
    a, b, c, blen = bow["a"], bow["b"], bow["c"], bow["length"] * depth
    (xt, zt), rr = bow["tip"], math.sqrt(blen / c)
    wls = []
    for k in range(n_waterlines):
        zeta = rr * (-1.0 + (2 * k + 1) / n_waterlines)
        y_end = a * math.sqrt(blen / c - zeta * zeta)
        offs = [[xt - c * ((y / a) ** 2 + zeta ** 2), y] for y in np.linspace(0.0, y_end, n_offsets)]
        wls.append({"z": zt + b * zeta, "offsets": offs})
    return {"shape": "waterlines", "waterlines": wls}


class ContactHarness:
    """Evaluate the contact kernel at prescribed poses of the striking ship (B fixed at its start)."""

    def __init__(self, scn):
        p = pack_batch([scn])
        self.bw = p.bow_table
        self.sa = p.ship_table[p.ship_a[0]].copy()
        self.sb = p.ship_table[p.ship_b[0]].copy()
        self.cp = p.case_table[0].copy()
        self.y0 = np.zeros(L.N_STATE)
        initial_state(self.sa, self.sb, self.cp, self.y0)
        self.gg = np.zeros(L.N_GRID)
        nu, nw = grid_geometry(self.sa, self.sb, self.cp, self.gg)
        self.grid = np.full((nu, nw, L.N_GRID_FIELDS), VIRGIN)
        self.grid[:, :, L.GR_SECTION] = 0.0
        self.held = np.zeros(L.N_HELD)
        self.diag = np.zeros(L.N_DIAG)
        self.Rs = np.zeros((L.N_ROT, 3, 3))
        self.cs = contact_scratch(self.sa, self.bw, nu)
        self.beta = self.cp[L.CP_ANGLE]
        self.axis = np.array([math.cos(self.beta), -math.sin(self.beta), 0.0])   # A's x axis, inertial = B frame

    def state(self, shift=(0.0, 0.0, 0.0), vel=(0.0, 0.0, 0.0)):
        """A displaced by ``shift`` (B frame = inertial) and moving with ``vel`` (inertial) [m, m/s]."""
        y = self.y0.copy()
        y[L.ST_A:L.ST_A + 3] += np.asarray(shift)
        psi = y[L.ST_A + 5]
        c, s = math.cos(psi), math.sin(psi)
        vx, vy, vz = vel
        y[L.ST_A + 6] = c * vx + s * vy           # body-frame velocity of A
        y[L.ST_A + 7] = -s * vx + c * vy
        y[L.ST_A + 8] = vz
        return y

    def eval(self, y, update=True, vreg=1e-12):
        self.held[L.HF_VREG] = vreg
        contact_eval(y, (self.sa, self.sb, self.cp, np.zeros((0, L.N_OSC)), np.zeros((0, L.N_SS))),
                     (self.gg, self.grid, self.held, self.diag, self.Rs, self.cs, np.zeros(L.N_WK)), update)
        f_b = self.held[L.HF_CONTACT_B:L.HF_CONTACT_B + 3].copy()    # force on B, B frame
        return f_b, self.diag.copy()

    def crushed_volume(self):
        """Σ over columns of crushed length along the column × cell area [m3]."""
        cosa = -self.gg[L.GG_D0 + 1]       # N·d0 with N = (0, -1, 0)
        d = np.where(self.grid[..., L.GR_DEPTH] > 0, self.grid[..., L.GR_DEPTH] * self.grid[..., L.GR_SECTION], 0.0)
        return float(d.sum() / cosa * self.gg[L.GG_DU] * self.gg[L.GG_DW])


# ---------------------------------------------------------------- fixed-step DP5 for the oracles
import numba  # noqa: E402

from collsim.kernels.integrator import N_STAGES, dp5_solution, dp5_stage_state  # noqa: E402


@numba.njit
def no_hook(k, y, args):
    pass


@numba.njit
def dp5_history(rhs, hook, args, y0, h, n):
    """Integrate y' = rhs(y) for n fixed DP5 steps with collsim's integrator helpers; returns the
    (n + 1, len(y)) history.  ``rhs(y, dydt, args)`` fills dydt; ``hook(k, y, args)`` runs before
    step k (e.g. to hold a force over the step, as the collision kernel does)."""
    y = y0.copy()
    K = np.zeros((N_STAGES, y.size))
    ytmp = np.zeros(y.size)
    ynew = np.zeros(y.size)
    out = np.zeros((n + 1, y.size))
    out[0] = y
    for k in range(n):
        hook(k, y, args)
        for s in range(6):
            if s == 0:
                ytmp[:] = y
            else:
                dp5_stage_state(y, K, s, h, ytmp)
            rhs(ytmp, K[s], args)
        dp5_solution(y, K, h, ynew)
        y[:] = ynew
        out[k + 1] = y
    return out


def heave_added_mass_infinite(sec, rho: float) -> float:
    """The Lewis section's exact infinite-frequency heave added mass, a33(∞) = (ρπ/2)·M²·[(1 + a1)² + 3a3²]
    per unit length [kg/m] (the double-body problem): the oracle of the 2-D panel method."""
    return 0.5 * rho * math.pi * sec.M ** 2 * ((1.0 + sec.a1) ** 2 + 3.0 * sec.a3 ** 2)


def to_toml(d: dict) -> str:
    """A scenario mapping written back as TOML (tables, arrays of tables, numbers, strings, lists)."""
    from collsim.template import toml_value as val

    lines: list[str] = []

    def table(prefix, t):
        subs = []
        for k, v in t.items():
            if isinstance(v, dict):
                subs.append((k, v, False))
            elif isinstance(v, list) and v and all(isinstance(x, dict) for x in v):
                subs.append((k, v, True))
            else:
                lines.append(f"{k} = {val(v)}")
        for k, v, many in subs:
            name = f"{prefix}.{k}" if prefix else k
            for item in (v if many else [v]):
                lines.append("")
                lines.append(f"[[{name}]]" if many else f"[{name}]")
                table(name, item)

    table("", d)
    return "\n".join(lines) + "\n"
