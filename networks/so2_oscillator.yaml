# yaml-language-server: $schema=netspec.schema.json
# The smallest useful network: a bare SO(2) oscillator, written out without modules.
# Nothing here is specific to any robot; it is DESIGN.md's example of the core format.
netspec: 1
name: so2_oscillator
rate_hz: 15
parameters:
  MI: 0.03
neurons:
  - {id: C1, type: tanh, bias: 0.0, init: 0.1}
  - {id: C2, type: tanh, bias: 0.0, init: 0.1}
synapses:
  - {from: C1, to: C1, weight: 1.4}
  - {from: C2, to: C1, weight: 0.18 + MI}
  - {from: C1, to: C2, weight: -(0.18 + MI)}
  - {from: C2, to: C2, weight: 1.4}
