# The paper's Fig. 5: the VRN scales and inverts a signal by its second input H (the paper
# shows H = 1, 0.5 and -0.5). Network only, on the vrn_gain_demo network (a signal of +1 or -1
# into three VRNs with gains 1, 0.5 and -0.5). controller.md section 3: output +-0.602 at
# H = 1 and +-0.407 at H = 0.5, the sign inverted by a negative H.
netspec-experiment: 1
name: fig5_vrn
network: ../networks/vrn_gain_demo.yaml
simulate:
  steps: 20
  measure:
    - {neuron: out_full, quantity: max, from_step: 10, as: vrn_h1}
    - {neuron: out_half, quantity: max, from_step: 10, as: vrn_h05}
    - {neuron: out_neg, quantity: max, from_step: 10, as: vrn_hm05}
grid:
  behaviour: [positive, negative]
expect:
  - {metric: vrn_h1, mean_at_least: 0.600, where: {behaviour: positive}, paper: "0.602 (controller.md)"}
  - {metric: vrn_h1, mean_at_most: 0.604, where: {behaviour: positive}, paper: "0.602 (controller.md)"}
  - {metric: vrn_h05, mean_at_least: 0.405, where: {behaviour: positive}, paper: "0.407 (controller.md)"}
  - {metric: vrn_h05, mean_at_most: 0.409, where: {behaviour: positive}, paper: "0.407 (controller.md)"}
  - {metric: vrn_hm05, mean_at_most: -0.405, where: {behaviour: positive}, paper: "-0.407: inverted"}
  - {metric: vrn_h1, mean_at_most: -0.600, where: {behaviour: negative}, paper: "-0.602"}
  - {metric: vrn_hm05, mean_at_least: 0.405, where: {behaviour: negative}, paper: "+0.407: inverted"}
