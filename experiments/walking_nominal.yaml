# Walking straightness on the nominal robot (netspec run --nominal): no perturbation at all, so
# one trial per direction. The paper reports at most 0.5 cm of lateral deviation in 120 s; the
# aim here is 1 cm, for the deviation and for the path's drift; the perturbed spread is
# fig6_walking's.
netspec-experiment: 1
name: walking_nominal
description: Forward and backward walking on the nominal robot (no perturbation), 120 s.
network: ../networks/dung_beetle.yaml
duration_s: 120
nominal: true
grid:
  behaviour: [forward_walking, backward_walking]
  scene: [flat]
  seed: [0]
report: [distance_x_m, lateral_deviation_max_m, lateral_drift_m, final_yaw_change_deg]
expect:
  - {metric: success, fraction_at_least: 1.0}
  - {metric: lateral_deviation_max_m, max_at_most: 0.01, paper: "<= 0.005 m"}
  # the path alone, without the body's sway within each step (docs/running.md)
  - {metric: lateral_drift_m, max_at_most: 0.01, paper: "-"}
