"""flexwing.plots: every figure renders to PNG and PDF from workflow-shaped datasets.

FIXTURES: the datasets are synthetic (a hand-made model's exact response, see
test_validation.py), not DNS output.
"""

from __future__ import annotations

import math

import matplotlib.image as mpimg
import numpy as np
import pandas as pd
import pytest
from conftest import RAMP
from test_validation import fixture_model, fixture_run, sine_spec

from flexwing import plots, rom, validation

PULSE = {"kind": "linear_ramp", "w_max": 0.0017453, "a": 100.0, "t1": 0.01, "t2": 0.02}


def pulse_comparison(label, mach=0.2, **kw):
    model = fixture_model(label, mach=mach, **kw)
    t = np.concatenate([np.arange(0, 0.5, 0.001), np.arange(0.5, 10.0 + 1e-9, 0.01)])
    ds = fixture_run(model, {label: PULSE}, t, mach=mach)
    return validation.lift_comparison(ds, model, {label: PULSE})


def check_written(paths):
    png, pdf = paths
    assert png.suffix == ".png" and pdf.suffix == ".pdf"
    assert pdf.read_bytes()[:5] == b"%PDF-"
    img = mpimg.imread(png)
    assert img.shape[0] > 100 and img.shape[1] > 100
    assert np.std(img[..., :3]) > 0.01  # not blank


def test_wing_shape_is_eq4():
    x = np.linspace(0, 1, 11)
    w = plots.wing_shape(x, {"mode1": 0.1, "mode2": -0.05, "plunge": 0.01})
    expected = 0.1 * np.sin(np.pi * x) - 0.05 * np.sin(2 * np.pi * x) + 0.01
    assert np.allclose(w, expected)


def test_fig1(tmp_path):
    from flexwing.maneuvers import around_corners

    fig = plots.fig1_maneuver({"label": "mode1", **RAMP}, around_corners(RAMP))
    check_written(plots.save_figure(fig, tmp_path / "fig1.png", dpi=60))


def test_fig2(tmp_path):
    comps = [pulse_comparison("mode1"), pulse_comparison("mode2", C_W=-0.3)]
    fig = plots.fig2_pulse_response(comps, fast_window=0.5)
    check_written(plots.save_figure(fig, tmp_path / "fig2.png", dpi=60))


def test_fig3(tmp_path):
    bodes = []
    for label, cw in (("mode1", 2.0), ("mode2", -0.3)):
        model = fixture_model(label, C_W=cw)
        omegas = [0.5, 2.0]
        runs = [
            fixture_run(
                model,
                {label: sine_spec(w)},
                np.arange(0, 20 + 4 * math.pi / w + 1e-9, 2 * math.pi / w / 60),
            )
            for w in omegas
        ]
        bodes.append(validation.bode_dataset(runs, omegas, 2, model))
    fig = plots.fig3_bode(bodes)
    check_written(plots.save_figure(fig, tmp_path / "fig3.png", dpi=60))


def test_fig4(tmp_path):
    models = [fixture_model("mode1"), fixture_model("mode2", C_W=-0.3), fixture_model("mode3")]
    combined = rom.combine(models)
    specs = {
        "mode1": RAMP,
        "mode2": dict(RAMP, w_max=-0.005),
        "mode3": dict(RAMP, w_max=0.005),
    }
    ds = fixture_run(combined, specs, np.linspace(0, 10, 501))
    comp = validation.lift_comparison(ds, combined, specs)
    fig = plots.fig4_combined_maneuver(comp)
    check_written(plots.save_figure(fig, tmp_path / "fig4.png", dpi=60))
    fig = plots.fig4_combined_maneuver(comp, shape_times=[1.0, 3.5, 5.0])
    check_written(plots.save_figure(fig, tmp_path / "fig4b.png", dpi=60))


def test_sweeps(tmp_path):
    comps = [pulse_comparison(f"mode{k}", C_W=(-1) ** (k + 1) * 2.0 / k) for k in (1, 2, 3, 4)]
    table = validation.mode_sweep_table(comps, fast_window=0.5)
    assert list(table["k"]) == [1, 2, 3, 4]
    fig = plots.pulse_vs_mode(table)
    check_written(plots.save_figure(fig, tmp_path / "mode.png", dpi=60))
    comps = [pulse_comparison("mode1", mach=m) for m in (0.1, 0.2, 0.3)]
    fig = plots.pulse_vs_mach(comps, fast_window=0.5)
    check_written(plots.save_figure(fig, tmp_path / "mach.png", dpi=60))


def test_grid_convergence_figure(tmp_path):
    runs = {}
    for name, h, scale in (("coarse", 0.04, 0.9), ("medium", 0.02, 0.97), ("fine", 0.01, 0.99)):
        comp = pulse_comparison("mode1")
        ds = comp.rename({"cl_dns": "cl"})
        ds["cl"] = ds["cl"] * scale
        ds.attrs["grid_dx_min"] = h
        runs[name] = ds
    table = validation.grid_convergence_table(runs, fast_window=0.5)
    assert isinstance(table, pd.DataFrame) and list(table["quantity"]) == ["peak", "final"]
    assert table["order"].iloc[0] == pytest.approx(math.log(7 / 2) / math.log(2), rel=1e-6)
    fig = plots.grid_convergence_figure(runs, table)
    check_written(plots.save_figure(fig, tmp_path / "grid.png", dpi=60))
