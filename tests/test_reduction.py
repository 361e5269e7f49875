"""flexwing.reduction: balanced truncation of the identified models' transient part, checked
against the Gramians directly and against Glover's H-infinity error bound; the order table
against known-answer data (synthetic, not DNS)."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg as sla
from conftest import compressible_truth, response_dataset

from flexwing.maneuvers import LinearRamp
from flexwing.model import PulseModel
from flexwing.reduction import (
    balanced_truncation,
    hankel_singular_values,
    reduce_model,
    reduction_table,
    smallest_order,
)
from flexwing.sysid import identify_pulse


def _random_stable(n=8, seed=4):
    rng = np.random.default_rng(seed)
    poles = -np.logspace(-1, 1.5, n)
    V = rng.standard_normal((n, n))
    A = V @ np.diag(poles) @ np.linalg.inv(V)
    return A, rng.standard_normal((n, 1)), rng.standard_normal((1, n))


def _tf(A, B, C, w):
    n = A.shape[0]
    return np.array([(C @ np.linalg.solve(1j * wi * np.eye(n) - A, B)).item() for wi in w])


def test_hankel_singular_values_are_those_of_the_gramians():
    A, B, C = _random_stable()
    Wc = sla.solve_continuous_lyapunov(A, -B @ B.T)
    Wo = sla.solve_continuous_lyapunov(A.T, -C.T @ C)
    # the reference: the eigenvalues of the symmetric Lc^T Wo Lc (Lc the Cholesky factor of Wc)
    # are the squared Hankel singular values; eigvalsh keeps them to about 1e-8 here. The
    # eigenvalues of the unsymmetric product Wc Wo were 1.9e-6 off for the smallest one on an
    # AMD EPYC host, where a 40-digit (mpmath) reference put hankel_singular_values within 5e-11
    Lc = sla.cholesky(0.5 * (Wc + Wc.T), lower=True)
    ref = np.sqrt(np.sort(np.linalg.eigvalsh(Lc.T @ Wo @ Lc))[::-1])
    # bound: both start from the same Gramians, so the round-off is that of the eigenproblem,
    # n eps ||Wc|| ||Wo|| on the squares (Weyl), halved over sigma by the square root
    n, eps = A.shape[0], np.finfo(float).eps
    tol = n * eps * np.linalg.norm(Wc, 2) * np.linalg.norm(Wo, 2) / (2.0 * ref)
    np.testing.assert_array_less(np.abs(hankel_singular_values(A, B, C) - ref), tol)


def test_truncation_error_is_within_glovers_bound_and_full_order_is_exact():
    A, B, C = _random_stable()
    w = np.logspace(-3, 3, 2000)
    G = _tf(A, B, C, w)
    for r in (1, 3, 5, 8):
        Ar, Br, Cr, s = balanced_truncation(A, B, C, r)
        assert np.max(np.linalg.eigvals(Ar).real) < 0  # balanced truncation keeps stability
        err = np.max(np.abs(G - _tf(Ar, Br, Cr, w)))
        bound = 2.0 * np.sum(s[r:])
        assert err <= bound * (1 + 1e-6) + 1e-10  # the bound, up to the round-off of the sweep
        if r == 8:
            assert err < 1e-9 * np.max(np.abs(G))
    with pytest.raises(ValueError, match="stable"):
        balanced_truncation(-A, B, C, 2)
    with pytest.raises(ValueError, match="order"):
        balanced_truncation(A, B, C, 9)


@pytest.fixture(scope="module")
def identified(pulse_grid, paper_pulse):
    """A model identified from a known-answer compressible system (order 5-7) and its pulse."""
    truth = compressible_truth()
    ds = response_dataset(truth, pulse_grid, {"mode1": paper_pulse}, mach=0.2)
    return identify_pulse(ds), ds


def test_reduced_model_keeps_the_quasi_steady_coefficients(identified):
    model, _ = identified
    r = model.order - 1
    red = reduce_model(model, r)
    assert isinstance(red, PulseModel) and red.order == r and red.A.shape == (r, r)
    assert (red.C_W, red.C_Wdot, red.C_Wddot) == (model.C_W, model.C_Wdot, model.C_Wddot)
    assert red.diagnostics["reduced_from_order"] == model.order
    assert "balanced truncation" in red.order_reason


def test_reduction_table_measures_each_order_against_the_data(identified):
    """Against the (noise-free) pulse the full order reproduces the data as identified, the
    error falls with the order to the full model's, and the smallest adequate order follows
    the threshold."""
    model, ds = identified
    table = reduction_table(model, ds)
    assert list(table["order"]) == list(range(1, model.order + 1))
    full = table["pulse_error"].iloc[-1]
    assert full == pytest.approx(model.diagnostics["pulse_error"], rel=1e-6)
    # one state cannot carry both the piston relaxation and the circulatory lag of the truth
    assert table["pulse_error"].iloc[0] > 0.05
    # hsv_discarded_sum and the reduction error per order, the full one included, against
    # independently computed norms: test_reduction_norms.py
    r = smallest_order(table, {"pulse_error_max": 0.05})
    assert table.loc[table["order"] == r, "pulse_error"].item() <= 0.05
    assert all(table.loc[table["order"] < r, "pulse_error"] > 0.05)
    assert smallest_order(table, {"pulse_error_max": 0.0}) == model.order
    # the inverse-response zero of the truth survives at every adequate order
    assert (table.loc[table["order"] >= r, "n_rhp_zeros"] >= 1).all()


def test_reduced_model_lift_error_is_within_glovers_bound_in_time(identified):
    """The lift error of every reduced order under a smooth maneuver obeys the time-domain
    form of Glover's bound, ||C_L - C_L,r||_2 <= 2 sum(discarded HSV) ||W_ddot||_2 (the
    quasi-steady and added-mass lift are the same in both, so the error is the transient's)."""
    from flexwing.rom import simulate

    model, _ = identified
    t = np.linspace(0, 60, 12001)
    ramp = LinearRamp(w_max=1e-3, a=5.0, t1=1.0, t2=3.0)
    full = simulate(model, t, ramp)
    wdd_norm = np.sqrt(np.trapezoid(ramp(t)[2] ** 2, t))
    for r in range(1, model.order):
        red = reduce_model(model, r)
        err = np.sqrt(np.trapezoid((full - simulate(red, t, ramp)) ** 2, t))
        bound = 2.0 * red.diagnostics["hsv_discarded_sum"] * wdd_norm
        # the bound, up to the trapezoid rule's error on 12 001 samples (well under 1e-3)
        assert err <= bound * (1 + 1e-3), (r, err, bound)


def test_full_order_reduction_is_the_balanced_realisation_of_a_badly_scaled_model():
    """At the model's own order reduce_model returns the balanced realisation, whatever the
    scaling of the identified states (a state scaled by 1e6 gave the servo's Riccati solver an
    unsolvable problem): the same transfer function, equal diagonal Gramians (the Hankel
    singular values) and so, from the two Lyapunov equations with Wc = Wo = diag(hsv),
    ||B||_F^2 = -2 tr(A Sigma) = ||C||_F^2. Tolerances: round-off of the balancing
    transformation T (eps cond(T)) through the conditioning of the resolvent and of the
    Lyapunov operator, absolute against the largest singular value."""
    A, B, C = _random_stable()
    S = np.diag(np.logspace(0, 6, A.shape[0]))  # states of scales 1 ... 1e6
    As, Bs, Cs = np.linalg.solve(S, A @ S), np.linalg.solve(S, B), C @ S
    assert np.linalg.norm(Cs) > 1e5
    model = PulseModel(A=As, B=Bs, C=Cs, C_W=1.0, C_Wdot=0.5, C_Wddot=0.0,
                       hsv=np.zeros(A.shape[0]), order=A.shape[0], order_reason="test",
                       diagnostics={}, input="mode1", mach=0.2)  # fmt: skip
    bal = reduce_model(model, model.order)
    n, eps, eye = A.shape[0], np.finfo(float).eps, np.eye(A.shape[0])
    # T: the balancing transformation of the well-scaled (A, B, C), of which the model is a
    # diagonal rescaling (exact but for one rounding per entry); square-root method
    Lc0, Lo0 = (sla.cholesky(sla.solve_continuous_lyapunov(M, -N @ N.T), lower=True)
                for M, N in ((A, B), (A.T, C.T)))  # fmt: skip
    _, s0, Vt0 = np.linalg.svd(Lo0.T @ Lc0)
    cond_T = np.linalg.cond(Lc0 @ Vt0.T / np.sqrt(s0))
    w = np.logspace(-3, 3, 400)
    G = _tf(A, B, C, w)
    # bound: the realisation's round-off n eps cond(T), amplified by the resolvent's conditioning
    cond_R = max(np.linalg.cond(1j * wi * eye - bal.A) for wi in w)
    assert np.max(np.abs(_tf(bal.A, bal.B, bal.C, w) - G)) < (
        n * eps * cond_T * cond_R * np.max(np.abs(G))
    )
    Wc = sla.solve_continuous_lyapunov(bal.A, -bal.B @ bal.B.T)
    Wo = sla.solve_continuous_lyapunov(bal.A.T, -bal.C.T @ bal.C)
    hsv = hankel_singular_values(A, B, C)
    # bound: round-off of the realisation, n eps cond(T), through the Lyapunov operator
    # I (x) A + A (x) I (condition cond_L), absolute, relative to the largest Gramian entry
    cond_L = np.linalg.cond(np.kron(eye, bal.A) + np.kron(bal.A, eye))
    tol = n * eps * cond_T * cond_L * hsv.max()
    np.testing.assert_allclose(np.diag(Wc), hsv, rtol=0, atol=tol)
    np.testing.assert_allclose(Wc, Wo, rtol=0, atol=tol)
    # ||B||_F^2 - ||C||_F^2 = -2 tr(A (Wc - Wo)) <= 2 ||A||_F ||Wc - Wo||_F <= 2 ||A||_F n tol
    nB2, nC2 = np.linalg.norm(bal.B) ** 2, np.linalg.norm(bal.C) ** 2
    assert abs(nB2 - nC2) <= 2.0 * np.linalg.norm(bal.A) * n * tol
    assert "balanced realisation" in bal.order_reason


def test_an_unstable_truncation_of_a_stable_model_is_named():
    """The committed converged mode-3 model (order 20, one Hankel singular value at round-off)
    truncates to an unstable transient at 12 states: reduce_model warns, naming the input and
    the order; its stable truncation to 8 states does not."""
    import warnings
    from pathlib import Path

    from flexwing import reduction, rom

    path = Path(__file__).resolve().parents[1] / "docs/results/converged/models/mode3.nc"
    m = rom.load_model(path)
    assert np.max(np.linalg.eigvals(m.A).real) < 0
    with pytest.warns(RuntimeWarning, match="mode3: the balanced truncation to 12 states"):
        reduction.reduce_model(m, 12)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        r = reduction.reduce_model(m, 8)
    assert np.max(np.linalg.eigvals(r.A).real) < 0
