"""The SLURM path on a real scheduler (marker `slurm`, not in the default run).

Start a one-node SLURM first (tests/slurm/start-local-slurm.sh, docs/cluster.md), then
`pytest -m slurm`. The tiny config's base flow and a mode-1 pulse go through
`snakemake --workflow-profile workflow/profiles/slurm`: every job is submitted with sbatch and
asks for its rule's threads and runtime; the pulse job is cancelled with scancel once it has
written a checkpoint, Snakemake resubmits it (the profile's `retries`), the new job resumes from
the checkpoint, and the lift equals a local run's. The job table is checked in `sacct` where
the scheduler has an accounting database (the local one has; `-s` prints the table) and in the
job-completion log where that is configured.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

ROOT = Path(__file__).resolve().parents[1]
CONFIGS = [str(ROOT / "config" / "config.yaml"), str(ROOT / "tests" / "configs" / "tiny.yaml")]
TARGET = "results/dns/M0.2/pulse/mode1.nc"
# a pulse long enough (seconds) for scancel to land mid-run, checkpointed often
LONG = ["--config", "solver={sponge_width: 2.5, checkpoint_minutes: 0.002}",
        "pulse={a: 100.0, t1: 0.05, t2: 0.06, t_end: 60.0, dt_output: 0.01}"]  # fmt: skip
# job states from squeue even with an accounting database: sacct gives a cancelled job's state
# as "CANCELLED by <uid>", which the executor plugin (2.8.0) does not match, so with its default
# status command (sacct) it would wait for the cancelled pulse job forever
SLURM_ARGS = [
    "--workflow-profile", str(ROOT / "workflow/profiles/slurm"),
    "--slurm-status-command", "squeue", "--slurm-no-account",
    "--slurm-init-seconds-before-status-checks", "2", "--slurm-keep-successful-logs",
]  # fmt: skip

SACCT_TABLE = "JobID,JobName,State%14,Timelimit,AllocCPUS,Start,End,Elapsed"  # "CANCELLED by 0"
SACCT_STEPS = "JobID,JobName,State,AllocCPUS,TotalCPU,MaxRSS,Elapsed"

pytestmark = pytest.mark.slurm


def _scheduler() -> str | None:
    """Why SLURM cannot be used here, or None."""
    if not shutil.which("sbatch"):
        return "no sbatch on PATH: start tests/slurm/start-local-slurm.sh (docs/cluster.md)"
    proc = subprocess.run(["sinfo", "-h", "-o", "%T"], capture_output=True, text=True)
    if proc.returncode != 0 or not re.search(r"idle|mix|alloc", proc.stdout):
        return f"sbatch found but no SLURM node answers (sinfo: {proc.stderr.strip()[:200]})"
    return None


def _snakemake(workdir: Path, *args: str) -> list[str]:
    return [
        sys.executable, "-m", "snakemake", "--snakefile", str(ROOT / "Snakefile"),
        "--directory", str(workdir), TARGET, *args, "--configfile", *CONFIGS, *LONG,
    ]  # fmt: skip


def _jobcomp() -> str:
    conf = Path(os.environ.get("SLURM_CONF", "/etc/slurm/slurm.conf"))
    loc = re.search(r"^JobCompLoc=(\S+)", conf.read_text(), re.M) if conf.exists() else None
    return Path(loc.group(1)).read_text() if loc and Path(loc.group(1)).exists() else ""


def _sacct(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run(["sacct", "-a", *args], capture_output=True, text=True)


def _accounting() -> bool:
    """Whether sacct answers from an accounting database (not 'accounting storage is disabled')."""
    return bool(shutil.which("sacct")) and _sacct("-X", "-n", "-o", "JobID").returncode == 0


def _sacct_jobs(since: str) -> dict[int, list[str]]:
    """The allocations since `since`: job id -> [State, Timelimit, AllocCPUS]."""
    out = _sacct("-X", "-P", "-n", "-S", since, "-o", "JobIDRaw,State,Timelimit,AllocCPUS")
    rows = [ln.split("|") for ln in out.stdout.splitlines() if ln.strip()]
    return {int(r[0]): r[1:] for r in rows if r[0].isdigit()}


def test_tiny_dns_through_sbatch_resumes_after_scancel_and_equals_a_local_run(tmp_path):
    why = _scheduler()
    if why:
        pytest.skip(why)
    local = tmp_path / "local"
    done = subprocess.run(_snakemake(local, "--cores", "2"), capture_output=True, text=True,
                          timeout=900)  # fmt: skip
    assert done.returncode == 0, done.stderr[-3000:]

    work = tmp_path / "slurm"
    before = set(re.findall(r"JobId=(\d+)", _jobcomp()))
    accounting = _accounting()
    since = time.strftime("%Y-%m-%dT%H:%M:%S", time.localtime(time.time() - 5))
    before_acct = set(_sacct_jobs(since)) if accounting else set()
    proc = subprocess.Popen(_snakemake(work, *SLURM_ARGS), stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, text=True)  # fmt: skip
    ckpt = work / "results/checkpoints/M0.2/pulse/mode1.npz"
    t0 = time.time()
    while not ckpt.exists() and time.time() - t0 < 600 and proc.poll() is None:
        time.sleep(0.2)
    assert ckpt.exists(), "the pulse job wrote no checkpoint"
    running = subprocess.run(["squeue", "-h", "-t", "R", "-o", "%i"], capture_output=True,
                             text=True).stdout.split()  # fmt: skip
    assert len(running) == 1, running  # the pulse job, the base flow being done
    subprocess.run(["scancel", running[0]], check=True)
    out, _ = proc.communicate(timeout=900)
    assert proc.returncode == 0, out[-4000:]

    # every job went through sbatch, with the rule's threads and runtime
    assert accounting or _jobcomp(), "neither sacct nor a job-completion log has the jobs"
    if accounting:  # base flow, pulse (cancelled), pulse (resubmitted), in job id order
        for _ in range(60):  # slurmctld sends the last job's end to slurmdbd asynchronously
            acct = {j: r for j, r in _sacct_jobs(since).items() if j not in before_acct}
            if len(acct) >= 3 and not any(r[0] in ("PENDING", "RUNNING") for r in acct.values()):
                break
            time.sleep(0.5)
        ids = ",".join(map(str, sorted(acct)))
        print("\n" + _sacct("-X", "-j", ids, f"--format={SACCT_TABLE}").stdout)
        print(_sacct("-j", ids, f"--format={SACCT_STEPS}").stdout)
        rows = [acct[j] for j in sorted(acct)]
        assert [r[0].split()[0] for r in rows] == ["COMPLETED", "CANCELLED", "COMPLETED"], rows
        assert [r[2] for r in rows] == ["2", "1", "1"], rows  # baseflow_threads, dns_threads
        assert all(r[1] == "02:00:00" for r in rows), rows  # resources.dns_runtime_min
    if _jobcomp():
        jobs = [j for j in re.findall(r"JobId=(\d+).*", _jobcomp()) if j not in before]
        records = [ln for ln in _jobcomp().splitlines() if re.search(r"JobId=(\d+) ", ln)
                   and re.search(r"JobId=(\d+) ", ln).group(1) not in before]  # fmt: skip
        states = [re.search(r"JobState=(\w+)", r).group(1) for r in records]
        assert len(jobs) == 3 and states.count("CANCELLED") == 1, records  # base flow, pulse x 2
        assert states.count("COMPLETED") == 2
        assert all("TimeLimit=120" in r for r in records)  # resources.dns_runtime_min
        assert any("cpu=2" in r for r in records) and any("cpu=1" in r for r in records)
    # logs where docs/cluster.md says: the rule's log and one SLURM log per job
    assert (work / "results/logs/dns/M0.2/pulse/mode1.log").exists()
    slurm_logs = list((work / ".snakemake/slurm_logs").rglob("*.log"))
    assert len(slurm_logs) >= 3, slurm_logs
    log = (work / "results/logs/dns/M0.2/pulse/mode1.log").read_text()
    assert "resumed from checkpoint" in log
    with xr.open_dataset(work / TARGET) as a, xr.open_dataset(local / TARGET) as b:
        np.testing.assert_allclose(a.cl.values, b.cl.values, rtol=0, atol=1e-12)
