# expect: unknown-port 12:23
netspec: 1
name: bad
rate_hz: 15
modules:
  pcpg: {file: ../../../networks/modules/pcpg.yaml}
neurons:
  - {id: drive, type: linear, bias: 1}
instances:
  - {id: P1, module: pcpg}
synapses:
  - {from: drive, to: P1.inp, weight: 1}
