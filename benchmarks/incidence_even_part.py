"""The even-order part of the pulse response at a base incidence, and the model identified from
the odd part of a +-W pulse pair.

At zero incidence the reflection y -> -y maps W to -W and the lift to its negative, so the
response has no even-order part; at alpha0 != 0 it does. This runs the identification pulse of
each input with -W from the incidence sweep's base flow, beside the sweep's +W pulse (same case
otherwise), and reports the even part (r + n)/2 against the response r (whole record, and after
the fast part, t > 1), and the pulse identification (`sysid.identify_pulse`, the campaign's
options) on +W alone and on the odd part (r - n)/2. Writes one CSV row per input.

    snakemake incidence_sweep --cores 2 --configfile config/incidence.yaml   # first
    python benchmarks/incidence_even_part.py --point 0.2_a6 --inputs mode2 mode3 \\
        --results results --out docs/results/incidence/even_part.csv

(2 pulses of 30 c/U on the default grid, about 3 min each on 2 threads; `--kept DIR` reuses
-W runs already made, `flexwing dns` of the same cases.)
"""

from __future__ import annotations

import argparse
import sys
import tempfile
from pathlib import Path

import numpy as np
import pandas as pd
import xarray as xr

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))

from conftest import load_campaign  # noqa: E402

from flexwing import cases  # noqa: E402
from flexwing.dns.run import run_forced  # noqa: E402
from flexwing.runtime import configure  # noqa: E402
from flexwing.sysid import identify_pulse, odd_part  # noqa: E402


def _negative_pulse(case: dict, base: Path, label: str, kept: Path | None) -> xr.Dataset:
    """The -W pulse of one input (`cases.pulse_case` with sign -1), in memory: read
    from ``kept/{label}.nc`` when that holds it (an earlier run of the same case, checked by
    its W), else run."""
    path = None if kept is None else kept / f"{label}.nc"
    if path is not None and path.exists():
        with xr.open_dataset(path) as ds:
            run = ds.load()
        if not np.isclose(
            float(run["W"].sel(input=label).values[-1]), case["inputs"][label]["w_max"]
        ):
            raise ValueError(f"{path} is not the -W pulse of {label}")
        return run
    with tempfile.TemporaryDirectory() as d:
        out = Path(d) / f"{label}.nc"
        run_forced(case, out, base)
        with xr.open_dataset(out) as ds:
            return ds.load()


def _row(point, label, plus: xr.Dataset, minus: xr.Dataset, options: dict) -> dict:
    odd = odd_part(plus, minus)  # checks the pair; its even_fraction is over the whole record
    late = plus["time"].values > 1.0
    even = plus["cl"].values - odd["cl"].values
    m_plus = identify_pulse(plus, **options)
    m_odd = identify_pulse(odd, **options)
    return {
        "point": point, "input": label,
        "even_fraction": odd.attrs["even_fraction"],
        "even_fraction_after_1": float(
            np.linalg.norm(even[late]) / np.linalg.norm(plus["cl"].values[late])
        ),
        "C_W_plus": m_plus.C_W, "C_Wdot_plus": m_plus.C_Wdot, "order_plus": m_plus.order,
        "pulse_error_plus": float(m_plus.diagnostics["pulse_error"]),
        "C_W_odd": m_odd.C_W, "C_Wdot_odd": m_odd.C_Wdot, "order_odd": m_odd.order,
        "pulse_error_odd": float(m_odd.diagnostics["pulse_error"]),
    }  # fmt: skip


def main() -> None:
    configure()  # the entry point's process-wide settings (flexwing.runtime), first
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--point", default="0.2_a6", help="operating point tag (M0.2_a6: 0.2_a6)")
    ap.add_argument("--inputs", nargs="+", default=["mode2", "mode3"])
    ap.add_argument("--results", type=Path, default=ROOT / "results", help="the sweep's results")
    ap.add_argument("--out", type=Path, required=True, help="CSV to write")
    ap.add_argument("--kept", type=Path, help="folder of earlier -W runs ({input}.nc) to reuse")
    args = ap.parse_args()
    config = load_campaign(ROOT / "config" / "incidence.yaml")
    options = {k: v for k, v in config["sysid"].items() if k != "order"}
    base = args.results / "dns" / f"M{args.point}" / "baseflow.nc"
    rows = []
    for label in args.inputs:
        case = cases.pulse_case(config, args.point, label, sign=-1.0)
        minus = _negative_pulse(case, base, label, args.kept)
        with xr.open_dataset(
            args.results / "dns" / f"M{args.point}" / "pulse" / f"{label}.nc"
        ) as p:
            rows.append(_row(args.point, label, p.load(), minus, options))
    table = pd.DataFrame.from_records(rows)
    table.to_csv(args.out, index=False)
    print(table.to_string(index=False))


if __name__ == "__main__":
    main()
