"""The pipeline in one call: file -> source -> spec -> resolve -> graph -> compile.

`load(path)` returns a `Loaded` record holding each stage's product, or raises `NetspecError`
with every problem of the first stage that failed (later stages never see broken input).
`--param` overrides are applied here as new parameter defaults, so the compiled arrays use them.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

from .compile import CompiledNetwork, compile_network
from .diagnostics import Diagnostic, NetspecError, did_you_mean
from .graph import NetworkGraph, build_graph
from .resolve import ResolvedNetwork, resolve
from .source import Node, load_file
from .spec import ModuleSpec, NetworkSpec, parse_document


@dataclass(frozen=True)
class Loaded:
    path: str
    node: Node
    spec: NetworkSpec | ModuleSpec
    resolved: ResolvedNetwork
    graph: NetworkGraph
    compiled: CompiledNetwork


def load(path: str | Path, params: Mapping[str, float] | None = None) -> Loaded:
    """Load and compile a network (or module) file; `params` override parameter values."""
    file = str(path)
    node = load_file(path)
    spec = parse_document(node)
    if params:
        unknown = [k for k in params if k not in spec.parameters]
        if unknown:
            raise NetspecError([Diagnostic(
                "unknown-parameter", f"--param {k}: the network has no parameter {k!r}",
                None, hint=did_you_mean(k, spec.parameters) or "it declares no parameters")
                for k in unknown])
        merged = dict(spec.parameters)
        merged.update({k: float(v) for k, v in params.items()})
        spec = replace_params(spec, merged)
    resolved = resolve(spec, node, file)
    graph = build_graph(resolved)
    compiled = compile_network(resolved, graph)
    return Loaded(file, node, spec, resolved, graph, compiled)


def replace_params(spec, merged):
    """A copy of a frozen spec with its parameter table replaced."""
    return spec.model_copy(update={"parameters": merged})


__all__ = ["Loaded", "load"]
