"""Physics validation of the DNS, each test against an independent reference.

Fast subset (default `pytest`): isentropic-vortex order of accuracy, the piston-theory lift of
an impulsive plunge on a coarse grid, the zero piston lift of an even mode, linearity.
Full set: `pytest -m physics` (acoustic pulse speed and echo, piston theory at M = 0.2 and 0.3
on the default grid, circular cylinder at Re = 100, M = 0.2).
"""

import numpy as np
import pytest

from flexwing.dns.bdim import CylinderBody, PlateBody
from flexwing.dns.gas import Gas, conserved_numpy
from flexwing.dns.grid import grid_from_coordinates, plate_grid, stretched_coordinates, uniform_grid
from flexwing.dns.run import momentum_balance_forces
from flexwing.dns.solver import Solver
from flexwing.maneuvers import maneuver_from_dict


# ----------------------------------------------------------------------------- accuracy
def isentropic_vortex(X, Y, t, gas, beta=0.5):
    """Exact Euler solution: an isentropic vortex (peak speed beta) convected at U = 1."""
    xr = X - t
    r2 = xr**2 + Y**2
    f = np.exp(0.5 * (1 - r2))
    u, v = 1 - beta * Y * f, beta * xr * f
    T = 1 - 0.5 * (gas.gamma - 1) * gas.mach**2 * beta**2 * np.exp(1 - r2)
    rho = T ** (1 / (gas.gamma - 1))
    return conserved_numpy(rho, u, v, gas.p_inf * rho**gas.gamma, gas)


@pytest.mark.parametrize("sigma", [0.0, 0.1])
def test_isentropic_vortex_converges_at_fourth_order(sigma):
    """Reference: the exact convected vortex; the scheme is 4th order in space and time."""
    gas = Gas(reynolds=1e12, mach=0.5)  # inviscid limit
    errs = []
    for n in (33, 65, 129):
        g = uniform_grid(x0=-6, x1=6, nx=n, y0=-6, y1=6, ny=n)
        X, Y = np.meshgrid(g.x, g.y, indexing="ij")
        s = Solver(g, gas, q=isentropic_vortex(X, Y, 0.0, gas), filter_sigma=sigma)
        h = g.x[1] - g.x[0]
        nsteps = int(np.ceil(1.0 / (0.5 * h / 3.0)))
        for _ in range(nsteps):
            s.step(1.0 / nsteps)
        e = s.q[0] - isentropic_vortex(X, Y, 1.0, gas)[0]
        m = (np.abs(X - 1) < 3) & (np.abs(Y) < 3)
        errs.append(np.sqrt(np.mean(e[m] ** 2)))
    order = np.log2(errs[1] / errs[2])
    assert order > 3.6, (errs, order)  # 4th order; 3.6 leaves room for pre-asymptotic error


# ----------------------------------------------------------------------------- piston theory
def lomax_plunge(t, mach):
    """Lomax's exact indicial lift of a plunge-velocity step (2-D, compressible, inviscid),
    per unit -(h_dot/U): C_L = (4/M) (1 - (1-M) t / M) for 0 <= t <= M/(1+M) (t in c/U)."""
    return 4.0 / mach * (1.0 - (1.0 - mach) * t / mach)


def _impulsive_start(
    label, mach, *, nx=200, ny=160, dx_min=0.01, t_after=0.12, rate=0.01, frame="lab"
):
    gas = Gas(reynolds=100.0, mach=mach)
    g = plate_grid(extent=20.0, nx=nx, ny=ny, dx_min=dx_min)
    t1 = 0.3
    man = maneuver_from_dict(
        {"kind": "linear_ramp", "w_max": rate, "a": 400.0, "t1": t1, "t2": t1 + 1.0}
    )  # velocity step of size `rate` at t1, rise time ~ 1/a
    body = PlateBody(thickness=0.009, eps=2 * dx_min, inputs={label: man}, frame=frame)
    s = Solver(g, gas, body, sponge_width=4.0, sponge_strength=5.0)
    s.apply_body(s.q, 0.0)
    rows, mb = [], []
    while s.t < t1 + t_after:
        s.step(min(s.stable_dt(), man.dt_limit(s.t)))
        if s.t > t1 - 0.02:
            rows.append((s.t - t1, s.forces()[1], float(man(s.t)[1])))
            mb.append(s.momentum_balance())
    rows = np.array(rows)
    _, cl_cv = momentum_balance_forces(rows[:, 0], np.array(mb))
    return np.column_stack([rows, cl_cv])  # tau, C_L (kernel), input rate, C_L (momentum)


def _at(rows, tau, column=1):
    i = np.argmin(np.abs(rows[:, 0] - tau))
    return rows[i, column], rows[i, 2]


@pytest.mark.parametrize("frame", ["lab", "translating"])
def test_plunge_piston_lift_coarse(frame):
    """Reference: Lomax's indicial lift (anchors.md), 10% at t = 0.02 after the start; in the
    translating frame the plate stays on its nodes and the fluid is accelerated instead (the
    far field's -h_dot, the inertial force -rho h_ddot, the lift's -2 h_ddot M)."""
    rows = _impulsive_start("plunge", 0.2, t_after=0.05, frame=frame)
    for column in (1, 3):  # the body kernel and the momentum balance
        cl, hd = _at(rows, 0.02, column)
        name = ("", "kernel", "", "momentum")[column]
        print(f"coarse plunge {frame} {name}: DNS/theory "
              f"{cl / (-lomax_plunge(0.02, 0.2) * hd):.3f}")  # fmt: skip
        assert cl == pytest.approx(-lomax_plunge(0.02, 0.2) * hd, rel=0.10), column


@pytest.mark.parametrize("mach", [0.05, 0.5])
def test_mach_range_ends_run_and_scale_like_piston_theory(mach):
    """The issue's Mach range [0.05, 0.5], both ends, first-order BDIM, a mode-1 velocity step on
    a coarse grid (dx_min 0.02): the run stays finite and the lift follows piston theory's
    -(8/(pi M)) W_dot in sign and 1/M scaling.  At this resolution the ratio is 0.83 (M = 0.05)
    and 0.69 (M = 0.5); [0.5, 1.1] checks scaling, the 10 % accuracy is
    `test_piston_theory_default_grid`'s (dx_min 0.005)."""
    rows = _impulsive_start("mode1", mach, nx=96, ny=80, dx_min=0.02, t_after=0.05)
    assert np.isfinite(rows).all()
    cl, wd = _at(rows, 0.02, 3)
    assert 0.5 < cl / (-8.0 / (np.pi * mach) * wd) < 1.1


def test_even_mode_has_no_piston_lift():
    """Reference: piston theory, mode 2's upward and downward halves cancel (C_L(0+) = 0)."""
    rows = _impulsive_start("mode2", 0.2, t_after=0.05)
    odd_scale = 8.0 / (np.pi * 0.2) * 0.01  # mode 1's piston lift at the same rate
    assert np.abs(rows[rows[:, 0] > 0, 1]).max() < 0.02 * odd_scale


def test_lift_response_is_linear_in_amplitude():
    """numerics.md: +W and -W give opposite lift, 2W twice the lift (well under model error).

    -W is the mirror image of +W, so C_L(-W) = -C_L(W) to round-off (all even powers cancel);
    the remaining cubic nonlinearity of this pulse (W_dot up to 0.08 U) must stay well under
    the 1% pulse-reproduction error the identification claims: measured 0.22% of the peak."""
    out = {}
    for amp in (1.0, -1.0, 2.0):
        g = plate_grid(extent=12.0, nx=64, ny=56, dx_min=0.03)
        man = maneuver_from_dict({"kind": "linear_ramp", "w_max": 0.0017453 * amp, "a": 100.0,
                                  "t1": 0.05, "t2": 0.06})  # fmt: skip
        s = Solver(g, Gas(), PlateBody(thickness=0.009, eps=0.06, inputs={"mode1": man}),
                   sponge_width=2.5, sponge_strength=5.0)  # fmt: skip
        s.apply_body(s.q, 0.0)
        cls = []
        while s.t < 0.6:
            s.step(min(s.stable_dt(), man.dt_limit(s.t), 0.6 - s.t + 1e-15))
            cls.append(s.forces()[1])
        out[amp] = np.array(cls)
    scale = np.abs(out[1.0]).max()
    assert np.abs(out[1.0] + out[-1.0]).max() < 1e-9 * scale
    nonlinear = np.abs(out[2.0] - 2 * out[1.0]).max() / (2 * scale)
    print(f"linearity: cubic part {100 * nonlinear:.3f} % of the peak")
    assert nonlinear < 0.005


@pytest.mark.physics
@pytest.mark.parametrize("mach", [0.2, 0.3])
@pytest.mark.parametrize("label", ["plunge", "mode1"])
def test_piston_theory_default_grid(label, mach):
    """Reference: piston theory / Lomax (anchors.md): plunge C_L = -(4/M) h_dot, mode 1
    C_L = -(8/(pi M)) W_dot right after the start; 10% at t = 0.02 (within 0.12 M/(1+M))."""
    rows = _impulsive_start(label, mach, nx=300, ny=240, dx_min=0.005, t_after=0.05)
    for column in (1, 3):  # the body kernel and the momentum balance
        cl, wd = _at(rows, 0.02, column)
        theory = -(lomax_plunge(0.02, mach) if label == "plunge" else 8.0 / (np.pi * mach)) * wd
        print(
            f"piston {label} M={mach} {('', 'kernel', '', 'momentum')[column]}: {cl / theory:.3f}"
        )
        assert cl == pytest.approx(theory, rel=0.10), column


# ----------------------------------------------------------------------------- acoustics
@pytest.mark.physics
def test_acoustic_pulse_speed_and_echo():
    """Reference: the speed of sound a = 1/M (exact).  A Gaussian pressure pulse in the free
    stream: time of flight between probes at r = 1.5 and r = 3.5 upstream/downstream (peak times
    refined by a parabola through the three samples around the maximum) gives a - U and a + U
    within 1%; after the pulse has left, the pressure left in the inner 12c x 12c is below 1% of
    the pulse amplitude at r = 4.  The probes stay where the stretched grid resolves the
    pulse (width 0.5, >= 8 cells): further out, dispersion of the coarse cells slows it."""
    gas = Gas(reynolds=1e4, mach=0.2)
    g = plate_grid(extent=30.0, nx=200, ny=200, dx_min=0.03)
    X, Y = np.meshgrid(g.x, g.y, indexing="ij")
    p = gas.p_inf * (1 + 1e-3 * np.exp(-((X - 0.5) ** 2 + Y**2) / 0.5**2))
    rho = (p / gas.p_inf) ** (1 / gas.gamma)
    s = Solver(g, gas, q=conserved_numpy(rho, np.ones_like(X), 0 * X, p, gas),
               sponge_width=5.0, sponge_strength=5.0, filter_sigma=0.1)  # fmt: skip
    j0 = np.argmin(np.abs(g.y))
    radii = (-3.5, -1.5, 1.5, 3.5)
    probes = {r: (np.argmin(np.abs(g.x - 0.5 - r))) for r in radii}
    jr = np.argmin(np.abs(g.y - 4.0))
    ic = np.argmin(np.abs(g.x - 0.5))
    inner = (np.abs(g.x - 0.5) < 6)[:, None] & (np.abs(g.y) < 6)[None, :]
    ts, rec, side, late = [], [], [], []

    def pressure(q):
        return (gas.gamma - 1) * (q[3] - 0.5 * (q[1] ** 2 + q[2] ** 2) / q[0]) - gas.p_inf

    while s.t < 12.0:
        s.step(s.stable_dt())
        q = s.q
        col = q[:, list(probes.values()), j0]
        pc = (gas.gamma - 1) * (col[3] - 0.5 * (col[1] ** 2 + col[2] ** 2) / col[0]) - gas.p_inf
        ts.append(s.t)
        rec.append(pc)
        side.append(pressure(q[:, ic : ic + 1, jr : jr + 1])[0, 0])
        if s.t > 5.0 and s.step_count % 10 == 0:
            late.append(np.abs(pressure(q)[inner]).max())
    ts, rec = np.array(ts), np.array(rec)

    def peak_time(y):
        k = int(np.argmax(y))
        y0, y1, y2 = y[k - 1 : k + 2]
        h = 0.5 * (ts[k + 1] - ts[k - 1])
        return ts[k] + h * 0.5 * (y0 - y2) / (y0 - 2 * y1 + y2)

    arrival = {r: peak_time(rec[:, k]) for k, r in enumerate(probes)}
    dist = {r: g.x[i] - 0.5 for r, i in probes.items()}
    up = (dist[-1.5] - dist[-3.5]) / (arrival[-3.5] - arrival[-1.5])
    down = (dist[3.5] - dist[1.5]) / (arrival[3.5] - arrival[1.5])
    print(f"a-U {up:.4f} (exact {gas.a_inf - 1}), a+U {down:.4f}, echo {max(late) / max(side):.2e}")
    assert up == pytest.approx(gas.a_inf - 1.0, rel=0.01)
    assert down == pytest.approx(gas.a_inf + 1.0, rel=0.01)
    assert max(late) < 0.01 * max(side)


# ----------------------------------------------------------------------------- cylinder
@pytest.mark.physics
def test_cylinder_re100_m02():
    """Reference (anchors.md): body-fitted compressible M = 0.2: St 0.165, mean C_D 1.365,
    C_L amplitude 0.331.  Tolerances from the issue: St 3%, C_D 5%, C_L amplitude 10%.
    Resolution: D/dx_min = 40, 60D x 60D domain, 300 x 260 nodes, BDIM kernel 2 cells."""
    D = 1.0
    dx = D / 40
    x = stretched_coordinates(-30.0, 30.0, 300, [-0.5, 0.5, 3.0], dx)
    y = stretched_coordinates(-30.0, 30.0, 260, [-0.5, 0.5], dx)
    g = grid_from_coordinates(x, 0.5 * (y - y[::-1]))
    gas = Gas(reynolds=100.0, mach=0.2)
    body = CylinderBody(radius=0.5 * D, eps=2 * dx)
    X, Y = np.meshgrid(g.x, g.y, indexing="ij")
    q = gas.free_stream()[:, None, None] * np.ones((1,) + g.shape)
    q[2] += 0.05 * np.exp(-((X - 2) ** 2 + Y**2))  # seed the instability
    s = Solver(g, gas, body, sponge_width=8.0, sponge_strength=5.0, q=q)
    t, cl, cd = [], [], []
    while s.t < 200.0:
        s.step(s.stable_dt())
        if s.step_count % 10 == 0 and s.t > 120.0:
            f = s.forces()
            t.append(s.t)
            cd.append(f[0])
            cl.append(f[1])
    t, cl, cd = map(np.array, (t, cl, cd))
    # shedding period from interpolated upward zero crossings (an FFT of an 80-unit record
    # resolves the frequency only to 1/80 = 8% of St)
    y = cl - cl.mean()
    k = np.where((y[:-1] < 0) & (y[1:] >= 0))[0]
    tc = t[k] - y[k] * (t[k + 1] - t[k]) / (y[k + 1] - y[k])
    st = D / np.mean(np.diff(tc))
    amp = 0.5 * (cl.max() - cl.min())
    print(f"cylinder: St {st:.4f}, mean C_D {cd.mean():.4f}, C_L amplitude {amp:.4f}")
    assert st == pytest.approx(0.165, rel=0.03)
    assert cd.mean() == pytest.approx(1.365, rel=0.05)
    assert amp == pytest.approx(0.331, rel=0.10)


@pytest.mark.physics
def test_gust_reaches_the_plate_position_as_prescribed():
    """The sponge-imposed 1 - cos gust (control.gust of the default config) on the coarse grid
    (config/coarse.yaml, where it was measured) without a body: at the plate's leading edge its
    transverse velocity follows the frozen gust v_g(0, t), the state starting with the gust's
    part inside the domain as a run does. Reference: the exact inviscid solution (a v(x - U t)
    wave is divergence-free). Tolerances: peak 10 % (viscous decay over the 3-9 c travelled at
    Re 100, nu k^2 t ~ 0.01-0.03 for the gust's wavenumber, the stretched grid's 0.2-0.8 c
    cells, the imposition in the sponge's ramp), rms difference 5 % of the amplitude, timing
    0.2 c/U. Measured: 0.969, 1.9 %, 0.00 (the front at x = -12, imposed by the sponge alone:
    0.94, 2.5 %, 0.03)."""
    from conftest import ROOT, load_campaign

    from flexwing import cases
    from flexwing.dns.bdim import NoBody
    from flexwing.dns.case import validate_case
    from flexwing.dns.setup import build_solver

    cfg = load_campaign(ROOT / "config" / "coarse.yaml")
    g = cfg["control"]["gust"]
    case = validate_case(cases.gust_open_case(cfg, "0.2"))
    s = build_solver(case, with_inputs=False)
    s.body = NoBody()
    s.superpose_gust()  # as a run starts (`run.run_forced`)
    i0, j0 = int(np.argmin(np.abs(s.grid.x))), int(np.argmin(np.abs(s.grid.y)))
    t_end = g["x_start"] * -1 + g["length"] + 2.0
    ts, v = [], []
    while s.t < t_end:
        s.step(min(s.stable_dt(), t_end - s.t))
        if s.step_count % 10 == 0:
            ts.append(s.t)
            v.append(s.q[2, i0, j0] / s.q[0, i0, j0])
    ts, v = np.array(ts), np.array(v)
    frozen = np.array([s.gust.v(s.grid.x[i0], t) for t in ts])
    amp = g["amplitude"]
    rms, lag = np.sqrt(np.mean((v - frozen) ** 2)), ts[v.argmax()] - ts[frozen.argmax()]
    print(f"gust at the leading edge: peak {v.max() / amp:.4f} of w_g, rms difference "
          f"{rms / abs(amp):.4f} of w_g, timing {lag:+.4f}")  # fmt: skip
    assert v.max() == pytest.approx(amp, rel=0.10)
    assert rms < 0.05 * abs(amp)
    assert abs(ts[v.argmax()] - ts[frozen.argmax()]) < 0.2
