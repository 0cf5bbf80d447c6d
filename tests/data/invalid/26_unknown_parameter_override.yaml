# expect: unknown-parameter 8:41
netspec: 1
name: bad
rate_hz: 15
modules:
  cpg: {file: ../../../networks/modules/so2_cpg.yaml}
instances:
  - {id: osc, module: cpg, parameters: {MJ: 0.05}}
