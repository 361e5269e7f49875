"""Rule `control_amplitude`: every closed-loop task at each amplitude (1 and the multiples
control.amplitudes) beside the same loop on the models (flexwing.control.loop_comparison and
loop_metrics), one row per amplitude, controller and task."""

from pathlib import Path

import pandas as pd
import xarray as xr
from _common import logged, save_table, servos_by_mach

from flexwing import control


def _scale(path: Path, mach_dir: Path) -> float:
    """The amplitude of a run from its place: .../M<mach>/amplitude_x<scale>/... or 1."""
    rel = path.relative_to(mach_dir).parts
    return float(rel[0].removeprefix("amplitude_x")) if rel[0].startswith("amplitude_x") else 1.0


def _mach_dir(path: Path) -> Path:
    return next(p for p in path.parents if p.name.startswith("M") and p.parent.name == "dns")


def main(snakemake):
    with logged(snakemake.log[0]):
        inp = snakemake.input
        _, servos = servos_by_mach(inp.models, inp.controller)
        opens = {}
        for p in map(Path, inp.gust_open):
            with xr.open_dataset(p) as ds:
                opens[(_mach_dir(p).name, _scale(p, _mach_dir(p)))] = ds.load()
        rows = []
        for path in map(Path, inp.runs):
            mach_dir = _mach_dir(path)
            task, name, scale = path.stem, path.parent.name, _scale(path, mach_dir)
            with xr.open_dataset(path) as ds:
                run = ds.load()
            open_loop = opens[(mach_dir.name, scale)] if task == "gust" else None
            cmp = control.loop_comparison(run, servos[(mach_dir.name, name)], open_loop)
            m = control.loop_metrics(cmp)
            if task != "tracking_step":
                m["steady_error"] = float("nan")
            rows.append({"amplitude": scale, "task": task, "controller": name,
                         "mach": float(run.attrs["mach"]), **m})  # fmt: skip
        table = pd.DataFrame.from_records(rows).sort_values(
            ["mach", "controller", "task", "amplitude"], kind="stable"
        )
        save_table(snakemake, table)


if __name__ == "__main__":
    main(snakemake)  # noqa: F821
