"""The conda environment of the rules (envs/flexwing.yaml) and the lock
(requirements/constraints.txt) against the package's own dependencies (pyproject.toml). The
machines that run the tests reach PyPI and Debian only, not conda-forge, so the file cannot be
solved here (conda-lock, which PyPI serves, would need the channel); what can be checked is that
it parses and pins what the package needs at the lock's versions, which lie in pyproject's
ranges, and that the README's commands and CI install with the lock."""

from __future__ import annotations

import re
import tomllib
from pathlib import Path

import yaml
from packaging.requirements import Requirement
from packaging.utils import canonicalize_name

ROOT = Path(__file__).resolve().parents[1]
#: conda-forge names of the PyPI distributions where they differ
CONDA_NAME = {"control": "python-control", "netCDF4": "netcdf4", "matplotlib": "matplotlib-base"}
#: needed by the Snakemake driver (and the report), not inside a rule's environment
DRIVER_ONLY = {"snakemake", "pygments"}


def _split(spec: str) -> tuple[str, str]:
    m = re.fullmatch(r"([A-Za-z0-9_.-]+)\s*(.*)", spec.strip())
    assert m, spec
    return m.group(1), m.group(2).strip()


def _lock() -> dict[str, str]:
    """requirements/constraints.txt as {canonical name: exact version}."""
    lines = (ROOT / "requirements" / "constraints.txt").read_text().splitlines()
    pins = [ln.split("==") for ln in lines if ln.strip() and not ln.startswith("#")]
    assert all(len(p) == 2 for p in pins), "the lock holds exact pins (name==version) only"
    return {canonicalize_name(n): v.strip() for n, v in pins}


def test_lock_pins_every_dependency_within_pyprojects_ranges():
    lock = _lock()
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    for spec in project["dependencies"] + project["optional-dependencies"]["test"]:
        req = Requirement(spec)
        version = lock.get(canonicalize_name(req.name))
        assert version is not None, f"{req.name} is missing from requirements/constraints.txt"
        assert version in req.specifier, f"{req.name}=={version} is outside pyproject's {spec!r}"


def test_readme_commands_and_ci_install_with_the_lock():
    readme = (ROOT / "README.md").read_text()
    commands = [ln for ln in readme.splitlines() if ln.startswith("python3.11 -m venv .venv")]
    assert len(commands) == 2
    install = "pip install -c requirements/constraints.txt -e '.[test]'"
    assert all(install in c for c in commands)
    assert commands[1].endswith("&& pytest")
    ci = (ROOT / ".ci" / "run").read_text().splitlines()
    assert commands[1] in ci  # .ci/run runs exactly the README's second command


def test_conda_environment_pins_every_runtime_dependency_at_the_lock():
    env = yaml.safe_load((ROOT / "envs" / "flexwing.yaml").read_text())
    assert env["channels"][0] == "conda-forge"
    conda = dict(_split(d) for d in env["dependencies"] if isinstance(d, str))
    assert conda.pop("python") == "=3.11"
    pip = next(d["pip"] for d in env["dependencies"] if isinstance(d, dict))
    assert "-e ../" in pip  # the package itself, from the checkout
    assert "-c ../requirements/constraints.txt" in pip  # and what pip adds, under the lock
    lock = _lock()
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    for spec in project["dependencies"]:
        name = Requirement(spec).name
        if name in DRIVER_ONLY:
            continue
        cname = CONDA_NAME.get(name, name)
        assert cname in conda, f"{name} ({cname}) is missing from envs/flexwing.yaml"
        pin = "=" + lock[canonicalize_name(name)]
        assert conda[cname] == pin, f"{cname}: {conda[cname]!r} != the lock's {pin!r}"
    assert project["requires-python"] == ">=3.11"
