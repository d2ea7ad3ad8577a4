"""2-D radiation coefficients of a symmetric ship section: a close-fit panel method with the
free-surface Green function (Frank 1967), for sway, heave, roll and the sway–roll coupling.

Coordinates of the section plane: x to the side, y up, the calm free surface y = 0, fluid below.
Time dependence Re{φ·e^{iωt}}, ν = ω²/g, free-surface condition φ_y = ν φ on y = 0.  The wave
source (a unit source at ζ = (ξ, η) radiating outgoing waves)::

    G = ln r − ln r₁ − 2 PV∫0^∞ e^{kY} cos(kX)/(k − ν) dk + 2πi e^{νY} cos(νX)
      = ln r − ln r₁ − 2 Re[e^{νZ} E1(νZ)] + 2π e^{νY} sin(ν|X|) + 2πi e^{νY} cos(νX)

with X = x − ξ, Y = y + η, Z = Y + iX, r = |z − ζ|, r₁ = |z − ζ̄| (the closed form of the principal
value checked against quadrature in the tests).  ν → ∞ gives ln r − ln r₁ (φ = 0 on the free
surface: the infinite-frequency limit, solved with that Green function directly).

Flat panels of constant source strength on the right half of the wetted contour (the left half by
symmetry: heave symmetric, sway and roll antisymmetric); ln r and ln r₁ and their normal derivatives
integrated in closed form, the smooth remainder −2Re[e^{νZ}E1(νZ) + ln(νZ)] and the wave terms by
8-point Gauss quadrature; collocation at panel midpoints, the fluid-side limit of the source
layer's normal derivative being π σ.  Forces on the section per unit length for unit velocity
amplitude: −(iω a + b) = ρ iω ∫ φ n ds, roll about the point O on the centreline at the waterline.

Irregular frequencies.  The plain source method fails in bands around the eigenfrequencies of the
interior problem (Laplace inside the section, φ = 0 on its contour, the free-surface condition on
its waterplane), where a source distribution exists that radiates nothing.  The extended system
removes them: sources on the interior waterplane too (the lid, panels as long as the body's), and
there the condition ∂φ/∂y = 0 — the interior problem becomes a mixed Dirichlet–Neumann one, which
has no eigenvalues, while the exterior problem, and so the answer, is unchanged (the free-surface
Green function of a source on y = 0 satisfies the free-surface condition everywhere else on it).
This is the extended boundary-condition method of Ohmatsu (1975) in the form with a Neumann lid
condition.  Each solution also reports the damping from the energy its source distribution
radiates, an independent check of the pressure integral (the tests hold the two together).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.special import exp1

GX, GW = np.polynomial.legendre.leggauss(8)

#: |w| from which :func:`exp_e1` sums the asymptotic series instead of multiplying e^w by E1(w)
EXP_E1_SERIES = 40.0
#: terms of that series (its truncation error at |w| = 40 is 20!/40^21 ≈ 5e-16 of 1/|w|)
EXP_E1_TERMS = 20


def exp_e1(w: np.ndarray) -> np.ndarray:
    """e^w·E1(w) for complex w with Im w ≥ 0 (scipy's principal E1, on the cut its upper side).

    Deep in the fluid at a high frequency (w = νZ, Re w ≪ 0: a narrow, deep section's lower panels at
    the top of its frequency range) e^w underflows and E1(w) overflows, and their product is NaN
    where it is about 1/w.  From |w| = EXP_E1_SERIES on, the asymptotic series
    Σ (−1)^n n!/w^(n+1) (DLMF 6.12.1, valid for |arg w| < 3π/2; on the cut it leaves out −iπe^w, below
    1e-17 of the sum there) is summed instead, in Horner form in 1/w."""
    w = np.asarray(w, dtype=complex)
    far = np.abs(w) >= EXP_E1_SERIES
    out = np.empty_like(w)
    near = ~far
    out[near] = np.exp(w[near]) * exp1(w[near])
    u = 1.0 / w[far]
    acc = np.ones_like(u)
    for k in range(EXP_E1_TERMS, 0, -1):
        acc = 1.0 - k * u * acc
    out[far] = u * acc
    return out


@dataclass(frozen=True)
class Panels:
    a: np.ndarray        # (N, 2) start points
    b: np.ndarray        # (N, 2) end points
    mid: np.ndarray      # (N, 2) collocation points
    normal: np.ndarray   # (N, 2) unit normal out of the body (into the fluid)
    length: np.ndarray   # (N,)


def panels_from_contour(points: np.ndarray) -> Panels:
    """Panels from a half contour ordered from the keel (x = 0) to the waterline (y = 0)."""
    p = np.asarray(points, dtype=float)
    a, b = p[:-1], p[1:]
    d = b - a
    ln = np.hypot(d[:, 0], d[:, 1])
    t = d / ln[:, None]
    n = np.column_stack([t[:, 1], -t[:, 0]])         # rotate the tangent by −90°: out of the body
    return Panels(a=a, b=b, mid=0.5 * (a + b), normal=n, length=ln)


def _log_panel(px, py, ax, ay, bx, by):
    """∫ ln|P − Q| ds over the straight panel A→B and its gradient with respect to P (closed form).
    Arrays broadcast: P (M, 1), panels (1, N)."""
    dx, dy = bx - ax, by - ay
    L = np.hypot(dx, dy)
    tx, ty = dx / L, dy / L
    rx, ry = px - ax, py - ay
    xi = rx * tx + ry * ty                     # along the panel from A
    eta = -rx * ty + ry * tx                   # normal offset (left of A→B positive)
    u0, u1 = -xi, L - xi
    r0 = u0 * u0 + eta * eta
    r1 = u1 * u1 + eta * eta
    with np.errstate(divide="ignore", invalid="ignore"):
        l0 = np.where(r0 > 0, 0.5 * np.log(r0), 0.0)
        l1 = np.where(r1 > 0, 0.5 * np.log(r1), 0.0)
        th = np.arctan2(eta * (u1 - u0), eta * eta + u0 * u1)     # angle subtended, signed by η
    val = (u1 * l1 - u1) - (u0 * l0 - u0) + eta * th
    # gradient: ∂/∂ξ = l0 − l1 ... in panel coordinates, then rotate back
    g_xi = l0 - l1
    g_eta = th
    gx = g_xi * tx - g_eta * ty
    gy = g_xi * ty + g_eta * tx
    return val, gx, gy


def _with_parity(parts, parity: int):
    """(Φ, D) of a source set with its mirror image of sign ``parity`` from :func:`_source_field`'s parts."""
    phi, dn, phi_m, dn_m = parts
    return phi + parity * phi_m, dn + parity * dn_m


def _source_field(fp, fn, sa, sb, nu: float | None, own: bool = False, surface: bool = False):
    """Potential and normal derivative (each (M, N)) at field points ``fp`` (M, 2) with normals ``fn``
    of unit source strength on the panels ``sa`` → ``sb`` (N, 2), and the same of their mirror
    images in the centreline: (Φ, D, Φ_mirror, D_mirror) — a symmetric mode adds the mirror's, an
    antisymmetric one subtracts it, so one evaluation serves both.  ``own``: the field points are
    those panels' midpoints (the source layer's jump π·n on its own panel); ``surface``: those panels
    lie on the free surface (η = 0) and are their own image, which then makes the same jump."""
    px, py = fp[:, 0][:, None], fp[:, 1][:, None]
    nx, ny = fn[:, 0][:, None], fn[:, 1][:, None]
    out = []
    for mirror in (False, True):
        ax, ay, bx, by = sa[:, 0], sa[:, 1], sb[:, 0], sb[:, 1]
        if mirror:
            ax, bx = -ax, -bx
        ax, ay, bx, by = ax[None, :], ay[None, :], bx[None, :], by[None, :]
        v, gx, gy = _log_panel(px, py, ax, ay, bx, by)                  # ln r
        vi, gxi, gyi = _log_panel(px, py, ax, -ay, bx, -by)             # ln r₁ (image panel)
        if own and not mirror:
            # on its own panel the fluid-side limit of ∇∫ln r ds is π·n (the source layer's jump)
            idx = np.arange(len(sa))
            gx[idx, idx] = math.pi * fn[:, 0]
            gy[idx, idx] = math.pi * fn[:, 1]
            if surface:
                gxi[idx, idx] = math.pi * fn[:, 0]
                gyi[idx, idx] = math.pi * fn[:, 1]
        if nu is None:
            p_ = v - vi
            dgx, dgy = gx - gxi, gy - gyi
        else:
            L = np.hypot(bx - ax, by - ay)
            p_ = v + vi + 2.0 * math.log(nu) * L
            dgx, dgy = gx + gxi, gy + gyi
            for xg, wg in zip(GX, GW):
                s = 0.5 * (xg + 1.0)
                qx, qy = ax + s * (bx - ax), ay + s * (by - ay)
                X, Y = px - qx, py + qy
                # G is even in X: evaluated at |X| (Z = Y + i|X|, off the branch cut of E1 and ln
                # but at X = 0), its x-derivatives odd, hence zero at X = 0 (directly above each
                # other: a vertical side's own points)
                Z = Y + 1j * np.abs(X)
                w = nu * Z
                ew = exp_e1(w)
                # remainder −2Re[e^{w}E1(w) + ln w] and the wave terms 2π e^{νY}(sin ν|X| + i cos νX)
                rem = -2.0 * (ew + np.log(w)).real
                wave = 2.0 * math.pi * np.exp(nu * Y) * (np.sin(nu * np.abs(X)) + 1j * np.cos(nu * X))
                # derivatives: d/dZ[e^{νZ}E1(νZ) + ln(νZ)] = ν e^{νZ}E1(νZ); ∂Z/∂y = 1, ∂Z/∂|X| = i
                dF = nu * ew
                drem_dy = -2.0 * dF.real
                drem_dx = 2.0 * np.sign(X) * dF.imag
                ey = np.exp(nu * Y)
                dwave_dy = nu * wave
                dwave_dx = 2.0 * math.pi * ey * nu * (np.sign(X) * np.cos(nu * X) - 1j * np.sin(nu * X))
                wgt = 0.5 * wg * L
                p_ = p_ + wgt * (rem + wave)
                dgx = dgx + wgt * (drem_dx + dwave_dx)
                dgy = dgy + wgt * (drem_dy + dwave_dy)
        out += [p_ + 0j, dgx * nx + dgy * ny + 0j]
    return tuple(out)


def lid_panels(pan: Panels) -> tuple[np.ndarray, np.ndarray]:
    """Start and end points of the panels on a section's interior waterplane (y = 0, from the
    centreline to the waterline's end), LID_SPACING body panels long on average."""
    half = float(pan.b[-1, 0])
    n = max(2, int(math.ceil(half / (LID_SPACING * float(np.mean(pan.length))))))
    x = np.linspace(0.0, half, n + 1)
    z = np.zeros(n + 1)
    return np.column_stack([x[:-1], z[:-1]]), np.column_stack([x[1:], z[1:]])


#: the lid's panels are this many times the body's mean panel length (measured on four Lewis sections
#: up to 4 × the first irregular frequency: 0.5 changes nothing; 2 and 3 let the pressure and the
#: radiated-energy damping drift apart by 1–18 % and 8–30 % of the peak, against 0.7–1.2 % at 1)
LID_SPACING = 1.0


def _lid_parts(pan: Panels, nu: float):
    """The extended system's pieces (:func:`solve_section` with ``lid``): sources on the body and on
    the interior waterplane (the lid); the body's normal velocity on the body and ∂φ/∂y = 0 on the
    lid's underside.  The interior problem then has a Dirichlet condition on the body and a Neumann
    one on the lid — no eigenvalues, hence no irregular frequencies.  Returns the matrix's parts
    (direct, mirror), the potential on the body's parts, and all source panels."""
    la, lb = lid_panels(pan)
    lmid = 0.5 * (la + lb)
    down = np.column_stack([np.zeros(len(la)), -np.ones(len(la))])
    bb = _source_field(pan.mid, pan.normal, pan.a, pan.b, nu, own=True)
    bl = _source_field(pan.mid, pan.normal, la, lb, nu)
    lb_ = _source_field(lmid, down, pan.a, pan.b, nu)
    ll = _source_field(lmid, down, la, lb, nu, own=True, surface=True)
    mat = [np.block([[bb[k], bl[k]], [lb_[k], ll[k]]]) for k in (1, 3)]
    phi = [np.hstack([bb[k], bl[k]]) for k in (0, 2)]
    return (phi[0], mat[0], phi[1], mat[1]), np.vstack([pan.a, la]), np.vstack([pan.b, lb])


def far_field_damping(pan: Panels, omega: float, mode: str, rho: float = 1025.0, g: float = 9.81,
                      lid: bool = True) -> float:
    """b_kk from the energy radiated to both sides: the amplitude C of the outgoing wave potential
    C·e^{νy − iν|x|} carries ρω|C|²/4 each way, so b = ρω(|C+|² + |C−|²)/2 (independent of the
    near-field pressure integral of :func:`solve_section`: a check of the damping)."""
    return solve_section(pan, omega, rho, g, lid=lid)["far" + mode * 2]


def first_irregular_frequency(breadth: float, draught: float, g: float = 9.81) -> float:
    """ω of the first irregular frequency of a rectangle B × T: ν = k coth(kT), k = π/B."""
    k = math.pi / breadth
    return math.sqrt(g * k / math.tanh(k * draught))


def _far_amplitude(sa: np.ndarray, sb: np.ndarray, sigma: np.ndarray, nu: float, parity: int) -> complex:
    """Amplitude C+ of the outgoing wave potential C·e^{νy − iνx} of sources on the panels sa → sb
    (x → +∞)."""
    c_plus = 0.0 + 0.0j
    for sgn, mirror in ((1.0, False), (float(parity), True)):
        ax, ay, bx, by = sa[:, 0], sa[:, 1], sb[:, 0], sb[:, 1]
        if mirror:
            ax, bx = -ax, -bx
        L = np.hypot(bx - ax, by - ay)
        for xg, wg in zip(GX, GW):
            s = 0.5 * (xg + 1.0)
            qx, qy = ax + s * (bx - ax), ay + s * (by - ay)
            c_plus += sgn * np.sum(sigma * 0.5 * wg * L * np.exp(nu * qy) * np.exp(1j * nu * qx))
    return 2j * math.pi * c_plus


def solve_section(pan: Panels, omega: float | None, rho: float = 1025.0, g: float = 9.81, lid: bool = True):
    """Added mass and damping per unit length at one frequency (None: infinite frequency).

    ``lid`` (the default): the extended system of :func:`_lid_parts` — sources and ∂φ/∂y = 0 on the
    interior waterplane as well — which has no irregular frequencies; without it, the plain source
    method (wrong in bands around the interior problem's eigenfrequencies).  ω = ∞ has none and is
    solved without.

    Also returns ``"far22"``, ``"far33"``, ``"far44"``: the damping from the radiated wave energy
    of the same source distribution (ρω|C+|²), a check of the pressure integral."""
    nu = None if omega is None or not np.isfinite(omega) else omega * omega / g
    x, y = pan.mid[:, 0], pan.mid[:, 1]
    nx, ny = pan.normal[:, 0], pan.normal[:, 1]
    roll_n = x * ny - y * nx
    n = len(pan.length)
    if lid and nu is not None:
        parts, sa, sb = _lid_parts(pan, nu)
    else:
        parts, sa, sb = _source_field(pan.mid, pan.normal, pan.a, pan.b, nu, own=True), pan.a, pan.b
    out = {}
    far = {}
    for parity, modes in ((+1, {"3": ny}), (-1, {"2": nx, "4": roll_n})):
        phi, mat = _with_parity(parts, parity)
        rhs = np.zeros((mat.shape[0], len(modes)), complex)
        rhs[:n] = np.column_stack(list(modes.values()))
        sigmas = np.linalg.solve(mat, rhs)
        solution = {}
        for c, k in enumerate(modes):
            solution[k] = phi @ sigmas[:, c]
            if nu is not None:
                far[k] = rho * omega * abs(_far_amplitude(sa, sb, sigmas[:, c], nu, parity)) ** 2
        for j, nj in modes.items():
            for k in modes:
                integral = 2.0 * np.sum(solution[k] * nj * pan.length)      # both halves
                out[j + k] = integral
    w = 0.0 if nu is None else omega
    res = {}
    for key in ("22", "33", "44", "24"):
        I = out[key]
        res["a" + key] = -rho * I.real
        res["b" + key] = rho * w * I.imag if nu is not None else 0.0
    for k in ("2", "3", "4"):
        res["far" + k * 2] = far.get(k, 0.0)
    return res
