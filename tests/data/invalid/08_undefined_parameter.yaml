# expect: undefined-parameter 10:32
netspec: 1
name: bad
rate_hz: 15
parameters:
  MI: 0.03
neurons:
  - {id: C1, type: tanh}
synapses:
  - {from: C1, to: C1, weight: 0.18 + MJ}
