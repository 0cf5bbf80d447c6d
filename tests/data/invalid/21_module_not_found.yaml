# expect: module-not-found 6:15
netspec: 1
name: bad
rate_hz: 15
modules:
  cpg: {file: modules/nope.yaml}
instances:
  - {id: osc, module: cpg}
