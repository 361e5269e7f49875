"""Sub-cell consistency of the moving plate (docs/dns.md, "Sub-cell consistency").

Physics fixes two answers exactly: a held rigid translation of the plate carries no lift, and a
held shape's lift does not change when the whole shape is translated. With the geometry moved
across the grid (body frame `lab`), a translation of a fraction of a cell changes how the
kernel samples the surfaces and carries lift (0.2-0.3 per unit displacement on the default
grid); the translating frame (`translating`) places the plate less its chord-mean displacement
on the grid and carries that displacement in the far field and the inertial force; the mapped
frame (`mapped`, the campaign's) also maps the grid's columns with the rest of the mean line,
so that the plate stays flat and still on the grid (`tests/test_mapping.py` checks its kernels).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from flexwing.dns.bdim import PlateBody
from flexwing.dns.run import run_steady
from flexwing.maneuvers import maneuver_from_dict

W = 0.0017453  # the identification pulse's amplitude (0.1 deg)


def _const(value):
    return maneuver_from_dict({"kind": "constant", "value": value})


def _ramp(w_max):
    return maneuver_from_dict(
        {"kind": "linear_ramp", "w_max": w_max, "a": 100.0, "t1": 0.05, "t2": 0.06}
    )


@pytest.mark.parametrize("k", [1, 2, 3])
def test_translating_frame_places_the_same_geometry_for_a_translated_shape(k):
    """Mode k held at W, and the same shape translated by its chord-mean displacement (plus an
    arbitrary plunge): the geometry on the grid, its rates and the box are the same to
    round-off (the plunge entry: |h - H| of order eps |H|); the frame's motion takes the rest."""
    mk = (1.0 - math.cos(k * math.pi)) / (k * math.pi)
    shifted = {f"mode{k}": _const(W), "plunge": _const(-mk * W + 0.37 * 0.004)}
    bodies = [
        PlateBody(thickness=0.009, eps=0.008, inputs={f"mode{k}": _const(W)}, frame="translating"),
        PlateBody(thickness=0.009, eps=0.008, inputs=shifted, frame="translating"),
    ]
    geos = [b.params(b.kinematics(1.0)) for b in bodies]
    assert np.allclose(geos[0], geos[1], rtol=0.0, atol=4 * np.finfo(float).eps * W)
    H = [b.frame_motion(b.kinematics(1.0))[0] for b in bodies]
    assert H[1] - H[0] == pytest.approx(-mk * W + 0.37 * 0.004, abs=4 * np.finfo(float).eps * W)
    # the lab frame moves the geometry by the translation (the check above is not trivial)
    lab = PlateBody(thickness=0.009, eps=0.008, inputs=shifted)
    assert lab.params(lab.kinematics(1.0))[6] == -mk * W + 0.37 * 0.004  # the input itself


def test_frame_motion_is_the_chord_mean_displacement_and_its_derivatives():
    """H(t) against the chord-mean of the mean line's vertical position by quadrature, and H',
    H'' against fourth-order differences of H and H' (on the ramps' 1/a = 0.01 time scale),
    for pitch, plunge and modes 1-3 at once."""
    inputs = {
        "mode1": _ramp(0.01),
        "mode2": _ramp(-0.004),
        "mode3": _ramp(0.003),
        "pitch": _ramp(0.05),
        "plunge": _ramp(0.02),
    }
    body = PlateBody(thickness=0.009, eps=0.008, inputs=inputs, frame="translating")
    s = np.linspace(0.0, 1.0, 20001)

    def mean_y(t):
        kin = body.kinematics(t)
        a = kin.get("pitch")[0]
        h = kin.get("plunge")[0]
        n = sum(kin.get(f"mode{k}")[0] * np.sin(k * np.pi * s) for k in (1, 2, 3))
        y = h - (s - body.pitch_axis) * np.sin(a) + n * np.cos(a)
        return np.trapezoid(y, s)

    def motion(t, n):
        return body.frame_motion(body.kinematics(t))[n]

    def d4(n, t, dt):  # fourth-order central difference of H (n = 0) or H' (n = 1)
        f = [motion(t + m * dt, n) for m in (-2, -1, 1, 2)]
        return (f[0] - 8 * f[1] + 8 * f[2] - f[3]) / (12 * dt)

    # the round-off scale of H and H': their largest values (the ramps' tanh differences lose
    # digits relative to those, not to the small tails)
    peak = [max(abs(motion(t, n)) for t in np.linspace(0.0, 0.2, 401)) for n in (0, 1)]
    for t in (0.052, 0.055, 0.058, 0.2):
        H, Hd, Hdd = body.frame_motion(body.kinematics(t))
        # the trapezoid's error on the mean: ds^2 / 12 max|y''| (the pitch's line is exact,
        # the modes' |y''| <= sum |W_k| (k pi)^2), plus the sum's round-off
        curv = sum(abs(body.kinematics(t).get(f"mode{k}")[0]) * (k * np.pi) ** 2 for k in (1, 2, 3))
        tol = (s[1] - s[0]) ** 2 / 12 * curv + s.size * np.finfo(float).eps * peak[0]
        assert H == pytest.approx(mean_y(t), abs=tol)
        for n, exact in ((0, Hd), (1, Hdd)):
            # bound: the difference between steps dt and 2 dt (16x the O(dt^4) error at dt)
            # plus the round-off of the difference quotient, 30 eps max|H| / dt over the run
            dt = 2e-4
            fine, coarse = d4(n, t, dt), d4(n, t, 2 * dt)
            tol = abs(fine - coarse) + 30 * np.finfo(float).eps * peak[n] / dt
            assert exact == pytest.approx(fine, abs=tol), (t, n)
    lab = PlateBody(thickness=0.009, eps=0.008, inputs=inputs)
    assert lab.frame_motion(lab.kinematics(0.055)) == (0.0, 0.0, 0.0)


TRANSLATION_STEADY = {
    "grid": {"extent": 16.0, "nx": 96, "ny": 80, "dx_min": 0.02, "align_edges": True},
    "numerics": {"sponge_width": 4.0},
    "baseflow": {
        "residual_tol": 1e-5,
        "t_max": 80.0,
        "check_every": 1.0,
        "local_time_step": True,
    },  # fmt: skip
    "time": {"viscous": "rkl2"},
    "run": {"progress_seconds": 30.0},
}


def _round_off_lift(ds) -> float:
    """The symmetric base flow's lift is zero up to the round-off of the momentum balance's face
    sums: at most (2 (nx + ny) face nodes) x eps x C_D (the largest integrand's scale)."""
    return 2 * (ds.attrs["grid_nx"] + ds.attrs["grid_ny"]) * np.finfo(float).eps * ds.attrs["cd_cv"]


def _held(tmp_path, frame, inputs, name, initial=None):
    case = {
        **TRANSLATION_STEADY,
        "body": {"frame": frame},
        "inputs": {k: {"kind": "constant", "value": v} for k, v in inputs.items()},
    }
    return run_steady(case, tmp_path / f"{name}.nc", initial=initial)


def test_held_translation_carries_no_lift_in_the_translating_frame(tmp_path):
    """A held plunge of 0.375 of the smallest cell (where the lab frame's artefact is largest
    on the default grid), and mode 1 against the same shape translated by its mean: in the
    translating frame the plunge's lift is that of the plate at rest (round-off: the base flow's
    symmetric lift, `_round_off_lift`; the target is 0.01 per unit displacement) and the
    two shapes' lifts agree to the geometry's round-off (their plunge entries differ by
    ~eps W, the lift by that times an O(1) sensitivity: 1e-9 relative is a wide bound)."""
    h = 0.375 * TRANSLATION_STEADY["grid"]["dx_min"]
    plunge = _held(tmp_path, "translating", {"plunge": h}, "plunge")
    assert abs(plunge.attrs["cl_cv"]) <= 0.01 * h
    assert abs(plunge.attrs["cl_cv"]) <= _round_off_lift(plunge)
    start = tmp_path / "plunge.nc"
    mode = _held(tmp_path, "translating", {"mode1": W}, "mode1", start)
    moved = _held(tmp_path, "translating", {"mode1": W, "plunge": -2 * W / math.pi}, "moved", start)
    assert moved.attrs["cl_cv"] == pytest.approx(mode.attrs["cl_cv"], rel=1e-9)
    assert mode.attrs["cl_cv"] > 0.5 * W  # the camber lift itself (C_W ~ 1-2 on this grid)


def _odd_fit_residual(tmp_path, frame, name):
    """The held mode 1's C_W at W, 4 W and 8 W (0.085-0.68 of the test grid's smallest cell)
    and the relative residual at 4 W of the law a + b W^2 through the other two."""
    case = {**TRANSLATION_STEADY, "baseflow": {**TRANSLATION_STEADY["baseflow"],
                                               "residual_tol": 1e-8, "t_max": 200.0}}  # fmt: skip
    base = tmp_path / "base.nc"
    if not base.exists():
        from flexwing.dns.run import run_baseflow

        run_baseflow({**case, "body": {"frame": frame}}, base)
    c = []
    for f in (1, 4, 8):
        held = {**case, "body": {"frame": frame},
                "inputs": {"mode1": {"kind": "constant", "value": f * W}}}  # fmt: skip
        ds = run_steady(held, tmp_path / f"{name}_{f}.nc", initial=base)
        c.append(ds.attrs["cl_cv"] / (f * W))
    b = (c[2] - c[0]) / 63.0  # per (W)^2, from W and 8 W
    return c, (c[1] - (c[0] + 15.0 * b)) / c[1]


# the odd law's residual at 4 W: the quartic term the two-point law leaves, 720 c W^4 with
# c W^4 ~ (b W^2)^2 / a ~ 3e-8 (b W^2 ~ -1.8e-4 of a, measured), is 2.3e-5: 1e-4 bounds it
ODD_FIT_BOUND = 1e-4


def test_mapped_frame_lift_is_smooth_in_the_amplitude(tmp_path):
    """The lift is odd in W (the y -> -y mirror), so C_L / W = a + b W^2 + ...: a body whose
    surfaces never move across the grid follows that law as the amplitude grows through a cell;
    one that moves on the grid adds the sub-cell error's jumps. Mode 1 held at W, 4 W and 8 W
    in the mapped frame: the law through W and 8 W predicts 4 W to ODD_FIT_BOUND (measured
    1.9e-5). The lab and translating frames miss it (3.7e-4 and 5.3e-2, measured;
    `test_moving_geometry_breaks_the_odd_amplitude_law`)."""
    c, residual = _odd_fit_residual(tmp_path, "mapped", "mapped")
    assert abs(residual) <= ODD_FIT_BOUND, (c, residual)
    assert c[2] < c[0]  # the cubic term lowers C_W (measured: -0.7 % at 8 W)


@pytest.mark.physics
@pytest.mark.parametrize("frame", ["lab", "translating"])
def test_moving_geometry_breaks_the_odd_amplitude_law(tmp_path, frame):
    """The check above fails where the deformation moves the surfaces on the grid: the lab and
    translating frames' residuals exceed ODD_FIT_BOUND (measured 3.7e-4 and 5.3e-2; the
    translating frame's 8 W, 0.68 of a cell, jumps by 15 %)."""
    c, residual = _odd_fit_residual(tmp_path, frame, frame)
    assert abs(residual) > ODD_FIT_BOUND, (c, residual)


def _solid_area(n, offset, grid):
    """The plate's solid area sum (1 - mu0) dA over the dual cells of the mid-chord column,
    per unit length, with the n-point cell rule, the plate plunged by `offset` (lab frame)."""
    from flexwing.dns.bdim import W_FLUID, W_MU0, Kinematics, blend_weights, cell_quadrature

    x, y = grid.x, grid.y
    i = int(np.argmin(abs(x - 0.5)))
    body = PlateBody(thickness=0.009, eps=2 * grid.dx_min, quadrature=n)
    geo = body.params(Kinematics({"plunge": (offset, 0.0, 0.0)}))
    j0, j1 = 3, y.size - 3
    w = blend_weights(x, y, i, i + 1, j0, j1, geo, body.eps, 1, *cell_quadrature(n))
    mu0 = np.where(w[W_FLUID, 0] == 1.0, 1.0, w[W_MU0, 0])
    dual = 0.5 * (y[j0 + 1 : j1 + 1] - y[j0 - 1 : j1 - 1])
    return float(np.sum((1.0 - mu0) * dual)), 2.0 * body.h_eff


@pytest.mark.parametrize("fraction", [0.0, 0.125, 0.25, 0.375, 0.5])
def test_cell_averaged_kernel_holds_the_plate_area_at_any_sub_cell_offset(fraction):
    """The solid area across the plate is 2 h_eff exactly (the kernel's integral); the dual
    cells tile the column, so the cell-averaged weights sum to it whatever the offset, to the
    cell rule's error (bound: the 8- and 16-point rules' difference, twice); the node-sampled
    kernel misses it on the stretched grid by ~1 %, by an amount that changes with the offset."""
    from flexwing.dns.grid import plate_grid

    grid = plate_grid(extent=16.0, nx=96, ny=80, dx_min=0.02, align_edges=True)
    h = fraction * grid.dx_min
    area8, exact = _solid_area(8, h, grid)  # (measured: within 1.2e-6 of it)
    area16, _ = _solid_area(16, h, grid)
    assert area8 == pytest.approx(exact, abs=2 * abs(area8 - area16) + 100 * np.finfo(float).eps)
    sampled, _ = _solid_area(1, h, grid)
    assert abs(sampled / exact - 1.0) > 5e-3


@pytest.mark.physics
@pytest.mark.parametrize("overlay", [None, "config/converged.yaml"], ids=["default", "converged"])
def test_campaign_grids_hold_translation_without_lift(tmp_path, overlay):
    """The campaign's grid and body in the mapped frame (the default and the converged profile's
    grid): a held plunge of
    the pulse's amplitude (0.43 and 0.84 of the smallest cell) carries the base flow's lift
    (round-off; target 0.01 per unit h, the lab frame gives 0.34 and 0.056), and modes 1 and 3
    held at W keep their lift to 1e-9 when translated by their mean (target 0.5 % and 0.3 %;
    the lab frame: -8.3 / -14 % and -1.6 %)."""
    from conftest import ROOT, load_campaign

    from flexwing.cases import baseflow_case
    from flexwing.dns.run import run_baseflow

    config = load_campaign(*([ROOT / overlay] if overlay else []))
    case = baseflow_case(config, config["mach"][0])
    case["body"]["frame"] = "mapped"  # the converged profile keeps the lab frame for now
    base = tmp_path / "base.nc"
    run_baseflow(dict(case), base)

    def held(inputs, name):
        c = {**case, "inputs": {k: {"kind": "constant", "value": v} for k, v in inputs.items()}}
        return run_steady(c, tmp_path / f"{name}.nc", initial=str(base))

    plunge = held({"plunge": W}, "plunge")
    assert abs(plunge.attrs["cl_cv"]) <= _round_off_lift(plunge)
    for k in (1, 3):
        lift = held({f"mode{k}": W}, f"mode{k}").attrs["cl_cv"]
        moved = held({f"mode{k}": W, "plunge": -2 * W / (k * math.pi)}, f"moved{k}")
        moved = moved.attrs["cl_cv"]
        assert moved == pytest.approx(lift, rel=1e-9), k


def test_subcell_scan_script_writes_its_rows_and_figure(tmp_path):
    """benchmarks/subcell_scan.py on the tiny campaign's grid: one row per offset with the
    held plunge and its lift, appended to the table; the lab frame's lift of a 3/8-cell plunge
    is nonzero and the translating frame's is the base flow's (round-off); the figure is drawn
    from the table."""
    import importlib.util

    import pandas as pd
    from conftest import ROOT

    spec = importlib.util.spec_from_file_location("scan", ROOT / "benchmarks/subcell_scan.py")
    scan = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(scan)
    table = tmp_path / "scan.csv"
    common = ["--configfile", str(ROOT / "config/config.yaml"), "--configfile",
              str(ROOT / "tests/configs/tiny.yaml"), "--offsets", "0.375", "--out", str(table),
              "--workdir", str(tmp_path)]  # fmt: skip
    assert scan.main([*common, "--tag", "base", "--body", '{"frame": "lab"}']) == 0
    assert scan.main([*common, "--tag", "frame"]) == 0
    rows = pd.read_csv(table)
    assert list(rows["tag"]) == ["base", "frame"]
    assert rows["plunge"].iloc[0] == 0.375 * rows["dx_min"].iloc[0]  # as computed, no mean
    assert abs(rows["cl_cv"].iloc[0]) > 1e-3 * rows["plunge"].iloc[0]
    # the translating frame's row: the base flow's lift, to the balance's round-off on this grid
    import yaml

    g = yaml.safe_load((ROOT / "tests/configs/tiny.yaml").read_text())["grid"]
    bound = 2 * (g["nx"] + g["ny"]) * np.finfo(float).eps * rows["cd_cv"].iloc[1]
    assert abs(rows["cl_cv"].iloc[1]) <= bound
    assert scan.main(["--out", str(table), "--plot", str(tmp_path / "scan.png")]) == 0
    assert (tmp_path / "scan.png").stat().st_size > 10_000
