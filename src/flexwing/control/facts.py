"""Control-oriented facts of a reduced-order model (paper "Validation and Model Performance").

Transfer function from W to C_L (eq. 5 times s^2):
H_W(s) = C_W + C_Wdot s + C_Wddot s^2 + s^2 C (sI - A)^-1 B.
Odd modes: right-half-plane zero / inverse response (high-frequency lift opposite to the
steady one); even modes: a small instantaneous response that acts like a time delay.

Zeros from the Rosenbrock pencil: :func:`transmission_zeros` of a model, and
:func:`transmission_zeros_of` a sampled plant (the non-minimum-phase ones common to all its
channels).
"""

from __future__ import annotations

import control
import numpy as np
import scipy.linalg as sla

from ..lti import RHP_TOL, rhp_zeros
from ..model import PulseModel
from ..rom import Rom, frequency_response

__all__ = ["control_facts", "transmission_zeros", "transmission_zeros_of"]


def _pencil_eigenvalues(A, B, C, D) -> np.ndarray:
    """Generalised eigenvalues of the Rosenbrock pencil [[A, B], [C, D]] - s [[I, 0], [0, 0]]
    of a single-input, single-output realisation (its finite ones are the zeros)."""
    n = A.shape[0]
    M = np.block([[A, B], [C, D]])
    N = np.zeros_like(M)
    N[:n, :n] = np.eye(n)
    return sla.eigvals(M, N)


def transmission_zeros(model: PulseModel) -> np.ndarray:
    """Finite zeros of H_W (= those of the eq. 5 system W_ddot -> C_L), Rosenbrock pencil.

    Parameters
    ----------
    model : PulseModel
        The eq. 5 model.

    Returns
    -------
    ndarray
        The finite zeros, complex, by decreasing real part.
    """
    ss = model.ss
    A, B, C, D = (np.asarray(M, dtype=float) for M in (ss.A, ss.B, ss.C, ss.D))
    z = _pencil_eigenvalues(A, B, C, D)
    # the pencil's infinite eigenvalues come out as inf or as huge finite numbers
    big = 1e8 * max(1.0, float(np.max(np.abs(np.linalg.eigvals(A)), initial=0.0)))
    z = z[np.isfinite(z) & (np.abs(z) < big)]
    return z[np.argsort(-z.real)]


def transmission_zeros_of(sys: control.StateSpace) -> np.ndarray:
    """Finite transmission zeros of a discrete square or single-output system outside the unit
    circle (non-minimum-phase), from the Rosenbrock pencil; for several inputs, the zeros
    common to all channels (a zero of every column).

    Parameters
    ----------
    sys : control.StateSpace
        A discrete system (a sampled plant).

    Returns
    -------
    ndarray
        The non-minimum-phase zeros (|z| > 1), complex; those common to all inputs.
    """
    A, B, C, D = (np.asarray(M, float) for M in (sys.A, sys.B, sys.C, sys.D))
    common = None
    for j in range(B.shape[1]):
        z = _pencil_eigenvalues(A, B[:, j : j + 1], C, D[:, j : j + 1])
        z = z[np.isfinite(z) & (np.abs(z) < 1e8)]
        z = z[np.abs(z) > 1.0 + 1e-9]
        if common is None:
            common = z
        else:
            common = np.array([v for v in common if np.min(np.abs(z - v), initial=np.inf)
                               < 1e-6 * max(1.0, abs(v))])  # fmt: skip
    return np.zeros(0, complex) if common is None else common


def control_facts(
    model: PulseModel | Rom,
    *,
    rhp_tol: float = RHP_TOL,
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

    Parameters
    ----------
    model : PulseModel or Rom
        The model (a Rom: each of its input's models).
    rhp_tol : float
        Relative tolerance of the right-half-plane test (:func:`flexwing.lti.rhp_zeros`).
    delay_tol : float
        Threshold of ``delay_like`` on |D_wdot| / |C_W|.
    omega_hf : float, optional
        Frequency of ``hf_gain`` and ``hf_phase_deg``.

    Returns
    -------
    dict
        The facts above (a dict of them per input label for a Rom).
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
    rhp = rhp_zeros(zeros, rhp_tol)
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
