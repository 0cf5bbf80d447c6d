# A two-neuron oscillator squashed by a softsign neuron (the plugin's type).
#   pip install examples/softsign_plugin
#   netspec simulate examples/softsign_plugin/softsign_demo.yaml --steps 200 --out out/softsign --plot
netspec: 1
name: softsign_demo
rate_hz: 15
parameters:
  gain: 3.0
neurons:
  - {id: C1, type: tanh, init: 0.1}
  - {id: C2, type: tanh, init: 0.1}
  - {id: squashed, type: softsign, role: output, doc: "softsign(gain * C1)"}
synapses:
  - {from: C1, to: C1, weight: 1.4}
  - {from: C2, to: C1, weight: 0.21}
  - {from: C1, to: C2, weight: -0.21}
  - {from: C2, to: C2, weight: 1.4}
  - {from: C1, to: squashed, weight: gain}
