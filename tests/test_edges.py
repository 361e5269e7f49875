"""The edges of every numeric range the case schema accepts: each either is refused before any
compute, naming its key, or runs 100 steps stably (finite state, no divergence) from the free
stream past the plate. A range with no bound is tried at a huge value (1e12) and, for an
exclusive bound, just inside it (the bound plus 1e-9 of its scale)."""

from __future__ import annotations

import copy

import numpy as np
import pytest

from flexwing.dns import CaseError, DivergenceError, validate_case
from flexwing.dns.case import CASE_SCHEMA
from flexwing.dns.setup import build_solver

SMALL = {
    "grid": {"extent": 12.0, "nx": 48, "ny": 40, "dx_min": 0.05},
    "numerics": {"sponge_width": 2.5},
    "inputs": {
        "mode1": {"kind": "linear_ramp", "w_max": 0.0017453, "a": 100.0, "t1": 0.05, "t2": 0.06}
    },
    "time": {"t_end": 1.0, "dt_output": 0.01},
    "gust": {"amplitude": 0.01, "length": 6.0, "x_start": -3.0},
}
HUGE = 1e12
# sections whose numbers shape the march (run.* and baseflow.* only steer the loop's I/O)
SECTIONS = ("flow", "grid", "body", "time", "numerics", "gust")


def _numeric_leaves():
    props = CASE_SCHEMA["properties"]
    for section in SECTIONS:
        node = props[section]
        node = CASE_SCHEMA["$defs"]["body"] if "$ref" in node else node
        for key, spec in node["properties"].items():
            types = spec.get("type")
            types = types if isinstance(types, list) else [types]
            if "number" in types or "integer" in types:
                yield section, key, spec


def _edges(spec):
    integer = spec.get("type") == "integer"
    lo = spec.get("minimum", spec.get("exclusiveMinimum"))
    hi = spec.get("maximum", spec.get("exclusiveMaximum"))
    out = []
    if lo is not None:
        out.append(lo if "minimum" in spec else lo + 1e-9 * max(1.0, abs(lo)))
    if hi is not None:
        out.append(hi if "maximum" in spec else hi - 1e-9 * max(1.0, abs(hi)))
    else:
        out.append(HUGE)
    if lo is None:
        out.append(-HUGE)
    return [int(v) if integer else float(v) for v in out]


EDGES = [(s, k, v) for s, k, spec in _numeric_leaves() for v in _edges(spec)]
# the inputs' amplitudes, which their maneuvers bound (dns.case.MAX_DEFLECTION)
AMPLITUDES = [("inputs", "mode1", w) for w in (0.1, -0.1, 0.1000001, 0.5, HUGE, -HUGE)]
AMPLITUDES += [("inputs", "pitch", a) for a in (0.2, 0.2000001, HUGE)]
EDGES += AMPLITUDES
# the grid's node count, which the memory bounds (dns.case.MAX_NODES): the config schema lets
# nx and ny reach 20 000 each
EDGES += [("grid", "nx", 20000)]


@pytest.mark.parametrize("section, key, value", EDGES, ids=[f"{s}.{k}={v:g}" for s, k, v in EDGES])
def test_each_edge_is_refused_naming_its_key_or_runs_100_steps(section, key, value):
    case = copy.deepcopy(SMALL)
    if section == "inputs":  # the ramp of SMALL's input to the amplitude `value`
        case["inputs"] = {key: {**SMALL["inputs"]["mode1"], "w_max": value}}
    elif (section, key, value) == ("grid", "nx", 20000):
        case["grid"].update(nx=20000, ny=20000, extent=60.0, dx_min=1e-3)
    else:
        case.setdefault(section, {})[key] = value
    try:
        case = validate_case(case)
    except CaseError as err:
        assert key in str(err), f"{section}.{key} = {value}: refused without its key: {err}"
        return
    s = build_solver(case)
    try:
        for _ in range(100):
            s.step(case["time"]["dt"] or s.stable_dt())
    except DivergenceError as err:
        pytest.fail(f"{section}.{key} = {value}: accepted, then diverged: {err}")
    assert np.all(np.isfinite(s.q)), f"{section}.{key} = {value}: a non-finite state"
