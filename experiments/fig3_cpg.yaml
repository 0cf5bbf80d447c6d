# The paper's Fig. 3: the CPG's two outputs; its frequency set by the modulatory input MI
# (0.03 in the paper). Network only (no physics). Period and amplitude per MI: controller.md
# section 1 computes 144, 87.5, 66.7 and 44.5 steps for MI = 0.01, 0.03, 0.05, 0.10, and an
# amplitude of about 0.877 at MI = 0.03 (the paper gives no number, only the curves).
netspec-experiment: 1
name: fig3_cpg
network: ../networks/dung_beetle.yaml
simulate:
  steps: 1500
  measure:
    - {neuron: CPG.C1, quantity: period, from_step: 300, as: cpg_period_steps}
    - {neuron: CPG.C1, quantity: amplitude, from_step: 300, as: cpg_amplitude}
grid:
  behaviour: [forward_walking]
  parameters: {MI: [0.01, 0.03, 0.05, 0.1]}
report: [cpg_period_steps, cpg_amplitude]
expect:
  - {metric: cpg_period_steps, mean_at_least: 86.5, where: {MI: 0.03}, paper: "MI = 0.03 (87.5 steps, controller.md)"}
  - {metric: cpg_period_steps, mean_at_most: 88.5, where: {MI: 0.03}, paper: "MI = 0.03 (87.5 steps, controller.md)"}
  - {metric: cpg_period_steps, mean_at_least: 142, where: {MI: 0.01}, paper: "144 steps (controller.md)"}
  - {metric: cpg_period_steps, mean_at_most: 46, where: {MI: 0.1}, paper: "44.5 steps (controller.md)"}
  - {metric: cpg_amplitude, mean_at_least: 0.872, where: {MI: 0.03}, paper: "0.877 (controller.md)"}
  - {metric: cpg_amplitude, mean_at_most: 0.882, where: {MI: 0.03}, paper: "0.877 (controller.md)"}
