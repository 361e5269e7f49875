"""Rule `fig4_combined_maneuver`: wing shapes and lift, DNS vs model (paper fig. 4)."""

from _common import logged, save_figure

from flexwing.results import open_all


def main(snakemake):
    from flexwing.plots import fig4_combined_maneuver

    with logged(snakemake.log[0]):
        (comparison,) = open_all(snakemake.input.comparison)
        fig = fig4_combined_maneuver(comparison, snakemake.params.shape_times)
        save_figure(snakemake, fig)


if __name__ == "__main__":
    main(snakemake)  # noqa: F821
