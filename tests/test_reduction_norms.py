"""flexwing.reduction's order table against norms computed independently of it: the Hankel
singular values of python-control (slycot's Gramians) and the H-infinity norm of the error
system G - G_r (control.linfnorm, slycot's ab13dd), for a known stable system (synthetic, not
DNS)."""

from __future__ import annotations

import control
import numpy as np
import pytest
import scipy.linalg as sla
from conftest import response_dataset
from test_reduction import _random_stable

from flexwing.maneuvers import LinearRamp
from flexwing.model import PulseModel
from flexwing.reduction import reduce_model, reduction_table

LINF_TOL = 1e-10  # control.linfnorm's relative tolerance on the norm (its default)


def hsv_roundoff(A, B, C) -> float:
    """The worst-case round-off of a computed Hankel singular value: sqrt(eps ||Wc|| ||Wo||)
    kappa(V), V the eigenvectors of A (see below)."""
    Wc = sla.solve_continuous_lyapunov(A, -B @ B.T)
    Wo = sla.solve_continuous_lyapunov(A.T, -C.T @ C)
    kappa_v = np.linalg.cond(np.linalg.eig(A)[1])
    gramians = np.linalg.norm(Wc, 2) * np.linalg.norm(Wo, 2)
    return float(np.sqrt(np.finfo(float).eps * gramians) * kappa_v)


def test_reduction_table_errors_against_independent_norms():
    """Each order's hsv_discarded_sum is the sum of python-control's Hankel singular values
    beyond it, and the H-infinity error of the reduced model lies between Glover's bounds,
    sigma_{r+1} <= ||G - G_r||_inf <= 2 sum_{i>r} sigma_i; at the full order (the table's
    0.0) the saved balanced realisation is G to round-off.

    Bounds: each HSV is the square root of an eigenvalue of Wc Wo, whose round-off is about
    eps kappa(V)^2 ||Wc|| ||Wo|| (V the eigenvectors of A, which set the Lyapunov solves'
    conditioning), so an HSV is known to d = sqrt(eps ||Wc|| ||Wo||) kappa(V) in the worst case
    (the square root of that eigenvalue error); linfnorm to LINF_TOL relative. The balanced
    realisation is a similarity T of G: its round-off is n eps kappa(T) ||G||_inf, with
    kappa(T)^2 <= kappa(Wc) sigma_1 / sigma_n (Wc = T Sigma T^T)."""
    A, B, C = _random_stable()
    n = A.shape[0]
    eps = np.finfo(float).eps
    G = control.ss(A, B, C, 0.0)
    hsv = np.sort(control.hsvd(G))[::-1]
    Wc = sla.solve_continuous_lyapunov(A, -B @ B.T)
    d = hsv_roundoff(A, B, C)
    assert d < 0.1 * hsv[-1]  # the bounds below resolve the smallest HSV
    model = PulseModel(A=A, B=B, C=C, C_W=1.0, C_Wdot=0.5, C_Wddot=0.0, hsv=hsv, order=n,
                       order_reason="test", diagnostics={}, input="mode1", mach=0.2)  # fmt: skip
    t = np.linspace(0.0, 40.0, 4001)
    ds = response_dataset(model, t, {"mode1": LinearRamp(w_max=1e-3, a=50.0, t1=0.1, t2=0.3)})
    table = reduction_table(model, ds).set_index("order")
    assert list(table.index) == list(range(1, n + 1))
    for r in range(1, n + 1):
        discarded = hsv[r:].sum()
        assert table.loc[r, "hsv_discarded_sum"] == pytest.approx(discarded, abs=(n - r) * d)
        red = reduce_model(model, r)
        err = control.linfnorm(G - control.ss(red.A, red.B, red.C, 0.0))[0]
        if r < n:
            assert hsv[r] - d <= err * (1 + LINF_TOL), r
            assert err <= (2 * discarded + 2 * (n - r) * d) * (1 + LINF_TOL), r
        else:
            kappa_t = np.sqrt(np.linalg.cond(Wc) * hsv[0] / hsv[-1])
            assert err <= n * eps * kappa_t * control.linfnorm(G)[0], (err, kappa_t)
