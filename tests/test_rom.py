"""Reduced-order models: exact integration, superposition, frequency response, netCDF round trip."""

import os

import control
import numpy as np
import pytest
import xarray as xr
from conftest import response_dataset

from flexwing import lti, rom
from flexwing.lti import wrap_degrees
from flexwing.maneuvers import LinearRamp, RampHold, Sinusoid
from flexwing.model import PulseModel


def make_model(label, poles, seed, C_Wddot=0.0):
    """A hand-made eq. 5 model (no identification) with real stable poles."""
    rng = np.random.default_rng(seed)
    r = len(poles)
    return PulseModel(
        A=np.diag(poles),
        B=rng.normal(size=(r, 1)),
        C=rng.normal(size=(1, r)),
        C_W=float(rng.normal() * 5),
        C_Wdot=float(rng.normal()),
        C_Wddot=C_Wddot,
        hsv=np.sort(rng.uniform(size=6))[::-1],
        order=r,
        order_reason="test",
        input=label,
        diagnostics={"pulse_error": 1e-3, "order_table": [{"order": 1, "error": None}]},
        mach=0.2,
        reynolds=100.0,
        provenance={"source_dataset": "none (test)"},
    )


@pytest.fixture
def m1():
    return make_model("mode1", [-0.1, -1.0, -5.0], 1)


@pytest.fixture
def m2():
    return make_model("mode2", [-0.3, -2.0], 2, C_Wddot=0.3)


def test_lsim_foh_exact_for_piecewise_linear_input():
    # x' = -2 x + t, x(0) = 0: x = t/2 - 1/4 + exp(-2t)/4, on uniform runs and irregular steps
    rng = np.random.default_rng(0)
    t = np.unique(
        np.concatenate(
            [np.linspace(0, 1, 101), 1 + np.cumsum(rng.uniform(0, 0.05, 60)), np.linspace(4, 6, 41)]
        )
    )
    x = lti.lsim_foh(np.array([[-2.0]]), np.array([[1.0]]), t, t[None, :])
    np.testing.assert_allclose(x[0], t / 2 - 0.25 + np.exp(-2 * t) / 4, rtol=1e-12, atol=1e-14)
    # a defective A (double integrator) takes the matrix-exponential path: x0 = t^2/2
    x = lti.lsim_foh(
        np.array([[0.0, 1.0], [0.0, 0.0]]), np.array([[0.0], [1.0]]), t, np.ones((1, t.size))
    )
    np.testing.assert_allclose(x[0], t**2 / 2, rtol=1e-12, atol=1e-14)


def test_simulate_matches_python_control(m2):
    man = RampHold(w_max=0.01, a=11.0, t1=1.0, t2=3.0, t3=4.0, t4=6.0)
    t = np.arange(0.0, 12.0, 1e-3)
    W, Wd, Wdd = man(t)
    ref = control.forced_response(m2.ss, t, Wdd, initial_state=np.r_[np.zeros(2), W[0], Wd[0]])
    cl = rom.simulate(m2, t, man)
    assert rom.relative_l2_error(np.asarray(ref.outputs), cl) < 1e-6


def test_superposition_equals_sum(m1, m2):
    R = rom.combine([m1, m2])
    assert R.inputs == ["mode1", "mode2"] and R["mode2"] is m2
    a = RampHold(w_max=0.01, a=11.0, t1=1.0, t2=3.0, t3=4.0, t4=6.0)
    b = Sinusoid(amplitude=0.005, omega=2.0, t_start=0.5)
    t = np.linspace(0, 15, 3001)
    both = rom.simulate(R, t, {"mode1": a, "mode2": b})
    np.testing.assert_allclose(both, rom.simulate(m1, t, a) + rom.simulate(m2, t, b), atol=1e-15)
    # the stacked StateSpace (states stacked, outputs summed) gives the same lift
    ss = R.ss
    assert ss.ninputs == 2 and ss.nstates == 3 + 2 + 2 + 2
    # (integrated in its W_ddot-driven form: equal up to the first-order-hold error)
    y_ss = rom.simulate(ss, t, {"mode1": a, "mode2": b})
    assert rom.relative_l2_error(both, y_ss) < 1e-5
    # inputs not given are held still; arrays work like maneuvers
    np.testing.assert_array_equal(rom.simulate(R, t, {"mode1": a}), rom.simulate(m1, t, a))
    np.testing.assert_allclose(rom.simulate(m1, t, a(t)), rom.simulate(m1, t, a), atol=0)
    with pytest.raises(ValueError, match="not in model"):
        rom.simulate(R, t, {"mode9": a})
    with pytest.raises(ValueError, match="duplicate"):
        rom.combine([m1, m1])


def test_frequency_response_wrt_W_and_W_ddot(m1, m2):
    w = np.logspace(-2, 1.5, 50)
    mag_dd, ph_dd = rom.frequency_response(m2, w, wrt="W_ddot")
    H = np.array([control.evalfr(m2.ss, 1j * wi) for wi in w]).ravel()
    np.testing.assert_allclose(mag_dd, np.abs(H), rtol=1e-10)
    np.testing.assert_allclose(wrap_degrees(ph_dd - np.angle(H, deg=True)), 0, atol=1e-8)
    mag, ph = rom.frequency_response(m2, w, wrt="W")
    np.testing.assert_allclose(mag, w**2 * mag_dd, rtol=1e-12)
    assert np.all(np.abs(wrap_degrees(ph_dd + 180 - ph)) < 1e-9)
    assert np.all((ph > -180) & (ph <= 180))
    assert mag[0] == pytest.approx(abs(m2.C_W), rel=1e-3)  # DC gain from W is C_W
    _, ph_u = rom.frequency_response(m2, w, unwrap=True)
    assert np.max(np.abs(np.diff(ph_u))) < 90
    R = rom.combine([m1, m2])
    magR, _ = rom.frequency_response(R, w)
    assert magR.shape == (2, w.size)
    np.testing.assert_allclose(magR[1], mag, rtol=1e-12)
    with pytest.raises(ValueError, match="wrt"):
        rom.frequency_response(m2, w, wrt="W_dot")


def test_metrics_known_values():
    assert rom.relative_l2_error([3.0, 4.0], [3.0, 4.5]) == pytest.approx(0.1)
    dphi = wrap_degrees(np.array([-170.0, 90.0]) - np.array([170.0, -90.0]))
    np.testing.assert_allclose(dphi, [20.0, 180.0])  # wrapped to (-180, 180]
    with pytest.raises(ValueError):
        rom.relative_l2_error([0.0, 0.0], [1.0, 1.0])


def test_netcdf_round_trip(tmp_path, m1, m2):
    p = rom.save_model(m1, tmp_path / "m1.nc")
    back = rom.load_model(p)
    assert back == m1 and back is not m1
    for k in ("A", "B", "C", "hsv"):
        np.testing.assert_array_equal(getattr(back, k), getattr(m1, k))
    assert back.diagnostics == m1.diagnostics and back.provenance == m1.provenance
    R = rom.combine([m1, m2])
    back = rom.load_model(rom.save_model(R, tmp_path / "sub" / "rom.nc"))
    assert isinstance(back, rom.Rom) and back == R
    t = np.linspace(0, 5, 101)
    man = {"mode1": LinearRamp(w_max=1e-3, a=100.0, t1=0.1, t2=0.2)}
    np.testing.assert_array_equal(rom.simulate(back, t, man), rom.simulate(R, t, man))
    assert sorted(os.listdir(tmp_path)) == ["m1.nc", "sub"]  # no temporary file left
    with xr.open_dataset(tmp_path / "m1.nc") as ds:
        assert ds.attrs["code_version"] and ds.attrs["Conventions"].startswith("CF")
        for v in ds.data_vars.values():
            assert "units" in v.attrs and "long_name" in v.attrs
    xr.Dataset({"x": ("t", [1.0])}).to_netcdf(tmp_path / "other.nc")
    with pytest.raises(ValueError, match="not a flexwing model"):
        rom.load_model(tmp_path / "other.nc")


def test_response_dataset_follows_dns_contract(m1):
    t = np.linspace(0, 2, 201)
    ds = response_dataset(
        m1, t, {"mode1": LinearRamp(w_max=1e-3, a=100, t1=0.1, t2=0.2)}, mach=0.2, reynolds=100.0
    )
    assert dict(ds.sizes) == {"time": 201, "input": 1}
    assert ds["W"].dims == ("input", "time") and ds["cl"].dims == ("time",)
    assert ds.attrs["mach"] == 0.2 and list(ds["input"].values) == ["mode1"]


def test_rhp_zeros_one_test_for_every_table():
    """One right-half-plane test (lti.rhp_zeros) behind control_facts, the reduction table and
    rom_summary: Re z > 1e-9 max(1, |z|); a zero on the imaginary axis up to pencil round-off
    is not counted, the bare Re z > 0 (tol 0) counts it."""
    z = np.array([2.0 + 0j, -1.0 + 3j, 1e-13 + 5j, 0.5 - 0.5j, -1e-12 + 0j])
    np.testing.assert_array_equal(lti.rhp_zeros(z), [2.0, 0.5 - 0.5j])
    np.testing.assert_array_equal(lti.rhp_zeros(z, tol=0.0), [2.0, 1e-13 + 5j, 0.5 - 0.5j])
    assert lti.rhp_zeros([]).size == 0
    from flexwing.validation.summary import _rhp

    assert _rhp([[2.0, 0.0], [1e-13, 5.0], -1.0]) == [2.0 + 0j]
