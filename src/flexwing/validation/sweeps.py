"""Features of the pulse lift, and their tables over a sweep (modes, Mach numbers, grids).

- :func:`pulse_features`: peak of the fast (acoustic) response, its time, the settled lift;
- :func:`mode_sweep_table`: those per unit W against the mode number, DNS and model;
- :func:`mach_sweep_table`: the fast lift against piston theory, per Mach number and input;
- :func:`grid_convergence_table`: peak and final lift on each grid with
  :func:`~flexwing.validation.convergence.grid_convergence`.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

import numpy as np
import xarray as xr

from ..labels import mode_number
from ..maneuvers import maneuver_from_dict
from ..theory import piston_theory_D_wdot
from .convergence import grid_convergence

__all__ = ["pulse_features", "mode_sweep_table", "mach_sweep_table", "grid_convergence_table"]


def pulse_features(ds: xr.Dataset, fast_window: float, var: str = "cl_dns") -> dict:
    """Peak of the fast (acoustic) lift response, its time, and the final (settled) lift.

    Parameters
    ----------
    ds : xarray.Dataset
        A pulse run or comparison (dim ``time``).
    fast_window : float
        The fast response's end: the peak is the extreme of ``var`` for t <= fast_window.
    var : str
        The lift variable (``cl_dns`` or ``cl_rom`` of a comparison).

    Returns
    -------
    dict
        ``peak`` (signed), ``t_peak`` and ``final`` (the mean over the last 5 % of the run).
    """
    t = ds["time"].values
    y = ds[var].values
    fast = t <= fast_window
    i = int(np.argmax(np.abs(np.where(fast, y, 0.0))))
    tail = t >= t[-1] - 0.05 * (t[-1] - t[0])
    return {"peak": float(y[i]), "t_peak": float(t[i]), "final": float(np.mean(y[tail]))}


def mode_sweep_table(comparisons: Sequence[xr.Dataset], fast_window: float):
    """|peak| of the fast lift and |final| lift per unit final W, DNS and model, per mode number
    (rigid inputs are left out), sorted by k.

    Parameters
    ----------
    comparisons : sequence of xarray.Dataset
        Pulse comparisons (:func:`~flexwing.validation.lift.lift_comparison`), one input each.
    fast_window : float
        As :func:`pulse_features`'s.

    Returns
    -------
    pandas.DataFrame
        Columns ``k``, ``peak``, ``final``, ``peak_rom``, ``final_rom``.
    """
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
    and C_Wdot. ``comparisons`` are :func:`~flexwing.validation.lift.lift_comparison` datasets
    of the pulses, ``models`` the matching models, ``pulse`` the pulse maneuver (dict). Sorted by
    input, then Mach.

    Parameters
    ----------
    comparisons : sequence of xarray.Dataset
        Pulse comparisons, one input each, with the ``mach`` attribute.
    models : sequence
        The model of each comparison (``C_W``, ``C_Wdot``).
    pulse : mapping
        The pulse maneuver as a dict.
    fast_window : float
        As :func:`pulse_features`'s.

    Returns
    -------
    pandas.DataFrame
        ``mach``, ``input``, ``peak_cl``, ``cl_at_peak_wdot``, ``piston_peak``,
        ``peak_over_piston``, ``t_peak_wdot``, ``C_W``, ``C_Wdot``.
    """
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
    """Peak (fast response) and final lift of a pulse on each grid, with
    :func:`~flexwing.validation.convergence.grid_convergence`.

    ``runs``: grid name -> pulse DNS dataset. h is the minimum spacing ``dx_min`` of each grid.
    One row per quantity; columns per grid (value, relative error against the Richardson
    extrapolation) and the observed order, extrapolated value and GCI of the finest grid.

    Parameters
    ----------
    runs : mapping of str to xarray.Dataset
        Grid name -> pulse DNS run (``cl``; attribute ``grid_dx_min``, ``dx_min`` or ``grid``).
    fast_window : float
        As :func:`pulse_features`'s.

    Returns
    -------
    pandas.DataFrame
        One row per quantity (``peak``, ``final``).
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
