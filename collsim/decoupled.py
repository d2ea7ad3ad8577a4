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

Decoupled damage: the normal energy crushes the side with the paraboloid's force law
F = k_β·δ, k_β = πσ_c ab/(c sin²β), so δ = sqrt(2 E_n/k_β); the damage length is the length of the
bulb's cut through the side at that depth along B's x, 2a·sqrt(δ/(c sin β))/sin β (no sliding:
the decoupled path is a straight indentation — deeper and shorter than the coupled one, as the
thesis finds).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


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


def _rot(psi):
    c, s = math.cos(psi), math.sin(psi)
    return np.array([[c, -s], [s, c]])


def _planar(ship):
    m = ship.mass
    a = ship.added_mass
    return m * (1 + a[0]), m * (1 + a[1]), m * ship.gyradius[2] ** 2 * (1 + a[5])


def first_contact_point(bow, beta_rad):
    """The bulb point (A frame x, y) that touches a side at angle β first: the coupled kernel's
    starting point (``collsim.kernels.case.first_contact_xy``)."""
    from .kernels.case import first_contact_xy

    return first_contact_xy(bow.a, bow.c, bow.length, bow.tip[0], beta_rad)


def impact_geometry(scenario):
    """Mobility W (inertial 2×2), initial relative velocity v0, normal n and tangent t."""
    a, b, col = scenario.striking, scenario.struck, scenario.collision
    beta = math.radians(col.angle)
    psi_a = -beta
    qx, qy = first_contact_point(a.bow, beta)
    r_a = _rot(psi_a) @ np.array([qx, qy])                 # contact point from A's COG, inertial
    r_b = np.array([col.eccentricity * b.length - b.lcg, 0.5 * b.breadth])
    W = np.zeros((2, 2))
    for (mx, my, iz), R, r in ((_planar(a), _rot(psi_a), r_a), (_planar(b), np.eye(2), r_b)):
        W += R @ np.diag([1 / mx, 1 / my]) @ R.T
        rp = np.array([-r[1], r[0]])
        W += np.outer(rp, rp) / iz
    v_a = col.speed * np.array([math.cos(psi_a), math.sin(psi_a)])
    v_b = np.array([col.struck_speed, 0.0])
    v0 = v_a - v_b                                           # no initial yaw rates
    n = np.array([0.0, 1.0])                                 # B's port side, outward (towards A)
    t = np.array([1.0, 0.0])
    return W, v0, n, t


def zhang(scenario, mu: float | None = None, restitution: float = 0.0) -> ZhangResult:
    """Energy absorbed in the impact after Zhang (1999); μ defaults to the scenario's side friction."""
    mu = scenario.struck.side.friction_coefficient if mu is None else mu
    W, v0, n, t = impact_geometry(scenario)
    vn0 = float(n @ v0)
    if vn0 >= 0.0:                                           # not approaching: no impact
        return ZhangResult(0.0, 0.0, 0.0, True, 0.0, 0.0, 0.0, (0.0, 0.0))

    def energy(I):
        v1 = v0 + W @ I
        e_n = -0.5 * float(n @ I) * float(n @ (v0 + v1))
        e_t = -0.5 * float(t @ I) * float(t @ (v0 + v1))
        return e_n + e_t, e_n, e_t

    v1_stick = -restitution * vn0 * n
    I_stick = np.linalg.solve(W, v1_stick - v0)
    mu0 = abs(float(t @ I_stick)) / max(float(n @ I_stick), 1e-300)
    e_stick = energy(I_stick)
    # sliding: the friction impulse acts the way the sticking impulse's tangential part does (against
    # the initial sliding), at most μ times the normal impulse; none if sticking needs no friction
    it_stick = float(t @ I_stick)
    s = math.copysign(1.0, it_stick) if abs(it_stick) > 1e-12 * abs(float(n @ I_stick)) else 0.0
    d = n + min(mu, mu0) * s * t          # beyond μ0 sliding is not possible: the cap makes it sticking
    I_n = -(1.0 + restitution) * vn0 / float(n @ W @ d)
    I_slide = I_n * d
    e_slide = energy(I_slide)
    sticking = mu >= mu0
    e, en, et = e_stick if sticking else e_slide
    I = I_stick if sticking else I_slide
    return ZhangResult(energy=e, normal=en, tangential=et, sticking=sticking, critical_friction=mu0,
                       energy_sticking=e_stick[0], energy_sliding=e_slide[0],
                       impulse=(float(t @ I), float(n @ I)))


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
    """(penetration depth, damage length) from the normal energy and the paraboloid's force law [m]."""
    bow = scenario.striking.bow
    sb = math.sin(math.radians(scenario.collision.angle))
    k_beta = scenario.oblique_stiffness
    depth = math.sqrt(max(2.0 * normal_energy, 0.0) / k_beta)
    length = 2.0 * bow.a * math.sqrt(depth / (bow.c * sb)) / sb
    return depth, length


def zhang_energy_batch(scenarios, restitution: float = 0.0) -> np.ndarray:
    """:func:`zhang` energies of many scenarios at once (NumPy over cases, the same formulas):
    the sweep's per-case decoupled column without a Python loop over the algebra."""
    n = len(scenarios)
    P = np.empty((n, 14))
    for i, scn in enumerate(scenarios):
        a, b, col = scn.striking, scn.struck, scn.collision
        beta = math.radians(col.angle)
        qx, qy = first_contact_point(a.bow, beta)
        P[i] = (*_planar(a), *_planar(b), beta, qx, qy, col.eccentricity * b.length - b.lcg, 0.5 * b.breadth,
                col.speed, col.struck_speed, scn.struck.side.friction_coefficient)
    mxa, mya, iza, mxb, myb, izb, beta, qx, qy, rbx, rby, v, vb, mu = P.T
    c, s = np.cos(-beta), np.sin(-beta)
    rax, ray = c * qx - s * qy, s * qx + c * qy
    # W = R_A diag(1/mx, 1/my) R_Aᵀ + r⊥r⊥ᵀ/I_z (A) + diag(1/mx, 1/my) + r⊥r⊥ᵀ/I_z (B), r⊥ = (−r_y, r_x)
    wxx = c * c / mxa + s * s / mya + ray * ray / iza + 1 / mxb + rby * rby / izb
    wyy = s * s / mxa + c * c / mya + rax * rax / iza + 1 / myb + rbx * rbx / izb
    wxy = c * s * (1 / mxa - 1 / mya) - ray * rax / iza - rby * rbx / izb
    v0x, v0y = v * c - vb, v * s
    det = wxx * wyy - wxy * wxy
    # sticking: I = W⁻¹(v1 − v0), v1 = (0, −e·v0y)
    dx, dy = -v0x, -restitution * v0y - v0y
    itx = (wyy * dx - wxy * dy) / det
    ity = (-wxy * dx + wxx * dy) / det
    mu0 = np.abs(itx) / np.maximum(ity, 1e-300)
    sgn = np.where(np.abs(itx) > 1e-12 * np.abs(ity), np.sign(itx), 0.0)
    mue = np.minimum(mu, mu0)
    # sliding: I = I_n (μ_e·sgn, 1), I_n = −(1 + e) v0y / (nᵀ W d)
    ndx = mue * sgn
    i_n = -(1 + restitution) * v0y / (wxy * ndx + wyy)
    isx, isy = i_n * ndx, i_n
    stick = mu >= mu0
    ix, iy = np.where(stick, itx, isx), np.where(stick, ity, isy)
    v1x, v1y = v0x + wxx * ix + wxy * iy, v0y + wxy * ix + wyy * iy
    e = -0.5 * (ix * (v0x + v1x) + iy * (v0y + v1y))
    return np.where(v0y < 0.0, e, 0.0)


def decoupled_columns(scenarios) -> dict[str, np.ndarray]:
    """The decoupled columns of the energy table for a list of scenarios."""
    return {"zhang_energy": zhang_energy_batch(scenarios),
            "minorsky_energy": np.array([minorsky(s) for s in scenarios])}
