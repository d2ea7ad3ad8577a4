"""2-D radiation coefficients (close-fit panel method with the free-surface Green function)."""
import math

import numpy as np
import pytest
from scipy.integrate import quad
from scipy.special import exp1, expi

from collsim.hydro.lewis import lewis_section
from helpers import heave_added_mass_infinite
from collsim.hydro.retardation import ogilvie_error
from collsim.hydro.section2d import (EXP_E1_SERIES, exp_e1, far_field_damping, first_irregular_frequency,
                                     panels_from_contour, solve_section)


def semicircle(n=80):
    th = np.linspace(0, math.pi / 2, n + 1)
    return panels_from_contour(np.column_stack([np.sin(th), -np.cos(th)]))


def rectangle(b, t, n=200):
    nb = int(n * b / 2 / (b / 2 + t))
    x1 = np.linspace(0, b / 2, nb + 1)
    y2 = np.linspace(-t, 0, n - nb + 1)[1:]
    return panels_from_contour(np.column_stack([np.concatenate([x1, np.full_like(y2, b / 2)]),
                                                np.concatenate([np.full_like(x1, -t), y2])]))


@pytest.mark.parametrize("Y, X", [(-0.5, 0.7), (-1.2, 2.0), (-0.3, 0.0), (-0.2, -3.0)])
def test_principal_value_integral_of_the_green_function_in_closed_form(Y, X):
    nu = 1.3
    pv = quad(lambda k: np.exp(k * Y) * np.cos(k * X), 0, 60, weight="cauchy", wvar=nu, limit=400)[0]
    Z = Y + 1j * X
    closed = (np.exp(nu * Z) * exp1(nu * Z)).real - math.pi * math.exp(nu * Y) * math.sin(nu * abs(X))
    assert closed == pytest.approx(pv, rel=1e-6, abs=1e-9)


def _exp_e1_by_quadrature(w):
    """e^w·E1(w) = ∫0^∞ e^(−t)/(t + w) dt (|arg w| < π; DLMF 6.2.2), real and imaginary parts by quad."""
    def part(f):
        return quad(lambda t: f(np.exp(-t) / (t + w)), 0.0, 80.0, points=[max(1e-9, min(-w.real, 79.0))],
                    limit=400, epsabs=0.0, epsrel=1e-12)[0]
    return part(np.real) + 1j * part(np.imag)


@pytest.mark.parametrize("r", [5.0, 0.999 * EXP_E1_SERIES, EXP_E1_SERIES, 41.0, 120.0, 900.0, 5000.0])
@pytest.mark.parametrize("arg", [0.0, 0.05, 0.5, 0.85])
def test_exp_e1_matches_its_integral_on_both_sides_of_the_series_radius(r, arg):
    w = r * np.exp(1j * math.pi * arg)
    assert complex(exp_e1(np.array([w]))[0]) == pytest.approx(_exp_e1_by_quadrature(w), rel=1e-10)


@pytest.mark.parametrize("x", [45.0, 60.0, 300.0, 900.0])
def test_exp_e1_on_the_cut_and_where_its_factors_overflow(x):
    """Deep in the fluid at a high frequency w = νZ is far out on the negative real axis: there
    e^w·E1(w) = −e^(−x)·Ei(x) − iπe^(−x) (scipy's E1 on the cut's upper side), whose real part is
    PV∫0^∞ e^(−t)/(t − x) dt; beyond x ≈ 709 the product of the two factors is NaN."""
    w = np.array([-x + 0j, -x + 1e-3j])
    got = exp_e1(w)
    if x < 700.0:
        ref = -math.exp(-x) * expi(x) - 1j * math.pi * math.exp(-x)
        assert got[0].real == pytest.approx(ref.real, rel=1e-12)
        assert abs(got[0].imag - ref.imag) <= 1e-15 * abs(ref)
    else:
        with np.errstate(all="ignore"):
            assert np.isnan(np.exp(w) * exp1(w)).all()             # the failure exp_e1 removes
    # beyond t = 40 (and the pole at t = x ≥ 45) e^(−t) leaves less than 1e-17 of the value
    pv = quad(lambda t: np.exp(-t) / (t - x), 0.0, 40.0, limit=400, epsabs=0.0, epsrel=1e-12)[0]
    assert got[0].real == pytest.approx(pv, rel=1e-11)
    assert complex(got[1]) == pytest.approx(_exp_e1_by_quadrature(w[1]), rel=1e-10)


def test_a_narrow_deep_section_tends_to_its_infinite_frequency_limit():
    """A Lewis section of breadth/draught 0.1 (a hull's end strip, or a hostile hull): at νT ≥ 400 its
    deepest panels put νY below −709, where e^w·E1(w) was NaN.  The coefficients are finite, and
    tend to those of the infinite-frequency Green function (ln r − ln r₁, solved without E1)."""
    pan = panels_from_contour(lewis_section(0.1, 1.0, 0.8).contour(33))
    inf = solve_section(pan, None, rho=1.0)
    err = []
    for nu_t in (100.0, 400.0, 2000.0):
        r = solve_section(pan, math.sqrt(nu_t * 9.81), rho=1.0)
        assert all(np.isfinite(r[k]) for k in ("a22", "a33", "a44", "a24", "b22", "b33", "b44", "b24"))
        err.append(abs(r["a22"] / inf["a22"] - 1))
        assert r["a33"] == pytest.approx(inf["a33"], rel=2e-2)
    assert err[0] > err[1] > err[2]
    assert err[2] < 2e-3


def test_infinite_frequency_rectangles_and_semicircle():
    expected = {1.0: (0.6658, 0.7503), 2.0: (2.3769, 0.7739), 4.0: (8.5684, 0.7932)}   # docs/references.md
    for b, (a33, a22) in expected.items():
        r = solve_section(rectangle(b, 1.0), None, rho=1.0)
        assert r["a33"] == pytest.approx(a33, rel=2e-3)
        assert r["a22"] == pytest.approx(a22, rel=2e-3)
    r = solve_section(semicircle(160), None, rho=1.0)
    assert r["a22"] == pytest.approx(2 / math.pi, rel=3e-3)                 # 2ρR²/π exactly
    assert r["a33"] == pytest.approx(math.pi / 2, rel=3e-3)


def test_infinite_frequency_heave_of_a_lewis_section_matches_the_closed_form():
    sec = lewis_section(2.5, 1.0, 0.95)
    r = solve_section(panels_from_contour(sec.contour(161)), None, rho=1.0)
    assert r["a33"] == pytest.approx(heave_added_mass_infinite(sec, 1.0), rel=3e-3)


@pytest.mark.parametrize("mode", ["2", "3", "4"])
def test_damping_from_the_pressure_equals_the_radiated_wave_energy(mode):
    sec = lewis_section(2.5, 1.0, 0.9)
    pan = panels_from_contour(sec.contour(101))
    for nu_b in (0.3, 0.8, 1.5):
        om = math.sqrt(nu_b * 9.81 / 1.25)
        r = solve_section(pan, om, rho=1.0)
        assert r["b" + mode * 2] == pytest.approx(far_field_damping(pan, om, mode, rho=1.0), rel=1e-2)
        assert r["b" + mode * 2] > 0


def test_section_coefficients_satisfy_the_ogilvie_relation_through_the_irregular_frequencies():
    """A(ω) and B(ω) of one section are a Kramers–Kronig pair: A(ω) = A∞ + ∫K(t) sin ωt dt / ω.
    The table runs to 4 × the plain method's first irregular frequency — with the lid there is
    nothing to skip, and sway and roll, whose damping has not decayed by 0.9 × that frequency,
    close to 1 % (heave 3 %: its A grows like ln ω towards ω = 0, which the table starts above).
    Without the lid the same table misses roll by more than 5 %."""
    sec = lewis_section(2.5, 1.0, 0.95)
    pan = panels_from_contour(sec.contour(61))
    w_irr = first_irregular_frequency(2.5, 1.0)
    om = np.linspace(0.05, 4.0 * w_irr, 266)
    inf = solve_section(pan, None, rho=1.0)
    t = np.linspace(0, 60, 3001)
    errors = {}
    for lid in (True, False):
        res = [solve_section(pan, w, rho=1.0, lid=lid) for w in om]
        for key in ("22", "33", "44"):
            a = np.array([r["a" + key] for r in res])
            b = np.array([r["b" + key] for r in res])
            errors[lid, key] = ogilvie_error(om, a, b, inf["a" + key], t)
    print({k: f"{v:.3%}" for k, v in errors.items()})
    for key, tol in (("22", 0.01), ("33", 0.03), ("44", 0.01)):
        assert errors[True, key] < tol, key
    assert errors[False, "44"] > 0.05


@pytest.mark.parametrize("n, modes", [(1, ("33",)), (2, ("22", "44", "24"))])
def test_the_lid_removes_a_rectangles_irregular_frequencies(n, modes):
    """A rectangle B × T has its irregular frequencies where ν = k coth(kT), k = nπ/B (the interior
    Dirichlet problem's eigenvalues; n odd symmetric — heave —, n even antisymmetric — sway and
    roll).  Exactly there the plain source method is wrong: its coefficients jump off the smooth
    curve through their neighbours (0.9, 0.95, 1.05, 1.1 × the frequency) by a fifth of the mode's
    peak or more.  With the lid they lie on it to 1 %, and the pressure damping matches the energy
    the sources radiate to 1 % of the peak (the plain method's do not even agree with each other in
    heave; in sway both are wrong alike)."""
    pan = rectangle(2.0, 1.0, n=80)
    k = n * math.pi / 2.0
    w = math.sqrt(9.81 * k / math.tanh(k))
    around = np.array([0.9, 0.95, 1.05, 1.1])
    jumps = {}
    for lid in (True, False):
        at = solve_section(pan, w, rho=1.0, lid=lid)
        near = [solve_section(pan, f * w, rho=1.0, lid=lid) for f in around]
        for m in modes:
            for c in ("a", "b"):
                vals = np.array([r[c + m] for r in near])
                smooth = np.polyval(np.polyfit(around, vals, 3), 1.0)
                jumps[lid, c + m] = abs(at[c + m] - smooth) / np.max(np.abs(vals))
            if lid and m != "24":
                assert abs(at["b" + m] - at["far" + m]) < 0.01 * max(abs(r["b" + m]) for r in near), m
    print({k: round(v, 4) for k, v in jumps.items()})
    assert max(v for (lid, _), v in jumps.items() if lid) < 0.01
    assert max(v for (lid, _), v in jumps.items() if not lid) > 0.2


@pytest.mark.parametrize("section", ["rectangle", "lewis"])
def test_away_from_irregular_frequencies_the_lid_changes_nothing(section):
    """The lid changes the interior problem, not the exterior one: below the first irregular
    frequency the two systems give the same coefficients to the panels' resolution (of each
    mode's largest value: 1.2 % at 40 panels), and both converge to the same limit (the difference
    falls like the panels' length, to a third or less from 40 to 160 panels)."""
    def panels(n):
        if section == "rectangle":
            return rectangle(2.0, 1.0, n=n)
        return panels_from_contour(lewis_section(2.0, 1.0, 0.9).contour(n + 1))

    w_irr = first_irregular_frequency(2.0, 1.0)
    freqs = np.array([0.2, 0.4, 0.6]) * w_irr
    gaps = []
    for n in (40, 160):
        pan = panels(n)
        worst = 0.0
        for key in ("a22", "a33", "a44", "b22", "b33", "b44"):
            with_lid = np.array([solve_section(pan, w, rho=1.0)[key] for w in freqs])
            plain = np.array([solve_section(pan, w, rho=1.0, lid=False)[key] for w in freqs])
            worst = max(worst, float(np.max(np.abs(with_lid - plain)) / np.max(np.abs(plain))))
        gaps.append(worst)
    print(f"{section}: lid vs plain, worst coefficient and frequency, 40 / 160 panels: "
          f"{gaps[0]:.3%} / {gaps[1]:.3%}")
    assert gaps[0] < 0.012 and gaps[1] < 0.35 * gaps[0]
