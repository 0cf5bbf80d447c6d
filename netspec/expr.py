"""Arithmetic expressions in numeric fields: parsed safely into a tiny IR, never `eval`-ed.

Grammar: numbers, names (parameters; dotted names like `duty_factor.FL` for nested metrics),
`+ - * / **`, unary `+ -`, parentheses, and the functions in
`FUNCTIONS` (`rad(x)` turns degrees into radians, `deg(x)` radians into degrees); the constant
`pi`. Text is parsed with `ast.parse(mode="eval")` (which only parses) and every node is checked
against that whitelist; anything else is an `ExprError` with the column of the offending part.

The IR is nested tuples (plain, hashable, picklable):
  ("num", value) | ("param", name) | ("neg", a) | ("bin", op, a, b) | ("call", fn, (args...))
`substitute` replaces parameter names by other IR (module parameters by their definitions), so
the compiled network can re-evaluate a value for other parameter values without re-resolving.
"""

from __future__ import annotations

import ast
import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass

MAX_LENGTH = 500

IR = tuple

FUNCTIONS: dict[str, tuple[int, Callable[..., float]]] = {
    "sin": (1, math.sin), "cos": (1, math.cos), "tan": (1, math.tan),
    "tanh": (1, math.tanh), "exp": (1, math.exp), "log": (1, math.log),
    "sqrt": (1, math.sqrt), "abs": (1, abs), "rad": (1, math.radians),
    "deg": (1, math.degrees), "min": (2, min), "max": (2, max), "atan2": (2, math.atan2),
}
CONSTANTS = {"pi": math.pi}

_BINOPS = {ast.Add: "+", ast.Sub: "-", ast.Mult: "*", ast.Div: "/", ast.Pow: "**"}


class ExprError(ValueError):
    """A bad expression; `offset` is the 0-based column within the expression text."""

    def __init__(self, message: str, offset: int = 0, code: str = "bad-expression"):
        super().__init__(message)
        self.message = message
        self.offset = offset
        self.code = code


def parse(text: str) -> IR:
    """Parse expression text into IR, or raise `ExprError`."""
    if len(text) > MAX_LENGTH:
        raise ExprError(f"expression is longer than {MAX_LENGTH} characters")
    if "\n" in text.strip():
        raise ExprError("an expression must fit on one line")
    stripped = text.lstrip()
    lead = len(text) - len(stripped)
    try:
        tree = ast.parse(stripped.rstrip(), mode="eval")
    except SyntaxError as exc:
        offset = lead + max(0, (exc.offset or 1) - 1)
        raise ExprError(f"cannot parse expression {text.strip()!r}", offset) from None
    except ValueError:  # e.g. an integer literal past Python's digit limit
        raise ExprError("a number in the expression is too long") from None
    except (RecursionError, MemoryError):
        raise ExprError("expression is too deeply nested") from None
    try:
        return _lower(tree.body, lead)
    except RecursionError:
        raise ExprError("expression is too deeply nested") from None


def _lower(node: ast.AST, lead: int) -> IR:
    col = lead + getattr(node, "col_offset", 0)
    if isinstance(node, ast.Constant):
        if isinstance(node.value, bool) or not isinstance(node.value, (int, float)):
            raise ExprError(f"{str(node.value)[:40]!r} is not a number", col)
        try:
            value = float(node.value)
        except OverflowError:
            raise ExprError("number is too large", col, "not-finite") from None
        if not math.isfinite(value):
            raise ExprError("number is not finite", col, "not-finite")
        return ("num", value)
    if isinstance(node, ast.Name):
        if node.id in CONSTANTS:
            return ("num", CONSTANTS[node.id])
        return ("param", node.id)
    if isinstance(node, ast.Attribute):  # a dotted name (a nested metric: duty_factor.FL)
        parts, inner = [node.attr], node.value
        while isinstance(inner, ast.Attribute):
            parts.append(inner.attr)
            inner = inner.value
        if isinstance(inner, ast.Name) and inner.id not in CONSTANTS:
            return ("param", ".".join([inner.id, *reversed(parts)]))
    if isinstance(node, ast.UnaryOp) and isinstance(node.op, (ast.USub, ast.UAdd)):
        inner = _lower(node.operand, lead)
        return ("neg", inner) if isinstance(node.op, ast.USub) else inner
    if isinstance(node, ast.BinOp) and type(node.op) in _BINOPS:
        return ("bin", _BINOPS[type(node.op)], _lower(node.left, lead), _lower(node.right, lead))
    if isinstance(node, ast.Call):
        if not isinstance(node.func, ast.Name) or node.func.id not in FUNCTIONS:
            name = node.func.id if isinstance(node.func, ast.Name) else "this"
            known = ", ".join(sorted(FUNCTIONS))
            raise ExprError(f"unknown function {name!r} (known: {known})", col, "unknown-function")
        if node.keywords:
            raise ExprError("functions take positional arguments only", col)
        arity, _ = FUNCTIONS[node.func.id]
        if len(node.args) != arity:
            raise ExprError(f"{node.func.id}() takes {arity} argument(s), got {len(node.args)}", col)
        return ("call", node.func.id, tuple(_lower(a, lead) for a in node.args))
    what = type(node).__name__
    raise ExprError(f"{what} is not allowed in an expression (only numbers, parameters, "
                    "+ - * / **, parentheses and named functions)", col)


MAX_TERMS = 10_000   # an expression after parameter substitution, counted as a tree
MAX_NESTING = 200


def measure(ir: IR) -> tuple[int, int]:
    """(terms, nesting) of an IR as a tree, in time linear in its *shared* size: module
    parameters substituted into each other share sub-expressions, and a chain of 40 of them
    each using the previous twice is 2^40 terms long; callers refuse such IR before walking
    it (evaluate, free_params and substitute are recursive over the tree)."""
    memo: dict[int, tuple[int, int]] = {}
    stack = [(ir, False)]
    while stack:
        node, done = stack.pop()
        key = id(node)
        if key in memo:
            continue
        kids = _children(node)
        if not done:
            stack.append((node, True))
            stack.extend((k, False) for k in kids if id(k) not in memo)
            continue
        size = 1 + sum(memo[id(k)][0] for k in kids)
        depth = 1 + max((memo[id(k)][1] for k in kids), default=0)
        memo[key] = (min(size, 2**62), depth)
    return memo[id(ir)]


def _children(ir: IR) -> tuple:
    kind = ir[0]
    if kind in ("num", "param"):
        return ()
    if kind == "neg":
        return (ir[1],)
    if kind == "bin":
        return (ir[2], ir[3])
    return tuple(ir[2])


def free_params(ir: IR) -> frozenset[str]:
    """The parameter names an IR refers to."""
    kind = ir[0]
    if kind == "param":
        return frozenset([ir[1]])
    if kind == "num":
        return frozenset()
    if kind == "neg":
        return free_params(ir[1])
    if kind == "bin":
        return free_params(ir[2]) | free_params(ir[3])
    return frozenset().union(*(free_params(a) for a in ir[2]))


def substitute(ir: IR, mapping: Mapping[str, IR]) -> IR:
    """Replace every ("param", name) found in `mapping` by its IR."""
    kind = ir[0]
    if kind == "param":
        return mapping.get(ir[1], ir)
    if kind == "num":
        return ir
    if kind == "neg":
        return ("neg", substitute(ir[1], mapping))
    if kind == "bin":
        return ("bin", ir[1], substitute(ir[2], mapping), substitute(ir[3], mapping))
    return ("call", ir[1], tuple(substitute(a, mapping) for a in ir[2]))


def evaluate(ir: IR, env: Mapping[str, float]) -> float:
    """Evaluate IR; raises `ExprError` on an unknown name, division by zero or overflow."""
    try:
        value = _eval(ir, env)
    except ZeroDivisionError:
        raise ExprError("division by zero", code="bad-value") from None
    except OverflowError:
        raise ExprError("value is too large", code="not-finite") from None
    except (ValueError, TypeError) as exc:
        if isinstance(exc, ExprError):
            raise
        raise ExprError(f"math domain error ({exc})", code="bad-value") from None
    if isinstance(value, complex) or not math.isfinite(value):
        raise ExprError("value is not a finite real number", code="not-finite")
    return float(value)


def _eval(ir: IR, env: Mapping[str, float]) -> float:
    kind = ir[0]
    if kind == "num":
        return ir[1]
    if kind == "param":
        if ir[1] not in env:
            raise ExprError(f"undefined parameter {ir[1]!r}", code="undefined-parameter")
        return env[ir[1]]
    if kind == "neg":
        return -_eval(ir[1], env)
    if kind == "bin":
        a, b = _eval(ir[2], env), _eval(ir[3], env)
        op = ir[1]
        if op == "+":
            return a + b
        if op == "-":
            return a - b
        if op == "*":
            return a * b
        if op == "/":
            return a / b
        result = math.pow(a, b)  # float pow: overflows fast instead of building a huge int
        return result
    fn = FUNCTIONS[ir[1]][1]
    return fn(*(_eval(a, env) for a in ir[2]))


def constant(value: float) -> IR:
    return ("num", float(value))


@dataclass(frozen=True)
class Expr:
    """A numeric field as the user wrote it, parsed once: its IR and its text.

    The spec stage builds these; resolve, lint and diff read `ir` and never parse again.
    `text` is None for a plain number.
    """

    ir: IR
    text: str | None = None

    @classmethod
    def of(cls, raw: float | str) -> Expr:
        """A number, or expression text parsed now (raises `ExprError`)."""
        if isinstance(raw, str):
            return cls(parse(raw), raw)
        return cls(constant(raw))

    @property
    def free(self) -> frozenset[str]:
        return free_params(self.ir)

    @property
    def literal(self) -> float | None:
        """The number, if the field is a plain number."""
        return self.ir[1] if self.ir[0] == "num" else None

    def __str__(self) -> str:
        return self.text if self.text is not None else f"{self.ir[1]:g}"
