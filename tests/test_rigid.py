"""Physics (marker `physics`): plunge and pitch on the default campaign's grid, identified from
their pulses as the workflow does, pass every rigid check (`validation.rigid_checks`): a held
plunge carries no lift, the plunge rate's lift is -(pitch's lift slope + the base drag), and
both lags agree with Theodorsen's within the stated tolerances. About 5 min on 2 cores."""

from __future__ import annotations

import copy

import pytest
import xarray as xr

from flexwing import cases, sysid, validation
from flexwing.dns import run_baseflow, run_forced

pytestmark = pytest.mark.physics


def test_plunge_and_pitch_pass_the_rigid_checks_on_the_default_grid(tmp_path, campaign_config):
    config = campaign_config(overrides={"rigid": ["plunge", "pitch"]})
    base = tmp_path / "base.nc"
    run_baseflow(cases.baseflow_case(config, "0.2"), base)
    models = {}
    for label in ("plunge", "pitch"):
        case = cases.pulse_case(config, "0.2", label)
        case["run"]["progress_seconds"] = 60.0
        ds = run_forced(case, tmp_path / f"{label}.nc", base)
        options = copy.deepcopy(config["sysid"])
        models[label] = sysid.identify_pulse(ds, order=options.pop("order", None), **options)
    with xr.open_dataset(base) as b:
        drag = float(b.attrs["cd"])
    checks = validation.rigid_checks(models, config["body"]["pitch_axis"], drag=drag)
    print(checks.to_string())
    assert checks["pass"].all(), checks


def test_pitch_step_on_the_default_grid_against_lean_s2(tmp_path, campaign_config):
    """A 0.1 deg pitch step about the leading edge at M = 0.1, held to t = 20, on the default
    grid, against the same run on lean s2 (config/converged.yaml; its column of
    docs/results/rigid/pitch_step.csv, `benchmarks/pitch_step.py`): within 3 % over t = 1-20.
    The reference's own convergence: lean s2's held modes lie within 1 % of the four-grid
    bands (docs/dns.md, "The mapped frame"). About 3 min on 2 cores."""
    from pathlib import Path

    import numpy as np
    import pandas as pd

    ref = pd.read_csv(Path(__file__).resolve().parents[1] / "docs/results/rigid/pitch_step.csv")
    base_case, case = cases.pitch_step_cases(campaign_config(), 0.1, 20.0, 0.05)
    case["run"] = {"progress_seconds": 60.0}
    base = tmp_path / "base.nc"
    run_baseflow(base_case, base)
    ds = run_forced(case, tmp_path / "step.nc", base)
    np.testing.assert_allclose(ds["time"].values, ref["time"].values)
    window = (ref["time"] >= 1.0).to_numpy()
    rel = ds["cl"].values[window] / ref["s2"].to_numpy()[window] - 1.0
    print(f"default against lean s2, t = 1-20: mean {rel.mean():+.4f}, "
          f"largest {np.abs(rel).max():.4f}")  # fmt: skip
    assert np.abs(rel).max() <= 0.03
