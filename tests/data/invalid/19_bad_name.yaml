# expect: bad-name 6:10
netspec: 1
name: bad
rate_hz: 15
neurons:
  - {id: 1st, type: tanh}
