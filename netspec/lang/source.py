"""Stage 1, source: YAML text -> a tree of plain values, each with its 1-based line:col.

Contract:
  * takes raw bytes (or a path) and returns a `Node` tree: mappings (str keys, in order, each
    key with its own span), sequences and scalars (str, int, float, bool, None);
  * safe by construction: the text is only *composed* by PyYAML's SafeLoader, never
    constructed into objects; any tag other than the core schema's is an error, so
    `!!python/object` and friends can do nothing;
  * rejects duplicate keys, files over `MAX_BYTES`, non-UTF-8 text, empty documents, more than
    one document, nesting deeper than `MAX_DEPTH` and alias expansion past `MAX_NODES` (an alias
    bomb is refused after a bounded amount of work, not expanded);
  * implicit timestamps are not resolved (a date stays a string).
It raises `NetspecError` and knows nothing of networks.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Union

import yaml

from ..diagnostics import Diagnostic, NetspecError, SourceSpan

MAX_BYTES = 2_000_000
MAX_NODES = 200_000
MAX_DEPTH = 64

_CORE_TAGS = {
    "tag:yaml.org,2002:str", "tag:yaml.org,2002:int", "tag:yaml.org,2002:float",
    "tag:yaml.org,2002:bool", "tag:yaml.org,2002:null", "tag:yaml.org,2002:seq",
    "tag:yaml.org,2002:map",
}


class _Loader(yaml.SafeLoader):
    """SafeLoader without the implicit timestamp resolver."""


_Loader.yaml_implicit_resolvers = {
    first: [(tag, rx) for tag, rx in resolvers if tag != "tag:yaml.org,2002:timestamp"]
    for first, resolvers in yaml.SafeLoader.yaml_implicit_resolvers.items()
}

Scalar = Union[str, int, float, bool, None]


@dataclass(frozen=True)
class Node:
    """A YAML value with where it was written.

    `value` is a dict[str, Node] for mappings, a list[Node] for sequences, or a scalar.
    `key_spans` gives, for mappings, the span of each key.
    """

    value: Any
    span: SourceSpan
    key_spans: dict[str, SourceSpan] | None = None
    style: str | None = None  # the scalar's quoting style: None (plain), "'" or '"'

    def plain(self) -> Any:
        """The value with all positions dropped (dicts, lists and scalars)."""
        if isinstance(self.value, dict):
            return {k: v.plain() for k, v in self.value.items()}
        if isinstance(self.value, list):
            return [v.plain() for v in self.value]
        return self.value

    def at(self, path: tuple[Any, ...]) -> tuple[SourceSpan, bool]:
        """The span of the deepest node reached along `path`, and whether all of it was found.

        Path components that do not match (e.g. a pydantic union tag) are skipped.
        """
        node, span, exact = self, self.span, True
        for part in path:
            if isinstance(node.value, dict) and isinstance(part, str) and part in node.value:
                span = node.value[part].span
                node = node.value[part]
            elif isinstance(node.value, list) and isinstance(part, int) and 0 <= part < len(node.value):
                node = node.value[part]
                span = node.span
            else:
                exact = False
        return span, exact

    def key_at(self, path: tuple[Any, ...]) -> SourceSpan | None:
        """The span of the mapping key that ends `path`, if there is one."""
        if not path:
            return None
        node = self
        for part in path[:-1]:
            if isinstance(node.value, dict) and isinstance(part, str) and part in node.value:
                node = node.value[part]
            elif isinstance(node.value, list) and isinstance(part, int) and 0 <= part < len(node.value):
                node = node.value[part]
        if node.key_spans and isinstance(path[-1], str):
            return node.key_spans.get(path[-1])
        return None


def _span(file: str, mark: yaml.Mark, end: yaml.Mark | None = None) -> SourceSpan:
    end_col = None
    if end is not None and end.line == mark.line:
        end_col = end.column + 1
    return SourceSpan(file, mark.line + 1, mark.column + 1, end_col)


def _fail(code: str, message: str, span: SourceSpan | None, hint: str | None = None) -> NetspecError:
    return NetspecError([Diagnostic(code, message, span, hint=hint)])


def load_text(data: bytes | str, file: str) -> Node:
    """Parse one YAML document into a `Node` tree, or raise `NetspecError`."""
    if isinstance(data, bytes):
        if len(data) > MAX_BYTES:
            raise _fail("file-too-large", f"file is {len(data)} bytes; the limit is {MAX_BYTES}",
                        SourceSpan(file, 1, 1))
        if b"\x00" in data:
            raise _fail("not-text", "file contains NUL bytes; is it a binary file?",
                        SourceSpan(file, 1, 1))
        try:
            text = data.decode("utf-8")
        except UnicodeDecodeError as exc:
            before = data[: exc.start]
            line = before.count(b"\n") + 1
            col = len(before) - (before.rfind(b"\n") + 1) + 1
            raise _fail("not-utf8", f"invalid UTF-8 byte 0x{data[exc.start]:02x}",
                        SourceSpan(file, line, col), hint="save the file as UTF-8") from None
    else:
        text = data
        if len(text) > MAX_BYTES:
            raise _fail("file-too-large", f"file is {len(text)} characters; the limit is {MAX_BYTES}",
                        SourceSpan(file, 1, 1))
    if text.startswith("\ufeff"):
        text = text[1:]
    try:
        loader = _Loader(text)
        try:
            root = loader.get_single_node()
        finally:
            loader.dispose()
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        span = _span(file, mark) if mark is not None else SourceSpan(file, 1, 1)
        problem = exc.problem or exc.context or "invalid YAML"
        if "expected a single document" in str(exc):
            raise _fail("multiple-documents", "expected one YAML document, found more", span) from None
        raise _fail("yaml-syntax", f"YAML syntax error: {problem}", span) from None
    except yaml.YAMLError as exc:  # reader errors (control characters) and the like
        mark = getattr(exc, "problem_mark", None) or getattr(exc, "mark", None)
        span = _span(file, mark) if mark is not None else SourceSpan(file, 1, 1)
        raise _fail("yaml-syntax", f"YAML error: {exc}".splitlines()[0], span) from None
    except RecursionError:
        raise _fail("too-deep", "YAML nesting is too deep", SourceSpan(file, 1, 1)) from None
    if root is None:
        raise _fail("empty-file", "file is empty; expected a mapping starting with 'netspec: 1'",
                    SourceSpan(file, 1, 1))
    return _Converter(file).convert(root)


def load_file(path: str | Path) -> Node:
    """Read and parse a YAML file; a missing or unreadable file is a `NetspecError` too."""
    p = Path(path)
    try:
        with p.open("rb") as fh:
            data = fh.read(MAX_BYTES + 1)
    except FileNotFoundError:
        raise _fail("file-not-found", f"no such file: {p}", None) from None
    except IsADirectoryError:
        raise _fail("file-not-found", f"{p} is a directory, not a file", None) from None
    except OSError as exc:
        raise _fail("file-unreadable", f"cannot read {p}: {exc.strerror}", None) from None
    return load_text(data, str(path))


class _Converter:
    """Turns a composed PyYAML node graph into `Node`s, bounding the work aliases can cause."""

    def __init__(self, file: str):
        self.file = file
        self.count = 0
        self.constructor = yaml.constructor.SafeConstructor()

    def convert(self, node: yaml.Node, depth: int = 0) -> Node:
        self.count += 1
        span = _span(self.file, node.start_mark, node.end_mark)
        if self.count > MAX_NODES:
            raise _fail("alias-bomb", f"document expands to more than {MAX_NODES} values "
                        "(anchors and aliases repeated too often)", span)
        if depth > MAX_DEPTH:
            raise _fail("too-deep", f"nesting deeper than {MAX_DEPTH} levels "
                        "(or an alias that contains itself)", span)
        if node.tag not in _CORE_TAGS:
            raise _fail("unsupported-tag", f"tag {node.tag!r} is not allowed; netspec files use "
                        "plain YAML values only", span)
        if isinstance(node, yaml.MappingNode):
            return self._mapping(node, span, depth)
        if isinstance(node, yaml.SequenceNode):
            return Node([self.convert(item, depth + 1) for item in node.value], span)
        value = self.constructor.construct_object(node, deep=True)
        if isinstance(value, float) and not math.isfinite(value):
            pass  # kept: the spec stage reports non-finite numbers with their field name
        return Node(value, span, style=node.style)

    def _mapping(self, node: yaml.MappingNode, span: SourceSpan, depth: int) -> Node:
        items: dict[str, Node] = {}
        key_spans: dict[str, SourceSpan] = {}
        for key_node, value_node in node.value:
            key_span = _span(self.file, key_node.start_mark, key_node.end_mark)
            if key_node.tag == "tag:yaml.org,2002:merge":
                raise _fail("unsupported-tag", "merge keys ('<<') are not supported; "
                            "write the keys out", key_span)
            if not isinstance(key_node, yaml.ScalarNode):
                raise _fail("bad-key", "mapping keys must be plain strings", key_span)
            key = self.constructor.construct_object(key_node)
            if key is None or isinstance(key, (list, dict)):
                raise _fail("bad-key", "mapping keys must be plain strings", key_span)
            key = str(key) if not isinstance(key, bool) else str(key).lower()
            if key in items:
                first = key_spans[key]
                raise _fail("duplicate-key", f"key {key!r} appears twice in this mapping "
                            f"(first at line {first.line})", key_span)
            key_spans[key] = key_span
            items[key] = self.convert(value_node, depth + 1)
        return Node(items, span, key_spans)
