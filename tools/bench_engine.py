"""Benchmark the engine side by side with its floors, in one run (not a test).

Prints, for networks/dung_beetle.yaml (N = 118 neurons incl. 4 PCPG sawtooth units):
  * single-instance Engine.step (which returns the outputs in the file's order: one gather)
    and Engine.advance (the step alone) against a bare `np.dot(W, o, out=a)` of the compiled W;
  * the same step against a naive per-neuron Python loop (adjacency lists, math.tanh);
  * batched B = 1, 64, 1024, 16384 (Engine.advance): instance-steps/s, and the ratio to a bare
    matmul of the same shape (the engine's own (N+C+1)^2 matrix times an (N+C+1, B) state);
  * load + check + compile time;
  * a scaling table: networks of 100 .. 100 000 neurons with ~4 synapses each, declared
    compactly (two populations and two projections), each measured in a fresh process:
    check, compile, engine build and step time, and peak memory; then `scaling_exponent=X`,
    the slope of log(step time) against log(synapses) (aim <= 1.1).
The last line is `ratio_vs_floor=X` (single step / bare dot; target <= 2).
Usage: python tools/bench_engine.py [--quick] [--scaling-only]
"""

from __future__ import annotations

import math
import statistics
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from netspec.engine import Engine  # noqa: E402
from netspec.pipeline import load  # noqa: E402

NET = ROOT / "networks" / "dung_beetle.yaml"


def per_step(fn, n: int, repeats: int) -> list[float]:
    """Seconds per call of fn over `repeats` timed blocks of n calls (after one warm-up)."""
    for _ in range(min(n, 200)):
        fn()
    out = []
    for _ in range(repeats):
        t = time.perf_counter_ns()
        for _ in range(n):
            fn()
        out.append((time.perf_counter_ns() - t) / n * 1e-9)
    return out


def naive_stepper(resolved, inputs):
    """A straightforward per-neuron port: adjacency lists, string dispatch, two phases."""
    names = [n.name for n in resolved.neurons]
    idx = {n: i for i, n in enumerate(names)}
    incoming = [[] for _ in names]
    for s in resolved.synapses:
        incoming[idx[s.post]].append((idx[s.pre], s.weight.value))
    bias = [n.bias.value + inputs.get(n.name, 0.0) for n in resolved.neurons]
    kinds = [n.type + ("_clipped" if "clip_lo" in n.params else "") for n in resolved.neurons]
    params = [{k: getattr(v, "value", v) for k, v in n.params.items()} for n in resolved.neurons]
    state = {"o": [n.init.value for n in resolved.neurons],
             "saw": {i: [None, 0, False, p.get("initial_rise_steps", 0.0),
                         p.get("initial_fall_steps", 0.0)]
                     for i, p in enumerate(params) if kinds[i] == "threshold_sawtooth"}}

    def step():
        o = state["o"]
        a = [bias[i] + sum(w * o[j] for j, w in incoming[i]) for i in range(len(o))]
        new = []
        for i, ai in enumerate(a):
            k = kinds[i]
            if k == "tanh":
                new.append(math.tanh(ai))
            elif k == "linear":
                new.append(ai)
            elif k == "linear_clipped":
                new.append(min(max(ai, params[i]["clip_lo"]), params[i]["clip_hi"]))
            else:
                st = state["saw"][i]
                up = ai >= params[i]["threshold"]
                if up == st[0]:
                    st[1] += 1
                else:
                    if st[2]:
                        st[3 if st[0] else 4] = st[1]
                    st[2], st[0], st[1] = st[0] is not None, up, 1
                d = st[3] if up else st[4]
                y = (2 * st[1] / d - 1 if up else 1 - 2 * st[1] / d) if d else (1 if up else -1)
                new.append(min(max(y, -1.0), 1.0))
        state["o"] = new
    return step


SCALING_NET = """netspec: 1
name: scaling
rate_hz: 100
neurons:
  - {{id: a, type: tanh, count: {n}, init: 0.1}}
  - {{id: b, type: linear, count: {n}}}
projections:
  - {{from: a, to: b, rule: one_to_one, weight: 0.5}}
  - {{from: b, to: a, rule: fixed_probability, p: {p}, seed: 1, weight: 0.3}}
"""

SCALING_CHILD = """
import json, resource, sys, time
sys.path.insert(0, {root!r})
import netspec
text = sys.stdin.read()
netspec.loads("netspec: 1\\nname: w\\nrate_hz: 1\\n").compile()  # first use: plugins, schema
t0 = time.perf_counter(); net = netspec.loads(text)
t1 = time.perf_counter(); c = net.compile()
t2 = time.perf_counter(); e = netspec.Engine(c)
t3 = time.perf_counter()
e.advance(5)
steps, t = 0, time.perf_counter()
while time.perf_counter() - t < 0.5 or steps < 5:
    e.advance(); steps += 1
step = (time.perf_counter() - t) / steps
print(json.dumps({{"neurons": c.n, "synapses": len(net.resolved.synapses), "check": t1 - t0,
                  "compile": t2 - t1, "engine": t3 - t2, "step": step,
                  "sparse": type(c.W).__name__ == "CSR",
                  "rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024}}))
"""


def scaling(sizes=(50, 500, 5000, 50000)) -> float:
    """Populations of n + n neurons (so 100 .. 100 000 in all), ~4 synapses per neuron."""
    import json
    import subprocess
    print("\nscaling (each size in a fresh process; ~4 synapses per neuron):")
    print("  neurons  synapses   W       check (s)  compile (s)  engine (s)  step (us)  "
          "peak RSS (MB)")
    rows = []
    for n in sizes:
        text = SCALING_NET.format(n=n, p=7 / n)  # n one_to_one + ~7n random: 8n for 2n
        proc = subprocess.run([sys.executable, "-c", SCALING_CHILD.format(root=str(ROOT))],
                              input=text, capture_output=True, text=True, check=True)
        r = json.loads(proc.stdout)
        rows.append(r)
        print(f"  {r['neurons']:7d}  {r['synapses']:8d}   {'sparse' if r['sparse'] else 'dense '}"
              f"  {r['check']:9.3f}  {r['compile']:11.3f}  {r['engine']:10.3f}  "
              f"{r['step'] * 1e6:9.1f}  {r['rss_mb']:13.0f}")
    x = np.log([r["synapses"] for r in rows])
    y = np.log([r["step"] for r in rows])
    slope = float(np.polyfit(x, y, 1)[0])
    print(f"scaling_exponent={slope:.2f}")
    return slope


def main() -> None:
    if "--scaling-only" in sys.argv:
        scaling()
        return
    quick = "--quick" in sys.argv
    reps = 5 if quick else 15
    t0 = time.perf_counter()
    loaded = load(NET)
    t_load = time.perf_counter() - t0
    net = loaded.compiled
    inputs = dict(net.behaviours["forward_walking"])
    print(f"network: {NET.relative_to(ROOT)}  N = {net.n} neurons, "
          f"{len(loaded.resolved.synapses)} synapses, compiled W {net.W.shape}, "
          f"nnz {np.count_nonzero(net.W)}")
    print(f"numpy {np.__version__}; load + check + compile: {t_load * 1e3:.1f} ms")

    engine = Engine(net, inputs=inputs)
    W = np.ascontiguousarray(net.W)
    o = np.ones(net.n + 1)
    a = np.empty_like(o)
    naive = naive_stepper(loaded.resolved, inputs)
    n = 20000 if quick else 50000
    # interleave the floor and the step so drift affects both alike; ratios per repeat
    floor, step, adv = [], [], []
    for _ in range(reps):
        floor += per_step(lambda: np.dot(W, o, out=a), n, 1)
        step += per_step(engine.step, n, 1)
        adv += per_step(engine.advance, n, 1)
    slow = per_step(naive, 500 if quick else 2000, max(3, reps // 3))
    f_med, s_med, a_med, n_med = (statistics.median(x) * 1e6 for x in (floor, step, adv, slow))
    ratios = sorted(s / f for s, f in zip(step, floor))
    adv_ratios = sorted(s / f for s, f in zip(adv, floor))
    print("\nsingle instance (median of repeats, us/step):")
    print(f"  bare np.dot(W, o, out=a)      {f_med:8.3f}   (min {min(floor) * 1e6:.3f})")
    print(f"  Engine.step                   {s_med:8.3f}   (min {min(step) * 1e6:.3f})")
    print(f"  Engine.advance                {a_med:8.3f}   (min {min(adv) * 1e6:.3f})")
    print(f"  naive per-neuron Python loop  {n_med:8.3f}")
    print(f"  step / floor = {statistics.median(ratios):.2f} (spread {ratios[0]:.2f}-"
          f"{ratios[-1]:.2f})   advance / floor = {statistics.median(adv_ratios):.2f} "
          f"({adv_ratios[0]:.2f}-{adv_ratios[-1]:.2f})   naive / step = "
          f"{n_med / s_med:.1f}x faster")

    print("\nbatched (instance-steps/s; ratio = bare matmul time / engine step time):")
    for dtype, B in [(np.float64, b) for b in (1, 64, 1024, 16384)] + \
            [(np.float32, b) for b in (1024, 16384)]:
        eng = Engine(net, batch=B, inputs=inputs, dtype=dtype)
        We = eng._W  # the engine's own matrix (private): rows = state, columns = entries used
        src = np.ones((We.shape[1], B), dtype)
        dst = np.empty((We.shape[0], B), dtype)
        inner = max(2, int(20000 / (1 + B / 8)))
        r = 3 if B >= 16384 else reps
        mm = statistics.median(per_step(lambda: np.matmul(We, src, out=dst), inner, r))
        st = statistics.median(per_step(eng.advance, inner, r))
        print(f"  {np.dtype(dtype).name} B = {B:5d}: {B / st / 1e6:8.3f} M inst-steps/s   matmul alone "
              f"{B / mm / 1e6:8.3f} M/s   ratio {mm / st:.2f}")
    scaling()
    print(f"\nratio_vs_floor={statistics.median(ratios):.2f}")


if __name__ == "__main__":
    main()
