"""Rule `servo`: the lift servo named by the `controller` wildcard on the reduced models of
control.inputs (lqg: flexwing.control.design_servo; hinf: design_hinf), written as a controller
file for the closed-loop DNS, and its design checks (stability, disk margins, sensitivity
peak, |S| at common RHP zeros, bandwidth against its limits)."""

import yaml
from _common import logged

from flexwing import control, rom
from flexwing.cases import servo_arguments
from flexwing.discrete import save_discrete
from flexwing.ncio import atomic_path
from flexwing.results import plain


def design(kind: str, models, c: dict) -> control.Servo:
    """The servo of one controller kind from the config's control section."""
    synthesis = {"lqg": control.design_servo, "hinf": control.design_hinf}[kind]
    return synthesis(models, **servo_arguments(kind, c))


def main(snakemake):
    with logged(snakemake.log[0]):
        c = snakemake.params.control
        models = rom.combine([rom.load_model(p) for p in snakemake.input.models])
        servo = design(snakemake.wildcards.controller, models, c)
        checks = plain({**control.design_checks(servo), "design": servo.design})
        save_discrete(control.to_discrete(servo), snakemake.output.controller)
        with atomic_path(snakemake.output.checks) as tmp, open(tmp, "w") as fh:
            yaml.safe_dump(checks, fh, sort_keys=False)
        print(yaml.safe_dump(checks, sort_keys=False))


if __name__ == "__main__":
    main(snakemake)  # noqa: F821
