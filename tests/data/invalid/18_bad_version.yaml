# expect: bad-value 2:10
netspec: 2
name: bad
rate_hz: 15
