"""2-D radiation coefficients (close-fit panel method with the free-surface Green function)."""
import math

import numpy as np
import pytest
from scipy.integrate import quad
from scipy.special import exp1

from collsim.hydro.lewis import lewis_section
from helpers import heave_added_mass_infinite
from collsim.hydro.retardation import ogilvie_error
from collsim.hydro.section2d import far_field_damping, first_irregular_frequency, panels_from_contour, solve_section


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


def test_section_coefficients_satisfy_the_ogilvie_relation_below_the_irregular_frequency():
    sec = lewis_section(2.5, 1.0, 0.95)
    pan = panels_from_contour(sec.contour(61))
    w_irr = first_irregular_frequency(2.5, 1.0)
    om = np.linspace(0.05, 0.9 * w_irr, 60)
    res = [solve_section(pan, w, rho=1.0) for w in om]
    inf = solve_section(pan, None, rho=1.0)
    t = np.linspace(0, 60, 3001)
    # stated tolerances of this first table: heave 3 %; sway 8 %, because its damping has not yet
    # decayed at 0.9 × the irregular frequency and the power-law tail beyond is only an estimate
    # (removing the irregular frequencies, to extend the table, is left to do)
    for key, tol in (("22", 0.08), ("33", 0.03)):
        a = np.array([r["a" + key] for r in res])
        b = np.array([r["b" + key] for r in res])
        err = ogilvie_error(om, a, b, inf["a" + key], t)
        print(f"Ogilvie error, mode {key}: {err:.3%}")
        assert err < tol
