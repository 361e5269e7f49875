"""The lift servo: a discrete controller with the sampled plant it was designed on, and its file.

:class:`Servo` holds the controller (inputs r and the previous sample's lift, outputs the
held W_ddot of each actuator) and the exact zero-order-hold sampling of the models
(:func:`sampled_plant`); :func:`to_discrete` and :func:`servo_from` turn it into the plain
arrays of the controller file (:mod:`flexwing.discrete`, what the closed-loop DNS reads) and
back.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from dataclasses import dataclass, field

import control
import numpy as np
import scipy.linalg as sla

from ..discrete import DiscreteLTI
from ..model import PulseModel
from ..rom import Rom, combine

__all__ = ["Servo", "loop_delay", "models_of", "sampled_plant", "servo_from", "to_discrete"]


@dataclass(eq=False)
class Servo:
    """A discrete lift-tracking controller and the sampled plant it was designed on.

    ``ss`` is the controller: a discrete StateSpace (sample time ``dt``) with inputs ``r`` (the
    lift reference at sample k) and ``C_L_prev`` (the lift measured at sample k - 1: the loop's
    one-sample delay) and outputs ``W_ddot_<label>`` (held constant over the sample).
    ``plant`` is the exact zero-order-hold sampling of the continuous model (inputs W_ddot,
    output C_L at the sample instants), ``design`` the weights and derived facts.
    """

    ss: control.StateSpace
    plant: control.StateSpace
    dt: float
    inputs: list[str]
    design: dict = field(default_factory=dict)


def loop_delay(dt: float) -> float:
    """The loop's delay with the sample time dt: the hold's half sample and the measurement's
    sample (the controller reads the lift of the previous sample).

    Parameters
    ----------
    dt : float
        The sample time.

    Returns
    -------
    float
        The delay, 1.5 dt.
    """
    return 1.5 * dt


def models_of(model: PulseModel | Rom, inputs: Sequence[str] | None) -> list[PulseModel]:
    """The models of the given inputs (all of the model's by default).

    Parameters
    ----------
    model : PulseModel or Rom
        The model(s).
    inputs : sequence of str, optional
        Input labels to select, in this order (default all).

    Returns
    -------
    list of PulseModel
    """
    models = model.models if isinstance(model, Rom) else [model]
    if inputs is None:
        return list(models)
    by = {m.input: m for m in models}
    missing = [k for k in inputs if k not in by]
    if missing:
        raise ValueError(f"no model for input(s) {missing} (have {sorted(by)})")
    return [by[k] for k in inputs]


def sampled_plant(models: Sequence[PulseModel], dt: float) -> control.StateSpace:
    """Zero-order-hold sampling (exact) of the superposed eq. 5 models: inputs W_ddot_<label>,
    output C_L, states as in :attr:`flexwing.rom.Rom.ss`.

    Parameters
    ----------
    models : sequence of PulseModel
        One model per input.
    dt : float
        The sample time.

    Returns
    -------
    control.StateSpace
        The discrete plant (sample time dt).
    """
    sys = combine(list(models)).ss
    n, m = sys.nstates, sys.ninputs
    M = np.zeros((n + m, n + m))
    M[:n, :n], M[:n, n:] = sys.A * dt, sys.B * dt
    E = sla.expm(M)
    return control.StateSpace(
        E[:n, :n], E[:n, n:], sys.C, sys.D, dt,
        inputs=sys.input_labels, outputs=sys.output_labels, states=sys.state_labels,
    )  # fmt: skip


def to_discrete(servo: Servo) -> DiscreteLTI:
    """The controller as plain arrays (the file the closed-loop DNS reads), its design
    record in the attributes.

    Parameters
    ----------
    servo : Servo

    Returns
    -------
    DiscreteLTI
    """
    K = servo.ss
    attrs = {f"design_{k}": (json.dumps(v) if isinstance(v, list | dict) else v)
             for k, v in servo.design.items()}  # fmt: skip
    return DiscreteLTI(
        np.asarray(K.A), np.asarray(K.B), np.asarray(K.C), np.asarray(K.D), servo.dt,
        list(K.input_labels), list(K.output_labels), attrs,
    )  # fmt: skip


def servo_from(ctrl: DiscreteLTI, model: PulseModel | Rom) -> Servo:
    """A Servo from a controller file's arrays and the models it was designed on.

    Parameters
    ----------
    ctrl : DiscreteLTI
        A controller file's arrays and attributes.
    model : PulseModel or Rom
        The models of its outputs' inputs.

    Returns
    -------
    Servo
    """
    labels = [o.removeprefix("W_ddot_") for o in ctrl.outputs]
    models = models_of(model, labels)
    m, ns = len(labels), ctrl.A.shape[0]
    design = {k[7:]: v for k, v in ctrl.attrs.items() if k.startswith("design_")}
    if "states" in design:  # recorded by the design (design_hinf)
        states = json.loads(design["states"])
    else:  # the layout of design_servo's controller
        states = (
            [f"xhat{i + 1}" for i in range(ns - 2 * m - 2)] + ["C_L_prev_hat"]
            + [f"W_{k}" for k in labels] + [f"W_dot_{k}" for k in labels] + ["integral"]
        )  # fmt: skip
    ss = control.StateSpace(ctrl.A, ctrl.B, ctrl.C, ctrl.D, ctrl.dt,
                            inputs=ctrl.inputs, outputs=ctrl.outputs, states=states)  # fmt: skip
    return Servo(ss=ss, plant=sampled_plant(models, ctrl.dt), dt=ctrl.dt, inputs=labels,
                 design=design)  # fmt: skip
