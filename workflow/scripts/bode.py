"""Rule `bode`: lift vs prescribed acceleration from the sine DNS against the model."""

import xarray as xr
from _common import logged

from flexwing.ncio import write_netcdf_atomic


def main(snakemake):
    from flexwing import rom, validation

    with logged(snakemake.log[0]):
        runs = []
        for path in snakemake.input.sine:
            with xr.open_dataset(path) as ds:
                runs.append(ds.load())
        model = rom.load_model(snakemake.input.model)
        bode = validation.bode_dataset(
            runs, list(snakemake.params.omegas), int(snakemake.params.fit_periods), model
        )
        for w in bode["omega"].values:
            b = bode.sel(omega=w)
            print(
                f"omega {w:g}: |H| DNS {float(b.dns_magnitude):.4g} model "
                f"{float(b.rom_magnitude):.4g} ({float(b.magnitude_rel_error):+.2%}); phase "
                f"error {float(b.phase_error):+.2f} deg; fit residual {float(b.fit_residual):.2e}"
            )
        write_netcdf_atomic(bode, snakemake.output[0])


if __name__ == "__main__":
    main(snakemake)  # noqa: F821
