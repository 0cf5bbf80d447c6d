"""Stage 2b, parse: a source tree -> a validated spec, every schema error at its line:col.

Contract: `parse_document(node)` takes a `source.Node` tree and returns a frozen `NetworkSpec`
or `ModuleSpec` (a module file is one with `module:`), or raises `NetworkError` with *every*
schema problem, each mapped back through the tree to the span of the user's text, with a key
path (`synapses[3].to`), a stable code and, for unknown keys and types, a did-you-mean over
what is allowed there. An unknown key that is a misspelling of a missing one is one mistake,
not two.
"""

from __future__ import annotations

import typing
from typing import Annotated, Any, Union

from pydantic import BaseModel, ValidationError

from ..diagnostics import (
    Collector,
    Diagnostic,
    NetspecError,
    SourceSpan,
    close_matches,
    did_you_mean,
)
from .source import Node
from .spec import FORMAT_VERSION, NEURON_TYPES, ModuleSpec, NetworkSpec, _Model, refresh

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
    refresh()
    model: type[_Model] = ModuleSpec if "module" in node.value else NetworkSpec
    try:
        spec = model.model_validate(node.plain())
    except ValidationError as exc:
        raise NetspecError(_diagnostics(exc, node, model)) from None
    return spec


def validate(node: Node, model: type[BaseModel]):
    """Any closed model of a netspec-family file (an experiment file, say) from a source
    tree, with the same located errors as a network file."""
    if not isinstance(node.value, dict):
        raise NetspecError([Diagnostic("wrong-type", "expected a mapping", node.span)])
    try:
        return model.model_validate(node.plain())
    except ValidationError as exc:
        raise NetspecError(_diagnostics(exc, node, model)) from None


def _diagnostics(exc: ValidationError, root: Node, model: type[_Model]) -> list[Diagnostic]:
    out = Collector()
    seen: set[tuple[str, tuple]] = set()
    suggested: set[tuple[str, str]] = set()  # (path, key) an unknown key is a misspelling of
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
            suggested.update((_path_text(path_parts), k) for k in close_matches(key, allowed))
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


