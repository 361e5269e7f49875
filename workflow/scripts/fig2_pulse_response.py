"""Rule `fig2_pulse_response`: pulse responses on a fast and a slow time scale (paper fig. 2)."""

from _common import logged

from flexwing.results import open_all


def main(snakemake):
    from flexwing.plots import fig2_pulse_response, save_figure

    with logged(snakemake.log[0]):
        fig = fig2_pulse_response(open_all(snakemake.input.pulses), snakemake.params.fast_window)
        save_figure(fig, snakemake.output.png, snakemake.output.pdf, dpi=snakemake.params.dpi)


if __name__ == "__main__":
    main(snakemake)  # noqa: F821
