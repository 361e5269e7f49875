"""Pitch step about the leading edge: the default grid against a finer reference grid.

A 0.1 deg pitch ramp about the leading edge (x_p = 0; linear ramp of eq. 7, a = 100 over
t = 0.05-0.06) at M = 0.1, held to t = 20: the lift's approach to its steady value (Wagner's
function at Re = 100) is the rigid response every model of a deflecting wing contains. Each grid
runs its own base flow and then the step, with the campaign config's body and numerics (or the
overlays given); the rows of the CSV are the lift on a common time base, one column per grid.
The summary line compares each grid with the last one (the reference) over t = 1 to 20: the
mean relative difference of C_L and the largest.

    python benchmarks/pitch_step.py --grid default \\
        --grid s2=config/converged.yaml --out docs/results/rigid/pitch_step.csv

`--grid NAME[=OVERLAY]` adds a grid: the campaign config (`--configfile`, default
config/config.yaml) with the overlay's keys on top (its grid, body and numerics). Runs and base
flows go to `--workdir`; a finished run is reused. `--reference CSV:COLUMN` takes the reference
grid's lift from an earlier table instead of running it again:

    python benchmarks/pitch_step.py --grid default \\
        --reference docs/results/rigid/pitch_step.csv:s2 --out docs/results/rigid/pitch_step.csv
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]


def _case(files, mach, t_end, dt_output, frame):
    from flexwing.cases import pitch_step_cases
    from flexwing.config import load_config

    config, _ = load_config(
        *files, schema=ROOT / "workflow/schemas/config.schema.yaml", studies=ROOT / "config/studies"
    )
    base, forced = pitch_step_cases(config, mach, t_end, dt_output)
    if frame:
        base["body"]["frame"] = forced["body"]["frame"] = frame
    return base, forced


def main(argv=None) -> int:
    from flexwing.runtime import configure

    configure()  # the entry point's process-wide settings (flexwing.runtime), first
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("--configfile", default=str(ROOT / "config/config.yaml"))
    p.add_argument("--grid", action="append", required=True, help="NAME[=OVERLAY]")
    p.add_argument("--mach", type=float, default=0.1)
    p.add_argument("--t-end", type=float, default=20.0)
    p.add_argument("--dt-output", type=float, default=0.05)
    p.add_argument("--frame", default=None, help="body frame for every grid (default: config's)")
    p.add_argument("--out", required=True)
    p.add_argument("--workdir", default="results/pitch_step")
    p.add_argument("--reference", help="CSV:COLUMN, a grid's lift from an earlier table (same "
                   "times), appended last as the reference instead of run again")  # fmt: skip
    args = p.parse_args(argv)

    import pandas as pd

    from flexwing.dns.run import run_baseflow, run_forced

    work = Path(args.workdir)
    work.mkdir(parents=True, exist_ok=True)
    table = {}
    for spec in args.grid:
        name, _, overlay = spec.partition("=")
        files = [args.configfile] + ([overlay] if overlay else [])
        base_case, case = _case(files, args.mach, args.t_end, args.dt_output, args.frame)
        base, run = work / f"{name}_base.nc", work / f"{name}_step.nc"
        if not base.exists():
            run_baseflow(base_case, base, log=sys.stderr)
        if not run.exists():
            run_forced(case, run, base, log=sys.stderr)
        import xarray as xr

        with xr.open_dataset(run) as ds:
            table["time"] = ds["time"].values
            table[name] = ds["cl"].values
            print(f"{name}: {ds.attrs['grid_nx']} x {ds.attrs['grid_ny']}, dx_min "
                  f"{ds.attrs['grid_dx_min']:.5g}, frame {ds.attrs['body_frame']}")  # fmt: skip
    names = [s.partition("=")[0] for s in args.grid]
    if args.reference:
        path, _, column = args.reference.rpartition(":")
        earlier = pd.read_csv(path)
        if not np.allclose(earlier["time"].to_numpy(), table["time"]):
            raise SystemExit(f"{path}: not on this run's output times")
        table[column] = earlier[column].to_numpy()
        names.append(column)
    df = pd.DataFrame(table)
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    df.to_csv(out, index=False)
    ref = df[names[-1]].to_numpy()
    window = (df["time"] >= 1.0) & (df["time"] <= args.t_end)
    for name in names[:-1]:
        rel = df[name].to_numpy()[window] / ref[window] - 1.0
        print(f"{name} against {names[-1]} over t = 1-{args.t_end:g}: mean {np.mean(rel):+.4f}, "
              f"largest {rel[np.argmax(abs(rel))]:+.4f}")  # fmt: skip
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
