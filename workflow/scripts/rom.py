"""Rule `rom`: superpose the per-input models of one Mach number into one model."""

from _common import logged


def main(snakemake):
    from flexwing import rom

    with logged(snakemake.log[0]):
        models = [rom.load_model(path) for path in snakemake.input.models]
        combined = rom.combine(models)
        print(f"combined {len(models)} models from {list(snakemake.input.models)}")
        rom.save_model(combined, snakemake.output[0])


if __name__ == "__main__":
    main(snakemake)  # noqa: F821
