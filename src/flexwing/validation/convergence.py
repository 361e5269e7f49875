"""Convergence studies: observed order, Richardson extrapolation and the fitted error laws.

- :func:`grid_convergence`: observed order, Richardson extrapolation and grid convergence index
  (Roache) of a quantity from its three finest grids;
- :func:`least_squares_law`: a law f(x) = sum_i c_i x^p_i fitted over every point and taken to
  a target, with a holdout of the point nearest it;
- :func:`mixed_order_extrapolation`: that law with the powers 0, 1, 2 in the grid spacing
  (Eca & Hoekstra's first- plus second-order error form).

Plain numbers in, plain dicts out: no DNS dataset and no model (the steady study,
:mod:`flexwing.steady`, builds on these alone).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from scipy.optimize import brentq

__all__ = ["grid_convergence", "least_squares_law", "mixed_order_extrapolation"]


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

    Parameters
    ----------
    values : sequence of float
        The quantity on each grid.
    h : sequence of float
        Each grid's representative spacing, at least three, the three smallest distinct.
    safety : float
        The GCI's factor of safety (1.25 for three grids, Roache).

    Returns
    -------
    dict
        ``h``, ``values``, ``r21``, ``r32`` (refinement ratios), ``order``, ``extrapolated``,
        ``gci_fine``, ``monotone`` and ``rel_error`` (one per grid).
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

    Parameters
    ----------
    x : sequence of float
        The points (grid spacing, thickness).
    values : sequence of float
        The value at each point.
    powers : sequence of float
        The law's powers p_i, >= 0 (fractional ones need x >= 0).
    x_target : float
        Where the law is evaluated.

    Returns
    -------
    dict
        ``prediction``, ``prediction_stderr``, ``coefficients``, ``sigma``,
        ``holdout_error`` and ``holdout_x``.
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

    Parameters
    ----------
    values : sequence of float
        The quantity on each grid.
    h : sequence of float
        Each grid's spacing, at least three, in any order.
    safety : float
        The factor of safety of ``gci_fine``.

    Returns
    -------
    dict
        ``h``, ``values``, ``extrapolated``, ``extrapolated_stderr``, ``a``, ``b``, ``sigma``,
        ``holdout_error``, ``gci_fine`` and ``rel_error`` (one per grid).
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
