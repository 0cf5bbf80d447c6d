"""Layering and registries: imports point forward only; every neuron type has a kernel."""

import ast
import subprocess
import sys
from pathlib import Path

from netspec import engine, spec
from netspec.compile import GROUPS
from netspec.resolve import PRIMITIVE_TYPES

PKG = Path(__file__).resolve().parent.parent / "netspec"
ORDER = ["diagnostics", "source", "expr", "spec", "resolve", "graph", "compile", "engine",
         "outputs", "plots", "load", "render", "lint", "diff", "scenes", "adapter", "sim",
         "runplots", "runio", "tune", "cli"]
FORBIDDEN = {
    "spec": {"numpy", "networkx"},
    "resolve": {"numpy", "networkx"},
    "engine": {"yaml", "pydantic", "networkx"},
    "compile": {"yaml", "pydantic"},
}


def imports(module: str) -> set[str]:
    tree = ast.parse((PKG / f"{module}.py").read_text())
    found = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            if node.level:
                found.add(("." + (node.module or "")).split(".")[1] or "__init__")
            elif node.module:
                found.add(node.module.split(".")[0])
        elif isinstance(node, ast.Import):
            found.update(a.name.split(".")[0] for a in node.names)
    return found


def test_every_module_is_in_the_layer_order():
    present = {p.stem for p in PKG.glob("*.py")} - {"__init__"}
    assert present == set(ORDER)


def test_imports_point_forward_only():
    for i, module in enumerate(ORDER):
        internal = imports(module) & set(ORDER)
        later = {m for m in internal if ORDER.index(m) > i}
        assert not later, f"{module} imports later stage(s) {later}"
        assert not (imports(module) & FORBIDDEN.get(module, set()))


def test_check_does_not_import_heavy_libraries():
    code = ("import sys; from netspec.cli import main; main(['check', 'networks/so2_oscillator.yaml']);"
            "print(sorted(m for m in ('mujoco','matplotlib','graphviz') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         cwd=PKG.parent)
    assert out.stdout.strip().endswith("[]"), out.stdout + out.stderr


def test_neuron_type_registry_is_complete():
    """Each spec type is primitive (has an engine kernel) or expands to primitives."""
    compound = {"vrn"}
    assert set(spec.NEURON_TYPES) == set(PRIMITIVE_TYPES) | compound
    assert set(engine.KERNELS) == set(GROUPS)
    for t in PRIMITIVE_TYPES:
        assert t in GROUPS
