"""Rule `mach_sweep_table`: the pulse of every input at every Mach number against piston theory."""

from _common import logged, save_table

from flexwing import rom, validation
from flexwing.results import open_all


def main(snakemake):
    with logged(snakemake.log[0]):
        models = [rom.load_model(path) for path in snakemake.input.models]
        table = validation.mach_sweep_table(
            open_all(snakemake.input.pulses),
            models,
            snakemake.params.pulse,
            float(snakemake.params.fast_window),
        )
        save_table(snakemake, table)


if __name__ == "__main__":
    main(snakemake)  # noqa: F821
