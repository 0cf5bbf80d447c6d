# expect: zero-delay-cycle 9:5
netspec: 1
name: bad
rate_hz: 15
neurons:
  - {id: A, type: linear}
  - {id: B, type: tanh}
synapses:
  - {from: A, to: B, weight: 1.0, delay: 0}
  - {from: B, to: A, weight: 0.5, delay: 0}
