"""Rule `fig3_bode`: frequency response of the models with the sine-DNS points (paper fig. 3)."""

from _common import logged, save_figure

from flexwing.results import open_all


def main(snakemake):
    from flexwing.plots import fig3_bode

    with logged(snakemake.log[0]):
        fig = fig3_bode(open_all(snakemake.input.bode))
        save_figure(snakemake, fig)


if __name__ == "__main__":
    main(snakemake)  # noqa: F821
