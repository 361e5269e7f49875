"""Shared test fixtures: known-answer LTI systems for the identification tests (synthetic, not
DNS) and `run_cli`, the `flexwing` command in a subprocess."""

import os

# BLAS threads compete with numba's and with parallel Snakemake jobs on a small machine
# (a 300 x 300 SVD was measured 80x slower oversubscribed); the tests use one.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import subprocess  # noqa: E402
import sys  # noqa: E402
from collections.abc import Mapping  # noqa: E402
from pathlib import Path  # noqa: E402
from typing import Any  # noqa: E402

import control  # noqa: E402
import numpy as np
import pytest
import xarray as xr

from flexwing import rom
from flexwing.runtime import configure

# the tests run the DNS and draw figures as the entry points do (the numerics' LLVM, OpenMP
# and threading-layer settings, the Agg backend): importing flexwing sets none of them
configure()

ROOT = Path(__file__).resolve().parents[1]


# the rule scripts import their helper module (`from _common import ...`) as under Snakemake,
# which puts their folder on sys.path
sys.path.insert(0, str(ROOT / "workflow" / "scripts"))

SCHEMA = ROOT / "workflow" / "schemas" / "config.schema.yaml"
#: the canonical ramp-up/hold/ramp-down of eq. 6 (Eldredge, Wang & Ol), W_max = 0.01
RAMP = {"kind": "ramp_hold", "w_max": 0.01, "a": 11.0, "t1": 1.0, "t2": 3.0, "t3": 4.0, "t4": 6.0}
STUDIES = ROOT / "config" / "studies"


def load_campaign(*extra, overrides=None):
    """config/config.yaml with the overlays ``extra`` (paths) and ``overrides`` on top, the
    studies of config/studies read in, validated and checked as the workflow does."""
    from flexwing.config import load_config

    paths = [ROOT / "config" / "config.yaml", *extra]
    return load_config(*paths, schema=SCHEMA, studies=STUDIES, overrides=overrides)[0]


def job_stats(text: str) -> dict[str, int]:
    """rule -> job count from the "Job stats:" table Snakemake prints (empty if none)."""
    import re

    if "Job stats:" not in text:
        return {}
    counts = {}
    for line in text.split("Job stats:", 1)[1].splitlines():
        m = re.fullmatch(r"\s*([A-Za-z_]\w*)\s+(\d+)\s*", line)
        if m and m.group(1) != "total":
            counts[m.group(1)] = int(m.group(2))
        elif counts and not line.strip():
            break
    return counts


def job_counts(config):
    """The number of jobs per DNS and model rule that the default target ``all`` must plan for
    a config (the oracle of the DAG tests)."""
    from flexwing.cases import maneuver_names
    from flexwing.config import input_labels

    n_mach = len(config["mach"])
    n_in = len(input_labels(config))
    n_w = len(config["sine"]["omega"])
    n_man = len(maneuver_names(config))
    multi = config["sine"]["excitation"] == "multisine"
    return {
        "baseflow": n_mach,
        "pulse": n_in * n_mach,
        "pulse_minus": n_in * n_mach if config["pulse"]["paired"] else 0,
        "identify": n_in * n_mach,
        "rom": n_mach,
        "sine": 0 if multi else n_in * n_mach * n_w,
        "multisine": n_in * n_mach if multi else 0,
        "bode": n_in * n_mach,
        "maneuver": n_man * n_mach,
        "maneuver_compare": n_man * n_mach,
    }


@pytest.fixture
def campaign_config():
    """`campaign_config(overrides=...)`: :func:`load_campaign` as a fixture."""
    return load_campaign


@pytest.fixture
def run_cli():
    """`run_cli("dns", case, "--out", out)`: the `flexwing` command in a fresh interpreter,
    its exit status and captured text (subprocess.CompletedProcess)."""

    def run(*args):
        return subprocess.run(
            [sys.executable, "-m", "flexwing.cli", *map(str, args)],
            capture_output=True,
            text=True,
        )

    return run


def response_dataset(
    model,
    t,
    inputs: Mapping[str, Any],
    *,
    mach: float = np.nan,
    reynolds: float = np.nan,
    noise: float = 0.0,
    seed: int | None = 0,
    attrs: Mapping[str, Any] | None = None,
) -> xr.Dataset:
    """Lift of a model in the DNS output contract (dims time, input; cl, cd, W, W_dot, W_ddot).

    Used to build synthetic known-answer data for tests (cd is zero; optional Gaussian noise of
    standard deviation ``noise`` on cl). Not DNS.
    """
    t = np.asarray(t, dtype=float)
    labels = list(inputs)
    cl = rom.simulate(model, t, inputs)
    if noise:
        cl = cl + np.random.default_rng(seed).normal(0.0, noise, t.size)
    arr = {k: [] for k in ("W", "W_dot", "W_ddot")}
    for lab in labels:
        for k, x in zip(arr, rom._input_arrays(inputs[lab], t), strict=True):
            arr[k].append(x)
    ds = xr.Dataset(
        {
            "cl": (
                "time",
                cl,
                {"units": "1", "long_name": "lift coefficient relative to base flow"},
            ),
            "cd": ("time", np.zeros_like(t), {"units": "1", "long_name": "drag coefficient"}),
            "W": (("input", "time"), np.array(arr["W"]), {"units": "c", "long_name": "input"}),
            "W_dot": (("input", "time"), np.array(arr["W_dot"]), {"units": "U"}),
            "W_ddot": (("input", "time"), np.array(arr["W_ddot"]), {"units": "U^2/c"}),
        },
        coords={"time": ("time", t, {"units": "c/U"}), "input": labels},
        attrs={
            "mach": float(mach),
            "reynolds": float(reynolds),
            "source": "synthetic (model)",
            **(dict(attrs) if attrs else {}),
        },
    )
    return ds


# Theodorsen's C(k) as 4 states (Brunton & Rowley 2013, anchors.md), time in semichords b/U
TH_A0 = [-1.158, -0.3052, -0.02028, -2.325e-4]
TH_C = [0.124, 0.08667, 0.008805, 1.156e-4]
TH_D = 0.5


def theodorsen_c():
    """(A, B, C, D) of C(k) in c/U time units (c = 2b: s_b = s/2, so A and B double)."""
    A = np.zeros((4, 4))
    A[0], A[1:, :3] = TH_A0, np.eye(3)
    return 2 * A, 2 * np.eye(4)[:, :1], np.array([TH_C]), TH_D


def _ss(A, B, C, D, lab, nx):
    states = [f"x{i}_{lab}" for i in range(nx)] + [f"W_{lab}", f"W_dot_{lab}"]
    return control.StateSpace(A, B, C, D, inputs=[f"W_ddot_{lab}"], outputs=["C_L"], states=states)


def pitch_truth(a=-0.5, lab="pitch"):
    """Theodorsen pitch about a (semichords from mid-chord), anchors.md; input alpha_ddot."""
    Ac, Bc, Cc, Dc = theodorsen_c()
    q = 0.5 * (0.5 - a)
    A = np.zeros((6, 6))
    A[:4, :4], A[:4, 4:5], A[:4, 5:6], A[4, 5] = Ac, Bc, q * Bc, 1.0
    B = np.eye(6)[:, 5:]
    C = np.hstack([2 * np.pi * Cc, [[2 * np.pi * Dc, np.pi / 2 + 2 * np.pi * Dc * q]]])
    return _ss(A, B, C, [[-np.pi / 4 * a]], lab, 4)


def plunge_truth(lab="plunge"):
    """Theodorsen plunge, h up: C_L = -(pi/2) h_ddot - 2 pi C(k) h_dot (c = 1, time c/U)."""
    Ac, Bc, Cc, Dc = theodorsen_c()
    A = np.zeros((6, 6))
    A[:4, :4], A[:4, 5:6], A[4, 5] = Ac, Bc, 1.0
    C = np.hstack([-2 * np.pi * Cc, [[0.0, -2 * np.pi * Dc]]])
    states = [f"x{i}_{lab}" for i in range(4)] + [f"W_{lab}", f"W_dot_{lab}"]
    return control.StateSpace(
        A,
        np.eye(6)[:, 5:],
        C,
        [[-np.pi / 2]],
        inputs=[f"W_ddot_{lab}"],
        outputs=["C_L"],
        states=states,
    )


def pulse_data(truth, label, grid, pulse, noise=0.0, seed=0):
    """Lift of the true LTI system under the paper's pulse, optional noise (fraction of the
    post-pulse peak lift)."""
    ds = response_dataset(truth, grid, {label: pulse}, mach=0.2, reynolds=100.0)
    if noise:
        scale = np.abs(ds.cl.values[grid > 0.05]).max()
        rng = np.random.default_rng(seed)
        ds["cl"] = ds.cl + rng.normal(0.0, noise * scale, grid.size)
    return ds


def compressible_truth(C_W=6.0, mach=0.2, k=1, lab="mode1"):
    """C_L/W = C_W C(s) + Dp tau s^2/(tau s + 1): piston lift Dp = -8/(k pi M) per W_dot that
    relaxes over tau = M/(1+M), then Theodorsen-lagged quasi-steady lift: a RHP zero."""
    Ac, Bc, Cc, Dc = theodorsen_c()
    Dp, tau = -8 / (k * np.pi * mach), mach / (1 + mach)
    A = np.zeros((7, 7))
    A[:4, :4], A[:4, 5:6], A[4, 4], A[4, 6], A[5, 6] = Ac, Bc, -1 / tau, 1 / tau, 1.0
    C = np.zeros((1, 7))
    C[0, :4], C[0, 4], C[0, 5], C[0, 6] = C_W * Cc, -Dp, C_W * Dc, Dp
    return _ss(A, np.eye(7)[:, 6:], C, [[0.0]], lab, 5)


@pytest.fixture(scope="session")
def pulse_grid():
    """DNS-like output times: 1e-4 during the pulse, 0.01 after, to t = 300."""
    return np.unique(np.concatenate([np.arange(0, 0.05, 1e-4), np.arange(0.05, 300 + 1e-9, 0.01)]))


@pytest.fixture(scope="session")
def paper_pulse():
    from flexwing.maneuvers import LinearRamp

    return LinearRamp(w_max=0.0017453, a=1000.0, t1=0.01, t2=0.011)  # paper's, started from rest


@pytest.fixture(scope="session")
def theodorsen_models(pulse_grid, paper_pulse):
    """Pitch (about the quarter chord) and plunge models identified from the pulse responses of
    Theodorsen's own lift (Brunton & Rowley's 4-state C(k), within 0.1 % of the exact one)."""
    from flexwing.sysid import identify_pulse

    return {
        "pitch": identify_pulse(pulse_data(pitch_truth(), "pitch", pulse_grid, paper_pulse)),
        "plunge": identify_pulse(pulse_data(plunge_truth(), "plunge", pulse_grid, paper_pulse)),
    }
