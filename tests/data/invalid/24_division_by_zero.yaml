# expect: bad-value 10:32
netspec: 1
name: bad
rate_hz: 15
parameters:
  gain: 0
neurons:
  - {id: C1, type: tanh}
synapses:
  - {from: C1, to: C1, weight: 1 / gain}
