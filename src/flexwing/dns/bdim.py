"""Boundary Data Immersion Method: bodies as signed distances, the smoothed kernel, the blend.

Weymouth & Yue (2011) write the combined fluid/body equation as the convolution
    u = mu0 * u_fluid + (1 - mu0) * u_body,
with mu0(d) the smoothed Heaviside of the signed distance d (negative inside the body),
    mu0(d) = 1/2 (1 + d/eps + sin(pi d/eps)/pi)   for |d| < eps,  0 inside, 1 outside,
and eps the kernel half-width.  In the compressible form (Schlanderer, Weymouth & Sandberg 2017)
the momentum equation is blended and continuity is solved everywhere; here the blend is applied
to the velocity after every Runge-Kutta stage, keeping density and internal energy (an adiabatic
body).  `order` 0 is the zeroth-order BDIM above; `order` 1 adds the first-moment correction of
Weymouth & Yue (2011),
    u = mu0 u_fluid + (1 - mu0) u_body + mu1 d(u_fluid - u_body)/dn,
    mu1(d) = eps [ (1 - r^2)/4 - (r sin(pi r) + (1 + cos(pi r))/pi) / (2 pi) ],  r = d/eps,
the kernel's first moment over the fluid side (0 at |r| >= 1, eps (1/4 - 1/pi^2) on the surface),
n the unit outward normal grad d.  For a fluid velocity linear across a planar surface it
reproduces the smoothed field exactly; the zeroth-order blend does so only to O(eps).

Thin plate at coarse resolution: with eps = kernel_width * dx_min larger than the plate's
half-thickness t/2 the centre line would not reach full body weight (mu0 > 0 there) and the plate
would leak.  The plate is therefore represented with an effective half-thickness
h_eff = max(t/2, eps): the centre line then sits at d = -eps where mu0 = 0 exactly.  The
consequence (a thicker plate on coarse grids) is measured by the grid-convergence study.

A body is any object with `kinematics(t)`, `params(kin)` (its packed geometry for the numba
kernels `body_point`, `box_indices`, `blend_weights`, `blend_apply`) and `sample(X, Y, t)`,
the numpy form that returns the signed distance and the body's velocity (u_b, v_b) at the
points.  Plate kinematics follow paper eq. 4 plus rigid pitch and plunge: the mean line in body
coordinates (s, n) is n = sum_k W_k sin(k pi s), s in [0, c]; the body frame pitches by alpha
(nose up, about x_p) and plunges by h (up).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numba import njit, prange

from ..labels import RIGID_INPUTS, mode_number
from .mapping import MappingBasis

PLATE, CYLINDER = 0.0, 1.0
FRAMES = ("lab", "translating", "mapped")  # where the plate's geometry is placed (`PlateBody`)


def mu0_kernel(d: np.ndarray, eps: float) -> np.ndarray:
    """Smoothed Heaviside: 0 inside the body (d < -eps), 1 in the fluid (d > eps)."""
    r = np.clip(d / eps, -1.0, 1.0)
    return 0.5 * (1.0 + r + np.sin(np.pi * r) / np.pi)


def mu1_kernel(d: np.ndarray, eps: float) -> np.ndarray:
    """First moment of the kernel over the fluid side (Weymouth & Yue 2011): 0 for |d| >= eps."""
    r = np.clip(d / eps, -1.0, 1.0)
    pi = np.pi
    return eps * (
        0.25 * (1.0 - r * r) - 0.5 * (r * np.sin(pi * r) + (1.0 + np.cos(pi * r)) / pi) / pi
    )


def delta_kernel(d: np.ndarray, eps: float) -> np.ndarray:
    """d mu0 / d d: the smoothed surface delta function, integral 1 across the surface."""
    r = d / eps
    return np.where(np.abs(r) < 1.0, 0.5 * (1.0 + np.cos(np.pi * r)) / eps, 0.0)


def rectangle_sdf(s, n, half_length, half_thickness, s_centre):
    """Signed distance to the rectangle |s - s_centre| <= half_length, |n| <= half_thickness."""
    qx = np.abs(s - s_centre) - half_length
    qy = np.abs(n) - half_thickness
    outside = np.hypot(np.maximum(qx, 0.0), np.maximum(qy, 0.0))
    inside = np.minimum(np.maximum(qx, qy), 0.0)
    return outside + inside


def _check_order(order) -> int:
    if order not in (0, 1):
        raise ValueError(f"BDIM order must be 0 or 1, not {order!r}")
    return int(order)


@dataclass
class Kinematics:
    """Values of the inputs at one instant: label -> (value, first, second derivative)."""

    values: dict[str, tuple[float, float, float]] = field(default_factory=dict)

    def get(self, label: str) -> tuple[float, float, float]:
        return self.values.get(label, (0.0, 0.0, 0.0))


class PlateBody:
    """Thin plate of chord c with sharp edges, deflected by sine modes, pitched and plunged.

    inputs: label -> maneuver (callable t -> (W, W_dot, W_ddot)); labels modeK, pitch, plunge.

    frame "translating": the computation runs in a frame that translates with the chord-mean
    vertical displacement H(t) of the mean line (`frame_motion`: the plunge, the modes' means
    and the pitch's), so that the geometry placed on the grid is the plate less that
    translation and a held translation changes nothing on the grid; the solver adds the
    frame's far-field velocity -H' and its inertial force -rho H'' (`Solver`). "mapped": the
    same frame, and the rest of the mean line's displacement r(x, t) (pitch's rotation about the
    chord's middle and the modes' shapes less their means) goes into a mapping of the grid's
    columns (`mapping`, `dns.mapping`): the geometry placed on the grid is the flat plate at
    rest and only its velocity, r_t, moves; the solver adds the mapping's metric terms. "lab":
    the geometry moves on the grid as it moves in the lab.
    """

    def __init__(
        self,
        *,
        thickness: float,
        eps: float,
        inputs=None,
        pitch_axis=0.25,
        chord=1.0,
        order=1,
        quadrature=1,
        frame="lab",
    ):
        if frame not in FRAMES:
            raise ValueError(f"body frame must be one of {FRAMES}, not {frame!r}")
        self.frame = frame
        self.thickness = float(thickness)
        self.eps = float(eps)
        self.order = _check_order(order)
        self.quadrature = int(quadrature)
        self.cell_rule = cell_quadrature(self.quadrature)
        self.h_eff = max(0.5 * self.thickness, self.eps)
        self.inputs = dict(inputs or {})
        self.pitch_axis = float(pitch_axis)
        self.chord = float(chord)
        self.modes = []
        for label in self.inputs:
            k = mode_number(label)
            if k is not None:
                self.modes.append((label, k))
            elif label not in RIGID_INPUTS:
                raise ValueError(f"unknown input label {label!r} (modeK, pitch, plunge)")

    def kinematics(self, t: float) -> Kinematics:
        vals = {}
        for label, man in self.inputs.items():
            w, wd, wdd = man(float(t))
            vals[label] = (float(w), float(wd), float(wdd))
        return Kinematics(vals)

    def frame_motion(self, kin: Kinematics) -> tuple[float, float, float]:
        """(H, H', H''): the chord-mean over s in [0, c] of the mean line's vertical position,
        h - (c/2 - x_p) sin(alpha) + cos(alpha) sum_k m_k W_k with m_k the mean of
        sin(k pi s / c) (2/(k pi) for odd k, 0 for even), and its time derivatives; zero in
        the lab frame."""
        if self.frame == "lab":
            return 0.0, 0.0, 0.0
        a, ad, add = kin.get("pitch")
        h, hd, hdd = kin.get("plunge")
        m = md = mdd = 0.0
        for label, k in self.modes:
            w, wd, wdd = kin.get(label)
            mk = (1.0 - math.cos(k * math.pi)) / (k * math.pi)
            m, md, mdd = m + mk * w, md + mk * wd, mdd + mk * wdd
        lever = -(0.5 * self.chord - self.pitch_axis)
        ca, sa = math.cos(a), math.sin(a)
        H = h + lever * sa + m * ca
        Hd = hd + lever * ca * ad + md * ca - m * sa * ad
        Hdd = (
            hdd
            + lever * (ca * add - sa * ad * ad)
            + mdd * ca
            - 2.0 * md * sa * ad
            - m * (ca * ad * ad + sa * add)
        )
        return H, Hd, Hdd

    def _placed(self, kin: Kinematics):
        """(alpha, alpha_dot, h, h_dot, [(k, W_k, W_k_dot)]): the geometry placed on the grid
        and its rates. lab: the inputs; translating: the plunge less the frame's H; mapped:
        the flat plate at rest on the grid with the rates of the mapped mean line
        (`mapping`), so that its velocity is r_t."""
        alpha, alpha_dot, _ = kin.get("pitch")
        h, h_dot, _ = kin.get("plunge")
        modes = [(k, *kin.get(label)[:2]) for label, k in self.modes]
        if self.frame == "lab":
            return alpha, alpha_dot, h, h_dot, modes
        H, Hd, _ = self.frame_motion(kin)
        if self.frame == "translating":
            return alpha, alpha_dot, h - H, h_dot - Hd, modes
        ca, sa = math.cos(alpha), math.sin(alpha)
        rates = [(k, 0.0, ca * wd - sa * alpha_dot * w) for k, w, wd in modes]
        return 0.0, ca * alpha_dot, 0.0, h_dot - Hd, rates

    def mapping_basis(self, x) -> MappingBasis | None:
        """The mapped frame's terms on the nodes x (`dns.mapping.MappingBasis`: pitch's line
        and each mode's shape less its mean), formed once; None in the other frames."""
        if self.frame != "mapped":
            return None
        terms = [("linear", 0)] + [("sine", k) for _, k in self.modes]
        return MappingBasis(x, self.chord, terms)

    def mapping_weights(self, kin: Kinematics) -> tuple[list[float], list[float]]:
        """The weights and rates of `mapping_basis`'s terms at one instant: the mean line's
        vertical position -(x - x_p) sin(alpha) + cos(alpha) sum_k W_k sin(k pi x) less its
        chord-mean (the frame's H carries that and the plunge)."""
        alpha, alpha_dot, _ = kin.get("pitch")
        ca, sa = math.cos(alpha), math.sin(alpha)
        a, a_dot = [-sa], [-ca * alpha_dot]
        for label, _ in self.modes:
            w, wd, _ = kin.get(label)
            a.append(ca * w)
            a_dot.append(ca * wd - sa * alpha_dot * w)
        return a, a_dot

    def mapping(self, kin: Kinematics, x, basis: MappingBasis | None = None):
        """(r, r_x, r_xx, r_t) on the x nodes of the mapped frame (`dns.mapping`), from
        `basis` (`mapping_basis(x)`, formed here without it); None in the other frames."""
        if self.frame != "mapped":
            return None
        basis = basis if basis is not None else self.mapping_basis(x)
        return basis(*self.mapping_weights(kin))

    def _mean_line(self, s, placed):
        """n_c(s), its time derivative and slope dn_c/ds in body coordinates."""
        c = self.chord
        sc = np.clip(s, 0.0, c)
        n = np.zeros_like(sc)
        ndot = np.zeros_like(sc)
        slope = np.zeros_like(sc)
        for k, w, wd in placed:
            arg = k * np.pi * sc / c
            sn = np.sin(arg)
            n += w * sn
            ndot += wd * sn
            slope += w * (k * np.pi / c) * np.cos(arg)
        return n, ndot, slope

    def params(self, kin: Kinematics) -> np.ndarray:
        """Packed geometry for the numba kernels (see `body_point`)."""
        alpha, alpha_dot, h, h_dot, modes = self._placed(kin)
        p = [
            PLATE,
            self.h_eff,
            self.chord,
            self.pitch_axis,
            alpha,
            alpha_dot,
            h,
            h_dot,
            float(len(modes)),
        ]
        for k, w, wd in modes:
            p += [float(k), w, wd]
        return np.array(p)

    def sample(self, X, Y, t: float, kin: Kinematics | None = None):
        """Signed distance d and body velocity (u_b, v_b) at points (X, Y) (in the body's
        frame: the translating frame's velocity is not in v_b)."""
        kin = kin or self.kinematics(t)
        alpha, alpha_dot, h, h_dot, modes = self._placed(kin)
        xp = self.pitch_axis
        ca, sa = np.cos(alpha), np.sin(alpha)
        dx, dyy = X - xp, Y - h
        s = xp + dx * ca - dyy * sa
        nn = dx * sa + dyy * ca
        nc, ncdot, slope = self._mean_line(s, modes)
        n_rel = (nn - nc) / np.sqrt(1.0 + slope * slope)
        d = rectangle_sdf(s, n_rel, 0.5 * self.chord, self.h_eff, 0.5 * self.chord)
        # material velocity of the body point at (s, nn): rigid motion plus deflection rate
        sr = s - xp
        ub = alpha_dot * (-sr * sa + nn * ca) + ncdot * sa
        vb = h_dot + alpha_dot * (-sr * ca - nn * sa) + ncdot * ca
        return d, ub, vb


class CylinderBody:
    """Fixed circular cylinder: the BDIM's validation body (Re = 100 shedding against the
    literature's Strouhal number, drag and lift amplitude, tests/test_dns_physics.py)."""

    def __init__(self, *, radius: float, eps: float, centre=(0.0, 0.0), order=1, quadrature=1):
        self.radius = float(radius)
        self.eps = float(eps)
        self.order = _check_order(order)
        self.quadrature = int(quadrature)
        self.cell_rule = cell_quadrature(self.quadrature)
        self.centre = tuple(float(c) for c in centre)
        self.inputs = {}

    def kinematics(self, t):
        return Kinematics()

    def params(self, kin) -> np.ndarray:
        return np.array([CYLINDER, self.radius, self.centre[0], self.centre[1]])

    def sample(self, X, Y, t, kin=None):
        cx, cy = self.centre
        d = np.hypot(X - cx, Y - cy) - self.radius
        return d, np.zeros_like(d), np.zeros_like(d)


class NoBody:
    """Empty domain (free-stream, acoustics and accuracy tests)."""

    inputs: dict = {}
    eps = 1.0
    order = 0

    def kinematics(self, t):
        return Kinematics()

    def sample(self, X, Y, t, kin=None):  # pragma: no cover - never called
        raise RuntimeError("NoBody has no geometry")


def blend_velocity(
    q_box: np.ndarray, mu0: np.ndarray, ub: np.ndarray, vb: np.ndarray, first=None
) -> None:
    """BDIM blend in place on a (4, bx, by) view: u <- mu0 u + (1 - mu0) u_b, keeping rho and
    the internal energy (E changes by the kinetic-energy difference).  `first` = (mu1, du, dv)
    adds the first-order term mu1 * (du, dv), du = d(u - u_b)/dn (the caller's derivatives)."""
    rho = q_box[0]
    u_old = q_box[1] / rho
    v_old = q_box[2] / rho
    u_new = mu0 * u_old + (1.0 - mu0) * ub
    v_new = mu0 * v_old + (1.0 - mu0) * vb
    if first is not None:
        mu1, du, dv = first
        u_new = u_new + mu1 * du
        v_new = v_new + mu1 * dv
    q_box[3] += 0.5 * rho * (u_new * u_new + v_new * v_new - u_old * u_old - v_old * v_old)
    q_box[1] = rho * u_new
    q_box[2] = rho * v_new


# ---------------------------------------------------------------------------- numba versions
@njit(cache=True)
def body_point(x, y, geo):
    """(d, u_b, v_b) at one point for packed geometry `geo` (same formulas as `sample`)."""
    if geo[0] == CYLINDER:
        return math.hypot(x - geo[2], y - geo[3]) - geo[1], 0.0, 0.0
    h_eff, chord, xp = geo[1], geo[2], geo[3]
    alpha, adot, h, hdot = geo[4], geo[5], geo[6], geo[7]
    nm = int(geo[8])
    ca, sa = math.cos(alpha), math.sin(alpha)
    dx, dyy = x - xp, y - h
    s = xp + dx * ca - dyy * sa
    nn = dx * sa + dyy * ca
    sc = min(max(s, 0.0), chord)
    nc = 0.0
    ncdot = 0.0
    slope = 0.0
    for m in range(nm):
        k, w, wd = geo[9 + 3 * m], geo[10 + 3 * m], geo[11 + 3 * m]
        arg = k * math.pi * sc / chord
        sn = math.sin(arg)
        nc += w * sn
        ncdot += wd * sn
        slope += w * (k * math.pi / chord) * math.cos(arg)
    nrel = (nn - nc) / math.sqrt(1.0 + slope * slope)
    qx = abs(s - 0.5 * chord) - 0.5 * chord
    qy = abs(nrel) - h_eff
    d = math.hypot(max(qx, 0.0), max(qy, 0.0)) + min(max(qx, qy), 0.0)
    sr = s - xp
    ub = adot * (-sr * sa + nn * ca) + ncdot * sa
    vb = hdot + adot * (-sr * ca - nn * sa) + ncdot * ca
    return d, ub, vb


@njit(cache=True)
def _mu0(d, eps):
    r = min(max(d / eps, -1.0), 1.0)
    return 0.5 * (1.0 + r + math.sin(math.pi * r) / math.pi)


@njit(cache=True)
def _mu1(d, eps):
    r = min(max(d / eps, -1.0), 1.0)
    return eps * (
        0.25 * (1.0 - r * r)
        - 0.5 * (r * math.sin(math.pi * r) + (1.0 + math.cos(math.pi * r)) / math.pi) / math.pi
    )


@njit(cache=True)
def normal_derivatives(x, y, geo, delta):
    """Unit outward normal n = grad d / |grad d| at (x, y) and the normal derivatives of the body
    velocity d(u_b, v_b)/dn, by central differences of `body_point` with step delta.  Central,
    not one-sided: a one-sided stencil is not mirror-symmetric about the plate's plane and breaks
    the +-W symmetry of the lift at the 1e-8 level."""
    de, ue, ve = body_point(x + delta, y, geo)
    dw, uw, vw = body_point(x - delta, y, geo)
    dn_, un_, vn_ = body_point(x, y + delta, geo)
    ds, us, vs = body_point(x, y - delta, geo)
    gx, gy = de - dw, dn_ - ds
    norm = math.hypot(gx, gy)
    if norm == 0.0:
        return 0.0, 0.0, 0.0, 0.0
    nx, ny = gx / norm, gy / norm
    dub = (nx * (ue - uw) + ny * (un_ - us)) / (2.0 * delta)
    dvb = (nx * (ve - vw) + ny * (vn_ - vs)) / (2.0 * delta)
    return nx, ny, dub, dvb


# channels of the blend weights (`blend_weights`): fluid flag, mu0, mu1, normal, body velocity
# and its normal derivatives
W_FLUID, W_MU0, W_MU1, W_NX, W_NY, W_UB, W_VB, W_DUB, W_DVB = range(9)


def cell_quadrature(n: int) -> tuple[np.ndarray, np.ndarray]:
    """Gauss-Legendre points on [-1/2, 1/2] and weights summing to 1 for the cell-averaged
    kernel (`blend_weights`); n = 1 is the node itself (the sampled kernel)."""
    if n < 1:
        raise ValueError(f"kernel quadrature needs at least one point, not {n!r}")
    s, w = np.polynomial.legendre.leggauss(int(n))
    return 0.5 * s, 0.5 * w


@njit(cache=True)
def _cell_moments(x, y, i, j, geo, eps, order, qs, qw):
    """(mu0, mu1, fluid) of node (i, j): the kernel's moments averaged over the node's dual
    cell [x_(i-1/2), x_(i+1/2)] x [y_(j-1/2), y_(j+1/2)] by the tensor Gauss rule (qs, qw), or
    sampled at the node for a one-point rule; fluid is True where every point has d >= eps."""
    if qs.size == 1:
        d, _, _ = body_point(x[i], y[j], geo)
        if d >= eps:
            return 1.0, 0.0, True
        return _mu0(d, eps), (_mu1(d, eps) if order == 1 else 0.0), False
    xm, xp = 0.5 * (x[i - 1] + x[i]), 0.5 * (x[i] + x[i + 1])
    ym, yp = 0.5 * (y[j - 1] + y[j]), 0.5 * (y[j] + y[j + 1])
    m0 = 0.0
    m1 = 0.0
    fluid = True
    for a in range(qs.size):
        xa = 0.5 * (xm + xp) + qs[a] * (xp - xm)
        for b in range(qs.size):
            d, _, _ = body_point(xa, 0.5 * (ym + yp) + qs[b] * (yp - ym), geo)
            wab = qw[a] * qw[b]
            if d >= eps:
                m0 += wab
                continue
            fluid = False
            m0 += wab * _mu0(d, eps)
            if order == 1:
                m1 += wab * _mu1(d, eps)
    return m0, m1, fluid


@njit(cache=True, parallel=True)
def blend_weights(x, y, i0, i1, j0, j1, geo, eps, order, qs, qw):
    """The blend's geometry on the index box, once per body time (the RK4 stages share two):
    (9, i1 - i0, j1 - j0), channels W_*.  W_FLUID is 1 where the kernel is 1 on the whole cell
    (the blend skips the node); the first-order channels are filled for order 1 only.

    (qs, qw) is the cell rule (`cell_quadrature`): with one point mu0 and mu1 are sampled at the
    node; with more, they are the kernel's averages over the node's dual cell.  A sampled kernel
    of a body that sits between nodes is not invariant under a sub-cell translation (its
    discrete moments change with the offset); the cell averages are, to the rule's accuracy:
    the dual cells tile the plane, so the sum of the averages is the kernel's integral whatever
    the offset (on any grid). The lift of a held sub-cell translation is not removed by it
    (docs/dns.md, "Sub-cell consistency")."""
    w = np.zeros((9, i1 - i0, j1 - j0))
    delta = 1e-3 * eps  # central differences for the normal: O(delta^2) error
    for i in prange(i0, i1):
        for j in range(j0, j1):
            a, b = i - i0, j - j0
            m0, m1, fluid = _cell_moments(x, y, i, j, geo, eps, order, qs, qw)
            if fluid:
                w[W_FLUID, a, b] = 1.0
                continue
            d, ub, vb = body_point(x[i], y[j], geo)
            w[W_MU0, a, b] = m0
            w[W_UB, a, b] = ub
            w[W_VB, a, b] = vb
            if order == 1 and m1 != 0.0:
                nx, ny, dub, dvb = normal_derivatives(x[i], y[j], geo, delta)
                w[W_MU1, a, b] = m1
                w[W_NX, a, b] = nx
                w[W_NY, a, b] = ny
                w[W_DUB, a, b] = dub
                w[W_DVB, a, b] = dvb
    return w


@njit(cache=True, parallel=True)
def blend_apply(q, x, y, i0, i1, j0, j1, w, order, rate, ref):
    """BDIM blend u <- mu0 u + (1 - mu0) u_b [+ mu1 d(u - u_b)/dn for order 1] on the index box,
    with the weights of `blend_weights` (numba form of blend_velocity).  The first-order term
    takes its fluid derivatives, by central differences on the grid, from the velocity before
    the blend, or from `ref` (the step's start state, for the step-independent blend: pass q
    itself otherwise).

    `rate` >= 0: the blend as the implicit (backward-Euler) step of the relaxation
    du/dt = -(1 - mu0) / (mu0 T) (u - u_b) over an increment rate T: mu0 is replaced by
    mu^ = mu0 / (mu0 + (1 - mu0) rate) and mu1 by mu1 (1 - mu^) / (1 - mu0). At rate = 1 this is
    the stage blend; its steady state in the band, (1 - mu0)(u - u_b) = mu0 T r, does not depend
    on the increment (with the first-order derivatives taken from the step's start, `ref`).
    rate < 0: the stage blend as it is."""
    if order == 1:  # the pre-blend velocity on the box and a one-node rim
        vel = np.empty((2, i1 - i0 + 2, j1 - j0 + 2))
        for i in range(i0 - 1, i1 + 1):  # serial: a small box, not worth a parallel launch
            for j in range(j0 - 1, j1 + 1):
                vel[0, i - i0 + 1, j - j0 + 1] = ref[1, i, j] / ref[0, i, j]
                vel[1, i - i0 + 1, j - j0 + 1] = ref[2, i, j] / ref[0, i, j]
    else:
        vel = np.empty((2, 1, 1))
    for i in prange(i0, i1):
        for j in range(j0, j1):
            a, b = i - i0, j - j0
            if w[W_FLUID, a, b] != 0.0:
                continue
            mu, ub, vb = w[W_MU0, a, b], w[W_UB, a, b], w[W_VB, a, b]
            m1 = w[W_MU1, a, b]
            if rate >= 0.0:
                mh = mu / (mu + (1.0 - mu) * rate) if mu > 0.0 else 0.0
                m1 = m1 * (1.0 - mh) / (1.0 - mu) if mu < 1.0 else 0.0
                mu = mh
            rho = q[0, i, j]
            uo = q[1, i, j] / rho
            vo = q[2, i, j] / rho
            un = mu * uo + (1.0 - mu) * ub
            vn = mu * vo + (1.0 - mu) * vb
            if order == 1 and m1 != 0.0:
                nx, ny = w[W_NX, a, b], w[W_NY, a, b]
                hx = 1.0 / (x[i + 1] - x[i - 1])
                hy = 1.0 / (y[j + 1] - y[j - 1])
                duf = nx * (vel[0, a + 2, b + 1] - vel[0, a, b + 1]) * hx
                duf += ny * (vel[0, a + 1, b + 2] - vel[0, a + 1, b]) * hy
                dvf = nx * (vel[1, a + 2, b + 1] - vel[1, a, b + 1]) * hx
                dvf += ny * (vel[1, a + 1, b + 2] - vel[1, a + 1, b]) * hy
                un += m1 * (duf - w[W_DUB, a, b])
                vn += m1 * (dvf - w[W_DVB, a, b])
            q[3, i, j] += 0.5 * rho * (un * un + vn * vn - uo * uo - vo * vo)
            q[1, i, j] = rho * un
            q[2, i, j] = rho * vn


@njit(cache=True)
def box_indices(x, y, geo, pad):
    """Index box (i0, i1, j0, j1) of the nodes within `pad` of the body (clamped to 2..n-2)."""
    if geo[0] == CYLINDER:
        r = geo[1] + pad
        x0, x1, y0, y1 = geo[2] - r, geo[2] + r, geo[3] - r, geo[3] + r
    else:
        chord, xp, alpha, h = geo[2], geo[3], geo[4], geo[6]
        nm = int(geo[8])
        ca, sa = math.cos(alpha), math.sin(alpha)
        x0 = y0 = 1e300
        x1 = y1 = -1e300
        for n in range(65):
            s = chord * n / 64.0
            nc = 0.0
            for m in range(nm):
                nc += geo[10 + 3 * m] * math.sin(geo[9 + 3 * m] * math.pi * s / chord)
            X = xp + (s - xp) * ca + nc * sa
            Y = h - (s - xp) * sa + nc * ca
            x0, x1, y0, y1 = min(x0, X), max(x1, X), min(y0, Y), max(y1, Y)
        p = pad + geo[1]
        x0, x1, y0, y1 = x0 - p, x1 + p, y0 - p, y1 + p
    i0 = max(np.searchsorted(x, x0) - 1, 2)
    i1 = min(np.searchsorted(x, x1) + 1, x.size - 2)
    j0 = max(np.searchsorted(y, y0) - 1, 2)
    j1 = min(np.searchsorted(y, y1) + 1, y.size - 2)
    return i0, i1, j0, j1
