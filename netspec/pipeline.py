"""The pipeline in one call: text -> source -> spec -> resolve -> graph, as a `Network`.

`load(path)` (a file, or a packaged network's name) and `loads(text)` return a `Network` holding each stage's product (the source
tree, the spec, the resolved `ir` network and its graph); `Network.compile()` gives the arrays
the engine steps. Either raises `NetworkError` with every problem of the first stage that
failed (later stages never see broken input). `params` overrides are applied as new parameter
defaults, so everything downstream uses them. `load_overlay` reads a `netspec tune` overlay.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path

from . import shipped
from .diagnostics import Diagnostic, NetspecError, did_you_mean
from .engine import CompiledNetwork, compile_network
from .expr import Expr
from .ir import ResolvedNetwork
from .lang.graph import NetworkGraph, build_graph
from .lang.graph import check as check_graph
from .lang.parse import parse_document
from .lang.resolve import resolve
from .lang.source import Node, load_file, load_text
from .lang.spec import ModuleSpec, NetworkSpec


@dataclass(frozen=True)
class Network:
    """A checked network (or module) file. `compile()` gives what an `Engine` steps."""

    path: str
    node: Node
    spec: NetworkSpec | ModuleSpec
    resolved: ResolvedNetwork

    @property
    def name(self) -> str:
        return self.resolved.name

    @property
    def rate_hz(self) -> float:
        return self.resolved.rate_hz

    @property
    def neurons(self) -> tuple[str, ...]:
        """Every primitive neuron's name, in the file's order (dotted inside instances)."""
        return tuple(n.name for n in self.resolved.neurons)

    @property
    def parameters(self) -> dict[str, float]:
        return {p.name: p.value for p in self.resolved.parameters}

    @property
    def behaviours(self) -> dict[str, dict[str, float]]:
        return {k: dict(v) for k, v in self.resolved.behaviours.items()}

    @property
    def default_behaviour(self) -> str | None:
        return self.resolved.default_behaviour

    def compile(self) -> CompiledNetwork:
        """The frozen arrays of this network (compiled once, then shared: they are read-only)."""
        return self.compiled

    @cached_property
    def compiled(self) -> CompiledNetwork:
        return compile_network(self.resolved)

    @cached_property
    def graph(self) -> NetworkGraph:
        """The networkx graph (built on first use: only the views need it)."""
        return build_graph(self.resolved)


def _pipeline(node: Node, file: str, params: Mapping[str, float] | None) -> Network:
    spec = parse_document(node)
    if params:
        unknown = [k for k in params if k not in spec.parameters]
        if unknown:
            raise NetspecError([Diagnostic(
                "unknown-parameter", f"--param {k}: the network has no parameter {k!r}",
                None, hint=did_you_mean(k, spec.parameters) or "it declares no parameters")
                for k in unknown])
        merged = dict(spec.parameters)
        merged.update({k: Expr.of(float(v)) for k, v in params.items()})
        spec = spec.model_copy(update={"parameters": merged})
    resolved = resolve(spec, node, file)
    check_graph(resolved)
    return Network(file, node, spec, resolved)


def find(path: str | Path) -> Path:
    """A file, or, for a bare name that is no file here, the packaged network of that name
    (`dung_beetle`, `so2_oscillator`, ...)."""
    p = Path(path)
    if not p.exists():
        packaged = shipped.network_path(str(path))
        if packaged is not None:
            return packaged
    return p


def load(path: str | Path, params: Mapping[str, float] | None = None) -> Network:
    """Load and check a network (or module) file, or a packaged network by name; `params`
    override parameter values."""
    path = find(path)
    return _pipeline(load_file(path), str(path), params)


def loads(text: str, name: str = "<string>", params: Mapping[str, float] | None = None
          ) -> Network:
    """Load and check network text; `name` stands for the file in diagnostics, and module
    files are found relative to its folder (the current directory for a bare name)."""
    return _pipeline(load_text(text, name), name, params)


def load_overlay(path: str, network_name: str) -> dict[str, float]:
    """Parameter values from an overlay file written by `netspec tune`, for the network
    called `network_name` (an overlay names its network: `overlay_of`)."""
    node = load_file(path)
    data = node.plain()
    if not isinstance(data, dict) or not isinstance(data.get("parameters"), dict):
        raise NetspecError([Diagnostic("bad-overlay", "an overlay is a mapping with "
                                       "'parameters: {NAME: value}'", node.span)])
    of = data.get("overlay_of")
    if of is not None and of != network_name:
        raise NetspecError([Diagnostic(
            "overlay-mismatch", f"this overlay is for network {of!r}, not {network_name!r}",
            node.at(("overlay_of",))[0], hint="use it with the network it was tuned for")])
    out = {}
    for key, value in data["parameters"].items():
        if isinstance(value, bool) or not isinstance(value, (int, float)) or \
                not math.isfinite(value):
            raise NetspecError([Diagnostic("bad-overlay", f"overlay parameter {key!r}: expected "
                                           "a finite number", node.at(("parameters", key))[0])])
        out[key] = float(value)
    return out
