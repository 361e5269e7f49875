"""Sub-cell scan: the plate held at rigid offsets of a fraction of the smallest cell.

Physics says a held translation carries no lift and a held shape's lift does not change when the
shape is translated; on the grid, both depend on where the surfaces sit between nodes unless the
body frame takes the translation (docs/dns.md, "Sub-cell consistency"). Each row is one steady
run (`flexwing.dns.run.run_steady`, started from the campaign's base flow of the same body and
numerics) of the campaign `--configfile`s' base-flow case:

    python benchmarks/subcell_scan.py --tag base --body '{"frame": "lab"}' \
        --offsets 0.125 0.25 0.375 0.5 --out docs/results/subcell/subcell_scan.csv
    python benchmarks/subcell_scan.py --tag o0 --body '{"bdim_order": 0, "frame": "lab"}' ...
    python benchmarks/subcell_scan.py --tag nofilt --overrides '{"numerics": {"filter_sigma": 0}}'
    python benchmarks/subcell_scan.py --tag zm1 --input mode1 --body '{"frame": "lab"}' ...
    python benchmarks/subcell_scan.py --out docs/results/subcell/subcell_scan.csv --plot fig.png

`--input plunge` holds the plunge h = offset x dx_min; `--input modeK` holds mode K at the pulse's
amplitude with the plunge offset x dx_min - m_K W, so that the shape's chord-mean displacement
is the offset (m_K the mean of sin(K pi x)). Rows are appended to `--out` (CSV); the runs' files
stay in `--workdir`.
"""

from __future__ import annotations

import argparse
import copy
import csv
import hashlib
import json
import math
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
FIELDS = ["tag", "input", "offset_cells", "plunge", "value", "body", "overrides", "dx_min",
          "cl_cv", "cl_kernel", "cd_cv", "cd_kernel", "cl_cv_spread", "wall_s"]  # fmt: skip


def _cases(args):
    from flexwing.cases import baseflow_case
    from flexwing.config import load_config

    files = args.configfile or [str(ROOT / "config/config.yaml")]
    config, _ = load_config(
        *files, schema=ROOT / "workflow/schemas/config.schema.yaml", studies=ROOT / "config/studies"
    )
    case = baseflow_case(config, config["mach"][0])
    case["body"].update(json.loads(args.body))
    for section, over in json.loads(args.overrides).items():
        case.setdefault(section, {}).update(over)
    case["run"] = {**case.get("run", {}), "progress_seconds": 60.0}
    return config, case


LABELS = {
    "base": "lab frame: the default (kernel 2 cells, first order)",
    "q4": "cell-averaged kernel moments (4 x 4 Gauss)",
    "o0": "zeroth-order blend",
    "k15": "kernel 1.5 cells",
    "k3": "kernel 3 cells",
    "thick": "solid core (h_eff 4 cells)",
    "nofilt": "no filter",
    "stepind": "step-independent blend",
    "cfl04": "CFL 0.4",
    "frame": "translating frame",
    "mapped": "mapped frame",
}


def plot(table: str, out: str) -> None:
    """The scan's figure: the held plunge's momentum-balance lift per unit displacement against
    the offset, one line per variant (the lab frame), and the translating frame's."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import pandas as pd

    df = pd.read_csv(table)
    df = df[(df["input"] == "plunge") & (df["offset_cells"] > 0)]
    fig, ax = plt.subplots(figsize=(7.0, 4.2), constrained_layout=True)
    for tag, g in df.groupby("tag", sort=False):
        g = g.sort_values("offset_cells")
        style = "o-" if len(g) > 3 else "s--"
        label = LABELS.get(tag, tag)
        ax.plot(g["offset_cells"], g["cl_cv"] / g["plunge"], style, ms=4, label=label)
    ax.axhline(0.0, color="k", lw=0.6)
    ax.set_xlabel("held plunge h / dx_min (offset of the plate between nodes)")
    ax.set_ylabel("C_L / h (momentum balance)")
    ax.set_xlim(0.0, 1.0)
    ax.legend(fontsize=6.5, ncol=2, loc="lower left")
    fig.savefig(out, dpi=150)


def main(argv=None) -> int:
    from flexwing.runtime import configure

    configure()  # the entry point's process-wide settings (flexwing.runtime), first
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("--configfile", action="append", help="campaign config (repeat to overlay)")
    p.add_argument("--tag", default="scan", help="the variant's name in the table")
    p.add_argument("--input", default="plunge", help="plunge or modeK (default plunge)")
    p.add_argument("--offsets", type=float, nargs="+", help="in cells of dx_min")
    p.add_argument("--body", default="{}", help="JSON overrides of the case's body block")
    p.add_argument(
        "--overrides", default="{}", help='JSON {section: overrides}, e.g. {"time": {"cfl": 0.4}}'
    )
    p.add_argument("--out", required=True, help="CSV to append the rows to")
    p.add_argument("--workdir", default="results/subcell", help="where the runs' files go")
    p.add_argument("--base", help="the base flow to start from (default: made in --workdir)")
    p.add_argument("--plot", metavar="PNG", help="only draw the figure of the table --out")
    args = p.parse_args(argv)
    if args.plot:
        plot(args.out, args.plot)
        return 0

    from flexwing.dns.case import validate_case
    from flexwing.dns.run import run_baseflow, run_steady
    from flexwing.dns.setup import build_grid
    from flexwing.labels import mode_number

    config, case = _cases(args)
    work = Path(args.workdir)
    work.mkdir(parents=True, exist_ok=True)
    # the base flow of the plate at rest: the same in either frame (H = 0 without inputs)
    body = {k: v for k, v in case["body"].items() if k != "frame"}
    key = json.dumps({**{k: v for k, v in case.items() if k != "inputs"}, "body": body},
                     sort_keys=True)  # fmt: skip
    base = work / f"base_{hashlib.sha256(key.encode()).hexdigest()[:12]}.nc"
    if args.base:
        base = Path(args.base)
    elif not base.exists():
        run_baseflow(copy.deepcopy(case), base, log=sys.stderr)
    dx = build_grid(validate_case(copy.deepcopy(case))).dx_min
    k = mode_number(args.input)
    w = float(config["pulse"]["w_max"]) if k else 0.0
    mean = (1.0 - math.cos(k * math.pi)) / (k * math.pi) if k else 0.0
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    for f in args.offsets:
        h = f * dx - mean * w
        held = {"plunge": h} if not k else {args.input: w, "plunge": h}
        c = copy.deepcopy(case)
        c["inputs"] = {label: {"kind": "constant", "value": v} for label, v in held.items()}
        t0 = time.perf_counter()
        ds = run_steady(c, work / f"{args.tag}_{args.input}_{f:g}.nc", initial=str(base))
        row = dict(
            tag=args.tag, input=args.input, offset_cells=f, plunge=h, value=w,
            body=json.dumps(json.loads(args.body)),
            overrides=json.dumps(json.loads(args.overrides)),
            dx_min=dx, cl_cv=ds.attrs["cl_cv"], cl_kernel=ds.attrs["cl"], cd_cv=ds.attrs["cd_cv"],
            cd_kernel=ds.attrs["cd"], cl_cv_spread=ds.attrs["cl_cv_spread"],
            wall_s=round(time.perf_counter() - t0, 1),
        )  # fmt: skip
        with open(out, "a", newline="") as fh:  # the header with the first row of a new table
            wr = csv.DictWriter(fh, fieldnames=FIELDS)
            if fh.tell() == 0:
                wr.writeheader()
            wr.writerow(row)
        print(json.dumps(row), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
