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


def data_lines(ax):
    """The axes' lines that carry data (not the zero line, corner marks or reference lines:
    those have two points)."""
    return [ln for ln in ax.get_lines() if np.size(ln.get_xdata()) > 2]


def assert_line(line, x, y):
    """A drawn line is exactly the given arrays (the plot draws the data, not a copy of it
    transformed or resampled)."""
    np.testing.assert_array_equal(np.asarray(line.get_xdata(), float), x)
    np.testing.assert_array_equal(np.asarray(line.get_ydata(), float), y)


def test_wing_shape_is_eq4():
    x = np.linspace(0, 1, 11)
    w = plots.wing_shape(x, {"mode1": 0.1, "mode2": -0.05, "plunge": 0.01})
    expected = 0.1 * np.sin(np.pi * x) - 0.05 * np.sin(2 * np.pi * x) + 0.01
    assert np.allclose(w, expected)


def test_fig1(tmp_path):
    from flexwing.maneuvers import around_corners

    t, W, Wd, Wdd = around_corners(RAMP)
    fig = plots.fig1_maneuver({"label": "mode1", **RAMP}, (t, W, Wd, Wdd))
    axes = fig.axes
    assert len(axes) == 3
    for ax, y in zip(axes, (W / RAMP["w_max"], Wd / np.abs(Wd).max(), Wdd / np.abs(Wdd).max()),
                     strict=True):  # fmt: skip
        (line,) = data_lines(ax)
        assert_line(line, t, y)
        marks = sorted(ln.get_xdata()[0] for ln in ax.get_lines() if ln not in data_lines(ax))
        assert marks == [RAMP[k] for k in ("t1", "t2", "t3", "t4")]  # the corners
    assert "tU/c" in axes[-1].get_xlabel() and "mathcal{W}" in axes[0].get_ylabel()
    check_written(plots.save_figure(fig, tmp_path / "fig1.png", dpi=60))


def test_fig2(tmp_path):
    comps = [pulse_comparison("mode1"), pulse_comparison("mode2", C_W=-0.3)]
    for comp in comps:  # a model that is not the "DNS", so that the two lines differ
        comp["cl_rom"] = 0.9 * comp["cl_rom"]
    fig = plots.fig2_pulse_response(comps, fast_window=0.5)
    assert len(fig.axes) == 4  # an input a row, fast and slow scale
    for row, comp in enumerate(comps):
        t, fast = comp["time"].values, comp["time"].values <= 0.5
        left, right = fig.axes[2 * row], fig.axes[2 * row + 1]
        for ax, sel in ((left, fast), (right, np.ones_like(fast))):
            dns, model = data_lines(ax)
            assert_line(dns, t[sel], comp["cl_dns"].values[sel])
            assert_line(model, t[sel], comp["cl_rom"].values[sel])
        assert left.get_xlim() == (0.0, 0.5) and right.get_xlim() == (0.0, t[-1])
        assert f"mode {row + 1}" in left.get_ylabel()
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
    ax_m, ax_p = fig.axes
    assert (ax_m.get_xscale(), ax_m.get_yscale(), ax_p.get_xscale()) == ("log", "log", "log")
    assert ax_p.get_yscale() == "linear" and "deg" in ax_p.get_ylabel()
    assert "omega" in ax_p.get_xlabel() and "C_L" in ax_m.get_ylabel()
    mag_lines = ax_m.get_lines()
    assert len(mag_lines) == 2 * len(bodes)  # a model curve and the DNS points per input
    for i, b in enumerate(bodes):
        assert_line(mag_lines[2 * i], b["omega_model"].values, b["rom_magnitude_curve"].values)
        assert_line(mag_lines[2 * i + 1], b["omega"].values, b["dns_magnitude"].values)
        assert mag_lines[2 * i + 1].get_linestyle() == "None"  # markers only
        # the DNS phases, on the branch of the model curve: within 360 deg of their values
        dns_phase = np.asarray(ax_p.get_lines()[2 * i + 1].get_ydata(), float)
        shift = (dns_phase - b["dns_phase"].values) / 360.0
        np.testing.assert_allclose(shift, np.round(shift), atol=1e-12)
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
    comp["cl_rom"] = 0.9 * comp["cl_rom"]  # a model that is not the "DNS": the lines differ
    fig = plots.fig4_combined_maneuver(comp)
    *shapes, ax_w, ax_c = fig.axes
    assert len(shapes) == 6  # the default: six shapes over the active part
    t = comp["time"].values
    for line, lab in zip(data_lines(ax_w), specs, strict=True):
        assert_line(line, t, comp["W"].sel(input=lab).values)
    dns, model = data_lines(ax_c)
    assert_line(dns, t, comp["cl_dns"].values)
    assert_line(model, t, comp["cl_rom"].values)
    assert ax_c.get_ylabel() == "$C_L$" and "tU/c" in ax_c.get_xlabel()
    check_written(plots.save_figure(fig, tmp_path / "fig4.png", dpi=60))
    fig = plots.fig4_combined_maneuver(comp, shape_times=[1.0, 3.5, 5.0])
    assert [ax.get_title() for ax in fig.axes[:3]] == [rf"$\tau$ = {v:.2f}" for v in (1, 3.5, 5)]
    check_written(plots.save_figure(fig, tmp_path / "fig4b.png", dpi=60))


def test_sweeps(tmp_path):
    comps = [pulse_comparison(f"mode{k}", C_W=(-1) ** (k + 1) * 2.0 / k) for k in (1, 2, 3, 4)]
    table = validation.mode_sweep_table(comps, fast_window=0.5)
    assert list(table["k"]) == [1, 2, 3, 4]
    fig = plots.pulse_vs_mode(table)
    (ax,) = fig.axes
    assert ax.get_yscale() == "log"
    lines = ax.get_lines()
    assert_line(lines[0], table["k"].values, table["peak"].values)
    assert_line(lines[2], table["k"].values, table["final"].values)
    check_written(plots.save_figure(fig, tmp_path / "mode.png", dpi=60))
    comps = [pulse_comparison("mode1", mach=m) for m in (0.3, 0.1, 0.2)]
    fig = plots.pulse_vs_mach(comps, fast_window=0.5)
    ax_f, ax_s = fig.axes
    by_mach = sorted(comps, key=lambda c: c.attrs["mach"])
    assert [ln.get_label() for ln in data_lines(ax_s)] == ["M = 0.1", "M = 0.2", "M = 0.3"]
    for line, comp in zip(data_lines(ax_s), by_mach, strict=True):
        assert_line(line, comp["time"].values, comp["cl_dns"].values)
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
    ax_t, ax_h = fig.axes
    for line, ds in zip(data_lines(ax_t), runs.values(), strict=True):
        assert_line(line, ds["time"].values, ds["cl"].values)
    assert ax_h.get_xscale() == "log"
    h = [0.04, 0.02, 0.01]
    lines = [ln for ln in ax_h.get_lines() if ln.get_label() in ("peak", "final")]
    for line, (_, row) in zip(lines, table.iterrows(), strict=True):
        v = np.array([row[n] for n in runs])
        np.testing.assert_array_equal(line.get_xdata(), h)
        np.testing.assert_array_equal(line.get_ydata(), v / abs(row["extrapolated"]))
    check_written(plots.save_figure(fig, tmp_path / "grid.png", dpi=60))
