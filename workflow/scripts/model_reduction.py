"""Rule `model_reduction`: one model reduced by balanced truncation of its transient to the
smallest order within the validation targets, against its own pulse DNS and sine-DNS Bode
points; the order-vs-error table (column `chosen` marks that order) and the reduced model."""

import xarray as xr
from _common import logged, read_pulse

from flexwing import rom
from flexwing.ncio import write_csv_atomic
from flexwing.reduction import reduce_model, reduction_table, smallest_order


def main(snakemake):
    with logged(snakemake.log[0]):
        model = rom.load_model(snakemake.input.model)
        pulse = read_pulse(snakemake.input)
        with xr.open_dataset(snakemake.input.bode) as b:
            bode = b.load()
        table = reduction_table(model, pulse, bode)
        order = smallest_order(table, dict(snakemake.params.thresholds))
        table["chosen"] = table["order"] == order
        table.insert(0, "mach", float(model.mach))
        write_csv_atomic(table, snakemake.output.table)
        print(table.to_string())
        print(f"{model.input}: order {model.order} -> {order}")
        # balanced also at the full order: an identified realisation can be badly scaled (the
        # default grid's mode 3, C of norm 1.6e6), which the servo's Riccati solver refuses
        rom.save_model(reduce_model(model, order), snakemake.output.model)


if __name__ == "__main__":
    main(snakemake)  # noqa: F821
