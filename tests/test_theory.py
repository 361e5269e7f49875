"""flexwing.theory.theodorsen_lift against Theodorsen's lift written independently: C(k) from
the Bessel functions of the first and second kind (F + iG, Theodorsen 1935), the classical
dimensional lift of a plunging and pitching thin aerofoil, and tabulated values of C(k); the
steady thin-airfoil references against the literature and a quadrature."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest
from scipy import integrate
from scipy.special import j0, j1, y0, y1

from flexwing.theory import (
    flat_plate_slope,
    glauert_lift,
    inviscid_reference,
    theodorsen,
    theodorsen_lift,
    thin_airfoil_camber_lift,
)

EPS = np.finfo(float).eps


def theodorsen_FG(k):
    """C(k) = F + iG from J0, J1, Y0, Y1 (Bisplinghoff, Ashley & Halfman eq. 5-311)."""
    J0, J1, Y0, Y1 = j0(k), j1(k), y0(k), y1(k)
    den = (J1 + Y0) ** 2 + (Y1 - J0) ** 2
    return (J1 * (J1 + Y0) + Y1 * (Y1 - J0)) / den - 1j * (Y1 * Y0 + J1 * J0) / den


def classical_lift(label, omega, pitch_axis, b=0.5, U=1.0, rho=1.0):
    """The lift of a harmonic motion of reduced frequency omega (in c/U) from the classical
    dimensional form, L = pi rho b^2 (h'' + U alpha' - b a alpha'') + 2 pi rho U b C(k)
    (U alpha + h' + b (1/2 - a) alpha') with h down, at chord c = 2b and speed U: the physical
    frequency is omega U / c, k = omega b / U of it; C_L = L / (rho U^2 b), per unit h/c (h up)
    or per radian of alpha."""
    c = 2 * b
    s = 1j * omega * U / c
    C = theodorsen_FG(omega * U / c * b / U)
    a = (pitch_axis * c - b) / b  # semichords aft of mid-chord
    if label == "plunge":  # a unit h/c upward: h_classical = -c
        L = -c * (math.pi * rho * b**2 * s**2 + 2 * math.pi * rho * U * b * C * s)
    else:
        L = math.pi * rho * b**2 * (U * s - b * a * s**2) + 2 * math.pi * rho * U * b * C * (
            U + b * (0.5 - a) * s
        )
    return L / (rho * U**2 * b)


def test_theodorsens_function_from_the_bessel_functions_and_its_table():
    """C(k) = H1(k) / (H1(k) + i H0(k)) of the second kind equals F + iG from J and Y to the
    round-off of the Bessel functions (a few eps, amplified by the denominators' cancellation:
    100 eps); it tends to 1 as k -> 0 and to 1/2 as k -> inf (F - 1/2 ~ 1/(8k)); tabulated
    values to their four decimals (Theodorsen 1935; Bisplinghoff, Ashley & Halfman table 5-1)."""
    k = np.logspace(-3, 2, 60)
    np.testing.assert_allclose(theodorsen(k), theodorsen_FG(k), rtol=100 * EPS, atol=0)
    # 1 - C(k) = O(k ln k) as k -> 0 (|.| < 2e-5 at k = 1e-6), C(k) - 1/2 ~ (1 - i) / (8k)
    assert abs(theodorsen(1e-6)[()] - 1.0) < 2e-5
    assert abs(theodorsen(1e6)[()] - 0.5) <= 2**0.5 / 8e6
    table = {0.1: (0.8319, -0.1723), 0.2: (0.7276, -0.1886), 0.5: (0.5979, -0.1507),
             1.0: (0.5394, -0.1003)}  # fmt: skip
    for kk, (F, G) in table.items():
        C = theodorsen(kk)[()]
        assert abs(C.real - F) <= 5e-5 + 1e-12 and abs(C.imag - G) <= 5e-5 + 1e-12, kk


@pytest.mark.parametrize("pitch_axis", [0.0, 0.25, 0.5])
def test_theodorsen_lift_is_the_classical_lift(pitch_axis):
    """C_L per unit amplitude against the classical dimensional lift with b = 1/2, U = 1 (and
    with another b, U, rho: the same in units of c and c/U): equal to round-off, the few
    products of terms <= |C_L| max(1, omega^2) (20 eps of that)."""
    w = np.logspace(-2, 1.5, 40)
    for label in ("plunge", "pitch"):
        got = theodorsen_lift(label, w, pitch_axis)
        scale = 20 * EPS * np.maximum(np.abs(got), 1.0) * np.maximum(1.0, w**2)
        assert np.all(np.abs(got - classical_lift(label, w, pitch_axis)) <= scale)
        # the same in units of another chord, speed and density
        scaled = classical_lift(label, w, pitch_axis, b=1.5, U=7.0, rho=0.7)
        assert np.all(np.abs(got - scaled) <= scale)


def test_theodorsen_lift_limits_and_a_tabulated_value():
    """Quasi-steady limit: pitch lift 2 pi alpha, plunge lift -2 pi h_dot (C -> 1); at high
    frequency the added mass, plunge (pi/2) omega^2 (to O(1/omega) relative); at omega = 1
    (k = 0.5) from the tabulated C = 0.5979 - 0.1507 i: plunge C_L = pi/2 + 2 pi G - 2 pi F i
    (to the table's 5e-5 in F and G, times 2 pi)"""
    # at omega = 1e-6 (k = 5e-7): C within 2e-5 of 1 (see above), the pitch rate terms 1e-6
    assert theodorsen_lift("pitch", [1e-6])[0] == pytest.approx(2 * np.pi, rel=2e-5)
    ratio = theodorsen_lift("plunge", [1e-6])[0] / (-2 * np.pi * 1e-6j)
    assert ratio == pytest.approx(1.0, rel=2e-5 + 1e-6)
    big = 1e4  # the circulatory part 2 pi |C| omega, relative 4 |C| / omega <= 4 / omega
    assert theodorsen_lift("plunge", [big])[0] / big**2 == pytest.approx(np.pi / 2, rel=4 / big)
    F, G = 0.5979, -0.1507
    got = theodorsen_lift("plunge", [1.0])[0]
    assert abs(got - (np.pi / 2 + 2 * np.pi * G - 2j * np.pi * F)) <= 2 * np.pi * 5e-5 * 2**0.5
    with pytest.raises(ValueError, match="plunge"):
        theodorsen_lift("mode1", [1.0])


def test_sears_function_at_its_limits():
    """References: S(k) -> 1 as k -> 0 (the quasi-steady gust, error O(k log k)); referred to
    the leading edge, S(k) e^{-ik} -> e^{-i pi/4} / sqrt(2 pi k) for large k (the lift lags
    the gust's arrival by an eighth of a period; Bessel and Hankel asymptotics, relative error
    1/(8k) from the next term); and the gust-to-plunge ratio tends to 1 as omega -> 0."""
    from flexwing.theory import gust_over_plunge, sears

    assert abs(sears(1e-4) - 1) < 1e-3
    for k in (50.0, 200.0):
        asym = np.exp(-1j * np.pi / 4) / np.sqrt(2 * np.pi * k)
        assert abs(sears(k) * np.exp(-1j * k) / asym - 1) < 0.13 / k
    assert abs(gust_over_plunge(1e-4) - 1) < 1e-3


def test_thin_airfoil_closed_form_matches_glauert_quadrature_and_literature():
    """Reference: the anchors' table (+11.19, -12.01, +16.68, -17.39, +20.85, -21.46) and an
    independent quadrature of Glauert's A0, A1 for the slope W k pi cos(k pi x); 5e-3 (the
    table's digits) / quad's accuracy."""
    table = [11.19, -12.01, 16.68, -17.39, 20.85, -21.46]
    epsabs, eps = 1e-12, np.finfo(float).eps
    for k, ref in enumerate(table, start=1):
        closed = thin_airfoil_camber_lift(k)
        with warnings.catch_warnings():  # quad reaching its epsabs is part of the check
            warnings.simplefilter("error", integrate.IntegrationWarning)
            quad = glauert_lift(lambda x, k=k: k * math.pi * math.cos(k * math.pi * x),
                                epsabs=epsabs, epsrel=0.0)  # fmt: skip
        assert closed == pytest.approx(ref, abs=5e-3)
        # bound: C_L = 2 pi alpha - 2 i0 + 2 i1, each integral to quad's epsabs, and the closed
        # form 2 k pi^2 (sin z J1 - cos z J0) to a few eps of its terms
        assert closed == pytest.approx(quad, abs=4 * epsabs + 8 * k * math.pi**2 * eps)
    # the flat plate: 2 pi per radian, and Prandtl-Glauert at M = 0.2
    assert glauert_lift(lambda x: 0.0, alpha=1.0) == pytest.approx(2 * math.pi, rel=1e-12)
    assert flat_plate_slope(0.2) == pytest.approx(2 * math.pi / math.sqrt(0.96), rel=1e-12)
    assert inviscid_reference("mode2", 0.0) == pytest.approx(-12.01, abs=5e-3)
    with pytest.raises(ValueError):
        thin_airfoil_camber_lift(0)
