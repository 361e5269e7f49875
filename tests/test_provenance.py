"""flexwing.provenance: the code version (package version and git commit) and the attributes
every output file carries."""

from __future__ import annotations

import datetime as dt
import platform
import subprocess
from pathlib import Path

import pytest

from flexwing import __version__, provenance

SRC = Path(provenance.__file__).resolve().parent


def _git(*args) -> str:
    return subprocess.run(["git", *args], cwd=SRC, capture_output=True, text=True).stdout.strip()


def test_code_version_is_the_package_version_and_the_commit():
    if not _git("rev-parse", "--is-inside-work-tree") == "true":
        pytest.skip("the package is not in a git work tree")
    version = provenance.code_version()
    head = _git("rev-parse", "HEAD")
    assert version.startswith(f"{__version__}+")
    rev = version.removeprefix(f"{__version__}+")
    # `git describe --always --dirty --abbrev=12`: a tag or the abbreviated commit, then
    # "-dirty" with uncommitted changes
    dirty = bool(_git("status", "--porcelain", "--untracked-files=no"))
    assert rev.endswith("-dirty") == dirty
    tag = _git("describe", "--tags", "--abbrev=0")
    assert rev.startswith(tag) if tag else rev.removesuffix("-dirty") == head[:12]


def test_code_version_without_git_is_the_package_version(monkeypatch):
    def no_git(*args, **kwargs):
        raise OSError("git not installed")

    monkeypatch.setattr(provenance.subprocess, "run", no_git)
    assert provenance.code_version() == __version__

    def not_a_repo(*args, **kwargs):
        return subprocess.CompletedProcess(args, 128, stdout="", stderr="not a git repository")

    monkeypatch.setattr(provenance.subprocess, "run", not_a_repo)
    assert provenance.code_version() == __version__


def test_provenance_attrs_are_cf_attributes_of_this_run():
    before = dt.datetime.now(dt.UTC).replace(microsecond=0)
    attrs = provenance.provenance_attrs()
    after = dt.datetime.now(dt.UTC)
    assert set(attrs) == {"Conventions", "source", "code_version", "history", "python_version"}
    assert attrs["Conventions"] == "CF-1.10"
    assert attrs["source"] == f"flexwing {attrs['code_version']}"
    assert attrs["code_version"] == provenance.code_version()
    assert attrs["python_version"] == platform.python_version()
    stamp, rest = attrs["history"].split(" ", 1)
    assert before <= dt.datetime.fromisoformat(stamp) <= after
    assert rest == f"created by flexwing on {platform.node()}"
    assert all(isinstance(v, str) for v in attrs.values())  # netCDF-safe
