"""Rule `control_facts`: poles, zeros (RHP flagged), gains and delay of one model."""

import yaml
from _common import logged

from flexwing.ncio import atomic_path
from flexwing.results import plain


def main(snakemake):
    from flexwing import control, rom

    with logged(snakemake.log[0]):
        facts = plain(control.control_facts(rom.load_model(snakemake.input.model)))
        with atomic_path(snakemake.output[0]) as tmp, open(tmp, "w") as fh:
            yaml.safe_dump(facts, fh, sort_keys=False)
        print(yaml.safe_dump(facts, sort_keys=False))


if __name__ == "__main__":
    main(snakemake)  # noqa: F821
