"""A slow, obviously-correct per-neuron stepper of a ResolvedNetwork, for tests only.

It works on names and adjacency lists, not on compiled arrays, and writes the sawtooth from
its textbook description (controller.md section 2), so it shares no code with the engine.
"""

from __future__ import annotations

import math


class ReferenceStepper:
    def __init__(self, resolved, inputs=None, params=None):
        from netspec import expr
        from netspec.resolve import parameter_env
        env = parameter_env(resolved.parameters, params or {})
        ev = lambda v: expr.evaluate(v.ir, env)  # noqa: E731
        self.neurons = list(resolved.neurons)
        self.names = [n.name for n in self.neurons]
        self.incoming = {n.name: [] for n in self.neurons}
        for s in resolved.synapses:
            self.incoming[s.post].append((s.pre, ev(s.weight), s.delay))
        self.bias = {n.name: ev(n.bias) for n in self.neurons}
        self.init = {n.name: ev(n.init) for n in self.neurons}
        self.params = {n.name: {k: ev(v) for k, v in n.params.items()} for n in self.neurons}
        self.inputs = dict(inputs or {})
        self.reset()

    def reset(self):
        self.out = dict(self.init)
        self.saw = {n.name: {"up": None, "n": 0, "complete": False,
                             "D_up": self.params[n.name].get("initial_rise_steps", 0.0),
                             "D_down": self.params[n.name].get("initial_fall_steps", 0.0)}
                    for n in self.neurons if n.type == "threshold_sawtooth"}

    def _f(self, neuron, a):
        if neuron.type == "tanh":
            return math.tanh(a)
        if neuron.type == "linear":
            p = self.params[neuron.name]
            if "clip_lo" in p:
                return min(max(a, p["clip_lo"]), p["clip_hi"])
            return a
        st = self.saw[neuron.name]
        up = a >= self.params[neuron.name]["threshold"]
        if st["up"] is not None and up == st["up"]:
            st["n"] += 1
        else:
            if st["complete"]:
                st["D_up" if st["up"] else "D_down"] = st["n"]
            st["complete"] = st["up"] is not None
            st["up"], st["n"] = up, 1
        D = st["D_up"] if up else st["D_down"]
        if D > 0:
            y = 2.0 * st["n"] / D - 1.0 if up else 1.0 - 2.0 * st["n"] / D
        else:
            y = 1.0 if up else -1.0
        return min(max(y, -1.0), 1.0)

    def step(self):
        old = self.out
        new = {}
        pending = list(self.neurons)
        # delayed part first; zero-delay inputs are added once their sources are done
        while pending:
            progressed = False
            rest = []
            for neuron in pending:
                zero_sources = [pre for pre, _, d in self.incoming[neuron.name] if d == 0]
                if any(pre not in new for pre in zero_sources):
                    rest.append(neuron)
                    continue
                a = self.bias[neuron.name] + self.inputs.get(neuron.name, 0.0)
                for pre, w, d in self.incoming[neuron.name]:
                    a += w * (old[pre] if d == 1 else new[pre])
                new[neuron.name] = self._f(neuron, a)
                progressed = True
            if not progressed:
                raise RuntimeError("zero-delay cycle")
            pending = rest
        self.out = new
        return [new[n] for n in self.names]

    def run(self, steps):
        rows = [[self.out[n] for n in self.names]]
        for _ in range(steps):
            rows.append(self.step())
        return rows
