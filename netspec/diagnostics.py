"""Diagnostics: errors and warnings as data, printed the compiler way.

Every stage reports user mistakes as `Diagnostic` records (a stable kebab-case `code`, a
message, a `SourceSpan` into the user's text, an optional key path and hint) and raises
`NetworkError` carrying all of them at once. Only the CLI turns them into text:

    networks/x.yaml:14:13: error[unknown-neuron]: synapses[3].to: no neuron named 'hip_l'
        to: hip_l
            ^~~~~
      hint: did you mean 'hip_L'?

This module imports nothing from the rest of netspec, so every stage may use it.
"""

from __future__ import annotations

import difflib
from collections.abc import Iterable
from dataclasses import dataclass, field
from typing import Literal

Severity = Literal["error", "warning", "note"]


@dataclass(frozen=True)
class SourceSpan:
    """A 1-based line:column range in one file; `end_col` is exclusive, on the same line."""

    file: str
    line: int
    col: int
    end_col: int | None = None


@dataclass(frozen=True)
class Diagnostic:
    """One problem found in the user's input.

    `file`, `line` and `col` repeat the span's fields (None when the problem is not in a file,
    e.g. a command-line option), so a record reads like pydantic's error dicts.
    """

    code: str
    message: str
    span: SourceSpan | None = None
    path: str = ""
    hint: str | None = None
    severity: Severity = "error"

    @property
    def file(self) -> str | None:
        return self.span.file if self.span else None

    @property
    def line(self) -> int | None:
        return self.span.line if self.span else None

    @property
    def col(self) -> int | None:
        return self.span.col if self.span else None


class NetworkError(ValueError):
    """Raised by any stage when the user's input is wrong; carries every diagnostic found
    (the first MAX_KEPT of them: `dropped` counts the others)."""

    def __init__(self, diagnostics: Iterable[Diagnostic], dropped: int = 0):
        self.diagnostics: list[Diagnostic] = list(diagnostics)
        self.dropped = dropped
        super().__init__("\n".join(format_diagnostic(d) for d in self.diagnostics[:MAX_SHOWN]))

    def __reduce__(self):
        # rebuilt from its records, so it crosses process boundaries (pools, Dask) intact
        return (type(self), (self.diagnostics, self.dropped))


NetspecError = NetworkError  # the name the stages use; `NetworkError` is the public one


MAX_KEPT = 200  # diagnostics a stage keeps (the CLI shows the first MAX_SHOWN)
MAX_SHOWN = 50


@dataclass
class Collector:
    """Gathers diagnostics during a stage; `raise_if_errors` stops before the next stage.

    It keeps the first MAX_KEPT and counts the rest (`dropped`), so a file with thousands of
    mistakes costs linear time: a hint may be a callable (a did-you-mean), computed only for
    a diagnostic that is kept.
    """

    diagnostics: list[Diagnostic] = field(default_factory=list)
    dropped: int = 0
    errors: int = 0

    def _add(self, code, message, span, path, hint, severity) -> None:
        if severity == "error":
            self.errors += 1
        if len(self.diagnostics) >= MAX_KEPT:
            self.dropped += 1
            return
        if callable(hint):
            hint = hint()
        self.diagnostics.append(Diagnostic(code, message, span, path, hint, severity))

    def error(self, code: str, message: str, span: SourceSpan | None = None, *,
              path: str = "", hint=None) -> None:
        self._add(code, message, span, path, hint, "error")

    def warning(self, code: str, message: str, span: SourceSpan | None = None, *,
                path: str = "", hint=None) -> None:
        self._add(code, message, span, path, hint, "warning")

    def extend(self, diagnostics: Iterable[Diagnostic]) -> None:
        for d in diagnostics:
            self._add(d.code, d.message, d.span, d.path, d.hint, d.severity)

    @property
    def has_errors(self) -> bool:
        return self.errors > 0

    def raise_if_errors(self) -> None:
        if self.has_errors:
            raise NetspecError(self.diagnostics, dropped=self.dropped)


def close_matches(name: str, candidates: Iterable[str]) -> list[str]:
    """Up to three candidates close to `name` (spelling, one edit, or case)."""
    options = sorted(set(candidates))
    close = difflib.get_close_matches(name, options, n=3, cutoff=0.6)
    if not close:  # short names: one edit away is close enough ('MJ' -> 'MI')
        close = [o for o in options if _one_edit(name.lower(), o.lower())][:3]
    if not close:
        lowered = {o.lower(): o for o in options}
        if name.lower() in lowered:
            close = [lowered[name.lower()]]
    return close


def did_you_mean(name: str, candidates: Iterable[str], *, listing: int = 8) -> str | None:
    """A hint naming the closest candidates, or listing what exists when nothing is close."""
    options = sorted(set(candidates))
    if not options:
        return None
    close = close_matches(name, options)
    if close:
        return "did you mean " + " or ".join(repr(c) for c in close) + "?"
    shown = ", ".join(options[:listing]) + (", ..." if len(options) > listing else "")
    return f"expected one of: {shown}"


def _one_edit(a: str, b: str) -> bool:
    if a == b or abs(len(a) - len(b)) > 1:
        return a == b
    if len(a) == len(b):
        return sum(x != y for x, y in zip(a, b)) == 1
    if len(a) > len(b):
        a, b = b, a
    return any(b[:i] + b[i + 1:] == a for i in range(len(b)))


WINDOW = 100  # characters of a source line shown around the column


def _window(text: str, col: int) -> tuple[str, int]:
    """At most WINDOW characters of a line around `col` (1-based), and col within them."""
    text = "".join(c if c.isprintable() else " " for c in text)  # no terminal escapes
    if len(text) <= WINDOW:
        return text, min(col, len(text) + 1)
    start = max(0, min(col - 1 - WINDOW // 2, len(text) - WINDOW))
    shown = text[start:start + WINDOW]
    prefix, suffix = ("... " if start else ""), (" ..." if start + WINDOW < len(text) else "")
    return prefix + shown + suffix, col - start + len(prefix)


def format_diagnostic(diag: Diagnostic, source_lines: dict[str, list[str]] | None = None) -> str:
    """Render one diagnostic: location, severity, code, message, source line, caret, hint."""
    loc = "<command line>"
    if diag.span is not None:
        loc = f"{diag.span.file}:{diag.span.line}:{diag.span.col}"
    where = f"{diag.path}: " if diag.path else ""
    out = [f"{loc}: {diag.severity}[{diag.code}]: {where}{diag.message}"]
    if diag.span is not None and source_lines is not None:
        lines = source_lines.get(diag.span.file)
        if lines and 1 <= diag.span.line <= len(lines):
            text, col = _window(lines[diag.span.line - 1].rstrip("\n").expandtabs(1),
                                diag.span.col)
            width = 1
            if diag.span.end_col is not None and diag.span.end_col > diag.span.col:
                width = diag.span.end_col - diag.span.col
            width = max(1, min(width, max(1, len(text) - col + 1)))
            out.append("    " + text)
            out.append("    " + " " * (col - 1) + "^" + "~" * (width - 1))
    if diag.hint:
        out.append(f"  hint: {diag.hint}")
    return "\n".join(out)
