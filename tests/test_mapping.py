"""The mapped frame (`dns.mapping`, body frame "mapped"): its metric and its kernels.

The mapped frame's right-hand side at a node (xi, eta) is the Navier-Stokes right-hand side of
the physical field at (x, y) = (xi, eta + r(xi)), plus r_t q_eta. The manufactured test below
samples a smooth analytic field on the mapped grid and checks the kernels' right-hand side
against the exact one, formed from the field's analytic derivatives (second-order jets), at
two resolutions: the error must fall as h^4 (the stencils' order).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from flexwing.dns import kernels as K
from flexwing.dns.bdim import PlateBody
from flexwing.dns.mapping import TAPER

GAMMA, R, MU, KAPPA = 1.4, 17.857, 0.01, 0.02  # a gas at M = 0.2, Re = 100 (any values do)


class Jet:
    """A value with its gradient (2,) and Hessian (2, 2) in (x, y): exact product and quotient
    rules, so that derived fields (fluxes, T = p / (rho R)) carry exact derivatives."""

    def __init__(self, v, g, h):
        self.v, self.g, self.h = v, g, h

    def __add__(self, o):
        o = _jet(o, self.v)
        return Jet(self.v + o.v, self.g + o.g, self.h + o.h)

    __radd__ = __add__

    def __neg__(self):
        return Jet(-self.v, -self.g, -self.h)

    def __sub__(self, o):
        return self + (-_jet(o, self.v))

    def __rsub__(self, o):
        return _jet(o, self.v) - self

    def __mul__(self, o):
        o = _jet(o, self.v)
        gg = self.g[:, None] * o.g[None, :]
        return Jet(
            self.v * o.v,
            self.g * o.v + self.v * o.g,
            self.h * o.v + gg + np.swapaxes(gg, 0, 1) + self.v * o.h,
        )

    __rmul__ = __mul__

    def inv(self):
        v = self.v
        gg = self.g[:, None] * self.g[None, :]
        return Jet(1.0 / v, -self.g / v**2, 2.0 * gg / v**3 - self.h / v**2)

    def __truediv__(self, o):
        return self * _jet(o, self.v).inv()


def _jet(o, like):
    if isinstance(o, Jet):
        return o
    z = np.zeros_like(like)
    return Jet(o + z, np.zeros((2,) + np.shape(like)), np.zeros((2, 2) + np.shape(like)))


def _wave(x, y, mean, amp, a, b, c):
    """mean + amp sin(a x + b y + c) as a Jet."""
    s, co = np.sin(a * x + b * y + c), np.cos(a * x + b * y + c)
    k = np.array([a, b], dtype=float)
    g = amp * co[None] * k[:, None, None]
    h = -amp * s[None, None] * (k[:, None] * k[None, :])[:, :, None, None]
    return Jet(mean + amp * s, g, h)


def _field(x, y):
    rho = _wave(x, y, 1.0, 0.05, 1.3, 2.1, 0.3)
    u = _wave(x, y, 0.6, 0.2, 2.0, -1.1, 0.5)
    v = _wave(x, y, 0.05, 0.15, 0.7, 1.9, -0.4)
    p = _wave(x, y, 1.0 / (GAMMA * 0.2**2), 0.8, -1.2, 1.6, 1.1)
    return rho, u, v, p


def _exact(x, y):
    """(q, dq/dt, q_y) of the analytic field at the points (x, y): the compressible Navier-Stokes
    right-hand side with constant mu, kappa (the kernels' equations, `reference.rhs_numpy`)."""
    rho, u, v, p = _field(x, y)
    E = p / (GAMMA - 1.0) + 0.5 * rho * (u * u + v * v)
    T = p / (rho * R)
    q = [rho, rho * u, rho * v, E]
    F = [rho * u, rho * u * u + p, rho * u * v, (E + p) * u]
    G = [rho * v, rho * u * v, rho * v * v + p, (E + p) * v]
    ux, uy = u.g
    vx, vy = v.g
    uxx, uxy, uyy = u.h[0, 0], u.h[0, 1], u.h[1, 1]
    vxx, vxy, vyy = v.h[0, 0], v.h[0, 1], v.h[1, 1]
    div_tx = MU * (4 / 3 * uxx + uyy + 1 / 3 * vxy)
    div_ty = MU * (vxx + 4 / 3 * vyy + 1 / 3 * uxy)
    txx, tyy, txy = MU * (4 / 3 * ux - 2 / 3 * vy), MU * (4 / 3 * vy - 2 / 3 * ux), MU * (uy + vx)
    phi = txx * ux + txy * (uy + vx) + tyy * vy
    heat = KAPPA * (T.h[0, 0] + T.h[1, 1])
    visc = [0.0, div_tx, div_ty, u.v * div_tx + v.v * div_ty + phi + heat]
    rhs = [-F[m].g[0] - G[m].g[1] + visc[m] for m in range(4)]
    return np.stack([c.v for c in q]), np.stack(rhs), np.stack([c.g[1] for c in q])


def _mapped_rhs(h, mapping, with_rate):
    """The kernels' right-hand side on a uniform grid of spacing h over the mapped region, and
    the exact one at the mapped points (interior nodes 2..n-3)."""
    xi = np.arange(-0.6, 1.6 + 0.5 * h, h)
    eta = np.arange(-0.3, 0.3 + 0.5 * h, h)
    r, rx, rxx, rt = mapping(xi)
    if not with_rate:
        rt = np.zeros_like(rt)
    X, Y = xi[:, None] + 0 * eta[None, :], eta[None, :] + r[:, None]
    q, rhs_exact, q_y = _exact(X, Y)
    rhs_exact = rhs_exact + rt[None, :, None] * q_y  # d/dtau at fixed (xi, eta)
    q = np.ascontiguousarray(q)
    nx, ny = xi.size, eta.size
    ix, iy = np.full(nx, 1.0 / h), np.full(ny, 1.0 / h)
    sx, sy = np.zeros(nx), np.zeros(ny)
    zero = np.zeros(nx)
    prim, dy, out = np.empty_like(q), np.zeros((3, nx, ny)), np.zeros_like(q)
    K.primitives_dy(q, prim, dy, GAMMA - 1.0, R, iy)
    K.rhs_stage(q, prim, dy, out, out, out, ix, iy, sx, sy, zero, np.zeros(ny),
                np.zeros(4), MU, KAPPA, 0.0, 0.0, K.RHS_ONLY, None, None, rx, rxx)  # fmt: skip
    K.mapping_source(out, out, q, prim, iy, rx, rt, 0, nx, 0.0, 0.0, K.RHS_ONLY)
    s = (slice(None), slice(2, nx - 2), slice(2, ny - 2))
    return out[s], rhs_exact[s]


def _plate_mapping(w=0.05, alpha=0.04, rates=(0.3, 0.2)):
    inputs = {"mode1": lambda t: (w, rates[0], 0.0), "mode2": lambda t: (-0.5 * w, 0.1, 0.0),
              "pitch": lambda t: (alpha, rates[1], 0.0)}  # fmt: skip
    body = PlateBody(thickness=0.009, eps=0.01, inputs=inputs, frame="mapped")
    kin = body.kinematics(0.0)
    return lambda x: body.mapping(kin, x)


@pytest.mark.parametrize("with_rate", [False, True])
def test_mapped_kernels_give_the_navier_stokes_right_hand_side_at_fourth_order(with_rate):
    """The mapped right-hand side against the exact one of a smooth field (all four equations,
    a mapping of modes 1, 2 and pitch, W = 0.05 so that the metric terms are 5-15 % of the
    Cartesian ones): the largest error relative to the right-hand side's scale falls by more
    than 2^3 x 1.25 = 10 when h halves, and is below 1e-4 on the finer grid, i.e. below 1e-3 of
    the metric terms themselves (the requirement: the mapping's terms right to 0.1 % at a
    resolution of 30 nodes per chord, which a wrong coefficient in any of them fails). The bound is
    third order, not the stencils' fourth: the worst node is where the taper ends, whose fifth
    derivative jumps there, and the second-derivative stencil across that jump errs by
    O(h^3) (measured ratios 14.6 and 12.3 from h = 0.02 to 0.005). Seen failing with the
    m_x u_y term dropped (ratio 2: an O(1) error) and with the mapping left out
    (`test_mapped_metric_terms_are_needed`)."""
    mapping = _plate_mapping()
    errors = []
    for h in (0.02, 0.01):
        got, exact = _mapped_rhs(h, mapping, with_rate)
        scale = np.abs(exact).max(axis=(1, 2), keepdims=True)
        errors.append(float(np.max(np.abs(got - exact) / scale)))
    assert errors[1] < 1e-4, errors
    assert errors[0] / errors[1] > 10.0, errors


def test_mapped_metric_terms_are_needed():
    """The same samples with the metric left out of the kernels (the Cartesian right-hand side
    of the mapped samples) miss the exact right-hand side by far more than the test's bound:
    the metric terms are what the test above measures."""
    mapping = _plate_mapping()

    def samples_only(x):
        r, rx, rxx, rt = mapping(x)
        return r, 0.0 * rx, 0.0 * rxx, 0.0 * rt

    got, exact = _mapped_rhs(0.01, samples_only, False)
    scale = np.abs(exact).max(axis=(1, 2), keepdims=True)
    assert float(np.max(np.abs(got - exact) / scale)) > 1e-2


def test_mapping_is_the_mean_line_less_its_mean_and_smooth_at_the_edges():
    """On the chord r is the mean line's vertical position less its chord-mean H (the frame's),
    to round-off; r, r_x, r_xx are continuous at the edges (one-sided limits agree to the
    sampling step's O(delta) change) and vanish beyond TAPER; r_x, r_xx, r_t agree with
    fourth-order differences of r in x and t."""
    w, a = 0.03, 0.02
    inputs = {
        "mode1": lambda t: (w * (1 + t), w, 0.0),
        "mode3": lambda t: (-0.5 * w, 0.0, 0.0),
        "pitch": lambda t: (a * (1 + 2 * t), 2 * a, 0.0),
    }
    body = PlateBody(thickness=0.009, eps=0.01, inputs=inputs, frame="mapped")
    kin = body.kinematics(0.0)
    x = np.linspace(0.0, 1.0, 2001)
    r, rx, rxx, rt = body.mapping(kin, x)
    ca, sa = math.cos(a), math.sin(a)
    y = -(x - body.pitch_axis) * sa + ca * (w * np.sin(np.pi * x) - 0.5 * w * np.sin(3 * np.pi * x))
    H = body.frame_motion(kin)[0]
    # the same sums in another order: round-off of the largest term, |W| (k pi)^0 ~ 0.1
    assert np.allclose(r, y - H, rtol=0.0, atol=8 * np.finfo(float).eps)
    # zero chord-mean, to the trapezoid's error ds^2 / 12 max|r''| plus the sum's round-off
    ds = x[1] - x[0]
    bound = ds**2 / 12 * np.max(np.abs(rxx)) + x.size * np.finfo(float).eps * np.max(np.abs(r))
    assert abs(np.trapezoid(r, x)) <= bound
    for edge in (0.0, 1.0):
        # r, r_x, r_xx continuous: their step across the edge (nodes 2e-9 apart) is no larger
        # than a smooth step of the same length just inside (10x, for the slope's variation)
        # plus round-off; a jump, as a C1 taper's in r_xx, is orders above it
        across = body.mapping(kin, np.array([edge - 1e-9, edge + 1e-9]))[:3]
        inside = body.mapping(kin, np.array([0.5, 0.5 + 2e-9]) + (edge - 0.5) * (1 - 4e-9))[:3]
        for f, g in zip(across, inside, strict=True):
            tol = 10 * abs(g[1] - g[0]) + 16 * np.finfo(float).eps * (1 + abs(f[0]))
            assert abs(f[0] - f[1]) <= tol, (edge, f, g)
    far = body.mapping(kin, np.array([-TAPER - 1e-12, 1.0 + TAPER + 1e-12, -3.0, 5.0]))
    for f in far:
        assert np.all(f == 0.0)
    xs = np.linspace(-0.3, 1.3, 321)
    eps = np.finfo(float).eps

    def d4(f, h):  # fourth-order central difference of f(offset) with step h
        v = [f(m * h) for m in (-2, -1, 1, 2)]
        return (v[0] - 8 * v[1] + 8 * v[2] - v[3]) / (12 * h)

    def check(f, exact, h):
        # bound: the difference between steps h and 2 h (16x the O(h^4) error at h; the taper's
        # jumps of higher derivatives make it O(h^3) near the edges, still inside this) plus the
        # quotient's round-off, 30 eps max|f| / h
        fine, coarse = d4(f, h), d4(f, 2 * h)
        scale = max(np.max(np.abs(f(m * h))) for m in (-2, 2))
        tol = np.abs(fine - coarse) + 30 * eps * scale / h
        assert np.all(np.abs(fine - exact) <= tol)

    _, rx, rxx, rt = body.mapping(kin, xs)
    check(lambda o: body.mapping(kin, xs + o)[0], rx, 1e-3)
    check(lambda o: body.mapping(kin, xs + o)[1], rxx, 1e-3)
    check(lambda o: body.mapping(body.kinematics(o), xs)[0], rt, 1e-3)


def test_mapped_frame_places_the_flat_plate_with_the_mapping_rate():
    """The geometry on the grid is the flat plate at rest whatever the deflection, and its
    velocity is the mapping's rate r_t (the body moves with the mapped grid lines)."""
    inputs = {"mode1": lambda t: (0.01, 0.3, 0.0), "pitch": lambda t: (0.02, 0.1, 0.0),
              "plunge": lambda t: (0.004, -0.2, 0.0)}  # fmt: skip
    body = PlateBody(thickness=0.009, eps=0.01, inputs=inputs, frame="mapped")
    flat = PlateBody(thickness=0.009, eps=0.01)
    X, Y = np.meshgrid(np.linspace(-0.1, 1.1, 61), np.linspace(-0.05, 0.05, 21), indexing="ij")
    d, ub, vb = body.sample(X, Y, 0.0)
    d0, _, _ = flat.sample(X, Y, 0.0)
    assert np.array_equal(d, d0)
    inside = (X > 0) & (X < 1)
    rt = body.mapping(body.kinematics(0.0), X[:, 0])[3]
    # the same rates summed in another order: a few eps of the largest rate (0.3)
    eps = np.finfo(float).eps
    assert np.allclose(vb[inside], np.broadcast_to(rt[:, None], X.shape)[inside], atol=8 * eps)
    # the horizontal velocity is pitch's rotation about the axis, alpha_dot cos(alpha) y
    assert np.allclose(ub, 0.1 * math.cos(0.02) * Y, rtol=4 * eps, atol=0.0)
    geo = body.params(body.kinematics(0.0))  # the packed geometry: the same placement
    assert geo[4] == 0.0 and geo[6] == 0.0 and geo[10] == 0.0
