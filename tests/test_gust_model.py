"""The gust's lift model (flexwing.disturbance) and its identification from a gust record
(flexwing.sysid.gust): exact and analytic references."""

from __future__ import annotations

import control
import numpy as np
import pytest
from bounds import gust_fit_tols, record_least_squares

import flexwing.sysid.gust
from flexwing.disturbance import KUSSNER, GustLiftModel, load_gust_model, save_gust_model
from flexwing.dns.boundaries import Gust
from flexwing.sysid.gust import identify_gust


def _gust_record(model, dt=0.01, t_end=17.0):
    """The campaign's gust (w_g/U 0.01, 6 c, front at x = -3) at the leading edge."""
    t = np.arange(0.0, t_end + dt / 2, dt)
    v = Gust(amplitude=0.01, length=6.0, x_start=-3.0).at_leading_edge(t)
    return t, v, model.response(t, v)


def test_kussner_function_and_the_model_step_response():
    """Reference: Sears & Sparks' psi(s) = 1 - 0.5 e^-0.13 s - 0.5 e^-s, s = 2 t (semi-chords),
    and the model's response to a unit step in v, gain psi(t), to 1e-12 (exact integrator)."""
    t = np.linspace(0.0, 30.0, 3001)
    s = 2.0 * t
    np.testing.assert_allclose(KUSSNER.psi(t), 1 - 0.5 * np.exp(-0.13 * s) - 0.5 * np.exp(-s),
                               rtol=0, atol=1e-15)  # fmt: skip
    assert KUSSNER.psi([0.0])[0] == 0.0 and KUSSNER.gain == pytest.approx(2 * np.pi)
    step = KUSSNER.response(t, np.ones_like(t))
    np.testing.assert_allclose(step, KUSSNER.gain * KUSSNER.psi(t), rtol=0, atol=1e-12)
    # the state space is the same transfer function: its DC gain is the gain
    assert float(control.dcgain(KUSSNER.ss)) == pytest.approx(2 * np.pi, rel=1e-12)


def test_identify_gust_recovers_a_known_model_exactly(monkeypatch):
    """A record made by a known two-lag model (not Kussner's) of the campaign's 1 - cos gust:
    every start of the optimiser converges, and the fit returns its gain, weights and rates
    and a misfit of round-off size, to the bounds of the optimiser's own final state
    (tests/bounds.py: its gradient and Jacobian, and the data's rounding)."""
    fits = record_least_squares(monkeypatch, flexwing.sysid.gust)
    truth = GustLiftModel(4.2, [0.3, 0.7], [0.4, 3.0])
    t, v, cl = _gust_record(truth)
    got = identify_gust(t, v, cl)
    tol_x, tol_c, tol_misfit = gust_fit_tols(fits, t, v, cl)
    # the rates relative to tol_x (x = log b); gain = sum c and a = c / gain (positive weights:
    # ||c||_1 = gain) relative to tol_c
    assert got.gain == pytest.approx(4.2, rel=tol_c)
    np.testing.assert_allclose(got.weights, [0.3, 0.7], rtol=0, atol=2 * tol_c)
    np.testing.assert_allclose(got.rates, [0.4, 3.0], rtol=tol_x)
    assert got.info["nrmse"] < tol_misfit
    assert got.info["gain_over_2pi"] == pytest.approx(4.2 / (2 * np.pi), rel=tol_c)
    # Kussner's own record is Kussner's function: no difference in psi; bound: psi =
    # 1 - sum a_i exp(-b_i t) moves by |da_i| + a_i (b_i t exp(-b_i t)) dx_i <= 2 tol_c + tol_x / e
    fits.clear()
    record = _gust_record(KUSSNER)
    k = identify_gust(*record)
    tol_x, tol_c, _ = gust_fit_tols(fits, *record)
    assert k.info["psi_max_diff_kussner"] < 2 * (2 * tol_c + tol_x / np.e)


def test_identify_gust_fails_on_a_record_without_a_gust():
    t = np.linspace(0.0, 10.0, 200)
    with pytest.raises(ValueError, match="gust"):
        identify_gust(t, np.zeros_like(t), np.ones_like(t))
    with pytest.raises(ValueError, match="one length"):
        identify_gust(t, np.ones(10), np.ones_like(t))
    with pytest.raises(ValueError, match="sum to 1"):
        GustLiftModel(1.0, [0.5, 0.6], [1.0, 2.0])


def test_gust_model_file_round_trip(tmp_path):
    m = GustLiftModel(4.0, [0.25, 0.75], [0.3, 2.5], {"nrmse": 0.01, "n_lags": 2})
    path = save_gust_model(m, tmp_path / "gust_model.nc", attrs={"mach": 0.2})
    back = load_gust_model(path)
    assert back.gain == m.gain and back.info["nrmse"] == 0.01 and back.info["mach"] == 0.2
    np.testing.assert_array_equal(back.weights, m.weights)
    np.testing.assert_array_equal(back.rates, m.rates)
