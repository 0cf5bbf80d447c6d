# expect: wrong-type 6:32
netspec: 1
name: bad
rate_hz: 15
neurons:
  - {id: C1, type: tanh, bias: [0.1, 0.2]}
