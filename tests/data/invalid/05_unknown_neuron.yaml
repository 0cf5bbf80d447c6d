# expect: unknown-neuron 9:20
netspec: 1
name: bad
rate_hz: 15
neurons:
  - {id: C1, type: tanh}
  - {id: C2, type: tanh}
synapses:
  - {from: C1, to: C3, weight: 1.0}
