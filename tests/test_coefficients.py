"""flexwing.sysid.coefficients on known answers: the trapezoid weights, the pulse checks and
their refusals, the quasi-steady C_W of a settled lift and the least-squares residues, W_dot
feedthrough and added mass of synthetic data (FIXTURES: analytic signals, not DNS)."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.optimize import brentq

from flexwing.maneuvers import LinearRamp
from flexwing.sysid.coefficients import (
    analyze_pulse,
    fit_output,
    fit_weights,
    is_number,
    quasi_steady,
    trapezoid_weights,
)

EPS = np.finfo(float).eps
RAMP = LinearRamp(w_max=0.002, a=200.0, t1=0.1, t2=0.12)  # a W_dot pulse centred at t = 0.11
T = np.arange(20001) * 5e-4  # to t = 10; 0.11 is sample 220: samples symmetric about it


def test_trapezoid_weights_integrate_on_any_grid():
    """Exact for linear functions (the trapezoid rule's error is -(h^3/12) f''), and the same
    sum as numpy's trapezoid on any function; both to the round-off of an n-term sum."""
    rng = np.random.default_rng(0)
    t = np.cumsum(rng.uniform(0.01, 0.2, 200))
    w = trapezoid_weights(t)
    f = 2.0 - 3.0 * t
    exact = 2.0 * (t[-1] - t[0]) - 1.5 * (t[-1] ** 2 - t[0] ** 2)
    assert w @ f == pytest.approx(exact, rel=0, abs=t.size * EPS * (np.abs(w) @ np.abs(f)))
    g = np.sin(t)
    assert w @ g == pytest.approx(np.trapezoid(g, t), rel=0, abs=t.size * EPS * (w @ np.abs(g)))
    assert np.all(w > 0) and trapezoid_weights(np.array([1.0])).tolist() == [0.0]


def test_analyze_pulse_of_a_resolved_pulse():
    """The ramp's W_dot pulse: area W_end - W_0, centroid at the centre of the symmetric bump
    (exact up to the sums' round-off: the samples are symmetric about it), width the bump's
    full width at half maximum to within the sampling (two samples), peak the largest sample."""
    W, Wd, _ = RAMP(T)
    info = analyze_pulse(T, W, Wd)
    assert info.area == W[-1] - W[0] and info.W_end == W[-1]
    # G(inf) = w_max, e^(-2 a 9.9) left; the log-cosh difference at t = 10 cancels terms of
    # a t = 2000 down to a (t2 - t1) = 4: 500 eps each, two of them
    assert info.area == pytest.approx(RAMP.w_max, rel=1000 * EPS)
    assert info.centroid == pytest.approx(0.11, rel=0, abs=T.size * EPS * T[info.i_end])
    assert info.peak == Wd.max() and info.t_start < 0.1 < 0.12 < info.t_end
    half = 0.5 * RAMP(np.array([0.11]))[1][0]
    f = lambda s: RAMP(np.array([s]))[1][0] - half  # noqa: E731
    fwhm = brentq(f, 0.11, 0.2, xtol=1e-14) - brentq(f, 0.0, 0.11, xtol=1e-14)
    assert fwhm - 2 * 5e-4 <= info.width <= fwhm
    assert info.n_half == int(round(info.width / 5e-4)) + 1
    # W_dot(0) / peak = (tanh(-a t1) - tanh(-a t2)) / (2 tanh(a (t2 - t1) / 2)) ~ 1.04 e^(-40)
    assert abs(info.start_ratio) <= 2 * np.exp(-2 * RAMP.a * RAMP.t1)


def test_analyze_pulse_refuses_what_is_not_a_short_resolved_pulse_from_rest():
    W, Wd, _ = RAMP(T)
    with pytest.raises(ValueError, match="identically zero"):
        analyze_pulse(T, W, 0 * Wd)
    with pytest.raises(ValueError, match="changes sign"):
        analyze_pulse(T, np.sin(T), np.cos(T))
    end = T <= 0.115  # cut inside the pulse
    with pytest.raises(ValueError, match="not returned to zero"):
        analyze_pulse(T[end], W[end], Wd[end])
    with pytest.raises(ValueError, match="not a pulse from rest"):
        analyze_pulse(T, W + 0.01 * RAMP.w_max, Wd)
    with pytest.raises(ValueError, match="lasts"):
        analyze_pulse(T[T <= 1.0], W[T <= 1.0], Wd[T <= 1.0], max_fraction=0.01)
    coarse = T[::40]  # 0.02 c/U: the 0.02-wide pulse has ~1 sample above half its peak
    with pytest.raises(ValueError, match="not resolved"):
        analyze_pulse(coarse, *RAMP(coarse)[:2])


def test_quasi_steady_reads_c_w_from_the_settled_lift_and_refuses_a_drifting_one():
    """cl = C_W W + A e^(-5 t): settled to e^(-50) by t = 10, so C_W comes back to the round-off
    of the tail's line fit (n eps over its n samples); a slow mode (e^(-t/20)) still drifts at
    the end and is refused."""
    W, Wd, _ = RAMP(T)
    info = analyze_pulse(T, W, Wd)
    cl = 3.0 * W + 0.01 * np.exp(-5.0 * T)
    C_W, diag = quasi_steady(T, cl, info)
    n_tail = np.count_nonzero(T >= T[-1] - diag["tail_duration"])
    assert C_W == pytest.approx(3.0, rel=n_tail * EPS)
    assert diag["cl_end"] == pytest.approx(3.0 * W[-1], rel=n_tail * EPS)
    # what is left to settle: the line's round-off slope (n eps |cl| over the tail) times the
    # record after the pulse, ten tails long
    assert diag["settle_residual"] <= 10 * n_tail * EPS
    assert diag["lift_scale"] == pytest.approx(3 * W[-1], rel=n_tail * EPS)
    with pytest.raises(ValueError, match="not settled"):
        quasi_steady(T, 3.0 * W + 0.01 * np.exp(-T / 20.0), info)


def _fit_data(C_Wddot):
    """Two modal states driven by the pulse, and the lift resid = Ct X + D_t W_dot + C_Wddot
    W_ddot of known coefficients (exact: no noise)."""
    W, Wd, Wdd = RAMP(T)
    X = np.array([np.exp(-0.5 * T) * np.cumsum(Wd) * 5e-4, np.exp(-2.0 * T) * W])
    Ct, D_t = np.array([1.5, -0.7]), -4.0
    return X, Wd, Wdd, Ct, D_t, Ct @ X + D_t * Wd + C_Wddot * Wdd


def _cond(X, Wd, Wdd, resid, window):
    """The condition number of fit_output's weighted, column-scaled least-squares matrix."""
    cols = np.vstack([X, Wd, Wdd]) * fit_weights(T, resid, window)[None, :]
    return np.linalg.cond((cols / np.linalg.norm(cols, axis=1)[:, None]).T)


def test_fit_output_recovers_known_coefficients():
    """Exact data: the least-squares fit returns the coefficients to the forward error of a
    consistent least-squares problem, eps times the condition number of its matrix (times the
    number of columns, the QR's growth); "auto" keeps an added mass that lowers the window
    residual and drops a zero one; "zero" and a number fix it."""
    window = T <= 0.2
    X, Wd, Wdd, Ct, D_t, resid = _fit_data(C_Wddot=2e-3)
    tol = 4 * _cond(X, Wd, Wdd, resid, window) * EPS
    for mode in ("fit", "auto"):
        c, d, cdd, diag = fit_output(T, resid, X, Wd, Wdd, window, added_mass=mode)
        assert c == pytest.approx(Ct, rel=tol) and d == pytest.approx(D_t, rel=tol)
        assert cdd == pytest.approx(2e-3, rel=tol)
        assert diag["fit_error_pulse"] < tol and diag["fit_error_after_pulse"] < tol
    assert "kept" in diag["added_mass_choice"]
    c, d, cdd, diag = fit_output(T, resid, X, Wd, Wdd, window, added_mass=2e-3)
    assert cdd == 2e-3 and diag["added_mass_choice"] == "fixed"
    assert c == pytest.approx(Ct, rel=tol) and d == pytest.approx(D_t, rel=tol)
    _, _, cdd, diag = fit_output(T, resid, X, Wd, Wdd, window, added_mass="zero")
    assert cdd == 0.0 and diag["fit_error_pulse"] > 1e3 * tol  # the added mass is missed
    X, Wd, Wdd, Ct, D_t, resid = _fit_data(C_Wddot=0.0)
    c, d, cdd, diag = fit_output(T, resid, X, Wd, Wdd, window)  # auto
    assert cdd == 0.0 and "dropped" in diag["added_mass_choice"]
    assert c == pytest.approx(Ct, rel=tol) and d == pytest.approx(D_t, rel=tol)
    with pytest.raises(ValueError, match="added_mass"):
        fit_output(T, resid, X, Wd, Wdd, window, added_mass="maybe")


def test_fit_weights_normalise_the_window_and_the_rest_separately():
    resid = np.where(T <= 0.2, 5.0, 0.1) * np.cos(T)
    window = T <= 0.2
    w = fit_weights(T, resid, window)
    rw = resid * w
    sum_sq = (rw[window] @ rw[window], rw[~window] @ rw[~window])
    assert sum_sq == pytest.approx((1.0, 1.0), rel=T.size * EPS)


def test_is_number():
    assert is_number(1) and is_number(2.5) and is_number(np.float64(0.1))
    assert not is_number(True) and not is_number("1") and not is_number(None)
