"""The model against a DNS run in time: the same inputs, the lift of each and Brunton's error.

- :func:`check_inputs`: that the run's recorded W(t) is the maneuver the model is given;
- :func:`lift_comparison`: the model driven by the inputs of a DNS run (pulse or combined
  maneuver, paper fig. 4) against the DNS lift, with Brunton's error
  e = ||C_L,DNS - C_L,ROM||_2 / ||C_L,DNS||_2.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import xarray as xr

from .. import rom
from ..maneuvers import maneuver_from_dict
from ..provenance import provenance_attrs

__all__ = ["check_inputs", "lift_comparison"]


def check_inputs(ds: xr.Dataset, inputs: Mapping[str, object], rtol: float = 1e-6) -> None:
    """Check that a DNS run's recorded W(t) is the maneuver the model is about to be given.

    Parameters
    ----------
    ds : xarray.Dataset
        The DNS run (``W`` on dims ``input``, ``time``).
    inputs : mapping
        Input label -> maneuver or maneuver dict.
    rtol : float
        The largest difference allowed, relative to the maneuver's largest |W|.

    Raises
    ------
    ValueError
        Where an input is not in the run or its W(t) differs by more than ``rtol``.
    """
    t = ds["time"].values
    have = {str(v) for v in np.atleast_1d(ds["input"].values)}
    if set(inputs) - have:
        raise ValueError(f"inputs {sorted(set(inputs) - have)} are not in the DNS run ({have})")
    for label, spec in inputs.items():
        m = maneuver_from_dict(dict(spec)) if isinstance(spec, Mapping) else spec
        w_model = np.asarray(m(t)[0], float)
        w_dns = ds["W"].sel(input=label).values
        scale = max(np.max(np.abs(w_model)), 1e-300)
        err = np.max(np.abs(w_dns - w_model)) / scale
        if err > rtol:
            raise ValueError(
                f"input {label}: the DNS run's W(t) differs from the maneuver by {err:.2e} "
                f"(relative): the run was made with other inputs"
            )


def lift_comparison(ds: xr.Dataset, model, inputs: Mapping[str, object]) -> xr.Dataset:
    """Drive ``model`` with ``inputs`` (label -> maneuver or maneuver dict) on the DNS times.

    Returns a dataset (dim ``time``) with ``cl_dns``, ``cl_rom`` and the inputs ``W`` (dim
    ``input``), and the attribute ``error`` = ||C_L,DNS - C_L,ROM||_2 / ||C_L,DNS||_2.

    Parameters
    ----------
    ds : xarray.Dataset
        The DNS run (``cl``, ``W``), whose inputs must be ``inputs`` (:func:`check_inputs`).
    model : optional
        Anything :func:`flexwing.rom.simulate` accepts.
    inputs : mapping
        Input label -> maneuver or maneuver dict.

    Returns
    -------
    xarray.Dataset
        ``cl_dns``, ``cl_rom``, ``W``; attributes ``error``, ``error_definition``, ``inputs``,
        ``mach``, ``alpha0_deg``, ``reynolds`` and the provenance.
    """
    check_inputs(ds, inputs)
    maneuvers = {
        k: maneuver_from_dict(dict(v)) if isinstance(v, Mapping) else v for k, v in inputs.items()
    }
    t = ds["time"].values
    cl_rom = np.asarray(rom.simulate(model, t, maneuvers), float).reshape(-1)
    cl_dns = ds["cl"].values.astype(float)
    err = float(rom.relative_l2_error(cl_dns, cl_rom))
    out = xr.Dataset(
        {
            "cl_dns": ("time", cl_dns, {"long_name": "lift coefficient, DNS", "units": "1"}),
            "cl_rom": ("time", cl_rom, {"long_name": "lift coefficient, model", "units": "1"}),
            "W": ds["W"].sel(input=list(inputs)),
        },
        coords={"time": ds["time"]},
        attrs={
            **provenance_attrs(),
            "error": err,
            "error_definition": "||cl_dns - cl_rom||_2 / ||cl_dns||_2",
            "inputs": ",".join(inputs),
            "mach": float(ds.attrs.get("mach", np.nan)),
            "alpha0_deg": float(ds.attrs.get("alpha0_deg", 0.0)),
            "reynolds": float(ds.attrs.get("reynolds", np.nan)),
        },
    )
    return out
