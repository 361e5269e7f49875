"""The `flexwing` command's `baseflow`, `check` and `config-doc` subcommands on a tiny case
(tests/test_dns_run.py's TINY grid, under a second of compute)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import xarray as xr
import yaml
from test_dns_run import TINY

from flexwing import cli
from flexwing.config import schema_markdown
from flexwing.dns.case import validate_case
from flexwing.dns.setup import build_solver
from flexwing.dns.solver import CFL_LIMIT, FOURIER_LIMIT

ROOT = Path(__file__).resolve().parents[1]


def _case_file(tmp_path, case, name="case.yaml"):
    path = tmp_path / name
    path.write_text(yaml.safe_dump(case))
    return path


def test_check_prints_the_free_stream_limit_of_the_solver(tmp_path, capsys):
    """The limit printed (4 significant digits) is that of the solver's own rates on the free
    stream, min(CFL / rate_acoustic, Fourier / rate_viscous), to the printed rounding (5e-4
    relative); a bad case exits 2 naming its key, before any compute."""
    f = _case_file(tmp_path, TINY)
    assert cli.main(["check", str(f)]) == 0
    out = capsys.readouterr().out
    assert out.startswith(f"{f}: valid; free-stream stability limit dt = ")
    printed = float(out.rsplit("=", 1)[1])
    ra, rv, bad = build_solver(validate_case(TINY), with_inputs=False).rates()
    ref = min(CFL_LIMIT / ra, FOURIER_LIMIT / rv)
    assert not bad and abs(printed - ref) <= 5e-4 * ref
    bad_file = _case_file(tmp_path, dict(TINY, grid={**TINY["grid"], "nx": -4}), "bad.yaml")
    assert cli.main(["check", str(bad_file)]) == 2
    assert "grid.nx" in capsys.readouterr().err


def test_config_doc_prints_the_reference_of_the_schema(tmp_path, capsys, monkeypatch):
    """From the repository root the default schema's reference (every top-level key a row);
    --schema another one's."""
    monkeypatch.chdir(ROOT)
    assert cli.main(["config-doc"]) == 0
    out = capsys.readouterr().out
    schema = ROOT / "workflow" / "schemas" / "config.schema.yaml"
    assert out == schema_markdown(schema)
    for key in yaml.safe_load(schema.read_text())["properties"]:
        assert f"| `{key}` |" in out or f"| `{key}." in out, key
    tiny = tmp_path / "tiny.schema.yaml"
    tiny.write_text(yaml.safe_dump({
        "description": "A tiny schema.", "type": "object",
        "properties": {"cells": {"type": "integer", "minimum": 1, "default": 8,
                                 "description": "number of cells"}},
    }))  # fmt: skip
    assert cli.main(["config-doc", "--schema", str(tiny)]) == 0
    out = capsys.readouterr().out
    assert "A tiny schema." in out and "number of cells" in out and "`cells`" in out
    assert "| `mach`" not in out  # not the default schema's keys


def test_baseflow_converges_and_a_short_march_fails_with_its_state_kept(tmp_path, run_cli):
    """`flexwing baseflow` (a fresh interpreter) writes a base flow converged to the case's
    residual tolerance, symmetric (zero lift at zero incidence), and leaves no checkpoint at
    the --checkpoint path; a march stopped by baseflow.t_max exits 3 and keeps its state there,
    from which the longer march continues to the same flow, bit for bit."""
    f = _case_file(tmp_path, TINY)
    out, ckpt = tmp_path / "base.nc", tmp_path / "ck" / "b.npz"
    ckpt.parent.mkdir()
    r = run_cli("baseflow", f, "--out", out, "--checkpoint", ckpt)
    assert r.returncode == 0, r.stderr
    assert "converged" in r.stderr and not ckpt.exists()
    with xr.open_dataset(out) as ds:
        assert ds.attrs["residual"] <= TINY["baseflow"]["residual_tol"]
        assert abs(ds.attrs["cl"]) < 1e-10
        full_steps = int(ds.attrs["steps"])
    short = dict(TINY, baseflow={**TINY["baseflow"], "t_max": 1.0})
    f2 = _case_file(tmp_path, short, "short.yaml")
    out2 = tmp_path / "short.nc"
    assert cli.main(["baseflow", str(f2), "--out", str(out2), "--checkpoint", str(ckpt)]) == 3
    assert ckpt.exists() and not out2.exists()
    assert cli.main(["baseflow", str(f), "--out", str(out2), "--checkpoint", str(ckpt)]) == 0
    with xr.open_dataset(out2) as ds, xr.open_dataset(out) as ref:
        assert int(ds.attrs["steps"]) == full_steps  # continued, not restarted
        assert np.array_equal(ds["rho"].values, ref["rho"].values)
