"""First-order BDIM (Weymouth & Yue 2011): the kernel's first moment and the blend.

References: mu0 and mu1 are the zeroth and first moments of the cosine kernel
K(s) = (1 + cos(pi s / eps)) / (2 eps) over the fluid side of a planar surface, computed here by
quadrature; for a velocity linear across the surface the smoothed field is then exactly
mu0 F + mu1 dF/dn, so the first-order blend must reproduce the convolution to round-off.
"""

import warnings

import numpy as np
import pytest
from scipy.integrate import IntegrationWarning, quad

from flexwing.dns.bdim import PlateBody, mu0_kernel, mu1_kernel
from flexwing.dns.gas import Gas
from flexwing.dns.grid import plate_grid
from flexwing.dns.solver import Solver

EPS = 0.04


def _kernel(s):
    return (1.0 + np.cos(np.pi * s / EPS)) / (2.0 * EPS)


@pytest.mark.parametrize("r", [-1.0, -0.7, -0.3, 0.0, 0.25, 0.6, 0.95, 1.0])
def test_moments_equal_quadrature_of_the_kernel(r):
    """A node at signed distance d sees fluid at offsets s > -d along the normal."""
    d = r * EPS
    epsabs = 1e-13  # asked of quad (not its default 1.5e-8); an IntegrationWarning fails the test
    with warnings.catch_warnings():
        warnings.simplefilter("error", IntegrationWarning)
        m0 = quad(_kernel, -d, EPS, epsabs=epsabs, epsrel=0.0)[0]
        m1 = quad(lambda s: s * _kernel(s), -d, EPS, epsabs=epsabs, epsrel=0.0)[0]
    # bound: quad's epsabs plus the closed forms' round-off, a few eps of their O(1) terms
    tol = epsabs + 10 * np.finfo(float).eps
    assert mu0_kernel(np.array(d), EPS) == pytest.approx(m0, abs=tol)
    assert mu1_kernel(np.array(d), EPS) == pytest.approx(m1, abs=tol)


def test_first_moment_on_the_surface_and_outside_the_band():
    assert mu1_kernel(np.array(0.0), EPS) == pytest.approx(EPS * (0.25 - 1.0 / np.pi**2), 1e-14)
    assert mu1_kernel(np.array([-2 * EPS, -EPS, EPS, 3 * EPS]), EPS) == pytest.approx(0, abs=1e-17)


@pytest.mark.parametrize("order", [0, 1])
def test_blend_of_a_linear_shear_reproduces_the_smoothed_profile(order):
    """Plate at rest, fluid velocity u = S (y - y_w) above its upper face y_w (extended linearly
    into the body).  The smoothed true profile u = S max(y - y_w, 0) at a node of distance d is
    S (mu0 d + mu1) exactly; the first-order blend gives it to round-off, the zeroth-order one
    misses it by S mu1 (up to 0.15 S eps)."""
    g = plate_grid(extent=4.0, nx=120, ny=96, dx_min=0.02)
    body = PlateBody(thickness=0.009, eps=2 * 0.02, order=order)
    s = Solver(g, Gas(), body)
    S, yw = 0.7, body.h_eff
    X, Y = np.meshgrid(g.x, g.y, indexing="ij")
    u = S * (Y - yw)
    s.q[1] = s.q[0] * u
    q = s.q.copy()
    s.apply_body(q, 0.0)
    d = Y - yw
    band = (np.abs(X - 0.5) < 0.3) & (np.abs(d) < body.eps) & (Y > 0)
    exact = S * (mu0_kernel(d, body.eps) * d + mu1_kernel(d, body.eps))
    got = q[1] / q[0]
    assert (band & (d < 0)).sum() >= 20 and (band & (d > 0)).sum() >= 20  # both sides
    err = np.abs(got - exact)[band].max()
    if order == 1:
        assert err < 1e-12
    else:
        assert err > 0.1 * S * body.eps  # the zeroth-order error, O(eps)


class _NoCache(dict):
    """A geometry cache that keeps nothing: every body time computes its weights."""

    def __setitem__(self, key, value):
        pass


@pytest.mark.parametrize("viscous", ["explicit", "rkl2"])
def test_cached_blend_geometry_gives_the_same_steps(viscous):
    """Reference: the same steps with every blend geometry computed afresh. A ramp that ends
    mid-run (W and W_dot then constant to the bit: the cache's hits) and a sine (no hits)
    must give the same state to the bit; the rest phase must hit the cache."""
    from flexwing.maneuvers import maneuver_from_dict

    grid = plate_grid(extent=10.0, nx=48, ny=40, dx_min=0.03)
    runs = {}
    for cached in (True, False):
        inputs = {
            "mode1": maneuver_from_dict(
                {"kind": "linear_ramp", "w_max": 0.01, "a": 100.0, "t1": 0.08, "t2": 0.1}
            ),
            "mode2": maneuver_from_dict({"kind": "sinusoid", "amplitude": 0.005, "omega": 3.0}),
        }
        for still in (True, False):
            body = PlateBody(
                thickness=0.02, eps=2 * grid.dx_min, order=1,
                inputs={"mode1": inputs["mode1"]} if still else inputs,
            )  # fmt: skip
            s = Solver(grid, Gas(reynolds=100.0, mach=0.2), body, sponge_width=2.0,
                       sponge_strength=5.0, viscous=viscous, step_independent=True)  # fmt: skip
            if not cached:
                s._geo_cache = _NoCache()
            s.apply_body(s.q, 0.0)
            for _ in range(200):
                s.step(min(s.stable_dt(), 0.005))
            assert s.t > 0.5  # past the ramp: W and W_dot constant to the bit from t ~ 0.4
            runs[cached, still] = s.q.copy()
            if cached and still:
                assert s._geometry(s.t) is s._geometry(s.t + 1.0)  # at rest: one geometry
    for still in (True, False):
        np.testing.assert_array_equal(runs[True, still], runs[False, still])
