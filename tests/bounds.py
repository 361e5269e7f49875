"""Round-off bounds that tests state their tolerances with: machine epsilon times a condition
number, absolute against the largest value where the round-off is absolute."""

from __future__ import annotations

import numpy as np

EPS = np.finfo(float).eps


def _law_basis(x, powers, scale):
    return np.power.outer(np.atleast_1d(np.asarray(x, float)) / scale, np.asarray(powers, float))


def lstsq_tol(x, values, powers, at, scale=None) -> float:
    """Bound on the error of the law sum_i c_i x^p_i fitted by least squares to exact ``values``
    at ``x`` and evaluated at ``at`` (one point or several: the largest), computed in x / scale
    as validation.least_squares_law does (scale: max |x|): n eps cond(M) ||c|| ||g(at)|| (the
    coefficients' backward error through the basis M, then the law at ``at``), plus one
    rounding of the largest value."""
    x, v = np.asarray(x, float), np.asarray(values, float)
    scale = np.abs(x).max() if scale is None else scale
    M = _law_basis(x, powers, scale)
    c = np.linalg.lstsq(M, v, rcond=None)[0]
    g = _law_basis(at, powers, scale)
    fit = x.size * EPS * np.linalg.cond(M) * np.linalg.norm(c) * np.linalg.norm(g, axis=1).max()
    return float(fit + EPS * np.abs(v).max())


def lstsq_coef_tol(x, values, powers) -> np.ndarray:
    """Bound on each coefficient c_i (in units of x) of that fit: n eps cond(M) ||c_scaled||
    divided by scale^p_i."""
    x, v, p = np.asarray(x, float), np.asarray(values, float), np.asarray(powers, float)
    scale = np.abs(x).max()
    M = _law_basis(x, p, scale)
    c = np.linalg.lstsq(M, v, rcond=None)[0]
    return x.size * EPS * np.linalg.cond(M) * np.linalg.norm(c) / scale**p


def holdout_tol(x, values, powers, target) -> float:
    """Bound on least_squares_law's holdout error on exact data: the law fitted without the
    point nearest ``target`` and evaluated there (the scale stays max |x| of all points)."""
    x, v = np.asarray(x, float), np.asarray(values, float)
    near = int(np.argmin(np.abs(x - target)))
    rest = np.arange(x.size) != near
    return lstsq_tol(x[rest], v[rest], powers, x[near], scale=np.abs(x).max()) + EPS * abs(v[near])


def stderr_factor(x, powers, at) -> float:
    """sqrt(g^T (M^T M)^-1 g): least_squares_law's prediction stderr per unit misfit sigma."""
    x = np.asarray(x, float)
    scale = np.abs(x).max()
    M, g = _law_basis(x, powers, scale), _law_basis(at, powers, scale)[0]
    return float(np.sqrt(g @ np.linalg.solve(M.T @ M, g)))
