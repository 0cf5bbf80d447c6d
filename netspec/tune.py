"""`netspec tune`: CMA-ES over the parameters a network marks `tunable`, scored by run metrics.

Contract: `tune(TuneRequest)` runs the search in a normalised box (each parameter's [min, max]
mapped to [0, 1]), from the network's current values, scoring every candidate on several seeds
with `netspec.robot` trials in worker processes. After each generation it writes, atomically
and together, OUT/search.json (the settings and every generation's candidates, scores and
errors: plain JSON, never a pickle) and OUT/history.csv (the same, as a table). `--resume`
rebuilds the search by replaying search.json into a fresh CMA-ES with the same seed (the
strategy is deterministic, so the replay reproduces its state exactly) and continues up to
`--generations` in total; a kill at any moment loses at most the generation under way, and the
resumed search equals an uninterrupted one. A candidate whose trial fails (an invalid value, an
unstable simulation, anything) scores FAILED_SCORE with its error recorded; it never stalls the
pool. A used OUT is refused unless `--resume` (or `--force`, which starts over). The best values
go to OUT/overlay.yaml for review; the network file is never edited. Use the overlay with
`netspec run FILE --overlay OUT/overlay.yaml`.

Objectives (higher is better; a fall costs 1 per seed):
  distance   travel the behaviour's way, minus twice the lateral deviation (walking)
  ball       ball_uphill_m on a ramp, else ball_displacement_m (rolling)
  NAME       an objective the network declares (`objectives: {NAME: expression}`)
  EXPR       an expression of run metrics, e.g. "ball_uphill_m - fell"
An expression is data, not code (`netspec.expr`): its names are the metrics of metrics.json,
nested ones dotted (`leg_on_ball_fraction.HL`), booleans 0/1, checked against a short trial of the
start values before the search; a metric that is null in a trial fails that candidate.
Seeds are combined by `--aggregate` min (default: the worst seed must be good) or mean.
"""

from __future__ import annotations

import csv
import io
import json
import math
from dataclasses import asdict, dataclass
from multiprocessing import get_context
from pathlib import Path

import numpy as np

from . import extras
from .artifacts import atomic_write
from .diagnostics import Diagnostic, NetspecError, did_you_mean
from .robot.trial import RunConfig

OBJECTIVES = ("distance", "ball")  # built in; anything else is declared or an expression
FAILED_SCORE = -10.0  # a candidate whose trial could not run (also an unstable simulation)


_TRIAL = RunConfig(behaviour="")  # scene and slope defaults come from the trial


@dataclass(frozen=True)
class TuneRequest:
    """Everything `netspec tune` is asked to do; the defaults are the command's defaults."""

    network: str
    behaviour: str
    out: str
    scene: str = _TRIAL.scene
    slope_deg: float = _TRIAL.slope_deg
    also_slopes: tuple[float, ...] = ()    # more ramp angles scored per candidate and seed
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
    force: bool = False                     # start over in a used OUT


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
    objective_expr: str | None = None  # the expression text, when not a built-in
    also_slopes: tuple[float, ...] = ()
    # the network file's text when the search started: every candidate is built from it, so
    # editing the file during a search cannot change the search (a resume then is refused)
    network_text: str = ""


def score(metrics: dict, objective: str, direction: int, expression: str | None = None
          ) -> float:
    if expression is not None:
        return _expression_score(metrics, expression)
    penalty = 1.0 if metrics["fell"] else 0.0
    if objective == "distance":
        value = direction * metrics["distance_x_m"] - 2 * metrics["lateral_deviation_max_m"]
    else:
        on_ramp = metrics["ball_uphill_m"] is not None and metrics["slope_deg"] > 0
        value = metrics["ball_uphill_m"] if on_ramp else (metrics["ball_displacement_m"] or 0.0)
    return value - penalty


def _expression_score(metrics: dict, expression: str) -> float:
    from . import expr
    from .robot.metrics import flat
    ir = expr.parse(expression)
    env = {k: (float(v) if v is not None else None) for k, v in flat(metrics).items()}
    undefined = sorted(n for n in expr.free_params(ir) if env.get(n, 0.0) is None)
    if undefined:
        raise ValueError(f"objective: metric {undefined[0]!r} is null in this trial")
    value = expr.evaluate(ir, env)
    if not math.isfinite(value):
        raise ValueError("objective: not a finite number")
    return value


def objective_expression(network, objective: str | None, scene: str) -> tuple[str, str | None]:
    """(objective name, expression text or None for a built-in), checked; raises located
    diagnostics for a bad expression."""
    from . import expr
    if objective is None:
        return ("ball" if scene.startswith("ball") else "distance"), None
    if objective in OBJECTIVES:
        return objective, None
    declared = {o.name: o for o in network.resolved.objectives}
    if objective in declared:
        return objective, declared[objective].text
    if objective.isidentifier():
        raise NetspecError([Diagnostic(
            "unknown-objective", f"--objective {objective!r}: not built in ({', '.join(OBJECTIVES)})"
            " and not declared in the network's objectives:", None,
            hint=did_you_mean(objective, [*OBJECTIVES, *declared]))])
    try:
        expr.parse(objective)
    except expr.ExprError as exc:
        raise NetspecError([Diagnostic(exc.code, f"--objective: {exc.message} (column "
                                       f"{exc.offset + 1})", None)]) from None
    return objective, objective


def check_expression_names(network, job: TuneJob) -> None:
    """Every name of the objective is a metric of this kind of trial (a 1 s trial tells)."""
    from . import expr
    from .robot.metrics import flat
    from .robot.trial import SimulationError, simulate_robot
    if job.objective_expr is None:
        return
    try:
        probe = simulate_robot(network, RunConfig(behaviour=job.behaviour, scene=job.scene,
                                                  slope_deg=job.slope_deg, duration_s=1.0))
    except SimulationError as exc:
        raise NetspecError([Diagnostic("simulation-unstable", f"the 1 s trial that checks the "
                                       f"objective's metric names failed: {exc}", None)]
                           ) from None
    known = flat(probe.metrics)
    span = next((o.span for o in network.resolved.objectives if o.name == job.objective), None)
    bad = sorted(expr.free_params(expr.parse(job.objective_expr)) - set(known))
    if bad:
        raise NetspecError([Diagnostic(
            "unknown-metric", f"objective {job.objective_expr!r}: {bad[0]!r} is not a metric "
            f"of a {job.scene} trial", span, hint=did_you_mean(bad[0], known))])


_WORKER: dict = {}


def _init(job: TuneJob) -> None:
    _WORKER["job"] = job


def _evaluate(u: list[float]) -> tuple[float, str | None]:
    """(score, error): never raises, so no exception has to cross the process boundary."""
    try:
        return _score(u), None
    except Exception as exc:  # a failed candidate is data, not a crash of the search
        text = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        return FAILED_SCORE, f"{type(exc).__name__}: {text}"[:300]


def _score(u: list[float]) -> float:
    from .pipeline import loads
    from .robot.trial import SimulationError, simulate_robot
    job: TuneJob = _WORKER["job"]
    params = {n: _real(job, k, x) for k, (n, x) in enumerate(zip(job.names, u))}
    loaded = loads(job.network_text, job.network, params)
    direction = loaded.resolved.behaviour_direction.get(job.behaviour, 1)
    scores = []
    for seed, slope in [(k, a) for a in (job.slope_deg, *job.also_slopes) for k in job.seeds]:
        cfg = RunConfig(behaviour=job.behaviour, scene=job.scene, slope_deg=slope,
                        duration_s=job.duration_s, seed=seed)
        try:
            m = simulate_robot(loaded, cfg).metrics
            scores.append(score(m, job.objective, direction, job.objective_expr))
        except SimulationError:
            scores.append(FAILED_SCORE)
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
    from .lang.source import read_bytes
    from .pipeline import find, loads
    from .robot.trial import Controller, check_config
    extras.require("netspec tune", "cma", "mujoco")
    path = str(find(request.network))
    text = read_bytes(path).decode("utf-8", errors="replace")  # loads() checks it as a file
    network = loads(text, path)
    names, lo, hi = plan(network, list(request.params) if request.params else None)
    check_config(Controller.of(network), RunConfig(
        behaviour=request.behaviour, scene=request.scene, slope_deg=request.slope_deg,
        duration_s=request.duration_s))
    objective, expression = objective_expression(network, request.objective, request.scene)
    job = TuneJob(path, tuple(names), tuple(lo), tuple(hi), request.behaviour,
                  request.scene, request.slope_deg, request.duration_s, tuple(request.seeds),
                  objective, request.aggregate, expression, tuple(request.also_slopes),
                  text)
    check_expression_names(network, job)
    start = [network.parameters[n] for n in names]
    return run_tune(job, start, Path(request.out), request.generations, request.popsize,
                    request.sigma, request.workers, request.resume, log, progress,
                    force=request.force)


def _settings(job: TuneJob, start, popsize: int, sigma: float) -> dict:
    return {"job": asdict(job), "start": [float(x) for x in start], "popsize": popsize,
            "sigma": sigma, "cma_seed": 1}


def _open_search(out: Path, settings: dict, resume: bool, force: bool) -> list[dict]:
    """The generations already done (resume) or none; refuses to mix or overwrite."""
    state = out / "search.json"
    used = out.exists() and (not out.is_dir() or any(out.iterdir()))
    if not resume:
        if used and not force:
            raise NetspecError([Diagnostic(
                "output-exists", f"--out {out}: already used by a search", None,
                hint="--resume continues it, --force starts over, or choose a new folder")])
        return []
    if not state.is_file():
        raise NetspecError([Diagnostic("nothing-to-resume", f"--resume: no {state}", None)])
    try:
        saved = json.loads(state.read_text())
        generations = saved["generations"]
        same = saved["settings"] == json.loads(json.dumps(settings))
    except (ValueError, KeyError, TypeError, OSError):
        raise NetspecError([Diagnostic("bad-state", f"--resume: {state} is not a search this "
                                       "netspec wrote", None)]) from None
    if not same:
        raise NetspecError([Diagnostic("resume-mismatch", f"--resume: {state} was made with "
                                       "other settings (network, parameters, scene, seeds, "
                                       "objective, popsize or sigma)", None)])
    return generations


def _save(out: Path, job: TuneJob, settings: dict, generations: list[dict]) -> None:
    """search.json and history.csv, each written atomically, the history derived from it."""
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(["generation", "candidate", "score", *job.names, "error"])
    for g in generations:
        for i, (c, s_, e) in enumerate(zip(g["candidates"], g["scores"], g["errors"])):
            w.writerow([g["generation"], i, f"{s_:.6g}",
                        *(f"{_real(job, k, x):.6g}" for k, x in enumerate(c)), e or ""])
    atomic_write(out / "search.json", lambda fh: json.dump(
        {"settings": settings, "generations": generations}, fh, indent=1))
    atomic_write(out / "history.csv", lambda fh: fh.write(buf.getvalue()))


def run_tune(job: TuneJob, start: list[float], out: Path, generations: int, popsize: int,
             sigma: float, workers: int, resume: bool, log=print, progress=None, *,
             force: bool = False) -> dict:
    """`progress(candidates_done)` is called after every scored candidate, if given."""
    import cma

    from .pipeline import loads
    network_name = loads(job.network_text, job.network).name
    settings = _settings(job, start, popsize, sigma)
    done_gens = _open_search(out, settings, resume, force)
    out.mkdir(parents=True, exist_ok=True)
    u0 = [(v - lo) / (hi - lo) for v, lo, hi in zip(start, job.lo, job.hi)]
    try:
        es = cma.CMAEvolutionStrategy(u0, sigma, {"bounds": [0, 1], "popsize": popsize,
                                                  "seed": settings["cma_seed"], "verbose": -9})
    except (ValueError, ArithmeticError) as exc:  # e.g. a step too large for the box
        raise NetspecError([Diagnostic("bad-value", f"CMA-ES cannot start with --sigma "
                                       f"{sigma:g} on {len(u0)} parameter(s): {exc}", None,
                                       hint="try a smaller --sigma (0.1-0.3)")]) from None
    for g in done_gens:  # replay: the same seed asks the same candidates again
        asked = es.ask()
        if not np.allclose(np.array(asked), np.array(g["candidates"]), rtol=0, atol=1e-12):
            raise NetspecError([Diagnostic("resume-mismatch", f"--resume: {out / 'search.json'}"
                                           " does not replay (another cma version?)", None)])
        es.tell(asked, [-s_ for s_ in g["scores"]])  # cma minimises
    done = sum(len(g["candidates"]) for g in done_gens)
    ctx = get_context("spawn")
    with ctx.Pool(workers, initializer=_init, initargs=(job,)) as pool:
        while es.countiter < generations and not es.stop():
            candidates = es.ask()
            results = []
            for r in pool.imap(_evaluate, [list(map(float, c)) for c in candidates]):
                results.append(r)
                done += 1
                if progress is not None:
                    progress(done)
            scores = [r[0] for r in results]
            es.tell(candidates, [-s_ for s_ in scores])
            done_gens.append({"generation": es.countiter,
                              "candidates": [list(map(float, c)) for c in candidates],
                              "scores": scores, "errors": [r[1] for r in results]})
            _save(out, job, settings, done_gens)
            best = max(s_ for g in done_gens for s_ in g["scores"])
            log(f"generation {es.countiter}: best {max(scores):.4f}, best so far {best:.4f}")
    score_best, u_best = -math.inf, u0
    for g in done_gens:
        for c, s_ in zip(g["candidates"], g["scores"]):
            if s_ > score_best:
                score_best, u_best = s_, c
    values = {n: _real(job, k, x) for k, (n, x) in enumerate(zip(job.names, u_best))}
    _write_overlay(out / "overlay.yaml", job, values, score_best, es.countiter, network_name)
    return {"score": score_best, "parameters": values, "generations": es.countiter}


def _real(job: TuneJob, k: int, u: float) -> float:
    return job.lo[k] + min(1.0, max(0.0, float(u))) * (job.hi[k] - job.lo[k])


def _write_overlay(path: Path, job: TuneJob, values: dict, best: float, gens: int,
                   network_name: str) -> None:
    lines = [
        "# Parameter overlay written by `netspec tune`: review it, then use it with",
        f"#   netspec run {job.network} --overlay {path}",
        f"# objective {job.objective} ({job.aggregate} over seeds {list(job.seeds)}) on "
        f"{job.behaviour}, scene {job.scene}"
        + (f" {', '.join(f'{a:g}' for a in (job.slope_deg, *job.also_slopes))} deg"
           if job.scene.endswith("slope") else "")
        + f", {job.duration_s:g} s; best score {best:.4f} after {gens} generations",
        "netspec: 1",
        f"overlay_of: {network_name}",
        "parameters:",
    ]
    lines += [f"  {n}: {v:.6g}" for n, v in values.items()]
    atomic_write(path, lambda fh: fh.write("\n".join(lines) + "\n"))
