"""Rule `thickness_trend`: grid-converged camber lift against plate thickness, taken to the
plate's own thickness by several laws, each with a holdout (check 6)."""

import pandas as pd
from _common import logged, save_figure, save_table


def main(snakemake):
    from flexwing import plots, steady

    with logged(snakemake.log[0]):
        tables = [pd.read_csv(path) for path in snakemake.input.tables]
        table = steady.thickness_trend_table(tables, snakemake.params.target)
        save_table(snakemake, table)
        fig = plots.thickness_trend_figure(table)
        save_figure(snakemake, fig)


if __name__ == "__main__":
    main(snakemake)  # noqa: F821
