"""Rule `control_summary`: every closed-loop DNS beside the same loop on the models
(flexwing.control.loop_comparison), one row per task of control_summary.csv, and the figure
(lift, deflections, output sensitivity against the RHP-zero limit of a single-mode design)."""

import numpy as np
import pandas as pd
import xarray as xr
import yaml
from _common import logged, save_figure, save_table

from flexwing import control, plots, rom
from flexwing.discrete import load_discrete


def main(snakemake):
    with logged(snakemake.log[0]):
        c = snakemake.params.control
        models = rom.combine([rom.load_model(p) for p in snakemake.input.models])
        rows, cmps, sens = [], {}, {}
        w = np.logspace(-2, np.log10(np.pi / c["sample_time"]) - 1e-9, 400)
        for ctrl_path, checks_path in zip(
            snakemake.input.controller, snakemake.input.checks, strict=True
        ):
            servo = control.servo_from(load_discrete(ctrl_path), models)
            checks = yaml.safe_load(open(checks_path))
            sens[f"LQG servo, {'+'.join(servo.inputs)}"] = (w, control.sensitivity(servo, w))
        with xr.open_dataset(snakemake.input.gust_open[0]) as ds:
            gust_open = ds.load()
        for path in snakemake.input.runs:
            with xr.open_dataset(path) as ds:
                run = ds.load()
            task = str(path).rsplit("/", 1)[-1].removesuffix(".nc")
            cmp = control.loop_comparison(run, servo, gust_open if task == "gust" else None)
            cmps[task] = cmp
            m = control.loop_metrics(cmp)
            row = {"task": task, "controller": "lqg_servo", "mach": float(run.attrs["mach"]),
                   "inputs": "+".join(servo.inputs), **m}  # fmt: skip
            if task != "tracking_step":  # a steady error is the step's number only
                row["steady_error"] = np.nan
            close = m["dns_vs_rom_nrmse_cl"] <= c["nrmse_max"]
            if task == "tracking_step":
                row["pass"] = bool(m["steady_error"] < c["tracking_max"] and close)
            elif task == "gust":  # at least half the open-loop disturbance removed
                row["pass"] = bool(m["peak_reduction"] >= 0.5 and m["rms_reduction"] >= 0.5
                                   and close)  # fmt: skip
            else:
                row["pass"] = bool(m["tracking_nrmse_dns"] <= c["nrmse_max"] and close)
            rows.append(row)
        for k in ("disk_gain_margin_db_min", "disk_phase_margin_deg_min", "S_peak"):
            for row in rows:
                row[k] = checks[k]
        # a single-mode design for contrast: its |S| cannot beat the RHP zero z (|S(z)| = 1)
        first = models.models[0]
        single = control.design_servo(
            models, dt=c["sample_time"], inputs=[first.input], w_max=c["w_max"],
            w_ddot_max=c["w_ddot_max"], cl_scale=c["cl_step"],
            integral_time=c["integral_time"], noise_ratio=c["noise_ratio"],
        )  # fmt: skip
        sens[f"LQG servo, {first.input} alone"] = (w, control.sensitivity(single, w))
        zs = control.control_facts(first)["rhp_zero_values"]
        sens["_limits"] = {f"z/2 ({first.input})": float(np.real(z)) / 2 for z in zs[:1]}
        save_table(snakemake, pd.DataFrame.from_records(rows))
        save_figure(snakemake, plots.closed_loop_figure(cmps, sens))


if __name__ == "__main__":
    main(snakemake)  # noqa: F821
