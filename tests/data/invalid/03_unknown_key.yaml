# expect: unknown-key 8:24
netspec: 1
name: bad
rate_hz: 15
neurons:
  - {id: C1, type: tanh}
synapses:
  - {from: C1, to: C1, wieght: 1.4}
