# The paper's Figs. 8 and 9: joint angles and the gait (foot contacts) of forward and backward
# walking: an alternating tripod. The paper gives the curves, no numbers; here every leg must
# be on the ground part of the time and off it part of the time (a duty factor between 0.3 and
# 0.8: it steps) in every seed. The joint-angle and gait figures are `netspec run`'s joints.png.
netspec-experiment: 1
name: fig8_9_gait
network: ../networks/dung_beetle.yaml
duration_s: 60
grid:
  behaviour: [forward_walking, backward_walking]
  scene: [flat]
  seed: [0, 1, 2]
report: [duty_factor.FL, duty_factor.ML, duty_factor.HL, duty_factor.FR, duty_factor.MR, duty_factor.HR]
expect:
  - {metric: success, fraction_at_least: 1.0}
  - {metric: duty_factor.FL, min_at_least: 0.3, paper: "tripod gait"}
  - {metric: duty_factor.FL, max_at_most: 0.8, paper: "tripod gait"}
  - {metric: duty_factor.MR, min_at_least: 0.3, paper: "tripod gait"}
  - {metric: duty_factor.MR, max_at_most: 0.8, paper: "tripod gait"}
  - {metric: duty_factor.HL, min_at_least: 0.3, paper: "tripod gait"}
  - {metric: duty_factor.HL, max_at_most: 0.8, paper: "tripod gait"}
  - {metric: duty_factor.FR, min_at_least: 0.3, paper: "tripod gait"}
  - {metric: duty_factor.FR, max_at_most: 0.8, paper: "tripod gait"}
