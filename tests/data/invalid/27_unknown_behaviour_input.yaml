# expect: unknown-neuron 8:19
netspec: 1
name: bad
rate_hz: 15
neurons:
  - {id: I1, type: linear, role: input}
behaviours:
  walk: {inputs: {I2: 1}}
