# expect: yaml-syntax 6:1
netspec: 1
name: bad
rate_hz: 15
neurons:
	- {id: C1, type: tanh}
