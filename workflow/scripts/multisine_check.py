"""Rule `multisine_check`: Bode points of one multisine DNS per input against the single sines."""

import pandas as pd
import xarray as xr
from _common import logged, save_table

from flexwing import validation


def main(snakemake):
    with logged(snakemake.log[0]):
        omegas = list(snakemake.params.omegas)
        n = len(omegas)
        tables = []
        for i, _label in enumerate(snakemake.params.inputs):
            single = []
            for path in snakemake.input.single[i * n : (i + 1) * n]:
                with xr.open_dataset(path) as ds:
                    single.append(ds.load())
            with xr.open_dataset(snakemake.input.multi[i]) as ds:
                multi = ds.load()
            tables.append(
                validation.multisine_comparison(
                    single, multi, omegas, int(snakemake.params.fit_periods)
                )
            )
        table = pd.concat(tables, ignore_index=True)
        save_table(snakemake, table)


if __name__ == "__main__":
    main(snakemake)  # noqa: F821
