"""The struck side's resistance as a function of depth, for the decoupled models and the packing.

A layered side (``[struck.side] model = "layers"``, docs/model.md §4 "Side models") crushes, at depth d below the
undeformed side plane (normal to it), at the pressure p(d) of the layer there (zero below the last
layer).  A bow pressed along the side's normal to the depth δ below its first contact meets the
material at depth d on the part of its front that lies between δ − d and δ − d − dd behind the
first contact, so with A(s) the side-plane area of the bow's cut at depth s behind its first contact
(``collsim.bows.ForceLaw.area``; π·a·b·s/(c·sin²β) for the paraboloid at the angle β):

    F(δ) = Σ_k p_k [A(δ − d0_k) − A(δ − d1_k)],     E(δ) = ∫F = Σ_k p_k [W(δ − d0_k) − W(δ − d1_k)]

with W = ∫A and A = W = 0 for a negative argument, layer k filling the depths d0_k … d1_k; once δ
has passed a plating's breach depth, that plating's layer counts with its residual pressure.  A
homogeneous side is the single layer 0 … ∞ at σ_c: F = σ_c·A(δ).  A double hull's webs and stringers
enter smeared over the side, a layer between the shells (:func:`layer_table`).  For the paraboloid,
A' = π·a·b/(c·sin²β) is constant and F(δ) = A'·P(δ), P(δ) = ∫_0^δ p: a force–penetration curve
F(δ) measured with that bulb gives the layers' pressures p = F'(δ)/A'.
"""
from __future__ import annotations

import functools
import math
from typing import Callable

import numpy as np


@functools.lru_cache(maxsize=512)
def layer_table(side, ruptured: int = 0, normal_speed: float = 0.0) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(start depths, end depths, pressures) of the side's layers [m, m, Pa] once its first ``ruptured``
    platings have ruptured (their layers crush at their residual pressure); a homogeneous side is one
    layer from 0 to ∞ at σ_c; ``normal_speed`` [m/s] the impact's, for a double hull's strain rate.

    A double hull's webs and stringers count smeared: the members of one family, planes spaced s, leave
    traces of total length 1/s per unit area of the side plane, so that averaged over where the planes
    sit relative to the bow the line force q crushes like the pressure q/s.  They add the layer from the
    outer shell to the inner hull (0 … w) at q_w/s_w + q_s/s_s, which does not rupture; the kernel puts
    each trace where it is (``collsim.kernels.sides.family_lines``).  Memoised per side (a bisection asks
    hundreds of times); read-only arrays."""
    st = side.structure(normal_speed)
    d0, d1 = [r[0] for r in st.layers], [r[1] for r in st.layers]
    p = [residual if 0 <= plating < ruptured else pk for _, _, pk, residual, _, plating in st.layers]
    if st.members is not None:
        q_w, _, s_w, q_s, _, s_s, w = st.members
        d0.append(0.0)
        d1.append(w)
        p.append(q_w / s_w + q_s / s_s)
    out = np.array(d0), np.array(d1), np.array(p)
    for a in out:
        a.flags.writeable = False
    return out


def cumulative_pressure(side, d, ruptured: int = 0, normal_speed: float = 0.0):
    """P(d) = ∫_0^d p [Pa·m]: the normal force per unit dA/ds of a bow at depth d (see the module)."""
    d0, d1, p = layer_table(side, ruptured, normal_speed)
    x = np.asarray(d, float)[..., None]
    return (p * np.clip(np.minimum(x, d1) - d0, 0.0, None)).sum(axis=-1)


def _stages(side):
    """(from depth, to depth, platings ruptured) of the stages of a penetration: the side intact down
    to the outer shell's breach depth, then with the outer shell torn, then with the inner hull too."""
    cuts = [d for d in side.breach_depths if d is not None]
    edges = [0.0, *cuts, math.inf]
    return [(edges[i], edges[i + 1], i) for i in range(len(edges) - 1)]


def _sum_over_layers(side, fn: Callable, delta: float, ruptured: int, normal_speed: float) -> float:
    def f(s):
        return float(fn(s)) if s > 0.0 else 0.0

    d0, d1, p = layer_table(side, ruptured, normal_speed)
    return float(sum(pk * (f(delta - a) - (f(delta - b) if math.isfinite(b) else 0.0)) for a, b, pk in zip(d0, d1, p)))


def side_work(side, area_work: Callable, delta: float, normal_speed: float = 0.0) -> float:
    """E(δ) [J]: the work of pressing the bow, whose cut area has the integral W(s) = ``area_work(s)``,
    to the depth δ along the side's normal (a plating's layer at its residual pressure once the
    penetration has passed its breach depth; a double hull's members smeared, :func:`layer_table`)."""
    total = 0.0
    for lo, hi, ruptured in _stages(side):
        if delta <= lo:
            break
        top = min(delta, hi)
        total += (_sum_over_layers(side, area_work, top, ruptured, normal_speed)
                  - _sum_over_layers(side, area_work, lo, ruptured, normal_speed))
    return total


def side_force(side, area: Callable, delta: float, normal_speed: float = 0.0) -> float:
    """F(δ) [N], the normal force at depth δ (``area(s)`` the bow's cut area at depth s; the platings
    passed by then ruptured)."""
    ruptured = sum(1 for lo, _, k in _stages(side) if k > 0 and delta > lo)
    return _sum_over_layers(side, area, delta, ruptured, normal_speed)


def depth_for(side, area_work: Callable, energy: float, normal_speed: float = 0.0) -> float:
    """δ with E(δ) = ``energy`` (bisection; E grows with δ as long as the bow's cut grows)."""
    if energy <= 0.0:
        return 0.0
    lo, hi = 0.0, 1e-6
    while side_work(side, area_work, hi, normal_speed) < energy:
        lo, hi = hi, 2.0 * hi
        if hi > 1e9:
            return math.inf
    for _ in range(80):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if side_work(side, area_work, mid, normal_speed) < energy else (lo, mid)
    return 0.5 * (lo + hi)


def paraboloid_area_slope(bow, angle_deg: float) -> float:
    """dA/ds = π·a·b/(c·sin²β) [m]: the side-plane area of the paraboloid's cut grows linearly with
    the depth s behind its first contact (docs/model.md §4)."""
    return math.pi * bow.a * bow.b / (bow.c * math.sin(math.radians(angle_deg)) ** 2)
