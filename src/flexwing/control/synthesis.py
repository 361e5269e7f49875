"""Synthesis of the lift servos: an LQG servo with integral action (:func:`design_servo`) and
a mixed-sensitivity H-infinity one (:func:`design_hinf`), both as discrete controllers of the
controller file's form (inputs r and the previous sample's lift, outputs held W_ddot).
"""

from __future__ import annotations

import warnings
from collections.abc import Sequence

import control
import numpy as np
import scipy.linalg as sla

from ..lti import balanced_truncation, hankel_singular_values
from ..model import PulseModel
from ..rom import Rom, combine
from .servo import Servo, loop_delay, models_of, sampled_plant

__all__ = ["design_hinf", "design_servo"]


def design_servo(
    model: PulseModel | Rom,
    *,
    dt: float,
    inputs: Sequence[str] | None = None,
    w_max: float,
    w_ddot_max: float,
    cl_scale: float,
    integral_time: float = 1.0,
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

    Parameters
    ----------
    model : PulseModel or Rom
        The models of the actuators (strictly proper: C_Wddot = 0).
    dt : float
        The sample time.
    inputs : sequence of str, optional
        The actuators' input labels (default all of the model's).
    w_max, w_ddot_max, cl_scale, integral_time : float
        The Bryson scales above (integral_time's default is the config schema's).
    noise_ratio : float
        The measurement noise's standard deviation per cl_scale.

    Returns
    -------
    Servo
        The controller (states: the estimates, W and W_dot of each input, the integral), its
        sampled plant and the design record.
    """
    models = models_of(model, inputs)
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
    K, cl_poles = _servo_lqr(Phi, Gam, H, iW, dt, (w_max, w_ddot_max, cl_scale, integral_time))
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
    M_cur, est_poles = _current_estimator(Phz, Gz, w_ddot_max**2, (noise_ratio * cl_scale) ** 2)
    ctrl = _lqg_controller(P, labels, dt, (K, Xss, M_cur), (tr, kin, Phz))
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
        "estimator_poles_max_abs": float(np.max(np.abs(est_poles))),
    }
    return Servo(ss=ctrl, plant=P, dt=dt, inputs=labels, design=design)


def _servo_lqr(Phi, Gam, H, iW, dt: float, scales) -> tuple[np.ndarray, np.ndarray]:
    """LQR gain and closed-loop poles of the servo's design model X = [xi, z, e] (plant states,
    delayed lift, integral); ``scales`` = (w_max, w_ddot_max, cl_scale, integral_time) give
    the Bryson weights, ``iW`` the indices of the deflections W in xi."""
    w_max, w_ddot_max, cl_scale, integral_time = scales
    n, m = Phi.shape[0], Gam.shape[1]
    Aa = np.zeros((n + 2, n + 2))
    Aa[:n, :n], Aa[n, :n], Aa[n + 1, n], Aa[n + 1, n + 1] = Phi, H, -dt, 1.0
    Ba = np.vstack([Gam, np.zeros((2, m))])
    Q = np.zeros((n + 2, n + 2))
    Q[iW, iW] = 1.0 / w_max**2
    Q[n, n] = 1.0 / cl_scale**2
    Q[n + 1, n + 1] = 1.0 / (cl_scale * integral_time) ** 2
    R = np.eye(m) / w_ddot_max**2
    K, _, cl_poles = control.dlqr(Aa, Ba, Q, R, method="scipy")
    return np.asarray(K, float), cl_poles


def _current_estimator(Phz, Gz, q: float, r: float) -> tuple[np.ndarray, np.ndarray]:
    """Kalman gain (current-estimate form) of zeta = [x, z] measured through its last entry,
    process noise of variance q on each input of Gz and measurement noise of variance r; and
    the estimator's poles."""
    nz, m = Gz.shape
    Hm = np.zeros((1, nz))
    Hm[0, -1] = 1.0
    rn = np.array([[r]])
    Pk = sla.solve_discrete_are(Phz.T, Hm.T, Gz @ (q * np.eye(m)) @ Gz.T, rn)
    M_cur = Pk @ Hm.T / (Hm @ Pk @ Hm.T + rn).item()
    return M_cur, np.linalg.eigvals(Phz - Phz @ M_cur @ Hm)


def _lqg_controller(P, labels, dt: float, gains, layout) -> control.StateSpace:
    """The LQG servo's controller: the sample update of the current estimate and the
    controller's own W and W_dot (``gains`` = (K, Xss, M_cur): the LQR gain, the equilibrium
    per unit reference and the Kalman gain; ``layout`` = (tr, kin, Phz): the plant's transient
    and kinematic state indices and the estimator's model), probed into a StateSpace."""
    K, Xss, M_cur = gains
    tr, kin, Phz = layout
    Phi, Gam, H = (np.asarray(M, float) for M in (P.A, P.B, P.C))
    st = list(P.state_labels)
    n, m, nx = Phi.shape[0], Gam.shape[1], len(tr)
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
    return _probed_controller(update, ns, labels, dt, states + ["integral"])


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


def _truncated(G: control.StateSpace, order: int) -> control.StateSpace:
    """The stable strictly proper G balanced-truncated to ``order`` states, or to its minimal
    order where that is less: the Hankel singular values above sqrt(eps) times the largest
    (the square-root method's floor: its Gramian factors resolve an eigenvalue to eps times
    the largest, their square roots to sqrt(eps); smaller values are round-off)."""
    A, B, C = (np.asarray(M, float) for M in (G.A, G.B, G.C))
    hsv = hankel_singular_values(A, B, C)
    order = min(order, int(np.sum(hsv > np.sqrt(np.finfo(float).eps) * hsv[0])))
    Ar, Br, Cr, _ = balanced_truncation(A, B, C, order)
    return control.StateSpace(Ar, Br, Cr, np.asarray(G.D, float))


def _design_plant(models, omega_a: float, zeta_a: float, scales, order: int):
    """The H-infinity design plant: the superposed models commanded in deflections through
    the actuator law W_ddot = omega_a^2 (W_cmd - W) - 2 zeta_a omega_a W_dot, scaled by
    ``scales`` = (w_max, cl_scale) (input, output), balanced-truncated to ``order`` states."""
    w_max, cl_scale = scales
    sys = combine(models).ss
    st = list(sys.state_labels)
    labels = [mm.input for mm in models]
    n, m = sys.nstates, len(labels)
    A, B, C = (np.asarray(M, float) for M in (sys.A, sys.B, sys.C))
    F = np.zeros((m, n))
    F[range(m), [st.index(f"W_{k}") for k in labels]] = -(omega_a**2)
    F[range(m), [st.index(f"W_dot_{k}") for k in labels]] = -2.0 * zeta_a * omega_a
    G = control.StateSpace(A + B @ F, B * omega_a**2 * w_max / cl_scale, C, 0.0)
    return _truncated(G, int(order)) if order < n else G


def _mixsyn(Gd, m: int, bandwidth, s_peak, control_weight, t_omega):
    """python-control's ``mixsyn`` of the design plant Gd (m inputs) with design_hinf's
    weights W1 on S, control_weight on K S and W3 on T; the controller and its gamma."""
    s = control.tf("s")
    W1 = control.ss((s / s_peak + bandwidth) / (s + 1e-4 * bandwidth))
    W2 = control.ss([], [], [], control_weight * np.eye(m))
    W3 = control.ss((s / t_omega + 1.0 / s_peak) / (s / (50.0 * t_omega) + 1.0))
    with warnings.catch_warnings():  # python-control's own augw still calls connect()
        warnings.filterwarnings("ignore", "connect\\(\\) is deprecated", FutureWarning)
        K, _, (gamma, _) = control.mixsyn(Gd, W1, W2, W3)
    return K, gamma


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
    (output), balanced-truncated to ``design_order`` states (the one balanced truncation,
    :func:`flexwing.lti.balanced_truncation`; lowered to the minimal order where less), with
    the loop's delay (the zero-order hold's half sample and the one-sample measurement delay,
    1.5 dt) as a first-order Pade factor. Weights: W1 = (s / s_peak + bandwidth) / (s +
    1e-4 bandwidth) on S (integral-like action below ``bandwidth``, ||S|| <= about s_peak),
    ``control_weight`` on K S (the deflection commands per unit lift error, in w_max per
    cl_scale), W3 = (s / t_omega + 1 / s_peak) / (s / (50 t_omega) + 1) on T (roll-off above
    ``t_omega``, where the models were not validated). The continuous controller is sampled
    by Tustin's rule and run with the actuator law inside the controller
    (:func:`_kinematic_controller`); the design checks use the full sampled plant.

    Parameters
    ----------
    model : PulseModel or Rom
        The models of the actuators.
    dt : float
        The sample time.
    inputs : sequence of str, optional
        The actuators' input labels (default all of the model's).
    w_max, cl_scale : float
        Input and output scales.
    bandwidth, s_peak, control_weight, t_omega : float
        The weights above (s_peak > 1).
    actuator_omega, actuator_damping : float
        The actuator law's natural frequency and damping ratio.
    design_order : int
        States of the balanced-truncated design plant.

    Returns
    -------
    Servo
        The sampled controller (its state labels in ``design["states"]``), the full sampled
        plant and the design record (``gamma`` the H-infinity norm achieved).
    """
    models = models_of(model, inputs)
    labels = [m.input for m in models]
    pos = dict(dt=dt, w_max=w_max, cl_scale=cl_scale, bandwidth=bandwidth, s_peak=s_peak,
               control_weight=control_weight, t_omega=t_omega, actuator_omega=actuator_omega,
               actuator_damping=actuator_damping)  # fmt: skip
    bad = [k for k, v in pos.items() if not v > 0]
    if bad:
        raise ValueError(f"design_hinf: {', '.join(bad)} must be > 0")
    if s_peak <= 1.0:
        raise ValueError(f"design_hinf: s_peak must be > 1, got {s_peak}")
    m = len(labels)
    G = _design_plant(models, actuator_omega, actuator_damping, (w_max, cl_scale), design_order)
    order = int(G.nstates)
    tau = loop_delay(dt)
    Gd = control.series(G, control.ss(control.tf([-tau / 2, 1.0], [tau / 2, 1.0])))
    K, gamma = _mixsyn(Gd, m, bandwidth, s_peak, control_weight, t_omega)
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
