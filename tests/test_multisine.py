"""The multisine validation excitation: the maneuver (issue 20, section 4) and its Bode fit.

FIXTURES: the "DNS runs" are synthetic datasets whose lift is the exact response of the
one-state model of tests/test_validation.py (not DNS output), so the fitted magnitudes and
phases have known values: the model's frequency response.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from test_validation import fixture_model, fixture_run, sine_spec

from flexwing import lti, rom, validation
from flexwing.maneuvers import Multisine, base_frequency, low_peak_phases, maneuver_from_dict

OMEGAS = [0.5, 1.0, 2.0, 4.0]


def multisine_spec(omegas=OMEGAS, amplitude=0.001, ramp_periods=1.0):
    return {"kind": "multisine", "amplitude": amplitude, "omegas": list(omegas),
            "ramp_periods": ramp_periods}  # fmt: skip


def test_base_frequency_is_the_largest_common_divisor_and_refuses_incommensurate_sets():
    assert base_frequency([0.5, 1.0, 2.0, 4.0]) == 0.5
    assert base_frequency([2.0, 3.0]) == 1.0
    assert base_frequency([1.0, 4.0]) == 1.0
    assert base_frequency([0.3, 1.0]) == pytest.approx(0.1)
    with pytest.raises(ValueError, match="not integer multiples"):
        base_frequency([1.0, math.pi])


def test_multisine_derivatives_are_those_of_its_W_and_it_repeats_every_base_period():
    """W_dot and W_ddot against 4th-order central differences of W (step h: error ~ h^4 W^(5),
    below 1e-9 of the amplitude here), inside the smooth ramp and after it; after the ramp W is
    periodic with the base period 4 pi."""
    m = maneuver_from_dict(multisine_spec())
    h = 1e-3
    t = np.linspace(0.5, 30.0, 400)

    def d(f, t):
        return (-f(t + 2 * h) + 8 * f(t + h) - 8 * f(t - h) + f(t - 2 * h)) / (12 * h)

    W, Wd, Wdd = m(t)
    assert np.max(np.abs(d(lambda s: m(s)[0], t) - Wd)) < 1e-9
    assert np.max(np.abs(d(lambda s: m(s)[1], t) - Wdd)) < 1e-8
    late = t[t > m.period]
    # round-off: the sine arguments (up to ~250) carry ~250 eps, times the amplitude 1e-3
    assert np.allclose(m(late)[0], m(late + m.period)[0], rtol=0, atol=1e-15)
    assert m(np.array([-1.0, 0.0]))[0].tolist() == [0.0, 0.0]  # at rest until t_start


def test_default_phases_keep_the_peak_near_the_lowest_a_phase_grid_finds():
    """Four equal components at octaves: in phase the peak is 4 a. The default phases'
    peak is within 2 % of the lowest over a 24^3 grid of phases (independent brute force,
    ~2.48 a, crest factor 1.75), the 2 % being what a grid of pi/12 spacing can miss."""
    om = np.array(OMEGAS)
    t = np.arange(512) * (4 * np.pi) / 512
    ph = low_peak_phases(OMEGAS)
    peak = np.max(np.abs(np.sin(om[:, None] * t + np.array(ph)[:, None]).sum(axis=0)))
    g = np.arange(24) * 2 * np.pi / 24
    grid = np.stack(np.meshgrid(g, g, g, indexing="ij"), -1).reshape(-1, 3)
    best = np.inf
    for chunk in np.array_split(grid, 64):
        p = np.concatenate([np.zeros((len(chunk), 1)), chunk], axis=1)
        y = np.sin(om[None, :, None] * t + p[:, :, None]).sum(axis=1)
        best = min(best, float(np.max(np.abs(y), axis=1).min()))
    assert peak <= 1.02 * best
    # numerics of the reference: four sines of rms sqrt(2) a at a good multisine's crest factor
    # (at most about 1.8, Schroeder 1970) peak below 1.8 sqrt(2) a = 2.55 a
    assert best < 2.6


def test_multisine_round_trips_and_refuses_bad_parameters():
    m = maneuver_from_dict(multisine_spec())
    assert maneuver_from_dict(m.to_dict()) == m
    assert m.dt_limit(10.0) == pytest.approx(2 * np.pi / 4.0 / 40)
    with pytest.raises(ValueError, match="distinct"):
        Multisine(amplitude=0.001, omegas=(1.0, 1.0))
    with pytest.raises(ValueError, match="'amplitude' must hold 2"):
        Multisine(amplitude=(0.001, 0.002, 0.003), omegas=(1.0, 2.0))
    with pytest.raises(ValueError, match="not integer multiples"):
        Multisine(amplitude=0.001, omegas=(1.0, 2.0**0.5))


def test_multisine_bode_matches_the_model_and_the_single_sine_bode():
    """One multisine run gives the model's frequency response at all four frequencies (the
    transient of the pole at -0.5 has decayed to e^-10 of its size at t = 20), and the same
    points as four single-sine runs, to 1e-4 (each fit sees the discretised model response, the
    same tolerance the single-sine fit meets in test_validation)."""
    model = fixture_model()
    spec = multisine_spec()
    m = maneuver_from_dict(spec)
    fit_periods = 2
    t_end = 20.0 + fit_periods * m.period
    t = np.arange(0.0, t_end + 1e-9, 0.005)
    ds = fixture_run(model, {"mode1": spec}, t)
    multi = validation.bode_dataset([ds], OMEGAS, fit_periods, model)
    assert multi.attrs["excitation"] == "multisine"
    assert np.all(np.abs(multi["magnitude_rel_error"].values) < 1e-4)
    assert np.all(np.abs(multi["phase_error"].values) < 0.01)
    mag, _ = rom.frequency_response(model, OMEGAS, wrt="W_ddot")
    assert multi["dns_magnitude"].values == pytest.approx(mag, rel=1e-4)
    runs = []
    for w in OMEGAS:
        period = 2 * math.pi / w
        tt = np.arange(0.0, 30.0 + 2 * period + 1e-9, period / 200)
        runs.append(fixture_run(model, {"mode1": sine_spec(w)}, tt))
    single = validation.bode_dataset(runs, OMEGAS, 2, model)
    assert single.attrs["excitation"] == "single"
    assert multi["dns_magnitude"].values == pytest.approx(single["dns_magnitude"].values, rel=1e-4)
    dphase = lti.wrap_degrees(multi["dns_phase"].values - single["dns_phase"].values)
    assert np.all(np.abs(dphase) < 0.01)


def test_a_single_sine_run_is_refused_as_a_multisine():
    """One run given for several frequencies must be a multisine of them: a single-sine run's
    W has no component at the others, and the fit says so instead of dividing by zero."""
    model = fixture_model()
    t = np.arange(0.0, 40.0, 0.005)
    ds = fixture_run(model, {"mode1": sine_spec(1.0)}, t)
    with pytest.raises(ValueError, match="not a multisine"):
        validation.bode_dataset([ds], [1.0, 2.0], 2, model)


@pytest.mark.physics
def test_multisine_dns_gives_the_single_sine_bode_points(tmp_path):
    """DNS (96 x 80, dx_min 0.02, mode 1 at M = 0.2): one multisine run at omega = 1 and 2
    against one single-sine run per frequency, magnitude of C_L / W_ddot within 1 % and phase
    within 1 deg: a tenth of the Bode targets (10 %, 10 deg), so that the choice of excitation
    cannot use more than a tenth of a Bode check's budget. The lift is linear at this amplitude
    (the cubic part is 0.2 % of the pulse's peak, tests/test_dns_physics.py), so the two differ
    only by what is left of the start-up transient in the fit window."""
    from test_rkl import _plate_case

    from flexwing.dns import run_baseflow, run_forced, validate_case

    grid = (96, 80, 0.02, 6.0)
    omegas, amp, fit_periods, settle = [1.0, 2.0], 0.0017453, 2, 6.0
    out = {"dt_output": 0.01}
    base = tmp_path / "base.nc"
    run_baseflow(validate_case(_plate_case(*grid, {}, residual=1e-4, t_end=1.0, **out)), base)

    def run(name, spec, t_end):
        case = validate_case(_plate_case(*grid, {"mode1": spec}, t_end=t_end, **out))
        return run_forced(case, tmp_path / f"{name}.nc", base)

    single = []
    for w in omegas:
        period = 2 * math.pi / w
        t_end = (math.ceil(settle / period) + fit_periods) * period
        single.append(run(f"w{w:g}", sine_spec(w, amplitude=amp), round(t_end, 2)))
    period0 = 2 * math.pi / base_frequency(omegas)
    t_end = (math.ceil(settle / period0) + fit_periods) * period0
    multi = run("multi", multisine_spec(omegas, amplitude=amp / math.sqrt(2)), round(t_end, 2))
    table = validation.multisine_comparison(single, multi, omegas, fit_periods)
    print(table.to_string())
    assert np.all(np.abs(table["magnitude_rel_diff"]) < 0.01)
    assert np.all(np.abs(table["phase_diff_deg"]) < 1.0)
