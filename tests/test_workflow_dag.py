"""The Snakemake DAG (dry runs: job counts per rule) and the workflow's lint/format checks."""

from __future__ import annotations

import functools
import subprocess
import sys
from pathlib import Path

import pytest
from conftest import job_counts as planned_counts
from conftest import job_stats, load_campaign

ROOT = Path(__file__).resolve().parents[1]
SNAKEMAKE = [sys.executable, "-m", "snakemake"]


def dry_run(*args: str) -> subprocess.CompletedProcess:
    """`snakemake -n -F` from the repository root (all jobs, whatever exists in results/)."""
    cmd = [*SNAKEMAKE, *args, "--dry-run", "--forceall", "--nolock", "--quiet", "rules"]
    return subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, timeout=300)


def job_counts(*args: str) -> dict[str, int]:
    """Planned jobs per rule of a dry run (the same arguments are planned once per session)."""
    return dict(_job_counts(args))


@functools.cache
def _job_counts(args: tuple[str, ...]) -> tuple[tuple[str, int], ...]:
    proc = dry_run(*args)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    text = proc.stdout + proc.stderr
    assert "Job stats:" in text, text
    return tuple(job_stats(text).items())


def expected(config_overrides=None, *files):
    config = load_campaign(*[ROOT / f for f in files], overrides=config_overrides)
    return planned_counts(config)


def check(counts, want):
    for rule, n in want.items():
        assert counts.get(rule, 0) == n, (rule, counts)


def test_default_campaign_dag():
    counts = job_counts()
    check(counts, expected())
    check(counts, {"baseflow": 1, "pulse": 3, "multisine": 3, "sine": 0, "maneuver": 1, "rom": 1})
    for fig in ("fig1_maneuver", "fig2_pulse_response", "fig3_bode", "fig4_combined_maneuver"):
        assert counts[fig] == 1
    assert counts["pulse_vs_mode"] == 1 and "pulse_vs_mach" not in counts
    assert counts["rom_summary"] == 1 and counts["campaign_cost"] == 1
    assert not any(rule.startswith("grid") for rule in counts), "grid study is not in `all`"


def test_sweep_config_fans_out_to_eight_pulses():
    counts = job_counts("--configfile", "tests/configs/sweep.yaml")
    check(counts, expected(None, "tests/configs/sweep.yaml"))
    check(counts, {"baseflow": 2, "pulse": 8, "identify": 8, "rom": 2, "multisine": 8, "bode": 8})
    assert counts["pulse_vs_mach"] == 1 and counts["pulse_vs_mode"] == 1


def test_paired_pulses_plan_a_minus_pulse_per_input_and_feed_its_models():
    """pulse.paired: one -W_max pulse beside each pulse; identify, pulse_check and
    model_reduction read both (the pair's odd part); nothing else changes."""
    counts = job_counts("--config", "pulse={paired: true}")
    check(counts, expected({"pulse": {"paired": True}}))
    assert counts["pulse_minus"] == counts["pulse"] == 3
    assert "pulse_minus" not in job_counts()


def test_command_line_override():
    counts = job_counts("--config", "modes=[1,2]")
    check(counts, {"pulse": 2, "identify": 2, "multisine": 2, "maneuver": 1})
    counts = job_counts("--config", "modes=[1,2]", "mach=[0.1,0.3]", "rigid=[pitch]")
    check(counts, {"baseflow": 2, "pulse": 6, "rom": 2})


def test_single_and_multisine_excitation_plan_their_validation_runs_and_the_check_both():
    """sine.excitation multisine (the default): one multisine DNS per input feeds each Bode
    check; single: one run per frequency (config/coarse.yaml); `multisine_check` plans both
    kinds for the comparison table."""
    counts = job_counts("--config", "sine={excitation: single}")
    check(counts, expected({"sine": {"excitation": "single"}}))
    check(counts, {"multisine": 0, "sine": 12, "bode": 3, "campaign_cost": 1})
    coarse = job_counts("--configfile", "config/coarse.yaml")
    check(coarse, expected(None, "config/coarse.yaml"))
    check(coarse, {"baseflow": 1, "pulse": 3, "sine": 12, "multisine": 0, "maneuver": 1})
    counts = job_counts("multisine_check")
    check(counts, {"multisine": 3, "sine": 12, "multisine_check": 1, "bode": 0})
    proc = dry_run("--config", "sine={excitation: multisine, omega: [1.0, 1.4142]}")
    text = proc.stdout + proc.stderr
    assert proc.returncode != 0 and "sine.omega" in text and "not integer multiples" in text


def test_mach_sweep_target_plans_pulses_and_models_at_every_mach_number():
    """`snakemake mach_sweep --configfile config/mach_sweep.yaml`: modes 1 and 2 at three Mach
    numbers, pulses and models only (no sine runs), the table and the Mach figure."""
    counts = job_counts("mach_sweep", "--configfile", "config/mach_sweep.yaml")
    check(counts, {"baseflow": 3, "pulse": 6, "identify": 6, "pulse_check": 6,
                   "mach_sweep_table": 1, "pulse_vs_mach": 1, "sine": 0})  # fmt: skip


def test_control_target_reduces_every_mode_model():
    counts = job_counts("control")
    check(counts, {"model_reduction": 3, "control": 1, "identify": 3, "bode": 3})
    # the two servos (LQG, H-infinity) on the three reduced models, a closed-loop DNS per
    # servo and task (two tracking, one gust), the gust with the loop open and its lift's
    # model, one summary
    check(counts, {"servo": 2, "closed_loop": 6, "gust_open": 1, "gust_model": 1,
                   "control_summary": 1, "baseflow": 1})  # fmt: skip
    assert "rom_summary" not in counts
    counts = job_counts("control", "--config", "control={controllers: [lqg]}")
    check(counts, {"servo": 1, "closed_loop": 3, "gust_open": 1, "control_summary": 1})


def test_control_amplitude_target_runs_every_task_at_each_multiple_with_the_same_servos():
    """`snakemake control_amplitude`: at 2x and 5x, a closed-loop DNS per servo and task and
    an open-loop gust each, the servos of `control` (not redesigned), one table."""
    counts = job_counts("control_amplitude")
    check(counts, {"closed_loop_scaled": 12, "gust_open_scaled": 2, "closed_loop": 6,
                   "gust_open": 1, "servo": 2, "control_amplitude": 1})  # fmt: skip
    assert "control_amplitude" not in job_counts("control")


def test_physics_tests_target_is_one_job_outside_all():
    """`snakemake physics_tests`: the physics-marked checks as one job, not part of `all`."""
    assert job_counts("physics_tests") == {"physics_tests": 1}
    assert "physics_tests" not in job_counts()


def test_rigid_inputs_add_their_checks_to_all():
    counts = job_counts("--config", "rigid=[plunge,pitch]")
    check(counts, {"pulse": 5, "identify": 5, "rigid_checks": 1})
    assert "rigid_checks" not in job_counts()
    counts = job_counts("control", "--config", "rigid=[plunge]")
    check(counts, {"gust_plunge": 1, "gust_open": 1})
    assert "gust_plunge" not in job_counts("control")


def test_grid_convergence_target():
    counts = job_counts("grid_convergence")
    check(counts, {"grid_baseflow": 3, "grid_pulse": 3, "grid_convergence": 1})
    assert "pulse" not in counts


def test_steady_lift_grid_sequencing_chains_the_grids():
    """Study `fine` (config/studies/fine.yaml): six grids x two inputs; with sequence, asking for
    the finest grid's run of one input brings in the five coarser ones it starts from."""
    counts = job_counts("steady_lift", "--config", "steady_lift={studies: [fine]}")
    check(counts, {"steady_run": 12, "steady_study": 1})
    counts = job_counts("results/steady_lift/fine/x3fine/mode1.nc")
    check(counts, {"steady_run": 6})
    counts = job_counts("results/steady_lift/default/fine/mode1.nc")  # default: no sequencing
    check(counts, {"steady_run": 1})


def test_each_study_gets_its_own_runs_and_table():
    """Studies are a wildcard: results/steady_lift/{study}/... and steady_lift_{study}.csv, so
    studies never overwrite each other's files; the default target builds the default study."""
    assert job_counts("results/tables/steady_lift_consistent.csv")["steady_study"] == 1
    assert job_counts("results/tables/steady_lift_consistent.csv")["steady_run"] == 12
    counts = job_counts("steady_lift")
    check(counts, {"steady_study": 1, "steady_run": 12})  # default: 3 grids x 4 inputs
    proc = dry_run("results/tables/steady_lift.csv")  # no rule writes it now
    assert proc.returncode != 0 and "steady_lift.csv" in proc.stdout + proc.stderr


def test_thickness_trend_plans_every_run_of_its_studies_in_one_dag():
    """Target thickness_trend builds the tables of its studies, and so every run of them, in one
    DAG: the four consistent studies (3 + 4 + 4 + 5 grids, modes 1-3). A study that is not
    defined stops the workflow at parse time, naming the key."""
    counts = job_counts("thickness_trend")
    check(counts, {"thickness_trend": 1, "steady_study": 4, "steady_run": 3 * (3 + 4 + 4 + 5)})
    proc = dry_run(
        "thickness_trend", "--config", "thickness_trend={studies: [never_run_a, never_run_b]}"
    )
    text = proc.stdout + proc.stderr
    assert proc.returncode != 0 and "never_run_a" in text and "thickness_trend.studies" in text


@pytest.mark.parametrize(
    "arg, key",
    [("mach=[0.9]", "mach"), ("typo_key=1", "typo_key"), ("modes=[0]", "modes")],
)
def test_bad_config_fails_at_parse_time_naming_the_key(arg, key):
    proc = dry_run("--config", arg)
    assert proc.returncode != 0
    assert key in proc.stdout + proc.stderr


def test_snakemake_lint_is_clean():
    proc = subprocess.run(
        [*SNAKEMAKE, "--lint", "--nolock"], cwd=ROOT, capture_output=True, text=True, timeout=300
    )
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert "Congratulations" in proc.stdout + proc.stderr, proc.stdout + proc.stderr


def test_snakefiles_are_snakefmt_formatted():
    files = [
        "Snakefile",
        *sorted(str(p.relative_to(ROOT)) for p in ROOT.glob("workflow/rules/*.smk")),
    ]
    proc = subprocess.run(
        [sys.executable, "-m", "snakefmt", "--check", *files],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 0, proc.stdout + proc.stderr


def test_python_is_ruff_clean():
    proc = subprocess.run(
        [sys.executable, "-m", "ruff", "check", "."],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 0, proc.stdout + proc.stderr
