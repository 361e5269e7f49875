"""Rules `fig2_pulse_response` (pulse responses on a fast and a slow time scale, paper fig. 2)
and `pulse_vs_mach` (one input's pulse response at every Mach number): params.figure names the
flexwing.plots function that draws the pulse comparisons."""

from _common import logged, save_figure

from flexwing import plots
from flexwing.results import open_all


def main(snakemake):
    draw = {"fig2_pulse_response": plots.fig2_pulse_response, "pulse_vs_mach": plots.pulse_vs_mach}
    with logged(snakemake.log[0]):
        fig = draw[snakemake.params.figure](
            open_all(snakemake.input.pulses), snakemake.params.fast_window
        )
        save_figure(snakemake, fig)


if __name__ == "__main__":
    main(snakemake)  # noqa: F821
