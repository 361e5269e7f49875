"""End-to-end run of the tiny campaign (tests/configs/tiny.yaml) with real DNS, about a minute.

Checks that every output of the default target exists and opens, that the HTML report builds,
that a second run has nothing to do, and that a config edit reruns only what it changes.
The tiny grid checks plumbing, not physics: its models are not expected to validate.
"""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import matplotlib.image as mpimg
import numpy as np
import pandas as pd
import pytest
import xarray as xr
from conftest import job_stats

ROOT = Path(__file__).resolve().parents[1]
CONFIGS = [str(ROOT / "config" / "config.yaml"), str(ROOT / "tests" / "configs" / "tiny.yaml")]

pytestmark = pytest.mark.workflow


def snakemake(workdir: Path, *args: str, timeout=900) -> subprocess.CompletedProcess:
    cmd = [
        sys.executable,
        "-m",
        "snakemake",
        "--snakefile",
        str(ROOT / "Snakefile"),
        "--directory",
        str(workdir),
        *args,
        "--configfile",
        *CONFIGS,
    ]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)


def planned(proc) -> dict[str, int]:
    return job_stats(proc.stdout + proc.stderr)


@pytest.fixture(scope="module")
def campaign_dir(tmp_path_factory):
    workdir = tmp_path_factory.mktemp("tiny_campaign")
    proc = snakemake(workdir, "--cores", "2")
    assert proc.returncode == 0, proc.stdout[-5000:] + proc.stderr[-5000:]
    return workdir


def test_every_output_exists_and_opens(campaign_dir):
    res = campaign_dir / "results"
    for path in [
        "dns/M0.2/baseflow.nc",
        "dns/M0.2/pulse/mode1.nc",
        "dns/M0.2/pulse/mode2.nc",
        "dns/M0.2/multisine/mode1.nc",
        "dns/M0.2/multisine/mode2.nc",
        "dns/M0.2/maneuver/combined.nc",
        "rom/M0.2/mode1.nc",
        "rom/M0.2/mode2.nc",
        "rom/M0.2/combined.nc",
        "validation/M0.2/pulse_mode1.nc",
        "validation/M0.2/bode_mode2.nc",
        "validation/M0.2/maneuver_combined.nc",
    ]:
        with xr.open_dataset(res / path) as ds:
            assert ds.attrs, path
    with xr.open_dataset(res / "dns/M0.2/pulse/mode1.nc") as ds:
        assert set(ds["input"].values) == {"mode1"}
        assert {"cl", "cd", "W", "W_dot", "W_ddot"} <= set(ds.data_vars)
        assert float(ds.attrs["mach"]) == 0.2
    for fig in (
        "fig1_maneuver",
        "fig2_pulse_response",
        "fig3_bode",
        "fig4_combined_maneuver",
        "pulse_vs_mode",
    ):
        assert mpimg.imread(res / "figures" / f"{fig}.png").shape[0] > 50
        assert (res / "figures" / f"{fig}.pdf").read_bytes()[:5] == b"%PDF-"
    summary = pd.read_csv(res / "tables/rom_summary.csv")
    assert list(summary["input"]) == ["mode1", "mode2"]
    for col in (
        "C_W",
        "order",
        "hsv_kept",
        "n_rhp_zeros",
        "pulse_error",
        "bode_mag_err_w2",
        "bode_phase_err_deg_w2",
        "maneuver_combined_error",
    ):
        assert col in summary.columns, col
    cost = pd.read_csv(res / "tables/campaign_cost.csv")
    assert cost["run"].iloc[-1] == "total" and len(cost) == 7
    assert (cost["wall_s"].iloc[:-1] > 0).all()
    # every DNS job left a progress log and a benchmark
    log = (res / "logs/dns/M0.2/pulse/mode1.log").read_text()
    assert "cell-steps/s" in log and "ETA" in log
    assert (res / "benchmarks/dns/M0.2/multisine/mode1.tsv").exists()


def test_report_builds(campaign_dir):
    proc = snakemake(campaign_dir, "--report", "results/report.html")
    assert proc.returncode == 0, proc.stderr[-3000:]
    html = (campaign_dir / "results/report.html").read_text()
    assert "fig3_bode.png" in html and "rom_summary.csv" in html


def test_rerun_has_nothing_to_do_and_an_edit_reruns_only_what_changed(campaign_dir):
    proc = snakemake(campaign_dir, "--dry-run", "--quiet", "rules")
    assert proc.returncode == 0
    assert planned(proc) == {}, proc.stdout
    edit = snakemake(
        campaign_dir,
        "--dry-run",
        "--quiet",
        "rules",
        "--config",
        "maneuvers={combined: {t_end: 3.5}}",
    )
    assert edit.returncode == 0, edit.stderr[-3000:]
    counts = planned(edit)
    assert counts.get("maneuver") == 1 and counts.get("maneuver_compare") == 1
    for rule in ("baseflow", "pulse", "multisine", "identify", "rom", "bode"):
        assert rule not in counts, (rule, counts)


def test_interrupted_dns_job_resumes_with_rerun_incomplete(tmp_path):
    """Kill Snakemake and its DNS job with SIGKILL mid-run; `snakemake --unlock` then
    `--rerun-incomplete` must finish the job from its checkpoint, not from the start.

    The kill point is deterministic: with the run loop's test hooks (flexwing.dns.checkpoint,
    _CheckpointClock) the pulse job checkpoints at step 100 and stops itself (SIGSTOP) right
    after, so it is mid-run, whatever the machine's speed, when the test kills the group."""
    import os
    import signal
    import time

    from flexwing.dns.io import load_checkpoint

    target = "results/dns/M0.2/pulse/mode1.nc"
    overrides = [
        "--config",
        "solver={sponge_width: 2.5}",
        "pulse={a: 100.0, t1: 0.05, t2: 0.06, t_end: 2.0, dt_output: 0.01}",
    ]
    smk = [sys.executable, "-m", "snakemake", "--snakefile", str(ROOT / "Snakefile"),
           "--directory", str(tmp_path), "--cores", "1"]  # fmt: skip
    config = ["--configfile", *CONFIGS, *overrides]
    # the base flow first, without the hooks (they would stop its job too)
    subprocess.run([*smk, "results/dns/M0.2/baseflow.nc", *config], capture_output=True,
                   check=True, timeout=900)  # fmt: skip
    hooks = {
        "FLEXWING_TEST_CHECKPOINT_EVERY_STEPS": "100",
        "FLEXWING_TEST_STOP_AFTER_CHECKPOINT": "1",
        "FLEXWING_TEST_STOP_SIGNAL": "SIGSTOP",
    }
    proc = subprocess.Popen([*smk, target, *config], stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL, start_new_session=True,
                            env=dict(os.environ, **hooks))  # fmt: skip
    ckpt = tmp_path / "results/checkpoints/M0.2/pulse/mode1.npz"
    try:
        t0 = time.time()
        while not ckpt.exists() and time.time() - t0 < 600 and proc.poll() is None:
            time.sleep(0.02)
        alive = proc.poll() is None
    finally:
        os.killpg(proc.pid, signal.SIGKILL)  # Snakemake and its (stopped) job
        proc.wait()
    assert alive and ckpt.exists(), "the job ended before its first checkpoint"
    assert not (tmp_path / target).exists()
    assert int(load_checkpoint(ckpt)["step"]) == 100  # where the hook stopped it
    # a SIGKILL leaves Snakemake's lock behind (a Ctrl-C does not): unlock, then resume
    subprocess.run([*smk, "--unlock", *config], capture_output=True, check=True)
    done = subprocess.run(
        [*smk, target, "--rerun-incomplete", *config], capture_output=True, text=True,
        timeout=900,
    )  # fmt: skip
    assert done.returncode == 0, done.stderr[-3000:]
    log = (tmp_path / "results/logs/dns/M0.2/pulse/mode1.log").read_text()
    assert "resumed from checkpoint" in log and "at step 100," in log
    with xr.open_dataset(tmp_path / target) as ds:
        assert np.all(np.isfinite(ds.cl.values))


def test_steady_lift_with_grid_sequencing(tmp_path):
    """`snakemake steady_lift` on a study of three tiny grids with sequence: each grid's run
    starts from the coarser grid's flow (recorded in the file) and the table gets one row."""
    grids = "{a: {nx: 40, ny: 34, dx_min: 0.07}, b: {nx: 48, ny: 40, dx_min: 0.05}, " \
        "c: {nx: 56, ny: 46, dx_min: 0.04}}"  # fmt: skip
    study = "studies={seq: {sequence: true, grids: " + grids + ", inputs: {mode1: 0.0017453}}}"
    proc = snakemake(
        tmp_path, "steady_lift", "--cores", "2", "--config", study, "steady_lift={studies: [seq]}"
    )
    assert proc.returncode == 0, proc.stdout[-5000:] + proc.stderr[-5000:]
    starts = {}
    for g in "abc":
        with xr.open_dataset(tmp_path / f"results/steady_lift/seq/{g}/mode1.nc") as ds:
            starts[g] = (ds.attrs["initial_state"], ds.attrs.get("initial_grid", ""))
    assert starts["a"][0] == "impulsive start"
    assert starts["b"] == ("mode1.nc", starts["b"][1]) and starts["b"][1].startswith("40 x 34")
    assert starts["c"][1].startswith("48 x 40")
    table = pd.read_csv(tmp_path / "results/tables/steady_lift_seq.csv")
    assert (tmp_path / "results/figures/steady_lift_seq.png").is_file()
    assert not (tmp_path / "results/tables/steady_lift.csv").exists()
    assert list(table["input"]) == ["mode1"]
    assert "c_iterative_change" in table.columns
    # the report renders the study's caption (its name and Mach number from the study)
    proc = snakemake(
        tmp_path, "steady_lift", "--report", "results/report.html", "--config", study,
        "steady_lift={studies: [seq]}",
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr[-3000:]
    assert (tmp_path / "results/report.html").stat().st_size > 0


def test_the_incidence_sweep_runs_a_point_per_incidence(tmp_path):
    """`snakemake incidence_sweep` with alpha0 = [0, 4] on the tiny campaign: zero incidence in
    today's directory (M0.2), 4 deg in M0.2_a4 with its base flow's stream turned and probed,
    rom_summary.csv one row per (alpha0, input), the figure written; the models identified from
    +W / -W pulse pairs (pulse.paired), whose -W runs are written beside the pulses."""
    proc = snakemake(
        tmp_path, "incidence_sweep", "--cores", "2", "--config", "alpha0=[0,4]",
        "baseflow={residual_tol: 5.0e-3, t_max: 30.0, probe_time: 2.0, local_time_step: false}",
        "solver={sponge_width: 2.5, step_independent: true}", "pulse={paired: true}",
    )  # fmt: skip
    assert proc.returncode == 0, proc.stdout[-5000:] + proc.stderr[-5000:]
    res = tmp_path / "results"
    with xr.open_dataset(res / "dns/M0.2_a4/baseflow.nc") as ds:
        assert ds.attrs["alpha0_deg"] == 4.0 and ds.attrs["cl_cv"] > 0.0
        assert "probe_growth_rate" in ds.attrs
    with xr.open_dataset(res / "dns/M0.2/baseflow.nc") as ds:
        assert ds.attrs["alpha0_deg"] == 0.0 and abs(ds.attrs["cl_cv"]) < 1e-9
    table = pd.read_csv(res / "tables/rom_summary.csv")
    assert sorted(zip(table["alpha0"], table["input"], strict=True)) == [
        (0.0, "mode1"), (0.0, "mode2"), (4.0, "mode1"), (4.0, "mode2")
    ]  # fmt: skip
    assert (res / "figures/models_vs_incidence.png").stat().st_size > 0
    even = {}
    for point in ("M0.2", "M0.2_a4"):
        assert (res / f"dns/{point}/pulse/mode1_minus.nc").exists()
        log = (res / f"logs/rom/{point}/mode1.log").read_text()
        even[point] = float(re.search(r"paired pulse: the even part is (\S+) of", log).group(1))
    # zero incidence: the mirror symmetry leaves no even part (round-off of the lift's
    # momentum balance, ~1e-13 of the response); at 4 deg there is one
    assert even["M0.2"] < 1e-9 < 1e-4 < even["M0.2_a4"], even
    base = pd.read_csv(res / "tables/baseflows.csv")
    assert base["alpha0"].tolist() == [0.0, 4.0] and base["probe_time"].tolist() == [2.0, 2.0]
