"""No side effects on import: importing flexwing's modules (the figures, the DNS kernels
among them) leaves matplotlib's backend, the environment and numba's threading layers as they
were; the entry points' `flexwing.runtime.configure` sets them (in a fresh interpreter each,
since the tests' own process is configured by conftest)."""

import json
import os
import subprocess
import sys
from pathlib import Path

SRC = Path(__file__).resolve().parents[1] / "src" / "flexwing"
MODULES = sorted(
    ".".join(p.relative_to(SRC.parent).with_suffix("").parts).removesuffix(".__init__")
    for p in SRC.rglob("*.py")
)
#: what configure sets; removed from the child's environment so that a change would show
SETTINGS = ("OMP_WAIT_POLICY", "GOMP_SPINCOUNT", "NUMBA_THREADING_LAYER", "MPLBACKEND")


def _child(code: str) -> dict:
    env = {k: v for k, v in os.environ.items() if k not in SETTINGS}
    env["MPLBACKEND"] = "svg"  # a backend other than the entry points' Agg
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env)
    assert proc.returncode == 0, proc.stderr
    return json.loads(proc.stdout.splitlines()[-1])


_BEFORE = (
    "import importlib, json, os, warnings\n"
    "import matplotlib, numba\n"
    "env0, layers0 = dict(os.environ), list(numba.config.THREADING_LAYER_PRIORITY)\n"
)
_REPORT = (
    "print(json.dumps({'backend': matplotlib.get_backend().lower(),\n"
    "                  'env': sorted(set(os.environ.items()) ^ set(env0.items())),\n"
    "                  'layers': list(numba.config.THREADING_LAYER_PRIORITY),\n"
    "                  'layers0': layers0}))\n"
)


def test_importing_flexwing_changes_no_backend_environment_or_threading_layer():
    assert "flexwing.plots" in MODULES and "flexwing.dns.kernels" in MODULES
    got = _child(_BEFORE + f"for m in {MODULES!r}:\n    importlib.import_module(m)\n" + _REPORT)
    assert got["backend"] == "svg"
    assert got["env"] == []
    assert got["layers"] == got["layers0"]


def test_configure_sets_them_once_and_before_the_threads():
    code = (
        _BEFORE
        + "import flexwing.plots, flexwing.dns.kernels\n"
        + "from flexwing.runtime import configure\n"
        + "with warnings.catch_warnings():\n"
        + "    warnings.simplefilter('error')\n"
        + "    configure()\n"
        + "    configure()  # again: harmless, no warning\n"
        + _REPORT
    )
    got = _child(code)
    assert got["backend"] == "agg"
    assert dict(map(tuple, got["env"])) == {"OMP_WAIT_POLICY": "PASSIVE", "GOMP_SPINCOUNT": "10000"}
    assert got["layers"][0] == "omp"


def test_configure_after_numba_started_its_threads_warns():
    code = (
        "import warnings, numba\n"
        "numba.set_num_threads(1)  # starts the threading layer\n"
        "from flexwing.runtime import configure\n"
        "with warnings.catch_warnings(record=True) as w:\n"
        "    warnings.simplefilter('always')\n"
        "    configure(figures=False)\n"
        "import json\n"
        "print(json.dumps({'warned': [str(x.message) for x in w]}))\n"
    )
    assert any("already running" in m for m in _child(code)["warned"])
