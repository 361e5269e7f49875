"""flexwing.control's lift servo on known models (not DNS): the closed loop's eigenvalues are
those of the LQR and the estimator (separation), the integral action removes the steady error
of a mismatched plant, |S| = 1 at a single actuator's RHP zero (the interpolation constraint),
the design checks of the multi-actuator servo, and the controller file's arrays run the same
loop as the design (flexwing.discrete, what the DNS reads)."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import control
import numpy as np
import pytest
import scipy.linalg as sla
from conftest import load_campaign

from flexwing import control as fc
from flexwing import rom
from flexwing.discrete import DiscreteLTI, load_discrete, save_discrete
from flexwing.maneuvers import Commanded, maneuver_from_dict
from flexwing.model import PulseModel

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT / "tests" / "data" / "default_M0.2"
DT = 0.05
DESIGN = dict(w_max=0.0035, w_ddot_max=0.003, cl_scale=0.0032, integral_time=1.0)


def _model(label, C_W, C_Wdot, poles, gains):
    """Eq. 5 model with a diagonal transient: C_L = sum_i g_i x_i + C_W W + C_Wdot W_dot,
    x_i' = p_i x_i + W_ddot."""
    n = len(poles)
    return PulseModel(
        A=np.diag(poles), B=np.ones(n), C=np.asarray(gains, float), C_W=C_W, C_Wdot=C_Wdot,
        C_Wddot=0.0, hsv=np.ones(n), order=n, order_reason="test", diagnostics={}, input=label,
        mach=0.2, reynolds=100.0,
    )  # fmt: skip


@pytest.fixture(scope="module")
def models():
    """Mode-like models: an inverse response (H_W = C_W + C_Wdot s + ...: RHP zero near
    -C_W/C_Wdot) for the odd ones, a slow lag without instantaneous lift for the even one."""
    return [
        _model("mode1", 1.8, -5.0, [-0.5, -3.0], [0.2, -0.1]),
        _model("mode2", 1.8, 1.0, [-0.4, -2.0], [-1.5, 0.3]),
        _model("mode3", 0.3, -1.5, [-0.6, -4.0], [0.05, 0.02]),
    ]


@pytest.fixture(scope="module")
def servo(models):
    return fc.design_servo(fc.combine(models), dt=DT, **DESIGN)


def test_the_designs_defaults_are_the_config_schemas():
    """design_servo's and design_hinf's keyword defaults are those of the campaign schema's
    control block (integral_time was 2.0 against the schema's 1.0): the schema is where a
    default is defined, the library follows it."""
    import inspect

    import yaml

    schema = yaml.safe_load((ROOT / "workflow" / "schemas" / "config.schema.yaml").read_text())
    block = schema["properties"]["control"]["properties"]
    for design, props in ((fc.design_servo, block), (fc.design_hinf, block["hinf"]["properties"])):
        defaults = {k: p.default for k, p in inspect.signature(design).parameters.items()
                    if p.default is not inspect.Parameter.empty and k != "inputs"}  # fmt: skip
        assert defaults, design
        for key, value in defaults.items():
            assert props[key]["default"] == value, (design.__name__, key)


def test_closed_loop_eigenvalues_are_the_lqr_and_estimator_ones(servo):
    rho = fc.design_checks(servo)["closed_loop_spectral_radius"]
    d = servo.design
    assert rho < 1.0
    # separation principle: the loop's slowest eigenvalue is the slower of the two designs;
    # bound: an eigenvalue to n eps ||A|| kappa (first order; kappa = |y| |x| / |y^H x| from the
    # closed loop's left and right eigenvectors), that of the slowest one, on both sides; the
    # others (a near-defective pair at 0 has kappa ~ 1e7) stay below it within their own bounds
    A = np.asarray(fc.closed_loop(servo).A, float)
    lam, yl, xr = sla.eig(A, left=True, right=True)
    yx = np.abs(np.sum(yl.conj() * xr, axis=0))
    kappa = np.linalg.norm(yl, axis=0) * np.linalg.norm(xr, axis=0) / yx
    err = A.shape[0] * np.finfo(float).eps * np.linalg.norm(A, 2) * kappa
    top = np.argmax(np.abs(lam))
    rest = np.arange(lam.size) != top
    assert np.all(np.abs(lam[rest]) + err[rest] < np.abs(lam[top]) - err[top])
    assert rho == pytest.approx(
        max(d["lqr_poles_max_abs"], d["estimator_poles_max_abs"]), abs=2 * err[top]
    )


def test_integral_action_removes_the_steady_error_of_a_mismatched_plant(models, servo):
    wrong = [replace(m, C_W=1.2 * m.C_W) for m in models]  # 20 % more quasi-steady lift
    detuned = fc.Servo(ss=servo.ss, plant=fc.sampled_plant(wrong, DT), dt=DT, inputs=servo.inputs)
    r = np.full(2000, 0.0032)
    for s in (servo, detuned):
        cl, _ = fc.simulate_loop(s, r)
        # the integral's mode decays as 0.99^k: after 2000 samples 1e-8 of the step is left
        assert abs(cl[-1] / r[-1] - 1.0) < 1e-6
    cl, w_ddot = fc.simulate_loop(servo, r)
    W = np.cumsum(np.cumsum(w_ddot, axis=1), axis=1) * DT**2  # to O(dt) of the exact one
    W_ss = np.array(servo.design["W_per_unit_lift"]) * r[-1]
    np.testing.assert_allclose(W[:, -1], W_ss, rtol=0.05)  # the least weighted deflections
    assert np.sum(W_ss * [m.C_W for m in models]) == pytest.approx(r[-1], rel=1e-12)


def test_sensitivity_is_one_at_a_single_actuators_rhp_zero(models):
    single = fc.design_servo(fc.combine(models), dt=DT, inputs=["mode1"], **DESIGN)
    c = fc.design_checks(single)
    assert c["stable"]
    assert c["rhp_zeros_z"].size == 1
    # the sampled zero sits near exp(z dt) of the continuous one, z = C_W/|C_Wdot| roughly
    z_cont = fc.control_facts(models[0])["rhp_zero_values"]
    assert c["rhp_zeros_s"][0].real == pytest.approx(z_cont[0].real, rel=1e-2)
    # interpolation: S = 1/(1 + L) and L(z) = 0 at a zero of the plant, for any controller
    assert c["S_at_rhp_zeros"][0] == pytest.approx(1.0, abs=1e-6)


def test_simulate_loop_is_the_closed_loops_state_recursion(servo):
    """simulate_loop (python-control's forced_response on the discrete closed loop) gives the
    samples of the recursion x[k+1] = A x[k] + B v[k], y[k] = C x[k] + D v[k] from rest, to
    round-off, with and without a disturbance and on records of one and two samples."""
    cl = fc.closed_loop(servo)
    A, B, C, D = (np.asarray(M, float) for M in (cl.A, cl.B, cl.C, cl.D))
    rng = np.random.default_rng(7)
    for n, with_d in ((300, True), (300, False), (2, True), (1, True)):
        r = 0.0032 * rng.standard_normal(n)
        d = 0.001 * rng.standard_normal(n) if with_d else None
        v = np.vstack([r, np.zeros(n) if d is None else d])
        x, y = np.zeros(A.shape[0]), np.empty((C.shape[0], n))
        for k in range(n):
            y[:, k] = C @ x + D @ v[:, k]
            x = A @ x + B @ v[:, k]
        cl_k, u_k = fc.simulate_loop(servo, r, d)
        assert type(cl_k) is np.ndarray and u_k.shape == (len(servo.inputs), n)
        # the same products summed in another order: round-off, ~n eps per step carried over
        # the record by a stable loop (spectral radius < 1), far inside 1e-12 of the signal
        np.testing.assert_allclose(cl_k, y[0], rtol=1e-12, atol=1e-12 * np.max(np.abs(y[0])))
        np.testing.assert_allclose(u_k, y[1:], rtol=1e-12, atol=1e-12 * np.max(np.abs(y[1:])))


def test_gust_prediction_is_the_designed_loop_driven_by_the_gust_model(servo):
    """The models' own prediction of the gust task: the disturbance model's lift (Kussner's
    function) fed to the designed loop is simulate_loop's output to round-off, and the loop,
    whose |S| rises with frequency, rejects a slow gust better than a fast one."""
    from flexwing.disturbance import KUSSNER
    from flexwing.dns.boundaries import Gust

    t = np.arange(0.0, 40.0, DT)
    out = {}
    for length in (3.0, 30.0):
        v = Gust(amplitude=0.01, length=length, x_start=-3.0).at_leading_edge(t)
        out[length] = p = fc.gust_prediction(servo, KUSSNER, t, v)
        np.testing.assert_allclose(p["cl_open"], KUSSNER.response(t, v), rtol=0, atol=1e-15)
        cl, u = fc.simulate_loop(servo, np.zeros_like(t), p["cl_open"])
        np.testing.assert_array_equal(p["cl_closed"], cl)
        np.testing.assert_array_equal(p["w_ddot"], u)
    assert 0.5 < out[3.0]["peak_reduction"] < out[30.0]["peak_reduction"] < 1.0
    assert out[3.0]["rms_reduction"] < out[30.0]["rms_reduction"]


def test_the_campaigns_servo_passes_the_design_checks():
    """The default config's design on the default campaign's reduced models (DNS-identified,
    committed in tests/data): stable, disk margins >= 6 dB and 45 deg at every plant input,
    ||S||inf <= 2, and no RHP zero common to the three modes (mode 1 alone has one at 0.41)."""
    cfg = load_campaign()["control"]
    models = rom.combine([rom.load_model(DATA / f"mode{k}_reduced.nc") for k in (1, 2, 3)])
    servo = fc.design_servo(
        models, dt=cfg["sample_time"], w_max=cfg["w_max"], w_ddot_max=cfg["w_ddot_max"],
        cl_scale=cfg["cl_step"], integral_time=cfg["integral_time"],
        noise_ratio=cfg["noise_ratio"],
    )  # fmt: skip
    c = fc.design_checks(servo)
    assert c["rhp_zeros_z"].size == 0  # the 1 x 3 plant keeps rank 1 at each mode's zero
    assert c["stable"]
    assert c["disk_gain_margin_db_min"] >= 6.0
    assert c["disk_phase_margin_deg_min"] >= 45.0
    assert c["S_peak"] <= 2.0


def _file_runs_the_designed_loop(servo, ctrl, models):
    """The loop by hand, the plant sampled exactly and the controller from its file, equals
    the designed loop (`simulate_loop`), and so does the servo the summary rule rebuilds."""
    r = np.where(np.arange(300) >= 20, 0.0032, 0.0)
    cl_ref, u_ref = fc.simulate_loop(servo, r)
    P = servo.plant
    A, B, C = (np.asarray(M) for M in (P.A, P.B, P.C))
    x, y_prev = np.zeros(A.shape[0]), 0.0
    cl, u = np.empty(r.size), np.empty((3, r.size))
    for k, rk in enumerate(r):
        cl[k] = (C @ x).item()
        u[:, k] = ctrl.step([rk, y_prev])
        x, y_prev = A @ x + B @ u[:, k], cl[k]
    np.testing.assert_allclose(cl, cl_ref, atol=1e-12 * np.abs(cl_ref).max(), rtol=1e-9)
    np.testing.assert_allclose(u, u_ref, atol=1e-9 * np.abs(u_ref).max(), rtol=1e-9)
    back = fc.servo_from(ctrl, fc.combine(models))
    np.testing.assert_allclose(fc.simulate_loop(back, r)[0], cl_ref, rtol=1e-9, atol=1e-15)
    return back


def test_the_controller_file_runs_the_designed_loop(models, servo, tmp_path):
    path = save_discrete(fc.to_discrete(servo), tmp_path / "servo.nc")
    ctrl = load_discrete(path)
    assert isinstance(ctrl, DiscreteLTI) and ctrl.dt == DT
    assert ctrl.inputs == ["r", "C_L_prev"] and ctrl.outputs[0] == "W_ddot_mode1"
    _file_runs_the_designed_loop(servo, ctrl, models)


def test_commanded_input_integrates_held_accelerations_exactly():
    m = maneuver_from_dict({"kind": "commanded", "sample_time": 0.1})
    assert isinstance(m, Commanded)
    t = np.linspace(-0.05, 0.35, 81)
    np.testing.assert_array_equal(m(t)[0], 0.0)  # no command yet: at rest
    for u in (2.0, -1.0, 0.5):
        m.command(u)
    W, Wd, Wdd = m(t)

    # reference: the piecewise polynomials of W_ddot = 2, -1, 0.5 on [0, .1), [.1, .2), [.2, .3]
    def exact(tt):
        if tt < 0:
            return 0.0, 0.0, 0.0
        W = Wd = 0.0
        for k, u in enumerate((2.0, -1.0, 0.5)):
            s = min(max(tt - 0.1 * k, 0.0), 0.1 if k < 2 else np.inf)
            W, Wd = W + Wd * s + 0.5 * u * s * s, Wd + u * s
        return W, Wd, [2.0, -1.0, 0.5][min(int(tt / 0.1 + 1e-12), 2)]

    ref = np.array([exact(tt) for tt in t]).T
    np.testing.assert_allclose(W, ref[0], atol=1e-15)
    np.testing.assert_allclose(Wd, ref[1], atol=1e-15)
    inner = np.abs(np.mod(t + 1e-9, 0.1)) > 1e-6  # W_ddot jumps at the sample times
    np.testing.assert_array_equal(Wdd[inner & (t >= 0)], ref[2][inner & (t >= 0)])
    again = Commanded(0.1)
    again.restore(m.commands)
    np.testing.assert_array_equal(again(t)[0], W)  # a checkpoint's replay: the same floats
    with pytest.raises(ValueError, match="sample_time"):
        maneuver_from_dict({"kind": "commanded"})
    with pytest.raises(ValueError, match="unknown key"):
        maneuver_from_dict({"kind": "commanded", "sample_time": 0.1, "w": 1})


# --------------------------------------------------------------------------- H-infinity
HINF = dict(w_max=0.0035, cl_scale=0.0032)


@pytest.fixture(scope="module")
def hinf(models):
    """These models' transients are faster and larger than the DNS-identified ones: with the
    default weights the phase margin at the mode-2 input is 40 deg; half the bandwidth and
    twice the control weight give 46."""
    return fc.design_hinf(fc.combine(models), dt=DT, bandwidth=1.0, control_weight=2.0, **HINF)


def test_hinf_design_plant_is_the_projects_balanced_truncation(models, hinf):
    """design_hinf reduces its design plant with flexwing.lti.balanced_truncation (the one of
    flexwing.reduction), lowered to the minimal order: these models' 12-state design plant has
    two Hankel singular values at round-off (1e-17 of the largest) and two at the method's
    floor (5e-9, below sqrt(eps)), so the default order 10 comes out 8."""
    from flexwing.lti import hankel_singular_values
    from flexwing.reduction import balanced_truncation

    assert balanced_truncation is fc.synthesis.balanced_truncation
    assert hinf.design["design_order"] == 8
    G = fc.synthesis._truncated(control.ss(-np.diag([1.0, 2.0, 3.0]), np.ones((3, 1)),
                                           np.ones((1, 3)), 0.0), 2)  # fmt: skip
    assert G.nstates == 2
    hsv = hankel_singular_values(-np.diag([1.0, 2.0, 3.0]), np.ones((3, 1)), np.ones((1, 3)))
    # Glover's bound on the truncation's H-infinity error
    w = np.logspace(-3, 3, 400)
    full = np.sum(1.0 / (1j * w[:, None] + [1.0, 2.0, 3.0]), axis=1)
    assert np.max(np.abs(full - G(1j * w))) <= 2.0 * hsv[2] * (1 + 1e-9)


def test_hinf_servo_passes_the_design_checks(hinf):
    """Stable, disk margins >= 6 dB and 45 deg at every plant input, ||S||inf <= 2 and a
    bandwidth within the limits, all on the full sampled plant (the design plant was
    truncated)."""
    c = fc.design_checks(hinf)
    assert c["stable"]
    assert c["disk_gain_margin_db_min"] >= 6.0
    assert c["disk_phase_margin_deg_min"] >= 45.0
    assert c["S_peak"] <= 2.0
    assert 0.0 < c["bandwidth"] <= c["bandwidth_limit"]
    assert np.isfinite(hinf.design["gamma"])
    assert hinf.design["design_order"] < hinf.plant.nstates


def test_hinf_integral_weight_removes_the_steady_error_of_a_mismatched_plant(models, hinf):
    """W1 = (s/2 + wb)/(s + 1e-4 wb) asks |S(0)| <= gamma 1e-4: a plant with 20 % more
    quasi-steady lift than designed for is still tracked to 1e-3 of the step."""
    wrong = [replace(m, C_W=1.2 * m.C_W) for m in models]
    detuned = fc.Servo(ss=hinf.ss, plant=fc.sampled_plant(wrong, DT), dt=DT, inputs=hinf.inputs)
    r = np.full(2000, 0.0032)
    for s in (hinf, detuned):
        cl, w_ddot = fc.simulate_loop(s, r)
        assert abs(cl[-1] / r[-1] - 1.0) < 1e-3
        # the actuator law keeps the commanded accelerations near the design's scale
        assert np.abs(w_ddot).max() < 3 * 0.003


def test_hinf_sensitivity_is_one_at_a_single_actuators_rhp_zero(models):
    """The interpolation constraint for the H-infinity design too (a test of the toolchain):
    mode 1 alone has an RHP zero z, |S(z)| = 1 to 1e-6, and the achieved bandwidth stays
    below z/2 when the weight asks for less."""
    z = fc.control_facts(models[0])["rhp_zero_values"][0].real
    single = fc.design_hinf(fc.combine(models), dt=DT, inputs=["mode1"], bandwidth=0.3 * z,
                            **HINF)  # fmt: skip
    c = fc.design_checks(single)
    assert c["stable"] and c["rhp_zeros_z"].size == 1
    assert c["S_at_rhp_zeros"][0] == pytest.approx(1.0, abs=1e-6)
    assert c["bandwidth_limit"] == pytest.approx(c["rhp_zeros_s"][0].real / 2, rel=1e-9)
    assert c["bandwidth"] <= c["bandwidth_limit"]


def test_the_campaigns_hinf_servo_passes_the_design_checks():
    """The default config's H-infinity design on the committed reduced models (DNS-identified):
    the same acceptance as the LQG servo's."""
    cfg = load_campaign()["control"]
    models = rom.combine([rom.load_model(DATA / f"mode{k}_reduced.nc") for k in (1, 2, 3)])
    servo = fc.design_hinf(models, dt=cfg["sample_time"], w_max=cfg["w_max"],
                           cl_scale=cfg["cl_step"], **cfg["hinf"])  # fmt: skip
    c = fc.design_checks(servo)
    assert c["stable"]
    assert c["disk_gain_margin_db_min"] >= 6.0
    assert c["disk_phase_margin_deg_min"] >= 45.0
    assert c["S_peak"] <= 2.0
    assert c["bandwidth"] <= c["bandwidth_limit"]
    assert servo.design["gamma"] < 1.0  # the weights' specification met on the design plant


def test_the_hinf_controller_file_runs_the_designed_loop(models, hinf, tmp_path):
    """The file's arrays and recorded state labels rebuild the same loop (the actuator's W and
    W_dot merged with the plant's, as closed_loop does for the LQG servo)."""
    ctrl = load_discrete(save_discrete(fc.to_discrete(hinf), tmp_path / "hinf.nc"))
    back = _file_runs_the_designed_loop(hinf, ctrl, models)
    assert back.design["kind"] == "hinf_mixsyn"


def test_hinf_rejects_impossible_weights(models):
    with pytest.raises(ValueError, match="bandwidth"):
        fc.design_hinf(fc.combine(models), dt=DT, bandwidth=-1.0, **HINF)
    with pytest.raises(ValueError, match="s_peak"):
        fc.design_hinf(fc.combine(models), dt=DT, s_peak=0.9, **HINF)


def _model_run(servo, r):
    """A closed-loop run file of the designed loop on its own models (what the DNS would
    write if it were the models), sampled at the controller's step."""
    import xarray as xr

    cl, u = fc.simulate_loop(servo, r)
    W = np.empty_like(u)
    for i, row in enumerate(u):
        held = Commanded(servo.dt)
        held.restore(row)
        W[i] = held(np.arange(row.size) * servo.dt)[0]
    return xr.Dataset(
        {"cl": ("time", cl), "cl_reference": ("time", r),
         "W_ddot": (("input", "time"), u), "W": (("input", "time"), W)},
        coords={"time": np.arange(r.size) * servo.dt, "input": servo.inputs},
    )  # fmt: skip


def test_off_design_metrics_compare_with_the_designed_loop_and_check_the_other_plant(models, servo):
    """A controller run where it was designed: no difference from the designed loop and the
    design's own margins. The same controller on a plant with 1.6x the lift (the models of
    another operating point): the run is still compared with the designed loop, and the
    margins are that plant's (a 1.6x loop gain moves them: 6.45 to 6.60 dB here)."""
    r = np.where(np.arange(400) >= 20, 0.0032, 0.0)
    run = _model_run(servo, r)
    same = fc.off_design_metrics(run, servo, servo)
    assert same["dns_vs_rom_nrmse_cl"] < 1e-12
    checks = fc.design_checks(servo)
    assert same["there_disk_gain_margin_db_min"] == checks["disk_gain_margin_db_min"]
    assert same["there_stable"]
    stiffer = [replace(m, C_W=1.6 * m.C_W, C_Wdot=1.6 * m.C_Wdot, C=1.6 * m.C) for m in models]
    there = fc.servo_from(fc.to_discrete(servo), fc.combine(stiffer))
    other = fc.off_design_metrics(run, servo, there)
    assert other["dns_vs_rom_nrmse_cl"] < 1e-12  # the run is compared with the designed loop
    there_checks = fc.design_checks(there)
    for key in ("disk_gain_margin_db_min", "disk_phase_margin_deg_min", "S_peak"):
        assert other[f"there_{key}"] == there_checks[key]
    assert abs(other["there_S_peak"] - checks["S_peak"]) > 1e-3 * checks["S_peak"]


def test_task_acceptance_is_judged_in_the_library_with_the_configs_thresholds():
    """control.task_passes: every maximum judged as validation.checks.within (equal passes),
    the gust's removed fractions as minima (control.gust_removed_min, the schema's 0.5)."""
    acc = {"nrmse_max": 0.1, "tracking_max": 0.02, "gust_removed_min": 0.5}
    step = {"dns_vs_rom_nrmse_cl": 0.1, "steady_error": 0.02}
    assert fc.task_passes("tracking_step", step, acc)
    assert not fc.task_passes("tracking_step", {**step, "steady_error": np.nextafter(0.02, 1)}, acc)
    assert not fc.task_passes("tracking_step", {**step, "dns_vs_rom_nrmse_cl": np.nan}, acc)
    gust = {"dns_vs_rom_nrmse_cl": 0.05, "peak_reduction": 0.5, "rms_reduction": 0.7}
    assert fc.task_passes("gust", gust, acc)
    assert not fc.task_passes("gust", {**gust, "rms_reduction": 0.49}, acc)
    assert not fc.task_passes("gust", gust, {**acc, "gust_removed_min": 0.6})
    multi = {"dns_vs_rom_nrmse_cl": 0.05, "tracking_nrmse_dns": 0.11}
    assert not fc.task_passes("tracking_multisine", multi, acc)
    with pytest.raises(ValueError, match="unknown closed-loop task"):
        fc.task_passes("hover", multi, acc)


def test_one_mapping_from_the_config_to_each_designs_arguments():
    """cases.servo_arguments is the one map of the control block to design_servo / design_hinf
    keywords: every argument it gives is a keyword of that design, and together they cover
    every keyword the design has that the config sets (the rest keep the library's defaults,
    which another test holds to the schema's)."""
    import inspect

    from flexwing.cases import servo_arguments, servo_config

    cfg = load_campaign()
    for kind, fn in (("lqg", fc.design_servo), ("hinf", fc.design_hinf)):
        args = servo_arguments(kind, servo_config(cfg, kind))
        params = set(inspect.signature(fn).parameters) - {"model"}
        assert set(args) <= params, (kind, set(args) - params)
        assert set(args) == params, (kind, params - set(args))
    with pytest.raises(Exception, match="control.controllers"):
        servo_arguments("pid", servo_config(cfg, "lqg"))
