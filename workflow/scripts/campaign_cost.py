"""Rule `campaign_cost`: wall time, memory and throughput of every DNS job of the campaign."""

from _common import logged

from flexwing.ncio import write_csv_atomic
from flexwing.results import cost_table


def main(snakemake):
    with logged(snakemake.log[0]):
        table = cost_table(list(snakemake.input.runs), list(snakemake.params.benchmarks))
        write_csv_atomic(table, snakemake.output[0])
        print(table.to_string())


if __name__ == "__main__":
    main(snakemake)  # noqa: F821
