# expect: module-cycle 7:25
netspec: 1
module: loop
modules:
  loop: {file: 31_module_cycle.yaml}
instances:
  - {id: inner, module: loop}
