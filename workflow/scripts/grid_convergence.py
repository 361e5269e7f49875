"""Rule `grid_convergence`: the mode-1 pulse on several grids; order, Richardson, GCI."""

import xarray as xr
from _common import logged, save_figure, save_table


def main(snakemake):
    from flexwing import plots, validation

    with logged(snakemake.log[0]):
        runs = {}
        for name, path in zip(snakemake.params.grids, snakemake.input.pulses, strict=True):
            with xr.open_dataset(path) as ds:
                runs[name] = ds.load()
        table = validation.grid_convergence_table(runs, snakemake.params.fast_window)
        save_table(snakemake, table)
        fig = plots.grid_convergence_figure(runs, table)
        save_figure(snakemake, fig)


if __name__ == "__main__":
    main(snakemake)  # noqa: F821
