# yaml-language-server: $schema=../netspec.schema.json
# SO(2)-type neural oscillator: the CPG of the dung beetle controller.
# Pasemann's two-neuron oscillator as used by Manoonpong et al. 2013 and the ALIFE 2018 paper.
# Numbers: [SRC] lab code (gorobots_edu so2cpg / ModularNeuralControl), [PAPER] MI = 0.03.
# At MI = 0.03: period ~87.5 steps (5.83 s at 15 Hz), amplitude ~0.877, C2 leads C1 by ~90 deg.
netspec: 1
module: so2_cpg
description: Two fully connected tanh neurons; the modulatory input MI sets the frequency.
parameters:
  MI: 0.03          # [PAPER] modulatory input; larger MI = faster rhythm (0.19 -> ~29 steps)
  w_self: 1.4       # [SRC] self-excitation w11 = w22
  w_cross: 0.18     # [SRC] cross weights are +-(w_cross + MI)
  start: 0.1        # [SRC] initial outputs of C1 and C2
neurons:
  - {id: C1, type: tanh, init: start, doc: "CPG neuron 1 (drives BC joints)"}
  - {id: C2, type: tanh, init: start, doc: "CPG neuron 2 (drives CF and FT joints)"}
synapses:
  - {from: C1, to: C1, weight: w_self}
  - {from: C2, to: C1, weight: w_cross + MI}
  - {from: C1, to: C2, weight: -(w_cross + MI)}
  - {from: C2, to: C2, weight: w_self}
outputs:
  C1: C1
  C2: C2
