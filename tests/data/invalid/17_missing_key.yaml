# expect: missing-key 8:5
netspec: 1
name: bad
rate_hz: 15
neurons:
  - {id: C1, type: tanh}
synapses:
  - {from: C1, to: C1}
