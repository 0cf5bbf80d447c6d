# yaml-language-server: $schema=../netspec.schema.json
# Velocity regulating network (VRN): a 2-4-1 tanh network trained to multiply its inputs.
# [SRC] lab class VRN (gorobots_edu utils/ann-library/vrn.cpp; Manoonpong, Pasemann &
# Woergoetter 2008). Output ~ k * x * y: with input weights 1.75 (from a PCPG) and 1 (from H),
# v(P = +-1, H = 1) = +-0.602 and a negative H inverts the phase (controller.md section 3).
# The built-in neuron type `vrn` expands to exactly this sub-network.
netspec: 1
module: vrn
description: Multiplies input x by input y; used to scale and invert the PCPG signals.
parameters:
  W: 1.7246         # [SRC] input -> hidden weight magnitude
  B: -2.48285       # [SRC] hidden bias
  w_out: 0.5        # [SRC] hidden -> output weight magnitude
neurons:
  - {id: x, type: tanh, doc: "VRN input x (signal)"}
  - {id: y, type: tanh, doc: "VRN input y (gain)"}
  - {id: h1, type: tanh, bias: B}
  - {id: h2, type: tanh, bias: B}
  - {id: h3, type: tanh, bias: B}
  - {id: h4, type: tanh, bias: B}
  - {id: out, type: tanh, doc: "VRN output ~ x * y"}
synapses:
  - {from: x, to: h1, weight: W}
  - {from: y, to: h1, weight: W}
  - {from: x, to: h2, weight: -W}
  - {from: y, to: h2, weight: -W}
  - {from: x, to: h3, weight: W}
  - {from: y, to: h3, weight: -W}
  - {from: x, to: h4, weight: -W}
  - {from: y, to: h4, weight: W}
  - {from: h1, to: out, weight: w_out}
  - {from: h2, to: out, weight: w_out}
  - {from: h3, to: out, weight: -w_out}
  - {from: h4, to: out, weight: -w_out}
inputs:
  x: x
  y: y
outputs:
  out: out
