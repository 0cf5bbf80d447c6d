"""Binding: the network's robot binding checked against a compiled MuJoCo model.

Contract: `bind(robot, compiled, model)` returns a frozen `Binding` of index arrays (which
actuator each motor neuron drives, the affine map from the output range [-1, 1] to radians,
where each signal's sensor sits in `sensordata`), or raises `NetspecError` naming both sides of
every mismatch (the YAML entry and what the model has). It is done once, before any step; the
run loop then only gathers and scales arrays. Motor neuron output M maps to the joint angle
theta = lo + (sign * M + 1) / 2 * (hi - lo).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..diagnostics import Collector, did_you_mean
from ..engine import CompiledNetwork
from ..ir import RobotMap


@dataclass(frozen=True)
class SignalSlot:
    name: str
    adr: int
    dim: int
    transform: str
    lowpass: float


@dataclass(frozen=True)
class Binding:
    motor_names: tuple[str, ...]       # motor neurons, in actuator order
    motor_index: np.ndarray            # index in the engine's outputs of each, actuator order
    ctrl_offset: np.ndarray            # ctrl = offset + scale * M (radians)
    ctrl_scale: np.ndarray
    joint_names: tuple[str, ...]       # the joint each actuator drives
    qpos_adr: np.ndarray
    signals: tuple[SignalSlot, ...]
    input_neurons: tuple[str, ...]     # fed from signals each step
    input_signals: tuple[str, ...]

    def ctrl(self, outputs: np.ndarray) -> np.ndarray:
        return self.ctrl_offset + self.ctrl_scale * outputs[self.motor_index]


def _names(model, objtype, count: int) -> list[str]:
    import mujoco
    return [mujoco.mj_id2name(model, objtype, i) or f"#{i}" for i in range(count)]


def bind(robot: RobotMap, net: CompiledNetwork, model, model_file: str) -> Binding:
    """Check the binding against the model; see the module docstring."""
    import mujoco
    diag = Collector()
    actuators = _names(model, mujoco.mjtObj.mjOBJ_ACTUATOR, model.nu)
    sensors = _names(model, mujoco.mjtObj.mjOBJ_SENSOR, model.nsensor)
    by_actuator: dict[int, tuple] = {}
    for mm in robot.motors:
        side = f"robot.motors.{mm.neuron}"
        if mm.actuator not in actuators:
            diag.error("unknown-actuator", f"{side}: actuator {mm.actuator!r} is not in the "
                       f"model ({model_file} has {model.nu} actuators)", mm.span,
                       hint=did_you_mean(mm.actuator, actuators))
            continue
        a = actuators.index(mm.actuator)
        if a in by_actuator:
            diag.error("duplicate-actuator", f"{side}: actuator {mm.actuator!r} is already "
                       f"driven by {by_actuator[a][0]!r}", mm.span)
            continue
        if model.actuator_trntype[a] != mujoco.mjtTrn.mjTRN_JOINT:
            diag.error("bad-actuator", f"{side}: actuator {mm.actuator!r} does not drive a "
                       "joint", mm.span)
            continue
        j = int(model.actuator_trnid[a, 0])
        jname = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_JOINT, j)
        lo, hi = math.radians(mm.lo_deg), math.radians(mm.hi_deg)
        if model.jnt_limited[j]:
            jlo, jhi = model.jnt_range[j]
            if lo < jlo - 1e-9 or hi > jhi + 1e-9:
                diag.error("range-outside-joint", f"{side}: range_deg [{mm.lo_deg:g}, "
                           f"{mm.hi_deg:g}] exceeds the limits of joint {jname!r} in the model, "
                           f"[{math.degrees(jlo):g}, {math.degrees(jhi):g}] deg", mm.span)
                continue
        by_actuator[a] = (mm.neuron, lo, hi, mm.sign, jname, int(model.jnt_qposadr[j]))
    for a, name in enumerate(actuators):
        if a not in by_actuator and not diag.has_errors:
            diag.error("unbound-actuator", f"actuator {name!r} of the model is driven by no "
                       "motor neuron", robot.span,
                       hint="add it under robot.motors (every actuator needs a command)")
    slots = []
    for sg in robot.signals:
        if sg.sensor not in sensors:
            diag.error("unknown-sensor", f"robot.signals.{sg.name}: sensor {sg.sensor!r} is not "
                       f"in the model {model_file}", sg.span,
                       hint=did_you_mean(sg.sensor, sensors))
            continue
        s = sensors.index(sg.sensor)
        dim = int(model.sensor_dim[s])
        if sg.transform in ("pitch_deg", "roll_deg") and dim != 3:
            diag.error("bad-sensor", f"robot.signals.{sg.name}: {sg.transform} needs a 3-vector "
                       f"frame axis sensor; {sg.sensor!r} has {dim} value(s)", sg.span)
            continue
        slots.append(SignalSlot(sg.name, int(model.sensor_adr[s]), dim, sg.transform,
                                sg.lowpass))
    diag.raise_if_errors()
    order = sorted(by_actuator)
    lo = np.array([by_actuator[a][1] for a in order])
    hi = np.array([by_actuator[a][2] for a in order])
    sign = np.array([by_actuator[a][3] for a in order], float)
    names = tuple(by_actuator[a][0] for a in order)
    return Binding(
        motor_names=names, motor_index=net.indices(names), ctrl_offset=(lo + hi) / 2,
        ctrl_scale=sign * (hi - lo) / 2, joint_names=tuple(by_actuator[a][4] for a in order),
        qpos_adr=np.array([by_actuator[a][5] for a in order], dtype=np.intp),
        signals=tuple(slots), input_neurons=tuple(robot.inputs),
        input_signals=tuple(robot.inputs.values()))


def signal_value(slot: SignalSlot, sensordata: np.ndarray) -> float:
    """One raw signal value (before its low-pass filter)."""
    if slot.transform == "value":
        return float(sensordata[slot.adr])
    v = sensordata[slot.adr:slot.adr + 3]
    if slot.transform == "pitch_deg":  # the body x axis dipping below horizontal: nose down
        return -math.degrees(math.asin(max(-1.0, min(1.0, v[2]))))
    return math.degrees(math.asin(max(-1.0, min(1.0, v[2]))))  # roll: y axis z-component
