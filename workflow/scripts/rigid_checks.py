"""Rule `rigid_checks`: the plunge and pitch models of every Mach number against Theodorsen's
lift and against each other (validation.rigid_checks, with the base flow's drag C_D), with
their tolerances and pass flags."""

import pandas as pd
import xarray as xr
from _common import logged, save_table

from flexwing import rom, validation


def main(snakemake):
    with logged(snakemake.log[0]):
        by_mach = {}
        for path in snakemake.input.models:
            m = rom.load_model(path)
            by_mach.setdefault(float(m.mach), {})[m.input] = m
        drag = {}
        for path in snakemake.input.baseflows:
            with xr.open_dataset(path) as ds:
                drag[float(ds.attrs["mach"])] = float(ds.attrs["cd"])
        tables = []
        for mach, models in sorted(by_mach.items()):
            t = validation.rigid_checks(models, float(snakemake.params.pitch_axis), drag=drag[mach])
            t.insert(0, "mach", mach)
            tables.append(t)
        save_table(snakemake, pd.concat(tables, ignore_index=True))


if __name__ == "__main__":
    main(snakemake)  # noqa: F821
