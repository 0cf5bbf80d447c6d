"""The language half: netspec text -> a checked, resolved `ir.ResolvedNetwork`.

  source.py   YAML bytes -> a `Node` tree with the line:col of every value (compose only)
  spec.py     the closed pydantic schema (one model per registered neuron type)
  parse.py    a `Node` tree -> a spec, every schema error mapped to its line:col
  modules.py  module files, found and parsed once
  resolve.py  a spec -> primitive neurons and synapses, names and parameters resolved
  sections.py the robot:, switches: and tunable: sections
  graph.py    the networkx graph and its structural check (zero-delay cycles)
Every problem is a `Diagnostic`; a stage raises `NetworkError` with all it found. Never imports
the engine.
"""
