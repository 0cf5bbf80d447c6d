"""Layering: the folder rules hold on direct *and* transitive imports, and the engine can be
stepped with numpy alone."""

import ast
import json
import subprocess
import sys
from pathlib import Path

import pytest

PKG = Path(__file__).resolve().parent.parent / "netspec"

# what each part of the package may import from netspec (besides itself), directly or not
ALLOWED = {
    "diagnostics": set(),
    "extras": {"diagnostics"},
    "shipped": set(),
    "expr": set(),
    "ir": {"expr", "diagnostics"},
    "neurons": {"ir", "expr", "diagnostics"},
    "lang": {"neurons", "ir", "expr", "diagnostics", "shipped"},
    "engine": {"neurons", "ir", "expr", "diagnostics"},
    "robot": {"engine", "neurons", "ir", "expr", "diagnostics", "extras"},
    "artifacts": {"__init__", "diagnostics"},
    "pipeline": {"lang", "engine", "neurons", "ir", "expr", "diagnostics", "shipped"},
    "views": {"extras", "shipped", "pipeline", "lang", "engine", "robot", "neurons", "ir", "expr", "diagnostics",
              "artifacts", "__init__"},
    "tune": {"extras", "shipped", "pipeline", "lang", "engine", "robot", "neurons", "ir", "expr", "diagnostics",
             "artifacts", "__init__"},
    "simulate": {"extras", "shipped", "pipeline", "lang", "engine", "views", "robot", "neurons",
                 "ir", "expr", "diagnostics", "artifacts", "__init__"},
    "experiments": {"extras", "shipped", "pipeline", "lang", "engine", "robot", "neurons",
                    "ir", "expr", "diagnostics", "artifacts", "__init__"},
    "run": {"extras", "shipped", "pipeline", "lang", "engine", "robot", "views", "neurons", "ir", "expr", "diagnostics",
            "artifacts", "__init__"},
}
# third-party libraries a part may never load, directly or through anything it imports
FORBIDDEN = {
    "engine": {"yaml", "pydantic", "networkx", "mujoco", "matplotlib", "graphviz"},
    "neurons": {"yaml", "pydantic", "networkx", "mujoco", "matplotlib", "graphviz"},
    "ir": {"yaml", "pydantic", "networkx", "numpy", "mujoco", "matplotlib", "graphviz"},
    "lang": {"mujoco", "matplotlib", "graphviz"},
    "robot": {"yaml", "pydantic", "matplotlib", "graphviz"},
    "pipeline": {"mujoco", "matplotlib", "graphviz"},
}


def part_of(module: str) -> str:
    """'netspec.lang.spec' -> 'lang'; 'netspec' -> '__init__'."""
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else "__init__"


def modules() -> dict[str, Path]:
    out = {}
    for path in PKG.rglob("*.py"):
        rel = path.relative_to(PKG.parent).with_suffix("")
        name = ".".join(rel.parts)
        out[name.removesuffix(".__init__")] = path
    return out


MODULES = modules()


def direct_imports(module: str) -> set[str]:
    """Every module `module` imports, anywhere in its body (late imports count)."""
    path = MODULES[module]
    package = module if path.name == "__init__.py" else module.rpartition(".")[0]
    found = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = base[:len(base) - node.level + 1]
                target = ".".join(base + ([node.module] if node.module else []))
                found.add(target)
                for alias in node.names:  # `from . import neurons` names a module
                    if f"{target}.{alias.name}" in MODULES:
                        found.add(f"{target}.{alias.name}")
            elif node.module:
                found.add(node.module)
        elif isinstance(node, ast.Import):
            found.update(a.name for a in node.names)
    return found


def closure(module: str) -> set[str]:
    """Everything `module` loads, following netspec modules transitively (a package's
    `__init__` counts as loaded by its submodules)."""
    seen, todo = set(), [module]
    while todo:
        m = todo.pop()
        for target in direct_imports(m):
            candidates = [target]
            parts = target.split(".")
            candidates += [".".join(parts[:i]) for i in range(1, len(parts))]
            for c in candidates:
                if c not in seen:
                    seen.add(c)
                    if c in MODULES and c.startswith("netspec"):
                        todo.append(c)
    return seen


@pytest.mark.parametrize("module", sorted(m for m in MODULES if m.count(".") >= 1))
def test_folder_rules_hold_transitively(module):
    """No module reaches (through any chain of imports) a part its folder may not use."""
    part = part_of(module)
    if part in ("cli", "__main__"):
        return  # the command line sits on top of everything
    loaded = closure(module)
    internal = {part_of(m) for m in loaded if m.startswith("netspec.") or m == "netspec"}
    internal -= {part}
    allowed = ALLOWED[part] | {"__init__"}
    assert internal <= allowed, f"{module} reaches {sorted(internal - allowed)}"
    third = {m.split(".")[0] for m in loaded if not m.startswith("netspec")}
    bad = third & FORBIDDEN.get(part, set())
    assert not bad, f"{module} loads {sorted(bad)}"


def test_every_part_has_a_rule():
    parts = {part_of(m) for m in MODULES} - {"__init__", "cli", "__main__"}
    assert parts == set(ALLOWED)


def test_the_engine_steps_with_numpy_alone():
    """In a fresh interpreter, importing and stepping the engine loads none of the front end."""
    code = """
import sys
import netspec.engine, netspec.ir
from netspec.engine import Engine, CompiledNetwork
heavy = ("yaml", "pydantic", "networkx", "mujoco", "matplotlib", "graphviz")
print(sorted(m for m in heavy if m in sys.modules))
"""
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         cwd=PKG.parent)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "[]", out.stdout


def test_a_saved_compiled_network_steps_without_the_front_end(tmp_path, root):
    """Compiled on one machine (to_npz), stepped on another where only numpy is importable;
    the same trace bit for bit, also for per-copy parameters."""
    import netspec
    net = netspec.load(root / "networks" / "dung_beetle.yaml").compile()
    net.to_npz(tmp_path / "beetle.npz")
    trace = netspec.Engine(net, batch=2, params={"MI": [0.03, 0.1]}).run(
        50, behaviour="forward_walking")
    expected = trace["FL_BC"][-1].tolist()
    code = f"""
import json, sys
class Block:  # make the front end unimportable
    def find_spec(self, name, path=None, target=None):
        if name.split(".")[0] in ("yaml", "pydantic", "networkx"):
            raise ImportError("blocked: " + name)
sys.meta_path.insert(0, Block())
from netspec.engine import CompiledNetwork, Engine
net = CompiledNetwork.from_npz({str(tmp_path / 'beetle.npz')!r})
trace = Engine(net, batch=2, params={{"MI": [0.03, 0.1]}}).run(50, behaviour="forward_walking")
print(json.dumps(trace["FL_BC"][-1].tolist()))
"""
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         cwd=PKG.parent)
    assert out.returncode == 0, out.stderr
    assert json.loads(out.stdout) == expected


def test_check_does_not_import_heavy_libraries():
    code = ("import sys; from netspec.cli import main; main(['check', 'networks/so2_oscillator.yaml']);"
            "print(sorted(m for m in ('mujoco','matplotlib','graphviz') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         cwd=PKG.parent)
    assert out.stdout.strip().endswith("[]"), out.stdout + out.stderr
