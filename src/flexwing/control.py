"""Control-oriented facts of a reduced-order model (paper "Validation and Model Performance").

Transfer function from W to C_L (eq. 5 times s^2):
H_W(s) = C_W + C_Wdot s + C_Wddot s^2 + s^2 C (sI - A)^-1 B.
Odd modes: right-half-plane zero / inverse response (high-frequency lift opposite to the
steady one); even modes: a small instantaneous response that acts like a time delay.
"""

from __future__ import annotations

import json
import warnings
from collections.abc import Sequence
from dataclasses import dataclass, field

import control
import numpy as np
import scipy.linalg as sla
import xarray as xr

from .discrete import DiscreteLTI
from .disturbance import GustLiftModel
from .lti import RHP_TOL, rhp_zeros
from .maneuvers import Commanded
from .model import PulseModel
from .rom import Rom, combine, frequency_response, relative_l2_error

__all__ = [
    "Servo",
    "closed_loop",
    "control_facts",
    "design_checks",
    "design_hinf",
    "design_servo",
    "gust_prediction",
    "loop_comparison",
    "loop_delay",
    "loop_metrics",
    "output_loop",
    "sampled_plant",
    "servo_from",
    "sensitivity",
    "simulate_loop",
    "to_discrete",
    "transmission_zeros",
    "transmission_zeros_of",
]


def _pencil_eigenvalues(A, B, C, D) -> np.ndarray:
    """Generalised eigenvalues of the Rosenbrock pencil [[A, B], [C, D]] - s [[I, 0], [0, 0]]
    of a single-input, single-output realisation (its finite ones are the zeros)."""
    n = A.shape[0]
    M = np.block([[A, B], [C, D]])
    N = np.zeros_like(M)
    N[:n, :n] = np.eye(n)
    return sla.eigvals(M, N)


def transmission_zeros(model: PulseModel) -> np.ndarray:
    """Finite zeros of H_W (= those of the eq. 5 system W_ddot -> C_L), Rosenbrock pencil."""
    ss = model.ss
    A, B, C, D = (np.asarray(M, dtype=float) for M in (ss.A, ss.B, ss.C, ss.D))
    z = _pencil_eigenvalues(A, B, C, D)
    # the pencil's infinite eigenvalues come out as inf or as huge finite numbers
    big = 1e8 * max(1.0, float(np.max(np.abs(np.linalg.eigvals(A)), initial=0.0)))
    z = z[np.isfinite(z) & (np.abs(z) < big)]
    return z[np.argsort(-z.real)]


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


# --------------------------------------------------------------------------- lift servo
@dataclass(eq=False)
class Servo:
    """A discrete lift-tracking controller and the sampled plant it was designed on.

    ``ss`` is the controller: a discrete StateSpace (sample time ``dt``) with inputs ``r`` (the
    lift reference at sample k) and ``C_L_prev`` (the lift measured at sample k - 1: the loop's
    one-sample delay) and outputs ``W_ddot_<label>`` (held constant over the sample).
    ``plant`` is the exact zero-order-hold sampling of the continuous model (inputs W_ddot,
    output C_L at the sample instants), ``design`` the weights and derived facts.
    """

    ss: control.StateSpace
    plant: control.StateSpace
    dt: float
    inputs: list[str]
    design: dict = field(default_factory=dict)


def loop_delay(dt: float) -> float:
    """The loop's delay with the sample time dt: the hold's half sample and the measurement's
    sample (the controller reads the lift of the previous sample)."""
    return 1.5 * dt


def _models_of(model: PulseModel | Rom, inputs: Sequence[str] | None) -> list[PulseModel]:
    models = model.models if isinstance(model, Rom) else [model]
    if inputs is None:
        return list(models)
    by = {m.input: m for m in models}
    missing = [k for k in inputs if k not in by]
    if missing:
        raise ValueError(f"no model for input(s) {missing} (have {sorted(by)})")
    return [by[k] for k in inputs]


def sampled_plant(models: Sequence[PulseModel], dt: float) -> control.StateSpace:
    """Zero-order-hold sampling (exact) of the superposed eq. 5 models: inputs W_ddot_<label>,
    output C_L, states as in :attr:`flexwing.rom.Rom.ss`."""
    sys = combine(list(models)).ss
    n, m = sys.nstates, sys.ninputs
    M = np.zeros((n + m, n + m))
    M[:n, :n], M[:n, n:] = sys.A * dt, sys.B * dt
    E = sla.expm(M)
    return control.StateSpace(
        E[:n, :n], E[:n, n:], sys.C, sys.D, dt,
        inputs=sys.input_labels, outputs=sys.output_labels, states=sys.state_labels,
    )  # fmt: skip


def design_servo(
    model: PulseModel | Rom,
    *,
    dt: float,
    inputs: Sequence[str] | None = None,
    w_max: float,
    w_ddot_max: float,
    cl_scale: float,
    integral_time: float = 2.0,
    noise_ratio: float = 1e-2,
) -> Servo:
    """LQG servo with integral action for lift tracking with the given inputs (all of the
    model's by default) as actuators, in discrete time with a one-sample measurement delay.

    Design model (sample k, zero-order hold on W_ddot): the plant states xi (transients x and
    the kinematic states W, W_dot of each input), z_k = C_L(t_{k-1}) (the delayed
    measurement) and the integral e_{k+1} = e_k + dt (r_k - z_k). LQR (``control.dlqr``) with
    Bryson weights: 1/w_max^2 on each W, 1/w_ddot_max^2 on each W_ddot, 1/cl_scale^2 on the
    tracking error z - r and 1/(cl_scale integral_time)^2 on e. The reference enters through
    the equilibrium it implies (W = W_ss r with the smallest weighted deflection, z = r), so
    u_k = -K (X_k - X_ss r_k). The W and W_dot states are not estimated: the controller
    integrates its own commands. A Kalman filter (current-estimate form) estimates the
    transients and the delayed lift from z_k, with process noise on W_ddot and measurement
    noise of variance noise_ratio^2 cl_scale^2 per unit of process noise w_ddot_max^2.
    """
    models = _models_of(model, inputs)
    labels = [m.input for m in models]
    if not (dt > 0 and w_max > 0 and w_ddot_max > 0 and cl_scale > 0 and integral_time > 0):
        raise ValueError("dt, w_max, w_ddot_max, cl_scale and integral_time must be > 0")
    P = sampled_plant(models, dt)
    Phi, Gam, H = (np.asarray(M, float) for M in (P.A, P.B, P.C))
    if np.any(np.asarray(P.D) != 0.0):
        raise ValueError("the plant must be strictly proper in W_ddot (C_Wddot = 0)")
    n, m = Phi.shape[0], Gam.shape[1]
    st = list(P.state_labels)
    kin = [st.index(f"W_{k}") for k in labels] + [st.index(f"W_dot_{k}") for k in labels]
    tr = [i for i in range(n) if i not in kin]
    iW = kin[:m]
    # augmented design model X = [xi, z, e]
    Aa = np.zeros((n + 2, n + 2))
    Aa[:n, :n], Aa[n, :n], Aa[n + 1, n], Aa[n + 1, n + 1] = Phi, H, -dt, 1.0
    Ba = np.vstack([Gam, np.zeros((2, m))])
    Q = np.zeros((n + 2, n + 2))
    Q[iW, iW] = 1.0 / w_max**2
    Q[n, n] = 1.0 / cl_scale**2
    Q[n + 1, n + 1] = 1.0 / (cl_scale * integral_time) ** 2
    R = np.eye(m) / w_ddot_max**2
    K, _, cl_poles = control.dlqr(Aa, Ba, Q, R, method="scipy")
    K = np.asarray(K, float)
    # steady deflections per unit lift: least weighted deflection with sum C_W,k W_k = 1
    C_W = np.array([mm.C_W for mm in models])
    W_ss = C_W / float(C_W @ C_W)
    Xss = np.zeros(n + 2)
    Xss[iW], Xss[n] = W_ss, 1.0
    # Kalman filter on zeta = [x (transients), z]; known inputs: Gam_x u and the kinematic lift
    nx = len(tr)
    Phz = np.zeros((nx + 1, nx + 1))
    Phz[:nx, :nx], Phz[nx, :nx] = Phi[np.ix_(tr, tr)], H[0, tr]
    Gz = np.vstack([Gam[tr], np.zeros((1, m))])
    Hm = np.zeros((1, nx + 1))
    Hm[0, nx] = 1.0
    qn = w_ddot_max**2 * np.eye(m)
    rn = np.array([[(noise_ratio * cl_scale) ** 2]])
    Pk = sla.solve_discrete_are(Phz.T, Hm.T, Gz @ qn @ Gz.T, rn)
    M_cur = Pk @ Hm.T / (Hm @ Pk @ Hm.T + rn).item()  # current-estimate gain
    Hkin = H[0, kin]
    Phk, Gak = Phi[np.ix_(kin, kin)], Gam[kin]
    ns = nx + 1 + 2 * m + 1  # controller state: [zeta predicted, W/W_dot, e]

    def update(s, r, z):
        zeta, xk, e = s[: nx + 1], s[nx + 1 : nx + 1 + 2 * m], s[-1]
        zc = zeta + M_cur[:, 0] * (z - zeta[nx])
        X = np.zeros(n + 2)
        X[tr], X[kin], X[n], X[n + 1] = zc[:nx], xk, zc[nx], e
        u = -K @ (X - Xss * r)
        zeta_next = Phz @ zc + np.concatenate([Gam[tr] @ u, [Hkin @ xk]])
        s_next = np.concatenate([zeta_next, Phk @ xk + Gak @ u, [e + dt * (r - z)]])
        return s_next, u

    states = [f"xhat{i + 1}" for i in range(nx)] + ["C_L_prev_hat"] + [st[i] for i in kin]
    ctrl = _probed_controller(update, ns, labels, dt, states + ["integral"])
    design = {
        "kind": "lqg_servo",
        "inputs": labels,
        "dt": dt,
        "w_max": w_max,
        "w_ddot_max": w_ddot_max,
        "cl_scale": cl_scale,
        "integral_time": integral_time,
        "noise_ratio": noise_ratio,
        "W_per_unit_lift": [float(v) for v in W_ss],
        "lqr_poles_max_abs": float(np.max(np.abs(cl_poles))),
        "estimator_poles_max_abs": float(np.max(np.abs(np.linalg.eigvals(Phz - Phz @ M_cur @ Hm)))),
    }
    return Servo(ss=ctrl, plant=P, dt=dt, inputs=labels, design=design)


def _probed_controller(update, ns: int, labels, dt: float, states) -> control.StateSpace:
    """The controller file's StateSpace of a sample update ``update(s, r, z) -> (s_next, u)``
    linear in (s, r, z) (r the reference, z the previous sample's lift, u the W_ddot of
    ``labels``): its matrices by probing with unit vectors."""
    m = len(labels)
    Ac, Bc = np.zeros((ns, ns)), np.zeros((ns, 2))
    Cc, Dc = np.zeros((m, ns)), np.zeros((m, 2))
    for i in range(ns):
        Ac[:, i], Cc[:, i] = update(np.eye(ns)[i], 0.0, 0.0)
    for j, (r, z) in enumerate(((1.0, 0.0), (0.0, 1.0))):
        Bc[:, j], Dc[:, j] = update(np.zeros(ns), r, z)
    return control.StateSpace(
        Ac, Bc, Cc, Dc, dt,
        inputs=["r", "C_L_prev"], outputs=[f"W_ddot_{k}" for k in labels], states=states,
    )  # fmt: skip


def _kinematic_controller(K: control.StateSpace, labels, *, dt, w_max, cl_scale, omega_a, zeta_a):
    """The discrete controller file's form of a continuous command law: e = (r - C_L_prev) /
    cl_scale drives K (Tustin at ``dt``), whose outputs are the commanded deflections W_cmd /
    w_max; an actuator law W_ddot = omega_a^2 (W_cmd - W) - 2 zeta_a omega_a W_dot turns them
    into the held accelerations, and the controller integrates W and W_dot from them exactly
    (as the DNS does). States: K's, then W_<label> and W_dot_<label> (the plant's labels, which
    :func:`closed_loop` merges with the plant's)."""
    Kd = control.c2d(K, dt, method="tustin")
    Ak, Bk, Ck, Dk = (np.asarray(M, float) for M in (Kd.A, Kd.B, Kd.C, Kd.D))
    nk, m = Ak.shape[0], len(labels)
    ns = nk + 2 * m

    def update(s, r, z):
        xk, W, Wd = s[:nk], s[nk : nk + m], s[nk + m :]
        e = (r - z) / cl_scale
        u = omega_a**2 * (w_max * (Ck @ xk + Dk[:, 0] * e) - W) - 2.0 * zeta_a * omega_a * Wd
        x_next = np.concatenate([Ak @ xk + Bk[:, 0] * e, W + dt * (Wd + 0.5 * dt * u), Wd + dt * u])
        return x_next, u

    states = [f"k{i + 1}" for i in range(nk)] + [f"W_{k}" for k in labels]
    return _probed_controller(update, ns, labels, dt, states + [f"W_dot_{k}" for k in labels])


def design_hinf(
    model: PulseModel | Rom,
    *,
    dt: float,
    inputs: Sequence[str] | None = None,
    w_max: float,
    cl_scale: float,
    bandwidth: float = 2.0,
    s_peak: float = 2.0,
    control_weight: float = 1.0,
    t_omega: float = 10.0,
    actuator_omega: float = 1.5,
    actuator_damping: float = 0.7,
    design_order: int = 10,
) -> Servo:
    """Mixed-sensitivity H-infinity lift servo (python-control ``mixsyn``, slycot's SB10AD)
    with the given inputs (all of the model's by default) as actuators.

    The eq. 5 plant has a double integrator per input (W_ddot -> W), which no H-infinity
    synthesis of the standard problem accepts (the integrators are not reachable from the
    exogenous input). The design plant therefore commands deflections: an actuator law
    W_ddot = omega_a^2 (W_cmd - W) - 2 zeta_a omega_a W_dot (``actuator_omega``,
    ``actuator_damping``) closes the integrators, scaled by ``w_max`` (input) and ``cl_scale``
    (output), balanced-truncated to ``design_order`` states (python-control ``balred``), with
    the loop's delay (the zero-order hold's half sample and the one-sample measurement delay,
    1.5 dt) as a first-order Pade factor. Weights: W1 = (s / s_peak + bandwidth) / (s +
    1e-4 bandwidth) on S (integral-like action below ``bandwidth``, ||S|| <= about s_peak),
    ``control_weight`` on K S (the deflection commands per unit lift error, in w_max per
    cl_scale), W3 = (s / t_omega + 1 / s_peak) / (s / (50 t_omega) + 1) on T (roll-off above
    ``t_omega``, where the models were not validated). The continuous controller is sampled
    by Tustin's rule and run with the actuator law inside the controller
    (:func:`_kinematic_controller`); the design checks use the full sampled plant.
    """
    models = _models_of(model, inputs)
    labels = [m.input for m in models]
    pos = dict(dt=dt, w_max=w_max, cl_scale=cl_scale, bandwidth=bandwidth, s_peak=s_peak,
               control_weight=control_weight, t_omega=t_omega, actuator_omega=actuator_omega,
               actuator_damping=actuator_damping)  # fmt: skip
    bad = [k for k, v in pos.items() if not v > 0]
    if bad:
        raise ValueError(f"design_hinf: {', '.join(bad)} must be > 0")
    if s_peak <= 1.0:
        raise ValueError(f"design_hinf: s_peak must be > 1, got {s_peak}")
    sys = combine(models).ss
    st = list(sys.state_labels)
    n, m = sys.nstates, len(labels)
    A, B, C = (np.asarray(M, float) for M in (sys.A, sys.B, sys.C))
    F = np.zeros((m, n))
    F[range(m), [st.index(f"W_{k}") for k in labels]] = -(actuator_omega**2)
    F[range(m), [st.index(f"W_dot_{k}") for k in labels]] = -2.0 * actuator_damping * actuator_omega
    G = control.StateSpace(A + B @ F, B * actuator_omega**2 * w_max / cl_scale, C, 0.0)
    if design_order < n:
        with warnings.catch_warnings():  # an order above the minimal one is lowered to it
            warnings.filterwarnings("ignore", r"(?s).*order of a minimal realization")
            G = control.balred(G, int(design_order), method="truncate")
    order = int(G.nstates)
    tau = loop_delay(dt)
    Gd = control.series(G, control.ss(control.tf([-tau / 2, 1.0], [tau / 2, 1.0])))
    s = control.tf("s")
    W1 = control.ss((s / s_peak + bandwidth) / (s + 1e-4 * bandwidth))
    W2 = control.ss([], [], [], control_weight * np.eye(m))
    W3 = control.ss((s / t_omega + 1.0 / s_peak) / (s / (50.0 * t_omega) + 1.0))
    with warnings.catch_warnings():  # python-control's own augw still calls connect()
        warnings.filterwarnings("ignore", "connect\\(\\) is deprecated", FutureWarning)
        K, _, (gamma, _) = control.mixsyn(Gd, W1, W2, W3)
    ctrl = _kinematic_controller(K, labels, dt=dt, w_max=w_max, cl_scale=cl_scale,
                                 omega_a=actuator_omega, zeta_a=actuator_damping)  # fmt: skip
    design = {
        "kind": "hinf_mixsyn",
        "inputs": labels,
        **pos,
        "design_order": order,
        "delay": tau,
        "gamma": float(gamma),
        "controller_order": int(K.nstates),
        "states": list(ctrl.state_labels),
    }
    return Servo(ss=ctrl, plant=sampled_plant(models, dt), dt=dt, inputs=labels, design=design)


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
    copies' differences would add uncontrollable eigenvalues at 1)."""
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
    """(C_L, W_ddot) at the samples k = 0..len(r)-1 of the closed loop on the sampled model,
    from rest, with the reference r and the output lift disturbance d (default 0); W_ddot has
    shape (n_inputs, len(r))."""
    cl = closed_loop(servo)
    r = np.asarray(r, float)
    v = np.vstack([r, np.zeros_like(r) if d is None else np.asarray(d, float)])
    A, B, C, D = (np.asarray(M, float) for M in (cl.A, cl.B, cl.C, cl.D))
    x = np.zeros(A.shape[0])
    out = np.empty((C.shape[0], r.size))
    for k in range(r.size):
        out[:, k] = C @ x + D @ v[:, k]
        x = A @ x + B @ v[:, k]
    return out[0], out[1:]


def gust_prediction(servo: Servo, gust: GustLiftModel, t, v, n_samples: int | None = None):
    """The loop's gust rejection predicted from the models alone: the gust's lift from its
    disturbance model (`flexwing.disturbance`, driven by the gust velocity v(t) at the leading
    edge from rest; t from 0, finer than the sample time for accuracy) at the samples k dt
    (k < n_samples, default all within t) as the output disturbance of the designed loop
    (`simulate_loop`, r = 0). Returns the open- and closed-loop lift (``cl_open``,
    ``cl_closed``), the commands (``w_ddot``) and the fractions of the open loop's peak and
    rms lift the loop removes (``peak_reduction``, ``rms_reduction``)."""
    t, v = np.asarray(t, float), np.asarray(v, float)
    n = int(np.floor(t[-1] / servo.dt + 1e-9)) + 1 if n_samples is None else int(n_samples)
    d = np.interp(np.arange(n) * servo.dt, t, gust.response(t, v))
    cl, u = simulate_loop(servo, np.zeros_like(d), d)
    return {
        "cl_open": d, "cl_closed": cl, "w_ddot": u,
        "peak_reduction": float(1.0 - np.max(np.abs(cl)) / np.max(np.abs(d))),
        "rms_reduction": float(1.0 - np.sqrt(np.mean(cl**2) / np.mean(d**2))),
    }  # fmt: skip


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


def design_checks(servo: Servo) -> dict:
    """Closed-loop stability; loop-at-a-time disk margins (balanced, skew 0: the gain and phase
    variations tolerated simultaneously, python-control's ``disk_margins``) at each plant input
    with the other inputs' loops closed, and at the output; the peak of the output sensitivity
    S = 1/(1 + L_o) on the unit circle; |S| at the non-minimum-phase zeros common to all of
    the sampled plant's channels (1 for any stabilising controller: the interpolation
    constraint); the bandwidth (|S| first at 1/sqrt(2)) and its limit from the common RHP
    zeros and the loop's delay. Disk margins rather than classical ones: with several
    actuators the loop at one input has open-loop poles outside the unit circle (the other
    loops' integral action), where crossing-based margins mislead."""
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


def output_loop(servo: Servo) -> control.StateSpace:
    """Loop transfer at the plant output (r = 0), L_o = -K_y P_delayed: one loop, since the
    plant has one output; S = 1/(1 + L_o)."""
    Pd = _delayed_plant(servo.plant)
    Ky = servo.ss[:, 1]
    return -control.series(Ky, Pd)


def _eval(sys: control.StateSpace, z: np.ndarray) -> np.ndarray:
    A, B, C, D = (np.asarray(M, float) for M in (sys.A, sys.B, sys.C, sys.D))
    n = A.shape[0]
    z = np.atleast_1d(np.asarray(z, complex))
    return np.array([(C @ np.linalg.solve(zi * np.eye(n) - A, B) + D).item() for zi in z])


def transmission_zeros_of(sys: control.StateSpace) -> np.ndarray:
    """Finite transmission zeros of a discrete square or single-output system outside the unit
    circle (non-minimum-phase), from the Rosenbrock pencil; for several inputs, the zeros
    common to all channels (a zero of every column)."""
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


def to_discrete(servo: Servo) -> DiscreteLTI:
    """The controller as plain arrays (the file the closed-loop DNS reads), its design
    record in the attributes."""
    K = servo.ss
    attrs = {f"design_{k}": (json.dumps(v) if isinstance(v, list | dict) else v)
             for k, v in servo.design.items()}  # fmt: skip
    return DiscreteLTI(
        np.asarray(K.A), np.asarray(K.B), np.asarray(K.C), np.asarray(K.D), servo.dt,
        list(K.input_labels), list(K.output_labels), attrs,
    )  # fmt: skip


def servo_from(ctrl: DiscreteLTI, model: PulseModel | Rom) -> Servo:
    """A Servo from a controller file's arrays and the models it was designed on."""
    labels = [o.removeprefix("W_ddot_") for o in ctrl.outputs]
    models = _models_of(model, labels)
    m, ns = len(labels), ctrl.A.shape[0]
    design = {k[7:]: v for k, v in ctrl.attrs.items() if k.startswith("design_")}
    if "states" in design:  # recorded by the design (design_hinf)
        states = json.loads(design["states"])
    else:  # the layout of design_servo's controller
        states = (
            [f"xhat{i + 1}" for i in range(ns - 2 * m - 2)] + ["C_L_prev_hat"]
            + [f"W_{k}" for k in labels] + [f"W_dot_{k}" for k in labels] + ["integral"]
        )  # fmt: skip
    ss = control.StateSpace(ctrl.A, ctrl.B, ctrl.C, ctrl.D, ctrl.dt,
                            inputs=ctrl.inputs, outputs=ctrl.outputs, states=states)  # fmt: skip
    return Servo(ss=ss, plant=sampled_plant(models, ctrl.dt), dt=ctrl.dt, inputs=labels,
                 design=design)  # fmt: skip


def loop_comparison(run: xr.Dataset, servo: Servo, open_loop: xr.Dataset | None = None):
    """A closed-loop DNS run beside the same loop on the sampled model, at the samples.

    From the run: the reference, the lift and the commanded W_ddot (held over each sample) and
    W of each controlled input at the sample times; the model's loop is driven by the same
    reference samples (`simulate_loop`) and, given the same disturbance with the loop open
    (`open_loop`, a run file), by its lift as the output disturbance. Variables ``r``,
    ``cl_dns``, ``cl_rom`` (and ``cl_open``) (sample) and ``w_ddot_dns``, ``w_ddot_rom``,
    ``W_dns``, ``W_rom`` (input, sample)."""
    t = np.asarray(run["time"].values, float)
    every = int(round(servo.dt / float(t[1] - t[0])))
    n = int(run.sizes["sample"]) if "sample" in run.dims else (t.size - 1) // every + 1
    idx = np.arange(n) * every
    idx = idx[idx < t.size]
    r = np.asarray(run["cl_reference"].values, float)[idx]
    d = None if open_loop is None else np.asarray(open_loop["cl"].values, float)[idx]
    cl_rom, u_rom = simulate_loop(servo, r, d)
    W_rom = np.empty_like(u_rom)
    for i, row in enumerate(u_rom):  # the held commands integrated as the DNS integrates them
        held = Commanded(servo.dt)
        held.restore(row)
        W_rom[i] = held(np.arange(row.size) * servo.dt)[0]
    sel = run.sel(input=servo.inputs)
    out = xr.Dataset(
        {
            "r": ("sample", r, {"units": "1", "long_name": "lift reference"}),
            "cl_dns": ("sample", np.asarray(run["cl"].values, float)[idx],
                       {"units": "1", "long_name": "lift coefficient, closed-loop DNS"}),
            "cl_rom": ("sample", cl_rom,
                       {"units": "1", "long_name": "lift coefficient, closed-loop model"}),
            "w_ddot_dns": (("input", "sample"), np.asarray(sel["W_ddot"].values, float)[:, idx],
                           {"units": "1", "long_name": "commanded W_ddot, DNS loop"}),
            "w_ddot_rom": (("input", "sample"), u_rom,
                           {"units": "1", "long_name": "commanded W_ddot, model loop"}),
            "W_dns": (("input", "sample"), np.asarray(sel["W"].values, float)[:, idx],
                      {"units": "1", "long_name": "deflection W/c, DNS loop"}),
            "W_rom": (("input", "sample"), W_rom,
                      {"units": "1", "long_name": "deflection W/c, model loop"}),
        },
        coords={"sample_time": ("sample", t[idx], {"units": "c/U"}), "input": servo.inputs},
    )  # fmt: skip
    if d is not None:
        out["cl_open"] = ("sample", d, {"units": "1", "long_name": "lift coefficient, open loop"})
    return out


def off_design_metrics(run: xr.Dataset, designed: Servo, there: Servo) -> dict:
    """How far one controller carries: a closed-loop DNS of the controller designed on one
    operating point's models (`designed`) run at another, against the designed loop
    (`loop_metrics` of `loop_comparison(run, designed)`: the tracking error, the DNS against the
    loop it was designed for), and the design checks of the same controller on the models of
    the point it runs at (`there`: its stability and disk margins there, prefixed ``there_``)."""
    out = loop_metrics(loop_comparison(run, designed))
    checks = design_checks(there)
    keep = ("stable", "disk_gain_margin_db_min", "disk_phase_margin_deg_min", "S_peak")
    out.update({f"there_{k}": checks[k] for k in keep if k in checks})
    return out


def loop_metrics(cmp: xr.Dataset, *, settle_fraction: float = 0.2) -> dict:
    """Numbers of one closed-loop comparison: the DNS lift against the model loop's and the
    reference (relative L2 over the record, as `rom.relative_l2_error`), the commands' too,
    the steady tracking error (mean over the last ``settle_fraction`` of the record, as a
    fraction of the final reference), the largest deflection and, with an open-loop run
    (``cl_open``), the fractions of its peak and rms lift the loop removes (DNS and model)."""
    r, cd, cr = (np.asarray(cmp[v].values, float) for v in ("r", "cl_dns", "cl_rom"))
    ud, ur = np.asarray(cmp["w_ddot_dns"].values), np.asarray(cmp["w_ddot_rom"].values)
    tail = slice(int((1.0 - settle_fraction) * r.size), None)
    tracking = bool(np.any(r != 0.0))
    out = {
        "dns_vs_rom_nrmse_cl": relative_l2_error(cr, cd),
        "dns_vs_rom_nrmse_u": float(np.linalg.norm(ud - ur) / np.linalg.norm(ur)),
        "tracking_nrmse_dns": relative_l2_error(r, cd) if tracking else np.nan,
        "tracking_nrmse_rom": relative_l2_error(r, cr) if tracking else np.nan,
        "steady_error": (
            float(abs(np.mean(cd[tail]) - r[-1]) / abs(r[-1])) if r[-1] != 0.0 else np.nan
        ),
        "W_abs_max": float(np.max(np.abs(np.asarray(cmp["W_dns"].values)))),
        "w_ddot_abs_max": float(np.max(np.abs(ud))),
        "peak_reduction": np.nan,
        "rms_reduction": np.nan,
    }
    if "cl_open" in cmp:
        op = np.asarray(cmp["cl_open"].values, float)
        for tag, c in (("", cd), ("_rom", cr)):
            out["peak_reduction" + tag] = float(1.0 - np.max(np.abs(c)) / np.max(np.abs(op)))
            out["rms_reduction" + tag] = float(1.0 - np.sqrt(np.mean(c**2) / np.mean(op**2)))
    return out


def sensitivity(servo: Servo, omega) -> np.ndarray:
    """|S| = |1/(1 + L_o)| of the output loop at the frequencies omega (on the unit circle)."""
    omega = np.asarray(omega, float)
    return np.abs(1.0 / (1.0 + _eval(output_loop(servo), np.exp(1j * omega * servo.dt))))
