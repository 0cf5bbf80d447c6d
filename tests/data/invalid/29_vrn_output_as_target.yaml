# expect: unknown-port 9:23
netspec: 1
name: bad
rate_hz: 15
neurons:
  - {id: drive, type: linear, bias: 1}
  - {id: V, type: vrn}
synapses:
  - {from: drive, to: V, weight: 1.75}
