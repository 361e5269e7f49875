"""Frequency response from sine DNS: harmonic fits and the Bode points against the model.

- :func:`harmonic_fit` / :func:`sine_response`: magnitude and phase of the lift against the
  prescribed acceleration from a sine DNS, by a least-squares fit of a sinusoid (plus offset and
  slow drift) over the last whole periods of the run (paper fig. 3); :func:`multi_harmonic_fit`
  and :func:`multisine_response` do the same for every frequency of one multisine run.
- :func:`bode_dataset`: those DNS points for every frequency next to the model's frequency
  response, with the errors (magnitude ratio - 1, phase difference wrapped to +-180 deg).
- :func:`multisine_comparison`: single-sine runs' points against one multisine run's.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import xarray as xr

from .. import rom
from ..lti import wrap_degrees
from ..maneuvers import base_frequency
from ..provenance import provenance_attrs

__all__ = [
    "bode_dataset",
    "fit_window",
    "harmonic_fit",
    "multi_harmonic_fit",
    "multisine_comparison",
    "multisine_response",
    "sine_response",
]


def fit_window(t_end: float, omega: float, n_periods: int) -> tuple[float, float]:
    """The last ``n_periods`` whole periods ending at ``t_end``.

    Parameters
    ----------
    t_end : float
        The end of the window (the run's last time).
    omega : float
        The frequency whose periods are counted.
    n_periods : int
        How many periods the window spans.

    Returns
    -------
    tuple of float
        (start, end) of the window.
    """
    period = 2.0 * math.pi / omega
    return t_end - n_periods * period, t_end


def harmonic_fit(t, y, omega: float, window: tuple[float, float] | None = None, drift=True):
    """Least-squares fit y ~ c0 [+ c1 (t - t_mid)] + Re(Y exp(i omega t)) over ``window``.

    Returns (Y, info): the complex amplitude Y (magnitude = amplitude, angle = phase of the
    cosine at t = 0) and a dict with the offset (at the window's centre t_mid), the drift, the
    relative rms residual and the number of samples used. The drift term absorbs a slowly
    decaying transient over the window.

    Parameters
    ----------
    t, y : array-like
        Sample times and values.
    omega : float
        The frequency fitted.
    window : tuple of float, optional
        (start, end) of the samples used; all of them when None.
    drift : bool
        Whether to fit the linear drift term.

    Returns
    -------
    tuple of (complex, dict)
        Y and the fit's ``offset``, ``drift``, ``residual``, ``samples``, ``t_start``,
        ``t_stop``.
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

    Parameters
    ----------
    t, y, window, drift
        As :func:`harmonic_fit`'s.
    omegas : sequence of float
        The frequencies fitted together.

    Returns
    -------
    tuple of (numpy.ndarray, dict)
        The complex amplitudes Y_j (one per omega) and the fit's diagnostics, as
        :func:`harmonic_fit`'s.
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

    Parameters
    ----------
    ds : xarray.Dataset
        A single-input sine DNS run (``cl``, ``W``, ``W_ddot``).
    omega : float
        Its frequency.
    fit_periods : int
        How many of the last whole periods the fit spans.

    Returns
    -------
    dict
        ``input``, ``omega``, ``H_Wddot``, ``H_W``, ``magnitude``, ``phase_deg``,
        ``fit_residual``, ``t_start``, ``t_stop``.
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
    of every point is the joint fit's.

    Parameters
    ----------
    ds : xarray.Dataset
        A single-input multisine DNS run.
    omegas : sequence of float
        Its frequencies.
    fit_periods : int
        How many of the last base periods the fit spans.

    Returns
    -------
    list of dict
        One :func:`sine_response` point per frequency, in the order of ``omegas``.

    Raises
    ------
    ValueError
        Where the run's W(t) is not a multisine of ``omegas``.
    """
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


def _bode_points(runs, omegas, fit_periods) -> tuple[list[dict], str, str]:
    """The DNS points of :func:`bode_dataset`, sorted by omega, with their one input label and
    the excitation (``single`` or ``multisine``)."""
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
    return [points[i] for i in order], label, excitation


def _add_model(out: xr.Dataset, model, om, wrt: str, mag_units: str, n_dense: int) -> xr.Dataset:
    """:func:`bode_dataset`'s model part: the model at the DNS frequencies, the errors, and the
    dense curve (dim ``omega_model``) half a decade beyond them each side."""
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

    Parameters
    ----------
    runs : sequence of xarray.Dataset
        One sine run per frequency, or one multisine run.
    omegas : sequence of float
        The frequencies.
    fit_periods : int
        The fit window in (base) periods.
    model : optional
        The model to set beside the DNS points.
    wrt : {"W_ddot", "W"}
        The input the lift is taken relative to.
    n_dense : int
        Points of the dense model curve.

    Returns
    -------
    xarray.Dataset
        Dim ``omega`` (sorted): ``dns_magnitude``, ``dns_phase``, ``fit_residual``,
        ``fit_start``; with a model also ``rom_magnitude``, ``rom_phase``,
        ``magnitude_rel_error``, ``phase_error`` and, on dim ``omega_model``,
        ``rom_magnitude_curve`` and ``rom_phase_curve``.
    """
    if wrt not in ("W", "W_ddot"):
        raise ValueError(f"wrt must be 'W' or 'W_ddot', got {wrt!r}")
    points, label, excitation = _bode_points(runs, omegas, fit_periods)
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
        out = _add_model(out, model, om, wrt, mag_units, n_dense)
    return out


def multisine_comparison(
    single: Sequence[xr.Dataset], multi: xr.Dataset, omegas: Sequence[float], fit_periods: int
):
    """One input's Bode points from single-sine runs (one per omega, in order) against those of
    one multisine run: a table with a row per frequency (magnitude of C_L / W_ddot, phase, their
    differences, both fits' residuals).

    Parameters
    ----------
    single : sequence of xarray.Dataset
        One single-sine run per frequency, in the order of ``omegas``.
    multi : xarray.Dataset
        The multisine run.
    omegas : sequence of float
        The frequencies.
    fit_periods : int
        The fit window in (base) periods, for both kinds of run.

    Returns
    -------
    pandas.DataFrame
        One row per frequency: ``input``, ``omega``, the magnitudes and phases of both and
        their differences, both fit residuals.
    """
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
