"""A vertical gust against the plunge model: the two lifts and inviscid theory's ratio of them.

:func:`gust_plunge_equivalence` predicts a gust's lift from the plunge model driven by the
same relative normal velocity at mid-chord, plainly and Sears-corrected
(:func:`sears_equivalent_rate`); its acceptance is :data:`GUST_PLUNGE_NRMSE`.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
from scipy.integrate import cumulative_trapezoid

from .. import rom
from ..theory import gust_over_plunge, sears, theodorsen_lift

__all__ = ["GUST_PLUNGE_NRMSE", "gust_plunge_equivalence", "sears_equivalent_rate"]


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
    h_dot = -F^-1[gust_over_plunge(omega) F[v_mid]].

    Parameters
    ----------
    t : array-like
        Uniformly spaced times.
    v_mid : array-like
        The gust's velocity at mid-chord at those times, zero at both ends.

    Returns
    -------
    numpy.ndarray
        The plunge rate at ``t``.
    """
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

    Parameters
    ----------
    t : array-like
        Uniformly spaced times.
    cl_gust : array-like
        The gust DNS's lift at ``t``.
    v_gust : array-like
        The gust's velocity at mid-chord at ``t``.
    plunge : PulseModel
        The plunge model (its ``C_W`` is dropped).

    Returns
    -------
    dict
        ``nrmse``, ``peak_ratio``, ``t_peak_dns``, ``t_peak_plunge``, ``theory_nrmse``,
        ``nrmse_sears``, ``peak_ratio_sears``, ``cl_plunge``, ``cl_sears``.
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
