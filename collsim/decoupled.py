"""Decoupled reference models (docs/model.md §9): Minorsky (1959) and Zhang (1999) / Pedersen & Zhang (1998).

Both treat the collision as an instantaneous impact at one point and give the energy that the
deformation must absorb; they know nothing of the force history or the motions during contact.

Zhang, planar impact mechanics in vector form
----------------------------------------------
Each ship moves in surge, sway and yaw with the constant added-mass coefficients of the scenario:
masses m(1 + a11), m(1 + a22) along its own axes and yaw inertia m k_zz²(1 + a66).  For an impulse
I on A at the contact point (and −I on B) the relative velocity of the contact points changes by
Δv = W·I, W = W_A + W_B, W_i = R_i diag(1/m_x, 1/m_y) R_iᵀ + r_i⊥ r_i⊥ᵀ / I_z, r⊥ = (−r_y, r_x)
(docs/references.md: this avoids the sign slips of the scalar formulas).  With n the side's outward
normal (towards A), t along the side, v0 the initial relative velocity and e the restitution:

- *sticking*: the contact points end with no tangential and −e·v0_n normal relative velocity:
  I = W⁻¹(v1 − v0); the friction needed is μ0 = |I_t/I_n| (the critical friction ratio);
- if μ ≥ μ0 the ships stick; otherwise they *slide* throughout, the friction impulse acting the way
  the sticking impulse's tangential part does (against the sliding): I = I_n(n + μ·sgn(I_t,stick)·t),
  I_n from the normal condition;
- the energy absorbed is E = −½ Iᵀ(v0 + v1) (the work of the contact impulse), split into the
  normal part −½ I_n n·(v0 + v1) and the tangential part −½ I_t t·(v0 + v1).

The contact point: on B at the scenario's eccentricity on its port side, on A at the bulb point
that touches the side first (the tip at β = 90°; the coupled kernel starts from the same point).

Minorsky
--------
One degree of freedom along the side's normal: E = ½·m_A′m_B′/(m_A′ + m_B′)·v_n², v_n = v·sin β,
with A's mass along that normal m_A′ = [sin²β/(m_A(1 + a11)) + cos²β/(m_A(1 + a22))]⁻¹ (its surge and
sway masses combined: the normal makes the angle 90° − β with A's axis) and m_B′ = m_B(1 + a22) —
the constant added masses of the scenario.

Decoupled damage: the normal energy crushes the side with the bow's own force law.  Paraboloid:
F = k_β·δ, k_β = πσ_c ab/(c sin²β), so δ = sqrt(2 E_n/k_β); the damage length is the length of the
bulb's cut through the side at that depth along B's x, 2a·sqrt(δ/(c sin β))/sin β.  Other shapes:
F(δ) = σ_c·A_cut(δ) from the cut of the side plane through the front, W(δ) = ∫F dδ = E_n solved for
δ, the length of that cut along B's x (``collsim.bows``).  A layered side: the same with the
layers' pressures over depth, E(δ) = Σ p_k [W(δ − d0_k) − W(δ − d1_k)] (``collsim.sides``).  No sliding: the decoupled path is a
straight indentation — deeper and shorter than the coupled one, as the thesis finds.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from . import sides
from .bows import first_contact, force_law
from .kernels import layout as L
from .kernels.case import first_contact_xy

@dataclass(frozen=True)
class ZhangResult:
    energy: float            # J, with the scenario's μ (stick or slide as decided)
    normal: float            # J, normal part
    tangential: float        # J, tangential part
    sticking: bool
    critical_friction: float  # μ0: friction ratio sticking needs
    energy_sticking: float   # J, if the ships stuck (any μ)
    energy_sliding: float    # J, if they slid throughout with the scenario's μ (= sticking for μ >= μ0)
    impulse: tuple           # (I_t, I_n) on A, N s


def _planar(ship):
    m = ship.mass
    a = ship.added_mass
    return m * (1 + a[0]), m * (1 + a[1]), m * ship.gyradius[2] ** 2 * (1 + a[5])


def first_contact_point(ship, beta_rad):
    """The bow point (A frame x, y) that touches a side at angle β first: the coupled kernel's
    starting point (``collsim.kernels.case.first_contact_xy``, ``collsim.bows.first_contact``)."""
    bow = ship.bow
    if bow.shape != "paraboloid":
        return first_contact(ship, math.degrees(beta_rad))[:2]
    # the kernel's own formula run as Python: a call through the JIT dispatcher costs more than it
    return first_contact_xy.py_func(bow.a, bow.c, bow.length, bow.tip[0], beta_rad)


def _impact_parameters(scenarios) -> np.ndarray:
    """Per case: A's and B's planar masses (m_x, m_y, I_z), β, A's contact point (A frame), B's
    contact point from its COG, the speeds and μ — the inputs of the impact, one row a case."""
    planar: dict[int, tuple] = {}                  # the cases of a sweep share their ships (held by the list)
    rows = []
    for scn in scenarios:
        a, b, col = scn.striking, scn.struck, scn.collision
        pa = planar.get(id(a)) or planar.setdefault(id(a), _planar(a))
        pb = planar.get(id(b)) or planar.setdefault(id(b), _planar(b))
        beta = math.radians(col.angle)
        rows.append((*pa, *pb, beta, *first_contact_point(a, beta), col.eccentricity * b.length - b.lcg,
                     0.5 * b.breadth, col.speed, col.struck_speed, b.side.friction_coefficient))
    return np.array(rows, dtype=float).reshape(len(scenarios), 14)


def _mobility(m_x, m_y, i_z, psi, r):
    """W_i = R diag(1/m_x, 1/m_y) Rᵀ + r⊥r⊥ᵀ/I_z, stacked over cases (r inertial, shape (n, 2))."""
    c, s = np.cos(psi), np.sin(psi)
    R = np.stack([np.stack([c, -s], -1), np.stack([s, c], -1)], -2)
    D = np.zeros(R.shape)
    D[:, 0, 0], D[:, 1, 1] = 1.0 / m_x, 1.0 / m_y
    rp = np.stack([-r[:, 1], r[:, 0]], -1)
    return R @ D @ R.transpose(0, 2, 1) + rp[:, :, None] * rp[:, None, :] / i_z[:, None, None]


def impact_geometry(P):
    """Stacked mobility W (n, 2, 2, inertial), initial relative velocity v0 (n, 2), the side's
    normal n and tangent t (B's port side: n outward, towards A) from :func:`_impact_parameters`."""
    mxa, mya, iza, mxb, myb, izb, beta, qx, qy, rbx, rby, v, vb, _ = P.T
    psi_a = -beta
    c, s = np.cos(psi_a), np.sin(psi_a)
    r_a = np.stack([c * qx - s * qy, s * qx + c * qy], -1)   # contact point from A's COG, inertial
    W = _mobility(mxa, mya, iza, psi_a, r_a) + _mobility(mxb, myb, izb, np.zeros_like(beta),
                                                         np.stack([rbx, rby], -1))
    v0 = np.stack([v * c - vb, v * s], -1)                   # no initial yaw rates
    return W, v0, np.array([0.0, 1.0]), np.array([1.0, 0.0])


def _zhang_stacked(P, restitution: float, mu=None) -> dict[str, np.ndarray]:
    """Zhang's impact for every row of P at once (the module docstring's formulas, one source)."""
    mu = P[:, 13] if mu is None else np.broadcast_to(np.asarray(mu, float), P[:, 13].shape)
    W, v0, n, t = impact_geometry(P)
    vn0 = v0 @ n
    v1_stick = (-restitution * vn0)[:, None] * n
    I_stick = np.linalg.solve(W, (v1_stick - v0)[:, :, None])[:, :, 0]
    it_stick, in_stick = I_stick @ t, I_stick @ n
    mu0 = np.abs(it_stick) / np.maximum(in_stick, 1e-300)
    # sliding: the friction impulse acts the way the sticking impulse's tangential part does (against
    # the initial sliding), at most μ times the normal impulse; none if sticking needs no friction;
    # beyond μ0 sliding is not possible: the cap makes it sticking
    sgn = np.where(np.abs(it_stick) > 1e-12 * np.abs(in_stick), np.sign(it_stick), 0.0)
    d = n + (np.minimum(mu, mu0) * sgn)[:, None] * t
    i_n = -(1.0 + restitution) * vn0 / np.einsum("i,nij,nj->n", n, W, d)
    I_slide = i_n[:, None] * d

    def energy(I):
        vs = 2.0 * v0 + np.einsum("nij,nj->ni", W, I)        # v0 + v1
        return -0.5 * (I @ n) * (vs @ n), -0.5 * (I @ t) * (vs @ t)

    sticking = mu >= mu0
    I = np.where(sticking[:, None], I_stick, I_slide)
    (sn, st), (ln, lt), (en, et) = energy(I_stick), energy(I_slide), energy(I)
    hit = vn0 < 0.0                                          # not approaching: no impact
    z = lambda x: np.where(hit, x, 0.0)                      # noqa: E731
    return {"energy": z(en + et), "normal": z(en), "tangential": z(et), "sticking": sticking | ~hit,
            "critical_friction": z(mu0), "energy_sticking": z(sn + st), "energy_sliding": z(ln + lt),
            "impulse_t": z(I @ t), "impulse_n": z(I @ n)}


def zhang(scenario, mu: float | None = None, restitution: float = 0.0) -> ZhangResult:
    """Energy absorbed in the impact after Zhang (1999); μ defaults to the scenario's side friction."""
    r = {k: v[0] for k, v in _zhang_stacked(_impact_parameters([scenario]), restitution, mu).items()}
    return ZhangResult(energy=float(r["energy"]), normal=float(r["normal"]), tangential=float(r["tangential"]),
                       sticking=bool(r["sticking"]), critical_friction=float(r["critical_friction"]),
                       energy_sticking=float(r["energy_sticking"]), energy_sliding=float(r["energy_sliding"]),
                       impulse=(float(r["impulse_t"]), float(r["impulse_n"])))


def minorsky(scenario) -> float:
    """Minorsky's 1-DOF energy along the side's normal with the scenario's constant added masses [J].

    A's mass along the normal n = (sin β, −cos β) of its own frame combines its surge and sway masses,
    m_n = [sin²β/m_x + cos²β/m_y]⁻¹ (equal to m_x at 90°); B's is its sway mass m_B(1 + a22)."""
    a, b, col = scenario.striking, scenario.struck, scenario.collision
    beta = math.radians(col.angle)
    mx, my = a.mass * (1 + a.added_mass[0]), a.mass * (1 + a.added_mass[1])
    ma = 1.0 / (math.sin(beta) ** 2 / mx + math.cos(beta) ** 2 / my)
    mb = b.mass * (1 + b.added_mass[1])
    vn = col.speed * math.sin(beta)
    return 0.5 * ma * mb / (ma + mb) * vn * vn


def decoupled_damage(scenario, normal_energy: float) -> tuple[float, float]:
    """(penetration depth, damage length) from the normal energy and the bow's own force law [m]: the
    paraboloid's closed form, or the cut areas of a table bow's front (``collsim.bows.ForceLaw``); a
    layered side's pressures over depth (a double hull's webs and stringers smeared over the side, at its
    strain rate) enter through ``collsim.sides.side_work``."""
    bow, side = scenario.striking.bow, scenario.struck.side
    sb = math.sin(math.radians(scenario.collision.angle))
    if bow.shape != "paraboloid":
        law = force_law(scenario.striking, scenario.collision.angle)
        if side.model == "homogeneous":
            depth = law.depth_for(max(normal_energy, 0.0) / side.crushing_strength)
        else:
            depth = sides.depth_for(side, law.work, normal_energy, scenario.normal_speed)
        return depth, law.extent(depth)[0]
    if side.model == "homogeneous":
        depth = math.sqrt(max(2.0 * normal_energy, 0.0) / scenario.oblique_stiffness)
    else:
        slope = sides.paraboloid_area_slope(bow, scenario.collision.angle)
        depth = sides.depth_for(side, lambda s: 0.5 * slope * s * s, normal_energy, scenario.normal_speed)
    length = 2.0 * bow.a * math.sqrt(depth / (bow.c * sb)) / sb
    return depth, length


def zhang_energy_batch(scenarios, restitution: float = 0.0) -> np.ndarray:
    """:func:`zhang` energies of many scenarios at once (one stacked solve over the cases)."""
    return _zhang_stacked(_impact_parameters(scenarios), restitution)["energy"]


def decoupled_columns(scenarios, out: np.ndarray | None = None) -> dict[str, np.ndarray]:
    """The decoupled columns of the energy table for a list of scenarios; with the kernel's result rows
    ``out`` also the energy–volume methods on each case's destroyed steel (:func:`energy_volume`)."""
    cols = {"zhang_energy": zhang_energy_batch(scenarios),
            "minorsky_energy": np.array([minorsky(s) for s in scenarios])}
    ev = np.full((len(scenarios), 3), np.nan)
    if out is not None:
        for i, s in enumerate(scenarios):
            ev[i] = energy_volume(s, out[i])
    cols["destroyed_steel_volume"], cols["minorsky_volume_energy"], cols["pedersen_zhang_energy"] = ev.T
    return cols


#: Minorsky (1959): E = 47.2·R_T + 32.7 [MJ, m³]
MINORSKY_SLOPE, MINORSKY_OFFSET = 47.2e6, 32.7e6


def energy_volume(scenario, row: np.ndarray) -> tuple[float, float, float]:
    """(destroyed steel volume R_T [m³], Minorsky's 47.2·R_T + 32.7 MJ, Pedersen & Zhang's per-member
    Σ 0.77·ε_f·σ0·R1 + Σ 3.5·(t/b)^0.67·σ0·R2 [J]) of a double hull from the coupled run's own
    damage (NaN for other sides): a shell's destroyed plate R1 = t × the area of its hole, its crushed
    layers' volume over their depth (OUT_PLATING_V / δ_r); a web's or stringer's R2 = t × its crushed
    cut area, its energy over its line force.  The folding members use the same mean crushing force
    as the coupled model; the shells are where the two differ.  Minorsky's relation (a fit to
    high-energy collisions) is 0 without destroyed steel."""
    dh = scenario.struck.side.double_hull
    if dh is None:
        return math.nan, math.nan, math.nan
    s0 = dh.flow_stress(scenario.normal_speed)
    q_w, _, _, q_s, _, _, _ = scenario.struck.side.structure(scenario.normal_speed).members
    r1 = [t * row[L.OUT_PLATING_V + i] / dh.rupture_depth(t)
          for i, t in enumerate((dh.outer_shell_thickness, dh.inner_hull_thickness))]
    e_web = row[L.OUT_MEMBER_E + L.MEMBER_TYPES.index("web_frames")]
    e_stringer = row[L.OUT_MEMBER_E + L.MEMBER_TYPES.index("stringers")]
    r_t = sum(r1) + dh.web_thickness * e_web / q_w + dh.stringer_thickness * e_stringer / q_s
    minorsky_e = MINORSKY_SLOPE * r_t + MINORSKY_OFFSET if r_t > 0.0 else 0.0
    # E2 = 3.5·(t/b)^0.67·σ0·R2 with R2 = t·E/q and q = 3.5·(t/b)^0.67·σ0·t is the member's own energy E
    pz = sum(0.77 * dh.rupture_strain_of(t) * s0 * r
             for t, r in zip((dh.outer_shell_thickness, dh.inner_hull_thickness), r1)) + e_web + e_stringer
    return r_t, minorsky_e, pz
