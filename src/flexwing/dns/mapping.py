"""The mean-line mapping of the `mapped` frame: grid columns sheared with the plate's deflection.

In the `mapped` frame (`bdim.PlateBody`, frame "mapped") the solver's coordinates are
    xi = x,   eta = y - H(t) - r(x, t),   tau = t,
H the translating frame's chord-mean displacement (`PlateBody.frame_motion`) and r the rest of
the mean line's vertical position, zero in the chord-mean. The plate then sits still on the
grid at eta = 0, flat, whatever its deflection: no part of the body ever moves across a cell,
so nothing of the lift can depend on where the surfaces sit between nodes. The deflection acts
through the metric instead. With m = r_x (the slope) the derivatives are
    d/dx = d/dxi - m d/deta,   d/dy = d/deta,   d/dt|_(x,y) = d/dtau - r_t d/deta,
the Jacobian is 1, and the conservation law q_t + F_x + G_y = 0 becomes
    q_tau + F_xi + (G - m F - r_t q)_eta = 0,
i.e. the Cartesian right-hand side plus m (F)_eta + r_t (q)_eta (m and r_t do not depend on
eta), with the viscous stresses formed from the mapped derivatives (`kernels`). Velocities stay
the lab's (less the frame's H'), and the mapping is exact: no term is linearised.

On the chord 0 <= x <= c, r is the mean line less H. Beyond the edges it is continued with its
Taylor polynomial of degree `TAYLOR_ORDER` and tapered to zero over `TAPER` chords by a
smoothstep b whose first four derivatives vanish at both ends: r is C^3 at the plate's edges
and C^4 where the taper ends. The solver's stencils difference the mapped fields across these
points: a jump in the second derivative of r would leave an O(1) error in the second
derivatives of the flow there, a jump in the third an O(h) one, in the fourth an O(h^2) one
(measured in `tests/test_mapping.py`).
The mapping is zero outside [-TAPER, c + TAPER], so the momentum-balance boxes (`forces`) only
see it on their top and bottom faces.
"""

from __future__ import annotations

import math

import numpy as np

TAPER = 0.4
"""Length (chords) over which the mapping decays to zero beyond each edge."""

TAYLOR_ORDER = 3
"""Degree of the Taylor polynomial that continues r beyond the edges: r is C^3 there."""

# b(t) = 1 - S(t), S the smoothstep of order 4: t^5 (126 - 420 t + 540 t^2 - 315 t^3 + 70 t^4),
# whose first four derivatives vanish at t = 0 and t = 1
_TAPER_POLY = np.polynomial.Polynomial([1, 0, 0, 0, 0, -126, 420, -540, 315, -70])
_TAPER_D = [_TAPER_POLY.deriv(n) for n in range(3)]


def _smoothstep(t):
    """(b, b', b'') of the taper b on [0, 1] (b(0) = 1, b(1) = 0, the first four derivatives
    zero at both ends), 0 beyond."""
    inside = t < 1.0
    tt = np.where(inside, t, 1.0)
    return tuple(np.where(inside, d(tt), 0.0) for d in _TAPER_D)


def _continued(taylor, s, taper):
    """(value, d/dx, d^2/dx^2) of P(s) b(|s| / taper) at signed distance s beyond an edge
    (s > 0 downstream, s < 0 upstream), P(s) = sum_n taylor[n] s^n / n! the Taylor polynomial
    of the chord's r at the edge."""
    b, db, ddb = _smoothstep(np.abs(s) / taper)
    dt = np.sign(s) / taper  # dt/dx
    fact = [math.factorial(n) for n in range(len(taylor))]
    poly = sum(c * s**n / fact[n] for n, c in enumerate(taylor))
    dpoly = sum(c * s ** (n - 1) / fact[n - 1] for n, c in enumerate(taylor) if n >= 1)
    ddpoly = sum(c * s ** (n - 2) / fact[n - 2] for n, c in enumerate(taylor) if n >= 2)
    val = poly * b
    d1 = dpoly * b + poly * db * dt
    d2 = ddpoly * b + 2.0 * dpoly * db * dt + poly * ddb * dt * dt
    return val, d1, d2


def _shape_derivatives(kind, k, x, chord, n):
    """A term's chord shape and its first n x-derivatives at x (`MappingBasis`)."""
    if kind == "linear":
        return ([x - 0.5 * chord, np.ones_like(x)] + [np.zeros_like(x)] * n)[: n + 1]
    kp = k * math.pi / chord
    mk = (1.0 - math.cos(k * math.pi)) / (k * math.pi)
    # d^d/dx^d sin(kp x) = kp^d sin(kp x + d pi / 2)
    return [
        kp**d * np.sin(kp * x + 0.5 * d * math.pi) - (mk if d == 0 else 0.0) for d in range(n + 1)
    ]


def _term_basis(kind, k, x, chord, taper):
    """(shape, slope, curvature) of one term on the nodes x, with the continuation beyond the
    edges (`MappingBasis`): the mapping is a sum of these with time-dependent weights."""
    out = [np.zeros_like(x) for _ in range(3)]
    inside = (x >= 0.0) & (x <= chord)
    for n, f in enumerate(_shape_derivatives(kind, k, x[inside], chord, 2)):
        out[n][inside] = f
    for edge, beyond in ((0.0, x < 0.0), (chord, x > chord)):
        if beyond.any():
            at = _shape_derivatives(kind, k, np.array([edge]), chord, TAYLOR_ORDER)
            cont = _continued([float(f[0]) for f in at], x[beyond] - edge, taper)
            for n, f in enumerate(cont):
                out[n][beyond] = f
    return np.stack(out)


class MappingBasis:
    """The terms' shapes, slopes and curvatures on fixed nodes x, formed once (`_term_basis`):
    r, r_x, r_xx and r_t of any instant are then their sums with the terms' weights a and rates
    a_dot, a few vector operations instead of the shapes' evaluation. `terms` is a list of
    (kind, k): kind "linear" for the shape x - c/2, kind "sine" for sin(k pi x / c) - m_k, m_k
    its chord-mean."""

    def __init__(self, x, chord, terms, taper=None):
        taper = TAPER if taper is None else float(taper)
        x = np.asarray(x, dtype=float)
        self.terms = [(kind, k) for kind, k in terms]
        self.basis = np.stack([_term_basis(kind, k, x, chord, taper) for kind, k in self.terms])

    def __call__(self, a, a_dot):
        """(r, r_x, r_xx, r_t) for the weights a and rates a_dot of the terms."""
        a = np.asarray(a, dtype=float)
        shape, slope, curv = np.tensordot(a, self.basis, axes=(0, 0))
        return shape, slope, curv, np.asarray(a_dot, dtype=float) @ self.basis[:, 0]
