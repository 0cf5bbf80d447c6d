"""A slow, obviously-correct per-neuron stepper of a ResolvedNetwork, for tests only.

It works on names and adjacency lists, not on compiled arrays, and steps each neuron with its
type's scalar reference rule (`NeuronType.reference_step`: for the sawtooth, the textbook
formula of controller.md section 2), so it shares no code with the engine's kernels.
"""

from __future__ import annotations

from netspec import expr, neurons
from netspec.ir import Value, parameter_env


class ReferenceStepper:
    def __init__(self, resolved, inputs=None, params=None):
        env = parameter_env(resolved.parameters, params or {})
        ev = lambda v: expr.evaluate(v.ir, env)  # noqa: E731
        self.dt = 1.0 / resolved.rate_hz
        self.neurons = list(resolved.neurons)
        self.names = [n.name for n in self.neurons]
        self.incoming = {n.name: [] for n in self.neurons}
        for s in resolved.synapses:
            self.incoming[s.post].append((s.pre, ev(s.weight), s.delay))
        self.bias = {n.name: ev(n.bias) for n in self.neurons}
        self.init = {n.name: ev(n.init) for n in self.neurons}
        self.params = {n.name: {k: ev(v) if isinstance(v, Value) else v
                                for k, v in n.params.items()} for n in self.neurons}
        self.types = {n.name: neurons.get(n.type) for n in self.neurons}
        self.inputs = dict(inputs or {})
        self.reset()

    def reset(self):
        self.out = dict(self.init)
        self.state = {n: self.types[n].reference_state(self.params[n], self.init[n], self.dt)
                      for n in self.names}

    def step(self):
        old = self.out
        new = {}
        pending = list(self.neurons)
        # delayed part first; zero-delay inputs are added once their sources are done
        while pending:
            progressed = False
            rest = []
            for neuron in pending:
                name = neuron.name
                zero_sources = [pre for pre, _, d in self.incoming[name] if d == 0]
                if any(pre not in new for pre in zero_sources):
                    rest.append(neuron)
                    continue
                a = self.bias[name] + self.inputs.get(name, 0.0)
                for pre, w, d in self.incoming[name]:
                    a += w * (old[pre] if d == 1 else new[pre])
                new[name] = self.types[name].reference_step(a, self.state[name],
                                                            self.params[name], self.dt)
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
