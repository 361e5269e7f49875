"""rom_summary.csv: one row per (Mach, alpha0, input) with the model and every validation error.

:func:`summary_table` holds the model's coefficients, order, Hankel singular values kept,
right-half-plane zeros, the control facts and the pulse, Bode and maneuver errors, each with
its pass flag judged by :func:`~flexwing.validation.checks.within` against the config's
``validation`` maxima.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

import numpy as np

from ..lti import rhp_zeros
from .checks import within

__all__ = ["summary_table"]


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

    Each pass flag is :func:`~flexwing.validation.checks.within` its maximum (an error equal to
    it passes): ``pulse_ok`` (``pulse_error_max``), ``bode_ok`` (``bode_magnitude_rel_max`` and
    ``bode_phase_deg_max``) and ``maneuver_<name>_ok`` (``maneuver_error_max``).

    Parameters
    ----------
    rows : sequence of mapping
        One entry per (Mach, alpha0, input), as above.
    thresholds : mapping
        The config's ``validation`` block.

    Returns
    -------
    pandas.DataFrame
        rom_summary.csv's table, one row per entry of ``rows``.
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
        rec["pulse_ok"] = within(rec["pulse_error"], thresholds["pulse_error_max"])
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
            within(rec["bode_mag_err_max"], thresholds["bode_magnitude_rel_max"])
            and within(rec["bode_phase_err_deg_max"], thresholds["bode_phase_deg_max"])
        )
        for name, comp in (r.get("maneuvers") or {}).items():
            rec[f"maneuver_{name}_error"] = float(comp.attrs["error"])
            rec[f"maneuver_{name}_ok"] = within(
                rec[f"maneuver_{name}_error"], thresholds["maneuver_error_max"]
            )
        records.append(rec)
    return pd.DataFrame.from_records(records)
