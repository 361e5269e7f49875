"""Pulse identification on known systems (synthetic pulse responses, not DNS), ERA conventions."""

import control
import numpy as np
import pytest
import scipy.linalg as sla
from conftest import (
    compressible_truth,
    pitch_truth,
    plunge_truth,
    pulse_data,
    response_dataset,
    theodorsen_c,
)

from flexwing import rom
from flexwing.maneuvers import LinearRamp, RampHold, Sinusoid
from flexwing.model import PulseModel
from flexwing.sysid import era, identify_pulse

OMEGA = np.logspace(-2, np.log10(30), 80)  # 0.01 < omega < 30 (c/U units)
MACH = 0.2


def _H(model, wrt="W"):
    mag, ph = rom.frequency_response(model, OMEGA, wrt=wrt)
    return np.squeeze(mag * np.exp(1j * np.deg2rad(ph)))


def freq_error(model, truth):
    """max over OMEGA of |H_id/H_true - 1| for W -> C_L."""
    return float(np.max(np.abs(_H(model) / _H(truth) - 1)))


def ramp_hold_error(model, truth, label):
    """Brunton's e on an independent ramp-hold (AIAA corners 1, 3, 4, 6; a = 11)."""
    m = RampHold(w_max=0.01, a=11.0, t1=1.0, t2=3.0, t3=4.0, t4=6.0)
    t = np.arange(0.0, 40.0, 0.01)
    return rom.relative_l2_error(rom.simulate(truth, t, {label: m}), rom.simulate(model, t, m))


def _with_fast_part(fast, C_W, lab):
    """Theodorsen-lagged quasi-steady lift C_W C(s) W plus a fast part driven by W_dot (a
    python-control system), as one eq. 5 StateSpace with states x..., W, W_dot."""
    Ac, Bc, Cc, Dc = theodorsen_c()
    nf = fast.nstates
    n = 4 + nf + 2
    A = np.zeros((n, n))
    A[:4, :4], A[:4, n - 2 : n - 1], A[n - 2, n - 1] = Ac, Bc, 1.0
    A[4 : 4 + nf, 4 : 4 + nf], A[4 : 4 + nf, n - 1 :] = fast.A, fast.B
    C = np.zeros((1, n))
    C[0, :4], C[0, 4 : 4 + nf], C[0, n - 2], C[0, n - 1] = C_W * Cc, fast.C, C_W * Dc, fast.D[0, 0]
    states = [f"x{i}_{lab}" for i in range(4 + nf)] + [f"W_{lab}", f"W_dot_{lab}"]
    return control.StateSpace(
        A, np.eye(n)[:, -1:], C, [[0.0]], inputs=[f"W_ddot_{lab}"], outputs=["C_L"], states=states
    )


def plateau_truth(C_W=6.0, mach=MACH, lab="mode1"):
    """Piston lift Dp = -8/(pi M) per W_dot held for tau = M/(1+M) (the leading-edge wave
    crossing the chord, Pade-6 delay) then dropping smoothly, plus Theodorsen-lagged C_W."""
    Dp, tau = -8 / (np.pi * mach), mach / (1 + mach)
    num, den = control.pade(tau, 6)
    fast = control.ss(Dp * (1 - control.tf(num, den) * control.tf([1], [tau / 4, 1]) ** 2))
    return _with_fast_part(fast, C_W, lab)


def lagged_truth(C_W=6.0, mach=MACH, eps=0.004, lab="mode1"):
    """compressible_truth with the piston lift smoothed by a lag eps (as a DNS grid smooths the
    wave fronts): the lag is faster than the pulse's tail, so it shows only during the pulse."""
    Dp, tau = -8 / (np.pi * mach), mach / (1 + mach)
    fast = control.ss(control.tf([Dp * tau, 0.0], np.polymul([tau, 1.0], [eps, 1.0])))
    return _with_fast_part(fast, C_W, lab)


def dns_grid(t_end=30.0):
    """The default campaign's pulse outputs: 1e-3 to t = 0.6, then 0.01 (to t = 30 there;
    Theodorsen's slowest pole needs longer to settle)."""
    return np.unique(np.concatenate([np.arange(0, 0.6, 1e-3), np.arange(0.6, t_end + 1e-9, 0.01)]))


DNS_PULSE = LinearRamp(w_max=0.0017453, a=100.0, t1=0.05, t2=0.06)  # config.yaml's pulse


# --------------------------------------------------------------------------- ERA conventions
def _random_discrete(n=4, seed=3, dt=0.1):
    rng = np.random.default_rng(seed)
    poles = np.exp(dt * np.array([-0.3, -1.0, -2.0 + 3j, -2.0 - 3j]))
    A = np.diag(poles[:2].real)
    A = sla.block_diag(A, [[poles[2].real, poles[2].imag], [-poles[2].imag, poles[2].real]])
    return control.ss(A, rng.normal(size=(n, 1)), rng.normal(size=(1, n)), [[0.7]], dt)


def _markov(sys, n):
    A, B, C, D = sys.A, sys.B, sys.C, sys.D
    out, x = [D[0, 0]], B
    for _ in range(n - 1):
        out.append((C @ x)[0, 0])
        x = A @ x
    return np.array(out)


def test_control_era_first_sample_is_D_and_default_hankel_is_2r():
    sysd = _random_discrete()
    Y = _markov(sysd, 17)  # 4r + 1 samples for r = 4
    model, S = control.eigensys_realization(Y[None, None, :], 4)
    assert model.D[0, 0] == pytest.approx(0.7)  # D is the first sample, not fitted
    # bound: eps per Markov parameter through the realisation's conditioning S[0] / S[r - 1]
    tol = Y.size * np.finfo(float).eps * S[0] / S[3] * np.abs(Y).max()
    np.testing.assert_allclose(_markov(model, 17), Y, rtol=0, atol=tol)
    with pytest.raises(ValueError):  # m = n = 2r by default: 4r + 1 samples needed
        control.eigensys_realization(Y[None, None, :16], 4)


def test_control_era_dt_scales_B_not_D():
    sysd = _random_discrete(dt=0.1)
    T = np.arange(40) * 0.1
    resp = control.impulse_response(sysd, T)  # unit-area impulse: u[0] = 1/dt
    YY = np.asarray(resp.outputs).reshape(1, 1, -1)
    ref = _markov(sysd, 40) / 0.1
    # bound: one rounding per step of x <- A x (A normal here), absolute against the largest
    # sample: the response oscillates through zero, where no relative tolerance holds
    eps = np.finfo(float).eps
    np.testing.assert_allclose(YY[0, 0, :], ref, rtol=0, atol=T.size * eps * np.abs(ref).max())
    model, S = control.eigensys_realization(YY, 4, dt=0.1)
    # bound: eps per Markov parameter through the realisation's conditioning S[0] / S[r - 1]
    tol = T.size * eps * S[0] / S[3] * np.abs(_markov(sysd, 40)).max()
    np.testing.assert_allclose(_markov(model, 40)[1:], _markov(sysd, 40)[1:], rtol=0, atol=tol)
    assert model.D[0, 0] == pytest.approx(0.7 / 0.1)  # D is NOT rescaled: off by 1/dt


# known-answer helpers of the ERA tests (the inverse of what ERA does)


def markov_from_discrete(Ad, Bd, Cd, n: int) -> np.ndarray:
    """Y[k] = Cd Ad^(k-1) Bd for k = 1..n (returned as an array of length n), via eigenvalues."""
    mu, V = np.linalg.eig(Ad)
    left = (Cd @ V).ravel()
    right = np.linalg.solve(V, Bd).ravel()
    k = np.arange(n)[:, None]
    with np.errstate(divide="ignore"):
        logmu = np.log(mu.astype(complex))
    P = np.exp(k * logmu[None, :]) if np.all(mu != 0) else mu[None, :] ** k
    return np.real(P @ (left * right))


def d2c_impulse_invariant(Ad: np.ndarray, dt: float) -> np.ndarray:
    """Continuous A with expm(A dt) = Ad (principal logarithm); ValueError if none is real.

    A discrete pole on the negative real axis (or at 0) has no real continuous counterpart.
    """
    mu = np.linalg.eigvals(Ad)
    bad = (np.abs(mu.imag) <= 1e-12 * np.abs(mu)) & (mu.real <= 0)
    if np.any(bad):
        raise ValueError(
            f"identified discrete pole(s) {mu[bad]} on the non-positive real axis: "
            "no real continuous-time model (order too high or dt_era too coarse)"
        )
    L = sla.logm(Ad)
    if np.iscomplexobj(L):
        if np.max(np.abs(L.imag)) > 1e-8 * max(np.max(np.abs(L.real)), 1.0):
            raise ValueError("matrix logarithm of the identified discrete model is not real")
        L = L.real
    return L / dt


def test_block_era_matches_control_on_consecutive_lags():
    sysd = _random_discrete()
    Y = _markov(sysd, 41)
    ref, S_ref = control.eigensys_realization(Y[None, None, :], 4, m=19, n=19)
    res = era.era_svd(Y, np.arange(20), np.arange(20))
    # bound: singular values of the same Hankel matrix, Weyl: n eps ||H||_2, absolute
    eps = np.finfo(float).eps
    np.testing.assert_allclose(res.s[:4], S_ref[:4], rtol=0, atol=res.s.size * eps * S_ref[0])
    Ad, Bd, Cd = era.era_realize(res, 4)
    # bound: eps per Markov parameter through the realisation's conditioning S[0] / S[r - 1]
    Yr = _markov(ref, 41)[1:]
    tol = Yr.size * eps * S_ref[0] / S_ref[3] * np.abs(Yr).max()
    np.testing.assert_allclose(markov_from_discrete(Ad, Bd, Cd, 40), Yr, rtol=0, atol=tol)


def test_block_era_exact_on_sparse_blocks_and_d2c():
    A = np.diag([-0.02, -0.5, -3.0])
    B, C, dt = np.ones((3, 1)), np.array([[1.0, -2.0, 0.5]]), 0.01
    Ad = sla.expm(A * dt)
    Y = np.concatenate([[0.0], markov_from_discrete(Ad, B * dt, C, 20001)])
    edges = era.block_edges((Y.size - 3) // 2, 200, 50)
    assert edges[:3].tolist() == [0, 1, 2] and edges.size <= 201
    res = era.era_svd(Y, edges, edges)
    # bound: the rounding of the block sums, eps times the four double-cumsum terms of each
    # entry (times its weight), in Frobenius norm; the exact matrix has rank 3, so
    # s[3] <= ||dH|| (Weyl)
    eps = np.finfo(float).eps
    P2 = np.concatenate([[0.0], np.cumsum(np.concatenate([[0.0], np.cumsum(Y)]))])
    a0, a1, b0, b1 = edges[:-1, None], edges[1:, None], edges[None, :-1], edges[None, 1:]
    terms = sum(np.abs(P2[1 + a + b]) for a in (a0, a1) for b in (b0, b1))
    dH = eps * np.linalg.norm(terms / np.sqrt(res.wr[:, None] * res.wc[None, :]))
    assert res.s[3] < dH
    Adi, Bdi, Cdi = era.era_realize(res, 3)
    Ac = d2c_impulse_invariant(Adi, dt)
    # bound: Bauer-Fike, |d mu| <= cond(V) ||dAd|| with ||dAd|| <= 2 (||dH0|| + ||dH1||) / s[r - 1],
    # through the logarithm (d lambda = d mu / (mu dt)), absolute
    mu, V = np.linalg.eig(Adi)
    tol = np.linalg.cond(V) * 4.0 * dH / res.s[2] / (np.abs(mu).min() * dt)
    np.testing.assert_allclose(
        np.sort(np.linalg.eigvals(Ac).real), [-3.0, -0.5, -0.02], rtol=0, atol=tol
    )
    with pytest.raises(ValueError, match="negative real|non-positive"):
        d2c_impulse_invariant(np.array([[-0.5]]), dt)


def test_real_modal_realization_matches_residues():
    lam = np.array([-0.5, -1.0 + 2.0j, -1.0 - 2.0j])
    rho = np.array([0.3, 0.2 - 0.7j, 0.2 + 0.7j])
    A, B, C = era.real_modal_realization(lam, rho)
    for s in (0.3j, 1.0 + 2.0j, 5.0):
        H = (C @ np.linalg.solve(s * np.eye(3) - A, B)).item()
        assert H == pytest.approx(np.sum(rho / (s - lam)), rel=1e-12)


# --------------------------------------------------------------------------- known systems
@pytest.fixture(scope="module")
def compressible_model(pulse_grid, paper_pulse):
    return identify_pulse(pulse_data(compressible_truth(), "mode1", pulse_grid, paper_pulse))


def test_compressible_known_answer(compressible_model):
    m, truth = compressible_model, compressible_truth()
    assert isinstance(m, PulseModel) and m.input == "mode1" and m.mach == MACH
    assert freq_error(m, truth) < 1e-3
    assert ramp_hold_error(m, truth, "mode1") < 1e-3
    # piston theory: instantaneous lift -(8/(k pi M)) per W_dot; the fast lift is a transient
    assert m.D_wdot == pytest.approx(-8 / (np.pi * MACH), rel=1e-4)
    assert m.diagnostics["piston_theory_D_wdot"] == pytest.approx(-8 / (np.pi * MACH))
    assert m.C_Wddot == 0.0
    assert m.C_W == pytest.approx(6.0 * (0.5 + 1.156e-4 / 2.325e-4), rel=1e-3)  # 6 C(0)
    assert m.order == 5  # 4 Theodorsen states + the piston relaxation
    assert m.diagnostics["pulse_error"] < 1e-3
    # eq. 5 structure: one input W_ddot, last two states W and W_dot
    ss = m.ss
    assert ss.ninputs == 1 and ss.noutputs == 1 and ss.nstates == m.order + 2
    assert list(ss.state_labels[-2:]) == ["W_mode1", "W_dot_mode1"]
    assert ss.A[-2, -1] == 1.0 and np.count_nonzero(ss.A[-2:, :]) == 1 and ss.B[-1, 0] == 1.0


def test_theodorsen_pitch_known_answer(pulse_grid, paper_pulse):
    truth = pitch_truth()
    m = identify_pulse(pulse_data(truth, "pitch", pulse_grid, paper_pulse))
    assert freq_error(m, truth) < 1e-3
    assert ramp_hold_error(m, truth, "pitch") < 1e-3
    assert m.C_Wddot == pytest.approx(np.pi / 8, rel=1e-6)  # -(pi/4) a, a = -1/2
    assert m.D_wdot == pytest.approx(np.pi, rel=1e-5)  # pi/2 + 2 pi C(inf) (1/2)(1/2 - a)
    assert m.C_W == pytest.approx(2 * np.pi * 0.99720, rel=1e-3)
    assert "kept" in m.diagnostics["added_mass_choice"]


def test_theodorsen_plunge_known_answer(pulse_grid, paper_pulse):
    truth = plunge_truth()
    m = identify_pulse(pulse_data(truth, "plunge", pulse_grid, paper_pulse))
    assert abs(m.C_W) < 1e-3  # a held displacement gives no lift
    assert m.C_Wddot == pytest.approx(-np.pi / 2, rel=1e-4)
    assert freq_error(m, truth) < 1e-3
    assert ramp_hold_error(m, truth, "plunge") < 1e-3


@pytest.mark.parametrize("seed", [0, 1])
def test_noise_compressible(pulse_grid, paper_pulse, seed):
    truth = compressible_truth()
    ds = pulse_data(truth, "mode1", pulse_grid, paper_pulse, noise=2e-3, seed=seed)
    m = identify_pulse(ds)
    assert freq_error(m, truth) < 0.03
    assert ramp_hold_error(m, truth, "mode1") < 0.02
    assert m.diagnostics["noise_std"] == pytest.approx(2e-3 * 0.106, rel=0.1)


def test_noise_pitch(pulse_grid, paper_pulse):
    truth = pitch_truth()
    m = identify_pulse(pulse_data(truth, "pitch", pulse_grid, paper_pulse, noise=2e-3, seed=5))
    assert freq_error(m, truth) < 0.03
    assert ramp_hold_error(m, truth, "pitch") < 0.02


@pytest.mark.parametrize("noise", [0.0, 1e-4])
def test_piston_plateau_with_delay(pulse_grid, paper_pulse, noise):
    """The fast lift lasts M/(1+M) before the wave leaves the chord: no finite-order answer,
    but the transient keeps it; noise is absolute (1 % of the steady lift)."""
    truth = plateau_truth()
    ds = response_dataset(truth, pulse_grid, {"mode1": paper_pulse}, mach=MACH)
    ds["cl"] = ds.cl + np.random.default_rng(1).normal(0.0, noise, pulse_grid.size)
    m = identify_pulse(ds)
    assert m.C_Wddot == 0.0
    assert m.D_wdot == pytest.approx(-8 / (np.pi * MACH), rel=0.02 if noise else 1e-4)
    assert freq_error(m, truth) < (0.06 if noise else 1e-3)
    assert ramp_hold_error(m, truth, "mode1") < (0.04 if noise else 1e-3)


def test_error_decreases_with_order(pulse_grid, paper_pulse, capsys):
    truth = compressible_truth()
    ds = pulse_data(truth, "mode1", pulse_grid, paper_pulse)
    errs = [freq_error(identify_pulse(ds, order=r), truth) for r in range(1, 6)]
    with capsys.disabled():
        print(
            "\nfrequency-response error vs order (compressible):",
            ", ".join(f"r={r}: {e:.2e}" for r, e in enumerate(errs, 1)),
        )
    assert all(b < a for a, b in zip(errs, errs[1:], strict=False))
    assert errs[0] > 0.5 and errs[-1] < 1e-4


@pytest.mark.parametrize("dt_out", [1e-3, 5e-3])
def test_impulsive_start_and_coarse_pulse_sampling(dt_out):
    """config.yaml's pulse (a = 100, t1 = 0.01 < 8/a: W_dot(0) = 22 % of its peak), sampled at
    the DNS output step; the identification uses the recorded W_dot as it is."""
    truth = compressible_truth()
    t = np.arange(0.0, 300.0 + 1e-9, dt_out)
    pulse = LinearRamp(w_max=0.0017453, a=100.0, t1=0.01, t2=0.02)
    m = identify_pulse(pulse_data(truth, "mode1", t, pulse))
    assert m.diagnostics["pulse_start_ratio"] == pytest.approx(0.219, abs=1e-3)
    assert freq_error(m, truth) < (1e-3 if dt_out < 2e-3 else 5e-3)
    assert m.diagnostics["pulse_error"] < 1e-4


def test_nonuniform_segments_and_irregular_sampling(paper_pulse):
    truth = compressible_truth()
    rng = np.random.default_rng(2)
    late = np.cumsum(rng.uniform(0.005, 0.01, 42000)) + 0.5  # to t > 300
    grid = np.unique(
        np.concatenate([np.arange(0, 0.05, 1e-4), np.arange(0.05, 0.5, 1e-3), late[late < 300]])
    )
    m = identify_pulse(pulse_data(truth, "mode1", grid, paper_pulse), dt_era=0.01)
    assert freq_error(m, truth) < 1e-3
    with pytest.raises(ValueError, match="non-uniform sampling"):
        identify_pulse(pulse_data(truth, "mode1", grid, paper_pulse), dt_era=0.004)


# --------------------------------------------------------------------------- refusals
def test_refuses_bad_data(pulse_grid, paper_pulse):
    truth = compressible_truth()
    ds = pulse_data(truth, "mode1", pulse_grid, paper_pulse)
    with pytest.raises(ValueError, match="lacks variable"):
        identify_pulse(ds.drop_vars("W_ddot"))
    with pytest.raises(ValueError, match=r"not settled.*drifts at"):
        identify_pulse(ds.isel(time=pulse_grid < 20.0))
    two = response_dataset(truth, pulse_grid[:2000], {"mode1": paper_pulse, "x": paper_pulse})
    with pytest.raises(ValueError, match="one input"):
        identify_pulse(two)
    t = np.arange(0, 100, 0.01)
    sine = response_dataset(truth, t, {"mode1": Sinusoid(amplitude=1e-3, omega=1.0)})
    with pytest.raises(ValueError, match="not a pulse"):
        identify_pulse(sine)
    rh = response_dataset(truth, t, {"mode1": RampHold(w_max=1e-3, a=11, t1=1, t2=3, t3=4, t4=6)})
    with pytest.raises(ValueError, match="not a pulse"):
        identify_pulse(rh)
    coarse = ds.isel(time=slice(None, None, 20))  # 2e-3 spacing: the 1e-3 pulse unresolved
    with pytest.raises(ValueError, match="not resolved"):
        identify_pulse(coarse)


def test_unstable_pole_is_an_error(pulse_grid, paper_pulse):
    """A growing oscillation (the settle check switched off) cannot give a stable model."""
    lab = "mode1"
    A = np.array([[0.02, 1.0, 0, 0], [-1.0, 0.02, 1.0, 0], [0, 0, 0, 1], [0, 0, 0, 0]])
    states = ["x0_mode1", "x1_mode1", "W_mode1", "W_dot_mode1"]
    truth = control.StateSpace(
        A,
        [[0], [0], [0], [1]],
        [[1.0, 0, 1.0, 0]],
        [[0]],
        inputs=["W_ddot_mode1"],
        outputs=["C_L"],
        states=states,
    )
    t = pulse_grid[pulse_grid < 50]
    ds = response_dataset(truth, t, {lab: paper_pulse})
    with pytest.raises(ValueError, match="unstable|no stable model"):
        identify_pulse(ds, settle_tol=1e9)
    with pytest.raises(ValueError, match="unstable"):
        identify_pulse(ds, order=2, settle_tol=1e9)


# ------------------------------------------------------------------- output-error refinement
def test_fast_lag_needs_pole_refinement():
    """A lag faster than the pulse's tail is invisible after the pulse: ERA alone (poles from
    the data after the pulse, feedthrough over the window) misses it; refining the poles on
    the whole record with the recorded W_dot recovers the system (config.yaml's pulse)."""
    truth = lagged_truth()
    ds = pulse_data(truth, "mode1", dns_grid(150.0), DNS_PULSE)
    plain = identify_pulse(ds, refine=False)
    m = identify_pulse(ds)
    assert plain.diagnostics["pulse_error"] > 0.01
    assert m.diagnostics["pulse_error"] < 1e-3
    assert m.diagnostics["refine_misfit"] < 0.1 * m.diagnostics["refine_misfit_era"]
    assert freq_error(m, truth) < 0.01
    assert ramp_hold_error(m, truth, "mode1") < 1e-3
    assert m.order <= 8  # 4 Theodorsen states + 2 fast ones (+ slack)


def test_refine_jacobian_matches_finite_differences():
    from flexwing.sysid import refine

    t = dns_grid()[:800]
    u = DNS_PULSE(t)[1]
    lam = np.array([-3.0, -0.7 + 2.0j, -0.7 - 2.0j, -40.0])
    X, _, _ = refine.modal_states(lam, t, u)
    r = np.array([1.0, -2.0, 0.5, 3.0]) @ X + 0.3 * u
    lam0 = np.array([-2.5, -0.8 + 1.8j, -0.8 - 1.8j, -30.0])
    res = refine.refine_poles(t, r, u, np.zeros_like(u), t <= 0.15, lam0, slowest=0.1, fastest=1e3)
    assert "termination condition is satisfied" in res.status  # converged, not out of nfev
    # bound: the optimiser's own xtol (refine_poles' 1e-6) on its parameters, the logarithms
    # of the rates and frequencies: relative on lambda, xtol (xtol + ||p||)
    p = np.log(np.abs(np.concatenate([lam.real[lam.imag >= 0], lam.imag[lam.imag > 0]])))
    tol = 1e-6 * (1e-6 + np.linalg.norm(p))
    np.testing.assert_allclose(np.sort_complex(res.lam), np.sort_complex(lam), rtol=tol)
    assert res.cost < 1e-6 * res.cost0


# ------------------------------------------------------------------------------- the options
def test_options_are_the_defaults_with_the_named_ones_replaced():
    from flexwing.sysid import IdentifyOptions

    assert IdentifyOptions.build() == IdentifyOptions()
    assert IdentifyOptions.build(refine=False, dt_era=0.01) == IdentifyOptions(
        refine=False, dt_era=0.01
    )
    base = IdentifyOptions(refine=False)
    assert IdentifyOptions.build(base, hankel_size=80) == IdentifyOptions(
        refine=False, hankel_size=80
    )


def test_an_unknown_option_is_refused_by_name():
    with pytest.raises(TypeError, match="unknown option 'hankle_size'"):
        identify_pulse(None, hankle_size=80)


def test_an_options_object_identifies_as_its_keywords(pulse_grid, paper_pulse):
    from flexwing.sysid import IdentifyOptions

    ds = pulse_data(pitch_truth(), "pitch", pulse_grid, paper_pulse)
    by_keywords = identify_pulse(ds, refine=False, max_order=8)
    by_object = identify_pulse(ds, options=IdentifyOptions(refine=False), max_order=8)
    for name in ("A", "B", "C"):
        np.testing.assert_array_equal(getattr(by_object, name), getattr(by_keywords, name))
    assert (by_object.C_W, by_object.C_Wdot) == (by_keywords.C_W, by_keywords.C_Wdot)


# --------------------------------------------------------------------------- +W / -W pairs
def test_the_odd_part_of_a_pulse_pair_removes_an_even_order_part_exactly():
    """A known linear response (the compressible truth) plus an even-order part q(t) (a fixed
    multiple of the response squared, as a base incidence adds): the pair's odd part is the
    linear response to round-off, its identification recovers C_W as the linear data's does,
    and the single +W pulse's does not; `even_fraction` reports the part removed."""
    from flexwing.maneuvers import LinearRamp
    from flexwing.sysid import odd_part

    truth, t = compressible_truth(), dns_grid(300.0)  # Theodorsen settles slowly
    minus_pulse = LinearRamp(w_max=-DNS_PULSE.w_max, a=DNS_PULSE.a, t1=DNS_PULSE.t1,
                             t2=DNS_PULSE.t2)  # fmt: skip
    lin = response_dataset(truth, t, {"mode1": DNS_PULSE}, mach=0.2, reynolds=100.0)
    neg = response_dataset(truth, t, {"mode1": minus_pulse}, mach=0.2, reynolds=100.0)
    # a linear simulation of -u is the negated one of u: every product changes sign exactly
    # (measured: equal to the bit); 1e-15 is ~eps of the peak |cl| 0.96
    np.testing.assert_allclose(neg.cl.values, -lin.cl.values, rtol=0, atol=1e-15)
    q = 3.0 * lin.cl.values**2 / np.max(np.abs(lin.cl.values))  # even in W
    plus, minus = lin.copy(), neg.copy()
    plus["cl"], minus["cl"] = lin.cl + q, neg.cl + q
    odd = odd_part(plus, minus)
    np.testing.assert_allclose(odd.cl.values, lin.cl.values, rtol=0, atol=1e-15)
    assert odd.attrs["paired"] == 1
    assert odd.attrs["even_fraction"] == pytest.approx(
        np.linalg.norm(q) / np.linalg.norm(plus.cl.values), rel=1e-12
    )
    m_lin, m_odd, m_plus = (identify_pulse(d) for d in (lin, odd, plus))
    assert m_odd.C_W == pytest.approx(m_lin.C_W, rel=1e-9)
    assert abs(m_plus.C_W / m_lin.C_W - 1) > 1e-3  # the even part biases a single pulse


def test_a_pair_that_is_not_plus_and_minus_of_one_case_is_refused():
    from flexwing.sysid import PairError, odd_part

    t = dns_grid(5.0)
    truth = compressible_truth()
    plus = response_dataset(truth, t, {"mode1": DNS_PULSE}, mach=0.2, reynolds=100.0)
    with pytest.raises(PairError, match="W are not of opposite sign"):
        odd_part(plus, plus)
    other = plus.isel(time=slice(0, -1))
    with pytest.raises(PairError, match="output times"):
        odd_part(plus, other)
