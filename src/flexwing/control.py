"""Control-oriented facts of a reduced-order model (paper "Validation and Model Performance").

Transfer function from W to C_L (eq. 5 times s^2):
H_W(s) = C_W + C_Wdot s + C_Wddot s^2 + s^2 C (sI - A)^-1 B.
Odd modes: right-half-plane zero / inverse response (high-frequency lift opposite to the
steady one); even modes: a small instantaneous response that acts like a time delay.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg as sla

from .model import PulseModel
from .rom import Rom, frequency_response

__all__ = ["control_facts", "transmission_zeros"]


def transmission_zeros(model: PulseModel) -> np.ndarray:
    """Finite zeros of H_W (= those of the eq. 5 system W_ddot -> C_L), Rosenbrock pencil."""
    ss = model.ss
    A, B, C, D = (np.asarray(M, dtype=float) for M in (ss.A, ss.B, ss.C, ss.D))
    n = A.shape[0]
    M = np.block([[A, B], [C, D]])
    N = np.zeros_like(M)
    N[:n, :n] = np.eye(n)
    z = sla.eigvals(M, N)
    # the pencil's infinite eigenvalues come out as inf or as huge finite numbers
    big = 1e8 * max(1.0, float(np.max(np.abs(np.linalg.eigvals(A)), initial=0.0)))
    z = z[np.isfinite(z) & (np.abs(z) < big)]
    return z[np.argsort(-z.real)]


def control_facts(
    model: PulseModel | Rom,
    *,
    rhp_tol: float = 1e-9,
    delay_tol: float = 0.05,
    omega_hf: float | None = None,
) -> dict:
    """Poles, zeros, RHP-zero flag, DC gain, high-frequency behaviour and delay estimates.

    For a Rom, a dict of facts per input label. Keys (PulseModel): ``poles`` (transient A),
    ``zeros``, ``rhp_zeros`` (bool), ``dc_gain`` (= C_W), ``hf_coefficient`` and ``hf_power``
    (H_W ~ hf_coefficient (i w)^hf_power as w -> inf), ``hf_gain``/``hf_phase_deg`` at
    ``omega_hf`` (default 10x the fastest pole), ``inverse_response`` (high-frequency and steady
    lift of opposite sign), ``delay_group`` (low-frequency group delay -C_Wdot/C_W),
    ``delay_allpass`` (sum of 2 Re z/|z|^2 over RHP zeros: the Pade reading of a delay) and
    ``delay_like`` (no added mass and |D_wdot| < ``delay_tol`` |C_W| x 1 convective time).
    """
    if isinstance(model, Rom):
        return {
            m.input: control_facts(m, rhp_tol=rhp_tol, delay_tol=delay_tol, omega_hf=omega_hf)
            for m in model.models
        }
    if not isinstance(model, PulseModel):
        raise ValueError(f"control_facts takes a PulseModel or Rom, got {type(model).__name__}")
    poles = np.linalg.eigvals(model.A) if model.order else np.zeros(0, complex)
    zeros = transmission_zeros(model)
    rhp = zeros[zeros.real > rhp_tol * np.maximum(1.0, np.abs(zeros))]
    D = model.D_wdot
    if model.C_Wddot != 0.0:
        hf_coef, hf_pow = model.C_Wddot, 2
    else:
        hf_coef, hf_pow = D, 1
    if omega_hf is None:
        omega_hf = 10.0 * float(np.max(np.abs(poles))) if poles.size else 10.0
    mag, ph = frequency_response(model, np.array([omega_hf]), wrt="W")
    C_W = model.C_W
    return {
        "input": model.input,
        "poles": poles,
        "zeros": zeros,
        "rhp_zeros": bool(rhp.size),
        "rhp_zero_values": rhp,
        "dc_gain": float(C_W),
        "hf_coefficient": float(hf_coef),
        "hf_power": int(hf_pow),
        "D_wdot": float(D),
        "omega_hf": float(omega_hf),
        "hf_gain": float(mag[0]),
        "hf_phase_deg": float(ph[0]),
        "inverse_response": bool(np.sign(hf_coef) * np.sign(C_W) < 0),
        "delay_group": float(-model.C_Wdot / C_W) if C_W != 0 else np.nan,
        "delay_allpass": float(np.sum(2.0 * rhp.real / np.abs(rhp) ** 2)) if rhp.size else 0.0,
        "delay_like": bool(model.C_Wddot == 0.0 and abs(D) < delay_tol * abs(C_W)),
    }
