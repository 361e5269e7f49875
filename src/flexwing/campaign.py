"""The identification campaign: from a validated config to the DNS cases of every job.

The Snakemake workflow (``Snakefile``, ``workflow/rules/*.smk``) fans out one job per base flow
(Mach), pulse (input, Mach), sine (input, Mach, frequency) and maneuver (name, Mach). All the
logic that turns the campaign config into those jobs and into the case dicts of
:mod:`flexwing.dns` lives here, so that it is importable and unit-tested; the rule scripts only
call these functions.

Conventions
-----------
- Input labels are ``mode1`` ... ``modeN``, ``pitch``, ``plunge``.
- Mach numbers and frequencies appear in file names through :func:`tag` (``0.2`` -> ``"0.2"``,
  ``4.0`` -> ``"4"``); wildcards are turned back into the config's numbers by looking the tag up
  in the config (:func:`mach_value`, :func:`omega_value`), never by parsing floats.
- The config is first validated against ``workflow/schemas/config.schema.yaml`` (types, ranges,
  defaults, unknown keys); :func:`check_config` adds the checks a schema cannot express.
"""

from __future__ import annotations

import contextlib
import copy
import math
import os
import re
import traceback
from collections.abc import Mapping
from pathlib import Path

import numpy as np

__all__ = [
    "ConfigError",
    "INPUT_PATTERN",
    "NAME_PATTERN",
    "TAG_PATTERN",
    "tag",
    "input_labels",
    "mode_number",
    "mach_tags",
    "figure_mach",
    "figure_inputs",
    "omega_tags",
    "mach_value",
    "omega_value",
    "normalize_overrides",
    "check_config",
    "pulse_maneuver",
    "sine_maneuver",
    "sine_t_end",
    "maneuver_names",
    "figure1_maneuver",
    "maneuver_inputs",
    "baseflow_case",
    "pulse_case",
    "sine_case",
    "maneuver_case",
    "grid_names",
    "grid_baseflow_case",
    "grid_pulse_case",
    "all_cases",
    "validate_cases",
    "merge",
    "load_config",
    "logged",
    "set_threads",
    "plain",
    "open_all",
    "summary_rows",
    "cost_table",
    "job_counts",
]

#: Input labels (modes of eq. 4 and the rigid inputs); also the Snakemake wildcard constraint.
INPUT_PATTERN = r"mode[1-9][0-9]*|pitch|plunge"
#: Names of maneuvers and grids.
NAME_PATTERN = r"[A-Za-z][A-Za-z0-9_-]*"
#: Tags of numbers in file names (Mach numbers, frequencies).
TAG_PATTERN = r"[0-9]+(\.[0-9]+)?"
# one steady run of check 6 (rule steady_run's output, rule steady_lift's input)
STEADY_RUN = "results/steady_lift/{grid}/{input}.nc"


class ConfigError(ValueError):
    """A campaign config that the schema accepts but that cannot be run; names the key."""

    def __init__(self, key: str, message: str):
        self.key = key
        super().__init__(f"config key '{key}': {message}")


# --------------------------------------------------------------------------------------------
# labels and tags


def tag(x: float) -> str:
    """The file-name tag of a number: shortest positional decimal, no exponent, no sign.

    >>> tag(0.2), tag(4.0), tag(0.05)
    ('0.2', '4', '0.05')
    """
    if not (isinstance(x, int | float) and math.isfinite(x) and x >= 0):
        raise ValueError(f"cannot tag {x!r}: need a finite number >= 0")
    s = np.format_float_positional(float(x), trim="-")
    if not re.fullmatch(TAG_PATTERN, s):  # pragma: no cover - format_float_positional guarantees
        raise ValueError(f"tag {s!r} of {x!r} is not a plain decimal")
    return s


def input_labels(config: Mapping) -> list[str]:
    """Every identified input: ``mode{k}`` for the configured modes, then the rigid inputs."""
    return [f"mode{int(k)}" for k in config["modes"]] + list(config.get("rigid", []))


def mode_number(label: str) -> int | None:
    """k of ``mode{k}``; None for rigid inputs."""
    m = re.fullmatch(r"mode([1-9][0-9]*)", label)
    return int(m.group(1)) if m else None


def mach_tags(config: Mapping) -> list[str]:
    return [tag(m) for m in config["mach"]]


def figure_mach(config: Mapping) -> str:
    """Tag of the Mach number shown in figs. 2-4 (``figures.mach``, else the first)."""
    fm = config["figures"]["mach"]
    return tag(fm) if fm is not None else mach_tags(config)[0]


def figure_inputs(config: Mapping) -> list[str]:
    """Inputs of figs. 2-3: ``figures.pulse_inputs`` that are identified, else the first two."""
    labels = input_labels(config)
    chosen = [lab for lab in config["figures"]["pulse_inputs"] if lab in labels]
    return chosen or labels[:2]


def omega_tags(config: Mapping) -> list[str]:
    return [tag(w) for w in config["sine"]["omega"]]


def _lookup(values, wildcard: str, key: str) -> float:
    for v in values:
        if tag(v) == wildcard:
            return float(v)
    raise ConfigError(key, f"no value with tag {wildcard!r} (have {[tag(v) for v in values]})")


def mach_value(config: Mapping, mach: str | float) -> float:
    """The config's Mach number for a wildcard tag (or a number already)."""
    if isinstance(mach, int | float):
        return float(mach)
    return _lookup(config["mach"], mach, "mach")


def omega_value(config: Mapping, omega: str | float) -> float:
    if isinstance(omega, int | float):
        return float(omega)
    return _lookup(config["sine"]["omega"], omega, "sine.omega")


# --------------------------------------------------------------------------------------------
# command-line overrides and semantic checks

#: top-level keys that are lists; a single value given on the command line is wrapped
LIST_KEYS = ("modes", "rigid", "mach")


def _typed(value):
    import yaml

    if isinstance(value, str):
        try:
            parsed = yaml.safe_load(value)
        except yaml.YAMLError:
            return value
        if parsed is None or isinstance(parsed, bool | int | float):
            return parsed
        return value
    if isinstance(value, Mapping):
        return {k: _typed(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_typed(v) for v in value]
    return value


def normalize_overrides(config: dict) -> dict:
    """Give command-line values their YAML types, in place, before schema validation.

    ``snakemake --config modes=[1,2]`` reads the list with YAML's base loader, so its items
    arrive as the strings ``'1'``, ``'2'``; numbers, booleans and null are converted back here
    (no config value is meant to be a numeric string). ``--config modes=3`` becomes ``[3]``.
    """
    for key, value in list(config.items()):
        config[key] = _typed(value)
    for key in LIST_KEYS:
        if key in config and not isinstance(config[key], list | tuple):
            config[key] = [config[key]]
    return config


def _check_corners(corners, t_end, key):
    c = list(corners)
    if any(b <= a for a, b in zip(c, c[1:], strict=False)):
        raise ConfigError(key, f"corners must increase strictly, got {c}")
    if c[-1] >= t_end:
        raise ConfigError(key, f"last corner {c[-1]} must come before t_end = {t_end}")


def check_config(config: Mapping) -> list[str]:
    """Checks across keys that the schema cannot express. Returns warnings; raises ConfigError.

    Call after schema validation (defaults filled in).
    """
    warnings: list[str] = []
    labels = input_labels(config)
    if not labels:
        raise ConfigError("modes", "no input to identify: give at least one mode or rigid input")
    for key, tags in (("mach", mach_tags(config)), ("sine.omega", omega_tags(config))):
        if len(set(tags)) != len(tags):
            raise ConfigError(key, f"values collide in file names: {tags}")

    p = config["pulse"]
    if not p["t1"] < p["t2"] < p["t_end"]:
        raise ConfigError("pulse", f"need t1 < t2 < t_end, got {p['t1']}, {p['t2']}, {p['t_end']}")
    if p["w_max"] == 0:
        raise ConfigError("pulse.w_max", "a pulse of zero amplitude identifies nothing")
    if p["dt_output_fine"] > (p["t2"] - p["t1"]) and p["t_fine"] > p["t2"]:
        warnings.append(
            f"pulse.dt_output_fine = {p['dt_output_fine']} is longer than the pulse "
            f"(t2 - t1 = {p['t2'] - p['t1']:g}): the fast response will be undersampled"
        )
    s = config["sine"]
    if s["amplitude"] == 0:
        raise ConfigError("sine.amplitude", "must be non-zero")

    for name, man in config["maneuvers"].items():
        key = f"maneuvers.{name}"
        _check_corners(man["corners"], man["t_end"], f"{key}.corners")
        for label, spec in man["inputs"].items():
            if "corners" in spec:
                _check_corners(spec["corners"], man["t_end"], f"{key}.inputs.{label}.corners")
        dropped = [lab for lab in man["inputs"] if lab not in labels]
        if dropped:
            kept = [lab for lab in man["inputs"] if lab in labels]
            warnings.append(
                f"maneuver '{name}': inputs {dropped} are not identified in this campaign "
                f"(modes/rigid) and are left out; "
                + (f"it runs with {kept}" if kept else "the maneuver is skipped")
            )

    fm = config["figures"]["mach"]
    if fm is not None and tag(fm) not in mach_tags(config):
        raise ConfigError("figures.mach", f"{fm} is not one of mach = {config['mach']}")
    g = config["grid_convergence"]
    if len(g["grids"]) < 3:
        raise ConfigError("grid_convergence.grids", "need at least three grids")
    return warnings


# --------------------------------------------------------------------------------------------
# maneuvers (dicts for flexwing.maneuvers.maneuver_from_dict)


def pulse_maneuver(config: Mapping) -> dict:
    """The identification pulse: the linear ramp of eq. 7 (same for every input)."""
    p = config["pulse"]
    return {"kind": "linear_ramp", "w_max": p["w_max"], "a": p["a"], "t1": p["t1"], "t2": p["t2"]}


def sine_maneuver(config: Mapping, omega: str | float) -> dict:
    """W(t) = amplitude sin(omega t), started smoothly over ``ramp_periods`` periods."""
    s = config["sine"]
    w = omega_value(config, omega)
    return {
        "kind": "sinusoid",
        "amplitude": s["amplitude"],
        "omega": w,
        "ramp_periods": s["ramp_periods"],
    }


def sine_t_end(config: Mapping, omega: str | float) -> float:
    """settle_time plus fit_periods whole periods after it, rounded up to an output step."""
    s = config["sine"]
    w = omega_value(config, omega)
    period = 2 * math.pi / w
    n_settle = math.ceil(max(s["settle_time"], s["ramp_periods"] * period) / period)
    t = (n_settle + s["fit_periods"]) * period
    return math.ceil(t / s["dt_output"] - 1e-9) * s["dt_output"]


def _ramp_hold(man: Mapping, spec: Mapping) -> dict:
    t1, t2, t3, t4 = spec.get("corners", man["corners"])
    return {
        "kind": "ramp_hold",
        "w_max": spec["w_max"],
        "a": spec.get("a", man["a"]),
        "t1": t1,
        "t2": t2,
        "t3": t3,
        "t4": t4,
    }


def figure1_maneuver(config: Mapping) -> dict:
    """The ramp-up/hold/ramp-down drawn in fig. 1: the first input of the first maneuver.

    Returns the maneuver dict with its input ``label`` added.
    """
    for man in config["maneuvers"].values():
        for label, spec in man["inputs"].items():
            return {"label": label, **_ramp_hold(man, spec)}
    canonical = {"a": 11.0, "corners": [1.0, 3.0, 4.0, 6.0]}  # Eldredge, Wang & Ol (2009)
    return {"label": "mode1", **_ramp_hold(canonical, {"w_max": 1.0})}


def maneuver_names(config: Mapping) -> list[str]:
    """Maneuvers that keep at least one identified input."""
    return [n for n in config["maneuvers"] if maneuver_inputs(config, n)]


def maneuver_inputs(config: Mapping, name: str) -> dict[str, dict]:
    """label -> ramp_hold maneuver dict of a combined maneuver, restricted to identified inputs."""
    man = config["maneuvers"][name]
    labels = input_labels(config)
    return {
        label: _ramp_hold(man, spec) for label, spec in man["inputs"].items() if label in labels
    }


# --------------------------------------------------------------------------------------------
# DNS cases (dicts for flexwing.dns.case.validate_case)


def _given(block: Mapping, keys) -> dict:
    """The keys of a config block that are set (others take the solver's defaults)."""
    return {k: copy.deepcopy(block[k]) for k in keys if block.get(k) is not None}


def _base(config: Mapping, mach: float, grid: Mapping | None = None) -> dict:
    """Sections shared by the base flow and the forced runs restarted from it."""
    solver = config["solver"]
    return {
        "flow": {
            "reynolds": float(config["reynolds"]),
            "mach": float(mach),
            "prandtl": float(config["gas"]["prandtl"]),
            "gamma": float(config["gas"]["gamma"]),
        },
        "grid": copy.deepcopy(dict(config["grid"] if grid is None else grid)),
        "body": copy.deepcopy(dict(config["body"])),
        "numerics": _given(solver, ("filter_sigma", "sponge_width", "sponge_strength")),
        "run": {
            **_given(solver, ("checkpoint_minutes", "progress_seconds")),
            "snapshot_times": [],
        },
    }


def _time(config: Mapping, t_end: float, dt_output: float) -> dict:
    return {
        "t_end": float(t_end),
        "dt_output": float(dt_output),
        **_given(config["solver"], ("cfl", "fourier")),
    }


def _forced(config, mach, inputs, t_end, dt_output, grid=None, fine=None) -> dict:
    case = _base(config, mach, grid)
    case["inputs"] = inputs
    case["time"] = _time(config, t_end, dt_output)
    if fine is not None:
        case["time"]["dt_output_fine"], case["time"]["t_fine"] = map(float, fine)
    return case


def baseflow_case(config: Mapping, mach: str | float, grid: Mapping | None = None) -> dict:
    """The steady base flow at one Mach number (no input; converged by residual)."""
    case = _base(config, mach_value(config, mach), grid)
    case["inputs"] = {}
    case["baseflow"] = copy.deepcopy(dict(config["baseflow"]))
    b = case["baseflow"]
    case["time"] = _time(config, b["t_max"], b.get("check_every", 1.0))
    return case


def pulse_case(config: Mapping, mach: str | float, label: str, grid: Mapping | None = None) -> dict:
    """Pulse DNS of one input (eq. 7) at one Mach number."""
    p = config["pulse"]
    return _forced(
        config,
        mach_value(config, mach),
        {label: pulse_maneuver(config)},
        p["t_end"],
        p["dt_output"],
        grid,
        fine=(p["dt_output_fine"], p["t_fine"]),
    )


def sine_case(config: Mapping, mach: str | float, label: str, omega: str | float) -> dict:
    """Sinusoidal-deflection DNS of one input at one frequency and Mach number."""
    return _forced(
        config,
        mach_value(config, mach),
        {label: sine_maneuver(config, omega)},
        sine_t_end(config, omega),
        config["sine"]["dt_output"],
    )


def maneuver_case(config: Mapping, mach: str | float, name: str) -> dict:
    """DNS of a combined maneuver (several inputs at once)."""
    man = config["maneuvers"][name]
    inputs = maneuver_inputs(config, name)
    if not inputs:
        raise ConfigError(f"maneuvers.{name}.inputs", "no input of this maneuver is identified")
    return _forced(config, mach_value(config, mach), inputs, man["t_end"], man["dt_output"])


def grid_names(config: Mapping) -> list[str]:
    return list(config["grid_convergence"]["grids"])


def _grid(config: Mapping, name: str) -> dict:
    grids = config["grid_convergence"]["grids"]
    if name not in grids:
        raise ConfigError("grid_convergence.grids", f"no grid named {name!r}")
    merged = dict(config["grid"])
    merged.update(grids[name])
    return merged


def grid_baseflow_case(config: Mapping, name: str) -> dict:
    g = config["grid_convergence"]
    return baseflow_case(config, float(g["mach"]), _grid(config, name))


def grid_pulse_case(config: Mapping, name: str) -> dict:
    g = config["grid_convergence"]
    return pulse_case(config, float(g["mach"]), g["input"], _grid(config, name))


def steady_grid_names(config: Mapping) -> list[str]:
    """Grids of the steady-lift study: its own `steady_lift.grids`, else the grid_convergence
    family."""
    grids = config["steady_lift"].get("grids") or config["grid_convergence"]["grids"]
    return list(grids)


def steady_labels(config: Mapping) -> list[str]:
    """Held inputs of the steady-lift study (a null value drops an inherited one)."""
    labels = [k for k, v in config["steady_lift"]["inputs"].items() if v is not None]
    if not labels:
        raise ConfigError("steady_lift.inputs", "every held input is null: nothing to run")
    return labels


def steady_initial(config: Mapping, grid: str, label: str) -> str | None:
    """With `steady_lift.sequence`, the run on `grid` starts from the converged flow of the grid
    listed before it (same input): the path of that file, else None (impulsive start)."""
    names = steady_grid_names(config)
    if grid not in names:
        raise ConfigError("steady_lift.grids", f"no grid named {grid!r}")
    i = names.index(grid)
    if not config["steady_lift"].get("sequence") or i == 0:
        return None
    return STEADY_RUN.format(grid=names[i - 1], input=label)


def steady_study_name(config: Mapping) -> str:
    """Stem of the steady study's table and figure: steady_lift, or steady_lift_{study} for an
    overlay that names its study (`steady_lift.study`), so studies do not overwrite each other."""
    return steady_stem(config["steady_lift"].get("study"))


def steady_stem(study) -> str:
    """steady_lift for the unnamed study (null), steady_lift_{study} for a named one."""
    return f"steady_lift_{study}" if study else "steady_lift"


def thickness_trend_tables(config: Mapping) -> list[str]:
    """The steady tables of the studies the thickness trend is fitted to (`thickness_trend`)."""
    return [f"results/tables/{steady_stem(s)}.csv" for s in config["thickness_trend"]["studies"]]


def thickness_trend_target(config: Mapping) -> float:
    """The thickness the trend's laws are taken to: thickness_trend.target or body.thickness."""
    target = config["thickness_trend"].get("target")
    return float(config["body"]["thickness"] if target is None else target)


def steady_case(config: Mapping, grid: str, label: str) -> dict:
    """The plate held at input `label` = steady_lift.inputs[label] on grid `grid` (check 6)."""
    st = config["steady_lift"]
    grids = st.get("grids") or config["grid_convergence"]["grids"]
    if grid not in grids:
        raise ConfigError("steady_lift.grids", f"no grid named {grid!r}")
    if label not in steady_labels(config):
        raise ConfigError("steady_lift.inputs", f"no held input {label!r}")
    merged = dict(config["grid"])
    merged.update(grids[grid])
    case = baseflow_case(config, float(st["mach"]), merged)
    case["inputs"] = {label: {"kind": "constant", "value": float(st["inputs"][label])}}
    return case


# --------------------------------------------------------------------------------------------
# the campaign as a whole


def all_cases(config: Mapping, grid_convergence: bool = False) -> dict[str, dict]:
    """Every DNS case of the campaign, keyed by a readable job id (for checks and listings)."""
    cases: dict[str, dict] = {}
    for m in mach_tags(config):
        cases[f"baseflow M{m}"] = baseflow_case(config, m)
        for label in input_labels(config):
            cases[f"pulse M{m} {label}"] = pulse_case(config, m, label)
            for w in omega_tags(config):
                cases[f"sine M{m} {label} w{w}"] = sine_case(config, m, label, w)
        for name in maneuver_names(config):
            cases[f"maneuver M{m} {name}"] = maneuver_case(config, m, name)
    if grid_convergence:
        for name in grid_names(config):
            cases[f"grid {name} baseflow"] = grid_baseflow_case(config, name)
            cases[f"grid {name} pulse"] = grid_pulse_case(config, name)
        for name in steady_grid_names(config):
            for label in steady_labels(config):
                cases[f"steady {name} {label}"] = steady_case(config, name, label)
    return cases


def validate_cases(config: Mapping, grid_convergence: bool = True) -> None:
    """Run the DNS's own case validation on every case; raise ConfigError naming job and key."""
    from flexwing.dns.case import CaseError, validate_case

    for job, case in all_cases(config, grid_convergence).items():
        try:
            validate_case(copy.deepcopy(case))
        except CaseError as err:
            raise ConfigError(job, str(err)) from err


def job_counts(config: Mapping) -> dict[str, int]:
    """Expected number of jobs per DNS and model rule of the default target ``all``."""
    n_mach = len(config["mach"])
    n_in = len(input_labels(config))
    n_w = len(config["sine"]["omega"])
    n_man = len(maneuver_names(config))
    return {
        "baseflow": n_mach,
        "pulse": n_in * n_mach,
        "identify": n_in * n_mach,
        "rom": n_mach,
        "sine": n_in * n_mach * n_w,
        "bode": n_in * n_mach,
        "maneuver": n_man * n_mach,
        "maneuver_compare": n_man * n_mach,
    }


def merge(base: Mapping, override: Mapping) -> dict:
    """Recursive dict update as Snakemake applies ``--configfile`` and ``--config`` overlays."""
    out = copy.deepcopy(dict(base))
    for k, v in override.items():
        if isinstance(v, Mapping) and isinstance(out.get(k), Mapping):
            out[k] = merge(out[k], v)
        else:
            out[k] = copy.deepcopy(v)
    return out


def load_config(*paths, schema, overrides: Mapping | None = None) -> tuple[dict, list[str]]:
    """Read YAML config files (later ones overlay earlier ones), validate, check.

    The same steps as ``workflow/rules/common.smk`` at parse time, usable outside Snakemake.
    Returns the config with defaults filled in and the warnings of :func:`check_config`.
    """
    import yaml
    from snakemake.utils import validate

    config: dict = {}
    for path in paths:
        with open(path) as fh:
            config = merge(config, yaml.safe_load(fh) or {})
    if overrides:
        config = merge(config, overrides)
    normalize_overrides(config)
    validate(config, str(schema))
    return config, check_config(config)


# --------------------------------------------------------------------------------------------
# helpers of the rule scripts


@contextlib.contextmanager
def logged(path: str | os.PathLike):
    """Send a rule script's stdout and stderr (tracebacks included) to its log file.

    Yields the open log stream (line-buffered; appended to, so a resumed run keeps the history
    of the interrupted one).
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with (
        open(path, "a", buffering=1) as log,
        contextlib.redirect_stdout(log),
        contextlib.redirect_stderr(log),
    ):
        try:
            yield log
        except BaseException:
            traceback.print_exc(file=log)
            raise


def set_threads(n: int) -> int:
    """Limit numba's parallel kernels to the rule's ``threads``; returns the number used."""
    try:
        import numba
    except ImportError:  # pragma: no cover - numba is a dependency
        return 1
    n = max(1, min(int(n), numba.config.NUMBA_NUM_THREADS))
    numba.set_num_threads(n)
    return n


def run_dns_job(snakemake, runner, what: str, *extra_inputs) -> None:
    """The body of every DNS rule script: log to the rule's log, limit numba to the rule's
    threads, make the checkpoint's folder and call ``runner(case, output, *extra_inputs,
    log=..., checkpoint_path=...)`` (`run_baseflow`, `run_steady`, `run_forced`)."""
    with logged(snakemake.log[0]) as log:
        n = set_threads(snakemake.threads)
        checkpoint = Path(snakemake.params.checkpoint)
        checkpoint.parent.mkdir(parents=True, exist_ok=True)
        print(f"flexwing {what} -> {snakemake.output[0]} on {n} thread(s)", file=log)
        runner(
            dict(snakemake.params.case),
            snakemake.output[0],
            *extra_inputs,
            log=log,
            checkpoint_path=str(checkpoint),
        )


def plain(obj):
    """numpy scalars/arrays and complex numbers as plain YAML-safe Python values.

    Complex numbers become ``[real, imag]`` pairs; arrays become lists.
    """
    if isinstance(obj, Mapping):
        return {str(k): plain(v) for k, v in obj.items()}
    if isinstance(obj, np.ndarray):
        return [plain(v) for v in obj.tolist()]
    if isinstance(obj, list | tuple):
        return [plain(v) for v in obj]
    if isinstance(obj, complex | np.complexfloating):
        return [float(obj.real), float(obj.imag)]
    if isinstance(obj, np.bool_ | bool):
        return bool(obj)
    if isinstance(obj, np.integer):
        return int(obj)
    if isinstance(obj, np.floating):
        return float(obj)
    if obj is None or isinstance(obj, str | int | float):
        return obj
    return str(obj)


def open_all(paths) -> list:
    """Open netCDF files fully into memory (the files are closed again)."""
    import xarray as xr

    out = []
    for path in paths:
        with xr.open_dataset(path) as ds:
            out.append(ds.load())
    return out


def summary_rows(machs, inputs, maneuvers, models, pulse, bode, control, maneuver) -> list[dict]:
    """Load the per-(Mach, input) results for :func:`flexwing.validation.summary_table`.

    The path lists are in the order of the workflow's ``expand`` (Mach outer, input inner;
    maneuvers: Mach outer, name inner).
    """
    import yaml

    from .rom import load_model

    keys = [(m, k) for m in machs for k in inputs]
    for what, paths in (("models", models), ("pulse", pulse), ("bode", bode), ("control", control)):
        if len(paths) != len(keys):
            raise ValueError(f"{what}: {len(paths)} files for {len(keys)} (Mach, input) pairs")
    man_keys = [(m, n) for m in machs for n in maneuvers]
    if len(maneuver) != len(man_keys):
        raise ValueError(f"maneuver: {len(maneuver)} files for {len(man_keys)} (Mach, name)")
    comps = dict(zip(man_keys, open_all(maneuver), strict=True))
    rows = []
    for i, (m, k) in enumerate(keys):
        with open(control[i]) as fh:
            facts = yaml.safe_load(fh)
        (p,) = open_all([pulse[i]])
        (b,) = open_all([bode[i]])
        rows.append(
            {
                "mach": float(m),
                "input": k,
                "model": load_model(models[i]),
                "control": facts,
                "pulse": p,
                "bode": b,
                "maneuvers": {n: comps[(mm, n)] for (mm, n) in man_keys if mm == m},
            }
        )
    return rows


def cost_table(runs, benchmarks):
    """Cost of every DNS job: Snakemake's benchmark (wall time, memory) and the run's own
    counters (steps, cells, throughput) from its attributes. The last row is the total.
    """
    import pandas as pd
    import xarray as xr

    records = []
    for run, bench in zip(runs, benchmarks, strict=True):
        rec = {"run": str(run)}
        parts = Path(run).parts
        rec["kind"] = parts[-2] if parts[-2] in ("pulse", "sine", "maneuver") else "baseflow"
        if Path(bench).exists():
            b = pd.read_csv(bench, sep="\t")
            rec["wall_s"] = float(b["s"].iloc[-1])
            rec["max_rss_mb"] = float(b["max_rss"].iloc[-1]) if "max_rss" in b else math.nan
            rec["cpu_time_s"] = float(b["cpu_time"].iloc[-1]) if "cpu_time" in b else math.nan
        with xr.open_dataset(run) as ds:
            attrs = dict(ds.attrs)
        for key in (
            "steps",
            "wall_time_s",
            "cell_steps_per_s",
            "grid_nx",
            "grid_ny",
            "dt_min",
            "dt_max",
        ):
            if key in attrs and np.ndim(attrs[key]) == 0:
                rec[key] = attrs[key]
        records.append(rec)
    table = pd.DataFrame.from_records(records)
    total = {"run": "total", "kind": "all"}
    for col in ("wall_s", "cpu_time_s", "steps", "wall_time_s"):
        if col in table:
            total[col] = float(pd.to_numeric(table[col], errors="coerce").sum())
    return pd.concat([table, pd.DataFrame([total])], ignore_index=True)
