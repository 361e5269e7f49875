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


def record_least_squares(monkeypatch, module) -> list:
    """The OptimizeResult of every scipy.optimize.least_squares call made through ``module``."""
    results, real = [], module.least_squares

    def recorded(*args, **kwargs):
        results.append(real(*args, **kwargs))
        return results[-1]

    monkeypatch.setattr(module, "least_squares", recorded)
    return results


def gust_fit_tols(fits, t, v, cl) -> tuple[float, float, float]:
    """Bounds of flexwing.sysid.gust.identify_gust's result on an exact record (t, v, cl), from
    its optimiser's own results ``fits`` (record_least_squares): every start converged (status
    > 0: a termination test met, not max_nfev), and (tol_x, tol_c, tol_misfit) of the best: on
    the log rates x the Gauss-Newton distance to the minimiser, ||g|| / s_min(J)^2, plus the
    data's rounding through J, m eps ||cl|| / s_min(J); on c = gain a (linear in the lags X)
    cond(X) tol_x relative to ||c||; on the nrmse s_max(J) tol_x / ||cl|| + m eps."""
    from flexwing.sysid.gust import _lags

    assert fits and all(r.status > 0 for r in fits), [r.message for r in fits]
    best = min(fits, key=lambda r: r.cost)
    s = np.linalg.svd(best.jac, compute_uv=False)
    m, ncl = best.jac.shape[0], np.linalg.norm(cl)
    tol_x = np.linalg.norm(best.grad) / s[-1] ** 2 + m * EPS * ncl / s[-1]
    tol_c = np.linalg.cond(_lags(np.asarray(t, float), np.asarray(v, float), np.exp(best.x)))
    return float(tol_x), float(tol_c * tol_x), float(s[0] * tol_x / ncl + m * EPS)
