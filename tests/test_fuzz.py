"""Generated bad input (tests/fuzzing.py): every mutation of a valid config or DNS case is either
refused with an error that names a key it touched, or accepted and then usable; never a
traceback. The fast suite runs a few hundred of each; `pytest -m fuzz` thousands. A failure
prints its seed and index: ``fuzzing.mutations(doc, seed, n)`` replays it."""

from __future__ import annotations

import copy
import json
import subprocess
import sys
from pathlib import Path

import pytest
import yaml
from conftest import SCHEMA, STUDIES
from fuzzing import mutations

from flexwing import cases
from flexwing.config import ConfigError, prepare
from flexwing.dns.case import CaseError, validate_case

ROOT = Path(__file__).resolve().parents[1]
CONFIGS = ["config.yaml", "coarse.yaml", "converged.yaml", "mach_sweep.yaml", "paper.yaml"]


def _raw(name: str) -> dict:
    """config/config.yaml with the overlay ``name`` merged on it, as Snakemake reads them."""
    from flexwing.config import merge

    base = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    if name == "config.yaml":
        return base
    return merge(base, yaml.safe_load((ROOT / "config" / name).read_text()) or {})


def config_outcome(doc: dict) -> tuple[str, str]:
    """What the Snakefile does with a config before any job: prepare (schema, defaults, the
    cross-key checks) and every job's DNS case validated. ('accepted', '') or ('refused',
    the message); any other exception propagates: it is a defect."""
    doc = copy.deepcopy(doc)
    try:
        prepare(doc, SCHEMA, STUDIES)
        cases.validate_cases(doc)
    except ConfigError as err:
        return "refused", str(err)
    return "accepted", ""


def _judge(outcome: tuple[str, str], change, where: str) -> str:
    kind, message = outcome
    if kind == "refused":
        named = [n for n in change.names if (n and n in message) or repr(n) in message]
        assert named, f"{where}: {change}: refused without naming a key it touched: {message}"
    return kind


def _run_configs(seed: int, n: int) -> dict:
    counts = {"accepted": 0, "refused": 0}
    for name in CONFIGS:
        doc = _raw(name)
        for i, mutated, change in mutations(doc, seed, n):
            where = f"config {name}, seed {seed}, mutation {i}"
            try:
                outcome = config_outcome(mutated)
            except Exception as err:  # a traceback: the defect this test exists for
                pytest.fail(f"{where}: {change}: {type(err).__name__}: {err}")
            counts[_judge(outcome, change, where)] += 1
    print(f"configs, seed {seed}, {n} per file: {counts}")
    return counts


def test_mutated_configs_are_refused_naming_a_key_or_accepted():
    """300 mutations (60 of each shipped config): zero tracebacks, every refusal names a key
    the mutation touched."""
    counts = _run_configs(seed=20261224, n=60)
    assert sum(counts.values()) == 300 and counts["refused"] > 0 and counts["accepted"] > 0


@pytest.mark.fuzz
def test_mutated_configs_many():
    """3000 mutations (600 of each shipped config), another seed."""
    counts = _run_configs(seed=7, n=600)
    assert sum(counts.values()) == 3000


def _pulse_case() -> dict:
    from conftest import load_campaign

    return cases.pulse_case(load_campaign(), "0.2", "mode1")


def case_outcome(doc: dict) -> tuple[str, str]:
    try:
        validate_case(copy.deepcopy(doc))
    except CaseError as err:
        return "refused", str(err)
    return "accepted", ""


def _run_cases(seed: int, n: int) -> dict:
    counts = {"accepted": 0, "refused": 0}
    base = json.loads(json.dumps(_pulse_case()))
    for i, mutated, change in mutations(base, seed, n):
        where = f"case, seed {seed}, mutation {i}"
        try:
            outcome = case_outcome(mutated)
        except Exception as err:
            pytest.fail(f"{where}: {change}: {type(err).__name__}: {err}")
        counts[_judge(outcome, change, where)] += 1
    print(f"cases, seed {seed}: {counts}")
    return counts


def test_mutated_cases_are_refused_naming_a_key_or_accepted():
    """300 mutations of a pulse case (what `flexwing check` and `flexwing dns` read)."""
    counts = _run_cases(seed=20261224, n=300)
    assert sum(counts.values()) == 300 and counts["refused"] > 0


@pytest.mark.fuzz
def test_mutated_cases_many():
    counts = _run_cases(seed=11, n=3000)
    assert sum(counts.values()) == 3000


def test_flexwing_check_exit_status_on_mutated_cases(tmp_path):
    """The command line on a few mutated cases: exit 0 or 2, the key named on stderr, never a
    traceback (exit 1)."""
    base = json.loads(json.dumps(_pulse_case()))
    for i, mutated, change in mutations(base, seed=3, n=12):
        path = tmp_path / f"case{i}.yaml"
        path.write_text(yaml.safe_dump(mutated, allow_unicode=True))
        run = subprocess.run([sys.executable, "-m", "flexwing.cli", "check", str(path)],
                             capture_output=True, text=True, timeout=120)  # fmt: skip
        assert run.returncode in (0, 2), f"mutation {i}: {change}: {run.stderr[-2000:]}"
        assert "Traceback" not in run.stderr, f"mutation {i}: {change}"


@pytest.mark.parametrize(
    "overrides, key",
    [
        ({"sine": {"omega": [0.1, float("nan")]}}, "sine.omega.1"),  # fuzz: paper.yaml, seed 7, #27
        ({"sine": {"omega": [0.1, float("inf")]}}, "sine.omega.1"),
        ({"pulse": {"w_max": float("nan")}}, "pulse.w_max"),
        ({"reynolds": float("nan")}, "reynolds"),
    ],
)
def test_nan_and_infinity_are_refused_where_a_number_goes(overrides, key):
    """Replayed from the fuzzer: a NaN passes every bound of a schema (each comparison with it
    is false) and reached the tags as 'cannot tag nan'; numbers must be finite."""
    from conftest import load_campaign

    with pytest.raises(ConfigError, match=key.replace(".", r"\.")):
        load_campaign(overrides=overrides)


def test_a_case_key_named_empty_is_named_as_such():
    """Replayed from the fuzzer (case, seed 20261224, #245): a section renamed '' was reported
    as an unknown key '<case>', the case's top level."""
    case = json.loads(json.dumps(_pulse_case()))
    case[""] = case.pop("inputs")
    kind, message = case_outcome(case)
    assert kind == "refused" and "''" in message and "<case>" not in message


@pytest.mark.fuzz
def test_accepted_mutations_are_planned_by_snakemake(tmp_path):
    """The accepted mutations of config.yaml that an overlay can express (values changed,
    lists emptied or extended, keys added: not dropped, renamed or moved, which an overlay on
    config/config.yaml cannot undo) given to `snakemake -n --configfile`: every one planned
    (exit 0), as their cases all passed validate_case. The first 30 of seed 7."""
    doc, planned = _raw("config.yaml"), 0
    for i, mutated, change in mutations(doc, seed=7, n=600):
        if change.kind in ("drop", "rename", "move") or config_outcome(mutated)[0] != "accepted":
            continue
        path = tmp_path / f"m{i}.yaml"
        path.write_text(yaml.safe_dump(mutated, allow_unicode=True))
        run = subprocess.run(
            ["snakemake", "-n", "--quiet", "--configfile", str(path)],
            cwd=ROOT, capture_output=True, text=True, timeout=300,
        )  # fmt: skip
        assert run.returncode == 0, f"seed 7, mutation {i}: {change}: {run.stderr[-3000:]}"
        planned += 1
        if planned == 30:
            break
    assert planned == 30
