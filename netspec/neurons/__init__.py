"""Neuron types: the extension point. One file per type; third-party types are plugins.

Contract:
  * a type is a subclass of `NeuronType` with a `name` (its YAML tag). A stateless type needs
    only `forward(a, out)`: `out = f(a)` elementwise, for arrays of any shape ((N,) for one
    network, (N, B) for a batch). Everything else has a default (see `NeuronType`);
  * `fields` declares the type's own YAML keys beyond the common `id`, `type`, `bias`, `init`,
    `role` and `doc`; the language stage turns them into the closed schema;
  * built-in types register themselves when this package is imported (every module in this
    folder is a type); third-party types are found through the entry-point group
    `netspec.neuron_types` (name = type tag, value = "module:Class") the first time the
    registry is read (`get`, `names`, `types`); netspec declares its own `sigmoid` and
    `leaky_tanh` there too, the way a plugin does;
  * this package imports numpy and the standard library only (never yaml, pydantic, networkx):
    the engine steps compiled networks with it on a robot's own computer.

The engine talks to a type through a `Kernel` built once per group of neurons of that type
(`NeuronType.kernel`); the default kernel of a stateless type calls `forward` in place.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from functools import partial
from importlib import metadata
from typing import Any, ClassVar, Literal

import numpy as np

from ..ir import Value

ENTRY_POINT_GROUP = "netspec.neuron_types"


class _Required:
    def __repr__(self) -> str:
        return "REQUIRED"


REQUIRED: Any = _Required()


@dataclass(frozen=True)
class Field:
    """One YAML key of a neuron type.

    kind "number": a number or an expression (default: a number, None for "optional, no
    value", or REQUIRED); "pair": `[lo, hi]` of two expressions stored under `parts`, optional;
    "choice": one of `choices` (default: the string chosen when the key is absent).
    """

    name: str
    default: Any = REQUIRED
    description: str = ""
    kind: Literal["number", "pair", "choice"] = "number"
    choices: tuple[str, ...] = ()
    parts: tuple[str, ...] = ()
    ordered: bool = False  # pair: the first value may not exceed the second


Params = Mapping[str, Any]  # field name (or pair part) -> float, or str for a choice


@dataclass(frozen=True)
class GroupSpec:
    """What the engine tells a type's kernel about one contiguous group of its neurons."""

    variant: str
    params: Mapping[str, np.ndarray]  # each (n,), or (n, B) when parameters differ per copy
    init: np.ndarray                  # (n,) or (n, B)
    dt: float                         # 1 / rate_hz, seconds per network step
    batch: int | None
    dtype: np.dtype
    lowered: bool                     # the engine's fast path (a kernel may ask for input rows)


StepFn = Callable[[], None]


class Kernel:
    """Steps one group of neurons inside the engine (the engine's side of a type).

    Every step the engine computes each neuron's activation a = sum_j w_ij o_j + b_i + x_i
    into the group's rows, then calls, in this order over all groups: the `before_clip`
    closures, one fused `np.clip` over every group that declares `clip` bounds, and the
    `after_clip` closures. The closures are built once per buffer frame and bound to views:
    `act` (the activations), `out` (the output rows; the same rows as `act` unless
    `input_rows`), `bias` (a writable view of the bias entries of the output rows, in the
    single-instance fast path only, else None) and `clock()` (the number of the step being
    computed). With `input_rows`, incoming synapses feed separate activation rows and each
    output row keeps `self_weight` times its previous value (plus its bias): a type can then
    run as a recurrence inside the matrix product (the sawtooth's ramp does).
    """

    input_rows: bool = False
    self_weight: float = 0.0
    clip: tuple[np.ndarray, np.ndarray] | None = None

    def reset(self, out: np.ndarray, bias: np.ndarray | None) -> None:
        """Back to t = 0; `out` already holds the initial outputs."""

    def before_clip(self, act, out, bias, clock) -> StepFn | None:
        return None

    def after_clip(self, act, out, bias, clock) -> StepFn | None:
        return None


class ForwardKernel(Kernel):
    """The kernel of a stateless type: `forward(a, a)` in place."""

    def __init__(self, forward: Callable[[np.ndarray, np.ndarray], None]):
        self.forward = forward

    def before_clip(self, act, out, bias, clock) -> StepFn:
        return partial(self.forward, act, act)


class UfuncKernel(Kernel):
    """The kernel of a type whose f is one numpy ufunc (tanh): no Python frame per step."""

    def __init__(self, ufunc: np.ufunc):
        self.ufunc = ufunc

    def before_clip(self, act, out, bias, clock) -> StepFn:
        return partial(self.ufunc, act, act)


@dataclass(frozen=True)
class Expansion:
    """A compound neuron (e.g. `vrn`) as primitive neurons, synapses and ports.

    Names are local to the compound neuron: "" is the neuron itself (its output), other names
    are joined as `ID.name`. Neurons: (local name, type, bias, params). Synapses: (pre, post,
    weight). `targets` are the local names synapses may go to.
    """

    neurons: tuple[tuple[str, str, Value, Params], ...]
    synapses: tuple[tuple[str, str, Value], ...]
    targets: tuple[str, ...]


class NeuronType:
    """Base class of neuron types. Subclass it, set `name`, implement `forward`.

    Optional, with defaults: `fields`, `description`, `shape` (the diagram node), `validate`,
    `variant`, `steady`, `reference_state`/`reference_step` (the scalar rule the tests compare
    the kernel against), `kernel` (stateful types), `lint`, `expand` (compound types).
    """

    name: ClassVar[str] = ""
    description: ClassVar[str] = ""
    fields: ClassVar[tuple[Field, ...]] = ()
    shape: ClassVar[str] = "ellipse"
    compound: ClassVar[bool] = False

    def layout_rank(self, variant: str) -> int:
        """Where this type's groups sit in the compiled arrays (engine-internal order)."""
        return 50

    # --- the one required hook of a stateless type -------------------------------------------
    def forward(self, a: np.ndarray, out: np.ndarray) -> None:
        """out = f(a), elementwise; `out` may be `a` itself."""
        raise NotImplementedError(f"neuron type {self.name!r} defines no forward(a, out)")

    # --- checks and facts ----------------------------------------------------------------------
    def validate(self, params: Params, init: float, dt: float) -> list[tuple[str, str]]:
        """Problems with one neuron's evaluated fields: (field, message) pairs."""
        return []

    def variant(self, params: Params) -> str:
        """Neurons of one type with different variants are stepped as separate groups."""
        return ""

    def steady(self, a: np.ndarray, params: Mapping[str, np.ndarray]) -> np.ndarray:
        """The output under a constant activation `a`, from rest (lint's oscillation check)."""
        out = np.empty_like(a, dtype=float)
        self.forward(np.asarray(a, dtype=float), out)
        return out

    stateless: ClassVar[bool] = True  # the output depends on the current activation alone

    def lint(self, params: Params, activation: np.ndarray | None, dt: float
             ) -> tuple[str, str, str | None] | None:
        """A warning about one neuron as (code, message, hint), or None. `activation` is the
        neuron's activation over a run of the default behaviour (None when the network cannot
        run alone, e.g. a module file with open input ports)."""
        return None

    # --- the scalar reference (tests) ----------------------------------------------------------
    def reference_state(self, params: Params, init: float, dt: float) -> dict:
        return {}

    def reference_step(self, a: float, state: dict, params: Params, dt: float) -> float:
        """One neuron, one step, in plain Python floats where possible."""
        x = np.array([a], dtype=float)
        out = np.empty(1)
        self.forward(x, out)
        return float(out[0])

    # --- the engine's kernel -------------------------------------------------------------------
    def kernel(self, group: GroupSpec) -> Kernel:
        return ForwardKernel(self.forward)

    # --- compound types ------------------------------------------------------------------------
    def expand(self, values: Mapping[str, Value], bias: Value) -> Expansion:
        raise NotImplementedError(f"neuron type {self.name!r} is not compound")


_REGISTRY: dict[str, NeuronType] = {}
_ORIGIN: dict[str, str] = {}
_PLUGINS_LOADED = False
_PLUGIN_ERRORS: list[str] = []


def register(cls: type[NeuronType], origin: str = "netspec") -> type[NeuronType]:
    """Add a type (usable as a class decorator). A second type with the same name is an error."""
    if not (isinstance(cls, type) and issubclass(cls, NeuronType)):
        raise TypeError(f"{cls!r} is not a NeuronType subclass")
    name = cls.name
    if not name or not name.isidentifier():
        raise ValueError(f"neuron type {cls.__name__} needs a `name` that is an identifier")
    if name in _REGISTRY:
        if type(_REGISTRY[name]) is cls:
            return cls  # netspec's own entry points name types it has registered already
        raise ValueError(f"neuron type {name!r} is registered twice ({_ORIGIN[name]} and "
                         f"{origin})")
    if not cls.compound and cls.forward is NeuronType.forward and \
            cls.kernel is NeuronType.kernel:
        raise TypeError(f"neuron type {name!r} defines neither forward() nor kernel()")
    _REGISTRY[name] = cls()
    _ORIGIN[name] = origin
    return cls


def _load_plugins() -> None:
    global _PLUGINS_LOADED
    if _PLUGINS_LOADED:
        return
    _PLUGINS_LOADED = True
    for ep in sorted(metadata.entry_points(group=ENTRY_POINT_GROUP), key=lambda e: e.name):
        try:
            module, _, attr = ep.value.partition(":")
            cls = getattr(importlib.import_module(module), attr)
            if getattr(cls, "name", None) != ep.name:
                raise ValueError(f"its class has name = {getattr(cls, 'name', None)!r}")
            register(cls, origin=f"plugin {ep.value}")
        except Exception as exc:  # a broken plugin must not break netspec: it is reported
            _PLUGIN_ERRORS.append(f"neuron type plugin {ep.name!r} ({ep.value}): {exc}")


def types() -> Mapping[str, NeuronType]:
    """Every registered type, built-ins first, then plugins (name -> instance)."""
    _load_plugins()
    return dict(_REGISTRY)


def names() -> tuple[str, ...]:
    return tuple(types())


def get(name: str) -> NeuronType:
    """The type registered under `name` (KeyError if none)."""
    _load_plugins()
    return _REGISTRY[name]


def builtin_names() -> tuple[str, ...]:
    """The types netspec itself ships (the rest come from plugins)."""
    return tuple(n for n, origin in _ORIGIN.items() if origin == "netspec")


def plugin_errors() -> tuple[str, ...]:
    """Plugins that failed to load, as messages (shown by `netspec check`)."""
    _load_plugins()
    return tuple(_PLUGIN_ERRORS)


def _register_builtins() -> None:
    """Import every module of this package: each built-in type's file registers its class, so
    a new built-in type is one new file (and its test)."""
    import pkgutil
    for info in sorted(pkgutil.iter_modules(__path__), key=lambda m: _BUILTIN_ORDER.get(
            m.name, len(_BUILTIN_ORDER))):
        if not info.name.startswith("_"):
            importlib.import_module(f"{__name__}.{info.name}")


# the order the docs list them in (and `netspec info` counts them in); others follow
_BUILTIN_ORDER = {name: k for k, name in enumerate(
    ["linear", "tanh", "sigmoid", "leaky_tanh", "threshold_sawtooth", "vrn"])}
_register_builtins()
