"""The rule scripts model_reduction.py, mach_sweep.py and grid_convergence.py executed with a
mock `snakemake` object (as in test_workflow_scripts.py) on small synthetic inputs with known
answers (FIXTURES: not DNS output)."""

from __future__ import annotations

import math

import control
import numpy as np
import pandas as pd
import pytest
import xarray as xr
from conftest import response_dataset
from test_reduction import _random_stable
from test_reduction_norms import LINF_TOL, hsv_roundoff
from test_validation import _mach_fixture, fixture_model, fixture_run, sine_spec
from test_workflow_scripts import Files, mock, script

from flexwing import rom, validation
from flexwing.maneuvers import LinearRamp
from flexwing.model import PulseModel

EPS = np.finfo(float).eps


def test_model_reduction_script_saves_the_smallest_adequate_order(tmp_path):
    """An 8-state model, its pulse and two sine runs in; out the order table with the one
    chosen order (the smallest within the thresholds) and the reduced model at that order,
    whose pulse error is the table's and whose H-infinity distance to the full model is
    within Glover's bound (2 x the discarded HSVs, to linfnorm's 1e-10 and the HSVs' own
    round-off, see test_reduction_norms.py)."""
    A, B, C = _random_stable()
    model = PulseModel(A=A, B=B, C=C, C_W=1.0, C_Wdot=0.5, C_Wddot=0.0, hsv=np.zeros(8),
                       order=8, order_reason="test", diagnostics={}, input="mode1",
                       mach=0.2)  # fmt: skip
    t = np.linspace(0.0, 40.0, 4001)
    pulse = response_dataset(model, t, {"mode1": LinearRamp(w_max=1e-3, a=50.0, t1=0.1,
                                                            t2=0.3)})  # fmt: skip
    omegas = [0.5, 2.0]
    runs = []
    for w in omegas:
        tw = np.arange(0.0, 30.0 + 4 * math.pi / w + 1e-9, 2 * math.pi / w / 100)
        runs.append(fixture_run(model, {"mode1": sine_spec(w)}, tw))
    bode = validation.bode_dataset(runs, omegas, 2, model)
    paths = {k: str(tmp_path / f"{k}.nc") for k in ("model", "dns", "bode")}  # dns: the pulse
    rom.save_model(model, paths["model"])
    pulse.to_netcdf(paths["dns"])
    bode.to_netcdf(paths["bode"])
    thresholds = {"pulse_error_max": 0.02, "bode_magnitude_rel_max": 0.05,
                  "bode_phase_deg_max": 5.0}  # fmt: skip
    out = Files(table=str(tmp_path / "red.csv"), model=str(tmp_path / "reduced.nc"))
    script("model_reduction").main(
        mock(tmp_path, output=out, params={"thresholds": thresholds}, **paths)
    )
    table = pd.read_csv(out.table)
    assert list(table["order"]) == list(range(1, 9)) and (table["mach"] == 0.2).all()
    ok = (
        (table["pulse_error"] <= 0.02)
        & (table["bode_mag_err_max"] <= 0.05)
        & (table["bode_phase_err_deg_max"] <= 5.0)
    )
    order = int(table.loc[ok, "order"].min())
    assert 1 < order < 8  # a real choice: neither the smallest nor the full order
    assert table["chosen"].tolist() == [r == order for r in range(1, 9)]
    reduced = rom.load_model(out.model)
    assert reduced.order == order and reduced.input == "mode1"
    assert (reduced.C_W, reduced.C_Wdot) == (1.0, 0.5)
    err = rom.relative_l2_error(pulse["cl"].values, rom.simulate(reduced, t, LinearRamp(
        w_max=1e-3, a=50.0, t1=0.1, t2=0.3)))  # fmt: skip
    row = table[table["order"] == order].iloc[0]
    assert err == row["pulse_error"]  # the same model and computation, re-read
    linf = control.linfnorm(control.ss(A, B, C, 0) - control.ss(reduced.A, reduced.B,
                                                                 reduced.C, 0))[0]  # fmt: skip
    discarded = 8 - order
    bound = 2 * (row["hsv_discarded_sum"] + discarded * hsv_roundoff(A, B, C)) * (1 + LINF_TOL)
    assert linf <= bound
    assert f"mode1: order 8 -> {order}" in (tmp_path / "rule.log").read_text()


def test_mach_sweep_script_tables_the_sweep_and_its_checks(tmp_path):
    """Pulse comparisons at M = 0.1, 0.2, 0.3 whose laws pass every check (piston lift as 1/M,
    the acoustic delay, C_W as Prandtl-Glauert; test_validation's fixture) and models of those
    C_W: the table has a row per (input, Mach) with the models' C_W and piston theory's peak
    -8 / (pi M) W_dot_max, and every check passes; the same with a lift as M^-1.5 fails the
    piston exponent."""
    spec = {"kind": "linear_ramp", "w_max": 0.0017453, "a": 100.0, "t1": 0.05, "t2": 0.06}
    for power, expect_pass in ((1.0, True), (1.5, False)):
        comps, _ = _mach_fixture(power)
        pulses, models = [], []
        for i, comp in enumerate(comps):
            M, label = float(comp.attrs["mach"]), str(comp["input"].values[0])
            pulses.append(str(tmp_path / f"p{i}.nc"))
            comp.to_netcdf(pulses[-1])
            models.append(str(tmp_path / f"m{i}.nc"))
            rom.save_model(fixture_model(label, C_W=2 / math.sqrt(1 - M * M), mach=M),
                           models[-1])  # fmt: skip
        out = Files(table=str(tmp_path / "sweep.csv"), checks=str(tmp_path / "checks.csv"))
        script("mach_sweep").main(mock(tmp_path, output=out, models=models, pulses=pulses,
                                       params={"pulse": spec, "fast_window": 0.5}))  # fmt: skip
        table, checks = pd.read_csv(out.table), pd.read_csv(out.checks)
        assert list(zip(table["input"], table["mach"], strict=True)) == [
            (k, M) for k in ("mode1", "mode2") for M in (0.1, 0.2, 0.3)
        ]
        mode1 = table[table["input"] == "mode1"]
        # piston theory at the run's sample of peak W_dot, to the round-off of the products
        w_dot = LinearRamp(0.0017453, 100.0, 0.05, 0.06)(comps[0]["time"].values)[1]
        expect = -8 / (math.pi * mode1["mach"].values) * np.abs(w_dot).max()
        assert mode1["piston_peak"].values == pytest.approx(expect, rel=4 * EPS)
        assert (table[table["input"] == "mode2"]["piston_peak"] == 0.0).all()
        cw = 2 / np.sqrt(1 - table["mach"] ** 2)  # the models' C_W, to the rounding of M^2
        assert table["C_W"].values == pytest.approx(cw, rel=4 * EPS)
        exponent = checks.set_index(["check", "input"]).loc[("piston_exponent", "mode1")]
        assert bool(exponent["pass"]) == expect_pass
        if expect_pass:
            assert checks["pass"].all(), checks
            assert exponent["value"] == pytest.approx(1.0, abs=1e-3)


def test_grid_convergence_script_finds_the_order_of_a_known_law(tmp_path):
    """Pulses on three grids whose lift is f(t) (1 + 30 h^2), h = dx_min = 0.04, 0.02, 0.01:
    the table gives order 2 and the h -> 0 values f's, exactly but for the round-off of the
    differences the order is read from (4 eps max|v| / min|step| over ln 2, for the order;
    eps max|v| times the same amplification for the extrapolation); the figure is written."""
    t = np.linspace(0.0, 10.0, 2001)
    f = -0.05 * np.exp(-(((t - 0.1) / 0.03) ** 2)) + 0.01 * (1 - np.exp(-t))
    names, hs, paths = ["coarse", "medium", "fine"], [0.04, 0.02, 0.01], []
    for name, h in zip(names, hs, strict=True):
        ds = xr.Dataset({"cl": ("time", f * (1 + 30 * h**2))}, coords={"time": t},
                        attrs={"grid_dx_min": h})  # fmt: skip
        paths.append(str(tmp_path / f"{name}.nc"))
        ds.to_netcdf(paths[-1])
    out = Files(table=str(tmp_path / "gc.csv"), png=str(tmp_path / "gc.png"),
                pdf=str(tmp_path / "gc.pdf"))  # fmt: skip
    params = {"grids": names, "fast_window": 0.5, "dpi": 50}
    script("grid_convergence").main(mock(tmp_path, output=out, pulses=paths, params=params))
    table = pd.read_csv(out.table).set_index("quantity")
    tail = t >= t[-1] - 0.05 * t[-1]
    exact = {"peak": f[np.argmax(np.abs(np.where(t <= 0.5, f, 0)))], "final": f[tail].mean()}
    for q, v0 in exact.items():
        v = np.array([table.loc[q, n] for n in names])
        # the final value is a mean over the tail's samples: their summation's round-off
        assert v == pytest.approx(v0 * (1 + 30 * np.array(hs) ** 2), rel=tail.sum() * EPS)
        amp = 4 * EPS * np.abs(v).max() / np.abs(np.diff(v)).min()
        assert table.loc[q, "order"] == pytest.approx(2.0, abs=amp / math.log(2))
        assert table.loc[q, "extrapolated"] == pytest.approx(v0, abs=amp * abs(v0))
        assert bool(table.loc[q, "monotone"])
        assert table.loc[q, "fine_dx_min"] == 0.01
    assert (tmp_path / "gc.png").stat().st_size > 0 and (tmp_path / "gc.pdf").stat().st_size > 0
