"""`netspec tune`: CMA-ES over the parameters a network marks `tunable`, scored by run metrics.

Contract: `tune(TuneRequest)` runs the search. It runs in a normalised box (each parameter's [min, max] mapped to [0, 1]),
starts from the network's current values, scores every candidate on several seeds with
`netspec.robot` trials (in parallel worker processes), and after each generation saves its state to
OUT/state.pkl and appends OUT/history.csv, so `--resume` continues where it stopped. The best
values found are written as a YAML overlay (OUT/overlay.yaml) for review; the network file is
never edited. Use the overlay with `netspec run FILE --overlay OUT/overlay.yaml`.

Objectives (higher is better; a fall costs 1 per seed):
  distance   travel the behaviour's way, minus twice the lateral deviation (walking)
  ball       ball_uphill_m on a ramp, else ball_displacement_m (rolling)
Seeds are combined by `--aggregate` min (default: the worst seed must be good) or mean.
"""

from __future__ import annotations

import csv
import math
import pickle
from dataclasses import dataclass
from multiprocessing import get_context
from pathlib import Path

import numpy as np

from . import extras
from .artifacts import atomic_write
from .diagnostics import Diagnostic, NetspecError, did_you_mean
from .robot.trial import RunConfig

OBJECTIVES = ("distance", "ball")


_TRIAL = RunConfig(behaviour="")  # scene and slope defaults come from the trial


@dataclass(frozen=True)
class TuneRequest:
    """Everything `netspec tune` is asked to do; the defaults are the command's defaults."""

    network: str
    behaviour: str
    out: str
    scene: str = _TRIAL.scene
    slope_deg: float = _TRIAL.slope_deg
    duration_s: float = 60.0  # shorter than a run's: every candidate runs once per seed
    seeds: tuple[int, ...] = (0, 1)
    params: tuple[str, ...] | None = None   # None: every tunable parameter
    objective: str | None = None            # None: ball for ball scenes, distance otherwise
    aggregate: str = "min"
    generations: int = 10
    popsize: int = 8
    sigma: float = 0.1
    workers: int = 2
    resume: bool = False


@dataclass(frozen=True)
class TuneJob:
    network: str
    names: tuple[str, ...]
    lo: tuple[float, ...]
    hi: tuple[float, ...]
    behaviour: str
    scene: str
    slope_deg: float
    duration_s: float
    seeds: tuple[int, ...]
    objective: str
    aggregate: str


def score(metrics: dict, objective: str, direction: int) -> float:
    penalty = 1.0 if metrics["fell"] else 0.0
    if objective == "distance":
        value = direction * metrics["distance_x_m"] - 2 * metrics["lateral_deviation_max_m"]
    else:
        on_ramp = metrics["ball_uphill_m"] is not None and metrics["slope_deg"] > 0
        value = metrics["ball_uphill_m"] if on_ramp else (metrics["ball_displacement_m"] or 0.0)
    return value - penalty


_WORKER: dict = {}


def _init(job: TuneJob) -> None:
    _WORKER["job"] = job


def _evaluate(u: list[float]) -> float:
    from .pipeline import load
    from .robot.trial import SimulationError, simulate_robot
    job: TuneJob = _WORKER["job"]
    params = {n: lo + min(1.0, max(0.0, x)) * (hi - lo)
              for n, lo, hi, x in zip(job.names, job.lo, job.hi, u)}
    loaded = load(job.network, params)
    direction = loaded.resolved.behaviour_direction.get(job.behaviour, 1)
    scores = []
    for seed in job.seeds:
        cfg = RunConfig(behaviour=job.behaviour, scene=job.scene, slope_deg=job.slope_deg,
                        duration_s=job.duration_s, seed=seed)
        try:
            m = simulate_robot(loaded, cfg).metrics
            scores.append(score(m, job.objective, direction))
        except SimulationError:
            scores.append(-10.0)
    return float(min(scores) if job.aggregate == "min" else np.mean(scores))


def plan(loaded, names: list[str] | None) -> tuple[list[str], list[float], list[float]]:
    """The tunable parameters to search (all, or the named subset) and their bounds."""
    tunable = {t.name: t for t in loaded.resolved.tunable}
    if not tunable:
        raise NetspecError([Diagnostic("nothing-tunable", f"{loaded.path} marks no parameter "
                                       "tunable", None, hint="add tunable: {NAME: {min, max}}")])
    chosen = names or list(tunable)
    bad = [n for n in chosen if n not in tunable]
    if bad:
        raise NetspecError([Diagnostic("unknown-parameter", f"--params: {n!r} is not tunable",
                                       None, hint=did_you_mean(n, tunable)) for n in bad])
    return chosen, [tunable[n].lo for n in chosen], [tunable[n].hi for n in chosen]


def tune(request: TuneRequest, log=print, progress=None) -> dict:
    """Check the request, run (or resume) the search, write the overlay; returns the best."""
    from .pipeline import load
    from .robot.trial import Controller, check_config
    extras.require("netspec tune", "cma", "mujoco")
    network = load(request.network)
    names, lo, hi = plan(network, list(request.params) if request.params else None)
    check_config(Controller.of(network), RunConfig(
        behaviour=request.behaviour, scene=request.scene, slope_deg=request.slope_deg,
        duration_s=request.duration_s))
    objective = request.objective or ("ball" if request.scene.startswith("ball")
                                      else "distance")
    job = TuneJob(request.network, tuple(names), tuple(lo), tuple(hi), request.behaviour,
                  request.scene, request.slope_deg, request.duration_s, tuple(request.seeds),
                  objective, request.aggregate)
    start = [network.parameters[n] for n in names]
    return run_tune(job, start, Path(request.out), request.generations, request.popsize,
                    request.sigma, request.workers, request.resume, log, progress)


def run_tune(job: TuneJob, start: list[float], out: Path, generations: int, popsize: int,
             sigma: float, workers: int, resume: bool, log=print, progress=None) -> dict:
    """`progress(candidates_done)` is called after every scored candidate, if given."""
    import cma
    out.mkdir(parents=True, exist_ok=True)
    state_file = out / "state.pkl"
    history = out / "history.csv"
    if resume:
        if not state_file.exists():
            raise NetspecError([Diagnostic("nothing-to-resume", f"--resume: no {state_file}",
                                           None)])
        with state_file.open("rb") as fh:
            saved = pickle.load(fh)
        if saved["job"] != job:
            raise NetspecError([Diagnostic("resume-mismatch", f"--resume: {state_file} was made "
                                           "with other settings (network, parameters, scene, "
                                           "seeds or objective)", None)])
        es, best = saved["es"], saved["best"]
    else:
        u0 = [(v - lo) / (hi - lo) for v, lo, hi in zip(start, job.lo, job.hi)]
        es = cma.CMAEvolutionStrategy(u0, sigma, {"bounds": [0, 1], "popsize": popsize,
                                                  "seed": 1, "verbose": -9})
        best = {"score": -math.inf, "u": u0}
        with history.open("w", newline="") as fh:
            csv.writer(fh).writerow(["generation", "candidate", "score", *job.names])
    done = 0
    ctx = get_context("spawn")
    with ctx.Pool(workers, initializer=_init, initargs=(job,)) as pool:
        for _ in range(generations):
            if es.stop():
                break
            candidates = es.ask()
            scores = []
            for s_ in pool.imap(_evaluate, [list(map(float, c)) for c in candidates]):
                scores.append(s_)
                done += 1
                if progress is not None:
                    progress(done)
            es.tell(candidates, [-s for s in scores])  # cma minimises
            gen = es.countiter
            with history.open("a", newline="") as fh:
                w = csv.writer(fh)
                for i, (c, s) in enumerate(zip(candidates, scores)):
                    w.writerow([gen, i, f"{s:.6g}", *(f"{_real(job, k, x):.6g}"
                                                       for k, x in enumerate(c))])
            k = int(np.argmax(scores))
            if scores[k] > best["score"]:
                best = {"score": float(scores[k]), "u": list(map(float, candidates[k]))}
            atomic_write(state_file, lambda fh: pickle.dump({"job": job, "es": es,
                                                             "best": best}, fh), mode="wb")
            log(f"generation {gen}: best {max(scores):.4f}, best so far {best['score']:.4f}")
    values = {n: _real(job, k, x) for k, (n, x) in enumerate(zip(job.names, best["u"]))}
    _write_overlay(out / "overlay.yaml", job, values, best["score"], es.countiter)
    return {"score": best["score"], "parameters": values, "generations": es.countiter}


def _real(job: TuneJob, k: int, u: float) -> float:
    return job.lo[k] + min(1.0, max(0.0, float(u))) * (job.hi[k] - job.lo[k])


def _write_overlay(path: Path, job: TuneJob, values: dict, best: float, gens: int) -> None:
    lines = [
        "# Parameter overlay written by `netspec tune`: review it, then use it with",
        f"#   netspec run {job.network} --overlay {path}",
        f"# objective {job.objective} ({job.aggregate} over seeds {list(job.seeds)}) on "
        f"{job.behaviour}, scene {job.scene}"
        + (f" {job.slope_deg:g} deg" if job.scene.endswith("slope") else "")
        + f", {job.duration_s:g} s; best score {best:.4f} after {gens} generations",
        "netspec: 1",
        f"overlay_of: {job.network}",
        "parameters:",
    ]
    lines += [f"  {n}: {v:.6g}" for n, v in values.items()]
    atomic_write(path, lambda fh: fh.write("\n".join(lines) + "\n"))
