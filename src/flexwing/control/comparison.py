"""The designed loop against the DNS and the gust models: the gust rejection predicted from
the models alone (:func:`gust_prediction`), a closed-loop DNS run beside the same loop on the
sampled model (:func:`loop_comparison`) and the numbers of such a comparison
(:func:`loop_metrics`, :func:`off_design_metrics`), and whether a task met its acceptance
(:func:`task_passes`).
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from ..disturbance import GustLiftModel
from ..maneuvers import Commanded
from ..rom import relative_l2_error
from ..validation.checks import within
from .loops import design_checks, simulate_loop
from .servo import Servo

__all__ = [
    "gust_prediction",
    "loop_comparison",
    "loop_metrics",
    "off_design_metrics",
    "task_passes",
]


def gust_prediction(servo: Servo, gust: GustLiftModel, t, v, n_samples: int | None = None):
    """The loop's gust rejection predicted from the models alone: the gust's lift from its
    disturbance model (`flexwing.disturbance`, driven by the gust velocity v(t) at the leading
    edge from rest; t from 0, finer than the sample time for accuracy) at the samples k dt
    (k < n_samples, default all within t) as the output disturbance of the designed loop
    (`simulate_loop`, r = 0). Returns the open- and closed-loop lift (``cl_open``,
    ``cl_closed``), the commands (``w_ddot``) and the fractions of the open loop's peak and
    rms lift the loop removes (``peak_reduction``, ``rms_reduction``).

    Parameters
    ----------
    servo : Servo
    gust : GustLiftModel
        The gust's disturbance model.
    t, v : array_like
        Times from 0 and the gust velocity at the leading edge.
    n_samples : int, optional
        Samples of the loop (default all within t).

    Returns
    -------
    dict
        ``cl_open``, ``cl_closed``, ``w_ddot``, ``peak_reduction``, ``rms_reduction``.
    """
    t, v = np.asarray(t, float), np.asarray(v, float)
    n = int(np.floor(t[-1] / servo.dt + 1e-9)) + 1 if n_samples is None else int(n_samples)
    d = np.interp(np.arange(n) * servo.dt, t, gust.response(t, v))
    cl, u = simulate_loop(servo, np.zeros_like(d), d)
    return {
        "cl_open": d, "cl_closed": cl, "w_ddot": u,
        "peak_reduction": float(1.0 - np.max(np.abs(cl)) / np.max(np.abs(d))),
        "rms_reduction": float(1.0 - np.sqrt(np.mean(cl**2) / np.mean(d**2))),
    }  # fmt: skip


def loop_comparison(run: xr.Dataset, servo: Servo, open_loop: xr.Dataset | None = None):
    """A closed-loop DNS run beside the same loop on the sampled model, at the samples.

    From the run: the reference, the lift and the commanded W_ddot (held over each sample) and
    W of each controlled input at the sample times; the model's loop is driven by the same
    reference samples (`simulate_loop`) and, given the same disturbance with the loop open
    (`open_loop`, a run file), by its lift as the output disturbance. Variables ``r``,
    ``cl_dns``, ``cl_rom`` (and ``cl_open``) (sample) and ``w_ddot_dns``, ``w_ddot_rom``,
    ``W_dns``, ``W_rom`` (input, sample).

    Parameters
    ----------
    run : xarray.Dataset
        The closed-loop DNS run file.
    servo : Servo
        The controller it ran and its sampled plant.
    open_loop : xarray.Dataset, optional
        The same disturbance with the loop open (a run file).

    Returns
    -------
    xarray.Dataset
        The variables above, with ``sample_time`` and ``input`` coordinates.
    """
    t = np.asarray(run["time"].values, float)
    every = int(round(servo.dt / float(t[1] - t[0])))
    n = int(run.sizes["sample"]) if "sample" in run.dims else (t.size - 1) // every + 1
    idx = np.arange(n) * every
    idx = idx[idx < t.size]
    r = np.asarray(run["cl_reference"].values, float)[idx]
    d = None if open_loop is None else np.asarray(open_loop["cl"].values, float)[idx]
    cl_rom, u_rom = simulate_loop(servo, r, d)
    W_rom = np.empty_like(u_rom)
    for i, row in enumerate(u_rom):  # the held commands integrated as the DNS integrates them
        held = Commanded(servo.dt)
        held.restore(row)
        W_rom[i] = held(np.arange(row.size) * servo.dt)[0]
    sel = run.sel(input=servo.inputs)
    out = xr.Dataset(
        {
            "r": ("sample", r, {"units": "1", "long_name": "lift reference"}),
            "cl_dns": ("sample", np.asarray(run["cl"].values, float)[idx],
                       {"units": "1", "long_name": "lift coefficient, closed-loop DNS"}),
            "cl_rom": ("sample", cl_rom,
                       {"units": "1", "long_name": "lift coefficient, closed-loop model"}),
            "w_ddot_dns": (("input", "sample"), np.asarray(sel["W_ddot"].values, float)[:, idx],
                           {"units": "1", "long_name": "commanded W_ddot, DNS loop"}),
            "w_ddot_rom": (("input", "sample"), u_rom,
                           {"units": "1", "long_name": "commanded W_ddot, model loop"}),
            "W_dns": (("input", "sample"), np.asarray(sel["W"].values, float)[:, idx],
                      {"units": "1", "long_name": "deflection W/c, DNS loop"}),
            "W_rom": (("input", "sample"), W_rom,
                      {"units": "1", "long_name": "deflection W/c, model loop"}),
        },
        coords={"sample_time": ("sample", t[idx], {"units": "c/U"}), "input": servo.inputs},
    )  # fmt: skip
    if d is not None:
        out["cl_open"] = ("sample", d, {"units": "1", "long_name": "lift coefficient, open loop"})
    return out


def loop_metrics(cmp: xr.Dataset, *, settle_fraction: float = 0.2) -> dict:
    """Numbers of one closed-loop comparison: the DNS lift against the model loop's and the
    reference (relative L2 over the record, as `rom.relative_l2_error`), the commands' too,
    the steady tracking error (mean over the last ``settle_fraction`` of the record, as a
    fraction of the final reference), the largest deflection and, with an open-loop run
    (``cl_open``), the fractions of its peak and rms lift the loop removes (DNS and model).

    Parameters
    ----------
    cmp : xarray.Dataset
        A :func:`loop_comparison`.
    settle_fraction : float
        Fraction of the record the steady error is taken over.

    Returns
    -------
    dict
        ``dns_vs_rom_nrmse_cl``, ``dns_vs_rom_nrmse_u``, ``tracking_nrmse_dns``,
        ``tracking_nrmse_rom``, ``steady_error``, ``W_abs_max``, ``w_ddot_abs_max``,
        ``peak_reduction``, ``rms_reduction`` (and ``_rom`` ones with an open-loop run).
    """
    r, cd, cr = (np.asarray(cmp[v].values, float) for v in ("r", "cl_dns", "cl_rom"))
    ud, ur = np.asarray(cmp["w_ddot_dns"].values), np.asarray(cmp["w_ddot_rom"].values)
    tail = slice(int((1.0 - settle_fraction) * r.size), None)
    tracking = bool(np.any(r != 0.0))
    out = {
        "dns_vs_rom_nrmse_cl": relative_l2_error(cr, cd),
        "dns_vs_rom_nrmse_u": float(np.linalg.norm(ud - ur) / np.linalg.norm(ur)),
        "tracking_nrmse_dns": relative_l2_error(r, cd) if tracking else np.nan,
        "tracking_nrmse_rom": relative_l2_error(r, cr) if tracking else np.nan,
        "steady_error": (
            float(abs(np.mean(cd[tail]) - r[-1]) / abs(r[-1])) if r[-1] != 0.0 else np.nan
        ),
        "W_abs_max": float(np.max(np.abs(np.asarray(cmp["W_dns"].values)))),
        "w_ddot_abs_max": float(np.max(np.abs(ud))),
        "peak_reduction": np.nan,
        "rms_reduction": np.nan,
    }
    if "cl_open" in cmp:
        op = np.asarray(cmp["cl_open"].values, float)
        for tag, c in (("", cd), ("_rom", cr)):
            out["peak_reduction" + tag] = float(1.0 - np.max(np.abs(c)) / np.max(np.abs(op)))
            out["rms_reduction" + tag] = float(1.0 - np.sqrt(np.mean(c**2) / np.mean(op**2)))
    return out


def off_design_metrics(run: xr.Dataset, designed: Servo, there: Servo) -> dict:
    """How far one controller carries: a closed-loop DNS of the controller designed on one
    operating point's models (`designed`) run at another, against the designed loop
    (`loop_metrics` of `loop_comparison(run, designed)`: the tracking error, the DNS against the
    loop it was designed for), and the design checks of the same controller on the models of
    the point it runs at (`there`: its stability and disk margins there, prefixed ``there_``).

    Parameters
    ----------
    run : xarray.Dataset
        The closed-loop DNS at the other point.
    designed : Servo
        The controller with the models it was designed on.
    there : Servo
        The same controller with the models of the point it ran at.

    Returns
    -------
    dict
        :func:`loop_metrics`, and ``there_stable``, ``there_disk_gain_margin_db_min``,
        ``there_disk_phase_margin_deg_min``, ``there_S_peak``.
    """
    out = loop_metrics(loop_comparison(run, designed))
    checks = design_checks(there)
    keep = ("stable", "disk_gain_margin_db_min", "disk_phase_margin_deg_min", "S_peak")
    out.update({f"there_{k}": checks[k] for k in keep if k in checks})
    return out


def task_passes(task: str, metrics: dict, acceptance: dict) -> bool:
    """Whether one closed-loop task met its acceptance (the config block ``control``).

    Parameters
    ----------
    task : str
        ``tracking_step``, ``tracking_multisine`` or ``gust``.
    metrics : dict
        :func:`loop_metrics` of the run.
    acceptance : dict
        ``nrmse_max`` (the DNS's lift against the model loop, relative L2; and the multisine's
        tracking), ``tracking_max`` (the step's steady error, a fraction of the step) and
        ``gust_removed_min`` (the fraction of the open-loop peak and RMS lift the loop removes).

    Returns
    -------
    bool
        Every bound met, each judged as :func:`flexwing.validation.checks.within` judges a
        maximum (a value equal to its bound passes, NaN fails); the gust's fractions are minima.
    """
    close = within(metrics["dns_vs_rom_nrmse_cl"], acceptance["nrmse_max"])
    if task == "tracking_step":
        return bool(close and within(metrics["steady_error"], acceptance["tracking_max"]))
    if task == "gust":
        floor = acceptance["gust_removed_min"]
        removed = [-metrics["peak_reduction"], -metrics["rms_reduction"]]
        return bool(close and all(within(r, -floor) for r in removed))
    if task == "tracking_multisine":
        return bool(close and within(metrics["tracking_nrmse_dns"], acceptance["nrmse_max"]))
    raise ValueError(f"unknown closed-loop task {task!r}")
