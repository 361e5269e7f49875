"""Where a DNS step's time goes, on 1 and on all threads, and what that says about more threads.

The kernels one full step calls (stage right-hand sides, RKL2 stages, primitives,
y-derivatives, filter, blend geometry and blend, stability scan) are counted during a step and
their arguments captured; each kernel is then timed alone, called back to back on copies of
those arguments (the best of 5 blocks). Timing them inside the step instead would put Python
between the kernels, and on 2 threads every such gap lets OpenMP's second thread fall asleep
(docs/performance.md): the phases would measure the instrument. The step itself is timed
unwrapped; what the kernels alone do not account for ("other") is the Python between them, the
threads' wake-ups, the whole-field copies and the cache misses a kernel meets in the step and
not when it runs again on the same arrays. The same runs on 1 thread and on all numba
threads. Per phase the speed-up gives its Amdahl serial share s (T_n / T_1 = s + (1 - s) / n),
and the step's projected speed-up at 16 and 64 threads adds the phases' projected times.

Usage: python benchmarks/step_phases.py [--nx 200 --ny 160 --dx-min 0.004 --extent 30
       --viscous rkl2 --steps 40]
Last line: RESULT grid=... threads=... us_per_step_1t=... us_per_step_nt=... serial_share=...
speedup_16=... speedup_64=...
"""

from __future__ import annotations

import argparse
import collections
import functools

import numba
from dns_throughput import best_time, make_solver  # make_solver: a sine-deflecting plate

from flexwing.dns import kernels as K
from flexwing.dns import solver as S
from flexwing.runtime import configure

# kernels reached through the solver module's namespace: (module, name)
PHASES = {
    "rhs_stage": (K, "rhs_stage"),
    "viscous_stage": (K, "viscous_stage"),
    "primitives": (K, "primitives"),
    "y_derivatives": (K, "y_derivatives"),
    "primitives_dy": (K, "primitives_dy"),  # the two above in one pass (shown as primitives)
    "filter": (K, "filter_x"),
    "filter_y": (K, "filter_y"),
    "filter_xy": (K, "filter_xy"),  # the two above in one pass (shown as filter)
    "blend_geometry": (S, "blend_weights"),
    "blend": (S, "blend_apply"),
    "box_indices": (S, "box_indices"),
    "sponge_source": (K, "sponge_source"),
}
MERGE = {
    "filter_y": "filter",
    "filter_xy": "filter",
    "box_indices": "blend_geometry",
    "primitives_dy": "primitives",
}


class Capture:
    """Wraps the kernels (restored by `close`): counts their calls and keeps a copy of the
    arguments of the first call of each."""

    def __init__(self):
        self.calls = collections.Counter()
        self.args: dict[str, tuple] = {}
        self._saved = []
        for label, (mod, name) in PHASES.items():
            f = getattr(mod, name)
            self._saved.append((mod, name, f))
            setattr(mod, name, self._wrap(f, label))

    def _wrap(self, f, label):
        def counted(*a):
            self.calls[label] += 1
            if label not in self.args:
                self.args[label] = (f, tuple(x.copy() if hasattr(x, "copy") else x for x in a))
            return f(*a)

        return counted

    def close(self):
        for mod, name, f in self._saved:
            setattr(mod, name, f)


def profile(s, steps: int) -> tuple[float, dict[str, float], float]:
    """(seconds per step, seconds per step by phase, seconds per output) on the current
    thread count."""
    for _ in range(3):  # compile / warm up
        s.step(s.stable_dt())
    cap = Capture()
    try:
        s.step(s.stable_dt())
    finally:
        cap.close()
    total = best_time(lambda: s.step(s.stable_dt()), steps)
    phases = collections.Counter()
    for label, (f, args) in cap.args.items():
        call = functools.partial(f, *args)
        phases[MERGE.get(label, label)] += cap.calls[label] * best_time(call, 20)
    phases["stability_scan"] = best_time(s.stable_dt, 20)
    phases["other"] = total - sum(phases.values())
    out = best_time(lambda: (s.forces(), s.momentum_balance()), 5)
    return total, dict(phases), out


def serial_share(t1: float, tn: float, n: int) -> float:
    """Amdahl's serial share s from T_n / T_1 = s + (1 - s) / n, clipped to [0, 1]."""
    if n <= 1 or t1 <= 0.0:
        return 1.0
    return min(1.0, max(0.0, (tn / t1 - 1.0 / n) / (1.0 - 1.0 / n)))


def projected(t1: dict[str, float], shares: dict[str, float], n: int) -> float:
    """Seconds per step at n threads, each phase by its own serial share."""
    return sum(t * (shares[k] + (1.0 - shares[k]) / n) for k, t in t1.items())


def main(argv=None):
    configure()  # the entry point's process-wide settings (flexwing.runtime), first
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--nx", type=int, default=200)
    ap.add_argument("--ny", type=int, default=160)
    ap.add_argument("--dx-min", type=float, default=0.004)
    ap.add_argument("--extent", type=float, default=30.0)
    ap.add_argument("--viscous", choices=S.VISCOUS_SCHEMES, default="rkl2")
    ap.add_argument("--steps", type=int, default=40)
    args = ap.parse_args(argv)
    n = numba.config.NUMBA_NUM_THREADS
    s = make_solver(args.nx, args.ny, args.dx_min, args.extent, 1, args.viscous)
    cells = args.nx * args.ny
    numba.set_num_threads(1)
    T1, p1, o1 = profile(s, args.steps)
    numba.set_num_threads(n)
    Tn, pn, on = profile(s, args.steps)
    shares = {k: serial_share(p1[k], pn.get(k, 0.0), n) for k in p1}
    print(
        f"grid {args.nx} x {args.ny} = {cells} cells, dx_min {args.dx_min}, viscous "
        f"{args.viscous} ({s.rkl_stages_max} RKL2 stages per half step); a sine-deflecting plate"
    )
    print(f"{'phase':16s} {'1 thread':>10s} {'share':>6s} {n:>3d} threads {'speed-up':>9s} serial")
    for k in sorted(p1, key=p1.get, reverse=True):
        print(
            f"{k:16s} {1e6 * p1[k]:8.0f}us {100 * p1[k] / T1:5.1f}% {1e6 * pn.get(k, 0):9.0f}us "
            f"{p1[k] / max(pn.get(k, 0), 1e-12):8.2f}x {shares[k]:6.2f}"
        )
    s_step = serial_share(T1, Tn, n)
    print(
        f"{'step':16s} {1e6 * T1:8.0f}us {100.0:5.1f}% {1e6 * Tn:9.0f}us {T1 / Tn:8.2f}x "
        f"{s_step:6.2f}   ({cells / T1:.3e} / {cells / Tn:.3e} cell-steps/s)"
    )
    print(f"forces + momentum balance per output: {1e6 * o1:.0f} us (1 thread), {1e6 * on:.0f} us")
    sp = {m: T1 / projected(p1, shares, m) for m in (16, 64)}
    print(
        f"projected speed-up (Amdahl per phase): {sp[16]:.1f}x at 16 threads, {sp[64]:.1f}x at "
        f"64 (a ceiling: memory bandwidth and the row count per thread, {args.nx - 4} rows, "
        f"are not in it)"
    )
    print(
        f"RESULT grid={args.nx}x{args.ny} threads={n} us_per_step_1t={1e6 * T1:.0f} "
        f"us_per_step_nt={1e6 * Tn:.0f} serial_share={s_step:.3f} speedup_16={sp[16]:.2f} "
        f"speedup_64={sp[64]:.2f}"
    )


if __name__ == "__main__":
    main()
