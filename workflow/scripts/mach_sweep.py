"""Rule `mach_sweep_table`: the pulse of every input at every Mach number against piston theory,
and the sweep's checks (validation.mach_checks: piston scaling, acoustic delay, convergence of
the slow transient and of C_W as M -> 0) with their tolerances and pass flags."""

from _common import logged, save_table

from flexwing import rom, validation
from flexwing.ncio import write_csv_atomic
from flexwing.results import open_all


def main(snakemake):
    with logged(snakemake.log[0]):
        models = [rom.load_model(path) for path in snakemake.input.models]
        comparisons = open_all(snakemake.input.pulses)
        table = validation.mach_sweep_table(
            comparisons,
            models,
            snakemake.params.pulse,
            float(snakemake.params.fast_window),
        )
        save_table(snakemake, table)
        checks = validation.mach_checks(comparisons, table)
        write_csv_atomic(checks, snakemake.output.checks)
        print(checks.to_string())


if __name__ == "__main__":
    main(snakemake)  # noqa: F821
