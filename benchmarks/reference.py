"""A reference implementation of one collision case, written the way a competent user would without
collsim: ``scipy.integrate.RK45`` (the same Dormand–Prince tableau) stepped at a fixed step, a NumPy
right-hand side, and a vectorised NumPy contact integration over the same column grid.

It implements the same physics and numerical scheme as collsim's kernel (contact force and drag
evaluated at the predicted mid-step state and held over the step, or at the step's start; restoring
and inertia per stage; crush history, coverage and advancing fractions, the stiction regularisation,
the springback friction relative to the recovering material), so that the comparison is of equals; only dry cases (no tanks, no girder)
with constant or no added mass.  How it is kept honest:

- every per-element operation is a NumPy array operation over the elements of the contact's bounding
  box (no Python loop over elements), the 6×6 algebra uses NumPy's matrix products;
- inputs come from collsim's validated scenario and packing (mass matrices, hydrostatics) and its
  set-up (initial placement, the grid's extents), which is precomputation a user would do once
  anyway; nothing of the kernel is called in the time loop;
- scipy's RK45 is used with ``first_step = max_step = dt`` and tolerances that never reject a step,
  and its first-same-as-last derivative is refreshed after the held forces change (otherwise the
  first stage would use the previous step's forces).
"""
from __future__ import annotations

import math

import numpy as np
from scipy.integrate import RK45

from collsim.kernels import layout as L
from collsim.kernels.case import grid_geometry, initial_state
from collsim.pack import n_steps, pack_batch


def rot(phi, theta, psi):
    cf, sf, ct, st, cp, sp = math.cos(phi), math.sin(phi), math.cos(theta), math.sin(theta), math.cos(psi), math.sin(psi)
    return np.array([[cp * ct, -sp * cf + cp * st * sf, sp * sf + cp * cf * st],
                     [sp * ct, cp * cf + sf * st * sp, -cp * sf + st * sp * cf],
                     [-st, ct * sf, ct * cf]])


GL_X, GL_W = np.polynomial.legendre.leggauss(16)

ROWS = 6


def covered_length(a2, b1, c0, h):
    """Length of {x in [-h, h]: a2 x^2 + b1 x + c0 > 0}, elementwise."""
    lin_r = -c0 / np.where(b1 == 0, 1.0, b1)
    lin = np.where(b1 == 0, np.where(c0 > 0, 2 * h, 0.0),
                   np.where(b1 > 0, np.clip(h - lin_r, 0, 2 * h), np.clip(lin_r + h, 0, 2 * h)))
    disc = b1 * b1 - 4 * a2 * c0
    q = -0.5 * (b1 + np.copysign(np.sqrt(np.maximum(disc, 0.0)), b1))
    qs = np.where(q == 0, 1.0, q)
    r1 = q / np.where(a2 == 0, 1.0, a2)
    r2 = c0 / qs
    lo, hi = np.minimum(r1, r2), np.maximum(r1, r2)
    inside = np.maximum(0.0, np.minimum(hi, h) - np.maximum(lo, -h))
    quad = np.where(a2 < 0, inside, 2 * h - inside)
    flat = np.where(a2 > 0, 2 * h, 0.0)
    quad = np.where((disc <= 0) | (q == 0), flat, quad)
    return np.where(a2 == 0, lin, quad)


def coverage(depth, pu, pw, cuu, cuw, cww, du, dw, eps):
    """Covered fraction of the cells: the face's depth as its quadratic over each cell, exact along the
    direction of larger variation on ROWS rows, exact where the covered part is an ellipse inside the cell."""
    ec = 0.125 * (np.abs(cuu) * du * du + 2 * np.abs(cuw) * du * dw + np.abs(cww) * dw * dw)
    whole = np.abs(depth) >= 0.5 * eps + ec
    det = cuu * cww - cuw * cuw
    dets = np.where(det == 0, 1.0, det)
    xs = (cuw * pw - cww * pu) / dets
    ys = (cuw * pu - cuu * pw) / dets
    dmax = depth + 0.5 * (pu * xs + pw * ys)
    ell = (cuu < 0) & (det > 0)
    rx = np.sqrt(np.maximum(-2 * dmax * cww / dets, 0.0))
    ry = np.sqrt(np.maximum(-2 * dmax * cuu / dets, 0.0))
    ell_in = ell & ((dmax <= 0) | ((np.abs(xs) + rx <= 0.5 * du) & (np.abs(ys) + ry <= 0.5 * dw)))
    ell_cov = np.where(dmax <= 0, 0.0, 2 * np.pi * np.maximum(dmax, 0.0) / np.sqrt(np.abs(dets)) / (du * dw))
    # rows along the direction of larger variation: along w is along u with u and w exchanged
    w = np.abs(pw) * dw + 0.25 * np.abs(cww) * dw * dw > np.abs(pu) * du + 0.25 * np.abs(cuu) * du * du
    pa, pb, caa, cbb = np.where(w, pw, pu), np.where(w, pu, pw), np.where(w, cww, cuu), np.where(w, cuu, cww)
    da, db = np.where(w, dw, du), np.where(w, du, dw)
    tot = np.zeros_like(depth)
    for m in range(ROWS):
        y = (m + 0.5) * (db / ROWS) - 0.5 * db
        tot = tot + covered_length(0.5 * caa, pa + cuw * y, depth + pb * y + 0.5 * cbb * y * y, 0.5 * da)
    return np.where(whole, (depth > 0).astype(float), np.where(ell_in, ell_cov, tot / (ROWS * da)))


class ReferenceCase:
    def __init__(self, scenario):
        if any(s.tanks for s in (scenario.striking, scenario.struck)) or scenario.struck.hull_girder:
            raise ValueError("the reference implementation covers dry cases without hull-girder bending")
        p = pack_batch([scenario])
        self.sa = p.ship_table[p.ship_a[0]]
        self.sb = p.ship_table[p.ship_b[0]]
        self.cp = p.case_table[0]
        self.scn = scenario
        self.M = [r[L.SH_M:L.SH_M + 36].reshape(6, 6) for r in (self.sa, self.sb)]
        self.Minv = [r[L.SH_MINV:L.SH_MINV + 36].reshape(6, 6) for r in (self.sa, self.sb)]
        self.dt = self.cp[L.CP_DT]
        self.n_max = n_steps(scenario)
        self._setup()

    # ------------------------------------------------------------------ set-up
    def _setup(self):
        """The initial state and the crush-history grid from the kernel's own set-up functions (one
        source for the first-contact placement and the grid's extents); the time loop is this file's."""
        sa, sb, cp = self.sa, self.sb, self.cp
        y = np.zeros(L.N_STATE)
        initial_state(sa, sb, cp, y)
        self.y0 = y
        gg = np.zeros(L.N_GRID)
        self.nu, self.nw = grid_geometry(sa, sb, cp, gg)
        self.du, self.dw = gg[L.GG_DU], gg[L.GG_DW]
        self.u0, self.w0 = gg[L.GG_U0], gg[L.GG_W0]
        self.o = gg[L.GG_O:L.GG_O + 3].copy()
        self.d0 = gg[L.GG_D0:L.GG_D0 + 3].copy()
        self.e1 = gg[L.GG_E1:L.GG_E1 + 3].copy()
        self.e2 = gg[L.GG_E2:L.GG_E2 + 3].copy()
        self.N = gg[L.GG_N:L.GG_N + 3].copy()
        self.plane = gg[L.GG_PLANE]
        self.grid = np.full((self.nu, self.nw), -1e300)
        self.z_keel, self.z_deck = gg[L.GG_Z_KEEL], gg[L.GG_Z_DECK]

    # ------------------------------------------------------------------ contact (vectorised)
    def contact(self, y, vreg):
        sa, cp = self.sa, self.cp
        a, b, c, blen = sa[L.SH_BOW_A], sa[L.SH_BOW_B], sa[L.SH_BOW_C], sa[L.SH_BOW_LEN]
        xt, zt = sa[L.SH_TIP_X], sa[L.SH_TIP_Z]
        sigma, mu, sbd = cp[L.CP_SIGMA], cp[L.CP_MU], cp[L.CP_SPRINGBACK]
        RA, RB = rot(*y[3:6]), rot(*y[15:18])
        RBA = RB.T @ RA
        t = RB.T @ (y[0:3] - y[12:15])
        RAB = RBA.T
        Q0, E1, E2, dA, nA, RABt = RAB @ (self.o - t), RAB @ self.e1, RAB @ self.e2, RAB @ self.d0, RAB @ self.N, RAB @ t
        N = self.N
        d_off = N @ t + self.plane
        ne1, ne2, cosa = N @ self.e1, N @ self.e2, N @ self.d0
        depth_o = N @ self.o + self.plane
        VB, OB = RAB @ y[18:21], RAB @ y[21:24]
        U0 = y[6:9] - VB - np.cross(OB, RABt)
        Wr = y[9:12] - OB
        nx, ny, nz = nA
        D0 = nx * xt + nz * zt + d_off
        rho = math.hypot(ny * a, nz * b)
        rrim = math.sqrt(blen / c)
        ncx = nx * c
        rm = min(rho / (2 * ncx), rrim) if ncx > 1e-12 else rrim
        pen = D0 - ncx * rm * rm + rho * rm
        qm = np.array([xt - c * rm * rm, a * rm * (ny * a) / rho if rho > 0 else 0.0,
                       zt + (b * rm * (nz * b) / rho if rho > 0 else 0.0)])
        overrun = (D0 - ncx * rrim * rrim + rho * rrim) > 0
        out = dict(pen=pen, overrun=overrun, grid_out=False, nsum=0.0, qm=qm, nA=nA, RBA=RBA, t=t,
                   FA=np.zeros(6), FB=np.zeros(6), fA=np.zeros(6), fB=np.zeros(6), cA=np.zeros(6), cB=np.zeros(6),
                   vn=float((U0 + np.cross(Wr, qm)) @ nA), fn=0.0, ft=0.0)
        disc0 = rho * rho + 4 * ncx * D0
        rstar = min((rho + math.sqrt(disc0)) / (2 * ncx), rrim) if (ncx > 1e-12 and disc0 > 0) else -1.0
        if rstar > 0:
            du, dw = self.du, self.dw
            sst = c * rstar * rstar
            cen = [RBA @ np.array([xt - sst * k, 0.0, zt]) + t - self.o for k in (0, 1)]
            uc = [self.e1 @ p for p in cen]
            wc = [self.e2 @ p for p in cen]
            hu = rstar * math.hypot(a * (self.e1 @ RBA[:, 1]), b * (self.e1 @ RBA[:, 2]))
            hw = rstar * math.hypot(a * (self.e2 @ RBA[:, 1]), b * (self.e2 @ RBA[:, 2]))
            i0 = int(math.floor((min(uc) - hu - self.u0) / du)) - 1
            i1 = int(math.ceil((max(uc) + hu - self.u0) / du)) + 1
            j0 = int(math.floor((min(wc) - hw - self.w0) / dw)) - 1
            j1 = int(math.ceil((max(wc) + hw - self.w0) / dw)) + 1
            if i0 < 0 or j0 < 0 or i1 > self.nu or j1 > self.nw:
                out["grid_out"] = True
                i0, j0, i1, j1 = max(i0, 0), max(j0, 0), min(i1, self.nu), min(j1, self.nw)
            ii, jj = np.meshgrid(np.arange(i0, i1), np.arange(j0, j1), indexing="ij")
            U = self.u0 + (ii + 0.5) * du
            Wc = self.w0 + (jj + 0.5) * dw
            ia2, ib2 = 1 / (a * a), 1 / (b * b)
            X = Q0[0] + U * E1[0] + Wc * E2[0] - xt
            Y = Q0[1] + U * E1[1] + Wc * E2[1]
            Z = Q0[2] + U * E1[2] + Wc * E2[2] - zt
            alpha = c * (dA[1] ** 2 * ia2 + dA[2] ** 2 * ib2)
            beta_ = dA[0] + 2 * c * (Y * dA[1] * ia2 + Z * dA[2] * ib2)
            gamma = X + c * (Y * Y * ia2 + Z * Z * ib2)
            disc = beta_ ** 2 - 4 * alpha * gamma
            ok = disc > 0
            sq = np.sqrt(np.where(ok, disc, 1.0))
            with np.errstate(divide="ignore", invalid="ignore"):
                s = np.where(beta_ > 0, -2 * gamma / (beta_ + sq), (-beta_ + sq) / (2 * alpha) if alpha > 0 else np.nan)
            ok &= np.isfinite(s)
            qy, qzr, qx = Y + s * dA[1], Z + s * dA[2], X + xt + s * dA[0]
            pz = self.o[2] + U * self.e1[2] + Wc * self.e2[2] + s * self.d0[2]
            ok &= (xt - qx <= blen) & (pz >= self.z_keel) & (pz <= self.z_deck)
            depth = depth_o + U * ne1 + Wc * ne2 + s * cosa
            Gy, Gz = 2 * c * qy * ia2, 2 * c * qzr * ib2
            su = -(E1[0] + Gy * E1[1] + Gz * E1[2]) / sq
            sw = -(E2[0] + Gy * E2[1] + Gz * E2[2]) / sq
            eps = np.abs(ne1 + cosa * su) * du + np.abs(ne2 + cosa * sw) * dw
            h11, h22 = 2 * c * ia2, 2 * c * ib2
            guu = h11 * E1[1] ** 2 + h22 * E1[2] ** 2
            gww = h11 * E2[1] ** 2 + h22 * E2[2] ** 2
            gus = h11 * E1[1] * dA[1] + h22 * E1[2] * dA[2]
            gws = h11 * E2[1] * dA[1] + h22 * E2[2] * dA[2]
            gss = 2 * alpha
            suu = -(guu + 2 * gus * su + gss * su * su) / sq
            sww = -(gww + 2 * gws * sw + gss * sw * sw) / sq
            guw = h11 * E1[1] * E2[1] + h22 * E1[2] * E2[2]
            suw = -(guw + gus * sw + gws * su + gss * su * sw) / sq
            with np.errstate(divide="ignore", invalid="ignore"):
                cov = coverage(depth, ne1 + cosa * su, ne2 + cosa * sw, cosa * suu, cosa * suw, cosa * sww, du, dw,
                               eps)
            sub = self.grid[i0:i1, j0:j1]
            dold = sub.copy()
            upd = ok & (depth > dold)
            sub[upd] = depth[upd]
            gnorm = np.sqrt(1 + Gy * Gy + Gz * Gz)
            n_ = np.stack([1 / gnorm, Gy / gnorm, Gz / gnorm])
            q = np.stack([qx, qy, qzr + zt])
            v = U0[:, None, None] + np.cross(Wr, q, axis=0)
            vn = (v * n_).sum(0)
            vt = v - vn * n_
            qu = E1[:, None, None] + su * dA[:, None, None]
            qw = E2[:, None, None] + sw * dA[:, None, None]
            dvu = (np.cross(Wr, qu, axis=0) * n_).sum(0) + (vt[1] * h11 * qu[1] + vt[2] * h22 * qu[2]) / gnorm
            dvw = (np.cross(Wr, qw, axis=0) * n_).sum(0) + (vt[1] * h11 * qw[1] + vt[2] * h22 * qw[2]) / gnorm
            epsv = np.abs(dvu) * du + np.abs(dvw) * dw
            with np.errstate(divide="ignore", invalid="ignore"):
                adv = np.where(epsv > 0, np.clip(0.5 + vn / epsv, 0, 1), (vn >= 0).astype(float))
            gap = dold - depth
            elastic = np.maximum(0, 1 - np.maximum(gap, 0) / sbd) if sbd > 0 else np.zeros_like(gap)
            dcell = 0.125 * abs(cosa) * (np.abs(suu) * du * du + np.abs(sww) * dw * dw)
            front = (gap <= dcell) & ~((vn > 0) & (gap > 0))     # a face back in its crater: springback only
            live = ok & (cov > 0)
            m_crush = np.where(live & front, cov * adv, 0.0)
            m_el = np.where(live, np.where(front, cov * (1 - adv) * elastic, cov * elastic), 0.0)
            m = m_crush + m_el
            area = du * dw / sq
            pres = sigma * m
            normal = area * np.stack([np.ones_like(Gy), Gy, Gz])
            fn = -pres * normal
            fc = -sigma * m_crush * normal
            smag = gnorm * area
            vtm = np.sqrt((vt * vt).sum(0))
            # springback: the material point recovers along the side's normal nA, v_rel = v − λ nA in
            # the element's plane, λ = (v·n)/(nA·n) (nA·n floored at 0.2)
            lam = vn / np.maximum(np.tensordot(nA, n_, axes=1), 0.2)
            vr = v - lam * nA[:, None, None]
            vr = vr - (vr * n_).sum(0) * n_
            vrm = np.sqrt((vr * vr).sum(0))
            ft = -mu * sigma * smag * (m_crush / np.maximum(vtm, vreg) * vt + m_el / np.maximum(vrm, vreg) * vr)
            f = fn + ft
            out["nsum"] = float((pres * smag).sum())
            F = f.sum((1, 2))
            M = np.cross(q, f, axis=0).sum((1, 2))
            Ff = ft.sum((1, 2))
            Mf = np.cross(q, ft, axis=0).sum((1, 2))
            Fc = fc.sum((1, 2))
            Mc = np.cross(q, fc, axis=0).sum((1, 2))
            out["cA"] = np.concatenate([Fc, Mc])
            out["cB"] = np.concatenate([-RBA @ Fc, -RBA @ (Mc + np.cross(RABt, Fc))])
            out["FA"] = np.concatenate([F, M])
            out["fA"] = np.concatenate([Ff, Mf])
            out["FB"] = np.concatenate([-RBA @ F, -RBA @ (M + np.cross(RABt, F))])
            out["fB"] = np.concatenate([-RBA @ Ff, -RBA @ (Mf + np.cross(RABt, Ff))])
            fb = out["FB"][:3]
            out["fn"] = float(fb @ N)
            out["ft"] = float(np.linalg.norm(fb - (fb @ N) * N))
        return out

    # ------------------------------------------------------------------ forces
    def drag(self, y, o, row):
        rho, nu = self.cp[L.CP_RHO], self.cp[L.CP_NU]
        u, v, r = y[o + 6], y[o + 7], y[o + 11]
        re = max(abs(u) * row[L.SH_L] / nu, 1e5)
        cf = 0.075 / (math.log10(re) - 2) ** 2
        xa, xf = row[L.SH_X_AFT], row[L.SH_X_FWD]
        half, mid = 0.5 * (xf - xa), 0.5 * (xf + xa)
        x = mid + half * GL_X
        vl = v + x * r
        f = vl * np.abs(vl) * GL_W
        k = -0.5 * rho * row[L.SH_T] * row[L.SH_CD] * half
        return np.array([-0.5 * rho * row[L.SH_WETTED] * cf * u * abs(u), k * f.sum(), 0, 0, 0, k * (x * f).sum()])

    @staticmethod
    def restoring(y, o, row, R):
        zeta = y[o + 2] - (row[L.SH_KG] - row[L.SH_T])
        phi, theta = y[o + 3], y[o + 4]
        fz = -(row[L.SH_C33] * zeta - row[L.SH_C35] * theta)
        return np.array([R[2, 0] * fz, R[2, 1] * fz, R[2, 2] * fz, -row[L.SH_C44] * phi,
                         -(-row[L.SH_C35] * zeta + row[L.SH_C55] * theta), 0.0])

    def rhs(self, t, y):
        d = np.zeros_like(y)
        for k, (o, row) in enumerate(((L.ST_A, self.sa), (L.ST_B, self.sb))):
            R = rot(*y[o + 3:o + 6])
            nu = y[o + 6:o + 12]
            rest = self.restoring(y, o, row, R) if self.cp[L.CP_RESTORING] > 0.5 else np.zeros(6)
            w = self.held[k] + self.held_drag[k] + rest
            d[o:o + 3] = R @ nu[:3]
            phi, theta = y[o + 3], y[o + 4]
            p, q, r = nu[3:]
            d[o + 3] = p + (q * math.sin(phi) + r * math.cos(phi)) * math.tan(theta)
            d[o + 4] = q * math.cos(phi) - r * math.sin(phi)
            d[o + 5] = (q * math.sin(phi) + r * math.cos(phi)) / math.cos(theta)
            mom = self.M[k] @ nu
            b = w - np.concatenate([np.cross(nu[3:], mom[:3]), np.cross(nu[3:], mom[3:]) + np.cross(nu[:3], mom[:3])])
            d[o + 6:o + 12] = self.Minv[k] @ b
            d[L.W_CONTACT] -= self.held[k] @ nu
            d[L.W_FRICTION] -= self.held_fric[k] @ nu
            d[L.W_CRUSH] -= self.held_crush[k] @ nu
            d[L.W_DRAG_A + k] = -self.held_drag[k] @ nu
            d[L.W_REST_A + k] = -rest @ nu
        return d

    def ke(self, y):
        return sum(0.5 * y[o + 6:o + 12] @ M @ y[o + 6:o + 12] for o, M in ((L.ST_A, self.M[0]), (L.ST_B, self.M[1])))

    def vreg(self, y, last):
        floor = 1e-9 * max(abs(self.cp[L.CP_SPEED]), 1e-3)
        mu = self.cp[L.CP_MU]
        if last is None or last["nsum"] <= 0 or mu <= 0:
            return floor
        nA, RBA, t, q = last["nA"], last["RBA"], last["t"], last["qm"]
        t1 = np.array([-nA[1], nA[0], 0.0]) if abs(nA[2]) < 0.9 else np.array([0.0, -nA[2], nA[1]])
        t1 /= np.linalg.norm(t1)
        t2 = np.cross(nA, t1)
        rb = RBA @ q + t

        def mob(k, r, d):
            w = self.Minv[k] @ np.concatenate([d, np.cross(r, d)])
            return d @ (w[:3] + np.cross(w[3:], r))

        wt = 0.5 * sum(mob(0, q, d) + mob(1, rb, RBA @ d) for d in (t1, t2))
        return max(mu * last["nsum"] * self.dt * wt, floor)

    # ------------------------------------------------------------------ run
    def run(self):
        y = self.y0.copy()
        self.held = [np.zeros(6), np.zeros(6)]
        self.held_fric = [np.zeros(6), np.zeros(6)]
        self.held_drag = [np.zeros(6), np.zeros(6)]
        self.held_crush = [np.zeros(6), np.zeros(6)]
        solver = RK45(self.rhs, 0.0, y, t_bound=1e9, first_step=self.dt, max_step=self.dt, rtol=1e6, atol=1e6)
        midpoint = self.cp[L.CP_MIDPOINT_CONTACT] > 0.5
        e0 = self.ke(y)
        started, wmax, pen_max, last, status = False, 0.0, -math.inf, None, "max_duration"
        for n in range(self.n_max + 1):
            y = solver.y
            # contact and drag at the predicted midpoint y + ½Δt·f(y) (f with the last held forces)
            ye = y + 0.5 * self.dt * solver.f if midpoint else y
            c = self.contact(ye, self.vreg(ye, last))
            last = c
            self.held = [c["FA"], c["FB"]]
            self.held_fric = [c["fA"], c["fB"]]
            self.held_crush = [c["cA"], c["cB"]]
            if self.cp[L.CP_DRAG] > 0.5:
                self.held_drag = [self.drag(ye, L.ST_A, self.sa), self.drag(ye, L.ST_B, self.sb)]
            in_contact = c["nsum"] > 0
            started |= in_contact
            pen_max = max(pen_max, c["pen"])
            wmax = max(wmax, y[L.W_CONTACT])
            if c["overrun"]:
                status = "bow_overrun"
                break
            if c["grid_out"]:
                status = "contact_grid_exceeded"
                break
            if started and not in_contact and c["vn"] < 0:
                status = "ok"
                break
            if n == self.n_max:
                break
            solver.f = self.rhs(solver.t, solver.y)       # FSAL derivative refreshed for the new held forces
            solver.h_abs = self.dt
            solver.step()
        y = solver.y
        return {"status": status, "deformation_energy": wmax, "plastic_energy": y[L.W_CONTACT],
                "elastic_energy": wmax - y[L.W_CONTACT], "friction_work": y[L.W_FRICTION],
                "crushing_work": y[L.W_CRUSH],
                "max_penetration": max(pen_max, 0.0), "available_energy": e0, "steps": n}
