# The paper's Fig. 7: ball rolling success by slope, 10 trials of 180 s each. Every trial starts
# on level ground in ball_rolling_flat; on a ramp the robot switches itself to
# ball_rolling_slope. The paper: 100 % success up to 15 deg, 10 % at 25 deg (20 deg: not
# stated). Our robot's curve is the one docs/experiments.md reports.
netspec-experiment: 1
name: fig7_rolling
description: Ball rolling from level ground onto ramps of 0-30 deg, seeds 0-9, 180 s.
network: ../networks/dung_beetle.yaml
duration_s: 180
grid:
  behaviour: [ball_rolling_flat]
  scene: [ball_slope]
  slope_deg: [0, 5, 10, 15, 20, 25, 30]
  seed: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]
report: [ball_displacement_m, ball_uphill_m, time_to_uphill_0_5_m_s, first_switch_s, switch_count]
expect:
  - {metric: success, fraction_at_least: 1.0, where: {slope_deg: 0}, paper: "100 %"}
  - {metric: success, fraction_at_least: 1.0, where: {slope_deg: 5}, paper: "100 %"}
  - {metric: success, fraction_at_least: 1.0, where: {slope_deg: 10}, paper: "100 %"}
  - {metric: success, fraction_at_least: 1.0, where: {slope_deg: 15}, paper: "100 %"}
  - {metric: ball_displacement_m, min_at_least: 1.0, where: {slope_deg: 0}, paper: "rolled"}
