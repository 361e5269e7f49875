"""Rule `fig1_maneuver`: the ramp-up/hold/ramp-down maneuver of eq. 6 and its corners."""

from _common import logged, save_figure


def main(snakemake):
    from flexwing.maneuvers import around_corners
    from flexwing.plots import fig1_maneuver

    with logged(snakemake.log[0]):
        maneuver = dict(snakemake.params.maneuver)
        samples = around_corners({k: v for k, v in maneuver.items() if k != "label"})
        fig = fig1_maneuver(maneuver, samples)
        save_figure(snakemake, fig)


if __name__ == "__main__":
    main(snakemake)  # noqa: F821
