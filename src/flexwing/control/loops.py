"""Loop algebra of a :class:`~flexwing.control.servo.Servo` on its sampled plant: the closed
loop and its simulation, the loop transfers at the plant's inputs and output, the output
sensitivity and the design checks (stability, disk margins, |S| at the RHP zeros, bandwidth).
"""

from __future__ import annotations

import control
import numpy as np

from .facts import transmission_zeros_of
from .servo import Servo, loop_delay

__all__ = ["closed_loop", "design_checks", "output_loop", "sensitivity", "simulate_loop"]


def _delayed_plant(plant: control.StateSpace) -> control.StateSpace:
    """The sampled plant with its output delayed by one sample (what the controller reads)."""
    Phi, Gam, H = (np.asarray(M, float) for M in (plant.A, plant.B, plant.C))
    n, m = Phi.shape[0], Gam.shape[1]
    A = np.zeros((n + 1, n + 1))
    A[:n, :n], A[n, :n] = Phi, H
    B = np.vstack([Gam, np.zeros((1, m))])
    C = np.zeros((1, n + 1))
    C[0, n] = 1.0
    return control.StateSpace(A, B, C, np.zeros((1, m)), plant.dt)


def closed_loop(servo: Servo) -> control.StateSpace:
    """Discrete closed loop from [r, d] to [C_L (at the sample), W_ddot_<label>...]; d is a
    lift disturbance added at the plant output (a gust's open-loop lift: superposition), seen
    by the controller one sample later like the rest of the lift.

    The controller's copies of W and W_dot (it integrates its own commands) equal the plant's
    when both start from rest, so they are merged with the plant's: the closed loop's states
    are the plant's, the delayed lift, the estimator's and the integral (without the merge the
    copies' differences would add uncontrollable eigenvalues at 1).

    Parameters
    ----------
    servo : Servo
        The controller and the sampled plant it closes the loop around.

    Returns
    -------
    control.StateSpace
        The closed loop (sample time ``servo.dt``), inputs [r, d].
    """
    Pd = _delayed_plant(servo.plant)
    K = servo.ss
    nP = Pd.nstates
    Ap, Bp, Cp = (np.asarray(M, float) for M in (Pd.A, Pd.B, Pd.C))
    Ak, Bk, Ck, Dk = (np.asarray(M, float) for M in (K.A, K.B, K.C, K.D))
    plant_states = list(servo.plant.state_labels)
    ks = list(K.state_labels)
    kin = [i for i, lab in enumerate(ks) if lab in plant_states]
    own = [i for i in range(len(ks)) if i not in kin]
    T = np.zeros((len(ks), nP + len(own)))  # controller state from [plant+delay, own]
    for i in kin:
        T[i, plant_states.index(ks[i])] = 1.0
    for j, i in enumerate(own):
        T[i, nP + j] = 1.0
    H = np.hstack([np.asarray(servo.plant.C, float), [[0.0]]])  # undelayed lift
    Y = np.hstack([Cp, np.zeros((1, len(own)))])  # the delayed lift the controller reads
    U = Ck @ T + Dk[:, 1:] @ Y  # u = U x + Dk_r r
    A = np.vstack([np.hstack([Ap, np.zeros((nP, len(own)))]) + Bp @ U,
                   Ak[own] @ T + Bk[own, 1:] @ Y])  # fmt: skip
    Bd = np.zeros((A.shape[0], 1))
    Bd[nP - 1, 0] = 1.0  # the delayed-lift state: z[k+1] = C_L[k] + d[k]
    B = np.hstack([np.vstack([Bp @ Dk[:, :1], Bk[own, :1]]), Bd])
    C = np.vstack([np.hstack([H, np.zeros((1, len(own)))]), U])
    D = np.zeros((C.shape[0], 2))
    D[0, 1] = 1.0
    D[1:, :1] = Dk[:, :1]
    outputs = ["C_L"] + list(K.output_labels)
    return control.StateSpace(A, B, C, D, servo.dt, inputs=["r", "d"], outputs=outputs)


def simulate_loop(servo: Servo, r: np.ndarray, d: np.ndarray | None = None):
    """The closed loop on the sampled model from rest (python-control ``forced_response``).

    Parameters
    ----------
    servo : Servo
        The controller and its sampled plant.
    r : array_like
        The lift reference at the samples k = 0..len(r)-1.
    d : array_like, optional
        The output lift disturbance at the same samples (default 0).

    Returns
    -------
    C_L : ndarray
        The lift at the samples, shape (len(r),).
    W_ddot : ndarray
        The held commands, shape (n_inputs, len(r)).
    """
    cl = closed_loop(servo)
    r = np.asarray(r, float)
    v = np.vstack([r, np.zeros_like(r) if d is None else np.asarray(d, float)])
    # two samples more, dropped: python-control simulates no fewer than two (a sample's output
    # depends on the inputs up to it only, so the rest are unchanged)
    y = control.forced_response(cl, None, np.pad(v, ((0, 0), (0, 2)))).outputs
    out = np.asarray(y, float)[:, : r.size]
    return out[0], out[1:]


def _input_loop(servo: Servo, i: int) -> control.StateSpace:
    """Loop transfer L_i(z) at plant input i, the other inputs' loops closed (r = 0): the
    signal returned to input i per unit injected there, sign such that u_i = -L_i v_i."""
    Pd = _delayed_plant(servo.plant)
    K = servo.ss
    m = Pd.ninputs
    Ap, Bp, Cp = (np.asarray(M, float) for M in (Pd.A, Pd.B, Pd.C))
    Ak, Bk, Ck, Dk = (np.asarray(M, float) for M in (K.A, K.B, K.C, K.D))
    Bky, Dky = Bk[:, 1:], Dk[:, 1:]
    others = [j for j in range(m) if j != i]
    # plant input: u_j = controller output (j != i), u_i = v
    E = np.zeros((m, m))
    E[others, others] = 1.0
    A = np.block([[Ap + Bp @ E @ Dky @ Cp, Bp @ E @ Ck], [Bky @ Cp, Ak]])
    B = np.vstack([Bp[:, i : i + 1], np.zeros((Ak.shape[0], 1))])
    C = -np.hstack([Dky[i : i + 1] @ Cp, Ck[i : i + 1]])
    return control.StateSpace(A, B, C, [[0.0]], servo.dt)


def output_loop(servo: Servo) -> control.StateSpace:
    """Loop transfer at the plant output (r = 0), L_o = -K_y P_delayed: one loop, since the
    plant has one output; S = 1/(1 + L_o).

    Parameters
    ----------
    servo : Servo
        The controller (its lift input) and the sampled plant.

    Returns
    -------
    control.StateSpace
        L_o, one input and one output.
    """
    Pd = _delayed_plant(servo.plant)
    Ky = servo.ss[:, 1]
    return -control.series(Ky, Pd)


def _eval(sys: control.StateSpace, z: np.ndarray) -> np.ndarray:
    """C (zI - A)^-1 B + D of a single-input, single-output system at the points z, by LU.

    Not python-control's ``sys(z)`` / ``evaluate``: that goes through slycot's TB05AD, which
    on these loops (integrators near z = 1, condition numbers to 1e11) is 1e2 times further
    from an extended-precision reference and differs from this by up to 3.5e-5 (relative)
    at the design checks' lowest frequencies; python-control's own fallback without slycot
    is this very solve."""
    A, B, C, D = (np.asarray(M, float) for M in (sys.A, sys.B, sys.C, sys.D))
    n = A.shape[0]
    z = np.atleast_1d(np.asarray(z, complex))
    return np.array([(C @ np.linalg.solve(zi * np.eye(n) - A, B) + D).item() for zi in z])


def design_checks(servo: Servo) -> dict:
    """Closed-loop stability; loop-at-a-time disk margins (balanced, skew 0: the gain and phase
    variations tolerated simultaneously, python-control's ``disk_margins``) at each plant input
    with the other inputs' loops closed, and at the output; the peak of the output sensitivity
    S = 1/(1 + L_o) on the unit circle; |S| at the non-minimum-phase zeros common to all of
    the sampled plant's channels (1 for any stabilising controller: the interpolation
    constraint); the bandwidth (|S| first at 1/sqrt(2)) and its limit from the common RHP
    zeros and the loop's delay. Disk margins rather than classical ones: with several
    actuators the loop at one input has open-loop poles outside the unit circle (the other
    loops' integral action), where crossing-based margins mislead.

    Parameters
    ----------
    servo : Servo

    Returns
    -------
    dict
        ``stable``, ``closed_loop_spectral_radius``, ``disk_gain_margin_db_<label>`` and
        ``disk_phase_margin_deg_<label>`` (and their ``_min`` and ``_output``), ``S_peak``,
        ``S_peak_omega``, ``rhp_zeros_z``, ``rhp_zeros_s``, ``S_at_rhp_zeros``, ``bandwidth``,
        ``bandwidth_limit``.
    """
    cl = closed_loop(servo)
    rho = float(np.max(np.abs(np.linalg.eigvals(np.asarray(cl.A, float)))))
    out = {"closed_loop_spectral_radius": rho, "stable": rho < 1.0}
    w = np.logspace(-4, np.log10(np.pi / servo.dt) - 1e-9, 2000)
    for i, lab in enumerate(servo.inputs):
        _, gm, pm = control.disk_margins(_input_loop(servo, i), w)
        out[f"disk_gain_margin_db_{lab}"], out[f"disk_phase_margin_deg_{lab}"] = gm, pm
    out["disk_gain_margin_db_min"] = min(out[f"disk_gain_margin_db_{k}"] for k in servo.inputs)
    out["disk_phase_margin_deg_min"] = min(out[f"disk_phase_margin_deg_{k}"] for k in servo.inputs)
    Lo = output_loop(servo)
    _, out["disk_gain_margin_db_output"], out["disk_phase_margin_deg_output"] = (
        control.disk_margins(Lo, w)
    )
    S = 1.0 / (1.0 + _eval(Lo, np.exp(1j * w * servo.dt)))
    out["S_peak"] = float(np.max(np.abs(S)))
    out["S_peak_omega"] = float(w[np.argmax(np.abs(S))])
    zs = transmission_zeros_of(servo.plant)
    out["rhp_zeros_z"] = zs
    out["rhp_zeros_s"] = np.log(zs.astype(complex)) / servo.dt if zs.size else zs
    out["S_at_rhp_zeros"] = np.abs(1.0 / (1.0 + _eval(Lo, zs))) if zs.size else np.zeros(0)
    # bandwidth: where |S| first reaches 1/sqrt(2) from below, against the limits of
    # Skogestad & Postlethwaite ch. 5: |z|/2 for a real RHP zero z (the slowest common one)
    # and 1/tau for the loop's delay (the hold's half sample and the measurement's sample)
    up = np.nonzero(np.abs(S) >= 1.0 / np.sqrt(2.0))[0]
    out["bandwidth"] = float(w[up[0]]) if up.size else float(w[-1])
    limits = [1.0 / loop_delay(servo.dt)]
    if zs.size:
        limits.append(float(np.min(np.abs(out["rhp_zeros_s"]))) / 2.0)
    out["bandwidth_limit"] = min(limits)
    return out


def sensitivity(servo: Servo, omega) -> np.ndarray:
    """|S| = |1/(1 + L_o)| of the output loop at the frequencies omega (on the unit circle).

    Parameters
    ----------
    servo : Servo
    omega : array_like
        Frequencies (rad per c/U), below pi / dt.

    Returns
    -------
    ndarray
        |S| at omega.
    """
    omega = np.asarray(omega, float)
    return np.abs(1.0 / (1.0 + _eval(output_loop(servo), np.exp(1j * omega * servo.dt))))
