"""Every DNS rule (`baseflow`, `pulse`, `sine`, `maneuver`, `grid_baseflow`, `grid_pulse`,
`steady_run`): params.runner picks the run.

- baseflow: the steady base flow of one Mach number and grid;
- forced: a forced DNS restarted from the base flow (input `baseflow`);
- closed_loop: the same with the inputs commanded by the controller file (input `controller`);
- steady: the plate held at one constant input until steady (check 6), from rest or, under the
  study's `sequence`, from the coarser grid's flow (input `initial`).

The checkpoint is not a rule output, so Snakemake keeps it when a job is interrupted and the
next run (`--rerun-incomplete`) resumes from it.
"""

from functools import partial

from _common import run_dns_job

from flexwing.dns import run_baseflow, run_forced, run_steady


def main(snakemake):
    kind = snakemake.params.runner
    if kind == "baseflow":
        run_dns_job(snakemake, run_baseflow, "baseflow")
    elif kind == "forced":
        run_dns_job(snakemake, run_forced, "dns", snakemake.input.baseflow)
    elif kind == "closed_loop":
        run_dns_job(
            snakemake, partial(run_forced, controller=snakemake.input.controller), "closed loop",
            snakemake.input.baseflow,
        )  # fmt: skip
    elif kind == "steady":
        initial = snakemake.input.get("initial")
        run_dns_job(snakemake, partial(run_steady, initial=initial), "steady")
    else:
        raise ValueError(f"unknown DNS runner {kind!r}")


if __name__ == "__main__":
    main(snakemake)  # noqa: F821
