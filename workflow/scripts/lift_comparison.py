"""Rules `pulse_check` and `maneuver_compare`: a model driven by the inputs of a DNS run (its
own pulse, or a combined maneuver), against that run's lift."""

from _common import logged, read_pulse

from flexwing import rom, validation
from flexwing.model import PulseModel
from flexwing.ncio import write_netcdf_atomic


def main(snakemake):
    with logged(snakemake.log[0]):
        ds = read_pulse(snakemake.input)
        model = rom.load_model(snakemake.input.model)
        comparison = validation.lift_comparison(ds, model, dict(snakemake.params.inputs))
        what = "pulse reproduction" if isinstance(model, PulseModel) else "maneuver"
        print(f"{what} error {comparison.attrs['error']:.3e}")
        write_netcdf_atomic(comparison, snakemake.output[0])


if __name__ == "__main__":
    main(snakemake)  # noqa: F821
