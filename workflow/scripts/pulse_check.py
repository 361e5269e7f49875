"""Rule `pulse_check`: the identified model driven by its own pulse, against the DNS."""

import xarray as xr
from _common import logged

from flexwing.ncio import write_netcdf_atomic


def main(snakemake):
    from flexwing import rom, validation

    with logged(snakemake.log[0]):
        with xr.open_dataset(snakemake.input.pulse) as ds:
            ds = ds.load()
        model = rom.load_model(snakemake.input.model)
        comparison = validation.lift_comparison(ds, model, dict(snakemake.params.inputs))
        print(f"pulse reproduction error {comparison.attrs['error']:.3e}")
        write_netcdf_atomic(comparison, snakemake.output[0])


if __name__ == "__main__":
    main(snakemake)  # noqa: F821
