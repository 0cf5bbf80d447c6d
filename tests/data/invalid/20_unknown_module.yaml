# expect: unknown-module 8:23
netspec: 1
name: bad
rate_hz: 15
modules:
  cpg: {file: ../../../networks/modules/so2_cpg.yaml}
instances:
  - {id: osc, module: cpgg}
