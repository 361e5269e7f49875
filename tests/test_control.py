"""Control-oriented facts on identified known systems: RHP zero, inverse response, delay."""

import control
import numpy as np
import pytest
from conftest import compressible_truth, pitch_truth, response_dataset

from flexwing import rom
from flexwing.control import control_facts
from flexwing.sysid import identify_pulse

MACH = 0.2


def _identify(truth, label, grid, pulse):
    return identify_pulse(response_dataset(truth, grid, {label: pulse}, mach=MACH))


def _truth_zeros(truth):
    """Zeros of W_ddot -> C_L (= those of W -> C_L), from the transfer function numerator."""
    num = np.asarray(control.ss2tf(truth).num[0][0], dtype=float)
    num = np.trim_zeros(np.where(np.abs(num) < 1e-12 * np.abs(num).max(), 0.0, num), "f")
    return np.roots(num)


def _truth_dc_gain(truth):
    """Steady C_L per unit W of an eq. 5 system W_ddot -> C_L (states ..., W, W_dot): with W and
    W_dot as inputs of the other states, the DC gain C(-A)^-1 B + D of its W channel."""
    n = truth.nstates - 2
    A, C = np.asarray(truth.A), np.asarray(truth.C)
    return float(control.dcgain(control.ss(A[:n, :n], A[:n, n : n + 1], C[:, :n], C[:, n : n + 1])))


def _c_w_bound(m, grid):
    """Relative error bound of an identified C_W (the settled final lift over W): the settling
    left, estimated from above by the identification (settle_residual), plus the round-off of
    the least-squares line through the n tail samples it is read from (n eps)."""
    n_tail = np.count_nonzero(grid >= grid[-1] - m.diagnostics["tail_duration"])
    return m.diagnostics["settle_residual"] + n_tail * np.finfo(float).eps


def delay_truth(C_W=-10.0, tau=0.5, lag=0.2, lab="mode2"):
    """Even-mode-like: H_W = C_W Pade_3(e^{-tau s}) / (lag s + 1), no instantaneous lift."""
    num, den = control.pade(tau, 3)
    hw = control.ss(C_W * control.tf(num, den) * control.tf([1.0], [lag, 1.0]))
    n = hw.nstates
    A = np.zeros((n + 2, n + 2))
    A[:n, :n], A[:n, n : n + 1], A[n, n + 1] = hw.A, hw.B, 1.0
    C = np.hstack([hw.C, hw.D, [[0.0]]])
    states = [f"x{i}_{lab}" for i in range(n)] + [f"W_{lab}", f"W_dot_{lab}"]
    return control.StateSpace(
        A,
        np.eye(n + 2)[:, -1:],
        C,
        [[0.0]],
        inputs=[f"W_ddot_{lab}"],
        outputs=["C_L"],
        states=states,
    )


def test_odd_mode_rhp_zero_and_inverse_response(pulse_grid, paper_pulse):
    truth = compressible_truth()
    m = _identify(truth, "mode1", pulse_grid, paper_pulse)
    f = control_facts(m)
    assert f["rhp_zeros"] and f["inverse_response"]
    z_true = _truth_zeros(truth)
    z_true = z_true[z_true.real > 0]
    assert z_true.size == 1 and f["rhp_zero_values"].size == 1
    assert f["rhp_zero_values"][0].real == pytest.approx(z_true[0].real, rel=1e-4)
    # the steady lift per unit W of the truth, C(-A)^-1 B + D of its W-driven part (not the
    # identified C_W that dc_gain reports): equal to what the pulse's tail leaves unsettled, of
    # which the identification's settle_residual is an upper estimate (slope x record length,
    # 8.7 times the remaining change of the slowest truth pole over the 300 c/U record)
    # plus the round-off of the tail's line fit
    dc_truth = _truth_dc_gain(truth)
    assert f["dc_gain"] == pytest.approx(dc_truth, rel=_c_w_bound(m, pulse_grid), abs=0)
    assert f["hf_power"] == 1 and f["hf_coefficient"] == pytest.approx(-8 / (np.pi * MACH), 1e-4)
    # poles are ill-conditioned (0.3 % off) although the response matches to 1e-5
    np.testing.assert_allclose(
        np.sort(f["poles"].real), np.sort(np.linalg.eigvals(truth.A[:5, :5]).real), rtol=1e-2
    )
    assert not f["delay_like"]
    assert abs(f["hf_phase_deg"] + 90) < 10  # ~ i w D_wdot with D_wdot < 0


def test_pitch_minimum_phase_added_mass(pulse_grid, paper_pulse):
    f = control_facts(_identify(pitch_truth(), "pitch", pulse_grid, paper_pulse))
    assert not f["rhp_zeros"] and not f["inverse_response"]
    assert f["hf_power"] == 2 and f["hf_coefficient"] == pytest.approx(np.pi / 8, rel=1e-6)


def test_even_mode_delay(pulse_grid, paper_pulse):
    truth = delay_truth()
    grid = pulse_grid[pulse_grid <= 60.0]
    m = _identify(truth, "mode2", grid, paper_pulse)
    f = control_facts(m)
    assert f["delay_like"] and abs(f["D_wdot"]) < 1e-3
    assert _truth_dc_gain(truth) == pytest.approx(-10.0, rel=1e-12)  # Pade and lag: DC gain 1
    assert f["dc_gain"] == pytest.approx(-10.0, rel=_c_w_bound(m, grid), abs=0)
    assert f["delay_allpass"] == pytest.approx(0.5, rel=0.02)  # the Pade delay tau
    assert f["delay_group"] == pytest.approx(0.5 + 0.2, rel=0.02)  # tau + lag
    assert f["rhp_zeros"]


def test_facts_of_combined_model(pulse_grid, paper_pulse):
    grid = pulse_grid[pulse_grid <= 60.0]
    m = _identify(delay_truth(), "mode2", grid, paper_pulse)
    facts = control_facts(rom.combine([m]))
    assert list(facts) == ["mode2"] and facts["mode2"]["delay_like"]
    with pytest.raises(ValueError):
        control_facts(m.ss)
