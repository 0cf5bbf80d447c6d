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
  * plain scalars follow the YAML 1.2 core schema, as editors do: only true/false are
    booleans (`on`, `no`, `y` stay strings), integers are decimal, 0o octal or 0x hex, no
    sexagesimal `1:20`, no `1_000`, and dates stay strings; an integer beyond 64 bits and a
    value its tag cannot hold (`!!int abc`, `!!bool maybe`, `!!map` on a scalar) are errors at
    their node;
  * `read_bytes(path)` is the one way netspec reads a file: regular files only (a FIFO or a
    device is refused before it is opened for reading), size checked before reading.
It raises `NetworkError` and knows nothing of networks.
"""

from __future__ import annotations

import math
import os
import re
import stat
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


_T = "tag:yaml.org,2002:"
# the YAML 1.2 core schema's plain scalars (https://yaml.org/spec/1.2.2/#1032-tag-resolution)
_NULL = re.compile(r"^(?:~|null|Null|NULL|)$")
_BOOL = re.compile(r"^(?:true|True|TRUE|false|False|FALSE)$")
_INT = re.compile(r"^(?:[-+]?[0-9]+|0o[0-7]+|0x[0-9a-fA-F]+)$")
_FLOAT = re.compile(r"^(?:[-+]?(?:\.[0-9]+|[0-9]+(?:\.[0-9]*)?)(?:[eE][-+]?[0-9]+)?"
                    r"|[-+]?\.(?:inf|Inf|INF)|\.(?:nan|NaN|NAN))$")
INT_MAX_DIGITS = 20  # a 64-bit integer has at most 19 digits


class _Loader(yaml.SafeLoader):
    """SafeLoader composing with the YAML 1.2 core schema's resolvers instead of 1.1's."""


_Loader.yaml_implicit_resolvers = {}
for _tag, _rx, _first in ((_T + "bool", _BOOL, "tTfF"), (_T + "int", _INT, "-+0123456789"),
                          (_T + "float", _FLOAT, "-+0123456789."),
                          (_T + "null", _NULL, ["~", "n", "N", ""])):
    _Loader.add_implicit_resolver(_tag, _rx, list(_first))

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


def read_bytes(path: str | Path, limit: int = MAX_BYTES) -> bytes:
    """A regular file's bytes, at most `limit` + 1 of them (so the caller can tell "too large"):
    directories, FIFOs, devices and sockets are refused before any blocking open, and a file
    that says it is larger than `limit` is refused before it is read."""
    p = Path(path)
    try:
        st = os.stat(p)
    except FileNotFoundError:
        raise _fail("file-not-found", f"no such file: {p}", None) from None
    except (OSError, ValueError, RuntimeError) as exc:
        raise _fail("file-unreadable", f"cannot read {p}: "
                    f"{getattr(exc, 'strerror', None) or exc}", None) from None
    if stat.S_ISDIR(st.st_mode):
        raise _fail("file-not-found", f"{p} is a directory, not a file", None)
    if not stat.S_ISREG(st.st_mode):
        raise _fail("file-unreadable", f"{p} is not a regular file (a pipe, device or socket)",
                    None)
    if st.st_size > limit:
        raise _fail("file-too-large", f"{p} is {st.st_size} bytes; the limit is {limit}",
                    SourceSpan(str(path), 1, 1))
    try:
        # O_NONBLOCK: a file swapped for a FIFO after the stat still cannot block the open
        fd = os.open(p, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0))
        with os.fdopen(fd, "rb") as fh:
            return fh.read(limit + 1)
    except OSError as exc:
        raise _fail("file-unreadable", f"cannot read {p}: {exc.strerror}", None) from None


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
    """Read and parse a YAML file; a missing or unreadable file is a `NetworkError` too."""
    return load_text(read_bytes(path), str(path))


def _scalar(node: yaml.ScalarNode, span: SourceSpan) -> Any:
    """A scalar's value by its (resolved or explicit) core-schema tag; never constructs
    anything else, and an explicit tag its text cannot satisfy is an error at the node."""
    text, tag = node.value, node.tag
    if tag == _T + "str":
        return text
    if tag == _T + "null":
        if not _NULL.match(text):
            raise _fail("bad-value", f"{text!r} is not null", span)
        return None
    if tag == _T + "bool":
        if not _BOOL.match(text):
            raise _fail("bad-value", f"{text!r} is not a boolean (true or false)", span)
        return text.lower() == "true"
    if tag == _T + "int":
        if not _INT.match(text):
            raise _fail("bad-value", f"{text!r} is not an integer", span)
        digits = text.lstrip("+-")
        if len(digits) > INT_MAX_DIGITS:
            raise _fail("bad-value", f"integer with {len(digits)} digits is beyond 64 bits",
                        span)
        base = 16 if digits.startswith("0x") else 8 if digits.startswith("0o") else 10
        value = int(digits[2:] if base != 10 else digits, base)
        value = -value if text.startswith("-") else value
        if not -2**63 <= value < 2**64:
            raise _fail("bad-value", f"integer {text} is beyond 64 bits", span)
        return value
    if tag == _T + "float":
        if not _FLOAT.match(text):
            raise _fail("bad-value", f"{text!r} is not a number", span)
        lowered = text.lower()
        if lowered.endswith(".inf"):
            return -math.inf if lowered.startswith("-") else math.inf
        if lowered.endswith(".nan"):
            return math.nan
        return float(text)  # may be inf for 1e999: the spec stage reports non-finite values
    raise _fail("unsupported-tag", f"tag {_short(tag)} cannot be a scalar here", span)


def _short(tag: str) -> str:
    return "!!" + tag[len(_T):] if tag.startswith(_T) else repr(tag)


class _Converter:
    """Turns a composed PyYAML node graph into `Node`s, bounding the work aliases can cause."""

    def __init__(self, file: str):
        self.file = file
        self.count = 0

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
            if node.tag != _T + "map":
                raise _fail("unsupported-tag", f"tag {_short(node.tag)} cannot be a mapping", span)
            return self._mapping(node, span, depth)
        if isinstance(node, yaml.SequenceNode):
            if node.tag != _T + "seq":
                raise _fail("unsupported-tag", f"tag {_short(node.tag)} cannot be a list", span)
            return Node([self.convert(item, depth + 1) for item in node.value], span)
        if node.tag in (_T + "map", _T + "seq"):
            raise _fail("unsupported-tag", f"tag {_short(node.tag)} cannot be a plain value", span)
        return Node(_scalar(node, span), span, style=node.style)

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
            if key_node.tag not in _CORE_TAGS:
                raise _fail("unsupported-tag", f"tag {key_node.tag!r} is not allowed; netspec "
                            "files use plain YAML values only", key_span)
            key = _scalar(key_node, key_span)
            if key is None:
                raise _fail("bad-key", "mapping keys must be plain strings", key_span)
            key = str(key) if not isinstance(key, bool) else str(key).lower()
            if key in items:
                first = key_spans[key]
                raise _fail("duplicate-key", f"key {key!r} appears twice in this mapping "
                            f"(first at line {first.line})", key_span)
            key_spans[key] = key_span
            items[key] = self.convert(value_node, depth + 1)
        return Node(items, span, key_spans)
