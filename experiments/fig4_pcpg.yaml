# The paper's Fig. 4: the CPG post-processing (PCPG) turns each CPG wave into a sawtooth: a fast
# rise (swing) and a slow fall (stance). Network only. At MI = 0.03 and threshold 0.85,
# controller.md section 2 computes a rise of about 15 steps and a fall of 72-73.
netspec-experiment: 1
name: fig4_pcpg
network: ../networks/dung_beetle.yaml
simulate:
  steps: 1200
  measure:
    - {neuron: PCPG1.out, quantity: rise_steps, from_step: 300, as: pcpg_rise_steps}
    - {neuron: PCPG1.out, quantity: fall_steps, from_step: 300, as: pcpg_fall_steps}
    - {neuron: PCPG1.out, quantity: max, from_step: 300, as: pcpg_max}
    - {neuron: PCPG1.out, quantity: min, from_step: 300, as: pcpg_min}
grid:
  behaviour: [forward_walking]
expect:
  - {metric: pcpg_rise_steps, mean_at_least: 14, paper: "about 15 steps (controller.md)"}
  - {metric: pcpg_rise_steps, mean_at_most: 16, paper: "about 15 steps (controller.md)"}
  - {metric: pcpg_fall_steps, mean_at_least: 72, paper: "72-73 steps (controller.md)"}
  - {metric: pcpg_fall_steps, mean_at_most: 74, paper: "72-73 steps (controller.md)"}
  - {metric: pcpg_max, max_at_most: 1.0, paper: "range [-1, 1]"}
  - {metric: pcpg_min, min_at_least: -1.0, paper: "range [-1, 1]"}
