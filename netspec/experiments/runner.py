"""Run an experiment's trials as independent tasks on a local process pool, resumably.

Contract: `run_experiment(experiment, out, workers, force, progress, scheduler)` checks the
experiment
against its network (every behaviour exists, the network has a robot), opens the store, skips
the trials already recorded, runs the rest (`trial_task` in worker processes, one network load
per worker: a local process pool, or a Dask cluster with `scheduler`) and appends each result
as it finishes: its grid values and seed, every metric,
its wall time, the network's SHA-256 and the experiment's identity. A trial that fails records
its error (and counts as unsuccessful). Returns every record of the folder. The same trial
gives the same metrics wherever it runs, so the order of completion does not matter.
"""

from __future__ import annotations

import hashlib
import json
import os
import time
from dataclasses import asdict
from multiprocessing import get_context

from .. import __version__
from ..artifacts import strict
from ..diagnostics import Diagnostic, NetworkError
from .spec import Experiment, Simulate, Trial
from .store import Store

_CACHE: dict = {}


def identity(experiment: Experiment) -> dict:
    spec = experiment.spec.model_dump(mode="json", by_alias=True, exclude={"expect", "name",
                                                                           "description",
                                                                           "report"})
    sha = hashlib.sha256(open(experiment.network, "rb").read()).hexdigest()
    overlays = [hashlib.sha256(open(o, "rb").read()).hexdigest() for o in experiment.overlays]
    return {"settings": spec, "network_sha256": sha, "overlays_sha256": overlays}


def _network(experiment_network: str, overlays: tuple[str, ...], sweep: tuple = ()):
    """The network with its overlays and this trial's swept parameters (cached per worker)."""
    key = (experiment_network, overlays, sweep)
    if key not in _CACHE:
        from ..pipeline import load, load_overlay
        name = load(experiment_network).name
        params: dict[str, float] = {}
        for o in overlays:
            params.update(load_overlay(o, name))
        params.update(dict(sweep))
        _CACHE[key] = load(experiment_network, params or None)
    return _CACHE[key]


def measure(values, quantity: str) -> float | None:
    """One number from a trace (see spec.Measure); None where it is undefined."""
    import numpy as np
    x = np.asarray(values, dtype=float)
    if len(x) < 2:
        return None
    if quantity in ("mean", "min", "max"):
        return float(getattr(x, quantity)())
    if quantity == "amplitude":
        return float((x.max() - x.min()) / 2)
    if quantity == "period":
        mid = (x.max() + x.min()) / 2
        up = np.flatnonzero((x[:-1] < mid) & (x[1:] >= mid))
        if len(up) < 2:
            return None
        at = up + (mid - x[up]) / (x[up + 1] - x[up])  # crossings between steps
        return float(np.mean(np.diff(at)))
    d = np.sign(np.diff(x))  # rise_steps / fall_steps: the runs of one direction
    runs, cur, n = [], d[0], 0
    for s in d:
        if s == cur or s == 0:
            n += 1
        else:
            runs.append((cur, n))
            cur, n = s, 1
    want = 1 if quantity == "rise_steps" else -1
    lengths = [n for s, n in runs[1:] if s == want]  # the first run may be cut
    return float(np.median(lengths)) if lengths else None


def _simulate(network, trial: Trial, simulate: Simulate) -> dict:
    from ..engine import Engine
    trace = Engine(network.compile()).run(simulate.steps, behaviour=trial.behaviour)
    metrics: dict = {"behaviour": trial.behaviour, "seed": trial.seed, "success": True}
    for m in simulate.measure:
        metrics[m.metric] = measure(trace[m.neuron][m.from_step:], m.quantity)
        if metrics[m.metric] is None:
            metrics["success"] = False
    return metrics


def trial_task(job: tuple) -> dict:
    """One trial in a worker: (network, overlays, run options {duration_s, switches,
    nominal}, simulate, trial fields, identity) -> its record."""
    network_file, overlays, options, simulate, trial_fields, ident = job
    trial = Trial.of(trial_fields)
    started = time.perf_counter()
    record = {"trial": trial_fields, "key": trial.key, "identity": ident}
    try:
        network = _network(network_file, overlays, trial.params)
        if simulate is not None:
            record["metrics"] = strict(_simulate(network, trial, simulate))
        else:
            from ..robot.trial import RunConfig, simulate_robot
            result = simulate_robot(network, RunConfig(
                behaviour=trial.behaviour, scene=trial.scene, slope_deg=trial.slope_deg,
                seed=trial.seed, **options))
            record["metrics"] = strict(result.metrics)
        record["error"] = None
    except Exception as exc:  # a failed trial is a result, not a crash of the battery
        record["metrics"] = {"success": False}
        record["error"] = f"{type(exc).__name__}: {str(exc).splitlines()[0] if str(exc) else ''}"
    record["wall_s"] = round(time.perf_counter() - started, 4)
    return record


def check(experiment: Experiment) -> None:
    """Every behaviour of the grid exists and the network can drive a robot."""
    from ..pipeline import load
    network = load(experiment.network)
    from ..diagnostics import did_you_mean
    problems = []
    node = experiment.node

    def at(*path):
        return node.at(path)[0] if node else None

    if network.resolved.robot is None and experiment.spec.simulate is None:
        problems.append(Diagnostic("no-robot", f"network {network.name!r} has no robot "
                                   "binding", at("network")))
    for name in experiment.spec.grid.parameters:
        if name not in network.parameters:
            problems.append(Diagnostic("unknown-parameter", f"grid.parameters: network "
                                       f"{network.name!r} has no parameter {name!r}",
                                       node.key_at(("grid", "parameters", name)) if node
                                       else None,
                                       hint=did_you_mean(name, network.parameters)))
    if experiment.spec.simulate is not None:
        for i, m in enumerate(experiment.spec.simulate.measure):
            if m.neuron not in network.neurons:
                problems.append(Diagnostic("unknown-neuron", f"measure: network "
                                           f"{network.name!r} has no neuron {m.neuron!r}",
                                           at("simulate", "measure", i, "neuron"),
                                           hint=did_you_mean(m.neuron, network.neurons)))
    for i, b in enumerate(experiment.spec.grid.behaviour):
        if b not in network.behaviours:
            problems.append(Diagnostic(
                "unknown-behaviour", f"grid.behaviour: network {network.name!r} has no "
                f"behaviour {b!r}", node.at(("grid", "behaviour", i))[0] if node else None,
                hint=did_you_mean(b, network.behaviours)))
    if problems:
        raise NetworkError(problems)


def _pool(jobs: list, workers: int):
    """Results as they finish, from a local process pool (or in-process for one worker)."""
    if workers == 1:
        yield from map(trial_task, jobs)
        return
    pool = get_context("spawn").Pool(workers)
    try:
        yield from pool.imap_unordered(trial_task, jobs, chunksize=1)
    finally:
        pool.terminate()
        pool.join()


def _dask(jobs: list, scheduler: str):
    """Results as they finish, from a Dask cluster: `local:N` starts a LocalCluster of N
    single-threaded worker processes on this machine (loopback only), `tcp://HOST:PORT`
    uses a running one (`dask scheduler` + `dask worker`; every worker needs netspec and the
    experiment's files at the same paths)."""
    from dask.distributed import Client, LocalCluster, as_completed
    cluster = None
    if scheduler.startswith("local:"):
        import logging
        # silence_logs: the workers' shutdown chatter (a heartbeat racing the close) is not
        # the user's business
        cluster = LocalCluster(n_workers=int(scheduler[6:]), threads_per_worker=1,
                               processes=True, host="127.0.0.1", dashboard_address=None,
                               silence_logs=logging.CRITICAL)
        client = Client(cluster)
    else:
        try:
            client = Client(scheduler, timeout="10s")
        except (OSError, TimeoutError) as exc:
            raise NetworkError([Diagnostic("no-scheduler", f"--scheduler {scheduler}: cannot "
                                           f"reach it ({exc})", None,
                                           hint="start one: dask scheduler, then dask worker "
                                                "ADDRESS on each machine")]) from None
    try:
        futures = client.map(trial_task, jobs, pure=False)
        for future in as_completed(futures):
            try:
                yield future.result()
            except Exception as exc:  # a worker lost; what finished is kept: rerun resumes
                raise NetworkError([Diagnostic("worker-failed", f"a Dask worker failed ({exc});"
                                               " the finished trials are saved, rerun to "
                                               "resume", None)]) from None
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


def run_experiment(experiment: Experiment, out, workers: int | None = None,
                   force: bool = False, progress=None, scheduler: str | None = None
                   ) -> list[dict]:
    from ..extras import require
    require("netspec experiment", *([] if experiment.spec.simulate else ["mujoco"]),
            *(["distributed"] if scheduler else []))
    check(experiment)
    ident = identity(experiment)
    store = Store.open(out, ident | {"netspec": __version__}, force)
    records = store.records()
    done = {r["key"] for r in records if r.get("identity") == ident}
    todo = [t for t in experiment.trials if t.key not in done]
    simulate = experiment.spec.simulate  # frozen, pickled to the workers as it is
    spec = experiment.spec
    options = {"duration_s": spec.duration_s, "switches": spec.switches,
               "nominal": spec.nominal}
    jobs = [(experiment.network, experiment.overlays, options, simulate, asdict(t), ident)
            for t in todo]
    finished = len(experiment.trials) - len(todo)
    if progress is not None:
        progress(finished, len(experiment.trials))
    if jobs:
        workers = max(1, min(workers or os.cpu_count() or 1, len(jobs)))
        results = _dask(jobs, scheduler) if scheduler else _pool(jobs, workers)
        for record in results:
            store.append(record)
            records.append(record)
            finished += 1
            if progress is not None:
                progress(finished, len(experiment.trials))
    keys = {t.key for t in experiment.trials}
    return [r for r in records if r["key"] in keys and r.get("identity") == ident] + \
        [r for r in records if r["key"] in keys and r.get("identity") != ident and force]


def digest(records: list[dict]) -> str:
    """A fingerprint of the results (order-independent), for comparing two runs."""
    canon = sorted(json.dumps({k: v for k, v in r.items() if k != "wall_s"}, sort_keys=True)
                   for r in records)
    return hashlib.sha256("\n".join(canon).encode()).hexdigest()
