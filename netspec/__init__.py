"""netspec: declarative neural-network controllers for legged robots.

The public API (docs/api.md): `load`, `loads`, `Network`, `NetworkError`, `Diagnostic`,
`Engine`, `CompiledNetwork`, `Trace`, `NeuronType`, `__version__`. Everything else is internal.

The package follows the pipeline (one stage per module, imports pointing one way):
  lang/     text -> source tree -> spec (pydantic) -> resolved `ir` network, graph checks
  ir.py     the plain frozen records between the halves
  neurons/  one file per neuron type; plugins through the `netspec.neurons` registry
  engine/   ir -> compiled arrays -> steps (numpy only)
  robot/    MuJoCo: scenes, binding, the closed-loop trial, switching, metrics, video, tune
  views/    render, lint, diff, info, plots
  pipeline.py (load, loads), run.py, tune.py, cli.py on top.
Names are exported lazily, so `import netspec.engine` loads numpy and the engine only.
"""

__version__ = "0.1.0"

_EXPORTS = {
    "load": ("netspec.pipeline", "load"),
    "loads": ("netspec.pipeline", "loads"),
    "Network": ("netspec.pipeline", "Network"),
    "NetworkError": ("netspec.diagnostics", "NetworkError"),
    "Diagnostic": ("netspec.diagnostics", "Diagnostic"),
    "Engine": ("netspec.engine", "Engine"),
    "CompiledNetwork": ("netspec.engine", "CompiledNetwork"),
    "Trace": ("netspec.engine", "Trace"),
    "NeuronType": ("netspec.neurons", "NeuronType"),
}

__all__ = sorted(_EXPORTS) + ["__version__"]


def __getattr__(name: str):
    if name in _EXPORTS:
        import importlib
        module, attr = _EXPORTS[name]
        value = getattr(importlib.import_module(module), attr)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'netspec' has no attribute {name!r}")


def __dir__():
    return __all__
