"""Numba kernels of one time step: primitives, right-hand side, Runge-Kutta update, filter.

Layout: arrays (var, i, j) with j (the y index) contiguous; rows i are spread over threads with
`prange`.  Each stage makes two passes: the primitives (u, v, p, T) with the y-derivatives
u_y, v_y (needed again by the cross terms) row by row (`primitives_dy`); and one fused pass
that forms the flux divergence, the viscous and heat-conduction terms and the sponge.  The
discretisation is documented in `reference.rhs_numpy`, the plain-numpy oracle the tests compare
these kernels with.

fastmath is limited to contraction and reciprocal flags: NaN/Inf must survive so that a
diverging run is detected (`scan_state`).
"""

from __future__ import annotations

import numpy as np
from numba import njit, prange, uint64

# The LLVM option that lets the fused right-hand-side loop vectorise, and the OpenMP and
# threading-layer settings these kernels are fast with, are set by the entry points
# (`flexwing.runtime.configure`), not on import.

_FM = {"contract", "arcp", "nsz"}
# Inner (contiguous) loops run over unsigned indices: with signed ones numba inserts a
# negative-index wrap-around select on every access, which stops LLVM from vectorising the
# loop (measured 7x on a 5-point stencil).
_U1, _U2, _U3 = uint64(1), uint64(2), uint64(3)
_OPTS = dict(cache=True, fastmath=_FM, boundscheck=False, error_model="numpy")


@njit(inline="always", **_OPTS)
def _primitives_row(q, prim, i, gm1, inv_R):
    """prim[0..3, i, :] = u, v, p, T of row i."""
    for j in range(uint64(q.shape[2])):
        ir = 1.0 / q[0, i, j]
        u = q[1, i, j] * ir
        v = q[2, i, j] * ir
        p = gm1 * (q[3, i, j] - 0.5 * (q[1, i, j] * u + q[2, i, j] * v))
        prim[0, i, j] = u
        prim[1, i, j] = v
        prim[2, i, j] = p
        prim[3, i, j] = p * ir * inv_R


@njit(inline="always", **_OPTS)
def _y_derivatives_row(prim, dy, i, iy):
    """dy[0..1, i, :] = u_y, v_y of row i (4th order) at interior j, and dy[2] = T_y where dy
    has a third row (the mapped frame's viscous terms need T_xy)."""
    if dy.shape[0] > 2:
        for j in range(_U2, uint64(prim.shape[2]) - _U2):
            dy[2, i, j] = (iy[j] * (1.0 / 12.0)) * (
                prim[3, i, j - _U2]
                - 8.0 * prim[3, i, j - _U1]
                + 8.0 * prim[3, i, j + _U1]
                - prim[3, i, j + _U2]
            )
    for j in range(_U2, uint64(prim.shape[2]) - _U2):
        c = iy[j] * (1.0 / 12.0)
        dy[0, i, j] = c * (
            prim[0, i, j - _U2]
            - 8.0 * prim[0, i, j - _U1]
            + 8.0 * prim[0, i, j + _U1]
            - prim[0, i, j + _U2]
        )
        dy[1, i, j] = c * (
            prim[1, i, j - _U2]
            - 8.0 * prim[1, i, j - _U1]
            + 8.0 * prim[1, i, j + _U1]
            - prim[1, i, j + _U2]
        )


@njit(parallel=True, **_OPTS)
def primitives(q, prim, gm1, R):
    """prim[0..3] = u, v, p, T from q = (rho, rho u, rho v, E)."""
    inv_R = 1.0 / R
    for i in prange(q.shape[1]):
        _primitives_row(q, prim, i, gm1, inv_R)


@njit(parallel=True, **_OPTS)
def y_derivatives(prim, dy, iy):
    """dy[0] = u_y, dy[1] = v_y (4th order) at interior j, every row i."""
    for i in prange(prim.shape[1]):
        _y_derivatives_row(prim, dy, i, iy)


@njit(parallel=True, **_OPTS)
def primitives_dy(q, prim, dy, gm1, R, iy):
    """`primitives` then `y_derivatives` row by row in one pass: the y-derivatives read the
    row of u, v just written (still in L1) instead of a second sweep over prim, and one
    parallel launch fewer. The same arithmetic, so the same bits."""
    inv_R = 1.0 / R
    for i in prange(q.shape[1]):
        _primitives_row(q, prim, i, gm1, inv_R)
        _y_derivatives_row(prim, dy, i, iy)


RHS_ONLY, RK_FIRST, RK_MIDDLE, RK_LAST = -1, 0, 1, 2


@njit(**_OPTS)
def _held_edges(out, q0, acc, mode):
    """The RK4 update with r = 0 on the two held edge layers of every side."""
    nx, ny = out.shape[1], out.shape[2]
    for i in range(nx):
        edge_row = i < 2 or i >= nx - 2
        for m in range(4):
            for jj in range(ny if edge_row else 4):
                j = jj if (edge_row or jj < 2) else ny - 4 + jj
                if mode == RK_FIRST:
                    acc[m, i, j] = q0[m, i, j]
                    out[m, i, j] = q0[m, i, j]
                elif mode == RK_MIDDLE:
                    out[m, i, j] = q0[m, i, j]
                else:
                    out[m, i, j] = acc[m, i, j]


def rhs_fused(q, prim, dy, rhs, ix, iy, sx, sy, sigx, sigy, qinf, mu, kappa):
    """dq/dt at nodes 2..n-3: -(F_x + G_y) + viscous + heat conduction - sigma (q - q_inf)."""
    rhs_stage(q, prim, dy, rhs, rhs, rhs, ix, iy, sx, sy, sigx, sigy, qinf, mu, kappa,
              0.0, 0.0, RHS_ONLY, None)  # fmt: skip


@njit(inline="always", **_OPTS)
def _d1(fa, fb, fd, fe):
    """12 h f' of the 4th-order central first derivative from f at -2, -1, +1, +2."""
    return fa - 8.0 * fb + 8.0 * fd - fe


@njit(inline="always", **_OPTS)
def _d2(fa, fb, f0, fd, fe):
    """12 h^2 f'' of the narrow 4th-order second derivative from f at -2 .. +2."""
    return -fa + 16.0 * fb - 30.0 * f0 + 16.0 * fd - fe


@njit(inline="always", **_OPTS)
def _viscous_terms(prim, dy, i, j, a, b, d, e, ja, jb, jd, je,
                   cx, cxx, csx, cy, cyy, csy, mu, kappa, mi, mpi):  # fmt: skip
    """The viscous and heat-conduction terms at node (i, j) from the primitives and the
    y-derivatives u_y, v_y: (u, v, div tau_x, div tau_y, the dissipation tau : grad u, the heat
    conduction kappa lap T). a, b, d, e are i-2, i-1, i+1, i+2, ja ... je the same in j; the c*
    are the metric factors of the D1/D2 stencils. Inlined into the kernels that use it.

    mi, mpi: the mapped frame's slope m = r_x and its derivative m_x at row i (`dns.mapping`):
    the x-derivatives become d/dxi - m d/deta, so that u_x -> u_x - m u_y and
    u_xx -> u_xx - 2 m u_xy + m^2 u_yy - m_x u_y (and the same for v, T; T_y and T_xy from
    dy[2], which the mapped frame's dy has). Zero leaves the Cartesian terms as they are, bit
    for bit (the kernels pass 0.0 without a mapping, and LLVM drops the branch)."""
    c43 = 4.0 / 3.0
    c13 = 1.0 / 3.0
    c23 = 2.0 / 3.0
    # ---- velocity and temperature derivatives
    u0 = prim[0, i, j]
    v0 = prim[1, i, j]
    s1u = _d1(prim[0, a, j], prim[0, b, j], prim[0, d, j], prim[0, e, j])
    s1v = _d1(prim[1, a, j], prim[1, b, j], prim[1, d, j], prim[1, e, j])
    s1T = _d1(prim[3, a, j], prim[3, b, j], prim[3, d, j], prim[3, e, j])
    s2u = _d2(prim[0, a, j], prim[0, b, j], u0, prim[0, d, j], prim[0, e, j])
    s2v = _d2(prim[1, a, j], prim[1, b, j], v0, prim[1, d, j], prim[1, e, j])
    s2T = _d2(prim[3, a, j], prim[3, b, j], prim[3, i, j], prim[3, d, j], prim[3, e, j])
    t1u = _d1(prim[0, i, ja], prim[0, i, jb], prim[0, i, jd], prim[0, i, je])
    t1v = _d1(prim[1, i, ja], prim[1, i, jb], prim[1, i, jd], prim[1, i, je])
    t1T = _d1(prim[3, i, ja], prim[3, i, jb], prim[3, i, jd], prim[3, i, je])
    t2u = _d2(prim[0, i, ja], prim[0, i, jb], u0, prim[0, i, jd], prim[0, i, je])
    t2v = _d2(prim[1, i, ja], prim[1, i, jb], v0, prim[1, i, jd], prim[1, i, je])
    t2T = _d2(prim[3, i, ja], prim[3, i, jb], prim[3, i, j], prim[3, i, jd], prim[3, i, je])
    ux = cx * s1u
    vx = cx * s1v
    uy = dy[0, i, j]
    vy = dy[1, i, j]
    uxy = cx * _d1(dy[0, a, j], dy[0, b, j], dy[0, d, j], dy[0, e, j])
    vxy = cx * _d1(dy[1, a, j], dy[1, b, j], dy[1, d, j], dy[1, e, j])
    uxx = cxx * s2u + csx * s1u
    vxx = cxx * s2v + csx * s1v
    Txx = cxx * s2T + csx * s1T
    uyy = cyy * t2u + csy * t1u
    vyy = cyy * t2v + csy * t1v
    Tyy = cyy * t2T + csy * t1T
    if mi != 0.0 or mpi != 0.0:  # the mapped frame's metric (`dns.mapping`)
        Ty = dy[2, i, j]  # T_y and T_xy from dy[2] (`_y_derivatives_row`)
        Txy = cx * _d1(dy[2, a, j], dy[2, b, j], dy[2, d, j], dy[2, e, j])
        m2 = mi * mi
        uxx = uxx - 2.0 * mi * uxy + m2 * uyy - mpi * uy
        vxx = vxx - 2.0 * mi * vxy + m2 * vyy - mpi * vy
        Txx = Txx - 2.0 * mi * Txy + m2 * Tyy - mpi * Ty
        uxy = uxy - mi * uyy
        vxy = vxy - mi * vyy
        ux = ux - mi * uy
        vx = vx - mi * vy
    div_tx = mu * (c43 * uxx + uyy + c13 * vxy)
    div_ty = mu * (vxx + c43 * vyy + c13 * uxy)
    txx = mu * (c43 * ux - c23 * vy)
    tyy = mu * (c43 * vy - c23 * ux)
    txy = mu * (uy + vx)
    phi = txx * ux + txy * (uy + vx) + tyy * vy
    return u0, v0, div_tx, div_ty, phi, kappa * (Txx + Tyy)


@njit(inline="always", **_OPTS)
def _add_to_stage(out, acc, m, i, j, s, c_stage, c_acc, mode):
    """A source s of component m at node (i, j) into a stage written by rhs_stage in `mode`
    (RHS_ONLY: out += s; RK_FIRST/RK_MIDDLE: out += c_stage s, acc += c_acc s; RK_LAST:
    out += c_acc s)."""
    if mode == RHS_ONLY:
        out[m, i, j] += s
    elif mode == RK_LAST:
        out[m, i, j] += c_acc * s
    else:
        out[m, i, j] += c_stage * s
        acc[m, i, j] += c_acc * s


@njit(parallel=True, **_OPTS)
def sponge_source(out, acc, sigx, sigy, src, c_stage, c_acc, mode):
    """Add the sponge's pull toward a moved target, sigma (q_target - q_inf) with the change
    src (2, nx) in rows 2 (y momentum) and 3 (energy), to a stage written by rhs_stage in the
    same `mode` (RHS_ONLY: out += s; RK_FIRST/RK_MIDDLE: out += c_stage s, acc += c_acc s;
    RK_LAST: out += c_acc s), at nodes 2..n-3 where sigma > 0."""
    nx, ny = out.shape[1], out.shape[2]
    for i in prange(2, nx - 2):
        for j in range(2, ny - 2):
            sg = sigx[i] if sigx[i] > sigy[j] else sigy[j]
            if sg == 0.0:
                continue
            for m in range(2, 4):
                _add_to_stage(out, acc, m, i, j, sg * src[m - 2, i], c_stage, c_acc, mode)


@njit(parallel=True, **_OPTS)
def frame_source(out, acc, q_in, accel, c_stage, c_acc, mode):
    """Add the inertial force of a frame accelerating upward at `accel`, -rho accel in the y
    momentum and its work -rho v accel in the energy (rho, rho v of the stage's input q_in), to
    a stage written by rhs_stage in the same `mode` (as `sponge_source`), at nodes 2..n-3."""
    nx, ny = out.shape[1], out.shape[2]
    for i in prange(2, nx - 2):
        for j in range(2, ny - 2):
            for m in range(2, 4):
                s = -accel * q_in[0 if m == 2 else 2, i, j]  # rho, then rho v
                _add_to_stage(out, acc, m, i, j, s, c_stage, c_acc, mode)


@njit(parallel=True, **_OPTS)
def mapping_source(out, acc, q_in, prim, iy, m, rt, i0, i1, c_stage, c_acc, mode, tau=None):
    """Add the mapped frame's convective terms m (F)_eta + r_t (q)_eta (`dns.mapping`: F the
    inviscid x flux (rho u, rho u u + p, rho u v, (E + p) u), m the slope and r_t the rate of
    the mapping on rows i0..i1-1) of the stage input q_in (primitives prim) to a stage written
    by rhs_stage in the same `mode` (as `sponge_source`), at nodes 2..n-3, with the 4th-order
    central eta-derivative; with `tau` (local time steps) scaled by it, as rhs_stage scales r.
    The components are written out (no loop over them) so that the j loop vectorises."""
    ny = uint64(out.shape[2])
    k12 = 1.0 / 12.0
    # `_add_to_stage`'s weights of the source in out and acc, chosen once
    a_out, b_acc = (
        (1.0, 0.0) if mode == RHS_ONLY else (c_acc, 0.0) if mode == RK_LAST else (c_stage, c_acc)
    )
    for i in prange(max(i0, 2), min(i1, out.shape[1] - 2)):
        mi, ri = m[i], rt[i]
        if mi == 0.0 and ri == 0.0:
            continue
        for j in range(_U2, ny - _U2):
            ja, jb, jd, je = j - _U2, j - _U1, j + _U1, j + _U2
            c = iy[j] * k12
            d0 = _d1(q_in[0, i, ja], q_in[0, i, jb], q_in[0, i, jd], q_in[0, i, je])
            d1 = _d1(q_in[1, i, ja], q_in[1, i, jb], q_in[1, i, jd], q_in[1, i, je])
            d2 = _d1(q_in[2, i, ja], q_in[2, i, jb], q_in[2, i, jd], q_in[2, i, je])
            d3 = _d1(q_in[3, i, ja], q_in[3, i, jb], q_in[3, i, jd], q_in[3, i, je])
            f1 = _d1(
                q_in[1, i, ja] * prim[0, i, ja] + prim[2, i, ja],
                q_in[1, i, jb] * prim[0, i, jb] + prim[2, i, jb],
                q_in[1, i, jd] * prim[0, i, jd] + prim[2, i, jd],
                q_in[1, i, je] * prim[0, i, je] + prim[2, i, je],
            )
            f2 = _d1(
                q_in[1, i, ja] * prim[1, i, ja],
                q_in[1, i, jb] * prim[1, i, jb],
                q_in[1, i, jd] * prim[1, i, jd],
                q_in[1, i, je] * prim[1, i, je],
            )
            f3 = _d1(
                (q_in[3, i, ja] + prim[2, i, ja]) * prim[0, i, ja],
                (q_in[3, i, jb] + prim[2, i, jb]) * prim[0, i, jb],
                (q_in[3, i, jd] + prim[2, i, jd]) * prim[0, i, jd],
                (q_in[3, i, je] + prim[2, i, je]) * prim[0, i, je],
            )
            s0 = c * (mi * d1 + ri * d0)  # F's density flux is rho u: its eta-derivative is d1
            s1 = c * (mi * f1 + ri * d1)
            s2 = c * (mi * f2 + ri * d2)
            s3 = c * (mi * f3 + ri * d3)
            if tau is not None:
                tij = tau[i, j]
                s0, s1, s2, s3 = s0 * tij, s1 * tij, s2 * tij, s3 * tij
            out[0, i, j] += a_out * s0
            out[1, i, j] += a_out * s1
            out[2, i, j] += a_out * s2
            out[3, i, j] += a_out * s3
            if b_acc != 0.0:
                acc[0, i, j] += b_acc * s0
                acc[1, i, j] += b_acc * s1
                acc[2, i, j] += b_acc * s2
                acc[3, i, j] += b_acc * s3


@njit(parallel=True, **_OPTS)
def take_substep(q, new, d_a, first):
    """The end of a viscous sub-step of the rebalanced split: d_a = new - q (the step's first
    sub-step) or d_a += new - q, then q = new (one pass; no zeroing pass at the step's start)."""
    nx, ny = q.shape[1], q.shape[2]
    for i in prange(nx):
        for m in range(4):
            if first:
                for j in range(ny):
                    d_a[m, i, j] = new[m, i, j] - q[m, i, j]
                    q[m, i, j] = new[m, i, j]
            else:
                for j in range(ny):
                    d_a[m, i, j] += new[m, i, j] - q[m, i, j]
                    q[m, i, j] = new[m, i, j]


@njit(parallel=True, **_OPTS)
def rebalance(c, q, q_start, d_a, dt):
    """The rebalanced split's balance for the next step (Speth, Green, MacNamara & Strang, SIAM
    J. Numer. Anal. 51, 2013) from this step's increments: c += (d_B - d_A) / (2 dt), with d_A
    the change over the viscous sub-steps (their source c included) and d_B = q - q_start - d_A
    the rest's, at nodes 2..n-3 (rows 1-3; the density has no viscous part). At a steady state
    d_A = d_B = 0: each part of the split then leaves it in place, so the split's steady state is
    the unsplit scheme's, whatever the step."""
    nx, ny = q.shape[1], q.shape[2]
    h = 0.5 / dt
    for i in prange(2, nx - 2):
        for m in range(1, 4):
            for j in range(2, ny - 2):
                c[m, i, j] += h * (q[m, i, j] - q_start[m, i, j] - 2.0 * d_a[m, i, j])


@njit(parallel=True, **_OPTS)
def rhs_stage(q, prim, dy, out, q0, acc, ix, iy, sx, sy, sigx, sigy, qinf, mu, kappa,
              c_stage, c_acc, mode, tau=None, balance=None, mx=None, mxx=None):  # fmt: skip
    """The right-hand side r = dq/dt of the stage state q, fused with its RK4 update.

    r = -(F_x + G_y) + viscous + heat conduction - sigma (q - q_inf) at nodes 2..n-3 (0 on the
    two held edge layers), then, by `mode`:
      RHS_ONLY   out = r (interior nodes only)
      RK_FIRST   acc = q0 + c_acc r,  out = q0 + c_stage r
      RK_MIDDLE  acc += c_acc r,      out = q0 + c_stage r
      RK_LAST    out = acc + c_acc r
    mu = kappa = None compiles the inviscid specialisation (no viscous or heat-conduction terms:
    the RK4 part of an RKL2-split step); numba prunes the branch as for tau. `balance`
    (4, nx, ny), with the inviscid specialisation only: the rebalanced split's c, subtracted
    from r in rows 1-3 (`Solver`); None compiles the specialisation without it.
    With `tau` (an (nx, ny) field of local time steps) every r is scaled by tau[i, j]: c_stage and
    c_acc are then the RK4 fractions of the step (1/2, 1/6, ...), the local time stepping of
    steady runs.  tau=None compiles a separate specialisation without the field (numba prunes
    the branch), so time-accurate runs do not read it.
    `out` must not alias q (its neighbours are still being read).  Fusing saves the pass that
    wrote r and read it back: 8 of the ~50 arrays a stage moves per cell.
    `mx`, `mxx` (nx): the mapped frame's slope and its x-derivative for the viscous terms
    (`_viscous_terms`; its convective terms are `mapping_source`); None compiles the
    specialisation without them.
    """
    nx, ny = q.shape[1], q.shape[2]
    k12 = 1.0 / 12.0
    if mode != RHS_ONLY:
        _held_edges(out, q0, acc, mode)
    for i in prange(2, nx - 2):
        if mx is None:
            mi = 0.0
            mpi = 0.0
        else:
            mi = mx[i]
            mpi = mxx[i]
        cx = ix[i] * k12
        cxx = ix[i] * ix[i] * k12
        csx = sx[i] * k12
        sgx = sigx[i]
        a, b, d, e = i - 2, i - 1, i + 1, i + 2
        for j in range(_U2, uint64(ny) - _U2):
            cy = iy[j] * k12
            cyy = iy[j] * iy[j] * k12
            csy = sy[j] * k12
            # ---- x fluxes F = (rho u, rho u u + p, rho u v, (E + p) u) at i-2, i-1, i+1, i+2
            f0 = q[1, a, j] - 8.0 * q[1, b, j] + 8.0 * q[1, d, j] - q[1, e, j]
            f1 = (
                (q[1, a, j] * prim[0, a, j] + prim[2, a, j])
                - 8.0 * (q[1, b, j] * prim[0, b, j] + prim[2, b, j])
                + 8.0 * (q[1, d, j] * prim[0, d, j] + prim[2, d, j])
                - (q[1, e, j] * prim[0, e, j] + prim[2, e, j])
            )
            f2 = (
                q[1, a, j] * prim[1, a, j]
                - 8.0 * q[1, b, j] * prim[1, b, j]
                + 8.0 * q[1, d, j] * prim[1, d, j]
                - q[1, e, j] * prim[1, e, j]
            )
            f3 = (
                (q[3, a, j] + prim[2, a, j]) * prim[0, a, j]
                - 8.0 * (q[3, b, j] + prim[2, b, j]) * prim[0, b, j]
                + 8.0 * (q[3, d, j] + prim[2, d, j]) * prim[0, d, j]
                - (q[3, e, j] + prim[2, e, j]) * prim[0, e, j]
            )
            # ---- y fluxes G = (rho v, rho u v, rho v v + p, (E + p) v)
            ja, jb, jd, je = j - _U2, j - _U1, j + _U1, j + _U2
            g0 = q[2, i, ja] - 8.0 * q[2, i, jb] + 8.0 * q[2, i, jd] - q[2, i, je]
            g1 = (
                q[2, i, ja] * prim[0, i, ja]
                - 8.0 * q[2, i, jb] * prim[0, i, jb]
                + 8.0 * q[2, i, jd] * prim[0, i, jd]
                - q[2, i, je] * prim[0, i, je]
            )
            g2 = (
                (q[2, i, ja] * prim[1, i, ja] + prim[2, i, ja])
                - 8.0 * (q[2, i, jb] * prim[1, i, jb] + prim[2, i, jb])
                + 8.0 * (q[2, i, jd] * prim[1, i, jd] + prim[2, i, jd])
                - (q[2, i, je] * prim[1, i, je] + prim[2, i, je])
            )
            g3 = (
                (q[3, i, ja] + prim[2, i, ja]) * prim[1, i, ja]
                - 8.0 * (q[3, i, jb] + prim[2, i, jb]) * prim[1, i, jb]
                + 8.0 * (q[3, i, jd] + prim[2, i, jd]) * prim[1, i, jd]
                - (q[3, i, je] + prim[2, i, je]) * prim[1, i, je]
            )
            sg = sgx if sgx > sigy[j] else sigy[j]
            out[0, i, j] = -cx * f0 - cy * g0 - sg * (q[0, i, j] - qinf[0])
            if mu is None:  # the inviscid part of a split step: a specialisation without them
                out[1, i, j] = -cx * f1 - cy * g1 - sg * (q[1, i, j] - qinf[1])
                out[2, i, j] = -cx * f2 - cy * g2 - sg * (q[2, i, j] - qinf[2])
                out[3, i, j] = -cx * f3 - cy * g3 - sg * (q[3, i, j] - qinf[3])
                if balance is not None:
                    out[1, i, j] -= balance[1, i, j]
                    out[2, i, j] -= balance[2, i, j]
                    out[3, i, j] -= balance[3, i, j]
            else:
                u0, v0, div_tx, div_ty, phi, heat = _viscous_terms(
                    prim, dy, i, j, a, b, d, e, ja, jb, jd, je, cx, cxx, csx, cy, cyy, csy, mu,
                    kappa, mi, mpi,
                )  # fmt: skip
                out[1, i, j] = -cx * f1 - cy * g1 + div_tx - sg * (q[1, i, j] - qinf[1])
                out[2, i, j] = -cx * f2 - cy * g2 + div_ty - sg * (q[2, i, j] - qinf[2])
                out[3, i, j] = (
                    -cx * f3
                    - cy * g3
                    + u0 * div_tx
                    + v0 * div_ty
                    + phi
                    + heat
                    - sg * (q[3, i, j] - qinf[3])
                )
        # the RK4 update of row i: r sits in out[:, i] (in L1) and is replaced by the stage state
        # (branch-free loops that vectorise)
        for m in range(4):
            if tau is None:
                if mode == RK_LAST:
                    for j in range(_U2, uint64(ny) - _U2):
                        out[m, i, j] = acc[m, i, j] + c_acc * out[m, i, j]
                elif mode == RK_FIRST:
                    for j in range(_U2, uint64(ny) - _U2):
                        r = out[m, i, j]
                        acc[m, i, j] = q0[m, i, j] + c_acc * r
                        out[m, i, j] = q0[m, i, j] + c_stage * r
                elif mode == RK_MIDDLE:
                    for j in range(_U2, uint64(ny) - _U2):
                        r = out[m, i, j]
                        acc[m, i, j] += c_acc * r
                        out[m, i, j] = q0[m, i, j] + c_stage * r
            else:
                if mode == RK_LAST:
                    for j in range(_U2, uint64(ny) - _U2):
                        out[m, i, j] = acc[m, i, j] + c_acc * tau[i, j] * out[m, i, j]
                elif mode == RK_FIRST:
                    for j in range(_U2, uint64(ny) - _U2):
                        r = out[m, i, j] * tau[i, j]
                        acc[m, i, j] = q0[m, i, j] + c_acc * r
                        out[m, i, j] = q0[m, i, j] + c_stage * r
                elif mode == RK_MIDDLE:
                    for j in range(_U2, uint64(ny) - _U2):
                        r = out[m, i, j] * tau[i, j]
                        acc[m, i, j] += c_acc * r
                        out[m, i, j] = q0[m, i, j] + c_stage * r


RKL_FIRST, RKL_NEXT = 0, 1


@njit(parallel=True, **_OPTS)
def viscous_stage(prim, dy, out, y0, y1, y2, l0, ix, iy, sx, sy, mu, kappa,
                  c_mu, c_nu, c_l, c_l0, mode, src=None, mx=None, mxx=None):  # fmt: skip
    """One stage of RKL2 super-time-stepping (Meyer, Balsara & Aslam, JCP 257, 2014) on the
    viscous and heat-conduction terms L alone (momentum and energy; the density is unchanged),
    L evaluated on the state Y_{j-1} whose primitives and y-derivatives are prim, dy:

      RKL_FIRST  l0 = L(Y0),  out = Y0 + c_l L                      (c_l = mu~_1 tau)
      RKL_NEXT   out = c_mu Y_{j-1} + c_nu Y_{j-2} + (1 - c_mu - c_nu) Y0 + c_l L + c_l0 L0

    with y0 = Y0, y1 = Y_{j-1}, y2 = Y_{j-2} (c_l = mu~_j tau, c_l0 = gamma~_j tau). L = 0 on the
    two held edge layers, which keep Y0. `out` must not alias y0, y1, y2 or l0 (L is formed in
    it first).
    `src` (4, nx, ny), rows 1-3: a source held constant over the sub-step, L + src in place of L
    (the balance of the rebalanced split, `Solver`); None compiles the plain specialisation.
    `mx`, `mxx`: the mapped frame's metric, as in `rhs_stage`.
    """
    nx, ny = y0.shape[1], y0.shape[2]
    k12 = 1.0 / 12.0
    c_0 = 1.0 - c_mu - c_nu
    for i in range(nx):  # the held edge layers keep Y0 (and L0 = 0 there)
        edge_row = i < 2 or i >= nx - 2
        for m in range(4):
            for jj in range(ny if edge_row else 4):
                j = jj if (edge_row or jj < 2) else ny - 4 + jj
                out[m, i, j] = y0[m, i, j]
                if mode == RKL_FIRST:
                    l0[m, i, j] = 0.0
    for i in prange(2, nx - 2):
        if mx is None:
            mi = 0.0
            mpi = 0.0
        else:
            mi = mx[i]
            mpi = mxx[i]
        cx = ix[i] * k12
        cxx = ix[i] * ix[i] * k12
        csx = sx[i] * k12
        a, b, d, e = i - 2, i - 1, i + 1, i + 2
        for j in range(_U2, uint64(ny) - _U2):
            cy = iy[j] * k12
            cyy = iy[j] * iy[j] * k12
            csy = sy[j] * k12
            ja, jb, jd, je = j - _U2, j - _U1, j + _U1, j + _U2
            u0, v0, div_tx, div_ty, phi, heat = _viscous_terms(
                prim, dy, i, j, a, b, d, e, ja, jb, jd, je, cx, cxx, csx, cy, cyy, csy, mu, kappa,
                mi, mpi,
            )  # fmt: skip
            out[1, i, j] = div_tx
            out[2, i, j] = div_ty
            out[3, i, j] = u0 * div_tx + v0 * div_ty + phi + heat
        for j in range(_U2, uint64(ny) - _U2):
            out[0, i, j] = y0[0, i, j]
        # the stage update of row i, L sitting in out[1:4, i] (branch-free loops that vectorise)
        for m in range(1, 4):
            if src is not None:
                for j in range(_U2, uint64(ny) - _U2):
                    out[m, i, j] += src[m, i, j]
            if mode == RKL_FIRST:
                for j in range(_U2, uint64(ny) - _U2):
                    r = out[m, i, j]
                    l0[m, i, j] = r
                    out[m, i, j] = y0[m, i, j] + c_l * r
            else:
                for j in range(_U2, uint64(ny) - _U2):
                    out[m, i, j] = (
                        c_mu * y1[m, i, j]
                        + c_nu * y2[m, i, j]
                        + c_0 * y0[m, i, j]
                        + c_l * out[m, i, j]
                        + c_l0 * l0[m, i, j]
                    )


@njit(**_OPTS)
def _filter_line(f, out, s, n):
    """Filter one line f[0..n-1] into out: 6th order inside, 4th and 2nd order next to the
    held end nodes (each with Nyquist factor 1 - sigma, s = sigma)."""
    s64 = s / 64.0
    out[0] = f[0]
    out[n - 1] = f[n - 1]
    out[1] = f[1] + 0.25 * s * (f[0] - 2.0 * f[1] + f[2])
    out[n - 2] = f[n - 2] + 0.25 * s * (f[n - 3] - 2.0 * f[n - 2] + f[n - 1])
    out[2] = f[2] + s / 16.0 * (-f[0] + 4.0 * f[1] - 6.0 * f[2] + 4.0 * f[3] - f[4])
    out[n - 3] = f[n - 3] + s / 16.0 * (
        -f[n - 5] + 4.0 * f[n - 4] - 6.0 * f[n - 3] + 4.0 * f[n - 2] - f[n - 1]
    )
    for j in range(_U3, uint64(n) - _U3):
        out[j] = f[j] + s64 * (
            f[j - _U3] - 6.0 * f[j - _U2] + 15.0 * f[j - _U1] - 20.0 * f[j]
            + 15.0 * f[j + _U1] - 6.0 * f[j + _U2] + f[j + _U3]
        )  # fmt: skip


@njit(inline="always", **_OPTS)
def _filter_x_row(q, m, i, out_row, sigma):
    """Row i of variable m filtered along i into out_row (6th order inside, 4th and 2nd order
    next to the held end rows)."""
    nx, ny = q.shape[1], q.shape[2]
    if i == 0 or i == nx - 1:
        for j in range(uint64(ny)):
            out_row[j] = q[m, i, j]
    elif i == 1 or i == nx - 2:
        for j in range(uint64(ny)):
            out_row[j] = q[m, i, j] + 0.25 * sigma * (
                q[m, i - 1, j] - 2.0 * q[m, i, j] + q[m, i + 1, j]
            )
    elif i == 2 or i == nx - 3:
        for j in range(uint64(ny)):
            out_row[j] = q[m, i, j] + sigma / 16.0 * (
                -q[m, i - 2, j] + 4.0 * q[m, i - 1, j] - 6.0 * q[m, i, j]
                + 4.0 * q[m, i + 1, j] - q[m, i + 2, j]
            )  # fmt: skip
    else:
        s64 = sigma / 64.0
        for j in range(uint64(ny)):
            out_row[j] = q[m, i, j] + s64 * (
                q[m, i - 3, j]
                - 6.0 * q[m, i - 2, j]
                + 15.0 * q[m, i - 1, j]
                - 20.0 * q[m, i, j]
                + 15.0 * q[m, i + 1, j]
                - 6.0 * q[m, i + 2, j]
                + q[m, i + 3, j]
            )


@njit(parallel=True, **_OPTS)
def filter_x(q, out, sigma):
    """Explicit filter along i: out = q + (sigma/64) (1,-6,15,-20,15,-6,1) q (lower order at
    the edges): a node-to-node wave is multiplied by 1 - sigma, smooth fields change by O(h^6)."""
    nv, nx = q.shape[0], q.shape[1]
    for i in prange(nx):
        for m in range(nv):
            _filter_x_row(q, m, i, out[m, i], sigma)


@njit(parallel=True, **_OPTS)
def filter_xy(q, out, sigma):
    """`filter_x` then `filter_y` into out in one pass: row i of the x-filtered field goes to a
    row buffer and is filtered along j from there (no whole-field intermediate: 8 array passes
    fewer per step). The same arithmetic, so the same bits. q and out must differ."""
    nv, nx, ny = q.shape
    for i in prange(nx):
        row = np.empty(ny)
        for m in range(nv):
            _filter_x_row(q, m, i, row, sigma)
            _filter_line(row, out[m, i], sigma, ny)


@njit(parallel=True, **_OPTS)
def filter_y(q, out, sigma):
    """The same filter along j."""
    nv, nx, ny = q.shape
    for i in prange(nx):
        for m in range(nv):
            _filter_line(q[m, i], out[m, i], sigma, ny)


@njit(
    parallel=True,
    cache=True,
    fastmath={"contract", "arcp", "nsz", "reassoc"},  # no nnan/ninf: NaN must be seen
    boundscheck=False,
    error_model="numpy",
)
def scan_state(q, ix, iy, gamma, nu_coeff, rows):
    """Per-row maxima of the acoustic rate ((|u|+a)/dx + (|v|+a)/dy), the viscous rate
    nu_eff (1/dx^2 + 1/dy^2), and a count of non-finite or non-physical (rho <= 0, p <= 0) cells.

    rows: (3, nx) output.  Branch-free so that it vectorises: a bad cell is counted (NaN fails
    every comparison) and its rates are whatever they come out as; the caller stops on any count.
    """
    nx, ny = q.shape[1], q.shape[2]
    gm1 = gamma - 1.0
    for i in prange(nx):
        ra = 0.0
        rv = 0.0
        bad = 0.0
        for j in range(uint64(ny)):
            rho = q[0, i, j]
            ir = 1.0 / rho
            u = q[1, i, j] * ir
            v = q[2, i, j] * ir
            p = gm1 * (q[3, i, j] - 0.5 * rho * (u * u + v * v))
            ok = (rho > 0.0) & (p > 0.0) & (abs(u) < 1e300) & (abs(v) < 1e300) & (p < 1e300)
            bad += 0.0 if ok else 1.0
            a = np.sqrt(gamma * max(p, 0.0) * ir)
            ra = max(ra, (abs(u) + a) * ix[i] + (abs(v) + a) * iy[j])
            rv = max(rv, nu_coeff * ir * (ix[i] * ix[i] + iy[j] * iy[j]))
        rows[0, i] = ra
        rows[1, i] = rv
        rows[2, i] = bad


@njit(
    parallel=True,
    cache=True,
    fastmath={"contract", "arcp", "nsz", "reassoc"},  # no nnan/ninf: NaN must be seen
    boundscheck=False,
    error_model="numpy",
)
def local_time_steps(q, ix, iy, gamma, nu_coeff, cfl, fourier, sigx, sigy, tau, rows):
    """Local stable time step of every node, tau = min(cfl / acoustic rate, fourier / viscous
    rate, 1 / sponge rate) with the rates of `scan_state`, into tau (nx, ny); per-row minima of
    tau and counts of non-finite or non-physical cells into rows[0] and rows[2].
    """
    nx, ny = q.shape[1], q.shape[2]
    gm1 = gamma - 1.0
    for i in prange(nx):
        tmin = 1e300
        bad = 0.0
        for j in range(uint64(ny)):
            rho = q[0, i, j]
            ir = 1.0 / rho
            u = q[1, i, j] * ir
            v = q[2, i, j] * ir
            p = gm1 * (q[3, i, j] - 0.5 * rho * (u * u + v * v))
            ok = (rho > 0.0) & (p > 0.0) & (abs(u) < 1e300) & (abs(v) < 1e300) & (p < 1e300)
            bad += 0.0 if ok else 1.0
            a = np.sqrt(gamma * max(p, 0.0) * ir)
            ra = (abs(u) + a) * ix[i] + (abs(v) + a) * iy[j]
            rv = nu_coeff * ir * (ix[i] * ix[i] + iy[j] * iy[j])
            rs = max(sigx[i], sigy[j])
            t = min(cfl / ra, fourier / rv)
            t = min(t, 1.0 / rs) if rs > 0.0 else t
            tau[i, j] = t
            tmin = min(tmin, t)
        rows[0, i] = tmin
        rows[2, i] = bad
