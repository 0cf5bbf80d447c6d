"""The machine half: a compiled network and the engine that steps it (numpy only).

`compile_network(resolved)` lays an `ir.ResolvedNetwork` out as a frozen `CompiledNetwork`;
`Engine` steps it, singly or batched, and `Engine.run` returns a `Trace`. Nothing here imports
yaml, pydantic, networkx, mujoco or matplotlib: `import netspec.engine` on a robot's own
computer needs numpy alone (and the network compiled elsewhere, or from an `ir` record).
"""

from .compile import CompiledNetwork, Dependent, Group, compile_network
from .engine import Engine
from .trace import Trace

__all__ = ["CompiledNetwork", "Dependent", "Engine", "Group", "Trace", "compile_network"]
