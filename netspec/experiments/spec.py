"""The experiment file: a network, a grid of trial settings, and expectations on the results.

Contract: `load_experiment(path)` returns a frozen `Experiment` (the validated `ExperimentSpec`,
the resolved network file, the overlay files, the trial list) or raises `NetworkError` with
every problem located (the same loader and error mapping as network files). The grid's cross
product is the trial list, in a fixed order. `network:` is relative to the experiment file, or
a packaged network's name.

    netspec-experiment: 1
    network: ../networks/dung_beetle.yaml
    duration_s: 20
    grid: {behaviour: [forward_walking], scene: [flat], slope_deg: [0], seed: [0, 1, 2]}
    expect:
      - {metric: success, fraction_at_least: 1.0}
      - {metric: distance_x_m, min_at_least: 0.1}
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass
from pathlib import Path
from typing import Literal

from pydantic import ConfigDict, Field, model_validator
from pydantic_core import PydanticCustomError

from .. import shipped
from ..diagnostics import Diagnostic, NetworkError
from ..lang.parse import validate
from ..lang.source import load_file
from ..lang.spec import _Model

FORMAT = 1
BOUNDS = ("fraction_at_least", "fraction_at_most", "min_at_least", "max_at_most",
          "mean_at_least", "mean_at_most")
MAX_TRIALS = 100_000


class Grid(_Model):
    behaviour: list[str] = Field(min_length=1, description="behaviours of the network")
    scene: list[Literal["flat", "slope", "ball_flat", "ball_slope"]] = Field(
        ["flat"], min_length=1, description="scenes (docs/running.md)")
    slope_deg: list[float] = Field([0.0], min_length=1, description="ramp angles, 0-30")
    seed: list[int] = Field([0], min_length=1, description=(
        "seeds: each draws the start, the physics and sensor noise (docs/running.md)"))
    parameters: dict[str, list[float]] = Field(default_factory=dict, description=(
        "network parameters to sweep: NAME: [values] (each value a grid dimension)"))

    @model_validator(mode="after")
    def _ranges(self) -> Grid:
        if any(not 0 <= a <= 30 for a in self.slope_deg):
            raise PydanticCustomError("bad-value", "slope_deg values must be in [0, 30]")
        if any(not 0 <= k < 2**32 for k in self.seed):
            raise PydanticCustomError("bad-value", "seeds must be whole numbers >= 0")
        return self


class Expectation(_Model):
    """A bound on one metric in every grid cell it applies to (`where` narrows them)."""

    model_config = ConfigDict(extra="forbid", frozen=True, populate_by_name=True,
                              validate_default=True, allow_inf_nan=False)  # a bound is a number

    metric: str = Field(description="a metrics.json key; nested ones dotted "
                        "(leg_on_ball_fraction.HL)")
    fraction_at_least: float | None = Field(None, description="boolean metric: the fraction "
                                            "of trials where it is true")
    fraction_at_most: float | None = None
    min_at_least: float | None = Field(None, description="the smallest value over the cell")
    max_at_most: float | None = Field(None, description="the largest value over the cell")
    mean_at_least: float | None = None
    mean_at_most: float | None = None
    where: dict[str, str | float | int] = Field(default_factory=dict, description=(
        "only the cells with these grid values (e.g. {slope_deg: 15})"))
    paper: str | None = Field(None, description="the paper's value, for the report")

    @model_validator(mode="after")
    def _one_bound(self) -> Expectation:
        given = [b for b in BOUNDS if getattr(self, b) is not None]
        if len(given) != 1:
            raise PydanticCustomError("bad-value", "an expectation needs exactly one of "
                                      + ", ".join(BOUNDS))
        return self

    @property
    def bound(self) -> tuple[str, float]:
        name = next(b for b in BOUNDS if getattr(self, b) is not None)
        return name, float(getattr(self, name))

    def label(self) -> str:
        name, value = self.bound
        where = "".join(f" {k}={v}" for k, v in self.where.items())
        return f"{self.metric} {name.replace('_', ' ')} {value:g}{where}"


QUANTITIES = ("period", "amplitude", "mean", "min", "max", "rise_steps", "fall_steps")


class Measure(_Model):
    """A number taken from one neuron's trace of a network-only trial."""

    neuron: str = Field(description="a neuron of the network (dotted inside instances)")
    quantity: Literal[QUANTITIES] = Field(description=(
        "period (steps between upward crossings of the trace's mid level, interpolated), "
        "amplitude ((max - min) / 2), mean, min, max, rise_steps / fall_steps (median length "
        "of its rising / falling runs: a sawtooth's ramps)"))
    from_step: int = Field(0, ge=0, description="ignore the steps before this one (start-up)")
    name: str | None = Field(None, alias="as", description="the metric's name (default "
                             "NEURON.QUANTITY)")

    @property
    def metric(self) -> str:
        return self.name or f"{self.neuron}.{self.quantity}"


class Simulate(_Model):
    """Network-only trials (no physics): step the network and measure its traces."""

    steps: int = Field(ge=1, le=1_000_000, description="network steps per trial")
    measure: list[Measure] = Field(min_length=1)


class ExperimentSpec(_Model):
    model_config = ConfigDict(extra="forbid", frozen=True, populate_by_name=True)

    version: Literal[1] = Field(alias="netspec-experiment", description="format version")
    name: str | None = Field(None, description="defaults to the file's name")
    description: str | None = None
    network: str = Field(description="a network file (relative to this file) or a packaged "
                         "network's name")
    overlays: list[str] = Field(default_factory=list, description="parameter overlays "
                                "(netspec tune), applied in order")
    duration_s: float | None = Field(None, gt=0, le=3600, description="closed-loop time of "
                                     "each trial (MuJoCo)")
    simulate: Simulate | None = Field(None, description="instead of duration_s: network-only "
                                      "trials, measured on their traces")
    switches: bool = Field(True, description="false: the network's switches are ignored (the "
                           "start behaviour throughout; netspec run --no-switches)")
    nominal: bool = Field(False, description="true: no seeded perturbation (netspec run "
                          "--nominal); seeds then change nothing")
    grid: Grid
    expect: list[Expectation] = Field(default_factory=list)
    report: list[str] = Field(default_factory=list, max_length=12, description=(
        "metrics tabulated per grid cell in the report (mean, min .. max), beside the "
        "expectations"))

    @model_validator(mode="after")
    def _kind(self) -> ExperimentSpec:
        if (self.duration_s is None) == (self.simulate is None):
            raise PydanticCustomError("bad-value", "an experiment needs exactly one of "
                                      "'duration_s' (robot trials) or 'simulate' (network "
                                      "only)")
        return self


@dataclass(frozen=True)
class Trial:
    behaviour: str
    scene: str
    slope_deg: float
    seed: int
    params: tuple[tuple[str, float], ...] = ()  # swept network parameters, by name

    @classmethod
    def of(cls, fields: dict) -> Trial:
        """From its JSON form (a record's `trial`)."""
        return cls(fields["behaviour"], fields["scene"], float(fields["slope_deg"]),
                   int(fields["seed"]), tuple((k, float(v)) for k, v in fields.get("params",
                                                                                ())))

    @property
    def key(self) -> str:
        extra = "".join(f"|{k}={v:g}" for k, v in self.params)
        return f"{self.behaviour}|{self.scene}|{self.slope_deg:g}|{self.seed}{extra}"

    @property
    def cell(self) -> tuple:
        return (self.behaviour, self.scene, self.slope_deg, self.params)


@dataclass(frozen=True)
class Experiment:
    path: str
    name: str
    spec: ExperimentSpec
    network: str            # the network file
    overlays: tuple[str, ...]
    trials: tuple[Trial, ...]
    node: object = None     # the file's source tree, to point at its lines later


def _find(base: Path, written: str, what: str, span) -> str:
    p = base / written
    if p.is_file():
        return str(p)
    packaged = shipped.network_path(written)
    if what == "network" and packaged is not None:
        return str(packaged)
    raise NetworkError([Diagnostic("file-not-found", f"{what} {written!r}: no such file", span)])


def load_experiment(path: str | Path) -> Experiment:
    node = load_file(path)
    spec = validate(node, ExperimentSpec)
    base = Path(path).parent
    network = _find(base, spec.network, "network", node.at(("network",))[0])
    overlays = tuple(_find(base, o, "overlay", node.at(("overlays", i))[0])
                     for i, o in enumerate(spec.overlays))
    g = spec.grid
    count = len(g.behaviour) * len(g.scene) * len(g.slope_deg) * len(g.seed)
    for values in g.parameters.values():
        count *= max(1, len(values))
    if count > MAX_TRIALS:
        raise NetworkError([Diagnostic("too-large", f"the grid makes {count} trials (limit "
                                       f"{MAX_TRIALS})", node.at(("grid",))[0])])
    names = sorted(g.parameters)
    sweeps = [tuple(zip(names, combo)) for combo in
              itertools.product(*(g.parameters[n] for n in names))]
    network_only = spec.simulate is not None
    # scenes without a ramp ignore the slope (and network-only trials the scene): one trial
    # per seed there, at 0
    trials = tuple(dict.fromkeys(
        Trial(b, "none" if network_only else s,
              float(a) if s in ("slope", "ball_slope") and not network_only else 0.0, int(k),
              tuple((n, float(v)) for n, v in p))
        for b, s, a, k, p in itertools.product(g.behaviour, g.scene, g.slope_deg, g.seed,
                                               sweeps)))
    return Experiment(str(path), spec.name or Path(path).stem, spec, network, overlays,
                      trials, node)


def experiment_schema() -> dict:
    """The JSON Schema of experiment files, for editors."""
    schema = ExperimentSpec.model_json_schema(by_alias=True)
    from ..lang.spec import _no_nulls
    _no_nulls(schema)
    return {"$schema": "https://json-schema.org/draft/2020-12/schema",
            "$id": "urn:netspec:schema:experiment-1", **schema}
