"""flexwing.campaign: config validation (schema + cross-key checks) and config -> DNS cases."""

from __future__ import annotations

import copy
import math
from pathlib import Path

import pytest
import yaml
from conftest import SAME_FOURTH_GRID, STACKED
from snakemake.exceptions import WorkflowError

from flexwing import campaign
from flexwing.campaign import ConfigError
from flexwing.dns.case import validate_case
from flexwing.maneuvers import maneuver_from_dict

ROOT = Path(__file__).resolve().parents[1]
SCHEMA = ROOT / "workflow" / "schemas" / "config.schema.yaml"
DEFAULT = ROOT / "config" / "config.yaml"


def load(*extra, overrides=None):
    paths = [DEFAULT, *[ROOT / "config" / e for e in extra]]
    config, _ = campaign.load_config(*paths, schema=SCHEMA, overrides=overrides)
    return config


@pytest.fixture(scope="module")
def default():
    return load()


def test_tags_are_plain_decimals():
    assert campaign.tag(0.2) == "0.2"
    assert campaign.tag(4.0) == "4"
    assert campaign.tag(0.05) == "0.05"
    assert campaign.tag(1e-5) == "0.00001"
    with pytest.raises(ValueError):
        campaign.tag(-1.0)
    with pytest.raises(ValueError):
        campaign.tag(math.nan)


def test_default_config_is_the_laptop_campaign(default):
    assert campaign.input_labels(default) == ["mode1", "mode2", "mode3"]
    assert campaign.mach_tags(default) == ["0.2"]
    assert default["reynolds"] == 100.0
    assert campaign.maneuver_names(default) == ["combined"]


def test_every_shipped_config_validates_and_builds_valid_cases():
    overlays = sorted(p.name for p in (ROOT / "config").glob("*.yaml") if p.name != "config.yaml")
    assert {"paper.yaml", "steady_fine.yaml", "steady_thickness.yaml"} <= set(overlays)
    assert set(STACKED) | set(STACKED.values()) <= set(overlays)
    for extra in ([], *([STACKED[o], o] if o in STACKED else [o] for o in overlays)):
        config = load(*extra)
        cases = campaign.all_cases(config, grid_convergence=True)
        for job, case in cases.items():
            validate_case(copy.deepcopy(case)), job


@pytest.mark.parametrize("overlay", sorted(STACKED))
def test_stacked_overlay_alone_is_refused_naming_the_grids_key(overlay):
    """A fourth-grid overlay over config.yaml alone leaves a one-grid study: the schema's
    three-grid minimum refuses it before any compute, naming steady_lift.grids."""
    with pytest.raises(WorkflowError) as info:
        load(overlay)
    assert "['steady_lift']['grids']" in str(info.value.args)


@pytest.mark.parametrize("mode", sorted(SAME_FOURTH_GRID))
def test_other_modes_run_the_mode1_fourth_grid_alone(mode):
    """steady_lean_t09_s5_mode{2,3}.yaml repeat the fourth grid of steady_lean_t09_s5.yaml:
    the studies must run on the same l090_s5 (same case but the input), each on its own input
    and table."""
    mode1 = load("steady_lean_t09.yaml", "steady_lean_t09_s5.yaml")
    other = load("steady_lean_t09.yaml", SAME_FOURTH_GRID[mode])
    assert campaign.steady_grid_names(other) == campaign.steady_grid_names(mode1)
    assert campaign.steady_grid_names(other)[-1] == "l090_s5"
    assert campaign.steady_labels(mode1) == ["mode1"]
    assert campaign.steady_labels(other) == [f"mode{mode}"]
    assert campaign.steady_study_name(other) != campaign.steady_study_name(mode1)
    for grid in campaign.steady_grid_names(other):
        a = campaign.steady_case(mode1, grid, "mode1")
        b = campaign.steady_case(other, grid, f"mode{mode}")
        assert a["grid"] == b["grid"] and a["body"] == b["body"], grid


def test_paper_config_reproduces_the_paper(default):
    paper = load("paper.yaml")
    assert paper["modes"] == list(range(1, 11))
    case = campaign.pulse_case(paper, "0.2", "mode1")
    assert case["grid"] == {"extent": 60.0, "nx": 409, "ny": 460, "dx_min": 0.001}
    man = case["inputs"]["mode1"]
    assert man == {"kind": "linear_ramp", "w_max": 0.0017453, "a": 1000.0, "t1": 0.01, "t2": 0.011}
    assert case["flow"]["mach"] == 0.2 and case["flow"]["reynolds"] == 100.0
    assert case["body"]["thickness"] == 0.009


def test_sweep_fans_out(default):
    sweep = load("test_sweep.yaml")
    counts = campaign.job_counts(sweep)
    assert counts["pulse"] == 8
    assert counts["baseflow"] == 2
    assert counts["sine"] == 4 * 2 * 4
    pulses = [k for k in campaign.all_cases(sweep) if k.startswith("pulse")]
    assert len(pulses) == 8 and "pulse M0.1 mode4" in pulses


def test_cli_override_strings_are_typed():
    """`snakemake --config modes=[1,2]` hands over ['1', '2'] (YAML base loader)."""
    config = load(overrides={"modes": ["1", "2"], "mach": ["0.1"], "sine": {"omega": ["2"]}})
    assert config["modes"] == [1, 2]
    assert config["mach"] == [0.1]
    assert config["sine"]["omega"] == [2]
    assert load(overrides={"modes": "3"})["modes"] == [3]


def test_cases_follow_the_dns_contract(default):
    base = campaign.baseflow_case(default, "0.2")
    assert base["inputs"] == {}
    pulse = campaign.pulse_case(default, "0.2", "mode2")
    assert list(pulse["inputs"]) == ["mode2"]
    # the sections that define the base flow are the same in every run restarted from it
    for key in ("flow", "grid", "body", "numerics"):
        assert pulse[key] == base[key]
    assert validate_case(pulse)["time"]["t_end"] == default["pulse"]["t_end"]


def test_sine_case_ends_on_whole_periods_after_settling(default):
    for w in campaign.omega_tags(default):
        case = campaign.sine_case(default, "0.2", "mode1", w)
        man = maneuver_from_dict(case["inputs"]["mode1"])
        omega = campaign.omega_value(default, w)
        t_end = case["time"]["t_end"]
        period = 2 * math.pi / omega
        fit_start = t_end - default["sine"]["fit_periods"] * period
        assert fit_start >= default["sine"]["settle_time"] - 1e-9
        assert fit_start >= man.ramp_periods * period - 1e-9
        assert t_end - fit_start >= default["sine"]["fit_periods"] * period - 1e-9


def test_maneuver_case_uses_overrides_and_drops_unidentified_inputs():
    config = load(
        overrides={
            "modes": [1, 2],
            "maneuvers": {"combined": {"inputs": {"mode2": {"w_max": 0.002, "a": 20.0}}}},
        }
    )
    inputs = campaign.maneuver_inputs(config, "combined")
    assert list(inputs) == ["mode1", "mode2"]  # mode3 is not identified: left out
    assert inputs["mode2"]["a"] == 20.0 and inputs["mode2"]["w_max"] == 0.002
    assert inputs["mode1"]["a"] == 11.0
    assert [inputs["mode1"][k] for k in ("t1", "t2", "t3", "t4")] == [1.0, 3.0, 4.0, 6.0]
    warnings = campaign.check_config(config)
    assert any("mode3" in w for w in warnings)
    case = campaign.maneuver_case(config, "0.2", "combined")
    assert set(case["inputs"]) == {"mode1", "mode2"}
    assert case["time"]["t_end"] == 10.0


def test_maneuver_without_identified_input_is_skipped():
    config = load(overrides={"modes": [5]})
    assert campaign.maneuver_names(config) == []
    assert campaign.job_counts(config)["maneuver"] == 0


def test_rigid_inputs_join_every_stage():
    config = load(overrides={"rigid": ["pitch", "plunge"]})
    assert campaign.input_labels(config)[-2:] == ["pitch", "plunge"]
    assert campaign.job_counts(config)["pulse"] == 5
    assert "pulse M0.2 pitch" in campaign.all_cases(config)


def test_wildcard_lookup_refuses_unknown_tags(default):
    assert campaign.mach_value(default, "0.2") == 0.2
    with pytest.raises(ConfigError, match="mach"):
        campaign.mach_value(default, "0.3")


# ---- bad edits fail at parse time, naming the key


@pytest.mark.parametrize(
    "override, key",
    [
        ({"mach": [0.9]}, "mach"),
        ({"modes": [0]}, "modes"),
        ({"modes": [1, 1]}, "modes"),
        ({"reynolds": -100.0}, "reynolds"),
        ({"pulse": {"a": 0}}, "a"),
        ({"pulse": {"wmax": 0.1}}, "wmax"),
        ({"unknown_block": 1}, "unknown_block"),
        ({"rigid": ["yaw"]}, "rigid"),
        ({"grid": {"nx": 10.5}}, "nx"),
        ({"maneuvers": {"../evil": {"inputs": {"mode1": {"w_max": 0.1}}}}}, "../evil"),
        ({"maneuvers": {"a/b": {"inputs": {"mode1": {"w_max": 0.1}}}}}, "a/b"),
        ({"maneuvers": {"ok": {"inputs": {"mode1/x": {"w_max": 0.1}}}}}, "mode1/x"),
        ({"figures": {"pulse_inputs": ["mode1; rm -rf /"]}}, "pulse_inputs"),
        ({"grid_convergence": {"grids": {"a": {}, "b": {}, "c d": {}}}}, "c d"),
        ({"steady_lift": {"inputs": {"plunge": 0.01}}}, "plunge"),
        ({"steady_lift": {"inputs": {"mode1": 0.0}}}, "mode1"),
        ({"steady_lift": {"grids": {"a": {}, "b": {}}}}, "grids"),
        ({"steady_lift": {"study": "../tables/x"}}, "../tables/x"),  # names an output file
        ({"body": {"bdim_order": 2}}, "bdim_order"),
        ({"thickness_trend": {"target": -0.009}}, "target"),
        ({"thickness_trend": {"studies": ["consistent", "a/b"]}}, "a/b"),
        ({"thickness_trend": {"studies": ["consistent"]}}, "studies"),
    ],
)
def test_schema_rejects_bad_edits(override, key):
    with pytest.raises(WorkflowError) as err:
        load(overrides=override)
    assert key in str(err.value.args) or key in str(err.value)


@pytest.mark.parametrize(
    "override, key",
    [
        ({"pulse": {"t1": 0.5, "t2": 0.1}}, "pulse"),
        ({"pulse": {"w_max": 0.0}}, "pulse.w_max"),
        ({"maneuvers": {"combined": {"corners": [1.0, 3.0, 2.0, 6.0]}}}, "combined.corners"),
        ({"maneuvers": {"combined": {"t_end": 5.0}}}, "combined.corners"),
        ({"figures": {"mach": 0.3}}, "figures.mach"),
        ({"modes": [], "rigid": []}, "modes"),
    ],
)
def test_cross_key_checks_name_the_key(override, key):
    with pytest.raises(ConfigError) as err:
        load(overrides=override)
    assert key in err.value.key


def test_dns_case_errors_surface_with_the_job():
    config = load(overrides={"grid": {"extent": 10.0}})  # default sponge covers the plate
    with pytest.raises(ConfigError, match="sponge_width"):
        campaign.validate_cases(config)


def test_plain_is_yaml_safe():
    import numpy as np

    data = {"z": np.array([1 + 2j, -0.5]), "n": np.int64(3), "b": np.bool_(True), "x": None}
    out = campaign.plain(data)
    assert yaml.safe_load(yaml.safe_dump(out)) == {
        "z": [[1.0, 2.0], [-0.5, 0.0]],
        "n": 3,
        "b": True,
        "x": None,
    }


def test_logged_captures_output_and_tracebacks(tmp_path):
    log = tmp_path / "sub" / "x.log"
    with pytest.raises(RuntimeError):
        with campaign.logged(log):
            print("hello")
            raise RuntimeError("boom")
    text = log.read_text()
    assert "hello" in text and "RuntimeError: boom" in text


def test_steady_lift_cases_hold_constant_inputs_on_the_study_grids(default):
    """Check 6: one steady case per (grid, input); inputs of kind 'constant'; grids default to
    the grid_convergence family and can be given their own."""
    grids = campaign.steady_grid_names(default)
    assert grids == campaign.grid_names(default)
    for g in grids:
        for label in campaign.steady_labels(default):
            case = validate_case(campaign.steady_case(default, g, label))
            (man,) = case["inputs"].values()
            assert man == {"kind": "constant", "value": default["steady_lift"]["inputs"][label]}
            assert case["grid"]["nx"] == default["grid_convergence"]["grids"][g]["nx"]
    own = load(overrides={"steady_lift": {"grids": {"a": {"nx": 100, "ny": 80, "dx_min": 0.03},
               "b": {}, "c": {}}}})  # fmt: skip
    assert campaign.steady_grid_names(own) == ["a", "b", "c"]
    assert campaign.steady_case(own, "a", "pitch")["grid"]["nx"] == 100
    with pytest.raises(ConfigError):
        campaign.steady_case(default, "nowhere", "pitch")


def test_steady_grid_sequencing_starts_each_grid_from_the_one_before(default):
    """steady_lift.sequence: the first grid starts from rest, each later one from the previous
    grid's steady file of the same input; off by default."""
    assert campaign.steady_initial(default, "fine", "mode1") is None
    seq = load(overrides={"steady_lift": {"sequence": True}})
    names = campaign.steady_grid_names(seq)
    assert campaign.steady_initial(seq, names[0], "mode2") is None
    assert campaign.steady_initial(seq, names[2], "mode2") == (
        f"results/steady_lift/{names[1]}/mode2.nc"
    )
    with pytest.raises(ConfigError, match="steady_lift.grids"):
        campaign.steady_initial(seq, "nowhere", "mode1")


def test_steady_lift_null_input_drops_an_inherited_one(default):
    few = load(overrides={"steady_lift": {"inputs": {"pitch": None, "mode3": None}}})
    assert campaign.steady_labels(few) == ["mode1", "mode2"]
    with pytest.raises(ConfigError, match="steady_lift.inputs"):
        campaign.steady_case(few, "fine", "pitch")
    none = {k: None for k in default["steady_lift"]["inputs"]}
    with pytest.raises(ConfigError, match="every held input is null"):
        campaign.steady_labels(load(overrides={"steady_lift": {"inputs": none}}))


def test_local_time_step_reaches_base_flow_and_steady_cases_only_when_set(default):
    """baseflow.local_time_step: absent from the cases unless set, so that the default
    campaign's cases (the rules' params) do not change; set, it reaches base flows and steady
    runs; not a boolean, the schema refuses it naming the key."""
    assert "local_time_step" not in campaign.steady_case(default, "fine", "mode1")["baseflow"]
    assert "local_time_step" not in campaign.baseflow_case(default, 0.2)["baseflow"]
    lts = load(overrides={"baseflow": {"local_time_step": True}})
    for case in (campaign.steady_case(lts, "fine", "mode1"), campaign.baseflow_case(lts, 0.2)):
        assert validate_case(case)["baseflow"]["local_time_step"] is True
    with pytest.raises((ConfigError, WorkflowError), match="local_time_step"):
        load(overrides={"baseflow": {"local_time_step": "often"}})


def test_thickness_trend_reads_the_named_studies_tables_and_defaults_to_the_body(default):
    assert campaign.thickness_trend_tables(default) == [
        f"results/tables/steady_lift_{s}.csv"
        for s in ("consistent_t3", "consistent", "consistent_t6", "consistent_t8")
    ]
    assert campaign.thickness_trend_target(default) == default["body"]["thickness"] == 0.009
    edited = load(overrides={"thickness_trend": {"target": 0.02}})
    assert campaign.thickness_trend_target(edited) == 0.02
