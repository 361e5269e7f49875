"""Rule `servo`: the LQG lift servo on the reduced models of control.inputs
(flexwing.control.design_servo), written as a controller file for the closed-loop DNS, and its
design checks (stability, disk margins, sensitivity peak, |S| at common RHP zeros)."""

import yaml
from _common import logged

from flexwing import control, rom
from flexwing.discrete import save_discrete
from flexwing.ncio import atomic_path
from flexwing.results import plain


def main(snakemake):
    with logged(snakemake.log[0]):
        c = snakemake.params.control
        models = rom.combine([rom.load_model(p) for p in snakemake.input.models])
        servo = control.design_servo(
            models, dt=c["sample_time"], inputs=c["inputs"], w_max=c["w_max"],
            w_ddot_max=c["w_ddot_max"], cl_scale=c["cl_step"],
            integral_time=c["integral_time"], noise_ratio=c["noise_ratio"],
        )  # fmt: skip
        checks = plain({**control.design_checks(servo), "design": servo.design})
        save_discrete(control.to_discrete(servo), snakemake.output.controller)
        with atomic_path(snakemake.output.checks) as tmp, open(tmp, "w") as fh:
            yaml.safe_dump(checks, fh, sort_keys=False)
        print(yaml.safe_dump(checks, sort_keys=False))


if __name__ == "__main__":
    main(snakemake)  # noqa: F821
