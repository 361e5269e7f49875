"""How many base periods a multisine run must be fitted over: Bode points per fit window.

An analysis of DNS output, not a timing. A multisine run made with ``sine.fit_periods: 2``
(the ramp over one base period, then two) holds, as its prefix, the run that
``fit_periods: 1`` makes: the same input, the same steps. This script fits every frequency of
each run over

- ``two``: the last two base periods (what the run was made for),
- ``first``: the first base period after the ramp, the only window of a ``fit_periods: 1`` run,
- ``last``: the last base period,

with `flexwing.validation.multisine_response`, and prints the changes of C_L / W_ddot between
them: first against two (what ``fit_periods: 1`` changes) and last against first (how much the
slow transient still moves a one-period fit from one period to the next).

Usage, on the default campaign's multisine runs made with two fit periods:
  snakemake --cores 2 results/dns/M0.2/multisine/mode{1,2,3}.nc --config 'sine={fit_periods: 2}'
  python benchmarks/multisine_periods.py results/dns/M0.2/multisine/mode*.nc \
      --omega 0.5,1,2,4 --out docs/results/default/multisine_periods.csv
"""

from __future__ import annotations

import argparse
import csv
import math

import numpy as np
import xarray as xr

from flexwing.maneuvers import base_frequency
from flexwing.runtime import configure
from flexwing.validation.frequency import multisine_response


def _change(new: dict, ref: dict) -> tuple[float, float]:
    """|H_new / H_ref| - 1 and the phase of H_new / H_ref in degrees (H = C_L / W_ddot)."""
    ratio = new["H_Wddot"] / ref["H_Wddot"]
    return abs(ratio) - 1, math.degrees(np.angle(ratio))


def window_rows(ds: xr.Dataset, omegas: list[float]) -> list[dict]:
    """One row per frequency: |H| and phase over the three windows, and their changes."""
    period = 2 * math.pi / base_frequency(omegas)
    t_end = float(ds["time"].values[-1])
    two = multisine_response(ds, omegas, 2)
    last = multisine_response(ds, omegas, 1)
    first = multisine_response(ds.sel(time=slice(None, t_end - period + 1e-9)), omegas, 1)
    rows = []
    for a, b, c in zip(two, first, last, strict=True):
        row = {
            "input": a["input"],
            "omega": a["omega"],
            "magnitude_two": a["magnitude"],
            "phase_deg_two": a["phase_deg"],
            "first_window": f"{b['t_start']:.3f}-{b['t_stop']:.3f}",
        }
        row["first_vs_two_mag"], row["first_vs_two_phase_deg"] = _change(b, a)
        row["last_vs_first_mag"], row["last_vs_first_phase_deg"] = _change(c, b)
        rows.append(row)
    return rows


def main(argv=None):
    configure()  # the entry point's process-wide settings (flexwing.runtime), first
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("runs", nargs="+", help="multisine DNS files (fit_periods 2)")
    ap.add_argument("--omega", required=True, help="the run's frequencies, comma-separated")
    ap.add_argument("--out", help="CSV to write")
    args = ap.parse_args(argv)
    omegas = [float(w) for w in args.omega.split(",")]
    rows = [r for path in args.runs for r in window_rows(xr.load_dataset(path), omegas)]
    for r in rows:
        print(
            f"{r['input']} omega {r['omega']:g}: first vs two {r['first_vs_two_mag']:+.2e}, "
            f"{r['first_vs_two_phase_deg']:+.3f} deg; last vs first "
            f"{r['last_vs_first_mag']:+.2e}, {r['last_vs_first_phase_deg']:+.3f} deg"
        )
    keys = ("first_vs_two_mag", "first_vs_two_phase_deg", "last_vs_first_mag",
            "last_vs_first_phase_deg")  # fmt: skip
    worst = {k: max(abs(r[k]) for r in rows) for k in keys}
    print("RESULT " + " ".join(f"{k}={v:.3g}" for k, v in worst.items()))
    if args.out:
        with open(args.out, "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=list(rows[0]))
            w.writeheader()
            w.writerows(rows)


if __name__ == "__main__":
    main()
