# yaml-language-server: $schema=netspec.schema.json
# A generic feed-forward chain with same-step (zero-delay) synapses: a sine-like drive from a
# two-neuron oscillator passes through a gain stage, a squashing stage and a clipped output,
# all within one network step (evaluated in topological order). A leaky integrator on the
# side shows an ordinary delayed recurrent neuron next to the zero-delay ones.
netspec: 1
name: feedforward_chain
rate_hz: 50
parameters:
  gain: 2.5
  leak: 0.9
  phi: rad(12)          # oscillator rotation per step
neurons:
  - {id: osc_a, type: linear, init: 1.0}
  - {id: osc_b, type: linear, init: 0.0}
  - {id: amplified, type: linear}
  - {id: squashed, type: tanh}
  - {id: command, type: linear, clip: [-0.5, 0.5], role: motor, doc: "clipped command"}
  - {id: drive, type: linear, role: input, doc: "external drive"}
  - {id: integrator, type: linear}
synapses:
  # a linear rotation: an undamped discrete oscillator with period 2*pi/phi = 30 steps
  - {from: osc_a, to: osc_a, weight: cos(phi)}
  - {from: osc_b, to: osc_a, weight: -sin(phi)}
  - {from: osc_a, to: osc_b, weight: sin(phi)}
  - {from: osc_b, to: osc_b, weight: cos(phi)}
  # same-step chain: osc_a -> amplified -> squashed -> command
  - {from: osc_a, to: amplified, weight: gain, delay: 0}
  - {from: drive, to: amplified, weight: 1.0, delay: 0}
  - {from: amplified, to: squashed, weight: 1.0, delay: 0}
  - {from: squashed, to: command, weight: 1.0, delay: 0}
  # a leaky integrator of the command (ordinary one-step delay)
  - {from: integrator, to: integrator, weight: leak}
  - {from: command, to: integrator, weight: 1 - leak}
behaviours:
  idle: {description: no drive, inputs: {drive: 0}}
  pushed: {description: constant positive drive, inputs: {drive: 0.8}}
default_behaviour: idle
