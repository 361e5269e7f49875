"""Rule `maneuver_compare`: the combined model against the DNS of a combined maneuver."""

import xarray as xr
from _common import logged

from flexwing.ncio import write_netcdf_atomic


def main(snakemake):
    from flexwing import rom, validation

    with logged(snakemake.log[0]):
        with xr.open_dataset(snakemake.input.dns) as ds:
            ds = ds.load()
        model = rom.load_model(snakemake.input.model)
        comparison = validation.lift_comparison(ds, model, dict(snakemake.params.inputs))
        print(f"maneuver error {comparison.attrs['error']:.3e}")
        write_netcdf_atomic(comparison, snakemake.output[0])


if __name__ == "__main__":
    main(snakemake)  # noqa: F821
