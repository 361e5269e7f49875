"""The time-stepping solver: classic 4-stage Runge-Kutta with a BDIM blend after every stage.

One step (dt): for each RK4 stage, right-hand side fused with the stage update
(kernels.rhs_stage), blend the body velocity into the stage state at the stage time; then the
6th-order filter (strength `filter_sigma` per step) and a last blend.  Stability limits
(measured on the current state every step, so a diverging run is caught at once):
  acoustic   dt * max[(|u|+a)/dx + (|v|+a)/dy] <= cfl      (RK4 + 4th-order D1: about 2.06)
  viscous    dt * max[nu_eff (1/dx^2 + 1/dy^2)] <= fourier (RK4 + narrow D2: about 0.52)
with nu_eff = max(4/3, gamma/Pr) mu / rho.
"""

from __future__ import annotations

import numpy as np

from . import kernels as K
from .bdim import (
    NoBody,
    blend_apply,
    blend_velocity,
    blend_weights,
    box_indices,
    mu0_kernel,
    mu1_kernel,
)
from .boundaries import sponge_field
from .forces import (
    CV_BOXES,
    body_forces,
    control_volume_forces,
    control_volume_momentum,
    force_box,
)
from .gas import Gas, primitives_numpy

CFL_LIMIT = 2.0  # RK4 with 4th-order central D1, summed over both directions (2.83/1.372)
FOURIER_LIMIT = 0.52  # RK4 with the narrow 4th-order D2 (2.785/5.333)


class DivergenceError(RuntimeError):
    """The solution became non-finite or non-physical, or the time step left its stable range."""


class Solver:
    def __init__(
        self,
        grid,
        gas: Gas,
        body=None,
        *,
        sponge_width: float = 0.0,
        sponge_strength: float = 0.0,
        filter_sigma: float = 0.1,
        cfl: float = 1.2,
        fourier: float = 0.4,
        q: np.ndarray | None = None,
        t: float = 0.0,
    ):
        self.grid = grid
        self.gas = gas
        self.body = body if body is not None else NoBody()
        self.filter_sigma = float(filter_sigma)
        self.cfl = float(cfl)
        self.fourier = float(fourier)
        self.sigx, self.sigy = sponge_field(grid, sponge_width, sponge_strength)
        self.q_inf = gas.free_stream()
        shape = (4, grid.nx, grid.ny)
        if q is None:
            q = np.empty(shape)
            q[:] = self.q_inf[:, None, None]
        self.q = np.ascontiguousarray(q, dtype=np.float64)
        if self.q.shape != shape:
            raise ValueError(f"state shape {self.q.shape} does not match the grid {shape}")
        self.t = float(t)
        self.step_count = 0
        self._b = np.empty(shape)  # RK stage buffers
        self._c = np.empty(shape)
        self._acc = np.empty(shape)
        self._prim = np.empty(shape)
        self._dy = np.zeros((2, grid.nx, grid.ny))
        self._rows = np.zeros((3, grid.nx))
        self._tau = None  # local time steps (`local_time_steps`), allocated on first use
        self._nu_coeff = max(4.0 / 3.0, gas.gamma / gas.prandtl) * gas.mu

    # ------------------------------------------------------------------ physics pieces
    def rhs(self, q: np.ndarray, out: np.ndarray) -> np.ndarray:
        g, gas = self.grid, self.gas
        K.primitives(q, self._prim, gas.gamma - 1.0, gas.R)
        K.y_derivatives(self._prim, self._dy, g.iy)
        K.rhs_fused(
            q, self._prim, self._dy, out, g.ix, g.iy, g.sx, g.sy,
            self.sigx, self.sigy, self.q_inf, gas.mu, gas.kappa,
        )  # fmt: skip
        return out

    def _box(self, geo) -> tuple[int, int, int, int]:
        """Index box of the nodes the BDIM and force kernels reach (6 half-widths around the
        body: the blend band plus the force kernel shifted one half-width into the fluid)."""
        return box_indices(self.grid.x, self.grid.y, geo, 6.0 * self.body.eps)

    def body_geometry(self, t: float):
        """(index box, signed distance, u_b, v_b) on the nodes the body kernel reaches."""
        if isinstance(self.body, NoBody):
            return None
        kin = self.body.kinematics(t)
        idx = self._box(self.body.params(kin))
        i0, i1, j0, j1 = idx
        X, Y = np.meshgrid(self.grid.x[i0:i1], self.grid.y[j0:j1], indexing="ij")
        d, ub, vb = self.body.sample(X, Y, t, kin)
        return idx, d, ub, vb

    def _geometry(self, t: float):
        """The blend's index box at time t and its weights (`bdim.blend_weights`): computed once
        per body time and shared by the blends at that time (None without a body)."""
        if isinstance(self.body, NoBody):
            return None
        g, body = self.grid, self.body
        geo = body.params(body.kinematics(t))
        # the blend changes only the nodes with d < eps: a box of 1.5 half-widths holds them
        box = box_indices(g.x, g.y, geo, 1.5 * body.eps)
        return box, blend_weights(g.x, g.y, *box, geo, body.eps, body.order)

    def apply_body(self, q: np.ndarray, t: float, geometry=None) -> None:
        """BDIM blend of the body velocity at time t (numba kernels on the body's index box);
        `geometry` = `_geometry(t)` when the caller has it already."""
        g = geometry if geometry is not None else self._geometry(t)
        if g is None:
            return
        box, w = g
        blend_apply(q, self.grid.x, self.grid.y, *box, w, self.body.order)

    def apply_body_numpy(self, q: np.ndarray, t: float) -> None:
        """The same blend with the numpy geometry (`Body.sample`): the oracle of `apply_body`.
        For order 1 the normal is the central difference of d (step 1e-3 eps) and the fluid
        derivatives are central differences of the pre-blend velocity on the grid."""
        geo = self.body_geometry(t)
        if geo is None:
            return
        (i0, i1, j0, j1), d, ub, vb = geo
        eps = self.body.eps
        first = None
        if self.body.order == 1:
            g, kin = self.grid, self.body.kinematics(t)
            X, Y = np.meshgrid(g.x[i0:i1], g.y[j0:j1], indexing="ij")
            h = 1e-3 * eps
            de, ue, ve = self.body.sample(X + h, Y, t, kin)
            dw, uw, vw = self.body.sample(X - h, Y, t, kin)
            dn, un, vn = self.body.sample(X, Y + h, t, kin)
            ds, us, vs = self.body.sample(X, Y - h, t, kin)
            norm = np.hypot(de - dw, dn - ds)
            safe = np.where(norm > 0.0, norm, 1.0)
            nx = np.where(norm > 0.0, (de - dw) / safe, 0.0)
            ny = np.where(norm > 0.0, (dn - ds) / safe, 0.0)
            u = q[1] / q[0]
            v = q[2] / q[0]
            hx = (g.x[i0 + 1 : i1 + 1] - g.x[i0 - 1 : i1 - 1])[:, None]
            hy = (g.y[j0 + 1 : j1 + 1] - g.y[j0 - 1 : j1 - 1])[None, :]

            def dn_fluid(f):
                fx = (f[i0 + 1 : i1 + 1, j0:j1] - f[i0 - 1 : i1 - 1, j0:j1]) / hx
                fy = (f[i0:i1, j0 + 1 : j1 + 1] - f[i0:i1, j0 - 1 : j1 - 1]) / hy
                return nx * fx + ny * fy

            du = dn_fluid(u) - (nx * (ue - uw) + ny * (un - us)) / (2 * h)
            dv = dn_fluid(v) - (nx * (ve - vw) + ny * (vn - vs)) / (2 * h)
            first = (mu1_kernel(d, eps), du, dv)
        blend_velocity(q[:, i0:i1, j0:j1], mu0_kernel(d, eps), ub, vb, first)

    # ------------------------------------------------------------------ stepping
    def rates(self) -> tuple[float, float, int]:
        """(acoustic rate, viscous rate, number of bad cells) of the current state."""
        g = self.grid
        K.scan_state(self.q, g.ix, g.iy, self.gas.gamma, self._nu_coeff, self._rows)
        r = self._rows
        return float(r[0].max()), float(r[1].max()), int(r[2].sum())

    def stable_dt(self) -> float:
        ra, rv, bad = self.rates()
        if bad:
            raise DivergenceError(self.describe_failure("non-finite or non-physical state"))
        return min(self.cfl / ra, self.fourier / rv)

    def check_dt(self, dt: float) -> None:
        ra, rv, bad = self.rates()
        if bad:
            raise DivergenceError(self.describe_failure("non-finite or non-physical state"))
        if dt * ra > CFL_LIMIT or dt * rv > FOURIER_LIMIT:
            raise DivergenceError(
                self.describe_failure(
                    f"time step {dt:.3e} above the stability limit: CFL {dt * ra:.3f} "
                    f"(limit {CFL_LIMIT}), Fourier {dt * rv:.3f} (limit {FOURIER_LIMIT})"
                )
            )

    def describe_failure(self, what: str) -> str:
        q, g = self.q, self.grid
        rho = q[0]
        with np.errstate(all="ignore"):
            u, v, p, _ = primitives_numpy(q, self.gas)
            bad = ~np.isfinite(q).all(axis=0) | (rho <= 0) | ~(p > 0)
        if bad.any():
            i, j = np.argwhere(bad)[0]
            where = (
                f"{int(bad.sum())} bad cells, first at node ({i}, {j}) "
                f"x={g.x[i]:.4g} y={g.y[j]:.4g}"
            )
        else:
            a = np.sqrt(self.gas.gamma * p / rho)
            rate = (np.abs(u) + a) * g.ix[:, None] + (np.abs(v) + a) * g.iy[None, :]
            i, j = np.unravel_index(np.argmax(rate), rate.shape)
            where = f"largest wave rate at node ({i}, {j}) x={g.x[i]:.4g} y={g.y[j]:.4g}"
        return f"{what} at step {self.step_count}, t = {self.t:.6g}: {where}"

    def local_time_steps(self) -> tuple[float, np.ndarray]:
        """(dt, tau): the local stable time step of every node (`kernels.local_time_steps`, the
        cfl and fourier of this solver) with the nodes the body kernels reach (`_box`) held at
        dt, the global stable step, the one a time-accurate run takes there.

        Local time stepping, dq/dt = tau/dt r(q) in pseudo-time, has the steady states of
        r(q) = 0 for any tau > 0; the BDIM blend and the filter act once per stage and step,
        so their steady states depend on the step size (measured: halving dt raises the coarse
        grid's mode-1 camber lift by 2.4 %).  Holding tau = dt on the body's nodes keeps the
        blend's steady state that of the global-step run; only the filter's, away from the
        body, changes (measured: 1.1e-3 of that lift on the 142 x 114 grid, 4.5e-4 on the test
        grid; 5e-3 without the hold).
        """
        g, gas = self.grid, self.gas
        if self._tau is None:
            self._tau = np.empty((g.nx, g.ny))
        tau, r = self._tau, self._rows
        K.local_time_steps(
            self.q, g.ix, g.iy, gas.gamma, self._nu_coeff, self.cfl, self.fourier,
            self.sigx, self.sigy, tau, r,
        )  # fmt: skip
        if r[2].sum():
            raise DivergenceError(self.describe_failure("non-finite or non-physical state"))
        dt = float(r[0].min())
        if not isinstance(self.body, NoBody):
            i0, i1, j0, j1 = self._box(self.body.params(self.body.kinematics(self.t)))
            tau[i0:i1, j0:j1] = dt
        return dt, tau

    def _stage(self, q_in, out, dt_stage, dt_acc, mode, tau=None) -> None:
        """Right-hand side of q_in fused with its RK4 update into out (kernels.rhs_stage)."""
        g, gas = self.grid, self.gas
        K.primitives(q_in, self._prim, gas.gamma - 1.0, gas.R)
        K.y_derivatives(self._prim, self._dy, g.iy)
        K.rhs_stage(
            q_in, self._prim, self._dy, out, self.q, self._acc, g.ix, g.iy, g.sx, g.sy,
            self.sigx, self.sigy, self.q_inf, gas.mu, gas.kappa, dt_stage, dt_acc, mode, tau,
        )  # fmt: skip

    def step(self, dt: float, tau: np.ndarray | None = None) -> None:
        """Advance by dt (classic RK4, BDIM blend after each stage, filter, blend).

        The step start q is the RK4 base state; the stages alternate between two buffers
        (b, c) and the last one writes the new state back into q (it is no longer read).
        With `tau` (`local_time_steps`) each node advances by its own tau[i, j], and the time
        by dt, the step of the body's nodes (a steady body: the blends use its time)."""
        q, b, c = self.q, self._b, self._c
        t = self.t
        # the body geometry of the two stage times first: the kernels then follow each other
        # without Python work in between, so that OpenMP's worker threads never fall asleep
        half, full = self._geometry(t + 0.5 * dt), self._geometry(t + dt)
        h = 1.0 if tau is not None else dt  # the RK4 fractions scale tau, or dt
        self._stage(q, b, 0.5 * h, h / 6.0, K.RK_FIRST, tau)
        self.apply_body(b, t + 0.5 * dt, half)
        self._stage(b, c, 0.5 * h, h / 3.0, K.RK_MIDDLE, tau)
        self.apply_body(c, t + 0.5 * dt, half)
        self._stage(c, b, h, h / 3.0, K.RK_MIDDLE, tau)
        self.apply_body(b, t + dt, full)
        self._stage(b, q, 0.0, h / 6.0, K.RK_LAST, tau)
        if self.filter_sigma > 0.0:
            K.filter_x(q, b, self.filter_sigma)
            K.filter_y(b, q, self.filter_sigma)
        self.apply_body(q, t + dt, full)
        self.t = t + dt
        self.step_count += 1

    # ------------------------------------------------------------------ diagnostics
    def forces(self) -> tuple[float, float]:
        """(C_D, C_L) on the body at the current time (numba kernel `forces.force_box`)."""
        if isinstance(self.body, NoBody):
            return 0.0, 0.0
        g, gas, eps = self.grid, self.gas, self.body.eps
        geo = self.body.params(self.body.kinematics(self.t))
        return force_box(
            self.q, g.ix, g.iy, g.x, g.y, *self._box(geo), geo, eps,
            gas.gamma - 1.0, gas.mu, gas.p_inf,
        )  # fmt: skip

    def forces_numpy(self) -> tuple[float, float]:
        """(C_D, C_L) with numpy (2nd-order gradients of the numpy geometry): a cross-check."""
        geo = self.body_geometry(self.t)
        if geo is None:
            return 0.0, 0.0
        (i0, i1, j0, j1), d, _, _ = geo
        u, v, p, T = primitives_numpy(self.q[:, i0:i1, j0:j1], self.gas)
        return body_forces(
            self.grid.x[i0:i1], self.grid.y[j0:j1], d, np.stack([u, v, p, T]),
            self.gas.mu, self.gas.p_inf, self.body.eps,
        )  # fmt: skip

    def forces_cv(self, boxes=CV_BOXES) -> list[tuple[float, float]]:
        """(C_D, C_L) from the momentum balance on each rectangle of `boxes` (steady flow only:
        `forces.control_volume_forces`); their spread measures how steady the state is."""
        u, v, p, _ = primitives_numpy(self.q, self.gas)
        g = self.grid
        return [
            control_volume_forces(g.x, g.y, self.q[0], u, v, p, self.gas.mu, self.gas.p_inf, b)
            for b in boxes
        ]

    def momentum_balance(self, box=CV_BOXES[0]) -> tuple[float, float, float, float]:
        """(S_D, S_L, P_x, P_y) on the rectangle `box`: the face integrals of
        `control_volume_forces` (as coefficients) and the fluid momentum inside it, weighted by
        the BDIM fluid fraction mu0; the unsteady force is C_L = S_L - 2 dP_y/dt."""
        g = self.grid
        # the sub-grid that holds the box and the face stencils
        i0, i1 = np.searchsorted(g.x, box[0]) - 3, np.searchsorted(g.x, box[1]) + 3
        j0, j1 = np.searchsorted(g.y, box[2]) - 3, np.searchsorted(g.y, box[3]) + 3
        i0, j0 = max(i0, 0), max(j0, 0)
        q = self.q[:, i0:i1, j0:j1]
        x, y = g.x[i0:i1], g.y[j0:j1]
        u, v, p, _ = primitives_numpy(q, self.gas)
        sd, sl = control_volume_forces(x, y, q[0], u, v, p, self.gas.mu, self.gas.p_inf, box)
        weight = np.ones_like(q[0])  # the fluid fraction mu0 on the sub-grid
        geo = self.body_geometry(self.t)
        if geo is not None:
            (b0, b1, c0, c1), d, _, _ = geo
            body = d < self.body.eps  # the nodes where mu0 < 1
            xb, yb = g.x[b0:b1][body.any(axis=1)], g.y[c0:c1][body.any(axis=0)]
            if xb.size and not (
                box[0] < xb.min() and xb.max() < box[1] and box[2] < yb.min() and yb.max() < box[3]
            ):
                raise DivergenceError(
                    self.describe_failure(f"the body reaches the control-volume box {box}")
                )
            # the part of the body's index box that lies on the sub-grid
            ia, ib = max(b0, i0), min(b1, i0 + q.shape[1])
            ja, jb = max(c0, j0), min(c1, j0 + q.shape[2])
            mu0 = mu0_kernel(d[ia - b0 : ib - b0, ja - c0 : jb - c0], self.body.eps)
            weight[ia - i0 : ib - i0, ja - j0 : jb - j0] = mu0
        px, py = control_volume_momentum(x, y, q[0], u, v, weight, box)
        return sd, sl, px, py
