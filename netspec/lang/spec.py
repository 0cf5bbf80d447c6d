"""Stage 2, spec: the closed pydantic schema of network and module files.

Contract:
  * the frozen, `extra="forbid"` models of what a user may write; defaults live here (and, for
    a neuron type's own fields, in that type's file) and nowhere else;
  * numeric fields accept a number or an arithmetic expression, parsed here once into an
    `expr.Expr` (its IR is carried to every later stage; evaluated in `resolve`, where
    parameters are known);
  * the neuron `type` is a discriminator over the registered neuron types (`netspec.neurons`,
    built-ins and plugins): one model per type, built from the type's declared `fields`;
  * `json_schema()` is the JSON Schema of the format, for editors;
  * no numpy code here, no networkx: this stage only describes what the user wrote.
`netspec.lang.parse` validates a source tree against these models and maps errors back to
line:col.
"""

from __future__ import annotations

import math
from typing import Annotated, Any, Literal, Union

from pydantic import (
    BaseModel,
    BeforeValidator,
    ConfigDict,
    Field,
    WithJsonSchema,
    create_model,
    model_validator,
)
from pydantic_core import PydanticCustomError

from .. import expr, neurons

FORMAT_VERSION = 1

IDENT = r"^[A-Za-z_][A-Za-z0-9_]*$"
REF = r"^[A-Za-z_][A-Za-z0-9_]*(\[[0-9]+\])?(\.[A-Za-z_][A-Za-z0-9_]*(\[[0-9]+\])?)*$"
MAX_COUNT = 1_000_000


def _to_expr(value: Any) -> expr.Expr:
    if isinstance(value, expr.Expr):
        return value
    if isinstance(value, bool):
        raise PydanticCustomError("wrong-type", "expected a number or an expression, got a boolean")
    if isinstance(value, (int, float)):
        if not math.isfinite(value):
            raise PydanticCustomError("not-finite", "value {value} is not finite",
                                      {"value": value})
        return expr.Expr.of(float(value))
    if isinstance(value, str):
        try:
            return expr.Expr.of(value)
        except expr.ExprError as exc:
            raise PydanticCustomError(exc.code, "{message}",
                                      {"message": exc.message, "offset": exc.offset}) from None
    raise PydanticCustomError("wrong-type", "expected a number or an expression, got {kind}",
                              {"kind": type(value).__name__ if value is not None else "nothing"})


def _to_objective(value: Any) -> expr.Expr:
    if not isinstance(value, str):
        raise PydanticCustomError("wrong-type", "an objective is an expression of run metrics "
                                  "(a string), got {kind}", {"kind": type(value).__name__})
    return _to_expr(value)


def _to_optional_expr(value: Any) -> expr.Expr | None:
    return None if value is None else _to_expr(value)


_EXPR_SCHEMA = {"anyOf": [{"type": "number"}, {"type": "string"}]}

Expr = Annotated[Any, BeforeValidator(_to_expr), WithJsonSchema(
    dict(_EXPR_SCHEMA, description="a number, or an arithmetic expression of parameters"))]
OptionalExpr = Annotated[Any, BeforeValidator(_to_optional_expr), WithJsonSchema(
    dict(_EXPR_SCHEMA, description="a number, or an arithmetic expression of parameters"))]
Ident = Annotated[str, Field(pattern=IDENT)]
Ref = Annotated[str, Field(pattern=REF)]


class _Model(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, populate_by_name=True,
                              validate_default=True)


# --- neurons: one model per registered type ------------------------------------------------

class _NeuronBase(_Model):
    id: Ident
    count: int | None = Field(None, ge=1, le=MAX_COUNT, description="a population: COUNT "
                              "neurons named ID[0] .. ID[COUNT-1], each with these fields")
    bias: Expr = 0.0
    init: Expr = Field(0.0, description="initial output o(0)")
    role: Literal["input", "hidden", "motor", "output"] | None = Field(
        None, description="input: set by behaviours or sensors; motor: drives an actuator; "
        "output: read from outside, but not an actuator")
    doc: str | None = Field(None, description="free text; shown in diagrams")

    @model_validator(mode="after")
    def _pairs_in_order(self):
        for name in _ORDERED_PAIRS.get(getattr(self, "type", ""), ()):
            pair = getattr(self, name)
            if pair is None:
                continue
            lo, hi = (v.literal for v in pair)
            if lo is not None and hi is not None and lo > hi:
                raise PydanticCustomError("bad-value", "{name} [{lo:g}, {hi:g}]: lo is above hi",
                                          {"name": name, "lo": lo, "hi": hi})
        return self


_ORDERED_PAIRS: dict[str, tuple[str, ...]] = {}


def _field(f: neurons.Field) -> tuple[Any, Any]:
    """The pydantic (annotation, FieldInfo) of a neuron type's declared field."""
    if f.kind == "choice":
        return (Literal[f.choices], Field(f.default, description=f.description))
    if f.kind == "pair":
        return (tuple[Expr, Expr] | None, Field(None, description=f.description))
    if f.default is neurons.REQUIRED:
        return (Expr, Field(..., description=f.description))
    if f.default is None:
        return (OptionalExpr, Field(None, description=f.description))
    return (Expr, Field(float(f.default), description=f.description))


def _neuron_model(ntype: neurons.NeuronType) -> type[_NeuronBase]:
    cls_name = "".join(part.capitalize() for part in ntype.name.split("_")) + "Neuron"
    fields = {"type": (Literal[ntype.name], ...)}
    fields.update({f.name: _field(f) for f in ntype.fields})
    _ORDERED_PAIRS[ntype.name] = tuple(f.name for f in ntype.fields
                                       if f.kind == "pair" and f.ordered)
    return create_model(cls_name, __base__=_NeuronBase, __doc__=ntype.description or None,
                        **fields)


NEURON_TYPES: dict[str, type[_NeuronBase]] = {name: _neuron_model(t)
                                              for name, t in neurons.types().items()}

Neuron = Annotated[Union[tuple(NEURON_TYPES.values())], Field(discriminator="type")]


def refresh() -> None:
    """Rebuild the neuron union if types were registered since (e.g. by a script's own
    `@register`); parsing calls this, so every registered type is accepted."""
    global Neuron
    current = neurons.types()
    if tuple(current) == tuple(NEURON_TYPES):
        return
    for name, t in current.items():
        if name not in NEURON_TYPES:
            NEURON_TYPES[name] = _neuron_model(t)
    Neuron = Annotated[Union[tuple(NEURON_TYPES.values())], Field(discriminator="type")]
    for model in (_Body, ModuleDecl, NetworkSpec, ModuleSpec):
        model.model_fields["neurons"].annotation = list[Neuron]
        model.model_rebuild(force=True)


# --- wiring ----------------------------------------------------------------------------------

class Synapse(_Model):
    from_: Ref = Field(alias="from", description="source neuron (or INSTANCE.PORT)")
    to: Ref = Field(description="target neuron (or INSTANCE.PORT, VRN.x / VRN.y)")
    weight: Expr = Field(description="a number, or an arithmetic expression of parameters")
    delay: Literal[0, 1] = Field(
        1, description="1: the paper's synchronous update (uses o(t)); 0: same-step feed-forward")


class Projection(_Model):
    """Synapses between two populations (or single neurons) by a connectivity rule, or with
    the weights of a matrix file beside the network (rows: targets, columns: sources)."""

    from_: Ref = Field(alias="from")
    to: Ref
    rule: Literal["one_to_one", "all_to_all", "fixed_probability"] | None = Field(
        None, description="how sources connect to targets (or give 'weights: FILE')")
    weight: Expr = Field(1.0, description="the weight of every synapse (with 'weights:', a "
                         "factor on the file's values)")
    p: OptionalExpr = Field(None, description="fixed_probability: the chance of each pair")
    seed: int = Field(0, ge=0, le=2**32 - 1, description="fixed_probability: the draw's seed")
    weights: str | None = Field(None, description="a .npy or .csv matrix file (rows: targets, "
                                "columns: sources; 0 = no synapse), relative to this file")
    delay: Literal[0, 1] = 1

    @model_validator(mode="after")
    def _rule_or_file(self) -> Projection:
        if (self.rule is None) == (self.weights is None):
            raise PydanticCustomError("bad-value", "a projection needs exactly one of 'rule' or "
                                      "'weights'")
        if (self.rule == "fixed_probability") != (self.p is not None):
            raise PydanticCustomError("bad-value", "'p' goes with rule fixed_probability "
                                      "(and only with it)")
        return self


class Instance(_Model):
    id: Ident = Field(description="the instance's name; its neurons are ID.neuron")
    module: Ident = Field(description="a module declared under 'modules:'")
    parameters: dict[Ident, Expr] = Field(default_factory=dict, description=(
        "overrides of the module's parameters, evaluated in this file's scope"))
    doc: str | None = Field(None, description="free text")


class _Body(_Model):
    description: str | None = Field(None, description="free text")
    parameters: dict[Ident, Expr] = Field(default_factory=dict, description=(
        "named scalars: NAME: number or expression (of the parameters above it)"))
    modules: dict[Ident, ModuleDecl] = Field(default_factory=dict, description=(
        "modules used here: NAME: {file: relative/path.yaml}, or a module body inline"))
    neurons: list[Neuron] = Field(default_factory=list, description=(
        "neurons: {id, type, bias, init, role, doc, count} plus the type's own fields"))
    instances: list[Instance] = Field(default_factory=list, description=(
        "module instances: {id, module, parameters}; their neurons are named ID.neuron"))
    synapses: list[Synapse] = Field(default_factory=list, description=(
        "{from, to, weight, delay}; two synapses between the same pair add up"))
    projections: list[Projection] = Field(default_factory=list, description=(
        "synapses between populations by a rule (one_to_one, all_to_all, "
        "fixed_probability) or from a weights file"))


class ModuleDecl(_Body):
    """A module used by this file: `file:` (relative to this file) or declared inline."""

    file: str | None = None
    inputs: dict[Ident, Ref] = Field(default_factory=dict)
    outputs: dict[Ident, Ref] = Field(default_factory=dict)

    @model_validator(mode="after")
    def _file_or_inline(self) -> ModuleDecl:
        inline = (self.parameters or self.modules or self.neurons or self.instances
                  or self.synapses or self.inputs or self.outputs)
        if self.file is not None and inline:
            raise PydanticCustomError("module-conflict",
                                      "a module is either 'file:' or declared inline, not both")
        if self.file is None and not inline:
            raise PydanticCustomError("missing-key", "a module needs 'file:' or a body "
                                      "(neurons, synapses, inputs, outputs)")
        return self


class Behaviour(_Model):
    """A named preset of external inputs (the paper's Table 1)."""

    description: str | None = None
    inputs: dict[Ref, Expr] = Field(default_factory=dict)
    direction: Literal["forward", "backward"] = Field(
        "forward", description="which way the robot travels (along its x axis) in this "
        "behaviour: scenes put ramps that way and runs judge progress by it")


class MotorBinding(_Model):
    """Motor neuron -> actuator: the output range [-1, 1] maps onto [min, max] degrees."""

    actuator: str
    range_deg: tuple[Expr, Expr] = Field(description="joint angle at output -1 and +1 (deg)")
    sign: Literal[1, -1] = Field(1, description="-1 maps output +1 to the range minimum")


class SignalBinding(_Model):
    """A named signal computed from MuJoCo sensors, for switching rules, inputs and plots."""

    sensor: str
    transform: Literal["value", "pitch_deg", "roll_deg"] = Field(
        "value", description="pitch_deg/roll_deg: degrees from a frame axis sensor "
        "(nose-down / right-side-down positive)")
    lowpass: Expr = Field(1.0, description="BS(t) = a*x(t) + (1-a)*BS(t-1) per network step; "
                          "1 = no filter")


class RobotBinding(_Model):
    """How the network drives a MuJoCo model; checked against the compiled model."""

    model: str = Field(description="model folder (relative to this file) with its scene.xml")
    motors: dict[Ref, MotorBinding]
    signals: dict[Ident, SignalBinding] = Field(default_factory=dict)
    inputs: dict[Ref, Ident] = Field(default_factory=dict,
                                     description="input neuron -> signal fed to it each step")


class Switch(_Model):
    """Sensor-driven behaviour switching: `from` -> `to` when `signal` stays above (or below)
    a threshold for `for_steps` consecutive network steps."""

    from_: Ident = Field(alias="from")
    to: Ident
    signal: Ident
    above: OptionalExpr = None
    below: OptionalExpr = None
    for_steps: int = Field(1, ge=1)

    @model_validator(mode="after")
    def _one_threshold(self) -> Switch:
        if (self.above is None) == (self.below is None):
            raise PydanticCustomError("bad-value", "a switch needs exactly one of 'above' or "
                                      "'below'")
        return self


class Tunable(_Model):
    """A parameter `netspec tune` may change, within [min, max]."""

    min: float
    max: float

    @model_validator(mode="after")
    def _order(self) -> Tunable:
        if not self.min < self.max:
            raise PydanticCustomError("bad-value", "tunable range needs min < max")
        return self


class NetworkSpec(_Body):
    netspec: Literal[1] = Field(description="format version")
    name: Ident = Field(description="the network's name (an identifier)")
    rate_hz: Expr = Field(description="network update rate")
    behaviours: dict[Ident, Behaviour] = Field(default_factory=dict, description=(
        "named presets of external inputs (the paper's Table 1)"))
    default_behaviour: Ident | None = Field(None, description="the behaviour used when none "
                                            "is chosen")
    robot: RobotBinding | None = Field(None, description="the binding to a MuJoCo model")
    switches: list[Switch] = Field(default_factory=list, description=(
        "sensor-driven behaviour switching rules"))
    tunable: dict[Ident, Tunable] = Field(default_factory=dict, description=(
        "PARAMETER: {min, max}: what netspec tune may change"))
    objectives: dict[Ident, Annotated[Any, BeforeValidator(_to_objective), WithJsonSchema(
        {"type": "string", "description": "an arithmetic expression of run metrics"})]] = Field(
        default_factory=dict, description=(
            "NAME: expression of run metrics (docs/running.md), a score for netspec tune "
            "--objective NAME"))


class ModuleSpec(_Body):
    """A module file: reusable sub-network with named ports."""

    netspec: Literal[1] = Field(description="format version")
    module: Ident = Field(description="the module's name (an identifier)")
    inputs: dict[Ident, Ref] = Field(default_factory=dict, description=(
        "input ports: PORT: the neuron inside that receives synapses"))
    outputs: dict[Ident, Ref] = Field(default_factory=dict, description=(
        "output ports: PORT: the neuron inside that sends synapses"))


ModuleDecl.model_rebuild()
NetworkSpec.model_rebuild()
ModuleSpec.model_rebuild()


def json_schema(types: set[str] | None = None) -> dict:
    """The JSON Schema of netspec files (a network or a module file), for editors.

    `types` limits the neuron types it accepts (None: every registered type, plugins too; the
    shipped networks/netspec.schema.json has the built-in ones).
    """
    from pydantic.json_schema import models_json_schema
    refs, schema = models_json_schema([(NetworkSpec, "validation"), (ModuleSpec, "validation")],
                                      by_alias=True, title="netspec file (format 1)")
    out = {
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "$id": SCHEMA_ID,
        "title": schema["title"],
        "description": "A netspec network file (with 'name') or module file (with 'module').",
        "oneOf": [refs[(NetworkSpec, "validation")], refs[(ModuleSpec, "validation")]],
        "$defs": schema["$defs"],
    }
    if types is not None:
        dropped = {f"#/$defs/{NEURON_TYPES[t].__name__}" for t in NEURON_TYPES if t not in types}
        for t in NEURON_TYPES:
            if t not in types:
                del out["$defs"][NEURON_TYPES[t].__name__]
        _drop_refs(out, dropped)
    _no_nulls(out)
    return out


SCHEMA_ID = "urn:netspec:schema:format-1"


def _no_nulls(node: Any) -> None:
    """Optional keys are simply absent in netspec files: drop the `null` branch pydantic gives
    them (and its `default: null`), so an editor's completion never inserts `key: null`."""
    if isinstance(node, dict):
        props = node.get("properties")
        if isinstance(props, dict):
            for prop in props.values():
                branches = prop.get("anyOf")
                if isinstance(branches, list) and {"type": "null"} in branches:
                    rest = [b for b in branches if b != {"type": "null"}]
                    del prop["anyOf"]
                    if len(rest) == 1:
                        prop.update(rest[0])
                    else:
                        prop["anyOf"] = rest
                    if "default" in prop and prop["default"] is None:
                        del prop["default"]
        for v in node.values():
            _no_nulls(v)
    elif isinstance(node, list):
        for v in node:
            _no_nulls(v)


def _drop_refs(node: Any, refs: set[str]) -> None:
    """Remove the dropped models from every discriminated union in a schema."""
    if isinstance(node, dict):
        if "discriminator" in node and "oneOf" in node:
            mapping = node["discriminator"]["mapping"]
            for tag in [t for t, r in mapping.items() if r in refs]:
                del mapping[tag]
            node["oneOf"] = [r for r in node["oneOf"] if r.get("$ref") not in refs]
        for v in node.values():
            _drop_refs(v, refs)
    elif isinstance(node, list):
        for v in node:
            _drop_refs(v, refs)
