"""The packing boundary: the only place where model objects become arrays.

``pack_ship(ship, scenario)`` → one float64 row of the ship table (layout ``SH_*``);
``pack_case(scenario)`` → one float64 row of the case table (layout ``CP_*``);
``pack_batch(scenarios)`` → the arrays ``simulate_batch`` takes, with each *distinct* ship packed
once (keyed by a canonical hash of everything its row depends on) and referenced by index::

    scenarios ──► ship_table[n_ships, N_SHIP]   (deduplicated)
              ──► ship_a[n], ship_b[n]          (row indices)
              ──► case_table[n, N_CASE]
              ──► osc_table[n_osc, N_OSC]       (sloshing oscillators of the distinct ships)
              ──► bow_table[n]                  (front tables of the distinct table bows, BT_*)
"""
from __future__ import annotations

import hashlib
import json
import math
from dataclasses import dataclass

import numpy as np

from . import sides
from .bows import first_contact, force_law, front_table, table_rows
from .errors import ScenarioError, grouped_failures
from .decoupled import decoupled_damage, minorsky
from .checks import (check_bending_step, check_liquid_inertia, check_sloshing_step, check_stability,
                     girder_mass_per_length)
from .hydro import generalised_mass, hoerner_cd
from .hydro.added_mass import rigid_body_mass
from .hydro.memory import retardation_fits, retardation_tables
from .hydro.strip import hull_hydro
from .hydro.beam import natural_frequency
from .hydro.sloshing import sloshing_modes
from .kernels import layout as L
from .model import Scenario, Ship
from .model._fields import to_mapping



def ship_key(ship: Ship, scenario: Scenario) -> str:
    """Canonical hash of what a ship's packed rows depend on (ship, environment, solver switches)."""
    sol = scenario.solver
    blob = json.dumps({"ship": to_mapping(ship), "env": to_mapping(scenario.environment),
                       "radiation": sol.radiation, "sloshing": sol.sloshing, "hull_bending": sol.hull_bending,
                       # the memory tables are sampled at the time step, up to the duration
                       "memory_grid": ([scenario.time_step, scenario.max_duration, sol.memory_method,
                                        sol.hull_coefficients]
                                       if sol.radiation == "memory" else None)},
                      sort_keys=True)
    return hashlib.sha256(blob.encode()).hexdigest()


def sloshing_oscillators(ship: Ship, scenario: Scenario) -> np.ndarray:
    """Oscillator rows (layout OS_*) of a ship's partially filled tanks, tank × direction × mode.

    Empty and full tanks, and every tank when ``solver.sloshing = false``, have none: their liquid
    is a rigid part of the ship's mass.
    """
    rows = []
    if not scenario.solver.sloshing:
        return np.zeros((0, L.N_OSC))
    rho, g = scenario.environment.water_density, scenario.environment.gravity
    for it, tank in enumerate(ship.tanks):
        if not 0.0 < tank.filling < 1.0:
            continue
        (x, y, z), (lx, by, hz) = tank.center, tank.size
        depth = tank.filling * hz
        for direction, length in ((0, lx), (1, by)):
            for mode in sloshing_modes(length, depth, tank.water_mass(rho), tank.modes, g):
                r = np.zeros(L.N_OSC)
                r[L.OS_DIR] = direction
                r[L.OS_X], r[L.OS_Y], r[L.OS_Z] = x, y, ship.z_body(z)
                r[L.OS_MASS] = mode.mass
                r[L.OS_OMEGA] = mode.omega
                r[L.OS_ZETA] = tank.damping_ratio
                r[L.OS_WALL] = mode.wall_factor
                r[L.OS_FREEBOARD] = hz - depth
                r[L.OS_GROUP] = 2 * it + direction
                rows.append(r)
    return np.array(rows).reshape(len(rows), L.N_OSC)


def oscillator_mass(osc: np.ndarray) -> np.ndarray:
    """Σ m_n J Jᵀ, J = (e_d, r × e_d): the share of the frozen liquid's 6×6 rigid-body mass that the
    oscillating masses take with them (translation along e_d and the moments of that motion about the
    COG), to be taken out of the ship's generalised mass (``collsim.kernels.complementary``)."""
    out = np.zeros((6, 6))
    for r in osc:
        x, y, z = r[L.OS_X], r[L.OS_Y], r[L.OS_Z]
        j = (np.array([1.0, 0.0, 0.0, 0.0, z, -y]) if r[L.OS_DIR] < 0.5
             else np.array([0.0, 1.0, 0.0, -z, 0.0, x]))
        out += r[L.OS_MASS] * np.outer(j, j)
    return out


def pack_ship(ship: Ship, scenario: Scenario, osc: np.ndarray | None = None) -> np.ndarray:
    """One row of the ship table.  Raises ScenarioError for an unstable ship (GM ≤ 0).

    ``osc``: the ship's sloshing oscillators (:func:`sloshing_oscillators`); their masses are taken
    out of the ship's mass matrix with their translational and rotational share
    (:func:`oscillator_mass`): they are separate degrees of freedom.
    """
    env = scenario.environment
    hs = check_stability(ship, env)
    row = np.zeros(L.N_SHIP)
    hh = None
    if scenario.solver.radiation == "memory":
        hh = hull_hydro(ship, env.water_density, env.gravity, method=scenario.solver.hull_coefficients)
    row[L.SH_L] = ship.length
    row[L.SH_B] = ship.breadth
    row[L.SH_D] = ship.depth
    row[L.SH_T] = ship.draught
    row[L.SH_KG] = ship.kg
    row[L.SH_LCG] = ship.lcg
    row[L.SH_MASS] = ship.mass
    if hh is not None:                                  # A∞ of strip theory on the mass side
        m = rigid_body_mass(ship) + hh.A_inf
    else:
        m = generalised_mass(ship, scenario.solver.radiation)
    if osc is not None and len(osc):
        check_liquid_inertia(ship, osc)
        m = m - oscillator_mass(osc)
    row[L.SH_M:L.SH_M + 36] = m.ravel()
    row[L.SH_MINV:L.SH_MINV + 36] = np.linalg.inv(m).ravel()
    row[L.SH_C33] = hs.c33
    row[L.SH_C35] = hs.c35
    row[L.SH_C44] = hs.c44
    row[L.SH_C55] = hs.c55
    row[L.SH_WETTED] = hs.wetted_surface
    row[L.SH_CD] = ship.drag_coefficient if ship.drag_coefficient is not None else hoerner_cd(ship.breadth,
                                                                                              ship.draught)
    row[L.SH_X_AFT] = -0.5 * ship.length - ship.lcg
    row[L.SH_X_FWD] = 0.5 * ship.length - ship.lcg
    if ship.bow is not None and ship.bow.shape == "paraboloid":
        bow = ship.bow
        row[L.SH_BOW_SHAPE] = L.BOW_PARABOLOID
        row[L.SH_BOW_A], row[L.SH_BOW_B], row[L.SH_BOW_C] = bow.a, bow.b, bow.c
        row[L.SH_BOW_LEN] = bow.length
        row[L.SH_TIP_X] = bow.tip[0]
        row[L.SH_TIP_Z] = ship.z_body(bow.tip[1])
    elif ship.bow is not None:                          # a front table (SH_BOW_TAB set by pack_batch)
        tab = front_table(ship)
        row[L.SH_BOW_SHAPE] = L.BOW_TABLE
        row[L.SH_TIP_X], row[L.SH_TIP_Z] = tab.tip
    if ship.hull_girder is not None and scenario.solver.hull_bending:
        mu = girder_mass_per_length(ship, scenario)
        om = natural_frequency(ship.hull_girder.flexural_rigidity, mu, ship.length)
        row[L.SH_BEAM_ON] = 1.0
        row[L.SH_BEAM_OMEGA] = om
        row[L.SH_BEAM_ZETA] = ship.hull_girder.damping_ratio
        row[L.SH_BEAM_MSTAR] = mu * ship.length
        row[L.SH_BEAM_X0] = ship.lcg + 0.5 * ship.length
        row[L.SH_BEAM_L] = ship.length
    return row


def memory_blocks(ship: Ship, scenario: Scenario) -> np.ndarray:
    """State-space memory blocks (layout SS_*) of the ship's retardation functions: each fitted K_ij
    (``collsim.hydro.memory.retardation_fits``, memoised per hull) as its real 1- and 2-state blocks,
    a coupling once per input direction (i ← j and j ← i)."""
    rows = []
    for (i, j), fit in retardation_fits(ship, scenario).items():
        r = 0
        while r < len(fit.B):
            size = 2 if (r + 1 < len(fit.B) and fit.A[r, r + 1] != 0.0) else 1
            for out_dof, in_dof in ({(i, j), (j, i)}):
                blk = np.zeros(L.N_SS)
                blk[L.SS_OUT], blk[L.SS_IN], blk[L.SS_SIZE] = out_dof, in_dof, size
                if size == 2:
                    blk[L.SS_A:L.SS_A + 4] = fit.A[r:r + 2, r:r + 2].ravel()
                    blk[L.SS_B:L.SS_B + 2] = fit.B[r:r + 2]
                    blk[L.SS_C:L.SS_C + 2] = fit.C[r:r + 2]
                else:
                    blk[L.SS_A] = fit.A[r, r]
                    blk[L.SS_B] = fit.B[r]
                    blk[L.SS_C] = fit.C[r]
                rows.append(blk)
            r += size
    return np.array(rows).reshape(len(rows), L.N_SS)


def check_time_step(ship: Ship, row: np.ndarray, osc: np.ndarray, scenario: Scenario) -> None:
    """The fixed step must resolve the ship's sloshing and bending modes (``collsim.checks``)."""
    check_sloshing_step(ship, osc, scenario.time_step)
    if row[L.SH_BEAM_ON] > 0.5:
        check_bending_step(ship, row[L.SH_BEAM_OMEGA], scenario.time_step)


def n_steps(scenario: Scenario) -> int:
    return int(math.ceil(scenario.max_duration / scenario.time_step - 1e-9))


def pack_case(scenario: Scenario) -> np.ndarray:
    """One row of the case table."""
    c, s, env, sol = scenario.collision, scenario.struck.side, scenario.environment, scenario.solver
    row = np.zeros(L.N_CASE)
    row[L.CP_SPEED] = c.speed
    row[L.CP_ANGLE] = math.radians(c.angle)
    row[L.CP_X_CONTACT] = c.eccentricity * scenario.struck.length - scenario.struck.lcg
    row[L.CP_STRUCK_SPEED] = c.struck_speed
    row[L.CP_DT] = scenario.time_step
    row[L.CP_N_STEPS] = n_steps(scenario)
    row[L.CP_RHO] = env.water_density
    row[L.CP_NU] = env.kinematic_viscosity
    row[L.CP_G] = env.gravity
    pack_side(scenario, row)
    row[L.CP_MU] = s.friction_coefficient
    row[L.CP_SPRINGBACK] = s.springback
    row[L.CP_DRAG] = float(sol.drag)
    row[L.CP_RESTORING] = float(sol.restoring)
    row[L.CP_STAGE_CONTACT] = float(sol.contact_update == "stage")
    row[L.CP_MIDPOINT_CONTACT] = float(sol.contact_update == "midpoint")
    row[L.CP_OUTPUT_INTERVAL] = sol.output_interval
    row[L.CP_N_ELEMENTS] = sol.contact_elements
    row[L.CP_SLIDE] = sol.contact_slide * scenario.struck.length
    row[L.CP_ROLL_LIMIT] = math.radians(sol.roll_limit)
    row[L.CP_END_DWELL] = sol.end_dwell * scenario.contact_period
    row[L.CP_COLUMN_SKIP] = 1.0
    if scenario.striking.bow.shape != "paraboloid":
        pack_table_bow_case(scenario, row)
    else:
        pack_paraboloid_grid(scenario, row)
    if sol.contact_cell is not None:
        row[L.CP_GRID_DU], row[L.CP_GRID_DW] = sol.contact_cell
    return row


def pack_side(scenario: Scenario, row: np.ndarray) -> None:
    """The side model's case slots (``Side.structure`` at the case's normal speed): σ_c (another side:
    its largest layer pressure, the reference the kernel's tractions are fractions of), the layers'
    inner depths, pressures, residual pressures, member types and platings, the breach depths of the
    platings (+inf where there is none), and a double hull's webs and stringers."""
    side = scenario.struck.side
    st = side.structure(scenario.normal_speed)
    row[L.CP_SIGMA] = st.reference_pressure
    outer, inner = st.breach_depths
    row[L.CP_BREACH_OUTER] = outer if outer is not None else math.inf
    row[L.CP_BREACH_INNER] = inner if inner is not None else math.inf
    if side.model == "homogeneous":
        return
    row[L.CP_LAYERS] = len(st.layers)
    for k, (_, end, p, residual, member, plating) in enumerate(st.layers):
        row[L.CP_LAYER_END + k] = end
        row[L.CP_LAYER_P + k] = p
        row[L.CP_LAYER_RESIDUAL + k] = residual
        row[L.CP_LAYER_MEMBER + k] = member
        row[L.CP_LAYER_PLATING + k] = plating
    if st.members is not None:
        (row[L.CP_WEB_Q], row[L.CP_WEB_X], row[L.CP_WEB_S], row[L.CP_STR_Q], row[L.CP_STR_Z], row[L.CP_STR_S],
         row[L.CP_MEMBER_W]) = st.members


#: crush-grid floor for table bows: cells at least this fraction of the table's width and height
GRID_FLOOR = 1.0 / 240.0
#: at most this many crush-grid cells per case (the cells grow to stay within it)
GRID_MAX_CELLS = 2_000_000


def expected_axial_advance(scenario: Scenario) -> float:
    """How far along its axis the paraboloid is expected to advance into the side [m]: 1.25 × the decoupled
    penetration (Minorsky's normal energy on the paraboloid's closed-form force law, a layered side's
    pressures over depth included) over sin β, at most the bulb's usable length."""
    bow = scenario.striking.bow
    sb = abs(math.sin(math.radians(scenario.collision.angle)))
    depth, _ = decoupled_damage(scenario, minorsky(scenario))
    if not depth > 0.0 or sb <= 0.0:
        return bow.length
    return min(1.25 * depth / sb, bow.length)


def pack_paraboloid_grid(scenario: Scenario, row: np.ndarray) -> None:
    """The paraboloid's crush-grid cells, sized from the contact patch the case develops: the cut of the
    side plane at the expected axial advance s (:func:`expected_axial_advance`) projects on the grid plane
    as the bulb's section of half axes a·√(s/c), b·√(s/c); ``contact_elements`` cells across its width
    and its height, at least 1/240 of the bulb's section at its usable length, and grown to keep the
    grid (the whole section plus the sliding allowance, ``collsim.kernels.case.grid_geometry``) within
    GRID_MAX_CELLS (docs/model.md §4 "Resolution")."""
    bow, sol = scenario.striking.bow, scenario.solver
    rr = math.sqrt(bow.length / bow.c)
    r = max(math.sqrt(expected_axial_advance(scenario) / bow.c), GRID_FLOOR * rr)
    du = 2.0 * bow.a * r / sol.contact_elements
    dw = 2.0 * bow.b * r / sol.contact_elements
    beta = math.radians(scenario.collision.angle)
    half_u = (1.2 * bow.a * rr + row[L.CP_SLIDE] * max(abs(math.sin(beta)), 0.3)
              + 0.2 * bow.length * abs(math.cos(beta)))
    half_w = 1.3 * bow.b * rr
    grow = math.sqrt(max(4.0 * half_u * half_w / (du * dw) / GRID_MAX_CELLS, 1.0))
    row[L.CP_GRID_DU], row[L.CP_GRID_DW] = du * grow, dw * grow


def pack_table_bow_case(scenario: Scenario, row: np.ndarray) -> None:
    """The case slots of a table bow: the first-contact point at the case's angle, and the crush grid
    sized from the contact patch the case develops — ``contact_elements`` cells across the width and
    the height of the front's cut at 1.25 × the decoupled penetration (Minorsky's normal energy with
    the front's own force law, ``collsim.bows.ForceLaw``), at least 1/240 of the table's extents —
    and extending over the whole table plus the sliding allowance (docs/model.md §4)."""
    a, col, sol = scenario.striking, scenario.collision, scenario.solver
    tab = front_table(a)
    fx, fy, _, glancing = first_contact(a, col.angle)
    row[L.CP_FC_X], row[L.CP_FC_Y], row[L.CP_GLANCING] = fx, fy, float(glancing)
    law = force_law(a, col.angle)
    side = scenario.struck.side
    if side.model == "homogeneous":
        delta = law.depth_for(minorsky(scenario) / side.crushing_strength)
    else:
        delta = sides.depth_for(side, law.work, minorsky(scenario), scenario.normal_speed)
    width, height = law.extent(min(1.25 * delta, law.described_depth) if delta > 0 else law.described_depth)
    sb = math.sin(math.radians(col.angle))
    full_w, full_h = 2.0 * tab.y_max, tab.z_max - tab.z0
    du = max(width * sb, GRID_FLOOR * full_w) / sol.contact_elements
    dw = max(height, GRID_FLOOR * full_h) / sol.contact_elements
    half_u = 1.1 * tab.y_max + row[L.CP_SLIDE] * max(abs(sb), 0.3) + 0.2 * float(tab.F.max()) * abs(
        math.cos(math.radians(col.angle)))
    half_w = 0.6 * full_h
    grow = math.sqrt(max(4.0 * half_u * half_w / (du * dw) / GRID_MAX_CELLS, 1.0))
    row[L.CP_GRID_DU], row[L.CP_GRID_DW] = du * grow, dw * grow
    row[L.CP_GRID_HU], row[L.CP_GRID_HW] = half_u, half_w
    row[L.CP_GRID_ZA] = 0.5 * (tab.z0 + tab.z_max)


@dataclass(frozen=True)
class Packed:
    ship_table: np.ndarray
    ship_a: np.ndarray
    ship_b: np.ndarray
    case_table: np.ndarray
    osc_table: np.ndarray
    mem_table: np.ndarray
    ss_table: np.ndarray
    bow_table: np.ndarray

    @property
    def n_cases(self) -> int:
        return self.case_table.shape[0]

    def kernel_args(self, start: int = 0, stop: int | None = None) -> tuple:
        """The batch kernel's array arguments for cases start:stop, in its order: (ship_table, ship_a,
        ship_b, case_table, osc_table, mem_table, ss_table, bow_table) — ``run_chunk(*packed.kernel_args())``."""
        sl = slice(start, stop)
        return (self.ship_table, self.ship_a[sl], self.ship_b[sl], np.ascontiguousarray(self.case_table[sl]),
                self.osc_table, self.mem_table, self.ss_table, self.bow_table)


def pack_batch(scenarios, labels=None) -> Packed:
    """Pack many scenarios; each distinct ship is precomputed once.  A case that fails a check only
    packing finds (``labels``: a DataFrame of the cases' swept values indexed by case id, read for the
    message only) does
    not stop the others from being checked: all failures are raised together, grouped by rule."""
    rows: list[np.ndarray] = []
    oscs: list[np.ndarray] = []
    mems: list[np.ndarray] = []
    sss: list[np.ndarray] = []
    bws: list[np.ndarray] = []
    n_osc = 0
    index: dict[str, int] = {}
    ia, ib, cases = [], [], []

    keys: dict[tuple, str] = {}
    stepped: set[tuple[int, float]] = set()

    def ship_row(ship, scn):
        nonlocal n_osc
        sol = scn.solver
        ident = (id(ship), id(scn.environment), sol.radiation, sol.sloshing, sol.hull_bending)
        k = keys.get(ident)
        if k is None:                       # equal ships are often the same (shared) object
            k = keys[ident] = ship_key(ship, scn)
        if k not in index:
            osc = sloshing_oscillators(ship, scn)
            row = pack_ship(ship, scn, osc)
            row[L.SH_OSC_START] = n_osc
            row[L.SH_OSC_COUNT] = len(osc)
            n_osc += len(osc)
            oscs.append(osc)
            if scn.solver.radiation == "memory" and scn.solver.memory_method == "convolution":
                tab = retardation_tables(ship, scn)
                row[L.SH_MEM_START] = sum(len(t_) for t_ in mems)
                row[L.SH_MEM_N] = tab.shape[1]
                mems.append(tab)
            elif scn.solver.radiation == "memory":
                blocks = memory_blocks(ship, scn)
                row[L.SH_SS_START] = sum(len(b_) for b_ in sss)
                row[L.SH_SS_COUNT] = len(blocks)
                row[L.SH_SS_STATES] = blocks[:, L.SS_SIZE].sum() if len(blocks) else 0
                sss.append(blocks)
            if row[L.SH_BOW_SHAPE] == L.BOW_TABLE:
                row[L.SH_BOW_TAB] = sum(len(b_) for b_ in bws)
                bws.append(table_rows(front_table(ship)))
            index[k] = len(rows)
            rows.append(row)
        i = index[k]
        if (i, scn.time_step) not in stepped:     # the cases of a sweep mostly share their ships and step
            check_time_step(ship, rows[i], oscs[i], scn)
            stepped.add((i, scn.time_step))
        return i

    failures: dict[tuple, list] = {}
    for n, scn in enumerate(scenarios):
        try:
            a, b, c = ship_row(scn.striking, scn), ship_row(scn.struck, scn), pack_case(scn)
        except ScenarioError as exc:
            if len(scenarios) == 1:
                raise
            case, label = (labels.index[n], labels.iloc[n].to_dict()) if labels is not None else (n, {})
            failures.setdefault((exc.key, exc.rule, exc.allowed), []).append((case, label))
            continue
        ia.append(a)
        ib.append(b)
        cases.append(c)
    if failures:
        raise grouped_failures(failures, len(scenarios))
    return Packed(ship_table=np.ascontiguousarray(np.array(rows).reshape(len(rows), L.N_SHIP)),
                  ship_a=np.array(ia, dtype=np.int64), ship_b=np.array(ib, dtype=np.int64),
                  case_table=np.ascontiguousarray(np.array(cases).reshape(len(cases), L.N_CASE)),
                  osc_table=np.ascontiguousarray(np.concatenate(oscs) if oscs else np.zeros((0, L.N_OSC))),
                  mem_table=_stack_tables(mems),
                  ss_table=np.ascontiguousarray(np.concatenate(sss) if sss else np.zeros((0, L.N_SS))),
                  bow_table=np.ascontiguousarray(np.concatenate(bws) if bws else np.zeros(0)))


def _stack_tables(mems: list[np.ndarray]) -> np.ndarray:
    """Stack the ships' retardation tables into one 2-D array, padding the rows with zeros."""
    if not mems:
        return np.zeros((0, 1))
    width = max(t.shape[1] for t in mems)
    out = np.zeros((sum(t.shape[0] for t in mems), width))
    r = 0
    for t in mems:
        out[r:r + t.shape[0], :t.shape[1]] = t
        r += t.shape[0]
    return out
