"""The models against the limits physics sets: the Mach sweep and the rigid inputs.

- :func:`mach_checks`: piston scaling of the fast lift, its acoustic delay, and the convergence
  of the slow transient and of C_W as M -> 0 (:data:`MACH_TOLERANCES`);
- :func:`rigid_checks`: plunge and pitch against translation invariance, Galilean invariance
  and Theodorsen's lift (:data:`RIGID_TOLERANCES`).

Both report :class:`~flexwing.validation.checks.Check` rows judged by
:func:`~flexwing.validation.checks.within`.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

import numpy as np
import xarray as xr

from .. import rom
from ..lti import wrap_degrees
from ..theory import theodorsen_lift
from .checks import Check, check_table

__all__ = ["MACH_TOLERANCES", "RIGID_OMEGAS", "RIGID_TOLERANCES", "mach_checks", "rigid_checks"]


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


def _mach_input_checks(label: str, runs: Mapping, tab, t_slow: float) -> list[Check]:
    """:func:`mach_checks`' rows of one input: ``runs`` Mach number -> comparison, ``tab`` its
    rows of the sweep table indexed by the same sorted Mach numbers."""
    tol = MACH_TOLERANCES
    machs = np.array(sorted(runs))
    rows = []
    if np.all(tab["piston_peak"].to_numpy() != 0.0):
        p = -np.polyfit(np.log(machs), np.log(np.abs(tab["cl_at_peak_wdot"].to_numpy())), 1)[0]
        rows.append(
            Check.judged("piston_exponent", label, p, 1.0, tol["piston_exponent"], abs(p - 1.0))
        )
    else:
        delay = []
        for M in machs:
            c = runs[M]
            t, cl = c["time"].values, c["cl_dns"].values
            fast = t <= 0.6
            delay.append((t[fast][np.argmax(np.abs(cl[fast]))] - tab.loc[M, "t_peak_wdot"]) / M)
        spread = float(np.max(delay) / np.min(delay) - 1.0)
        rows.append(
            Check.judged("acoustic_delay", label, spread, 0.0, tol["acoustic_delay_spread"])
        )
    t_end = min(float(runs[M]["time"].values[-1]) for M in machs)
    tt = np.linspace(t_slow, t_end, 2000)
    slow = [np.interp(tt, runs[M]["time"].values, runs[M]["cl_dns"].values) for M in machs]
    d = [np.linalg.norm(slow[i + 1] - slow[i]) / np.linalg.norm(slow[0]) for i in range(2)]
    rows.append(
        Check.judged("slow_transient", label, d[0] / d[1], 0.0, tol["slow_transient_ratio"])
    )
    cw = tab["C_W"].to_numpy()
    ratio = abs(cw[1] - cw[0]) / abs(cw[2] - cw[1])
    rows.append(Check.judged("quasi_steady", label, ratio, 0.6, tol["quasi_steady_ratio"]))
    c2, c0 = np.polyfit(machs**2, cw, 1)
    rows.append(Check("quasi_steady_C0", label, c0, np.nan, np.nan, bool(np.isfinite(c0))))
    rows.append(Check("quasi_steady_C2_over_C0", label, c2 / c0, 0.5, np.nan, True))
    return rows


def mach_checks(comparisons: Sequence[xr.Dataset], table, t_slow: float = 1.0):
    """The Mach sweep's checks (issue 22), one row each: ``check``, ``input``, ``value``,
    ``reference``, ``tolerance``, ``pass``. ``comparisons`` are the sweep's pulse
    :func:`~flexwing.validation.lift.lift_comparison` datasets, ``table`` its
    :func:`~flexwing.validation.sweeps.mach_sweep_table`.

    - piston_exponent (inputs with a piston lift): p of |C_L at peak W_dot| ~ M^-p, against 1;
    - acoustic_delay (inputs without one): the spread of (t_peak - t_peak_wdot) / M, the fast
      lift's arrival in units of the acoustic time c/a = M c/U, against 0;
    - slow_transient: the difference of the lift for t >= t_slow between successive Mach
      numbers (relative L2), the lowest pair over the highest, at most 1 as the slow response
      converges toward M -> 0;
    - quasi_steady: C_W's successive differences, lowest pair over highest (a finite M -> 0
      limit approached as M^2, Prandtl-Glauert-like, gives 0.6), and the fitted
      C_W = C0 + C2 M^2 in ``C0`` and ``C2_over_C0`` (Prandtl-Glauert: 0.5).

    Parameters
    ----------
    comparisons : sequence of xarray.Dataset
        The pulse comparisons (``cl_dns``, attribute ``mach``), one input each; inputs with
        fewer than three Mach numbers are left out.
    table : pandas.DataFrame
        The sweep's table (``mach``, ``input``, ``piston_peak``, ``cl_at_peak_wdot``,
        ``t_peak_wdot``, ``C_W``).
    t_slow : float
        Where the slow transient starts.

    Returns
    -------
    pandas.DataFrame
        A check table (:func:`~flexwing.validation.checks.check_table`), inputs sorted.
    """
    by = {}
    for comp in comparisons:
        by.setdefault(str(comp["input"].values[0]), {})[float(comp.attrs["mach"])] = comp
    rows = []
    for label, runs in sorted(by.items()):
        machs = np.array(sorted(runs))
        if machs.size < 3:
            continue
        tab = table[table["input"] == label].set_index("mach").loc[machs]
        rows += _mach_input_checks(label, runs, tab, t_slow)
    return check_table(rows)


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

    Parameters
    ----------
    models : mapping
        ``plunge`` and/or ``pitch`` -> model (``C_W``, ``C_Wdot``, a frequency response).
    pitch_axis : float
        The pitch axis, chords from the leading edge.
    omega : array-like
        The frequencies of the Theodorsen checks.
    drag : float
        The base flow's C_D at zero incidence.

    Returns
    -------
    pandas.DataFrame
        A check table (:func:`~flexwing.validation.checks.check_table`).
    """
    tol, rows = RIGID_TOLERANCES, []
    omega = np.asarray(omega, dtype=float)
    if "plunge" in models:
        m = models["plunge"]
        v = abs(m.C_W) / abs(m.C_Wdot)
        rows.append(Check.judged("plunge_translation", "plunge", v, 0.0, tol["plunge_translation"]))
    if "plunge" in models and "pitch" in models:
        v = models["plunge"].C_Wdot / -(models["pitch"].C_W + drag)
        t = tol["incidence_equivalence"]
        rows.append(Check.judged("incidence_equivalence", "plunge/pitch", v, 1.0, t, abs(v - 1)))
    for label in ("plunge", "pitch"):
        if label not in models:
            continue
        N, T = _normalised(models[label], label, omega, pitch_axis)
        mag = float(np.max(np.abs(np.abs(N) / np.abs(T) - 1.0)))
        ph = float(np.max(np.abs(wrap_degrees(np.angle(N / T, deg=True)))))
        rows += [
            Check.judged("theodorsen_magnitude", label, mag, 0.0, tol["theodorsen_magnitude"]),
            Check.judged("theodorsen_phase_deg", label, ph, 0.0, tol["theodorsen_phase_deg"]),
        ]
    return check_table(rows)
