# expect: bad-value 4:10
netspec: 1
name: bad
rate_hz: -15
