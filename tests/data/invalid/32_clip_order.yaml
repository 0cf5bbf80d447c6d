# expect: bad-value 6:5
netspec: 1
name: bad
rate_hz: 15
neurons:
  - {id: M, type: linear, clip: [1, -1]}
