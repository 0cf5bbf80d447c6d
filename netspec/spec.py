"""Stage 2, spec: the closed pydantic schema of network and module files.

Contract:
  * `parse_document(node)` takes a `source.Node` tree and returns a frozen `NetworkSpec` or
    `ModuleSpec`, or raises `NetspecError` with *every* schema problem, each mapped back to the
    line:col of the user's text (unknown keys get a did-you-mean over the keys allowed there);
  * models are frozen and `extra="forbid"`; defaults live here and nowhere else;
  * numeric fields accept a number or an arithmetic expression (checked for syntax here,
    evaluated in `resolve`, where parameters are known);
  * the neuron `type` is a discriminator over `NEURON_TYPES`, the one registry of neuron kinds
    at this level (the engine keeps the matching kernels);
  * no numpy, no networkx: this stage only describes what the user wrote.
"""

from __future__ import annotations

import math
import typing
from typing import Annotated, Any, Literal, Union

from pydantic import BaseModel, BeforeValidator, ConfigDict, Field, ValidationError, model_validator
from pydantic_core import PydanticCustomError

from . import expr
from .diagnostics import Collector, Diagnostic, NetspecError, SourceSpan, did_you_mean
from .source import Node

FORMAT_VERSION = 1

IDENT = r"^[A-Za-z_][A-Za-z0-9_]*$"
REF = r"^[A-Za-z_][A-Za-z0-9_]*(\.[A-Za-z_][A-Za-z0-9_]*)*$"


def _check_expr(value: Any) -> Any:
    if isinstance(value, bool):
        raise PydanticCustomError("wrong-type", "expected a number or an expression, got a boolean")
    if isinstance(value, (int, float)):
        if not math.isfinite(value):
            raise PydanticCustomError("not-finite", "value {value} is not finite",
                                      {"value": value})
        return float(value)
    if isinstance(value, str):
        try:
            expr.parse(value)
        except expr.ExprError as exc:
            raise PydanticCustomError(exc.code, "{message}",
                                      {"message": exc.message, "offset": exc.offset}) from None
        return value
    raise PydanticCustomError("wrong-type", "expected a number or an expression, got {kind}",
                              {"kind": type(value).__name__ if value is not None else "nothing"})


Expr = Annotated[Union[float, str], BeforeValidator(_check_expr),
                 Field(json_schema_extra={"description":
                       "a number, or an arithmetic expression of parameters"})]
Ident = Annotated[str, Field(pattern=IDENT)]
Ref = Annotated[str, Field(pattern=REF)]


class _Model(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, populate_by_name=True)


# --- neurons -------------------------------------------------------------------------------

class _NeuronBase(_Model):
    id: Ident
    bias: Expr = 0.0
    init: Expr = Field(0.0, description="initial output o(0)")
    role: Literal["input", "hidden", "motor", "output"] | None = Field(
        None, description="input: set by behaviours or sensors; motor: drives an actuator; "
        "output: read from outside, but not an actuator")
    doc: str | None = Field(None, description="free text; shown in diagrams")


class LinearNeuron(_NeuronBase):
    """o = a, optionally clipped to [lo, hi]."""

    type: Literal["linear"]
    clip: tuple[Expr, Expr] | None = Field(None, description="[lo, hi] the output is clipped to")

    @model_validator(mode="after")
    def _clip_order(self) -> LinearNeuron:
        if self.clip is not None:
            lo, hi = self.clip
            if isinstance(lo, float) and isinstance(hi, float) and lo > hi:
                raise PydanticCustomError("bad-value", "clip [{lo}, {hi}]: lo is above hi",
                                          {"lo": lo, "hi": hi})
        return self


class TanhNeuron(_NeuronBase):
    """o = tanh(a)."""

    type: Literal["tanh"]


class ThresholdSawtoothNeuron(_NeuronBase):
    """The PCPG unit: a threshold neuron (s = +1 if a >= threshold else -1) plus a sawtooth
    generator that ramps -1 -> +1 over the remembered length of the last +1 phase and
    +1 -> -1 over the remembered length of the last -1 phase (controller.md section 2)."""

    type: Literal["threshold_sawtooth"]
    threshold: Expr
    initial_rise_steps: Expr | None = Field(
        None, description="remembered +1 phase length before one is measured; "
        "without it the first rising phase outputs +1")
    initial_fall_steps: Expr | None = Field(
        None, description="remembered -1 phase length before one is measured; "
        "without it the first falling phase outputs -1")


class VrnNeuron(_NeuronBase):
    """The velocity regulating network: a 2-4-1 tanh multiplier of its inputs x and y
    (Manoonpong et al. 2008; controller.md section 3). Synapses go to `ID.x` and `ID.y`; the
    neuron's own id is the output. It expands to 7 tanh neurons: ID.x, ID.y, ID.h1-h4, ID."""

    type: Literal["vrn"]
    hidden_weight: Expr = 1.7246
    hidden_bias: Expr = -2.48285
    output_weight: Expr = 0.5


NEURON_TYPES: dict[str, type[_NeuronBase]] = {
    "linear": LinearNeuron,
    "tanh": TanhNeuron,
    "threshold_sawtooth": ThresholdSawtoothNeuron,
    "vrn": VrnNeuron,
}

Neuron = Annotated[Union[tuple(NEURON_TYPES.values())], Field(discriminator="type")]


# --- wiring ----------------------------------------------------------------------------------

class Synapse(_Model):
    from_: Ref = Field(alias="from")
    to: Ref
    weight: Expr
    delay: Literal[0, 1] = Field(
        1, description="1: the paper's synchronous update (uses o(t)); 0: same-step feed-forward")


class Instance(_Model):
    id: Ident
    module: Ident
    parameters: dict[Ident, Expr] = Field(default_factory=dict)
    doc: str | None = None


class _Body(_Model):
    description: str | None = None
    parameters: dict[Ident, Expr] = Field(default_factory=dict)
    modules: dict[Ident, ModuleDecl] = Field(default_factory=dict)
    neurons: list[Neuron] = Field(default_factory=list)
    instances: list[Instance] = Field(default_factory=list)
    synapses: list[Synapse] = Field(default_factory=list)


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
    above: Expr | None = None
    below: Expr | None = None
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
    name: Ident
    rate_hz: Expr = Field(description="network update rate")
    behaviours: dict[Ident, Behaviour] = Field(default_factory=dict)
    default_behaviour: Ident | None = None
    robot: RobotBinding | None = None
    switches: list[Switch] = Field(default_factory=list)
    tunable: dict[Ident, Tunable] = Field(default_factory=dict)


class ModuleSpec(_Body):
    """A module file: reusable sub-network with named ports."""

    netspec: Literal[1]
    module: Ident
    inputs: dict[Ident, Ref] = Field(default_factory=dict)
    outputs: dict[Ident, Ref] = Field(default_factory=dict)


ModuleDecl.model_rebuild()
NetworkSpec.model_rebuild()
ModuleSpec.model_rebuild()


# --- parsing with positions -----------------------------------------------------------------

_CODE_BY_PYDANTIC = {
    "extra_forbidden": "unknown-key",
    "missing": "missing-key",
    "union_tag_invalid": "unknown-type",
    "union_tag_not_found": "missing-key",
    "literal_error": "bad-value",
    "string_pattern_mismatch": "bad-name",
    "greater_than": "bad-value",
}


def parse_document(node: Node) -> NetworkSpec | ModuleSpec:
    """Validate a document tree as a network file, or as a module file if it has `module:`."""
    if not isinstance(node.value, dict):
        raise NetspecError([Diagnostic("wrong-type", "a netspec file is a mapping "
                                       "(starting with 'netspec: 1')", node.span)])
    model: type[_Model] = ModuleSpec if "module" in node.value else NetworkSpec
    try:
        spec = model.model_validate(node.plain())
    except ValidationError as exc:
        raise NetspecError(_diagnostics(exc, node, model)) from None
    if isinstance(spec, NetworkSpec):
        rate = spec.rate_hz
        if isinstance(rate, float) and rate <= 0:
            raise NetspecError([Diagnostic("bad-value", f"rate_hz must be positive, got {rate:g}",
                                           node.at(("rate_hz",))[0], path="rate_hz")])
    return spec


def _diagnostics(exc: ValidationError, root: Node, model: type[_Model]) -> list[Diagnostic]:
    out = Collector()
    seen: set[tuple[str, tuple]] = set()
    for err in exc.errors(include_url=False):
        loc = tuple(err["loc"])
        kind = err["type"]
        code = _CODE_BY_PYDANTIC.get(kind, kind if "-" in kind else "wrong-type")
        path_parts = _matched_path(root, loc, keep_last=kind in ("extra_forbidden", "missing"))
        span, exact = root.at(loc)
        hint = None
        message = err["msg"]
        ctx = err.get("ctx") or {}
        if kind == "extra_forbidden":
            key = str(loc[-1])
            span = root.key_at(loc) or span
            allowed = _allowed_keys(model, loc[:-1])
            message = f"unknown key {key!r}"
            hint = did_you_mean(key, allowed) if allowed else None
            path_parts = path_parts[:-1] if path_parts and path_parts[-1] == key else path_parts
        elif kind == "missing":
            message = f"missing required key {loc[-1]!r}"
        elif kind == "union_tag_invalid":
            tag = ctx.get("tag")
            span = root.at(loc + ("type",))[0]
            message = f"unknown neuron type {tag!r}"
            hint = did_you_mean(str(tag), NEURON_TYPES)
            path_parts = path_parts + ["type"]
        elif kind == "union_tag_not_found":
            message = "missing required key 'type'"
            hint = "neuron types: " + ", ".join(NEURON_TYPES)
        elif kind == "literal_error" and loc == ("netspec",):
            message = f"unsupported format version {err.get('input')!r}; this netspec reads " \
                      f"version {FORMAT_VERSION}"
        elif kind == "string_pattern_mismatch":
            message = f"{err.get('input')!r} is not a valid name (letters, digits and _, " \
                      "not starting with a digit; dots only in references)"
        elif "offset" in ctx:
            span = _offset_span(root, loc, span, int(ctx["offset"]))
        elif kind.endswith("_type") or kind.endswith("_parsing"):
            message = f"{message}, got {_describe(err.get('input'))}"
        path = _path_text(path_parts)
        dedupe = (code, tuple(path_parts))
        if dedupe in seen:
            continue
        seen.add(dedupe)
        out.error(code, message, span, path=path, hint=hint)
    # an unknown key that is a misspelling of a missing one is one mistake, not two
    suggested = {(d.path, d.hint.split("'")[1]) for d in out.diagnostics
                 if d.code == "unknown-key" and d.hint and d.hint.startswith("did you mean")}
    return [d for d in out.diagnostics
            if not (d.code == "missing-key" and _split_last(d.path) in suggested)]


def _split_last(path: str) -> tuple[str, str]:
    head, _, last = path.rpartition(".")
    return head, last


def _describe(value: Any) -> str:
    if isinstance(value, (dict, list)):
        return "a mapping" if isinstance(value, dict) else "a list"
    text = repr(value)
    return text if len(text) < 40 else text[:37] + "..."


def _offset_span(root: Node, loc: tuple, span: SourceSpan, offset: int) -> SourceSpan:
    """Point inside an expression string when it sits on one line."""
    node = root
    for part in loc:
        if isinstance(node.value, dict) and part in node.value:
            node = node.value[part]
        elif isinstance(node.value, list) and isinstance(part, int) and part < len(node.value):
            node = node.value[part]
    if not isinstance(node.value, str) or node.style not in (None, "'", '"'):
        return span
    col = span.col + offset + (1 if node.style in ("'", '"') else 0)
    return SourceSpan(span.file, span.line, col, col + 1)


def _matched_path(root: Node, loc: tuple, keep_last: bool) -> list:
    parts: list = []
    node: Node | None = root
    for i, part in enumerate(loc):
        if node is not None and isinstance(node.value, dict) and isinstance(part, str):
            if part in node.value:
                parts.append(part)
                node = node.value[part]
                continue
            if keep_last and i == len(loc) - 1:
                parts.append(part)
            continue  # a union tag
        if node is not None and isinstance(node.value, list) and isinstance(part, int):
            parts.append(part)
            node = node.value[part] if part < len(node.value) else None
            continue
    return parts


def _path_text(parts: list) -> str:
    text = ""
    for part in parts:
        text += f"[{part}]" if isinstance(part, int) else (f".{part}" if text else str(part))
    return text


def _allowed_keys(model: type[_Model], loc: tuple) -> list[str]:
    """Keys allowed in the mapping found at `loc`, walking the model's annotations."""
    current: Any = model
    for part in loc:
        current = _step_type(current, part)
        if current is None:
            return []
    current = _unwrap(current)
    if isinstance(current, type) and issubclass(current, BaseModel):
        return [f.alias or name for name, f in current.model_fields.items()]
    return []


def _unwrap(tp: Any) -> Any:
    while typing.get_origin(tp) is Annotated:
        tp = typing.get_args(tp)[0]
    origin = typing.get_origin(tp)
    if origin is Union:
        args = [a for a in typing.get_args(tp) if a is not type(None)]
        models = [a for a in args if isinstance(a, type) and issubclass(a, BaseModel)]
        if len(args) == 1:
            return _unwrap(args[0])
        if models:
            return tuple(models)
    return tp


def _step_type(tp: Any, part: Any) -> Any:
    tp = _unwrap(tp)
    if isinstance(tp, tuple):  # a union of models: the loc part is the tag
        for m in tp:
            field = m.model_fields.get("type")
            if field is not None and part in typing.get_args(field.annotation):
                return m
        return None
    if isinstance(tp, type) and issubclass(tp, BaseModel):
        for name, f in tp.model_fields.items():
            if part in (name, f.alias):
                return f.annotation
        return None
    origin = typing.get_origin(tp)
    args = typing.get_args(tp)
    if origin in (list, tuple) and args:
        return args[0]
    if origin is dict and len(args) == 2:
        return args[1]
    return None


def json_schema() -> dict:
    """The JSON Schema of netspec files (a network or a module file), for editors."""
    from pydantic.json_schema import models_json_schema
    refs, schema = models_json_schema([(NetworkSpec, "validation"), (ModuleSpec, "validation")],
                                      by_alias=True, title="netspec file (format 1)")
    return {
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "title": schema["title"],
        "description": "A netspec network file (with 'name') or module file (with 'module').",
        "oneOf": [refs[(NetworkSpec, "validation")], refs[(ModuleSpec, "validation")]],
        "$defs": schema["$defs"],
    }
