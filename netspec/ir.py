"""The plain records that cross from the language half to the machine half.

Contract: `netspec.lang` produces a `ResolvedNetwork` (and the robot, switch and tunable
records inside it); `netspec.engine`, `netspec.robot` and `netspec.views` consume it. Every
record is a frozen dataclass of plain values; every number keeps its expression IR over the
network's parameters (`Value`), so later stages can re-evaluate it for other parameter values.
This module imports only `expr`: it is the hinge that lets the engine never import the
language (yaml, pydantic).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

from . import expr
from .diagnostics import SourceSpan


@dataclass(frozen=True)
class Value:
    """A resolved number: its IR over network parameters and its value at the defaults."""

    ir: tuple
    value: float

    @property
    def constant(self) -> bool:
        return not expr.free_params(self.ir)

    @classmethod
    def of(cls, number: float) -> Value:
        return cls(expr.constant(number), float(number))

    def __neg__(self) -> Value:
        return Value(("neg", self.ir), -self.value)


@dataclass(frozen=True)
class PrimitiveNeuron:
    """A neuron the engine steps: a registered, non-compound type and its evaluated fields."""

    name: str
    type: str
    bias: Value
    init: Value
    params: Mapping[str, Value | str]   # the type's fields: numbers as Values, choices as str
    role: str | None
    doc: str | None
    instance: str          # dotted path of the enclosing module instance, "" at top level
    module: str | None     # that instance's module name
    group: str | None      # id of the compound neuron (vrn) this was expanded from, if any
    span: SourceSpan | None


@dataclass(frozen=True)
class ResolvedSynapse:
    pre: str
    post: str
    weight: Value
    delay: int
    instance: str
    span: SourceSpan | None


@dataclass(frozen=True)
class InstanceInfo:
    path: str
    module: str
    parent: str
    parameters: Mapping[str, float]
    inputs: Mapping[str, str]   # port -> primitive neuron
    outputs: Mapping[str, str]
    span: SourceSpan | None
    doc: str | None = None


@dataclass(frozen=True)
class Parameter:
    name: str
    definition: tuple  # IR over earlier network parameters
    value: float
    span: SourceSpan | None


def parameter_env(params: tuple[Parameter, ...], overrides: Mapping[str, float] | None = None
                  ) -> dict[str, float]:
    """Network parameter values: each definition in order, unless overridden."""
    env: dict[str, float] = {}
    overrides = overrides or {}
    for p in params:
        env[p.name] = float(overrides[p.name]) if p.name in overrides else \
            expr.evaluate(p.definition, env)
    return env


@dataclass(frozen=True)
class MotorMap:
    neuron: str
    actuator: str
    lo_deg: float
    hi_deg: float
    sign: int
    span: SourceSpan | None


@dataclass(frozen=True)
class SignalMap:
    name: str
    sensor: str
    transform: str
    lowpass: float
    span: SourceSpan | None


@dataclass(frozen=True)
class RobotMap:
    model_dir: str
    motors: tuple[MotorMap, ...]
    signals: tuple[SignalMap, ...]
    inputs: Mapping[str, str]          # input neuron -> signal name
    span: SourceSpan | None


@dataclass(frozen=True)
class SwitchRule:
    source: str
    target: str
    signal: str
    above: float | None
    below: float | None
    for_steps: int
    span: SourceSpan | None


@dataclass(frozen=True)
class TunableParameter:
    name: str
    lo: float
    hi: float
    span: SourceSpan | None


@dataclass(frozen=True)
class Objective:
    """A declared score for `netspec tune`: an expression of run metric names."""

    name: str
    expr: tuple  # expression IR (netspec.expr) over metric names
    text: str
    span: SourceSpan | None


@dataclass(frozen=True)
class ResolvedNetwork:
    name: str
    file: str
    rate_hz: float
    parameters: tuple[Parameter, ...]
    neurons: tuple[PrimitiveNeuron, ...]
    synapses: tuple[ResolvedSynapse, ...]
    instances: tuple[InstanceInfo, ...]
    behaviours: Mapping[str, Mapping[str, float]]
    behaviour_docs: Mapping[str, str | None]
    default_behaviour: str | None
    behaviour_direction: Mapping[str, int] = field(default_factory=dict)
    is_module: bool = False
    robot: RobotMap | None = None
    switches: tuple[SwitchRule, ...] = ()
    tunable: tuple[TunableParameter, ...] = ()
    objectives: tuple[Objective, ...] = ()
    used_parameters: frozenset[str] = frozenset()  # every parameter some value refers to

    def neuron(self, name: str) -> PrimitiveNeuron:
        """The neuron called `name` (a dict built on first use: linear, not per call)."""
        index = self.__dict__.get("_by_name")
        if index is None:
            index = {n.name: n for n in self.neurons}
            object.__setattr__(self, "_by_name", index)
        return index[name]
