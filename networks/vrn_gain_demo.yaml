# yaml-language-server: $schema=netspec.schema.json
# Three multipliers built from the `vrn` neuron type, fed by one slow ramp and three constant
# gains: shows the compound neuron type and its phase inversion for a negative gain.
netspec: 1
name: vrn_gain_demo
rate_hz: 15
parameters:
  w_x: 1.75
neurons:
  - {id: signal, type: linear, role: input}
  - {id: gain_full, type: linear, bias: 1.0}
  - {id: gain_half, type: linear, bias: 0.5}
  - {id: gain_neg, type: linear, bias: -0.5}
  - {id: out_full, type: vrn, role: output}
  - {id: out_half, type: vrn, role: output}
  - {id: out_neg, type: vrn, role: output}
synapses:
  - {from: signal, to: out_full.x, weight: w_x}
  - {from: signal, to: out_half.x, weight: w_x}
  - {from: signal, to: out_neg.x, weight: w_x}
  - {from: gain_full, to: out_full.y, weight: 1}
  - {from: gain_half, to: out_half.y, weight: 1}
  - {from: gain_neg, to: out_neg.y, weight: 1}
behaviours:
  positive: {inputs: {signal: 1}}
  negative: {inputs: {signal: -1}}
default_behaviour: positive
