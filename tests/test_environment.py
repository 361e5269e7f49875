"""The conda environment of the rules (envs/flexwing.yaml) against the package's own
dependencies (pyproject.toml). The machines that run the tests reach PyPI and Debian only,
not conda-forge, so the file cannot be solved here (conda-lock, which PyPI serves, would need
the channel); what can be checked is that it parses and pins what the package needs, at the
same lower bounds."""

from __future__ import annotations

import re
import tomllib
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]
#: conda-forge names of the PyPI distributions where they differ
CONDA_NAME = {"control": "python-control", "netCDF4": "netcdf4", "matplotlib": "matplotlib-base"}
#: needed by the Snakemake driver (and the report), not inside a rule's environment
DRIVER_ONLY = {"snakemake", "pygments"}


def _split(spec: str) -> tuple[str, str]:
    m = re.fullmatch(r"([A-Za-z0-9_.-]+)\s*(.*)", spec.strip())
    assert m, spec
    return m.group(1), m.group(2).strip()


def test_conda_environment_pins_every_runtime_dependency_at_the_same_bound():
    env = yaml.safe_load((ROOT / "envs" / "flexwing.yaml").read_text())
    assert env["channels"][0] == "conda-forge"
    conda = dict(_split(d) for d in env["dependencies"] if isinstance(d, str))
    assert conda.pop("python") == "=3.11"
    pip = next(d["pip"] for d in env["dependencies"] if isinstance(d, dict))
    assert "-e ../" in pip  # the package itself, from the checkout
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    for spec in project["dependencies"]:
        name, bound = _split(spec)
        if name in DRIVER_ONLY:
            continue
        cname = CONDA_NAME.get(name, name)
        assert cname in conda, f"{name} ({cname}) is missing from envs/flexwing.yaml"
        assert conda[cname] == bound, f"{cname}: {conda[cname]!r} != pyproject's {bound!r}"
    assert project["requires-python"] == ">=3.11"
