"""Validation of the reduced-order models against DNS they were not fitted to.

- :func:`harmonic_fit` / :func:`sine_response`: magnitude and phase of the lift against the
  prescribed acceleration from a sine DNS, by a least-squares fit of a sinusoid (plus offset and
  slow drift) over the last whole periods of the run (paper fig. 3).
- :func:`bode_dataset`: those DNS points for every frequency next to the model's frequency
  response, with the errors (magnitude ratio - 1, phase difference wrapped to +-180 deg).
- :func:`lift_comparison`: the model driven by the inputs of a DNS run (pulse or combined
  maneuver, paper fig. 4) against the DNS lift, with Brunton's error
  e = ||C_L,DNS - C_L,ROM||_2 / ||C_L,DNS||_2.
- :func:`summary_table`: one row per (Mach, input) with the model's coefficients, order, Hankel
  singular values kept, right-half-plane zeros and every validation error (rom_summary.csv).
- :func:`grid_convergence`: observed order, Richardson extrapolation and grid convergence index
  of a quantity on three or more grids.

Every function takes and returns plain numpy arrays or xarray datasets in the DNS output
contract (dims ``time``, ``input``; ``cl``, ``W``, ``W_dot``, ``W_ddot``).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping, Sequence

import numpy as np
import xarray as xr
from scipy.integrate import cumulative_trapezoid
from scipy.optimize import brentq

from . import rom
from .labels import mode_number
from .lti import rhp_zeros, wrap_degrees
from .maneuvers import base_frequency, maneuver_from_dict
from .provenance import provenance_attrs
from .theory import gust_over_plunge, piston_theory_D_wdot, sears, theodorsen_lift

__all__ = [
    "fit_window",
    "harmonic_fit",
    "sine_response",
    "bode_dataset",
    "check_inputs",
    "lift_comparison",
    "pulse_features",
    "mode_sweep_table",
    "summary_table",
    "grid_convergence",
    "grid_convergence_table",
    "least_squares_law",
    "mixed_order_extrapolation",
    "mach_sweep_table",
    "mach_checks",
    "GUST_PLUNGE_NRMSE",
    "gust_plunge_equivalence",
    "sears_equivalent_rate",
    "rigid_checks",
    "MACH_TOLERANCES",
    "RIGID_TOLERANCES",
]


def fit_window(t_end: float, omega: float, n_periods: int) -> tuple[float, float]:
    """The last ``n_periods`` whole periods ending at ``t_end``."""
    period = 2.0 * math.pi / omega
    return t_end - n_periods * period, t_end


def harmonic_fit(t, y, omega: float, window: tuple[float, float] | None = None, drift=True):
    """Least-squares fit y ~ c0 [+ c1 (t - t_mid)] + Re(Y exp(i omega t)) over ``window``.

    Returns (Y, info): the complex amplitude Y (magnitude = amplitude, angle = phase of the
    cosine at t = 0) and a dict with the offset (at the window's centre t_mid), the drift, the
    relative rms residual and the number of samples used. The drift term absorbs a slowly
    decaying transient over the window.
    """
    Y, info = multi_harmonic_fit(t, y, [omega], window, drift)
    return complex(Y[0]), info


def multi_harmonic_fit(
    t, y, omegas, window: tuple[float, float] | None = None, drift=True
) -> tuple[np.ndarray, dict]:
    """:func:`harmonic_fit` with several frequencies at once: y ~ c0 [+ c1 (t - t_mid)]
    + sum_j Re(Y_j exp(i omega_j t)). Over whole periods of a common base frequency the
    components are orthogonal, so each Y_j is the single-frequency fit's. The window must span
    at least one period of the lowest frequency; the residual is relative to the largest |Y_j|.
    """
    t = np.asarray(t, dtype=float)
    y = np.asarray(y, dtype=float)
    omegas = [float(w) for w in omegas]
    lo, hi = (t[0], t[-1]) if window is None else window
    sel = (t >= lo - 1e-9) & (t <= hi + 1e-9)
    ts, ys = t[sel], y[sel]
    label = ", ".join(f"{w:g}" for w in omegas)
    if ts.size < 8 * len(omegas):
        raise ValueError(
            f"harmonic fit at omega = {label} needs at least {8 * len(omegas)} samples in "
            f"[{lo:g}, {hi:g}], got {ts.size}"
        )
    period = 2 * math.pi / min(omegas)
    if ts[-1] - ts[0] < 0.99 * period:
        raise ValueError(
            f"harmonic fit at omega = {label}: window [{ts[0]:g}, {ts[-1]:g}] is shorter "
            f"than one period ({period:g})"
        )
    tm = 0.5 * (ts[0] + ts[-1])
    cols = [np.ones_like(ts)]
    for w in omegas:
        cols += [np.cos(w * ts), np.sin(w * ts)]
    if drift:
        cols.append(ts - tm)
    A = np.stack(cols, axis=1)
    coef, *_ = np.linalg.lstsq(A, ys, rcond=None)
    resid = ys - A @ coef
    n = len(omegas)
    Y = coef[1 : 1 + 2 * n : 2] - 1j * coef[2 : 2 + 2 * n : 2]
    amp = float(np.max(np.abs(Y)))
    info = {
        "offset": float(coef[0]),
        "drift": float(coef[-1]) if drift else 0.0,
        "residual": float(np.sqrt(np.mean(resid**2)) / amp) if amp > 0 else math.inf,
        "samples": int(ts.size),
        "t_start": float(ts[0]),
        "t_stop": float(ts[-1]),
    }
    return Y, info


def _single_input(ds: xr.Dataset) -> str:
    labels = [str(v) for v in np.atleast_1d(ds["input"].values)]
    if len(labels) != 1:
        raise ValueError(f"expected a single-input run, got inputs {labels}")
    return labels[0]


def _response_point(label, omega, cl_hat, acc_hat, w_hat, info) -> dict:
    h = cl_hat / acc_hat
    return {
        "input": label,
        "omega": float(omega),
        "H_Wddot": h,
        "H_W": cl_hat / w_hat,
        "magnitude": abs(h),
        "phase_deg": float(np.degrees(np.angle(h))),
        "fit_residual": info["residual"],
        "t_start": info["t_start"],
        "t_stop": info["t_stop"],
    }


def sine_response(ds: xr.Dataset, omega: float, fit_periods: int) -> dict:
    """Lift against the prescribed acceleration of a sine DNS, fitted over the last periods.

    Returns a dict with the complex ratios ``H_Wddot`` = C_L / W_ddot and ``H_W`` = C_L / W,
    ``magnitude`` and ``phase_deg`` of ``H_Wddot`` (the paper's convention: phase of the lift
    relative to the acceleration), and the fit diagnostics.
    """
    label = _single_input(ds)
    t = ds["time"].values
    window = fit_window(float(t[-1]), omega, fit_periods)
    cl_hat, info = harmonic_fit(t, ds["cl"].values, omega, window)
    acc = ds["W_ddot"].sel(input=label).values
    acc_hat, _ = harmonic_fit(t, acc, omega, window, drift=False)
    w_hat, _ = harmonic_fit(t, ds["W"].sel(input=label).values, omega, window, drift=False)
    return _response_point(label, omega, cl_hat, acc_hat, w_hat, info)


def multisine_response(ds: xr.Dataset, omegas: Sequence[float], fit_periods: int) -> list[dict]:
    """:func:`sine_response` at every frequency of one multisine DNS (maneuver kind
    ``multisine``), fitted together over the last ``fit_periods`` base periods. The fit residual
    of every point is the joint fit's."""
    label = _single_input(ds)
    t = ds["time"].values
    omega0 = base_frequency(omegas)
    window = fit_window(float(t[-1]), omega0, fit_periods)
    cl_hat, info = multi_harmonic_fit(t, ds["cl"].values, omegas, window)
    acc = ds["W_ddot"].sel(input=label).values
    acc_hat, _ = multi_harmonic_fit(t, acc, omegas, window, drift=False)
    w_hat, w_info = multi_harmonic_fit(
        t, ds["W"].sel(input=label).values, omegas, window, drift=False
    )
    if not w_info["residual"] < 1e-6 or np.min(np.abs(w_hat)) < 1e-6 * np.max(np.abs(w_hat)):
        raise ValueError(
            f"input {label}: W(t) over the fit window is not a multisine of omega = "
            f"{list(omegas)} (fit residual {w_info['residual']:.1e}): the run was made with "
            f"other inputs"
        )
    return [
        _response_point(label, w, c, a, x, info)
        for w, c, a, x in zip(omegas, cl_hat, acc_hat, w_hat, strict=True)
    ]


def bode_dataset(
    runs: Sequence[xr.Dataset],
    omegas: Sequence[float],
    fit_periods: int,
    model=None,
    wrt: str = "W_ddot",
    n_dense: int = 200,
) -> xr.Dataset:
    """DNS magnitude and phase at each frequency against the model's frequency response.

    ``runs`` are single-input sine DNS datasets, ``omegas`` their frequencies; or one multisine
    DNS holding all ``omegas`` (``excitation`` attribute ``multisine``). With a model
    (anything :func:`flexwing.rom.frequency_response` accepts) the dataset also holds the model
    at the same frequencies, the errors, and a dense curve (dim ``omega_model``) for plots.
    Magnitudes are of C_L / W_ddot (``wrt="W_ddot"``, the paper's) or C_L / W.
    """
    if wrt not in ("W", "W_ddot"):
        raise ValueError(f"wrt must be 'W' or 'W_ddot', got {wrt!r}")
    if len(runs) == 1 and len(omegas) > 1:
        points = multisine_response(runs[0], omegas, fit_periods)
        excitation = "multisine"
    elif len(runs) != len(omegas):
        raise ValueError(f"{len(runs)} runs but {len(omegas)} frequencies")
    else:
        points = [sine_response(ds, w, fit_periods) for ds, w in zip(runs, omegas, strict=True)]
        excitation = "single"
    labels = {p["input"] for p in points}
    if len(labels) != 1:
        raise ValueError(f"runs of different inputs: {sorted(labels)}")
    label = labels.pop()
    order = np.argsort(omegas)
    points = [points[i] for i in order]
    om = np.array([p["omega"] for p in points])
    h = np.array([p["H_Wddot"] if wrt == "W_ddot" else p["H_W"] for p in points])
    mag_units = "1" if wrt == "W" else "(c/U)^2"
    out = xr.Dataset(
        {
            "dns_magnitude": ("omega", np.abs(h), {"long_name": f"|C_L / {wrt}| from sine DNS"}),
            "dns_phase": (
                "omega",
                np.degrees(np.angle(h)),
                {"long_name": f"phase of C_L relative to {wrt} from sine DNS", "units": "degree"},
            ),
            "fit_residual": (
                "omega",
                np.array([p["fit_residual"] for p in points]),
                {"long_name": "rms residual of the harmonic fit / lift amplitude", "units": "1"},
            ),
            "fit_start": (
                "omega",
                np.array([p["t_start"] for p in points]),
                {"long_name": "start of the fit window", "units": "c/U"},
            ),
        },
        coords={"omega": ("omega", om, {"long_name": "reduced frequency omega c/U", "units": "1"})},
        attrs={
            **provenance_attrs(),
            "input": label,
            "wrt": wrt,
            "fit_periods": int(fit_periods),
            "excitation": excitation,
        },
    )
    out["dns_magnitude"].attrs["units"] = mag_units
    if model is not None:
        mag, phase = rom.frequency_response(model, om, wrt=wrt)
        mag, phase = np.asarray(mag, float), np.asarray(phase, float)
        out["rom_magnitude"] = ("omega", mag, {"long_name": f"|C_L / {wrt}| of the model"})
        out["rom_magnitude"].attrs["units"] = mag_units
        out["rom_phase"] = ("omega", phase, {"long_name": "model phase", "units": "degree"})
        out["magnitude_rel_error"] = (
            "omega",
            out["dns_magnitude"].values / mag - 1.0,
            {"long_name": "DNS magnitude / model magnitude - 1", "units": "1"},
        )
        out["phase_error"] = (
            "omega",
            wrap_degrees(out["dns_phase"].values - phase),
            {"long_name": "DNS phase - model phase, wrapped", "units": "degree"},
        )
        lo, hi = np.log10(om.min()) - 0.5, np.log10(om.max()) + 0.5
        dense = np.logspace(lo, hi, n_dense)
        dmag, dphase = rom.frequency_response(model, dense, wrt=wrt, unwrap=True)
        out = out.assign_coords(
            omega_model=("omega_model", dense, {"long_name": "reduced frequency", "units": "1"})
        )
        out["rom_magnitude_curve"] = ("omega_model", np.asarray(dmag, float))
        out["rom_phase_curve"] = ("omega_model", np.asarray(dphase, float), {"units": "degree"})
    return out


def multisine_comparison(
    single: Sequence[xr.Dataset], multi: xr.Dataset, omegas: Sequence[float], fit_periods: int
):
    """One input's Bode points from single-sine runs (one per omega, in order) against those of
    one multisine run: a table with a row per frequency (magnitude of C_L / W_ddot, phase, their
    differences, both fits' residuals)."""
    import pandas as pd

    singles = [sine_response(ds, w, fit_periods) for ds, w in zip(single, omegas, strict=True)]
    multis = multisine_response(multi, omegas, fit_periods)
    rows = []
    for a, b in zip(singles, multis, strict=True):
        if a["input"] != b["input"]:
            raise ValueError(f"runs of different inputs: {a['input']} and {b['input']}")
        rows.append(
            {
                "input": a["input"],
                "omega": a["omega"],
                "magnitude_single": a["magnitude"],
                "magnitude_multisine": b["magnitude"],
                "magnitude_rel_diff": b["magnitude"] / a["magnitude"] - 1.0,
                "phase_single_deg": a["phase_deg"],
                "phase_multisine_deg": b["phase_deg"],
                "phase_diff_deg": float(wrap_degrees(b["phase_deg"] - a["phase_deg"])),
                "fit_residual_single": a["fit_residual"],
                "fit_residual_multisine": b["fit_residual"],
            }
        )
    return pd.DataFrame(rows)


def check_inputs(ds: xr.Dataset, inputs: Mapping[str, object], rtol: float = 1e-6) -> None:
    """Check that a DNS run's recorded W(t) is the maneuver the model is about to be given."""
    t = ds["time"].values
    have = {str(v) for v in np.atleast_1d(ds["input"].values)}
    if set(inputs) - have:
        raise ValueError(f"inputs {sorted(set(inputs) - have)} are not in the DNS run ({have})")
    for label, spec in inputs.items():
        m = maneuver_from_dict(dict(spec)) if isinstance(spec, Mapping) else spec
        w_model = np.asarray(m(t)[0], float)
        w_dns = ds["W"].sel(input=label).values
        scale = max(np.max(np.abs(w_model)), 1e-300)
        err = np.max(np.abs(w_dns - w_model)) / scale
        if err > rtol:
            raise ValueError(
                f"input {label}: the DNS run's W(t) differs from the maneuver by {err:.2e} "
                f"(relative): the run was made with other inputs"
            )


def lift_comparison(ds: xr.Dataset, model, inputs: Mapping[str, object]) -> xr.Dataset:
    """Drive ``model`` with ``inputs`` (label -> maneuver or maneuver dict) on the DNS times.

    Returns a dataset (dim ``time``) with ``cl_dns``, ``cl_rom`` and the inputs ``W`` (dim
    ``input``), and the attribute ``error`` = ||C_L,DNS - C_L,ROM||_2 / ||C_L,DNS||_2.
    """
    check_inputs(ds, inputs)
    maneuvers = {
        k: maneuver_from_dict(dict(v)) if isinstance(v, Mapping) else v for k, v in inputs.items()
    }
    t = ds["time"].values
    cl_rom = np.asarray(rom.simulate(model, t, maneuvers), float).reshape(-1)
    cl_dns = ds["cl"].values.astype(float)
    err = float(rom.relative_l2_error(cl_dns, cl_rom))
    out = xr.Dataset(
        {
            "cl_dns": ("time", cl_dns, {"long_name": "lift coefficient, DNS", "units": "1"}),
            "cl_rom": ("time", cl_rom, {"long_name": "lift coefficient, model", "units": "1"}),
            "W": ds["W"].sel(input=list(inputs)),
        },
        coords={"time": ds["time"]},
        attrs={
            **provenance_attrs(),
            "error": err,
            "error_definition": "||cl_dns - cl_rom||_2 / ||cl_dns||_2",
            "inputs": ",".join(inputs),
            "mach": float(ds.attrs.get("mach", np.nan)),
            "alpha0_deg": float(ds.attrs.get("alpha0_deg", 0.0)),
            "reynolds": float(ds.attrs.get("reynolds", np.nan)),
        },
    )
    return out


def pulse_features(ds: xr.Dataset, fast_window: float, var: str = "cl_dns") -> dict:
    """Peak of the fast (acoustic) lift response, its time, and the final (settled) lift."""
    t = ds["time"].values
    y = ds[var].values
    fast = t <= fast_window
    i = int(np.argmax(np.abs(np.where(fast, y, 0.0))))
    tail = t >= t[-1] - 0.05 * (t[-1] - t[0])
    return {"peak": float(y[i]), "t_peak": float(t[i]), "final": float(np.mean(y[tail]))}


def mode_sweep_table(comparisons: Sequence[xr.Dataset], fast_window: float):
    """|peak| of the fast lift and |final| lift per unit final W, DNS and model, per mode number
    (pulse comparisons of :func:`lift_comparison`; rigid inputs are left out), sorted by k."""
    import pandas as pd

    rows = []
    for comp in comparisons:
        label = str(comp["input"].values[0])
        k = mode_number(label)
        if k is None:
            continue
        f, fr = pulse_features(comp, fast_window), pulse_features(comp, fast_window, "cl_rom")
        w_final = float(comp["W"].sel(input=label).values[-1])
        rows.append(
            {
                "k": k,
                "peak": abs(f["peak"] / w_final),
                "final": abs(f["final"] / w_final),
                "peak_rom": abs(fr["peak"] / w_final),
                "final_rom": abs(fr["final"] / w_final),
            }
        )
    return pd.DataFrame.from_records(rows, columns=["k", "peak", "final", "peak_rom", "final_rom"])


def mach_sweep_table(
    comparisons: Sequence[xr.Dataset], models: Sequence, pulse: Mapping, fast_window: float
):
    """One row per (Mach number, input) of a pulse sweep: the signed extreme lift of the fast
    response (``peak_cl``), the DNS lift and piston theory's at the output sample of peak W_dot
    (``cl_at_peak_wdot``, ``piston_peak``, their ratio), and the model's quasi-steady ``C_W``
    and C_Wdot. ``comparisons`` are :func:`lift_comparison` datasets of the pulses, ``models``
    the matching models, ``pulse`` the pulse maneuver (dict). Sorted by input, then Mach."""
    import pandas as pd

    man = maneuver_from_dict(dict(pulse))
    rows = []
    for comp, model in zip(comparisons, models, strict=True):
        label = str(comp["input"].values[0])
        mach = float(comp.attrs["mach"])
        t = comp["time"].values
        wdot = man(t)[1]
        i = int(np.argmax(np.abs(wdot)))
        piston = piston_theory_D_wdot(label, mach) * float(wdot[i])
        cl = comp["cl_dns"].values
        rows.append(
            {
                "mach": mach,
                "input": label,
                "peak_cl": pulse_features(comp, fast_window)["peak"],
                "cl_at_peak_wdot": float(cl[i]),
                "piston_peak": piston,
                "peak_over_piston": float(cl[i] / piston) if piston else math.nan,
                "t_peak_wdot": float(t[i]),
                "C_W": float(model.C_W),
                "C_Wdot": float(model.C_Wdot),
            }
        )
    table = pd.DataFrame.from_records(rows)
    return table.sort_values(["input", "mach"]).reset_index(drop=True)


MACH_TOLERANCES = {
    # |p - 1| of |C_L at peak W_dot| ~ M^-p: the wave the ramp sends is c dt_ramp long, fewer
    # cells at higher M on a fixed grid (2.2-6.7 of dx_min over M = 0.3-0.1 on the default grid)
    "piston_exponent": 0.25,
    # spread of (t_peak - t_peak_wdot) / M: an acoustic crossing time at the sound speed 1/M
    "acoustic_delay_spread": 0.05,
    # slow transient (t >= 1): difference of successive Mach numbers, lower pair / upper pair
    "slow_transient_ratio": 1.0,
    # C_W(M): successive differences, lower pair / upper pair; an M^2 law gives 0.6, a linear
    # trend 1.0 (Prandtl-Glauert-like: <= 0.8)
    "quasi_steady_ratio": 0.8,
}


def mach_checks(comparisons: Sequence[xr.Dataset], table, t_slow: float = 1.0):
    """The Mach sweep's checks (issue 22), one row each: ``check``, ``input``, ``value``,
    ``reference``, ``tolerance``, ``pass``. ``comparisons`` are the sweep's pulse
    :func:`lift_comparison` datasets, ``table`` its :func:`mach_sweep_table`.

    - piston_exponent (inputs with a piston lift): p of |C_L at peak W_dot| ~ M^-p, against 1;
    - acoustic_delay (inputs without one): the spread of (t_peak - t_peak_wdot) / M, the fast
      lift's arrival in units of the acoustic time c/a = M c/U, against 0;
    - slow_transient: the difference of the lift for t >= t_slow between successive Mach
      numbers (relative L2), the lowest pair over the highest, below 1 as the slow response
      converges toward M -> 0;
    - quasi_steady: C_W's successive differences, lowest pair over highest (a finite M -> 0
      limit approached as M^2, Prandtl-Glauert-like, gives 0.6), and the fitted
      C_W = C0 + C2 M^2 in ``C0`` and ``C2_over_C0`` (Prandtl-Glauert: 0.5).
    """
    import pandas as pd

    tol = MACH_TOLERANCES
    rows = []
    by = {}
    for comp in comparisons:
        by.setdefault(str(comp["input"].values[0]), {})[float(comp.attrs["mach"])] = comp
    for label, runs in sorted(by.items()):
        machs = np.array(sorted(runs))
        if machs.size < 3:
            continue
        tab = table[table["input"] == label].set_index("mach").loc[machs]
        if np.all(tab["piston_peak"].to_numpy() != 0.0):
            p = -np.polyfit(np.log(machs), np.log(np.abs(tab["cl_at_peak_wdot"].to_numpy())), 1)[0]
            rows.append(("piston_exponent", label, p, 1.0, tol["piston_exponent"],
                         abs(p - 1.0) <= tol["piston_exponent"]))  # fmt: skip
        else:
            delay = []
            for M in machs:
                c = runs[M]
                t, cl = c["time"].values, c["cl_dns"].values
                fast = t <= 0.6
                delay.append((t[fast][np.argmax(np.abs(cl[fast]))] - tab.loc[M, "t_peak_wdot"]) / M)
            spread = float(np.max(delay) / np.min(delay) - 1.0)
            rows.append(("acoustic_delay", label, spread, 0.0, tol["acoustic_delay_spread"],
                         spread <= tol["acoustic_delay_spread"]))  # fmt: skip
        t_end = min(float(runs[M]["time"].values[-1]) for M in machs)
        tt = np.linspace(t_slow, t_end, 2000)
        slow = [np.interp(tt, runs[M]["time"].values, runs[M]["cl_dns"].values) for M in machs]
        d = [np.linalg.norm(slow[i + 1] - slow[i]) / np.linalg.norm(slow[0]) for i in range(2)]
        rows.append(("slow_transient", label, d[0] / d[1], 0.0, tol["slow_transient_ratio"],
                     d[0] / d[1] < tol["slow_transient_ratio"]))  # fmt: skip
        cw = tab["C_W"].to_numpy()
        ratio = abs(cw[1] - cw[0]) / abs(cw[2] - cw[1])
        rows.append(("quasi_steady", label, ratio, 0.6, tol["quasi_steady_ratio"],
                     ratio <= tol["quasi_steady_ratio"]))  # fmt: skip
        c2, c0 = np.polyfit(machs**2, cw, 1)
        rows.append(("quasi_steady_C0", label, c0, np.nan, np.nan, bool(np.isfinite(c0))))
        rows.append(("quasi_steady_C2_over_C0", label, c2 / c0, 0.5, np.nan, True))
    cols = ["check", "input", "value", "reference", "tolerance", "pass"]
    out = pd.DataFrame.from_records(rows, columns=cols)
    out["pass"] = out["pass"].astype(bool)
    return out


RIGID_TOLERANCES = {
    # |C_W| / |C_Wdot| of plunge: a steady plunge displacement carries no lift (translation)
    "plunge_translation": 0.02,
    # plunge C_Wdot / (-pitch C_W): a plunge rate h_dot is the incidence -h_dot / U (Galilean)
    "incidence_equivalence": 0.03,
    # the circulatory lag against Theodorsen's, each response over its own quasi-steady lift,
    # for omega c/U in [0.1, 1] (k 0.05-0.5): largest |ratio - 1| of the magnitudes and largest
    # phase difference (deg). Loose: Theodorsen is inviscid and incompressible, the DNS at
    # Re = 100 and M > 0, and the two share the lag's shape, not its value
    "theodorsen_magnitude": 0.25,
    "theodorsen_phase_deg": 15.0,
}
RIGID_OMEGAS = np.linspace(0.1, 1.0, 19)


def _normalised(model, label: str, omega, pitch_axis: float) -> tuple[np.ndarray, np.ndarray]:
    """(model, Theodorsen) lift over its quasi-steady part: per unit h_dot over C_Wdot for
    plunge, per unit alpha over C_W for pitch (Theodorsen's: over -2 pi and 2 pi)."""
    mag, ph = rom.frequency_response(model, omega, wrt="W")
    H = mag * np.exp(1j * np.deg2rad(ph))
    T = theodorsen_lift(label, omega, pitch_axis)
    if label == "plunge":
        return H / (1j * omega * model.C_Wdot), T / (1j * omega * -2.0 * math.pi)
    return H / model.C_W, T / (2.0 * math.pi)


def rigid_checks(
    models: Mapping[str, object], pitch_axis: float = 0.25, omega=RIGID_OMEGAS, drag: float = 0.0
):
    """Checks of the rigid inputs' models: ``check``, ``input``, ``value``, ``reference``,
    ``tolerance``, ``pass``, one row each, for the models given (plunge and/or pitch,
    `PulseModel`; pitch about x = pitch_axis chords).

    - plunge_translation: |C_W| / |C_Wdot| of plunge, against 0;
    - incidence_equivalence (both given): plunge C_Wdot / -(pitch C_W + C_D), against 1. A
      plunge rate h_dot is the plate at rest in a free stream tilted by -h_dot / U (Galilean
      invariance), and the force normal to the undisturbed stream is then L - D h_dot / U: the
      base flow's drag ``drag`` (C_D at zero incidence) tilts with the stream, so the lift per
      unit h_dot is -(C_L_alpha + C_D), where a held incidence (pitch) gives C_L_alpha;
    - theodorsen_magnitude / theodorsen_phase_deg: the model's lift over its quasi-steady part
      against Theodorsen's over his (`_normalised`), largest magnitude ratio error and phase
      difference over ``omega``; the lift slopes themselves differ (viscous, compressible).
    """
    import pandas as pd

    tol, rows = RIGID_TOLERANCES, []
    omega = np.asarray(omega, dtype=float)
    if "plunge" in models:
        m = models["plunge"]
        v = abs(m.C_W) / abs(m.C_Wdot)
        rows.append(("plunge_translation", "plunge", v, 0.0, tol["plunge_translation"],
                     v <= tol["plunge_translation"]))  # fmt: skip
    if "plunge" in models and "pitch" in models:
        v = models["plunge"].C_Wdot / -(models["pitch"].C_W + drag)
        t = tol["incidence_equivalence"]
        rows.append(("incidence_equivalence", "plunge/pitch", v, 1.0, t, abs(v - 1) <= t))
    for label in ("plunge", "pitch"):
        if label not in models:
            continue
        N, T = _normalised(models[label], label, omega, pitch_axis)
        mag = float(np.max(np.abs(np.abs(N) / np.abs(T) - 1.0)))
        ph = float(np.max(np.abs(wrap_degrees(np.angle(N / T, deg=True)))))
        rows.append(("theodorsen_magnitude", label, mag, 0.0, tol["theodorsen_magnitude"],
                     mag <= tol["theodorsen_magnitude"]))  # fmt: skip
        rows.append(("theodorsen_phase_deg", label, ph, 0.0, tol["theodorsen_phase_deg"],
                     ph <= tol["theodorsen_phase_deg"]))  # fmt: skip
    cols = ["check", "input", "value", "reference", "tolerance", "pass"]
    out = pd.DataFrame.from_records(rows, columns=cols)
    out["pass"] = out["pass"].astype(bool)
    return out


# the gust's lift against the Sears-corrected plunge prediction: NRMSE (Brunton's e)
GUST_PLUNGE_NRMSE = 0.10


def _filtered(t, x, response, dc: float, pad: int = 8) -> np.ndarray:
    """F^-1[response(omega) F[x]] for x sampled uniformly at t and zero at both ends, by FFT on
    a record zero-padded to ``pad`` times its length (the aerodynamic responses tend to their
    quasi-steady value ``dc`` as omega -> 0 through a slow tail that needs room before it
    wraps round)."""
    t = np.asarray(t, dtype=float)
    dt = t[1] - t[0]
    if not np.allclose(np.diff(t), dt, rtol=1e-6, atol=0.0):
        raise ValueError("the gust's record must be sampled uniformly in time")
    n = t.size
    N = 1 << int(math.ceil(math.log2(pad * n)))
    w = 2.0 * math.pi * np.fft.rfftfreq(N, dt)
    H = np.full(w.size, dc, dtype=complex)
    H[1:] = response(w[1:])
    return np.fft.irfft(H * np.fft.rfft(np.asarray(x, dtype=float), N), N)[:n]


def sears_equivalent_rate(t, v_mid) -> np.ndarray:
    """The plunge rate whose lift, in inviscid theory, is that of the frozen gust whose
    velocity at mid-chord is ``v_mid`` (sampled uniformly at ``t``):
    h_dot = -F^-1[gust_over_plunge(omega) F[v_mid]]."""
    return -_filtered(t, v_mid, gust_over_plunge, 1.0)


def _plunge_prediction(plunge, t, h_dot) -> np.ndarray:
    h = cumulative_trapezoid(h_dot, t, initial=0.0)
    return rom.simulate(plunge, t, (h, h_dot, np.gradient(h_dot, t)))


def gust_plunge_equivalence(t, cl_gust, v_gust, plunge) -> dict:
    """The gust's lift against the plunge model. A vertical gust v_g is, in its relative
    normal velocity at mid-chord, the plunge h_dot = -v_g (``v_gust``, sampled at ``t``); the
    two lifts share their quasi-steady part, drag's tilt included (`rigid_checks`), and differ
    by the gust's variation over the chord (Sears against Theodorsen) and by the plunge's added
    mass. Two predictions from the plunge model, its C_W dropped (the gust displaces nothing):

    - the plain equivalent, driven by h_dot = -v_g: ``nrmse``, ``peak_ratio`` (its extreme
      over the gust's), ``t_peak_dns``, ``t_peak_plunge``; beside them ``theory_nrmse``, how far
      apart inviscid theory puts the gust's lift and this prediction for the same gust (the
      plain equivalent's error is of that size by construction, not a defect of either DNS);
    - the Sears-corrected one, driven by `sears_equivalent_rate`: inviscid theory's ratio of
      the two lifts carried over to the DNS's plunge, ``nrmse_sears`` and ``peak_ratio_sears``;
      what stays is the DNS's own departure from that ratio (viscous, compressible, grid).

    Also ``cl_plunge`` and ``cl_sears``, the two predictions.
    """
    plunge = dataclasses.replace(plunge, C_W=0.0)
    t = np.asarray(t, dtype=float)
    cl = np.asarray(cl_gust, dtype=float)
    v = np.asarray(v_gust, dtype=float)
    cl_eq = _plunge_prediction(plunge, t, -v)
    h_dot_sears = sears_equivalent_rate(t, v)
    cl_s = _plunge_prediction(plunge, t, h_dot_sears)
    # theory against theory: the gust's lift is 2 pi S(k) v and the plain equivalent's
    # Theodorsen's, both for the same v at mid-chord (the quasi-steady 2 pi in each)
    theory_gust = _filtered(t, v, lambda w: 2 * math.pi * sears(w / 2), 2 * math.pi)
    theory_plain = _filtered(t, v, lambda w: -theodorsen_lift("plunge", w) / (1j * w),
                             2 * math.pi)  # fmt: skip
    i, k = int(np.argmax(np.abs(cl))), int(np.argmax(np.abs(cl_eq)))
    j = int(np.argmax(np.abs(cl_s)))
    return {
        "nrmse": rom.relative_l2_error(cl, cl_eq),
        "peak_ratio": float(cl_eq[k] / cl[i]),
        "t_peak_dns": float(t[i]),
        "t_peak_plunge": float(t[k]),
        "theory_nrmse": rom.relative_l2_error(theory_gust, theory_plain),
        "nrmse_sears": rom.relative_l2_error(cl, cl_s),
        "peak_ratio_sears": float(cl_s[j] / cl[i]),
        "cl_plunge": cl_eq,
        "cl_sears": cl_s,
    }


# --------------------------------------------------------------------------------------------
# the summary table


def _complex_values(values) -> list[complex]:
    """Complex numbers from a list of numbers or of [real, imag] pairs (YAML-safe form)."""
    out = []
    for v in values if values is not None else []:
        if isinstance(v, list | tuple | np.ndarray) and len(v) == 2:
            out.append(complex(float(v[0]), float(v[1])))
        else:
            out.append(complex(v))
    return out


def _rhp(zeros) -> list[complex]:
    return [complex(z) for z in rhp_zeros(_complex_values(zeros))]


def _fmt_list(values, fmt="{:.6g}") -> str:
    out = []
    for v in np.atleast_1d(values):
        v = complex(v)
        out.append(fmt.format(v.real) if v.imag == 0 else f"{v.real:.6g}{v.imag:+.6g}j")
    return " ".join(out)


def summary_table(rows: Sequence[Mapping], thresholds: Mapping):
    """rom_summary.csv as a pandas DataFrame, one row per (Mach, alpha0, input).

    Each entry of ``rows`` holds ``mach``, ``alpha0`` (degrees; 0 when absent), ``input``,
    ``model`` (an identified per-input model: ``C_W``, ``C_Wdot``, ``C_Wddot``, ``order``,
    ``order_reason``, ``hsv``), ``control`` (dict of :func:`flexwing.control.control_facts`),
    ``pulse`` (a :func:`lift_comparison` dataset), ``bode`` (a :func:`bode_dataset` with the
    model) and ``maneuvers`` (name -> comparison dataset of the combined model at that
    operating point).
    """
    import pandas as pd

    records = []
    for r in rows:
        m = r["model"]
        order = int(m.order)
        hsv = np.asarray(m.hsv, float)
        facts = r.get("control") or {}
        zeros = facts.get("zeros", [])
        rec = {
            "mach": float(r["mach"]),
            "alpha0": float(r.get("alpha0", 0.0)),
            "input": r["input"],
            "C_W": float(m.C_W),
            "C_Wdot": float(m.C_Wdot),
            "C_Wddot": float(m.C_Wddot),
            "order": order,
            "order_reason": str(m.order_reason),
            "hsv_kept": _fmt_list(hsv[:order]),
            "hsv_next": float(hsv[order]) if hsv.size > order else math.nan,
            "rhp_zeros": _fmt_list(_rhp(zeros)),
            "n_rhp_zeros": len(_rhp(zeros)),
        }
        for key in ("dc_gain", "inverse_response", "delay_like", "delay_allpass", "delay_group"):
            if key in facts and np.isscalar(facts[key]):
                rec[key] = facts[key]
        rec["pulse_error"] = float(r["pulse"].attrs["error"])
        rec["pulse_ok"] = rec["pulse_error"] < thresholds["pulse_error_max"]
        b = r["bode"]
        mag_err = np.abs(b["magnitude_rel_error"].values)
        ph_err = np.abs(b["phase_error"].values)
        for w, em, ep in zip(b["omega"].values, mag_err, ph_err, strict=True):
            w_tag = np.format_float_positional(float(w), trim="-")
            rec[f"bode_mag_err_w{w_tag}"] = float(em)
            rec[f"bode_phase_err_deg_w{w_tag}"] = float(ep)
        rec["bode_mag_err_max"] = float(mag_err.max())
        rec["bode_phase_err_deg_max"] = float(ph_err.max())
        rec["bode_ok"] = bool(
            rec["bode_mag_err_max"] < thresholds["bode_magnitude_rel_max"]
            and rec["bode_phase_err_deg_max"] < thresholds["bode_phase_deg_max"]
        )
        for name, comp in (r.get("maneuvers") or {}).items():
            rec[f"maneuver_{name}_error"] = float(comp.attrs["error"])
            rec[f"maneuver_{name}_ok"] = (
                rec[f"maneuver_{name}_error"] < (thresholds["maneuver_error_max"])
            )
        records.append(rec)
    return pd.DataFrame.from_records(records)


# --------------------------------------------------------------------------------------------
# grid convergence


def grid_convergence(values: Sequence[float], h: Sequence[float], safety: float = 1.25) -> dict:
    """Observed order, Richardson extrapolation and GCI (Roache) from the three finest grids.

    ``values`` of one quantity on grids with representative spacing ``h`` (any order; the three
    smallest h are used). Returns p (observed order), the extrapolated value, the GCI of the
    finest grid (relative) and the relative error of every grid against the extrapolation.
    The order solves e32 / e21 = r21^p (r32^p - 1) / (r21^p - 1) (Celik et al. 2008, their
    fixed point without its absolute value). It has a root p > 0 only for steps of one sign
    with e32 / e21 > ln r32 / ln r21 (at a constant ratio: the fine step the smaller). Otherwise
    (oscillating steps, steps that grow toward the fine grid, or an order above 50) p is NaN,
    ``monotone`` is False and no extrapolation is attempted.
    """
    h = np.asarray(h, float)
    v = np.asarray(values, float)
    if h.size < 3:
        raise ValueError("need at least three grids")
    idx = np.argsort(h)[:3]
    (h1, h2, h3), (f1, f2, f3) = h[idx], v[idx]
    r21, r32 = h2 / h1, h3 / h2
    if not (r21 > 1 and r32 > 1):
        raise ValueError("the three finest grids need distinct spacings")
    e21, e32 = f2 - f1, f3 - f2
    out = {"h": h.tolist(), "values": v.tolist(), "r21": float(r21), "r32": float(r32)}
    l21, l32 = math.log(r21), math.log(r32)
    ratio = e32 / e21 if e21 != 0 else math.nan

    def excess(p):  # log of the law's step ratio at order p, minus the measured one
        return p * l21 + math.log(math.expm1(p * l32) / math.expm1(p * l21)) - math.log(ratio)

    p_max = 50.0
    if not (ratio > 0 and excess(1e-9) < 0 < excess(p_max)):
        out.update(order=math.nan, extrapolated=math.nan, gci_fine=math.nan, monotone=False)
        out["rel_error"] = [math.nan] * h.size
        return out
    p = brentq(excess, 1e-9, p_max, xtol=1e-14, rtol=1e-13)
    f_ext = f1 + (f1 - f2) / (r21**p - 1)
    gci = safety * abs((f1 - f2) / f1) / (r21**p - 1) if f1 != 0 else math.nan
    out.update(order=float(p), extrapolated=float(f_ext), gci_fine=float(gci), monotone=True)
    out["rel_error"] = [float((x - f_ext) / f_ext) if f_ext != 0 else math.nan for x in v]
    return out


def least_squares_law(
    x: Sequence[float],
    values: Sequence[float],
    powers: Sequence[float],
    x_target: float = 0.0,
) -> dict:
    """Least-squares fit f(x) = sum_i c_i x^p_i over every point, evaluated at ``x_target``.

    The common core of :func:`mixed_order_extrapolation` (x = h, powers 0, 1, 2, target 0) and
    of the thickness laws of check 6 (:func:`flexwing.steady.thickness_trend`). Returns
    ``prediction`` (the law at ``x_target``), ``prediction_stderr`` (from the fit's covariance),
    ``coefficients`` (c_i, in units of x), ``sigma`` (rms misfit over n - len(powers) degrees of
    freedom), ``holdout_error``: the value at the point nearest ``x_target`` (``holdout_x``) minus
    the one the law fitted to the other points predicts for it, a check that point can fail.
    With as many points as powers the fit is exact and sigma, the stderr and the holdout are NaN.
    """
    x = np.asarray(x, float)
    v = np.asarray(values, float)
    p = np.asarray(powers, float)
    if x.size < p.size or x.size != v.size:
        raise ValueError(f"need at least {p.size} points, one value per point")
    if np.any(p < 0) or (np.any(p != np.round(p)) and np.any(np.append(x, x_target) < 0)):
        raise ValueError("powers must be >= 0, and x >= 0 where a power is fractional")
    scale = np.abs(x).max()  # fit in x / x_max: the normal matrix stays well conditioned

    def basis(xx):
        return np.power.outer(np.atleast_1d(xx) / scale, p)

    def fit(xx, vv):
        m = basis(xx)
        return m, np.linalg.lstsq(m, vv, rcond=None)[0]

    m, coef = fit(x, v)
    g = basis(x_target)[0]
    resid = v - m @ coef
    dof = x.size - p.size
    sigma = stderr = holdout = math.nan
    near = int(np.argmin(np.abs(x - x_target)))
    if dof > 0:
        sigma = float(np.sqrt(resid @ resid / dof))
        stderr = float(sigma * np.sqrt(g @ np.linalg.inv(m.T @ m) @ g))
        rest = np.arange(x.size) != near
        _, cr = fit(x[rest], v[rest])
        holdout = float(v[near] - basis(x[near])[0] @ cr)
    return {
        "prediction": float(g @ coef),
        "prediction_stderr": stderr,
        "coefficients": (coef / scale**p).tolist(),
        "sigma": sigma,
        "holdout_error": holdout,
        "holdout_x": float(x[near]),
    }


def mixed_order_extrapolation(
    values: Sequence[float], h: Sequence[float], safety: float = 1.25
) -> dict:
    """Least-squares fit f = f0 + a h + b h^2 over every grid (Eca & Hoekstra 2014, J. Comput.
    Phys. 262, 104: their first- plus second-order error form).

    This is the error expansion of a scheme whose leading error is first order (the
    first-order BDIM) with a second-order term behind it. Where a and b have opposite signs the
    two terms cancel on coarse grids, and a single power law through three grids
    (:func:`grid_convergence`) then reports a false low order that drifts between triples.
    ``values`` on grids of spacing ``h``, any order, at least three. Returns ``extrapolated``
    (f0), ``extrapolated_stderr`` (from the fit's covariance), ``a``, ``b``, ``sigma`` (rms
    misfit over n - 3 degrees of freedom), ``holdout_error`` (the finest value minus the one
    the law fitted to the other grids predicts for it: a check the finest grid can fail),
    ``gci_fine`` = safety |f_fine - f0| / |f_fine|, and ``rel_error`` of every grid against f0.
    With three grids the fit is exact and sigma, the stderr and the holdout are NaN.
    """
    h = np.asarray(h, float)
    v = np.asarray(values, float)
    if h.size < 3 or h.size != v.size:
        raise ValueError("need at least three grids, one value per grid")
    law = least_squares_law(h, v, (0, 1, 2), 0.0)
    f0 = law["prediction"]
    _, a, b = law["coefficients"]
    f_fine = v[int(np.argmin(h))]
    return {
        "h": h.tolist(),
        "values": v.tolist(),
        "extrapolated": f0,
        "extrapolated_stderr": law["prediction_stderr"],
        "a": float(a),
        "b": float(b),
        "sigma": law["sigma"],
        "holdout_error": law["holdout_error"],
        "gci_fine": float(safety * abs(f_fine - f0) / abs(f_fine)) if f_fine != 0 else math.nan,
        "rel_error": [float((x - f0) / f0) if f0 != 0 else math.nan for x in v],
    }


def _grid_attr(ds: xr.Dataset, key: str) -> float:
    """A grid parameter from a DNS run's attributes (``grid_<key>``, ``<key>``)."""
    for name in (f"grid_{key}", key):
        if name in ds.attrs:
            return float(ds.attrs[name])
    grid = ds.attrs.get("grid")
    if isinstance(grid, str):
        import yaml

        g = yaml.safe_load(grid)
        if isinstance(g, dict) and key in g:
            return float(g[key])
    raise KeyError(f"run has no grid attribute {key!r}")


def grid_convergence_table(runs: Mapping[str, xr.Dataset], fast_window: float):
    """Peak (fast response) and final lift of a pulse on each grid, with :func:`grid_convergence`.

    ``runs``: grid name -> pulse DNS dataset. h is the minimum spacing ``dx_min`` of each grid.
    One row per quantity; columns per grid (value, relative error against the Richardson
    extrapolation) and the observed order, extrapolated value and GCI of the finest grid.
    """
    import pandas as pd

    names = list(runs)
    h = [_grid_attr(runs[n], "dx_min") for n in names]
    feats = {n: pulse_features(ds.rename({"cl": "cl_dns"}), fast_window) for n, ds in runs.items()}
    rows = []
    for q in ("peak", "final"):
        values = [feats[n][q] for n in names]
        gc = grid_convergence(values, h)
        row = {"quantity": q}
        for n, hv, v, e in zip(names, h, values, gc["rel_error"], strict=True):
            row[f"{n}_dx_min"] = hv
            row[n] = v
            row[f"{n}_rel_error"] = e
        row.update(
            order=gc["order"],
            extrapolated=gc["extrapolated"],
            gci_fine=gc["gci_fine"],
            monotone=gc["monotone"],
        )
        rows.append(row)
    return pd.DataFrame.from_records(rows)
