# The paper's Fig. 6 (and the walking trials of section 3): forward and backward walking on flat
# ground, 10 trials of 120 s. The paper: every trial walks, lateral deviation <= 0.5 cm, average
# speed 0.058 cm/s as printed (a doubtful unit, controller.md 4.1). Our bounds are our targets
# (docs/experiments.md): at least 0.4 m per minute, lateral deviation at most 6 cm.
netspec-experiment: 1
name: fig6_walking
description: Forward and backward walking, flat ground, seeds 0-9, 120 s.
network: ../networks/dung_beetle.yaml
duration_s: 120
grid:
  behaviour: [forward_walking, backward_walking]
  scene: [flat]
  seed: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]
report: [distance_x_m, speed_m_s, lateral_deviation_max_m, lateral_drift_m, final_yaw_change_deg]
expect:
  - {metric: success, fraction_at_least: 1.0, paper: "10/10"}
  - {metric: fell, fraction_at_most: 0.0, paper: "no fall"}
  - {metric: distance_x_m, min_at_least: 0.8, where: {behaviour: forward_walking}}
  - {metric: distance_x_m, max_at_most: -0.8, where: {behaviour: backward_walking}}
