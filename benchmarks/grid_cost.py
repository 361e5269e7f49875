"""Projected wall time of the default campaign on another grid, from the measured cost of a step.

For each grid given, two of the campaign's cases (config/config.yaml with the grid and solver
options) are built and a block of full steps timed on one thread (the campaign runs one-thread
DNS jobs side by side): the mode-1 pulse after its input has passed (the body at rest: its
blend geometry is computed once, `Solver._geometry`), and the mode-1 multisine (the body
moving: the geometry of two body times per step). Each block ends with the forces and the
momentum balance the run records at its outputs, timed apart and counted per output. The
projection is the campaign's simulated time (3 pulses to t_end at the rest cost, the sine runs
or one multisine run per mode and the maneuver at the moving cost) times the steps per unit
time times the seconds per step, over the cores given, plus the base flow and the fixed part of
the campaign measured on the default grid (numba compilation, ERA, figures).

Usage:
  python benchmarks/grid_cost.py --grid 200,160,0.015 --grid 200,160,0.004,align \
      [--rkl2 [--rebalanced]] [--step-independent] [--cores 2] [--fixed-s 110] [--baseflow-s 47]
Last line per grid: RESULT grid=... dt=... ms_per_step=... ms_per_step_moving=...
campaign_min_single=... campaign_min_multisine=...
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numba
import yaml
from dns_throughput import best_time

from flexwing import cases
from flexwing.config import merge, prepare
from flexwing.dns.case import validate_case
from flexwing.dns.setup import build_solver
from flexwing.maneuvers import base_frequency
from flexwing.runtime import configure

ROOT = Path(__file__).resolve().parents[1]


def simulated_time(config) -> dict[str, float]:
    """Simulated time (c/U) of the campaign's DNS runs, by kind."""
    n_in = len(config["modes"]) + len(config["rigid"])
    omegas = config["sine"]["omega"]
    single = sum(cases.sine_t_end(config, w) for w in omegas)
    multi = cases.sine_t_end(config, base_frequency(omegas))
    man = sum(m["t_end"] for m in config["maneuvers"].values())
    return {
        "pulse": n_in * config["pulse"]["t_end"],
        "single": n_in * single,
        "multisine": n_in * multi,
        "maneuver": man,
    }


def step_cost(case: dict, t_start: float, steps: int) -> tuple[float, float, float]:
    """(dt, seconds per step, seconds per output) of `case` from time t_start: the best of 3
    blocks of `steps` steps, and the forces and momentum balance recorded at an output."""
    s = build_solver(validate_case(case))
    s.apply_body(s.q, 0.0)
    s.t = t_start
    sec = best_time(lambda: s.step(s.stable_dt()), steps, blocks=3)
    out = best_time(lambda: (s.forces(), s.momentum_balance()), 5, blocks=1)
    return s.stable_dt(), sec, out


def outputs(config) -> dict[str, float]:
    """Outputs per unit time of the pulse runs and of the others (their dt_output)."""
    p = config["pulse"]
    fine = p["t_fine"] / p["dt_output_fine"] + (p["t_end"] - p["t_fine"]) / p["dt_output"]
    return {"pulse": fine / p["t_end"], "other": 1.0 / config["sine"]["dt_output"]}


def main(argv=None):
    configure()  # the entry point's process-wide settings (flexwing.runtime), first
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--grid", action="append", required=True, help="nx,ny,dx_min[,align]")
    ap.add_argument("--rkl2", action="store_true")
    ap.add_argument("--step-independent", action="store_true")
    ap.add_argument("--rebalanced", action="store_true", help="RKL2 with the rebalanced split")
    ap.add_argument("--cores", type=int, default=2)
    ap.add_argument("--steps", type=int, default=40)
    ap.add_argument("--fixed-s", type=float, default=110.0, help="compilation, ERA, figures")
    ap.add_argument("--baseflow-s", type=float, default=47.0)
    args = ap.parse_args(argv)
    numba.set_num_threads(1)
    with open(ROOT / "config" / "config.yaml") as fh:
        base = yaml.safe_load(fh)
    solver = {}
    if args.rkl2:
        solver["viscous"] = "rkl2"
    if args.step_independent:
        solver["step_independent"] = True
    if args.rebalanced:
        solver["split"] = "rebalanced"
    for spec in args.grid:
        parts = spec.split(",")
        grid = {"nx": int(parts[0]), "ny": int(parts[1]), "dx_min": float(parts[2])}
        if len(parts) > 3 and parts[3] == "align":
            grid["align_edges"] = True
        config = merge(base, {"grid": grid, "solver": solver})
        prepare(
            config,
            ROOT / "workflow" / "schemas" / "config.schema.yaml",
            ROOT / "config" / "studies",
        )
        mach = config["mach"][0]
        dt, sec, out_s = step_cost(cases.pulse_case(config, mach, "mode1"), 1.0, args.steps)
        moving = cases.multisine_case(config, mach, "mode1")
        dt_m, sec_m, _ = step_cost(moving, 5.0, args.steps)
        t, n_out = simulated_time(config), outputs(config)
        rest = sec / dt + n_out["pulse"] * out_s  # seconds per unit time, body at rest
        move = sec_m / dt_m + n_out["other"] * out_s  # and moving
        common = t["pulse"] * rest + t["maneuver"] * move
        single = (common + t["single"] * move) / args.cores
        multi = (common + t["multisine"] * move) / args.cores
        extra = args.fixed_s + args.baseflow_s
        print(
            f"RESULT grid={spec} dt={dt:.3e} ms_per_step={1e3 * sec:.2f} "
            f"ms_per_step_moving={1e3 * sec_m:.2f} ms_per_output={1e3 * out_s:.2f} "
            f"s_per_unit_time={rest:.2f} s_per_unit_time_moving={move:.2f} "
            f"campaign_min_single={(single + extra) / 60:.1f} "
            f"campaign_min_multisine={(multi + extra) / 60:.1f}"
        )


if __name__ == "__main__":
    main()
