# expect: unknown-type 6:20
netspec: 1
name: bad
rate_hz: 15
neurons:
  - {id: C1, type: tahn}
