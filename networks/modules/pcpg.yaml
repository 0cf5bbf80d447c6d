# yaml-language-server: $schema=../netspec.schema.json
# CPG post-processing unit (PCPG): a threshold neuron plus a sawtooth generator.
# [SRC] lab class PCPG (gorobots_edu utils/ann-library/pcpg.cpp): threshold 0.85.
# With the CPG at MI = 0.03 the +1 phase lasts ~15 steps (fast rise = swing) and the -1
# phase ~73 steps (slow fall = stance). The remembered lengths start at those values
# [STAND-IN, controller.md section 2] so the first cycle is already a sawtooth.
netspec: 1
module: pcpg
description: Turns a CPG wave into an asymmetric sawtooth in [-1, 1] (fast rise, slow fall).
parameters:
  threshold: 0.85   # [SRC]; must stay below the CPG amplitude (~0.877) or the unit goes silent
  rise: 15          # [COMPUTED] initial remembered +1 phase length (steps)
  fall: 73          # [COMPUTED] initial remembered -1 phase length (steps)
neurons:
  - id: out
    type: threshold_sawtooth
    threshold: threshold
    initial_rise_steps: rise
    initial_fall_steps: fall
    doc: "PCPG sawtooth output"
inputs:
  in: out
outputs:
  out: out
