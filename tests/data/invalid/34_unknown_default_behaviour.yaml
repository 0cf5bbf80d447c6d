# expect: unknown-behaviour 9:20
netspec: 1
name: bad
rate_hz: 15
neurons:
  - {id: I1, type: linear, role: input}
behaviours:
  walk: {inputs: {I1: 1}}
default_behaviour: wlak
