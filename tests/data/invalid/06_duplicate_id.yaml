# expect: duplicate-id 7:10
netspec: 1
name: bad
rate_hz: 15
neurons:
  - {id: C1, type: tanh}
  - {id: C1, type: linear}
