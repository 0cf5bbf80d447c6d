"""Run one neuron type's engine kernel against its scalar reference rule (tests only).

`compare(type_name, fields, inits, activations)` builds a network of one neuron per entry of
`fields` (bias 0), drives every neuron with the given activations through external inputs
(one row per step), and checks the engine's outputs against `NeuronType.reference_step` in
the three ways the engine steps: single instance (the fast path), batched (copies driven
differently), and level by level (a zero-delay synapse of weight 0 into every neuron).
"""

from __future__ import annotations

import numpy as np
import yaml

from netspec import neurons
from netspec.engine import Engine
from netspec.pipeline import loads

RATE_HZ = 10.0


def _network(type_name: str, fields: list[dict], inits: list[float], zero_delay: bool) -> str:
    ns = [{"id": f"n{i}", "type": type_name, "init": float(inits[i]), **f}
          for i, f in enumerate(fields)]
    syn = []
    if zero_delay:
        ns.append({"id": "z", "type": "linear"})
        syn = [{"from": "z", "to": f"n{i}", "weight": 0.0, "delay": 0} for i in range(len(fields))]
    return yaml.safe_dump({"netspec": 1, "name": "k", "rate_hz": RATE_HZ, "neurons": ns,
                           "synapses": syn}, sort_keys=False)


def _reference(type_name, fields, inits, acts):
    """acts: (steps, n) -> outputs (steps, n) by the scalar rule."""
    t = neurons.get(type_name)
    dt = 1.0 / RATE_HZ
    params = []
    for f in fields:
        p = {}
        for field in t.fields:
            if field.kind == "pair" and field.name in f:
                p.update(zip(field.parts, map(float, f[field.name])))
            elif field.kind == "choice":
                p[field.name] = f.get(field.name, field.default)
            elif field.name in f:
                p[field.name] = float(f[field.name])
        params.append(p)
    states = [t.reference_state(p, float(i), dt) for p, i in zip(params, inits)]
    out = np.empty_like(acts)
    for k in range(acts.shape[0]):
        for i in range(acts.shape[1]):
            out[k, i] = t.reference_step(float(acts[k, i]), states[i], params[i], dt)
    return out


def compare(type_name: str, fields: list[dict], inits: list[float], acts: np.ndarray,
            tol: float = 1e-12) -> None:
    """acts: (steps, n) for single runs; the batched run drives copy b with acts * (1 - b/4)."""
    n = len(fields)
    expected = _reference(type_name, fields, inits, acts)
    for zero_delay in (False, True):
        net = loads(_network(type_name, fields, inits, zero_delay)).compile()
        names = [f"n{i}" for i in range(n)]
        engine = Engine(net)
        got = []
        for k in range(acts.shape[0]):
            engine.set_inputs(dict(zip(names, acts[k])))
            out = engine.step()
            got.append([out[net.index[m]] for m in names])
        np.testing.assert_allclose(got, expected, rtol=tol, atol=tol,
                                   err_msg=f"{type_name}, zero_delay={zero_delay}")
        scales = np.array([1.0, 0.75, 0.5])
        batched = Engine(net, batch=3)
        got_b = []
        for k in range(acts.shape[0]):
            batched.set_inputs({m: acts[k, i] * scales for i, m in enumerate(names)})
            out = batched.step()
            got_b.append(out[:, [net.index[m] for m in names]].copy())
        got_b = np.array(got_b)  # (steps, B, n)
        for b, s in enumerate(scales):
            ref = expected if b == 0 else _reference(type_name, fields, inits, acts * s)
            np.testing.assert_allclose(got_b[:, b, :], ref, rtol=tol, atol=tol,
                                       err_msg=f"{type_name} batched copy {b}")
