"""The struck side's crushing pressure (docs/model.md §4 "Side models"), read from the case row.

A homogeneous side (CP_LAYERS = 0) crushes at σ_c = CP_SIGMA wherever the bow is below the side
plane; the contact integrator keeps its own closed form for it.  Any other side has CP_LAYERS
layers, layer k filling the depths CP_LAYER_END[k − 1] … CP_LAYER_END[k] (from 0 for the first) at
the pressure CP_LAYER_P[k]; below the last layer nothing resists.  An element whose depth varies
over its cell by ε (its depth range, the same ε the anti-aliased coverage of a homogeneous side
uses) crushes at the mean of p over [d̄ − ε/2, d̄ + ε/2], d̄ its cell-mean depth:

    p̄ = [P(d̄ + ε/2) − P(d̄ − ε/2)] / ε,    P(x) = ∫_0^x p  (0 for x <= 0),

(summed as the layers' overlaps with that range), which for a single layer at σ_c is exactly σ_c ×
the homogeneous coverage clamp(½ + d̄/ε, 0, 1), and is continuous as an element passes from one
layer into the next.  An element springing back does so at the pressure of the layer it was crushed
to.  A layer belongs to a plating (CP_LAYER_PLATING: the outer shell 0, the inner hull 1): once the
penetration reaches the plating's breach depth, all its layers crush at their residual pressure
(blended within the step that crosses the depth: ``rupture_begin``).

A double hull adds its web frames and stringers where they are: a web frame, the plane x = x_k of
B, crushes with the line force q_w [N/m] along its cut through the bow, between the shells (depths
0 … w).  In the integrator each element carries the part of that cut within its own cell: the chord
of the plane's trace across the cell (``cell_chord``), where the element's depth, taken as its
quadratic over the cell, lies within 0 … w — a pressure q_w × that chord's measure / the cell's
section, so that the cells a plane crosses share q_w × its cut's length, the cut ending within a
cell where the depth does (``family_lines``).  The same for the stringers, the planes z = z_k.
"""
import math

from ._jit import jit
from .layout import (GG_ROW_HI, GG_ROW_LO, GR_DEPTH, GR_SECTION, CP_BREACH_INNER, CP_BREACH_OUTER, CP_DT, CP_LAYER_END, CP_LAYER_MEMBER, CP_LAYER_P,
                     CP_LAYER_PLATING, CP_LAYER_RESIDUAL, CP_LAYERS, CP_SIGMA, CP_STR_Q, CP_STR_S,
                     CP_STR_Z, CP_WEB_Q, CP_WEB_S, CP_WEB_X, CS_LAYER_H1, CS_LAYER_H2, CS_LAYER_V, CS_LAYER_V0,
                     CS_MEMBER_E, CS_RUPT_N, CS_RUPTURED, GG_D0, GG_DU, GG_DW, GG_N, N_MEMBERS, OUT_CRUSHED_VOLUME, OUT_MEMBER_E, OUT_PLATING_V)

#: member type of a homogeneous side's energy (the last of MEMBER_TYPES, "other"); of the web frames
#: and the stringers of a double hull
HOMOGENEOUS_MEMBER = N_MEMBERS - 1
WEB_MEMBER = 1
STRINGER_MEMBER = 2


@jit(inline="always")
def layer_p(cp, cs, k):
    """Pressure of layer k now [Pa]: p + r·(residual − p), r how far its plating has ruptured."""
    p = cp[CP_LAYER_P + k]
    i = int(cp[CP_LAYER_PLATING + k])
    if i >= 0 and cs[CS_RUPTURED + i] > 0.0:
        p += cs[CS_RUPTURED + i] * (cp[CP_LAYER_RESIDUAL + k] - p)
    return p


@jit(inline="always")
def layer_pressure(cp, cs, n, x):
    """p(x) [Pa]: the pressure of the layer at depth x (the first layer's at or above the side plane, 0
    below the last layer)."""
    for k in range(n):
        if x <= cp[CP_LAYER_END + k]:
            return layer_p(cp, cs, k)
    return 0.0


@jit(inline="always")
def mean_pressure(cp, cs, n, d, eps):
    """Mean of p over the element's depth range [d − ε/2, d + ε/2] [Pa] (the pressure at d if ε = 0):
    Σ_k p_k × the range's overlap with layer k / ε (overlaps, not differences of P: no cancellation
    for a thin range deep in the side)."""
    if not eps > 0.0:
        return layer_pressure(cp, cs, n, d) if d > 0.0 else 0.0
    lo = d - 0.5 * eps
    hi = d + 0.5 * eps
    if hi <= 0.0:
        return 0.0
    acc = 0.0
    start = 0.0
    for k in range(n):
        end = cp[CP_LAYER_END + k]
        if lo < end:
            if lo >= start and hi <= end:       # the whole range in one layer: its pressure, exactly
                return layer_p(cp, cs, k)
            acc += layer_p(cp, cs, k) * (min(hi, end) - max(lo, start))
            if hi <= end:
                break
        start = end
    return acc / eps


@jit(inline="always")
def cumulative_pressure(cp, cs, n, d):
    """P(d) = ∫_0^d p [Pa·m = N/m]: the work per unit section of crushing a column from the side
    plane to the depth d (Σ_k p_k × the overlap of 0 … d with layer k; the pressures now, as
    :func:`layer_p`)."""
    acc = 0.0
    start = 0.0
    for k in range(n):
        if d <= start:
            break
        end = cp[CP_LAYER_END + k]
        acc += layer_p(cp, cs, k) * (min(d, end) - start)
        start = end
    return acc


#: a member's trace nearly parallel to a cell's side crosses the cell over a ramp of this fraction of
#: the cell's width in its offset: a trace on the boundary of two cells counts half in each, and the
#: chord stays continuous in the offset
CHORD_RAMP = 1e-9


@jit(inline="always")
def cell_chord(r, xu, xw, hu, hw):
    """The chord of the line x_u·Δu + x_w·Δw = r across the cell |Δu| ≤ h_u, |Δw| ≤ h_w: returns
    (Δu₀, Δw₀, k_u, k_w, h, 1/|g|), its points (Δu₀ + k_u·τ, Δw₀ + k_w·τ) for |τ| ≤ h (h = 0: the
    line misses the cell), parametrized by the cell coordinate whose coefficient is the smaller, g
    the other coefficient — so that ∫∫_cell δ(x_u·Δu + x_w·Δw − r)·f dΔu dΔw = (1/|g|)·∫_{−h}^{h} f dτ."""
    along_w = abs(xu) >= abs(xw)                  # the line is parametrized by Δw
    g, a, hg, ha = (xu, xw, hu, hw) if along_w else (xw, xu, hw, hu)
    if g == 0.0:
        return 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
    if abs(a) < CHORD_RAMP * abs(g) * hg / ha:
        a = CHORD_RAMP * abs(g) * hg / ha
    t1 = (r - abs(g) * hg) / a                    # |r − a·t| ≤ |g|·h_g: the line within the cell's other extent
    t2 = (r + abs(g) * hg) / a
    lo = max(-ha, min(t1, t2))
    hi = min(ha, max(t1, t2))
    if not hi > lo:
        return 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
    tm = 0.5 * (lo + hi)
    am = (r - a * tm) / g
    if along_w:
        return am, tm, -a / g, 1.0, 0.5 * (hi - lo), 1.0 / abs(g)
    return tm, am, 1.0, -a / g, 0.5 * (hi - lo), 1.0 / abs(g)


@jit(inline="always")
def nearest_member(x, x0, s):
    """Index j of the member of the family at x0 + j·s nearest to x."""
    return math.floor((x - x0) / s + 0.5)


@jit(inline="always")
def member_reach(xu, xw, hu, hw):
    """How far from a cell's centre, in the coordinate x = x_u·Δu + x_w·Δw, a member's plane can lie and
    still cross the cell (with :func:`cell_chord`'s ramp: a plane on the boundary of two cells, give
    or take the round-off of their centres, is in both)."""
    return (abs(xu) * hu + abs(xw) * hw) * (1.0 + 4.0 * CHORD_RAMP)


@jit(inline="always")
def covered_length(a2, b1, c0, h):
    """Length of {x ∈ [−h, h] : a2·x² + b1·x + c0 > 0}."""
    if a2 == 0.0:
        if b1 == 0.0:
            return 2.0 * h if c0 > 0.0 else 0.0
        r = -c0 / b1
        if b1 > 0.0:
            return min(max(h - r, 0.0), 2.0 * h)
        return min(max(r + h, 0.0), 2.0 * h)
    disc = b1 * b1 - 4.0 * a2 * c0
    if disc <= 0.0:
        return 2.0 * h if a2 > 0.0 else 0.0
    q = -0.5 * (b1 + math.copysign(math.sqrt(disc), b1))
    if q == 0.0:                                     # b1 = 0 = c0: a double root at 0
        return 2.0 * h if a2 > 0.0 else 0.0
    r1 = q / a2
    r2 = c0 / q
    if r1 > r2:
        r1, r2 = r2, r1
    inside = max(0.0, min(r2, h) - max(r1, -h))
    return inside if a2 < 0.0 else 2.0 * h - inside


@jit(inline="always")
def family_lines(q, x0, sp, x, xu, xw, hu, hw, depth, pu, pw, cuu, cww, wm):
    """q × Σ over a family of members (the planes at x0 + j·sp of one coordinate of B, the cell's
    points at x + x_u·Δu + x_w·Δw in it) of the measure of their traces across the cell
    (:func:`cell_chord`): (the part where the element's depth is within 0 … w,
    the whole trace) [N].  Along a trace the depth is the element's quadratic over the cell (slopes
    p_u, p_w, curvatures c_uu, c_ww; the twist left out), so that a trace's loaded part ends within
    the cell where the face leaves the side plane or w (w = 0: the whole traces alone, the loaded
    part 0)."""
    if not q > 0.0:
        return 0.0, 0.0
    j = nearest_member(x, x0, sp)
    reach = member_reach(xu, xw, hu, hw)
    load = 0.0
    line = 0.0
    for dj in range(-1, 2):
        r = x0 + (j + dj) * sp - x
        if not abs(r) <= reach:
            continue
        a0, b0, ka, kb, h, inv = cell_chord(r, xu, xw, hu, hw)
        if h > 0.0 and wm > 0.0:
            c0 = depth + pu * a0 + pw * b0 + 0.5 * (cuu * a0 * a0 + cww * b0 * b0)
            b1 = pu * ka + pw * kb + cuu * a0 * ka + cww * b0 * kb
            a2 = 0.5 * (cuu * ka * ka + cww * kb * kb)
            load += inv * (covered_length(a2, b1, c0, h) - covered_length(a2, b1, c0 - wm, h))
        line += 2.0 * h * inv
    return q * load, q * line


@jit(inline="always")
def member_density(cp, x, z, xu, xw, zu, zw, hu, hw):
    """A double hull's webs and stringers smeared over a cell [Pa], (webs, stringers): q × the measure
    of their traces across it (:func:`family_lines`) / its section 4·h_u·h_w — the cell centred at x from
    midship, z above the keel, its points at x + x_u·Δu + x_w·Δw, z + z_u·Δu + z_w·Δw; the caller
    weighs them by the depth range it crushes."""
    a = 0.25 / (hu * hw)
    return (a * family_lines(cp[CP_WEB_Q], cp[CP_WEB_X], cp[CP_WEB_S], x, xu, xw, hu, hw, 0.0, 0.0, 0.0, 0.0, 0.0,
                             0.0)[1],
            a * family_lines(cp[CP_STR_Q], cp[CP_STR_Z], cp[CP_STR_S], z, zu, zw, hu, hw, 0.0, 0.0, 0.0, 0.0, 0.0,
                             0.0)[1])


@jit(inline="always")
def has_members(cp):
    """True for a double hull's side: web frames or stringers resist where they are."""
    return cp[CP_WEB_Q] > 0.0 or cp[CP_STR_Q] > 0.0


@jit
def layer_volumes(gg, grid, cp, dst, o):
    """Volume crushed in each layer so far [m³] into dst[o + k]: Σ over the columns of the part of the
    recorded depth within the layer × the crushed part of the column's section (``grid[i, j, GR_SECTION]``)
    × 1/cos(column, side normal) × the column's section Δu·Δw."""
    n = int(cp[CP_LAYERS])
    cosa = abs(gg[GG_N] * gg[GG_D0] + gg[GG_N + 1] * gg[GG_D0 + 1] + gg[GG_N + 2] * gg[GG_D0 + 2])
    for k in range(n):
        dst[o + k] = 0.0
    for i in range(int(gg[GG_ROW_LO]), int(gg[GG_ROW_HI])):         # the rows set up (contact.ready_rows)
        for j in range(grid.shape[1]):
            d = grid[i, j, GR_DEPTH]
            f = grid[i, j, GR_SECTION]
            start = 0.0
            for k in range(n):
                if d <= start:
                    break
                end = cp[CP_LAYER_END + k]
                dst[o + k] += f * (min(d, end) - start)
                start = end
    scale = gg[GG_DU] * gg[GG_DW] / cosa
    for k in range(n):
        dst[o + k] *= scale


#: a plating within this many steps of its breach depth has its layers' crushed volumes recorded at each
#: evaluation (the history the rupture's volume bookkeeping interpolates)
APPROACH_STEPS = 3.0


@jit
def rupture_begin(cp, cs, pen, vn, midpoint):
    """Before a committed contact evaluation (the one that advances the crush history) at the
    penetration ``pen`` with the approach speed ``vn``: how far each plating ruptures over the step
    this evaluation's force is held for — the fraction of the step's penetration range (centred on
    the evaluation for the midpoint scheme, ahead of it otherwise) beyond the plating's breach depth,
    so that the held force blends the intact and the torn layers as the breach falls within the step
    (the force is linear in the layers' pressures).  Returns (track, first): whether a plating is
    within APPROACH_STEPS of its depth or rupturing (``rupture_end`` then records its layers'
    volumes), and whether one of those has no record yet (its volumes before this evaluation's grid
    update are then wanted in CS_LAYER_V0)."""
    dt = cp[CP_DT]
    v = max(vn, 0.0)
    lo = pen - 0.5 * dt * v if midpoint else pen
    hi = pen + 0.5 * dt * v if midpoint else pen + dt * v
    track = False
    first = False
    for i in range(2):
        depth = cp[CP_BREACH_OUTER] if i == 0 else cp[CP_BREACH_INNER]
        r0 = cs[CS_RUPTURED + i]
        if r0 >= 1.0 or not pen + APPROACH_STEPS * dt * v >= depth:
            continue
        track = True
        first = first or cs[CS_RUPT_N + i] < 0.5
        if hi > depth:
            r = 1.0 if lo >= depth else (hi - depth) / (hi - lo)
            cs[CS_RUPTURED + i] = min(max(r, r0), 1.0)
    return track, first


@jit(inline="always")
def _step_volumes(v2, v1, v0, n, midpoint):
    """A layer's crushed volume at the start and the end of the step whose force the last evaluation
    holds, from its volumes at the last three evaluations v2, v1, v0 (``n`` of them recorded): the
    quadratic through them (linear with two), evaluated half a step before and after the last one
    (midpoint scheme) or at it and one step after it (the force at the step's start)."""
    if n >= 3:
        if midpoint:
            return -0.125 * v2 + 0.75 * v1 + 0.375 * v0, 0.375 * v2 - 1.25 * v1 + 1.875 * v0
        return v0, v2 - 3.0 * v1 + 3.0 * v0
    if midpoint:
        return 0.5 * (v1 + v0), 1.5 * v0 - 0.5 * v1
    return v0, 2.0 * v0 - v1


@jit
def rupture_end(cp, gg, grid, cs, r_before0, r_before1, midpoint, vol):
    """After that evaluation's grid update: record the approaching or rupturing plating's layers'
    crushed volumes (``vol``: a scratch of MAX_LAYERS; the last two in CS_LAYER_H1/H2, their count in
    CS_RUPT_N), and count at the intact pressure (CS_LAYER_V) the volume each held when the step began
    plus 1 − r of what the step crushes in it — the work the blended force does on it."""
    layer_volumes(gg, grid, cp, vol, 0)
    n_layers = int(cp[CP_LAYERS])
    for i in range(2):
        r_before = r_before0 if i == 0 else r_before1
        depth = cp[CP_BREACH_OUTER] if i == 0 else cp[CP_BREACH_INNER]
        if r_before >= 1.0 or not math.isfinite(depth):
            continue
        n = int(cs[CS_RUPT_N + i]) + 1
        r = cs[CS_RUPTURED + i]
        for k in range(n_layers):
            if int(cp[CP_LAYER_PLATING + k]) != i:
                continue
            v0 = vol[k]
            if n >= 2:
                start, end = _step_volumes(cs[CS_LAYER_H2 + k], cs[CS_LAYER_H1 + k], v0, n, midpoint)
            else:                                 # no earlier record: the volume before this update
                start, end = _step_volumes(0.0, cs[CS_LAYER_V0 + k], v0, 2, midpoint)
            if r > 0.0:
                if r_before <= 0.0:
                    cs[CS_LAYER_V + k] = start + (1.0 - r) * (end - start)
                else:
                    cs[CS_LAYER_V + k] += (1.0 - r) * (end - start)
            cs[CS_LAYER_H2 + k] = cs[CS_LAYER_H1 + k]
            cs[CS_LAYER_H1 + k] = v0
        cs[CS_RUPT_N + i] = n


@jit
def member_energies(gg, grid, cp, cs, out):
    """Σ over the layers of each member type of pressure × crushed volume [J] into OUT_MEMBER_E — a
    layer whose plating ruptured counts the volume crushed before the rupture (CS_LAYER_V) at its
    pressure and the rest at its residual pressure — and a double hull's webs and stringers: their
    crushing work, summed by the contact as q × their loaded traces × each column's advance
    (CS_MEMBER_E, ``contact.member_lines``).  A homogeneous side's
    σ_c × crushed volume (OUT_CRUSHED_VOLUME, written before) is all "other"."""
    n = int(cp[CP_LAYERS])
    for m in range(N_MEMBERS):
        out[OUT_MEMBER_E + m] = 0.0
    out[OUT_PLATING_V] = 0.0
    out[OUT_PLATING_V + 1] = 0.0
    if n == 0:              # the crushed volume is already in the row: no second scan of the grid
        out[OUT_MEMBER_E + HOMOGENEOUS_MEMBER] = cp[CP_SIGMA] * out[OUT_CRUSHED_VOLUME]
        return
    vol = cs[CS_LAYER_V0:CS_LAYER_V0 + n]
    layer_volumes(gg, grid, cp, vol, 0)
    for k in range(n):
        m = int(cp[CP_LAYER_MEMBER + k])
        e = cp[CP_LAYER_P + k] * vol[k]
        i = int(cp[CP_LAYER_PLATING + k])
        if i >= 0:
            out[OUT_PLATING_V + i] += vol[k]
        if i >= 0 and cs[CS_RUPTURED + i] > 0.0:
            v0 = cs[CS_LAYER_V + k]
            e = cp[CP_LAYER_P + k] * v0 + cp[CP_LAYER_RESIDUAL + k] * (vol[k] - v0)
        out[OUT_MEMBER_E + m] += e
    if has_members(cp):
        out[OUT_MEMBER_E + WEB_MEMBER] += cs[CS_MEMBER_E]
        out[OUT_MEMBER_E + STRINGER_MEMBER] += cs[CS_MEMBER_E + 1]
