"""Bad case files fail before any compute, naming the key."""

import copy

import numpy as np
import pytest

from flexwing.dns.case import CaseError, load_case, validate_case

GOOD = {
    "flow": {"reynolds": 100.0, "mach": 0.2},
    "grid": {"extent": 20.0, "nx": 64, "ny": 48, "dx_min": 0.03},
    "numerics": {"sponge_width": 4.0},
    "inputs": {
        "mode1": {"kind": "linear_ramp", "w_max": 0.0017, "a": 100.0, "t1": 0.05, "t2": 0.06}
    },
    "time": {"t_end": 1.0, "dt_output": 0.01},
}


def _with(path, value):
    c = copy.deepcopy(GOOD)
    d = c
    for k in path[:-1]:
        d = d.setdefault(k, {})
    d[path[-1]] = value
    return c


def test_good_case_gets_defaults():
    c = validate_case(GOOD)
    assert c["flow"]["prandtl"] == 0.72 and c["body"]["thickness"] == 0.009
    assert c["time"]["cfl"] <= 2.0


@pytest.mark.parametrize(
    "path, value, key",
    [
        (("flow", "reynolds"), -100.0, "flow.reynolds"),
        (("flow", "mach"), 0.9, "flow.mach"),
        (("flow", "mach"), 0.01, "flow.mach"),
        (("grid", "nx"), 4, "grid.nx"),
        (("time", "cfl"), 3.0, "time.cfl"),
        (("time", "dt"), 1.0, "time.dt"),
        (("flow", "reynold"), 100.0, "flow.reynold"),
        (("solver",), {}, "solver"),
        (("inputs", "mode0"), {"kind": "still"}, "inputs.mode0"),
        (("inputs", "mode1"), {"kind": "linear_ramp", "w_max": 1e-3}, "inputs.mode1"),
        (("numerics", "sponge_width"), 9.9, "numerics.sponge_width"),
        (("body", "bdim_order"), 2, "body.bdim_order"),
        (("gust",), {"amplitude": 0.01, "length": 6.0, "x_start": -0.5}, "gust.x_start"),
    ],
)
def test_bad_case_names_key(path, value, key):
    with pytest.raises(CaseError, match=key.replace(".", r"\.")):
        validate_case(_with(path, value))


def test_yaml_is_read_safely(tmp_path):
    p = tmp_path / "evil.yaml"
    p.write_text("flow: !!python/object/apply:os.system ['echo hacked']\n")
    with pytest.raises(CaseError, match="not valid YAML"):
        load_case(p)


def test_output_times_fine_then_coarse():
    from flexwing.dns.case import output_times

    c = validate_case(_with(("time",), {"t_end": 1.0, "dt_output": 0.1, "dt_output_fine": 0.01,
                                        "t_fine": 0.25}))  # fmt: skip
    t = output_times(c)
    assert t[0] == 0.0 and t[-1] == pytest.approx(1.0)
    assert np.allclose(np.diff(t[:26]), 0.01)
    assert np.allclose(np.diff(t[t >= 0.3 - 1e-12]), 0.1)
    assert np.all(np.diff(t) > 0)
    with pytest.raises(CaseError, match="time.dt_output_fine"):
        validate_case(_with(("time", "dt_output_fine"), 0.5))
