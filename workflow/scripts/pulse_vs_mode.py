"""Rule `pulse_vs_mode`: magnitude of the lift pulse response against the mode number."""

from _common import logged, save_figure

from flexwing.results import open_all


def main(snakemake):
    from flexwing.plots import pulse_vs_mode
    from flexwing.validation import mode_sweep_table

    with logged(snakemake.log[0]):
        table = mode_sweep_table(open_all(snakemake.input.pulses), snakemake.params.fast_window)
        print(table.to_string())
        fig = pulse_vs_mode(table)
        save_figure(snakemake, fig)


if __name__ == "__main__":
    main(snakemake)  # noqa: F821
